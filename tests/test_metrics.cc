// summarize() on hand-made runs whose metrics are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>

#include "wormtune/metrics.h"

namespace wormtune {
namespace {

constexpr double kDt = 1e-3;        // control period of the hand-made traces
constexpr double kMass = 13 * 0.1;  // (n + 1) m for the default body
constexpr double kRelTol = 1e-9;    // rounding of least squares over thousands of ticks

// Per-tick signals of a hand-made run, as functions of time (and segment index i).
struct Profile {
  std::function<double(double)> com = [](double) { return 0.0; };
  std::function<double(double)> slip = [](double) { return 0.0; };
  std::function<double(double, int)> normal = [](double, int) { return 0.0; };
  std::function<double(double, int)> force = [](double, int) { return 0.0; };
  std::function<double(double)> impulse = [](double) { return 0.0; };
};

// A run of `ticks` control ticks at t = k kDt.
Run make_run(int n, int ticks, const Profile& p) {
  wormtune::Run run;
  TickTrace& tr = run.ticks;
  tr.segments = n;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kDt;
    tr.t.push_back(t);
    tr.com.push_back(p.com(t));
    tr.slip_loss.push_back(p.slip(t));
    tr.actuator_work.push_back(0);
    tr.impulse_max.push_back(p.impulse(t));
    for (int i = 0; i < n; ++i) {
      tr.mean_normal.push_back(p.normal(t, i));
      tr.force.push_back(p.force(t, i));
    }
  }
  if (ticks > 0) run.t_end = tr.t.back();
  return run;
}

Config straight_config() { return Config{}; }

Config narrowing_config() {
  Config c;
  c.pipe = paper_narrowing_pipe();  // a single narrowing on [0.7, 1.016]
  c.controller.sine.ramp_s = 0;
  return c;
}

Summary summarize_config(const Config& config, const Run& run) {
  return summarize(Model(config), config, run);
}

void expect_rel(std::optional<double> actual, double expected) {
  ASSERT_TRUE(actual.has_value());
  EXPECT_NEAR(*actual, expected, kRelTol * std::abs(expected));
}

TEST(RunStatus, Names) {
  EXPECT_STREQ(to_string(RunStatus::ok), "ok");
  EXPECT_STREQ(to_string(RunStatus::solver_failure), "solver_failure");
  EXPECT_STREQ(to_string(RunStatus::length_limit), "length_limit");
  EXPECT_STREQ(to_string(RunStatus::non_finite), "non_finite");
}

// Straight pipe, 10 s. During the 2 s ramp the worm creeps at 1 cm/s and slips a lot;
// after it, COM speed v and slip power a. Even segments carry N_i = 10 + i, odd ones none;
// the actuator force falls with i, so segments 10 and 11 are the anchors of eq. 19.
class StraightRun : public ::testing::Test {
 protected:
  static constexpr double v = 0.1, a = 0.5, ramp = 2.0;
  void SetUp() override {
    Profile p;
    p.com = [](double t) { return t < ramp ? 0.24 + 0.01 * t : 0.26 + v * (t - ramp); };
    p.slip = [](double t) { return t < ramp ? 5 * t : 10 + a * (t - ramp); };
    p.normal = [](double, int i) { return i % 2 == 0 ? 10.0 + i : 0.0; };
    p.force = [](double, int i) { return 20.0 - 5.0 * i; };
    p.impulse = [](double t) { return t == 3 * kDt ? 0.25 : 0.01; };
    run = make_run(12, 10001, p);
    run.ledger.slip_loss_J = 14;
    run.ledger.actuator_work_J = 20;
    run.ledger.spring_change_J = 2;
    run.ledger.impact_loss_J = 1;
    run.ledger.numerical_dissipation_J = 0.5;
    run.stats = {.steps = 20000, .halvings = 7, .event_refinements = 3, .newton_iterations = 50000,
                 .newton_max = 9, .active_set_passes = 26000, .active_set_max = 4, .worst_complementarity = 1e-11,
                 .min_dt_s = 1e-5};
    run.wall_time_s = 1.5;
    s = summarize_config(straight_config(), run);
  }
  wormtune::Run run;
  Summary s;
};

TEST_F(StraightRun, Identity) {
  EXPECT_EQ(s.controller, "sine");
  EXPECT_EQ(s.segments, 12);
  EXPECT_DOUBLE_EQ(s.sim_time_s, 10.0);
  EXPECT_EQ(s.status, "ok");
  EXPECT_EQ(s.reason, "");
  EXPECT_DOUBLE_EQ(s.wall_time_s, 1.5);
}

TEST_F(StraightRun, SpeedIsTheSlopeAfterTheRamp) {
  expect_rel(s.distance_m, 0.02 + v * 8);
  expect_rel(s.speed_mps, v);
  expect_rel(s.speed_straight_mps, v);
  EXPECT_EQ(s.speed_narrowing_mps, std::nullopt);
  EXPECT_EQ(s.passed_narrowing, std::nullopt);  // no narrowing to pass
  EXPECT_TRUE(s.narrowings_m.empty());
}

TEST_F(StraightRun, CostOfTransportIgnoresTheRamp) {
  expect_rel(s.cot_steady_J_per_kg_m, a / (kMass * v));
  // The ramp's windows (5 J/s at 1 cm/s) would give a hundred times more.
  expect_rel(s.cot_max_J_per_kg_m, a / (kMass * v));
}

TEST_F(StraightRun, CostOfTransportEstimates) {
  const double sum_all = 10 + 12 + 14 + 16 + 18 + 20;  // even segments 0..10
  const double sum_free = sum_all - 20;               // without anchors 10 and 11
  expect_rel(s.cot_worst_case_estimate, 2 * 0.1 * sum_all / (kMass * v));
  expect_rel(s.cot_nonanchoring_estimate, 2 * 0.1 * sum_free / (kMass * v));
}

TEST_F(StraightRun, ContactForces) {
  expect_rel(s.mean_normal_force_N, 15.0);  // the mean of the nonzero ones only
  expect_rel(s.max_normal_force_N, 20.0);
  expect_rel(s.max_impact_impulse_Ns, 0.25);
}

TEST_F(StraightRun, LedgerAndSolver) {
  expect_rel(s.slip_loss_J, 14);
  expect_rel(s.actuator_work_J, 20);
  expect_rel(s.stored_energy_change_J, 2);
  expect_rel(s.impact_loss_J, 1);
  expect_rel(s.numerical_dissipation_J, 0.5);
  EXPECT_EQ(s.damper_loss_J, 0.0);
  expect_rel(s.energy_residual_J, 20 - 2 - 14 - 1 - 0.5);
  EXPECT_EQ(s.steps, 20000);
  EXPECT_EQ(s.halvings, 7);
  EXPECT_EQ(s.event_refinements, 3);
  expect_rel(s.newton_iterations_mean, 2.5);
  EXPECT_EQ(s.newton_iterations_max, 9);
  expect_rel(s.active_set_passes_mean, 1.3);
  EXPECT_EQ(s.active_set_max, 4);
  expect_rel(s.worst_complementarity, 1e-11);
  expect_rel(s.min_dt_s, 1e-5);
}

// The anchors of eq. 19 move along the body: at each tick the two segments with the most
// compressive force (carrying 60 N each) are left out, the others carry 5 N.
TEST(Metrics, NonAnchoringEstimateLeavesOutEachTicksAnchors) {
  const double v = 0.05;
  Profile p;
  p.com = [v](double t) { return 0.3 + v * t; };
  auto anchor = [](double t, int i) {
    const int k = static_cast<int>(std::lround(t / kDt));
    return i == k % 12 || i == (k + 6) % 12;
  };
  p.normal = [anchor](double t, int i) { return anchor(t, i) ? 60.0 : 5.0; };
  p.force = [anchor](double t, int i) { return anchor(t, i) ? -50.0 - i : 10.0 - i; };
  Config config = straight_config();
  config.controller.sine.ramp_s = 0;
  const Summary s = summarize_config(config, make_run(12, 3001, p));
  expect_rel(s.cot_worst_case_estimate, 2 * 0.1 * (2 * 60 + 10 * 5) / (kMass * v));
  expect_rel(s.cot_nonanchoring_estimate, 2 * 0.1 * (10 * 5) / (kMass * v));
  expect_rel(s.mean_normal_force_N, (2 * 60 + 10 * 5) / 12.0);
}

// The paper's pipe: 16 cm/s and 0.2 J/s outside the narrowing, 11 cm/s and 0.5 J/s with the
// COM inside it, from COM 0.5 m to the end of `duration`.
constexpr double kV1 = 0.16, kV2 = 0.11, kA1 = 0.2, kA2 = 0.5;
constexpr double kEnter = (0.7 - 0.5) / kV1;         // COM reaches the narrowing
constexpr double kLeave = kEnter + 0.316 / kV2;      // and leaves it

Run narrowing_run(double duration) {
  Profile p;
  p.com = [](double t) {
    if (t < kEnter) return 0.5 + kV1 * t;
    if (t < kLeave) return 0.7 + kV2 * (t - kEnter);
    return 1.016 + kV1 * (t - kLeave);
  };
  p.slip = [](double t) {
    if (t < kEnter) return kA1 * t;
    if (t < kLeave) return kA1 * kEnter + kA2 * (t - kEnter);
    return kA1 * kEnter + kA2 * (kLeave - kEnter) + kA1 * (t - kLeave);
  };
  return make_run(12, static_cast<int>(duration / kDt) + 1, p);
}

TEST(Metrics, NarrowingSpeedsAndCost) {
  const Summary s = summarize_config(narrowing_config(), narrowing_run(8.0));
  // One slope over both straight stretches: a single line through them would be tilted
  // by the time lost in the narrowing.
  expect_rel(s.speed_straight_mps, kV1);
  expect_rel(s.speed_narrowing_mps, kV2);
  ASSERT_TRUE(s.speed_mps);
  EXPECT_GT(*s.speed_mps, kV2);
  EXPECT_LT(*s.speed_mps, kV1);
  expect_rel(s.cot_steady_J_per_kg_m, kA1 / (kMass * kV1));
  expect_rel(s.cot_max_J_per_kg_m, kA2 / (kMass * kV2));  // a window wholly inside
  ASSERT_TRUE(s.passed_narrowing);
  EXPECT_TRUE(*s.passed_narrowing);  // COM 1.64 m > 1.016 m, the narrowing's end
  ASSERT_EQ(s.narrowings_m.size(), 1u);  // where it is, for plots and readers of summary.json
  EXPECT_DOUBLE_EQ(s.narrowings_m[0][0], 0.7);
  EXPECT_DOUBLE_EQ(s.narrowings_m[0][1], 0.7 + 0.316);
}

TEST(Metrics, RunEndingInTheNarrowingDidNotPassIt) {
  const Summary s = summarize_config(narrowing_config(), narrowing_run(3.0));
  ASSERT_TRUE(s.passed_narrowing);
  EXPECT_FALSE(*s.passed_narrowing);
  expect_rel(s.speed_narrowing_mps, kV2);
}

TEST(Metrics, NarrowingNeverReached) {
  const Summary s = summarize_config(narrowing_config(), narrowing_run(1.0));
  EXPECT_EQ(s.speed_narrowing_mps, std::nullopt);
  expect_rel(s.speed_straight_mps, kV1);
  ASSERT_TRUE(s.passed_narrowing);
  EXPECT_FALSE(*s.passed_narrowing);
}

TEST(Metrics, NoProgressGivesNullCostNotInfinity) {
  Profile p;
  p.com = [](double) { return 0.3; };
  p.slip = [](double t) { return 2 * t; };
  p.normal = [](double, int) { return 40.0; };
  const Summary s = summarize_config(straight_config(), make_run(12, 5001, p));
  EXPECT_EQ(s.distance_m, 0.0);
  ASSERT_TRUE(s.speed_mps);
  EXPECT_NEAR(*s.speed_mps, 0, 1e-15);
  EXPECT_EQ(s.cot_steady_J_per_kg_m, std::nullopt);
  EXPECT_EQ(s.cot_max_J_per_kg_m, std::nullopt);
  EXPECT_EQ(s.cot_worst_case_estimate, std::nullopt);
  EXPECT_EQ(s.cot_nonanchoring_estimate, std::nullopt);
}

TEST(Metrics, RunShorterThanTheRampIsMeasuredWhole) {
  Profile p;
  p.com = [](double t) { return 0.3 + 0.07 * t; };
  p.slip = [](double t) { return 0.3 * t; };
  const Summary s = summarize_config(straight_config(), make_run(12, 1001, p));  // 1 s < 2 s
  expect_rel(s.speed_mps, 0.07);
  expect_rel(s.cot_steady_J_per_kg_m, 0.3 / (kMass * 0.07));
  expect_rel(s.cot_max_J_per_kg_m, 0.3 / (kMass * 0.07));  // the one window of 1 s
}

TEST(Metrics, TooFewTicksGiveNulls) {
  wormtune::Run empty;
  empty.ticks.segments = 12;
  empty.status = RunStatus::solver_failure;
  empty.reason = "step did not converge at dt_min";
  const Summary none = summarize_config(straight_config(), empty);
  EXPECT_EQ(none.status, "solver_failure");
  EXPECT_EQ(none.reason, "step did not converge at dt_min");
  EXPECT_EQ(none.distance_m, std::nullopt);
  EXPECT_EQ(none.speed_mps, std::nullopt);
  EXPECT_EQ(none.max_normal_force_N, std::nullopt);
  EXPECT_EQ(none.newton_iterations_mean, std::nullopt);
  EXPECT_EQ(none.min_dt_s, std::nullopt);

  const Summary one = summarize_config(straight_config(), make_run(12, 1, Profile{}));
  EXPECT_EQ(one.distance_m, 0.0);
  EXPECT_EQ(one.speed_mps, std::nullopt);
  EXPECT_EQ(one.cot_steady_J_per_kg_m, std::nullopt);
  EXPECT_EQ(one.mean_normal_force_N, std::nullopt);  // no nonzero normal force at all
}

TEST(Metrics, NonFiniteValuesBecomeNull) {
  wormtune::Run run = make_run(12, 10, Profile{});
  run.status = RunStatus::non_finite;
  run.ledger.kinetic_change_J = std::numeric_limits<double>::quiet_NaN();
  run.ledger.slip_loss_J = std::numeric_limits<double>::infinity();
  run.ticks.mean_normal[5] = std::numeric_limits<double>::quiet_NaN();
  const Summary s = summarize_config(straight_config(), run);
  EXPECT_EQ(s.stored_energy_change_J, std::nullopt);
  EXPECT_EQ(s.energy_residual_J, std::nullopt);
  EXPECT_EQ(s.slip_loss_J, std::nullopt);
  EXPECT_EQ(s.mean_normal_force_N, std::nullopt);
  ASSERT_TRUE(s.actuator_work_J);
  EXPECT_EQ(s.status, "non_finite");
}

TEST(Metrics, RejectsATraceOfAnotherBody) {
  const wormtune::Run run = make_run(10, 5, Profile{});
  EXPECT_THROW(summarize_config(straight_config(), run), std::invalid_argument);
}

}  // namespace
}  // namespace wormtune
