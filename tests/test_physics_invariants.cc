// Symmetries and invariants of the worm-in-a-pipe model (docs/model.md sections 1-2) that the
// discrete solver must keep: only friction moves the centre of mass; nothing moves without
// forces; a constant pipe is translation invariant; the model is mirror symmetric (x -> -x
// with the segment order reversed); and a run is deterministic bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <numbers>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/config_yaml.h"
#include "wormtune/model.h"
#include "wormtune/pipe.h"
#include "wormtune/simulate.h"
#include "wormtune/sine_controller.h"
#include "wormtune/stepper.h"

#include "paper_sine.h"

namespace wormtune {
namespace {

// Tolerances.
// Positions are ~1 m; a double resolves ~2e-16 m there, and a few thousand steps of
// round-off accumulate to ~1e-13: 1e-12 m is "equal up to round-off".
constexpr double kRoundoff_m = 1e-12;
// "Does not move": far below any physical displacement of the gait (mm per step) but well
// above round-off.
constexpr double kNoMotion_m = 1e-9;

double com(const std::vector<double>& x) {
  double sum = 0.0;
  for (double xi : x) sum += xi;
  return sum / static_cast<double>(x.size());
}

double momentum(const Model& model, const BodyState& s) {
  double p = 0.0;
  for (double v : s.v) p += model.m * v;
  return p;
}

Config short_trial(double duration) {
  Config c;
  c.sim.duration_s = duration;
  c.output.every_s = 0.01;
  return c;
}

// One step of the body, halving on failure the way simulate() does (two half steps).
void advance(Stepper& stepper, BodyState& s, std::span<const double> force, double dt, int depth = 0) {
  StepResult r = stepper.step(s, force, dt);
  if (r.outcome == StepResult::Outcome::accepted) return;
  ASSERT_LT(depth, 12) << "step failed even at dt = " << dt;
  advance(stepper, s, force, 0.5 * dt, depth + 1);
  advance(stepper, s, force, 0.5 * dt, depth + 1);
}

// ---------------------------------------------------------------------------------------
// Only friction moves the centre of mass.

TEST(PhysicsInvariants, FrictionlessWormUnderTheSineDoesNotMoveItsCentreOfMass) {
  // M COM'' = 2 sum T = 0 without friction (constant pipe, no load). The segments still
  // hit the wall and slide; the COM and the momentum must stay put.
  Config c = short_trial(3.0);
  c.friction.mu_static = c.friction.mu_kinetic = 0.0;
  const Model model(c);
  Stepper stepper(model);
  SineController controller(c.controller.sine, model.n);
  BodyState s = initial_state(model);
  const double com0 = com(s.x);
  std::vector<double> force(model.n);
  double worst_com = 0.0, worst_p = 0.0, peak_N = 0.0;
  int contacts = 0;
  for (int tick = 0; tick < 3000; ++tick) {
    ControlInput in;
    in.t = tick * 1e-3;
    controller.tick(in, force);
    advance(stepper, s, force, 1e-3);
    if (HasFatalFailure()) return;
    worst_com = std::max(worst_com, std::abs(com(s.x) - com0));
    worst_p = std::max(worst_p, std::abs(momentum(model, s)));
    for (int k = 0; k < model.n; ++k) {
      contacts += on_wall(s.mode[k]);
      peak_N = std::max(peak_N, s.N[k]);
    }
  }
  EXPECT_GT(contacts, 1000);  // the test is about a worm that does press on the wall
  EXPECT_GT(peak_N, 10.0);
  EXPECT_LT(worst_com, kNoMotion_m);
  // Momentum ~ M * (round-off velocity): 1e-12 kg m/s.
  EXPECT_LT(worst_p, 1e-12);
}

TEST(PhysicsInvariants, APipeTooWideToTouchIsNotAnErrorTheWormJustCannotMove) {
  // r = 50 mm > l0: even a fully compressed segment (height 2 l0 = 80 mm) cannot reach the
  // wall, so nothing pushes on the body and its centre of mass stays put (docs/model.md 3), over
  // the whole default trial: the default damper dissipates what the actuators put into the
  // free body (without one it tears, test_run_failures.cc).
  Config c;
  c.pipe.radius_m = 0.05;
  const wormtune::Run run = simulate(c);
  EXPECT_EQ(run.t_end, c.sim.duration_s);
  EXPECT_GT(run.ledger.damper_loss_J, 0.5 * run.ledger.actuator_work_J);
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  double worst_com = 0.0, worst_N = 0.0;
  for (double x : run.ticks.com) worst_com = std::max(worst_com, std::abs(x - run.ticks.com.front()));
  for (double N : run.ticks.mean_normal) worst_N = std::max(worst_N, N);
  std::printf("[ measured ] pipe too wide: COM moved %.3e m, largest N %.3e N\n", worst_com, worst_N);
  EXPECT_LT(worst_com, kNoMotion_m);
  EXPECT_EQ(worst_N, 0.0);
  EXPECT_EQ(run.ledger.slip_loss_J, 0.0);
}

TEST(PhysicsInvariants, WithZeroActuationNothingMovesAtAll) {
  // At the rest length S = 0, torsion 0, the body is off the wall (h(l0) = 69 mm < 76 mm):
  // every force is exactly zero, so every displacement is exactly zero.
  Config c = short_trial(2.0);
  c.controller.sine.amplitude_N = 0.0;
  c.controller.sine.offset_N = 0.0;
  const wormtune::Run run = simulate(c);
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  ASSERT_FALSE(run.series.empty());
  // Not bit-exact: the lengths j l0 - (j-1) l0 round to l0 +- 1 ulp, where S = K tan(...)
  // is ~1e-15 N, and Newton stops at 1e-12 l0; those round-off forces move nodes by
  // ~1e-15 m (measured 1.3e-15 m, 1.5e-27 J). "Nothing moves" means round-off only.
  const std::vector<double> x0 = run.series.front().x;
  double worst = 0.0, kinetic = 0.0;
  for (const Sample& sm : run.series) {
    for (std::size_t j = 0; j < x0.size(); ++j) worst = std::max(worst, std::abs(sm.x[j] - x0[j]));
    kinetic = std::max(kinetic, sm.kinetic_J);
    for (ContactState m : sm.state) EXPECT_EQ(m, ContactState::free);
  }
  EXPECT_LT(worst, kRoundoff_m);
  EXPECT_LT(kinetic, 1e-20);
  EXPECT_EQ(run.ledger.actuator_work_J, 0.0);  // F = 0 exactly
  EXPECT_LT(std::abs(run.ledger.slip_loss_J), 1e-30);
}

// ---------------------------------------------------------------------------------------
// Translation invariance of a constant pipe.

// Adjacent on-wall segments make the contact forces indeterminate; the solver resolves them
// with a stick compliance of 1e-10 m/N, so a 1e-20 m difference in round-off becomes ~1e-10 N
// of force, and that grows (about tenfold per second of gait, measured). Two runs that
// differ only by round-off therefore agree to ~1e-10 m over 3 s, not to 1e-12 m. 1e-8 m is
// still six orders below the gait's motion per step (~0.1 mm): any real asymmetry in the
// physics shows at mm.
constexpr double kIndeterminacy_m = 1e-8;

TEST(PhysicsInvariants, TranslatingTheStartInAConstantPipeShiftsEverythingByTheOffset) {
  constexpr double offset = 0.25;
  Config a = short_trial(3.0);
  Config b = a;
  b.body.start_m = offset;
  const wormtune::Run ra = simulate(a), rb = simulate(b);
  ASSERT_EQ(ra.status, RunStatus::ok) << ra.reason;
  ASSERT_EQ(rb.status, RunStatus::ok) << rb.reason;
  ASSERT_EQ(ra.series.size(), rb.series.size());
  ASSERT_GT(ra.ticks.com.back() - ra.ticks.com.front(), 0.1);  // it did crawl
  double worst = 0.0;
  for (std::size_t i = 0; i < ra.series.size(); ++i) {
    for (std::size_t j = 0; j < ra.series[i].x.size(); ++j)
      worst = std::max(worst, std::abs(rb.series[i].x[j] - ra.series[i].x[j] - offset));
    EXPECT_EQ(ra.series[i].state, rb.series[i].state) << "t = " << ra.series[i].t;
  }
  std::printf("[ measured ] translation by %g m: worst position mismatch %.3g m over 3 s\n", offset, worst);
  EXPECT_LT(worst, kIndeterminacy_m);
  // The energy terms do not know where the body is. They carry the position mismatch
  // above: the work of ~50 N actuators over heights that differ by ~1e-9 m, some 1e-8 of
  // the 6 J (measured 1.5e-9 and, after a round-off-level change of the secants, 1.1e-8).
  // Relative 1e-7; a term that depended on position would differ at 1e-3.
  EXPECT_NEAR(rb.ledger.slip_loss_J, ra.ledger.slip_loss_J, 1e-7 * ra.ledger.slip_loss_J);
  EXPECT_NEAR(rb.ledger.actuator_work_J, ra.ledger.actuator_work_J, 1e-7 * ra.ledger.actuator_work_J);
}

TEST(PhysicsInvariants, TranslationLeavesTheTrialMetricsUnchanged) {
  // Over a whole trial the round-off differences above eventually flip a knife-edge contact
  // choice (measured: at t = 4.2 s two adjacent on-wall segments swap which one sticks),
  // after which the runs differ by up to ~2 mm. The physics the study reports must not
  // care: COM travel and slip loss agree to 1% (measured ~0.2%).
  Config a = short_trial(10.0);
  a.pipe.length_m = 100.0;  // a long constant pipe: both runs last the full 10 s
  Config b = a;
  b.body.start_m = 0.25;
  const wormtune::Run ra = simulate(a), rb = simulate(b);
  ASSERT_EQ(ra.status, RunStatus::ok) << ra.reason;
  ASSERT_EQ(rb.status, RunStatus::ok) << rb.reason;
  const double da = ra.ticks.com.back() - ra.ticks.com.front();
  const double db = rb.ticks.com.back() - rb.ticks.com.front();
  std::printf("[ measured ] 10 s trial: COM travel %.6f vs %.6f m, slip %.6f vs %.6f J\n", da, db,
              ra.ledger.slip_loss_J, rb.ledger.slip_loss_J);
  EXPECT_GT(da, 1.0);
  EXPECT_NEAR(db, da, 0.01 * da);
  EXPECT_NEAR(rb.ledger.slip_loss_J, ra.ledger.slip_loss_J, 0.01 * ra.ledger.slip_loss_J);
}

// ---------------------------------------------------------------------------------------
// Mirror symmetry: x -> -x with node j <-> n-j and segment k <-> n-1-k.

TEST(PhysicsInvariants, ReversingTheWaveReversesTheDirectionOfTravel) {
  // Reversing the wave of eq. 6 gives the mirror image of the forward gait delayed by a
  // sixth of a cycle (F_{n+1-i} with w has the phase of F_i with -w plus w (n+1)/n = 13/6
  // cycles); only the amplitude ramp, which is not delayed, differs. So after the ramp the
  // mean speeds must be equal and opposite. Speed over [2, 8] s: the gait's speed varies
  // by +-3% from one 2 s window to the next, hence 5%.
  Config fwd = short_trial(8.0);
  fwd.pipe.length_m = 100.0;
  fwd.body.start_m = 2.0;  // room to crawl backward
  Config bwd = fwd;
  bwd.controller.sine.waves = -fwd.controller.sine.waves;
  const wormtune::Run rf = simulate(fwd), rb = simulate(bwd);
  ASSERT_EQ(rf.status, RunStatus::ok) << rf.reason;
  ASSERT_EQ(rb.status, RunStatus::ok) << rb.reason;
  auto speed = [](const wormtune::Run& r) {
    const std::size_t i0 = 1999, i1 = r.ticks.com.size() - 1;  // ticks.com[i] is at t = (i+1) ms
    return (r.ticks.com[i1] - r.ticks.com[i0]) / (r.ticks.t[i1] - r.ticks.t[i0]);
  };
  const double vf = speed(rf), vb = speed(rb);
  std::printf("[ measured ] speed after the ramp: waves +2 %.5f m/s, waves -2 %.5f m/s\n", vf, vb);
  EXPECT_GT(vf, 0.05);
  EXPECT_LT(vb, -0.05);
  EXPECT_NEAR(-vb, vf, 0.05 * vf);
}

TEST(PhysicsInvariants, AWormCrawlingBackwardStopsOnceItHasLeftThePipeWhole) {
  // The reversed wave from the pipe's entrance: the run ends when the head has crawled out
  // backward (x < 0), not at sim.duration_s in the void before the pipe.
  Config c;
  c.controller.sine.waves = -2;
  const wormtune::Run run = simulate(c);
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  std::printf("[ measured ] backward crawl out of the entrance: stopped at t = %.3f s\n", run.t_end);
  EXPECT_LT(run.t_end, 0.75 * c.sim.duration_s);
  EXPECT_LT(run.ticks.com.back(), -0.5 * c.body.segments * c.body.link_length_m + 0.05);
}

TEST(PhysicsInvariants, AWormStartingBeforeTheEntranceCrawlsIn) {
  // A body that starts partly before the pipe (head at -0.12 m) is not "out of the pipe":
  // it crawls forward into it.
  Config c;
  c.body.start_m = -0.6;
  c.sim.duration_s = 4.0;
  const wormtune::Run run = simulate(c);
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  EXPECT_EQ(run.t_end, c.sim.duration_s);
  EXPECT_GT(run.ticks.com.back() - run.ticks.com.front(), 0.2);
}

// Compares a run to its mirror image: x_j(t) - x_j(0) = -(x'_{n-j}(t) - x'_{n-j}(0)).
double mirror_mismatch(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  double worst = 0.0;
  const std::size_t n = a.front().size() - 1;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j <= n; ++j)
      worst = std::max(worst, std::abs((a[i][j] - a[0][j]) + (b[i][n - j] - b[0][n - j])));
  return worst;
}

// Mirrors a contact state: sliding forward <-> backward, impact counts as stick.
ContactState mirrored(ContactState m) {
  switch (m) {
    case ContactState::slide_forward: return ContactState::slide_backward;
    case ContactState::slide_backward: return ContactState::slide_forward;
    case ContactState::impact: return ContactState::stick;
    default: return m;
  }
}

TEST(PhysicsInvariants, HandMirroredForcePatternGivesTheMirroredMotion) {
  // The stepper driven directly: the original gets the paper's sine, the mirror gets the
  // same force values bit for bit with the segment order reversed (F'_k = F_{n-1-k}), and
  // starts as the mirror image x'_j = -x_{n-j}.
  //
  // The mirrored solve runs through different arithmetic (pivot order, sums), and where two
  // adjacent on-wall segments stop together (they move rigidly, so their slips are equal)
  // the active set sticks the lower-index one first, which in the mirror is the other one:
  // the pair's indeterminate forces then differ (measured: T by ~1.3 N, N by ~4 N between
  // the images at t = 2.12 s) while the motion agrees to ~1e-10 m. Hence the position
  // tolerance kIndeterminacy_m and a small allowance of mirrored-mode mismatches.
  Config c = short_trial(3.0);
  const Model model(c);
  const int n = model.n;
  Stepper sa(model), sb(model);
  BodyState a = initial_state(model), b = initial_state(model);
  for (int j = 0; j <= n; ++j) b.x[j] = -a.x[n - j];
  std::vector<double> fa(n), fb(n);
  std::vector<std::vector<double>> xa{a.x}, xb{b.x};
  long mismatched = 0, contacts = 0;
  for (int tick = 0; tick < 3000; ++tick) {
    for (int k = 0; k < n; ++k) fa[k] = paper_sine(c.controller.sine, n, tick * 1e-3, k);
    for (int k = 0; k < n; ++k) fb[k] = fa[n - 1 - k];
    advance(sa, a, fa, 1e-3);
    advance(sb, b, fb, 1e-3);
    if (HasFatalFailure()) return;
    xa.push_back(a.x);
    xb.push_back(b.x);
    for (int k = 0; k < n; ++k) {
      contacts += on_wall(a.mode[k]);
      mismatched += mirrored(a.mode[k]) != mirrored(mirrored(b.mode[n - 1 - k]));
    }
  }
  const double worst = mirror_mismatch(xa, xb);
  std::printf("[ measured ] hand mirror: worst %.3g m over 3 s, %ld of %ld contact-steps with unmirrored modes\n",
              worst, mismatched, contacts);
  EXPECT_GT(com(a.x) - com(xa.front()), 0.1);
  EXPECT_GT(contacts, 1000);
  EXPECT_LT(worst, kIndeterminacy_m);
  EXPECT_LT(mismatched, contacts / 100);
}

TEST(PhysicsInvariants, SineWithReversedWaveIsTheExactMirrorWhenThePhasesLineUp) {
  // Through the controller API: segment n+1-i of the wave w has phase 2 pi (f t + w (n+1)/n
  // - w i/n), which is segment i of the wave -w when w (n+1)/n is a whole number of cycles.
  // With n = 12, w = 12/13 that holds, and a uniform body is its own mirror image, so the
  // run with -w must be the mirror of the run with w (the sine's argument rounds
  // differently, ~1e-15 N; the same indeterminacy tolerance as above).
  Config a = short_trial(3.0);
  a.pipe.length_m = 100.0;
  a.body.start_m = 2.0;  // room to crawl backward
  a.controller.sine.waves = 12.0 / 13.0;
  a.output.every_s = 1e-3;
  Config b = a;
  b.controller.sine.waves = -a.controller.sine.waves;
  const wormtune::Run ra = simulate(a), rb = simulate(b);
  ASSERT_EQ(ra.status, RunStatus::ok) << ra.reason;
  ASSERT_EQ(rb.status, RunStatus::ok) << rb.reason;
  ASSERT_EQ(ra.series.size(), rb.series.size());
  std::vector<std::vector<double>> xa, xb;
  long mismatched = 0, contacts = 0;
  for (std::size_t i = 0; i < ra.series.size(); ++i) {
    xa.push_back(ra.series[i].x);
    xb.push_back(rb.series[i].x);
    for (int k = 0; k < 12; ++k) {
      contacts += on_wall(ra.series[i].state[k]);
      mismatched += mirrored(mirrored(ra.series[i].state[k])) != mirrored(rb.series[i].state[11 - k]);
    }
  }
  const double worst = mirror_mismatch(xa, xb);
  std::printf("[ measured ] sine mirror (w = +-12/13): worst %.3g m over 3 s, %ld of %ld mode mismatches\n", worst,
              mismatched, contacts);
  EXPECT_GT(std::abs(ra.ticks.com.back() - ra.ticks.com.front()), 0.1);
  EXPECT_LT(worst, kIndeterminacy_m);
  EXPECT_LT(mismatched, contacts / 100);
}

// ---------------------------------------------------------------------------------------
// Determinism.

TEST(PhysicsInvariants, TwoRunsOfTheSameConfigAreBitIdentical) {
  Config c = short_trial(6.0);
  c.pipe = paper_narrowing_pipe();
  c.body.start_m = 0.25;  // reach the narrowing within the trial (clear of its wall at t = 0)
  ASSERT_NO_THROW(validate(c, "this test"));
  const wormtune::Run r1 = simulate(c), r2 = simulate(c);
  ASSERT_EQ(r1.status, RunStatus::ok) << r1.reason;
  ASSERT_EQ(r1.ticks.com.size(), r2.ticks.com.size());
  EXPECT_EQ(std::memcmp(r1.ticks.com.data(), r2.ticks.com.data(), r1.ticks.com.size() * sizeof(double)), 0);
  ASSERT_EQ(r1.ticks.mean_normal.size(), r2.ticks.mean_normal.size());
  EXPECT_EQ(std::memcmp(r1.ticks.mean_normal.data(), r2.ticks.mean_normal.data(),
                        r1.ticks.mean_normal.size() * sizeof(double)),
            0);
  // EnergyLedger is nine doubles: compare the bytes.
  EXPECT_EQ(std::memcmp(&r1.ledger, &r2.ledger, sizeof(EnergyLedger)), 0);
  EXPECT_EQ(r1.stats.steps, r2.stats.steps);
  EXPECT_EQ(r1.stats.halvings, r2.stats.halvings);
  EXPECT_EQ(r1.stats.newton_iterations, r2.stats.newton_iterations);
}

}  // namespace
}  // namespace wormtune
