// Physics tests of the contact solver against closed-form statics and rigid-body friction
// (docs/model.md sections 1-2): segment statics on the wall, the stick/slip threshold under a
// payload, and a sliding body decelerating to a stop. Each prediction is derived here from
// the equations of motion, independently of the library's formulas.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "closed_form_segment.h"
#include "wormtune/config.h"
#include "wormtune/model.h"
#include "wormtune/stepper.h"

namespace wormtune {
namespace {

using namespace closed_form;

// Tolerances, relative unless named _m (metres).
// Quantities the solver computes in a handful of flops from converged Newton iterates
// (tol_x = 1e-12 l0): agreement to ~1e-9 leaves room for the 1/compliance amplification of
// the gap round-off into indeterminate forces.
constexpr double kSolverRel = 1e-9;
// Forces of adjacent sticking contacts are statically indeterminate; the solver's stick
// compliance (1e-10 m/N) turns gap round-off (~1e-17 m) into ~1e-7 N of force noise and its
// Newton force tolerance is ~1.4e-6 N: 1e-6 of 15 N covers both.
constexpr double kIndeterminateRel = 1e-6;
// The paper's numbers are quoted to 4 digits (24.98 mm, 15.00 N).
constexpr double kQuotedRel = 1e-3;
// "Does not move": the stick compliance lets a contact point give by c |T| <= 1e-10 m/N * 2 N.
constexpr double kNoMotion_m = 1e-9;

constexpr double kR = 0.038;
constexpr double kF = -41.47;  // the actuator force giving N = 15 N at r = 38 mm

Config body_config(int segments, double length) {
  Config c;
  c.body.segments = segments;
  c.body.initial_length_m = length;
  return c;
}

// A body with every segment at the contact length, on the wall in `mode`, at velocity v.
BodyState on_wall_state(const Model& model, ContactState mode, double v, double N_guess) {
  BodyState s = initial_state(model);
  for (int k = 0; k < model.n; ++k) {
    s.mode[k] = mode;
    s.anchor[k] = 0.5 * (s.x[k] + s.x[k + 1]);
    s.N[k] = N_guess;
  }
  std::fill(s.v.begin(), s.v.end(), v);
  return s;
}

double com(const std::vector<double>& x) {
  double sum = 0.0;
  for (double xi : x) sum += xi;
  return sum / static_cast<double>(x.size());
}

// The rigid-sliding prediction: every segment on the wall at the contact length (so all
// lengths are held and the body moves as one), all sliding in direction sigma, constant
// pipe. Node j: m a = P_j - P_{j+1} + T_j + T_{j+1} + ext_j with P_i = (N_i - N_s) l/h and
// T_i = -sigma mu_k N_i. Internal forces change the normal forces (a decelerating body
// loads its tail segments), so N_i is not the static value: solve the n+1 linear
// equations for (a, N_1..N_n) directly.
struct RigidSlide {
  double a;
  std::vector<double> N;
};

RigidSlide rigid_slide(int n, double m, double mu_k, double sigma, double Ns, const std::vector<double>& ext) {
  const double beta = contact_length(kR) / (2.0 * kR);
  const int size = n + 1;  // unknowns: z[0] = a, z[i] = N_i (i = 1..n)
  std::vector<std::vector<double>> A(size, std::vector<double>(size + 1, 0.0));
  for (int j = 0; j <= n; ++j) {
    auto& row = A[j];
    row[0] = m;                       // m a
    row[size] = ext[j];               // = ext_j + ...
    if (j >= 1) {                     // segment j (joins nodes j-1, j): +P_j + T_j
      row[j] -= beta - sigma * mu_k;  // move beta N_j - sigma mu_k N_j to the left
      row[size] -= beta * Ns;
    }
    if (j + 1 <= n) {                 // segment j+1 (joins nodes j, j+1): -P_{j+1} + T_{j+1}
      row[j + 1] -= -beta - sigma * mu_k;
      row[size] += beta * Ns;
    }
  }
  // Gaussian elimination with partial pivoting.
  for (int c = 0; c < size; ++c) {
    int p = c;
    for (int r = c + 1; r < size; ++r)
      if (std::abs(A[r][c]) > std::abs(A[p][c])) p = r;
    std::swap(A[c], A[p]);
    for (int r = c + 1; r < size; ++r) {
      double f = A[r][c] / A[c][c];
      for (int k = c; k <= size; ++k) A[r][k] -= f * A[c][k];
    }
  }
  std::vector<double> z(size);
  for (int r = size - 1; r >= 0; --r) {
    double v = A[r][size];
    for (int k = r + 1; k < size; ++k) v -= A[r][k] * z[k];
    z[r] = v / A[r][r];
  }
  return {z[0], std::vector<double>(z.begin() + 1, z.end())};
}

// ---------------------------------------------------------------------------------------
// 1. Segment statics.

TEST(PhysicsStatics, ContactLengthAndNormalForceFromStatics) {
  // Analytic: h(lc) = 2r  =>  lc = 2 sqrt(l0^2 - r^2); N = S(lc) h/lc - F.
  const double lc = contact_length(kR);
  EXPECT_NEAR(lc, 24.98e-3, kQuotedRel * 24.98e-3);
  EXPECT_NEAR(height(lc), 2.0 * kR, 1e-15);
  EXPECT_NEAR(static_normal(kR, kF), 15.00, kQuotedRel * 15.00);
  std::printf("[ measured ] analytic: contact length %.4f mm, N = %.5f N per wall\n", lc * 1e3, static_normal(kR, kF));
}

TEST(PhysicsStatics, PressedWormAtContactLengthHoldsTheStaticNormalForce) {
  // Three segments at the contact length, at rest, free; every one pressed by F. The solver
  // must find the contacts itself and hold the body in equilibrium with N = N_static.
  const double lc = contact_length(kR);
  const Model model(body_config(3, lc));
  Stepper stepper(model);
  BodyState s = initial_state(model);
  const std::vector<double> x0 = s.x;
  const std::vector<double> force(3, kF);
  const double Ns = static_normal(kR, kF);
  for (int step = 0; step < 500; ++step) {
    StepResult r = stepper.step(s, force, 1e-3);
    ASSERT_EQ(r.outcome, StepResult::Outcome::accepted) << "step " << step;
  }
  std::printf("[ measured ] pressed worm at rest: N = %.9f %.9f %.9f N (analytic %.9f)\n", s.N[0], s.N[1], s.N[2], Ns);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(sticking(s.mode[k])) << "segment " << k;
    // Three adjacent sticks: N and T share the indeterminacy (the node balances couple them).
    EXPECT_NEAR(s.N[k], Ns, kIndeterminateRel * Ns) << "segment " << k;
    EXPECT_NEAR(s.N[k], 15.00, kQuotedRel * 15.00) << "segment " << k;
    // Equilibrium at rest needs no friction; the indeterminate T is the least-squares one.
    EXPECT_NEAR(s.T[k], 0.0, kIndeterminateRel * Ns) << "segment " << k;
  }
  for (int j = 0; j <= 3; ++j) {
    EXPECT_NEAR(s.x[j], x0[j], kNoMotion_m) << "node " << j;
    EXPECT_NEAR(s.v[j], 0.0, 1e-12) << "node " << j;
  }
}

TEST(PhysicsStatics, ContactsOfAPressedBodyAreFoundInPassesThatLevelOffWithItsLength) {
  // Every segment at the contact length, free, pressed: all of them meet the wall in the
  // first step. Distant contacts change mode in the same active-set pass, so the passes
  // level off as the body grows (one change per pass would need more than n of them).
  const double lc = contact_length(kR);
  std::vector<int> passes;
  for (int n : {6, 24, 96}) {
    const Model model(body_config(n, lc));
    Stepper stepper(model);
    BodyState s = initial_state(model);
    const StepResult r = stepper.step(s, std::vector<double>(n, kF), 1e-3);
    ASSERT_EQ(r.outcome, StepResult::Outcome::accepted) << n << " segments";
    for (int k = 0; k < n; ++k) EXPECT_TRUE(on_wall(s.mode[k])) << n << " segments, segment " << k;
    passes.push_back(r.active_set_passes);
  }
  std::printf("[ measured ] passes to find every contact: %d, %d, %d for 6, 24, 96 segments\n", passes[0], passes[1],
              passes[2]);
  EXPECT_LE(passes[2], passes[1] + 2);
  EXPECT_LE(passes[2], 96 / 6);
}

TEST(PhysicsStatics, FrictionlessWormReachesTheWallAndSettlesAtStaticNormalForce) {
  // Released from rest 1 mm longer than the contact length (free, off the wall), pressed by
  // F. Without friction the momentum stays zero; once all three segments are on the wall
  // their lengths are held, the body is rigid with zero momentum, so it is at rest and
  // every P_i = 0: N = N_static exactly, whatever the impacts did on the way.
  const double lc = contact_length(kR);
  Config c = body_config(3, lc + 1e-3);
  c.friction.mu_static = c.friction.mu_kinetic = 0.0;
  const Model model(c);
  Stepper stepper(model);
  BodyState s = initial_state(model);
  EXPECT_GT(2.0 * kR - height(lc + 1e-3), 0.0);  // starts off the wall
  const double com0 = com(s.x);
  const std::vector<double> force(3, kF);
  for (int step = 0; step < 2000; ++step) {
    ASSERT_EQ(stepper.step(s, force, 1e-3).outcome, StepResult::Outcome::accepted) << "step " << step;
  }
  const double Ns = static_normal(kR, kF);
  std::printf("[ measured ] frictionless landing, settled: N = %.9f %.9f %.9f N (analytic %.9f)\n", s.N[0], s.N[1],
              s.N[2], Ns);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(on_wall(s.mode[k])) << "segment " << k;
    EXPECT_NEAR(s.x[k + 1] - s.x[k], lc, 1e-12) << "segment " << k;  // gap closed to Newton's tol
    EXPECT_NEAR(s.N[k], Ns, kSolverRel * Ns) << "segment " << k;
    EXPECT_EQ(s.T[k], 0.0) << "segment " << k;
  }
  for (int j = 0; j <= 3; ++j) EXPECT_NEAR(s.v[j], 0.0, 1e-12) << "node " << j;
  // Only friction moves the COM: it has not moved.
  EXPECT_NEAR(com(s.x), com0, 1e-12);
}

