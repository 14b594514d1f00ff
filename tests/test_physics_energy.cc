// Energy tests (docs/model.md sections 1 and 5): the ledger W = L + dE + D closes on full trials;
// the discrete-gradient step conserves the energy of a free body exactly; slip loss and
// distance converge with the step; the scheme's own dissipation D vanishes with the step;
// and the contact laws hold at every step of a narrowing-pipe run, checked independently.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/config_yaml.h"
#include "wormtune/metrics.h"
#include "wormtune/model.h"
#include "wormtune/pipe.h"
#include "wormtune/simulate.h"
#include "wormtune/sine_controller.h"
#include "wormtune/stepper.h"

namespace wormtune {
namespace {

// Closed-form body energies (docs/model.md 1), written out independently of the library.
constexpr double l0 = 0.040, K = 13.0;
double height(double l) { return 2.0 * std::sqrt(l0 * l0 - 0.25 * l * l); }
double spring_energy(double l) {
  return -(2.0 * K * l0 / std::numbers::pi) * std::log(std::cos(0.5 * std::numbers::pi * (l - l0) / l0));
}
double body_energy(const Model& model, const BodyState& s) {
  double e = 0.0;
  for (int k = 0; k < model.n; ++k) e += spring_energy(s.x[k + 1] - s.x[k]);
  for (int k = 0; k + 1 < model.n; ++k) {
    double theta = std::acos((s.x[k + 2] - s.x[k + 1]) / (2 * l0)) - std::acos((s.x[k + 1] - s.x[k]) / (2 * l0));
    e += 0.5 * model.k_torsion * theta * theta;
  }
  for (double v : s.v) e += 0.5 * model.m * v * v;
  return e;
}

// The ledger sums ~1e4 step terms of ~1e-3 J each exactly as computed; its residual is
// round-off plus the work of Newton's last momentum residuals, ~1e-12 of the actuator
// work. 1e-8 (the brief's bound) leaves a wide margin while any missing or double-booked
// term (>= 1e-6 of W in practice) fails it.
constexpr double kLedgerRel = 1e-8;
// Newton's stop (1e-12 l0, or its prediction that the next correction is far inside that):
// steps accepted 1000x less converged leave 5e-10..1e-9 of W here (measured, tol_x loosened).
constexpr double kNewtonLedgerRel = 1e-10;

Config trial(bool narrowing, double duration, double dt) {
  Config c;
  if (narrowing) c.pipe = paper_narrowing_pipe();
  c.sim.duration_s = duration;
  c.sim.dt_max_s = dt;
  c.sim.control_dt_s = 1e-3;
  c.sim.event_dt_s = dt;
  c.output.every_s = 0.1;
  return c;
}

// Full trials (14 s or until the head leaves the 1.6 m pipe), run once for the suite.
class FullTrial : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    straight_ = new wormtune::Run(simulate(trial(false, 14.0, 1e-3)));
    narrowing_ = new wormtune::Run(simulate(trial(true, 14.0, 1e-3)));
  }
  static void TearDownTestSuite() {
    delete straight_;
    delete narrowing_;
  }
  static void expect_ledger_closes(const wormtune::Run& r, const char* name) {
    ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
    const EnergyLedger& L = r.ledger;
    std::printf("[ measured ] %s: t_end %.3f s, W %.4f J, slip %.4f, impact %.4f, numerical %.3e, stored %.4f, "
                "residual %.3e J (%.2e of W)\n",
                name, r.t_end, L.actuator_work_J, L.slip_loss_J, L.impact_loss_J, L.numerical_dissipation_J,
                L.stored_change_J(), L.residual_J(), L.residual_J() / L.actuator_work_J);
    EXPECT_GT(r.t_end, 5.0);  // a real trial, not an early stop
    EXPECT_GT(L.actuator_work_J, 1.0);
    EXPECT_LT(std::abs(L.residual_J()), kLedgerRel * L.actuator_work_J);
    EXPECT_LT(std::abs(L.residual_J()), kNewtonLedgerRel * L.actuator_work_J);
    // Every loss is a loss. Round-off of a zero term may come out at -1e-15 J.
    EXPECT_GT(L.slip_loss_J, 0.0);
    EXPECT_GE(L.impact_loss_J, -1e-12);
    EXPECT_GE(L.damper_loss_J, 0.0);
    EXPECT_GE(L.numerical_dissipation_J, -1e-12);
    // The scheme's own dissipation is a small share of the slip loss the study measures.
    EXPECT_LT(L.numerical_dissipation_J, 1e-2 * L.slip_loss_J);
  }
  static wormtune::Run* straight_;
  static wormtune::Run* narrowing_;
};
wormtune::Run* FullTrial::straight_ = nullptr;
wormtune::Run* FullTrial::narrowing_ = nullptr;

