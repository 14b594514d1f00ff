// A simulation that cannot go on stops with its reason and complete diagnostics, never
// with NaN results; and the body's damper is what keeps a worm that cannot touch the wall
// from tearing itself apart. A run that ends keeps its final state.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "io/results.h"
#include "wormtune/config.h"
#include "wormtune/metrics.h"
#include "wormtune/model.h"
#include "wormtune/pipe.h"
#include "wormtune/simulate.h"

namespace wormtune {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(RunFailures, AFailedRunKeepsItsReasonAndDiagnostics) {
  // 1000 N from the first tick on crushes a segment against the wall within a few steps.
  Config c;
  c.body.damping_Ns_per_m = 0.0;  // undamped, but not off the wall: no damper hint
  c.controller.sine.amplitude_N = 1000;
  c.controller.sine.clip_N = 1000;
  c.controller.sine.ramp_s = 0;
  const wormtune::Run run = simulate(c);
  ASSERT_EQ(run.status, RunStatus::length_limit);
  EXPECT_THAT(run.reason, HasSubstr("driven to length 0 or 2 l0 at t = "));
  EXPECT_THAT(run.reason, Not(HasSubstr("damper")));
  ASSERT_GT(run.stats.steps, 0);
  EXPECT_GE(run.stats.newton_iterations, run.stats.steps);
  EXPECT_LE(run.stats.newton_iterations, static_cast<long>(run.stats.steps) * run.stats.newton_max);
  EXPECT_GT(run.wall_time_s, 0.0);
  const Summary s = summarize(Model(c), c, run);
  EXPECT_EQ(s.status, "length_limit");
  ASSERT_TRUE(s.newton_iterations_mean.has_value());
  EXPECT_GE(*s.newton_iterations_mean, 1.0);
}

TEST(RunFailures, AnUndampedBodyThatCannotTouchTheWallTearsAndIsToldWhy) {
  // Off the wall nothing dissipates: the undamped body's oscillation, fed by every tick's
  // force change, grows until a rhombus is pressed flat. Under the paper's sine its kinetic
  // energy reaches 10 J within 10 s, and when a rhombus goes flat is chaotic (9.7 s at
  // 0.5.0, not within 30 s at 0.6.0); driven six times harder it tears within a few seconds
  // (1.4 s at 0.5.0, 2.9 s at 0.6.0).
  Config c;
  c.pipe.radius_m = 0.05;
  c.body.damping_Ns_per_m = 0.0;
  c.controller.sine.amplitude_N = 330.0;
  c.controller.sine.clip_N = 300.0;
  const wormtune::Run run = simulate(c);
  ASSERT_EQ(run.status, RunStatus::length_limit);
  EXPECT_THAT(run.reason, HasSubstr("the pipe is too wide for any segment to touch"));
  EXPECT_THAT(run.reason, HasSubstr("body.damping_Ns_per_m"));
}

TEST(RunFailures, ARunReportedOkHasItsLedgerClosed) {
  // The undamped body in free air pumps itself up until rhombi go flat to within picometres,
  // where the laws' round-off breaks the energy identity: such a run must not pass as ok.
  // Over 8, 14 and 30 s it ends ok, then with the ledger open (-6e-8 and -3e-4 of the work).
  int open = 0;
  for (double duration : {8.0, 14.0, 30.0}) {
    Config c;
    c.pipe.radius_m = 0.05;
    c.body.damping_Ns_per_m = 0.0;
    c.sim.duration_s = duration;
    const wormtune::Run run = simulate(c);
    // The body starts at rest and unstrained: the tolerance is 1e-8 of the work (and round-off).
    const double work = std::abs(run.ledger.actuator_work_J);
    EXPECT_NEAR(run.ledger_tolerance_J, kLedgerTolerance * work, 1e-3 * kLedgerTolerance * work);
    if (run.status == RunStatus::ok) {
      EXPECT_LE(std::abs(run.ledger.residual_J()), run.ledger_tolerance_J) << duration << " s";
    } else if (run.status == RunStatus::energy_ledger) {
      ++open;
      EXPECT_GT(std::abs(run.ledger.residual_J()), run.ledger_tolerance_J);
      EXPECT_THAT(run.reason, HasSubstr("the energy ledger did not close"));
      EXPECT_THAT(run.reason, HasSubstr("body.damping_Ns_per_m"));
      EXPECT_EQ(std::string(to_string(run.status)), "energy_ledger");
    }
  }
  EXPECT_GE(open, 1) << "no run exercised the open-ledger status";
}

TEST(RunFailures, ARunWhoseRecordOutgrowsItsBudgetStopsAndSaysWhy) {
  // The per-tick trace, 232 bytes a tick for 12 segments, plus the series and its text
  // (1824 bytes a sample, every 10 ticks): 1 MiB lasts some 2 s. The budget is checked
  // every 1024 ticks.
  Config c;
  SimulateOptions options;
  options.max_record_bytes = std::size_t{1} << 20;
  const wormtune::Run run = simulate(c, options);
  ASSERT_EQ(run.status, RunStatus::memory_limit) << run.reason;
  EXPECT_EQ(std::string(to_string(run.status)), "memory_limit");
  EXPECT_THAT(run.reason, HasSubstr("beyond its 0.000977 GiB budget: shorten sim.duration_s"));
  const std::size_t bytes = run.record_bytes() + run.series_text_bytes() + run.trace_text_bytes();
  EXPECT_GT(bytes, options.max_record_bytes);
  EXPECT_GT(run.t_end, 1.0);
  EXPECT_LT(run.t_end, 4.0);
  EXPECT_NEAR(std::remainder(run.t_end, 1.024), 0.0, 1e-9);
  const auto per_tick = (5 + 2 * 12) * sizeof(double);
  EXPECT_LT(bytes, options.max_record_bytes + 1024 * (per_tick + 300));  // one check late at most
  EXPECT_EQ(summarize(Model(c), c, run).status, "memory_limit");
}

TEST(RunFailures, ARunStoppedByItsBudgetIsWrittenWithinIt) {
  // A sample every tick, so that the time series and its text dominate, as with many
  // segments sampled at 1 ms. The record and the text of series.csv (rendered whole before
  // it is written, in memory beside the record) stay within the budget, but for the 1024
  // ticks before the check that stopped the run; then the run writes its results, with a
  // summary.json saying memory_limit.
  Config c;
  c.output.every_s = c.sim.control_dt_s;
  SimulateOptions options;
  options.max_record_bytes = std::size_t{2} << 20;
  const wormtune::Run run = simulate(c, options);
  ASSERT_EQ(run.status, RunStatus::memory_limit) << run.reason;
  const std::string series = series_csv(run);
  EXPECT_LE(series.size(), run.series_text_bytes());
  EXPECT_LE(series.capacity(), run.series_text_bytes() + 16) << "more than one allocation of the bound";
  const std::size_t per_tick = (run.record_bytes() + run.series_text_bytes()) / run.ticks.t.size();
  EXPECT_LE(run.record_bytes() + series.capacity(), options.max_record_bytes + 1024 * per_tick);
  const auto dir = std::filesystem::path(testing::TempDir()) / "budget_run";
  std::filesystem::remove_all(dir);
  write_results(dir, c, run, summarize(Model(c), c, run));
  std::ifstream summary(dir / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(summary).value("status", ""), "memory_limit");
  EXPECT_EQ(std::filesystem::file_size(dir / "series.csv"), series.size());
}

TEST(LedgerTolerance, RelativeToTheWorkOrTheStartingEnergyPlusRoundOff) {
  const double ulp16 = 16 * std::numeric_limits<double>::epsilon();
  EXPECT_DOUBLE_EQ(ledger_tolerance_J(10.0, 2.0, 6.0, 100), 1e-8 * 10.0 + ulp16 * 6.0 * 10.0);
  EXPECT_DOUBLE_EQ(ledger_tolerance_J(-10.0, 2.0, 6.0, 100), ledger_tolerance_J(10.0, 2.0, 6.0, 100));
  EXPECT_DOUBLE_EQ(ledger_tolerance_J(1.0, 30.0, 6.0, 4), 1e-8 * 30.0 + ulp16 * 6.0 * 2.0);
  EXPECT_DOUBLE_EQ(ledger_tolerance_J(0.0, 0.0, 520.0, 0), ulp16 * 520.0);  // no step yet counts as one
}

TEST(RunEnds, ABodyDoingNoWorkIsMeasuredAgainstItsOwnEnergy) {
  // Unactuated, a body started off its springs' rest length rings on its own energy, and a
  // resting one still leaves round-off (some 1e-15 J): neither may fail against zero work.
  for (double start_length : {0.035, 0.078}) {
    Config c;
    c.body.initial_length_m = start_length;
    c.pipe.radius_m = 0.1;  // free air
    c.controller.sine.amplitude_N = 0.0;
    c.controller.sine.offset_N = 0.0;
    c.sim.duration_s = 1.0;
    const wormtune::Run run = simulate(c);
    EXPECT_EQ(run.status, RunStatus::ok) << run.reason;
    EXPECT_EQ(run.ledger.actuator_work_J, 0.0);
    EXPECT_GT(run.ledger.damper_loss_J, 1e-3) << "the body did not ring: nothing tested";
    EXPECT_NE(run.ledger.residual_J(), 0.0) << "no round-off left: nothing tested";
    const Sample& first = run.series.front();
    const double stored = first.kinetic_J + first.spring_J + first.torsion_J;
    EXPECT_EQ(run.ledger_tolerance_J,
              ledger_tolerance_J(0.0, stored, 12 * c.body.spring_K_N * c.body.link_length_m, run.stats.steps));
    EXPECT_LE(std::abs(run.ledger.residual_J()), run.ledger_tolerance_J);
  }

  Config resting;  // a long body in the first tick of the ramp: no force, no stored energy
  resting.body.segments = 1000;
  resting.pipe.length_m = 50.0;
  resting.sim.duration_s = 0.001;
  const wormtune::Run rest = simulate(resting);
  EXPECT_EQ(rest.status, RunStatus::ok) << rest.reason;
  EXPECT_EQ(rest.ledger.actuator_work_J, 0.0);
  EXPECT_NE(rest.ledger.residual_J(), 0.0) << "no round-off left: nothing tested";
  EXPECT_EQ(rest.ledger_tolerance_J, ledger_tolerance_J(0.0, 0.0, 1000 * 13.0 * 0.04, 1));
}

TEST(RunEnds, TheSeriesEndsWithTheFinalStateOffTheSamplingGrid) {
  // The paper trial stops when the head leaves the pipe, between two 0.1 s samples: the
  // series still ends with the state the summary describes.
  Config c;
  c.pipe = paper_narrowing_pipe();
  c.output.every_s = 0.1;
  const wormtune::Run run = simulate(c);
  ASSERT_EQ(run.status, RunStatus::ok);
  ASSERT_GE(run.series.size(), 2u);
  const double periods = run.t_end / 0.1;
  ASSERT_GT(std::abs(periods - std::round(periods)), 1e-6) << "the trial ended on the grid: nothing tested";
  EXPECT_EQ(run.series.back().t, run.t_end);
  EXPECT_NEAR(run.series[run.series.size() - 2].t, 0.1 * std::floor(run.t_end / 0.1), 1e-9);
}

}  // namespace
}  // namespace wormtune