// ---------------------------------------------------------------------------------------
// 2. Stick/slip threshold under an axial payload.

// A payload P spread per segment (P/n per segment, half on each of its nodes): in stick the
// internal forces then stay at their static values (P_i = 0), every segment carries the
// same friction T = -P/(2n) per wall, and the body holds while P < sum 2 mu_s N_i.
std::vector<double> per_segment_load(int n, double P) {
  std::vector<double> ext(n + 1, P / n);
  ext.front() = ext.back() = 0.5 * P / n;
  return ext;
}

class PayloadTest : public ::testing::Test {
 protected:
  static constexpr int n = 12;
  const double lc = contact_length(kR);
  const double Ns = static_normal(kR, kF);
  const Model model{body_config(n, lc)};
  const std::vector<double> force = std::vector<double>(n, kF);
  double capacity() const { return 2.0 * n * model.mu_s * Ns; }  // sum_i 2 mu_s N_i
};

TEST_F(PayloadTest, BelowStaticCapacityNothingMoves) {
  Stepper stepper(model);
  BodyState s = on_wall_state(model, ContactState::stick, 0.0, Ns);
  const std::vector<double> x0 = s.x;
  const double P = 0.99 * capacity();
  const std::vector<double> ext = per_segment_load(n, P);
  for (int step = 0; step < 3000; ++step) {
    StepResult r = stepper.step(s, force, 1e-3, true, ext);
    ASSERT_EQ(r.outcome, StepResult::Outcome::accepted) << "step " << step;
    ASSERT_FALSE(r.event) << "a contact let go at step " << step;
  }
  double creep = 0.0;
  for (int j = 0; j <= n; ++j) creep = std::max(creep, std::abs(s.x[j] - x0[j]));
  std::printf("[ measured ] payload %.4f N = 0.99 of capacity %.4f N: T = %.6f N per wall (analytic %.6f), "
              "creep %.3g m\n", P, capacity(), s.T[0], -P / (2.0 * n), creep);
  for (int j = 0; j <= n; ++j) EXPECT_NEAR(s.x[j], x0[j], kNoMotion_m) << "node " << j;
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(s.mode[k], ContactState::stick) << "segment " << k;
    EXPECT_NEAR(s.N[k], Ns, kIndeterminateRel * Ns) << "segment " << k;
    EXPECT_NEAR(s.T[k], -P / (2.0 * n), kIndeterminateRel * Ns) << "segment " << k;
    EXPECT_LT(std::abs(s.T[k]), model.mu_s * s.N[k]) << "segment " << k;
  }
}