TEST_F(FullTrial, LedgerClosesInTheStraightPipe) { expect_ledger_closes(*straight_, "straight"); }

TEST_F(FullTrial, LedgerClosesInTheNarrowingPipe) { expect_ledger_closes(*narrowing_, "narrowing"); }

// series.csv carries every ledger term, so that the identity can be checked at each row:
// work in = change of the stored energies (evaluated afresh at the sample) + the losses.
TEST_F(FullTrial, TheTimeSeriesClosesTheLedgerAtEveryRow) {
  const auto& series = narrowing_->series;
  ASSERT_GT(series.size(), 50u);
  const Sample& first = series.front();
  const auto stored = [](const Sample& s) { return s.kinetic_J + s.spring_J + s.torsion_J; };
  double worst = 0.0;
  for (const Sample& s : series) {
    const EnergyLedger& e = s.ledger;
    const double residual = e.actuator_work_J + e.external_work_J - (stored(s) - stored(first)) - e.slip_loss_J -
                            e.impact_loss_J - e.damper_loss_J - e.numerical_dissipation_J;
    worst = std::max(worst, std::abs(residual));
  }
  const EnergyLedger& end = series.back().ledger;
  std::printf("[ measured ] worst row residual %.3e J of W %.3f J\n", worst, end.actuator_work_J);
  EXPECT_GT(end.slip_loss_J, 1.0);
  EXPECT_GT(end.impact_loss_J, 0.0);
  EXPECT_LT(worst, kLedgerRel * end.actuator_work_J);
}

TEST_F(FullTrial, ComplementarityHoldsOverTheNarrowingTrial) {
  const wormtune::Run& r = *narrowing_;
  ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
  std::printf("[ measured ] narrowing: worst complementarity %.3e (tolerance %.0e), %ld steps, %ld halvings\n",
              r.stats.worst_complementarity, Stepper::complementarity_tolerance, r.stats.steps, r.stats.halvings);
  EXPECT_LT(r.stats.worst_complementarity, Stepper::complementarity_tolerance);
  // The head did pass the narrowing: the contact laws were tested on the sloped walls.
  EXPECT_GT(r.ticks.com.back(), 1.016);
}

// ---------------------------------------------------------------------------------------
// The discrete gradient conserves energy.

// Off the wall at rest, with unequal lengths (35 and 45 mm in turn) that excite the
// springs and the torsion.
BodyState ringing_free_body(const Model& model) {
  BodyState s = initial_state(model);
  for (int j = 1; j <= model.n; ++j) s.x[j] = s.x[j - 1] + (j % 2 ? 0.035 : 0.045);
  return s;
}

TEST(PhysicsEnergy, FreeBodyConservesEnergyExactly) {
  // Off the wall, unforced, undamped: the implicit-midpoint discrete-gradient step must
  // conserve spring + torsion + kinetic energy up to round-off (backward Euler would lose
  // a large fraction in 5 s). Unequal initial lengths excite the springs and the torsion.
  // Energy recomputed from the state with the closed-form laws; 1e-10 relative: Newton
  // stops at 1e-12 l0 per step, which bounds the energy error per step to ~1e-13.
  Config c;
  c.body.damping_Ns_per_m = 0.0;
  const Model model(c);
  Stepper stepper(model);
  BodyState s = ringing_free_body(model);
  const std::vector<double> force(model.n, 0.0);
  const double E0 = body_energy(model, s);
  double com0 = 0.0;
  for (double x : s.x) com0 += x / (model.n + 1);
  double worst = 0.0, numerical = 0.0, ledger = 0.0;
  for (int step = 0; step < 5000; ++step) {
    StepResult r = stepper.step(s, force, 1e-3);
    ASSERT_EQ(r.outcome, StepResult::Outcome::accepted) << "step " << step;
    for (int k = 0; k < model.n; ++k) ASSERT_EQ(s.mode[k], ContactState::free) << "touched the wall";
    worst = std::max(worst, std::abs(body_energy(model, s) - E0));
    numerical += r.energy.numerical;
    ledger += r.energy.spring + r.energy.torsion + r.energy.kinetic;
  }
  double com = 0.0;
  for (double x : s.x) com += x / (model.n + 1);
  std::printf("[ measured ] free body: E0 %.6f J, worst |E - E0| %.3e J over 5 s\n", E0, worst);
  EXPECT_GT(E0, 0.01);
  EXPECT_LT(worst, 1e-10 * E0);
  EXPECT_LT(std::abs(ledger), 1e-10 * E0);
  EXPECT_EQ(numerical, 0.0);  // no contact, no projection
  EXPECT_NEAR(com, com0, 1e-12);
}

