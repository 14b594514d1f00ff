// The traps of docs/model.md section 2, each set up directly on the stepper: adjacent sticking
// segments (statically indeterminate), new contacts that must not stick by default, and
// sloped walls whose normal force pushes the body axially toward the wider side.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "closed_form_segment.h"
#include "wormtune/config.h"
#include "wormtune/model.h"
#include "wormtune/pipe.h"
#include "wormtune/stepper.h"

namespace wormtune {
namespace {

using namespace closed_form;
double xbar(const BodyState& s, int k) { return 0.5 * (s.x[k] + s.x[k + 1]); }

// The stick compliance (1e-10 m/N) lets a held contact point give by c |T| (~1e-10 m here);
// "does not move" is 1e-9 m, far below any slip (the paper's slip threshold is 1e-6 m).
constexpr double kNoMotion_m = 1e-9;

// ---------------------------------------------------------------------------------------
// (a) Adjacent sticking segments.

class AdjacentSticks : public ::testing::TestWithParam<int> {};

TEST_P(AdjacentSticks, StepUnderLoadWithoutCreepInsideTheFrictionCone) {
  // n = 6; a block of `stuck` adjacent segments starting at segment 1 sits on the wall at
  // the contact length, sticking: with two or more, the wall pins every node of the block
  // twice over (a Newton/KKT matrix without regularisation is singular). The free segments
  // around it are driven by a 3 Hz, 2 N sine, and the block carries a 2 Hz axial payload of 40%
  // of its static friction capacity on its nodes, so the indeterminate friction forces keep
  // changing. Every step must converge; the held contact points must not creep; the forces
  // must stay finite and inside the cone.
  const int stuck = GetParam();
  constexpr int n = 6;
  const double r = 0.038, lc = contact_length(r), F = -60.0, Ns = static_normal(r, F);  // N = 33.5 N
  Config c;
  c.body.segments = n;
  const Model model(c);
  Stepper stepper(model);
  BodyState s = initial_state(model);
  std::vector<double> lengths(n, 0.036);  // free: h(36 mm) = 71 mm < 76 mm
  for (int k = 1; k <= stuck; ++k) lengths[k] = lc;
  for (int j = 1; j <= n; ++j) s.x[j] = s.x[j - 1] + lengths[j - 1];
  for (int k = 1; k <= stuck; ++k) {
    s.mode[k] = ContactState::stick;
    s.anchor[k] = xbar(s, k);
    s.N[k] = Ns;
  }
  const std::vector<double> anchors = s.anchor;
  const double capacity = 2.0 * model.mu_s * stuck * Ns;
  std::vector<double> force(n), ext(n + 1);
  double worst_creep = 0.0, worst_ratio = 0.0, peak_T = 0.0, free_motion = 0.0;
  const double x5 = s.x[n];
  for (int step = 0; step < 3000; ++step) {
    const double t = step * 1e-3;
    for (int k = 0; k < n; ++k)
      force[k] = (k >= 1 && k <= stuck) ? F : 2.0 * std::sin(2.0 * std::numbers::pi * 3.0 * t + k);
    std::fill(ext.begin(), ext.end(), 0.0);
    const double P = 0.4 * capacity * std::sin(2.0 * std::numbers::pi * 2.0 * t);
    for (int k = 1; k <= stuck; ++k) {  // P/stuck per block segment, half on each node
      ext[k] += 0.5 * P / stuck;
      ext[k + 1] += 0.5 * P / stuck;
    }
    StepResult res = stepper.step(s, force, 1e-3, true, ext);
    ASSERT_EQ(res.outcome, StepResult::Outcome::accepted) << "step " << step;
    for (int k = 1; k <= stuck; ++k) {
      SCOPED_TRACE(::testing::Message() << "step " << step << ", segment " << k);
      ASSERT_TRUE(sticking(s.mode[k]));
      ASSERT_TRUE(std::isfinite(s.N[k]) && std::isfinite(s.T[k]));
      ASSERT_GT(s.N[k], 0.0);
      worst_creep = std::max(worst_creep, std::abs(xbar(s, k) - anchors[k]));
      worst_ratio = std::max(worst_ratio, std::abs(s.T[k]) / (model.mu_s * s.N[k]));
      peak_T = std::max(peak_T, std::abs(s.T[k]));
    }
    for (int k = 0; k < n; ++k) {
      if (k < 1 || k > stuck) {
        ASSERT_FALSE(on_wall(s.mode[k])) << "free segment " << k << " touched the wall";
      }
    }
    free_motion = std::max(free_motion, std::abs(s.x[n] - x5));
  }
  std::printf("[ measured ] %d adjacent sticks: creep %.3g m, peak |T| %.3f N, max |T|/(mu_s N) %.3f\n", stuck,
              worst_creep, peak_T, worst_ratio);
  EXPECT_LT(worst_creep, kNoMotion_m);
  EXPECT_LT(worst_ratio, 1.0);
  EXPECT_GT(peak_T, 0.2 * capacity / (2.0 * stuck));  // the payload did load the block
  EXPECT_GT(free_motion, 1e-4);                      // and the free segments did move
}

INSTANTIATE_TEST_SUITE_P(PhysicsTraps, AdjacentSticks, ::testing::Values(2, 3));

// ---------------------------------------------------------------------------------------
// (b) A new contact is not sticking by default.

// Three segments moving at v0 in the 38 mm pipe; the middle one is 0.1 um longer than the
// contact length, so pressed by -41.47 N it lands in the first steps.
BodyState landing_middle(const Model& model, double v0) {
  const double lc = contact_length(0.038);
  BodyState s = initial_state(model);
  s.x = {0.1, 0.1 + l0, 0.1 + l0 + lc + 1e-7, 0.1 + 2 * l0 + lc + 1e-7};
  std::fill(s.v.begin(), s.v.end(), v0);
  return s;
}

// Three segments, the middle one 0.1 um longer than the contact length (just off the wall)
// and pressed by F, the outer ones at rest length without force. By symmetry the middle
// contact point moves with the body, at v0, when it reaches the wall; the approach is short,
// so the landing is gentle (its normal impulse, and with it the friction impulse that could
// stop a slow contact within the landing step, is small).
ContactState landing_mode(const std::string& rule, double v0, int* landing_step) {
  Config c;
  c.body.segments = 3;
  c.contact.new_contact_rule = rule;
  const Model model(c);
  Stepper stepper(model);
  BodyState s = landing_middle(model, v0);
  const std::vector<double> force = {0.0, -41.47, 0.0};
  for (int step = 0; step < 200; ++step) {
    StepResult res = stepper.step(s, force, 1e-3);
    EXPECT_EQ(res.outcome, StepResult::Outcome::accepted);
    if (res.outcome != StepResult::Outcome::accepted) break;
    EXPECT_FALSE(on_wall(s.mode[0]) || on_wall(s.mode[2]));
    if (on_wall(s.mode[1])) {
      *landing_step = step;
      return s.mode[1];
    }
  }
  *landing_step = -1;
  return ContactState::free;
}

TEST(PhysicsTraps, PaperRuleNewContactMovingFastSlidesInItsDirection) {
  // The paper's rule: a new contact whose point moved more than 1e-4 l0 in the step (4 mm/s
  // at 1 ms) slides in its direction of motion; one at rest sticks. (Between 4 mm/s and about
  // 9 cm/s the landing's own friction impulse, mu_k N dt with N ~ 90 N, stops the contact
  // point within the step and it sticks after all: Coulomb-consistent, and tested with the
  // complementarity rule below.)
  int step_fwd = -1, step_bwd = -1, step_rest = -1;
  EXPECT_EQ(landing_mode("paper", +0.1, &step_fwd), ContactState::slide_forward);
  EXPECT_EQ(landing_mode("paper", -0.1, &step_bwd), ContactState::slide_backward);
  EXPECT_EQ(landing_mode("paper", 0.0, &step_rest), ContactState::impact);  // a new stick
  EXPECT_GT(step_rest, 0);  // it did start off the wall
  // The body's drift does not change when the height closes.
  EXPECT_EQ(step_fwd, step_rest);
  EXPECT_EQ(step_bwd, step_rest);
}

TEST(PhysicsTraps, KineticFrictionAtALandingDoesNotReverseTheSlip) {
  // Coulomb friction opposes the slip and can at most stop it: a contact that lands sliding
  // forward must leave the step moving forward or at rest. Here the middle segment lands at
  // 5 cm/s with a normal impulse of 0.089 N s per wall; the friction impulse 2 mu_k N dt =
  // 0.018 N s exceeds the momentum of its two nodes (0.2 kg x 0.05 m/s = 0.01 N s), so the
  // contact point must stop (and stick). The solver judges the slide by the step's
  // displacement, which is still forward, so it accepts slide_forward although the
  // midpoint end velocity 2u/dt - v0 is reversed. Measured: the contact point leaves at
  // -0.039 m/s (-0.0375 at dt = 0.25 ms: not a step-size effect) and then slides backward
  // for tens of ms, driven by the friction of its own landing. In the paper's sine runs this
  // happens at 6 (straight) and 13 (narrowing) landings in 6 s, worst -4 to -5 cm/s.
  const double v0 = 0.05, dt = 1e-3;
  Config c;
  c.body.segments = 3;
  const Model model(c);
  Stepper stepper(model);
  BodyState s = landing_middle(model, v0);
  const std::vector<double> force = {0.0, -41.47, 0.0};
  int step = 0;
  for (; step < 100 && !on_wall(s.mode[1]); ++step)
    ASSERT_EQ(stepper.step(s, force, dt).outcome, StepResult::Outcome::accepted);
  ASSERT_TRUE(on_wall(s.mode[1])) << "never landed";
  const double v_contact = 0.5 * (s.v[1] + s.v[2]);
  std::printf("[ measured ] landing at %.2f m/s: mode %d, N %.2f N, contact point leaves at %+.4f m/s\n", v0,
              static_cast<int>(s.mode[1]), s.N[1], v_contact);
  EXPECT_GE(v_contact, -1e-9);
  ASSERT_EQ(stepper.step(s, force, dt).outcome, StepResult::Outcome::accepted);
  EXPECT_NE(s.mode[1], ContactState::slide_backward) << "slides against its landing direction";
}

TEST(PhysicsTraps, ComplementarityRuleNewContactGetsItsStateFromKineticFriction) {
  // The complementarity rule: a new contact sticks only if mu_k can hold it. The landing's
  // normal impulse is about 0.089 N s per wall (see the next test), so kinetic friction can
  // take at most 2 mu_k 0.089 = 0.018 N s of momentum from the middle segment's two nodes
  // (0.2 kg) within the landing step: their contact point stops, and sticks, below about
  // 0.09 m/s, and slides on, in its direction of motion, above it.
  int step = -1;
  EXPECT_EQ(landing_mode("complementarity", 0.0, &step), ContactState::impact);
  EXPECT_EQ(landing_mode("complementarity", 0.05, &step), ContactState::impact);
  EXPECT_EQ(landing_mode("complementarity", -0.05, &step), ContactState::impact);
  EXPECT_EQ(landing_mode("complementarity", 0.1, &step), ContactState::slide_forward);
  EXPECT_EQ(landing_mode("complementarity", -0.1, &step), ContactState::slide_backward);
}

// ---------------------------------------------------------------------------------------
// (c) Sloped walls push axially.

// One segment in the paper's narrowing pipe, without friction.
Config one_frictionless_segment() {
  Config c;
  c.body.segments = 1;
  c.pipe = paper_narrowing_pipe();
  c.friction.mu_static = c.friction.mu_kinetic = 0.0;
  return c;
}

// That segment at rest with its midpoint at xc, at the length that just touches the wall.
BodyState touching_at(const Model& model, double xc) {
  BodyState s = initial_state(model);
  const double lc = contact_length(model.pipe.radius(xc));
  s.x = {xc - 0.5 * lc, xc + 0.5 * lc};
  return s;
}

TEST(PhysicsTraps, FrictionlessSegmentOnASlopedWallIsPushedTowardTheWiderSide) {
  // One segment pressed on the wall inside the paper's narrowing, no friction. Per wall the
  // normal force has an axial part N r' on the body (the wall's inward normal is (r', -1)),
  // so M COM'' = 2 N r': backward (-x) on the converging part (r' < 0), forward on the
  // diverging part: always toward the wider pipe. The mirror-image points 0.779 and 0.937 m
  // (steepest slope, |r'| = 0.109) must give equal and opposite accelerations.
  //
  // Closed form at rest: nodes m a0 = -P + N r', m a1 = P + N r', P = -S + (N + F) l/h; the
  // wall keeps h = 2 r(xbar), so the length must change as the segment moves along the slope,
  // l'' = -2 r' a h/l (to first order, at rest), which needs P = m l''/2. Together:
  //   N = (S h/l - F) / (1 + r'^2 h^2/l^2),   a = N r'/m.
  // The r'^2 term is 2.3% here, ten times the tolerance: the test sees it.
  double accel[2];
  const double xs[2] = {0.779, 0.937};
  for (int side = 0; side < 2; ++side) {
    const Model model(one_frictionless_segment());
    Stepper stepper(model);
    const double xc = xs[side], r = model.pipe.radius(xc), rp = model.pipe.slope(xc), lc = contact_length(r);
    BodyState s = touching_at(model, xc);
    const double F = -10.0, h = 2.0 * r;
    const std::vector<double> force = {F};
    const double N_pred = (spring(lc) * h / lc - F) / (1.0 + rp * rp * h * h / (lc * lc));
    const double a_pred = N_pred * rp / model.m;
    const double dt = 1e-3;
    StepResult res = stepper.step(s, force, dt);
    ASSERT_EQ(res.outcome, StepResult::Outcome::accepted);
    ASSERT_TRUE(on_wall(s.mode[0]));
    accel[side] = 0.5 * (s.v[0] + s.v[1]) / dt;
    std::printf("[ measured ] sloped wall at x = %.3f (r' = %+.4f): a = %+.5f m/s^2 (predicted %+.5f), N = %.5f "
                "(predicted %.5f, without the slope term %.5f)\n",
                xc, rp, accel[side], a_pred, s.N[0], N_pred, spring(lc) * h / lc - F);
    // Over one 1 ms step the slope under the segment changes by r'' x ~ 1e-4 relative: 1e-3.
    EXPECT_NEAR(accel[side], a_pred, 1e-3 * std::abs(a_pred));
    EXPECT_NEAR(s.N[0], N_pred, 1e-3 * N_pred);
    EXPECT_EQ(s.mode[0], rp < 0 ? ContactState::slide_backward : ContactState::slide_forward);
    // Keeps going that way for 20 ms while it stays on the slope.
    for (int step = 0; step < 20; ++step) ASSERT_EQ(stepper.step(s, force, dt).outcome, StepResult::Outcome::accepted);
    // Toward the wider side: r(x + d) - r(x) ~ r' d > 0.
    EXPECT_GT(rp * (0.5 * (s.x[0] + s.x[1]) - xc), 0.0) << "not moved toward the wider side";
  }
  EXPECT_LT(accel[0], 0.0);
  EXPECT_GT(accel[1], 0.0);
  // Mirror-image points: equal and opposite, up to the rounding of the pipe's cosine.
  EXPECT_NEAR(accel[0], -accel[1], 1e-9 * std::abs(accel[1]));
}

TEST(PhysicsTraps, FrictionlessWormPressedInAConstantPipeStaysPut) {
  // The control for (c): the same pressed segment where r' = 0 gets no axial push at all.
  const Model model(one_frictionless_segment());
  Stepper stepper(model);
  const double xc = 0.4;
  BodyState s = touching_at(model, xc);
  const std::vector<double> force = {-41.47};  // N = 15 N at r = 38 mm
  for (int step = 0; step < 100; ++step) ASSERT_EQ(stepper.step(s, force, 1e-3).outcome, StepResult::Outcome::accepted);
  EXPECT_TRUE(on_wall(s.mode[0]));
  EXPECT_NEAR(0.5 * (s.x[0] + s.x[1]), xc, 1e-15);
}

TEST(PredictorTrap, AGuessPastFullExtensionDoesNotFailTheStep) {
  // A nearly flat segment whose end node moves outward fast: the constant-velocity guess
  // puts it past 2 l0, where its laws are undefined. The step must still converge at the
  // full dt (the guess is shortened); the spring turns the node back below 2 l0, and with
  // nothing touching the wall the step conserves energy.
  Config c;
  c.body.segments = 3;
  c.body.initial_length_m = 0.0799;  // l0 = 0.04: 2 l0 - l = 0.1 mm
  c.body.damping_Ns_per_m = 0.0;     // so that the step's energy change is zero
  const Model model(c);
  Stepper stepper(model);
  BodyState s = initial_state(model);
  s.v.back() = 1.0;  // 1 mm in a 1 ms step
  ASSERT_GT(s.x[3] - s.x[2] + 1e-3 * s.v.back(), 2.0 * model.l0);
  const StepResult r = stepper.step(s, std::vector<double>(3, 0.0), 1e-3);
  ASSERT_EQ(r.outcome, StepResult::Outcome::accepted);
  EXPECT_LT(s.x[3] - s.x[2], 2.0 * model.l0);
  const StepEnergy& e = r.energy;
  EXPECT_NEAR(e.kinetic + e.spring + e.torsion, 0.0, 1e-12 * 0.5 * model.m);
  EXPECT_EQ(e.slip + e.impact, 0.0);
}

}  // namespace
}  // namespace wormtune