TEST_F(PayloadTest, AboveStaticCapacityTheBodySlidesWithKineticFriction) {
  Stepper stepper(model);
  BodyState s = on_wall_state(model, ContactState::stick, 0.0, Ns);
  const double P = 1.01 * capacity();
  const std::vector<double> ext = per_segment_load(n, P);
  const RigidSlide pred = rigid_slide(n, model.m, model.mu_k_forward, +1.0, Ns, ext);
  const double M = (n + 1) * model.m;
  const double dt = 1e-3;
  ASSERT_EQ(stepper.step(s, force, dt, true, ext).outcome, StepResult::Outcome::accepted);
  for (int k = 0; k < n; ++k) ASSERT_EQ(s.mode[k], ContactState::slide_forward) << "segment " << k;
  double a_last = 0.0;
  for (int step = 0; step < 500; ++step) {
    const double v0 = com(s.v);
    ASSERT_EQ(stepper.step(s, force, dt, true, ext).outcome, StepResult::Outcome::accepted);
    const double a = (com(s.v) - v0) / dt;
    a_last = a;
    double sumN = 0.0;
    for (int k = 0; k < n; ++k) sumN += s.N[k];
    // Momentum balance with the solver's own N (only friction and the load move the COM).
    EXPECT_NEAR(a, (P - 2.0 * model.mu_k_forward * sumN) / M, kSolverRel * std::abs(a));
    // Against the closed-form rigid slide: a and every N_i.
    EXPECT_NEAR(a, pred.a, kSolverRel * std::abs(pred.a)) << "step " << step;
    if (step % 100 == 0) {
      for (int k = 0; k < n; ++k) EXPECT_NEAR(s.N[k], pred.N[k], kSolverRel * Ns) << "segment " << k;
    }
  }
  // The lengths stay at the contact length: the body slides rigidly.
  for (int k = 0; k < n; ++k) EXPECT_NEAR(s.x[k + 1] - s.x[k], lc, 1e-12);
  std::printf("[ measured ] payload 1.01 of capacity: a = %.9f m/s^2 (rigid-slide analytic %.9f, naive with static N "
              "%.6f); N tail %.4f head %.4f N\n",
              a_last, pred.a, (P - 2.0 * n * model.mu_k_forward * Ns) / M, s.N[0], s.N[n - 1]);
  // The naive estimate with every N at its static value, (P - 2 n mu_k N_s)/M, is about 20%
  // off: the load redistributes the normal forces (their sum rises by ~6 N), which is why
  // the prediction above solves for them.
  EXPECT_GT(pred.a, 0.0);
}