TEST(PhysicsEnergy, FreeBodyLosesToTheDamperWhatItsEnergyLosesAndNoMore) {
  // The same free body with the default damper: the energy, recomputed from the state,
  // falls by exactly the damper's booked loss c (dl)^2/dt per step and segment, which is
  // therefore the work of the damper force the step applies; and it falls steadily.
  Config c;
  ASSERT_EQ(c.body.damping_Ns_per_m, 0.1);
  const Model model(c);
  Stepper stepper(model);
  BodyState s = ringing_free_body(model);
  const std::vector<double> force(model.n, 0.0);
  const double E0 = body_energy(model, s);
  double damper = 0.0, worst = 0.0, previous = E0;
  bool monotone = true;
  for (int step = 0; step < 5000; ++step) {
    StepResult r = stepper.step(s, force, 1e-3);
    ASSERT_EQ(r.outcome, StepResult::Outcome::accepted) << "step " << step;
    damper += r.energy.damper;
    const double E = body_energy(model, s);
    worst = std::max(worst, std::abs(E - (E0 - damper)));
    monotone = monotone && E <= previous + 1e-12 * E0;
    previous = E;
  }
  std::printf("[ measured ] damped free body: E0 %.6f J, damper loss %.6f J over 5 s, worst |E - (E0 - D)| %.3e J\n",
              E0, damper, worst);
  EXPECT_GT(damper, 0.05 * E0);  // a loss that matters, not round-off
  EXPECT_LT(damper, E0);
  EXPECT_LT(worst, 1e-10 * E0);
  EXPECT_TRUE(monotone);
}

// ---------------------------------------------------------------------------------------
// Convergence with the step.

// What the smooth part of the scheme may dissipate: round-off against the actuator work.
constexpr double kNegligibleRel = 1e-8;

struct StepPair {
  wormtune::Run coarse, fine;
  double coarse_speed, fine_speed;  // COM speed after the ramp (summary.json's speed_mps)
};

StepPair run_pair(bool narrowing) {
  Config coarse = trial(narrowing, 5.0, 1e-3), fine = trial(narrowing, 5.0, 2.5e-4);
  // The head enters the narrowing at once; the body starts clear of the wall (config
  // validation's rule, which a Config built in code bypasses: from 0.3 m the head segment
  // started 0.2 mm inside the wall and was shot out).
  if (narrowing) coarse.body.start_m = fine.body.start_m = 0.25;
  validate(coarse, "run_pair");  // throws (and fails the test) on an invalid setup
  StepPair pair{simulate(coarse), simulate(fine), 0.0, 0.0};
  pair.coarse_speed = summarize(Model(coarse), coarse, pair.coarse).speed_mps.value_or(0.0);
  pair.fine_speed = summarize(Model(fine), fine, pair.fine).speed_mps.value_or(0.0);
  return pair;
}

void expect_converged(const StepPair& p, const char* name) {
  ASSERT_EQ(p.coarse.status, RunStatus::ok) << p.coarse.reason;
  ASSERT_EQ(p.fine.status, RunStatus::ok) << p.fine.reason;
  const double dc = p.coarse.ticks.com.back() - p.coarse.ticks.com.front();
  const double df = p.fine.ticks.com.back() - p.fine.ticks.com.front();
  const EnergyLedger &a = p.coarse.ledger, &b = p.fine.ledger;
  std::printf("[ measured ] %s, 5 s, dt 1 ms vs 0.25 ms: COM %.5f vs %.5f m, speed after the ramp %.5f vs "
              "%.5f m/s, slip %.5f vs %.5f J, numerical %.3e vs %.3e J, impact %.4f vs %.4f J\n",
              name, dc, df, p.coarse_speed, p.fine_speed, a.slip_loss_J, b.slip_loss_J, a.numerical_dissipation_J,
              b.numerical_dissipation_J, a.impact_loss_J, b.impact_loss_J);
  // 5%: the brief's bound for the quantities the study reports (measured <= 1.2%).
  EXPECT_NEAR(dc, df, 0.05 * df);
  ASSERT_GT(p.fine_speed, 0.05) << "the worm did not crawl: nothing tested";
  EXPECT_NEAR(p.coarse_speed, p.fine_speed, 0.05 * p.fine_speed);
  EXPECT_NEAR(a.slip_loss_J, b.slip_loss_J, 0.05 * b.slip_loss_J);
  EXPECT_LT(std::abs(a.residual_J()), kLedgerRel * a.actuator_work_J);
  EXPECT_LT(std::abs(b.residual_J()), kLedgerRel * b.actuator_work_J);
  // The smooth part of the scheme conserves energy (discrete gradients): what it removes
  // away from contact events is round-off. The losses at contact events (booked as impact)
  // converge, and so does the total dissipation.
  EXPECT_LT(std::abs(a.numerical_dissipation_J), kNegligibleRel * a.actuator_work_J);
  EXPECT_LT(std::abs(b.numerical_dissipation_J), kNegligibleRel * b.actuator_work_J);
  // Impact losses scatter with the trajectory (narrowing, 5 s, dt from 1 ms to 62.5 us:
  // 0.275 to 0.326 J, no trend), so 25%; they are a few per cent of the total.
  EXPECT_NEAR(a.impact_loss_J, b.impact_loss_J, 0.25 * b.impact_loss_J);
  const double total_a = a.slip_loss_J + a.impact_loss_J + a.numerical_dissipation_J;
  const double total_b = b.slip_loss_J + b.impact_loss_J + b.numerical_dissipation_J;
  EXPECT_NEAR(total_a, total_b, 0.05 * total_b);
}

TEST(PhysicsEnergy, StraightPipeConvergesWithTheStep) { expect_converged(run_pair(false), "straight"); }

TEST(PhysicsEnergy, NarrowingPipeConvergesWithTheStep) { expect_converged(run_pair(true), "narrowing"); }

// The event losses (velocity jumps at mode changes, booked as impact) split by cause, from
// the stepper driven at a fixed step under the paper's sine (as simulate() with event_dt =
// dt_max). `smooth` sums the steps in which no segment reached the wall: there the jumps
// are slips stopped or started by friction within a step, a localisation error that must
// fall with the step (each stop leaves ~ m (a dt)^2). `with_new_contacts` sums the steps
// with a new contact: real inelastic impacts, which do not vanish.
struct Dissipation {
  double smooth = 0.0, with_new_contacts = 0.0;
};

// The default worm in the straight pipe under the paper's sine, stepped by hand so that a
// test can look at every step (the controller acts every 1 ms).
// The paper's narrowing pipe with the body starting 0.25 m in, on its approach.
Config narrowing_from_its_approach(double duration) {
  Config c = trial(true, duration, 1e-3);
  c.body.start_m = 0.25;
  return c;
}

struct SineDrive {
  explicit SineDrive(Config config = {}) : c(std::move(config)) {}
  Config c;
  Model model{c};
  Stepper stepper{model};
  SineController controller{c.controller.sine, model.n};
  BodyState s = initial_state(model);
  std::vector<double> force = std::vector<double>(model.n);
  void tick(int t) {
    ControlInput in;
    in.t = t * 1e-3;
    controller.tick(in, force);
  }
};

Dissipation split_dissipation(double dt) {
  SineDrive w;
  const Model& model = w.model;
  BodyState& s = w.s;
  std::vector<ContactState> before(model.n);
  Dissipation d;
  const int per_tick = static_cast<int>(std::lround(1e-3 / dt));
  for (int tick = 0; tick < 5000; ++tick) {
    w.tick(tick);
    for (int q = 0; q < per_tick; ++q) {
      before = s.mode;
      StepResult r = w.stepper.step(s, w.force, dt);
      EXPECT_EQ(r.outcome, StepResult::Outcome::accepted) << "t = " << tick * 1e-3;
      if (r.outcome != StepResult::Outcome::accepted) return d;
      bool fresh = false;
      for (int k = 0; k < model.n; ++k) fresh = fresh || (!on_wall(before[k]) && on_wall(s.mode[k]));
      (fresh ? d.with_new_contacts : d.smooth) += r.energy.impact;
    }
  }
  return d;
}