// ---------------------------------------------------------------------------------------
// 3. A sliding body decelerates to a stop and then sticks.

TEST(PhysicsFriction, SlidingBodyStopsAtThePredictedTimeAndDistanceThenSticks) {
  constexpr int n = 12;
  const double lc = contact_length(kR);
  const double Ns = static_normal(kR, kF);
  const Model model(body_config(n, lc));
  Stepper stepper(model);
  const double v0 = 1.0, dt = 1e-3;
  BodyState s = on_wall_state(model, ContactState::slide_forward, v0, Ns);
  const std::vector<double> force(n, kF);
  const RigidSlide pred = rigid_slide(n, model.m, model.mu_k_forward, +1.0, Ns, std::vector<double>(n + 1, 0.0));
  const double decel = -pred.a;
  ASSERT_GT(decel, 0.0);
  const double t_stop = v0 / decel, distance = v0 * v0 / (2.0 * decel);
  const double com0 = com(s.x);

  // Slide until the step in which the body comes to rest (the contact points would reverse).
  int stop_step = -1;
  for (int step = 1; step <= 2000 && stop_step < 0; ++step) {
    const double vc = com(s.v);
    StepResult r = stepper.step(s, force, dt);
    ASSERT_EQ(r.outcome, StepResult::Outcome::accepted) << "step " << step;
    if (r.event) {
      stop_step = step;
    } else {
      for (int k = 0; k < n; ++k) ASSERT_EQ(s.mode[k], ContactState::slide_forward);
      EXPECT_NEAR((vc - com(s.v)) / dt, decel, kSolverRel * decel) << "step " << step;
    }
  }
  ASSERT_GT(stop_step, 0) << "never stopped";
  std::printf("[ measured ] sliding stop from %.2f m/s: decel %.6f m/s^2 (naive static-N %.6f), stopped in step %d "
              "(t = v0/a = %.3f ms), distance %.6f mm (v0^2/2a = %.6f mm)\n",
              v0, decel, 2.0 * n * model.mu_k_forward * Ns / ((n + 1) * model.m), stop_step, 1e3 * t_stop,
              1e3 * (com(s.x) - com0), 1e3 * distance);
  for (int j = 0; j <= n; ++j) EXPECT_NEAR(s.v[j], 0.0, 1e-12) << "node " << j;
  EXPECT_NEAR(stop_step * dt, t_stop, 2.0 * dt);
  // Over the stopping step the body stays where the step began (the stick holds it there),
  // so the distance falls short of v0^2/(2a) by at most the last step's travel.
  EXPECT_NEAR(com(s.x) - com0, distance, 2.0 * decel * dt * dt);
  // The contacts settle into sticking within a few active-set steps, without moving.
  const std::vector<double> x_stop = s.x;
  int settle = 0;
  while (!std::all_of(s.mode.begin(), s.mode.end(), [](ContactState m) { return sticking(m); }) && settle < 5) {
    ASSERT_EQ(stepper.step(s, force, dt).outcome, StepResult::Outcome::accepted);
    ++settle;
  }
  EXPECT_LE(settle, 3);
  // Then it sticks for another second: at rest, no further motion, no event.
  for (int step = 0; step < 1000; ++step) {
    StepResult r = stepper.step(s, force, dt);
    ASSERT_EQ(r.outcome, StepResult::Outcome::accepted);
    ASSERT_FALSE(r.event) << "mode change at step " << step << " after the stop";
  }
  for (int j = 0; j <= n; ++j) {
    EXPECT_NEAR(s.x[j], x_stop[j], kNoMotion_m) << "node " << j;
    EXPECT_NEAR(s.v[j], 0.0, 1e-12) << "node " << j;
  }
  // A body stuck along its whole length is statically indeterminate: how N and T are
  // shared between the segments is the solver's choice (the stick compliance anchored where
  // each stick began), and a slip arrested at the end of a step locks in a little of it.
  // What is determinate: every contact inside its cone, and no net friction at rest.
  double net_friction = 0.0;
  for (int k = 0; k < n; ++k) {
    EXPECT_TRUE(sticking(s.mode[k])) << "segment " << k;
    EXPECT_LE(std::abs(s.T[k]), model.mu_s * s.N[k]) << "segment " << k;
    net_friction += 2.0 * s.T[k];
  }
  std::printf("[ measured ] at rest after the stop: net friction %.3e N\n", net_friction);
  EXPECT_NEAR(net_friction, 0.0, kIndeterminateRel * Ns);
}

}  // namespace
}  // namespace wormtune