TEST(PhysicsEnergy, EventLossesAwayFromImpactsVanishWithTheStep) {
  const Dissipation coarse = split_dissipation(1e-3), fine = split_dissipation(2.5e-4);
  std::printf("[ measured ] event losses over 5 s, 1 ms vs 0.25 ms: steps without new contacts "
              "%.3e vs %.3e J, steps with new contacts %.3e vs %.3e J\n",
              coarse.smooth, fine.smooth, coarse.with_new_contacts, fine.with_new_contacts);
  EXPECT_GT(coarse.smooth, 0.0);
  // First order would be 4x for a 4x smaller step; 2x allows for the events' spread.
  EXPECT_LT(fine.smooth, coarse.smooth / 2.0);
  // Real impacts stay: within 25% of each other.
  EXPECT_NEAR(fine.with_new_contacts, coarse.with_new_contacts, 0.25 * coarse.with_new_contacts);
}

TEST(PhysicsEnergy, ArrestOfASlidingNeighbourByANewContactIsBookedAsImpact) {
  // Minimal state: segment 1 slides backward on the wall at 4 cm/s; segment 0, off the wall
  // and shortening, lands in the middle of the step while its contact point moves forward
  // (the paper's rule makes it slide). Both lengths are then held, so the two contact points
  // move together: the impact arrests segment 1, which sticks. All the kinetic energy the
  // step's projection removes is due to the impact; the scheme's own share (numerical) is
  // O(dt^2) and must be negligible. Measured at dt = 1 ms: numerical 1.60e-4 J
  // (= 2 m v^2/2 of segment 1's nodes at 4 cm/s), impact 3.37e-4 J: the arrest of the
  // persisting contact is booked as numerical dissipation, so D does not vanish with dt.
  const double r = 0.038, lc = 2.0 * std::sqrt(l0 * l0 - r * r), dt = 1e-3;
  const double v_slide = -0.04, ldot = -0.2;
  Config c;
  c.body.segments = 3;
  const Model model(c);
  Stepper stepper(model);
  BodyState s = initial_state(model);
  const double l_start = lc - ldot * 0.5 * dt;  // reaches lc half-way through the step
  s.x = {0.0, l_start, l_start + lc, l_start + lc + l0};
  s.v = {v_slide - ldot, v_slide, v_slide, v_slide};
  s.mode = {ContactState::free, ContactState::slide_backward, ContactState::free};
  s.N = {0.0, 15.0, 0.0};
  const std::vector<double> force = {0.0, -41.47, 0.0};
  StepResult res = stepper.step(s, force, dt);
  ASSERT_EQ(res.outcome, StepResult::Outcome::accepted);
  ASSERT_TRUE(on_wall(s.mode[0]));  // the impact happened
  const double removed = res.energy.numerical + res.energy.impact;
  std::printf("[ measured ] landing next to a slide: modes %d%d%d, numerical %.3e J, impact %.3e J\n",
              static_cast<int>(s.mode[0]), static_cast<int>(s.mode[1]), static_cast<int>(s.mode[2]),
              res.energy.numerical, res.energy.impact);
  EXPECT_GT(removed, 1e-4);
  EXPECT_LT(res.energy.numerical, 1e-3 * removed);

  BodyState control = initial_state(model);
  control.x = {0.0, 0.036, 0.036 + lc, 0.036 + lc + l0};  // segment 0 well off the wall
  std::fill(control.v.begin(), control.v.end(), v_slide);
  control.mode = {ContactState::free, ContactState::slide_backward, ContactState::free};
  control.N = {0.0, 15.0, 0.0};
  Stepper stepper2(model);
  const std::vector<double> press = {0.0, -60.0, 0.0};  // keeps segment 1 on the wall here
  StepResult res2 = stepper2.step(control, press, dt);
  ASSERT_EQ(res2.outcome, StepResult::Outcome::accepted);
  EXPECT_EQ(control.mode[1], ContactState::slide_backward);
  EXPECT_LT(std::abs(res2.energy.numerical), 1e-12);
}

// ---------------------------------------------------------------------------------------
// The contact laws at every step, checked independently of the solver's own residual.

// One step of dt, halving on failure as simulate() does; returns whether one step did it.
bool advance(Stepper& stepper, BodyState& s, std::span<const double> force, double dt, int depth = 0) {
  if (stepper.step(s, force, dt).outcome == StepResult::Outcome::accepted) return true;
  EXPECT_LT(depth, 12) << "step failed even at dt = " << dt;
  if (depth >= 12) return false;
  advance(stepper, s, force, 0.5 * dt, depth + 1);
  advance(stepper, s, force, 0.5 * dt, depth + 1);
  return false;
}

TEST(PhysicsContactLaws, EveryStepOfANarrowingRunSatisfiesSignoriniAndCoulomb) {
  SineDrive w(narrowing_from_its_approach(6.0));  // the converging and most of the diverging part
  ASSERT_NO_THROW(validate(w.c, "this test"));
  const Model& model = w.model;
  BodyState& s = w.s;
  const Pipe& pipe = model.pipe;
  // Gaps in l0 (the solver closes them to ~1e-12 l0); forces relative to K as the solver's
  // complementarity_tolerance; the stick compliance lets a contact point give by 1e-10 m/N.
  const double gap_tol = Stepper::complementarity_tolerance * l0;
  const double force_tol = Stepper::complementarity_tolerance * K;
  long checked[5] = {0, 0, 0, 0, 0}, halved = 0;
  double max_slope = 0.0;
  for (int tick = 0; tick < 6000; ++tick) {
    w.tick(tick);
    const double t = tick * 1e-3;
    const BodyState s0 = s;
    const bool single = advance(w.stepper, s, w.force, 1e-3);
    if (HasFatalFailure()) return;
    halved += !single;
    for (int k = 0; k < model.n; ++k) {
      const double l = s.x[k + 1] - s.x[k];
      const double xbar = 0.5 * (s.x[k] + s.x[k + 1]), xbar0 = 0.5 * (s0.x[k] + s0.x[k + 1]);
      const double gap = 2.0 * pipe.radius(xbar) - height(l);
      const double cone = std::sqrt(1.0 + std::pow(pipe.slope(xbar0), 2));
      const ContactState m = s.mode[k];
      ++checked[static_cast<int>(m)];
      SCOPED_TRACE(::testing::Message() << "t = " << t << ", segment " << k << ", mode " << static_cast<int>(m));
      if (!on_wall(m)) {
        ASSERT_GE(gap, -gap_tol);
        continue;
      }
      max_slope = std::max(max_slope, std::abs(pipe.slope(xbar)));
      ASSERT_NEAR(gap, 0.0, gap_tol);
      ASSERT_GE(s.N[k], -force_tol);
      if (m == ContactState::stick) {  // an established stick: inside the static cone, held
        ASSERT_LE(std::abs(s.T[k]), model.mu_s * cone * s.N[k] + force_tol);
        ASSERT_NEAR(xbar, s.anchor[k], 1e-10 * std::abs(s.T[k]) + 1e-12);
      } else if (m == ContactState::impact) {  // a new stick: held where it began
        ASSERT_NEAR(xbar, s.anchor[k], 1e-10 * std::abs(s.T[k]) + 1e-12);
      } else if (single) {  // sliding: kinetic friction against the slip, and the slip has that sign
        // (after halved steps xbar0 is not the last step's start, which the cone factor uses)
        const double sigma = m == ContactState::slide_forward ? 1.0 : -1.0;
        ASSERT_NEAR(s.T[k], -sigma * model.mu_k_forward * cone * s.N[k], 1e-12 * s.N[k] + 1e-15);
        ASSERT_GE(sigma * (xbar - xbar0), 0.0);
      }
    }
  }
  std::printf("[ measured ] narrowing run: segment-steps free %ld, stick %ld, impact %ld, slide back %ld, "
              "slide fwd %ld; steepest wall in contact |r'| = %.3f; %ld ticks halved\n",
              checked[0], checked[1], checked[2], checked[3], checked[4], max_slope, halved);
  for (long count : checked) EXPECT_GT(count, 0);  // every mode was exercised (impact lasts one step)
  EXPECT_GT(checked[1] + checked[3] + checked[4], 10000);
  EXPECT_GT(max_slope, 0.08);                        // on the sloped walls too
}

// The values a step leaves for the ledger and for the next step's start are the laws at
// the committed positions: carried there from Newton's last iterate by Taylor series, they
// agree with a fresh evaluation within its own round-off (measured 5e-15 of each law's
// scale; a series missing its linear term would be off by ~1e-8 of K l0; the quadratic term
// matters only for last corrections near the series' bound, larger than seen here).
TEST(PhysicsEnergy, EndOfStepValuesAreTheLawsAtTheCommittedPositions) {
  SineDrive w(narrowing_from_its_approach(3.0));
  ASSERT_NO_THROW(validate(w.c, "this test"));
  double worst = 0.0;
  long carried = 0, segment_steps = 0;
  for (int tick = 0; tick < 3000; ++tick) {
    w.tick(tick);
    const StepResult r = w.stepper.step(w.s, w.force, 1e-3);
    ASSERT_EQ(r.outcome, StepResult::Outcome::accepted) << "t = " << tick * 1e-3;
    const Stepper::EndValuesCheck check = w.stepper.end_values_check();
    worst = std::max(worst, check.worst);
    carried += check.carried;
    segment_steps += w.model.n;
  }
  std::printf("[ measured ] end-of-step values: worst %.2e of each law's scale; %ld of %ld carried\n",
              worst, carried, segment_steps);
  EXPECT_LE(worst, 1e-14);
  EXPECT_GT(carried, segment_steps * 9 / 10);  // the series, not the fallback, is what is tested
}

TEST(PhysicsContactLaws, FreeSegmentsCarryExactlyNoContactForce) {
  // docs/model.md 2: a free segment has N = T = 0, and consumers test contact as N != 0 (the
  // metrics' mean nonzero normal force). Before commit 0606e03 the Newton solve left
  // round-off values (|N|, |T| up to ~3e-24 N, either sign) on about half of the free
  // segment-steps, and the paper trial's "mean nonzero normal force" came out 5.5 N instead
  // of 20.9 N (55407 ticks counted instead of 14480). Exact zero, so a regression shows.
  SineDrive w;
  const BodyState& s = w.s;
  long free_steps = 0, nonzero = 0;
  for (int tick = 0; tick < 3000; ++tick) {
    w.tick(tick);
    ASSERT_EQ(w.stepper.step(w.s, w.force, 1e-3).outcome, StepResult::Outcome::accepted);
    for (int k = 0; k < w.model.n; ++k) {
      if (on_wall(s.mode[k])) continue;
      ++free_steps;
      nonzero += (s.N[k] != 0.0 || s.T[k] != 0.0);
    }
  }
  std::printf("[ measured ] %ld of %ld free segment-steps carry a nonzero N or T\n", nonzero, free_steps);
  EXPECT_GT(free_steps, 1000);
  EXPECT_EQ(nonzero, 0);
}

// Positive actuator work (not a ledger term) against what it must be. A free body (a pipe
// too wide to touch) under a constant force, overdamped (at 50 N s/m a segment still
// overshoots by a hair: 0.1% of the work comes back): every segment lengthens
// monotonically from rest, so every step's work has one sign and the positive work is the
// net work, to round-off. Undamped, the same force makes the segments ring: the springs
// push back on the actuators on half of each swing, so the positive work exceeds the net.
TEST(PhysicsEnergy, PositiveActuatorWorkIsTheNetWorkWhenNoActuatorEverAbsorbs) {
  auto constant_force = [](double damping) {
    Config c;
    c.pipe.radius_m = 0.05;
    c.controller.sine = {.amplitude_N = 0.0, .offset_N = 5.0, .clip_N = 50.0, .ramp_s = 0.0};
    c.body.damping_Ns_per_m = damping;
    c.sim.duration_s = 2.0;
    return simulate(c);
  };
  const wormtune::Run overdamped = constant_force(200.0), ringing = constant_force(0.0);
  ASSERT_EQ(overdamped.status, RunStatus::ok) << overdamped.reason;
  ASSERT_EQ(ringing.status, RunStatus::ok) << ringing.reason;
  const EnergyLedger &o = overdamped.ledger, &r = ringing.ledger;
  std::printf("[ measured ] overdamped: W %.6e J, W+ %.6e J; ringing: W %.6e J, W+ %.6e J\n",
              o.actuator_work_J, o.actuator_positive_work_J, r.actuator_work_J, r.actuator_positive_work_J);
  EXPECT_GT(o.actuator_work_J, 1e-4);
  EXPECT_NEAR(o.actuator_positive_work_J, o.actuator_work_J, 1e-12 * o.actuator_work_J);
  EXPECT_GT(r.actuator_positive_work_J, 1.5 * r.actuator_work_J);
}

}  // namespace
}  // namespace wormtune
