// A run's whole record as JSON (optim/run/run_record.h), what an MPI rank sends back of a
// run whose record a job reads (gait's replays): through CBOR, as the ranks send it, it is
// the run simulated, every number to the bit; and run_all keeps the record when asked.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "io/results.h"
#include "optim/run/run_record.h"
#include "optim/run/runner.h"
#include "wormtune/config.h"
#include "wormtune/metrics.h"
#include "wormtune/model.h"
#include "wormtune/simulate.h"

namespace wormtune {
namespace {

using nlohmann::json;

Run through_cbor(const Run& run) { return run_from_json(json::from_cbor(json::to_cbor(run_to_json(run)))); }

// What the record's readers see of it: every series column, the controller trace, every
// metric (the ledger, the solver's statistics, the ticks'), and the ticks themselves.
void expect_same(const Run& a, const Run& b, const Config& config) {
  EXPECT_EQ(series_csv(a), series_csv(b));
  EXPECT_EQ(controller_trace_csv(a), controller_trace_csv(b));
  EXPECT_EQ(to_json(summarize(Model(config), config, a)), to_json(summarize(Model(config), config, b)));
  EXPECT_EQ(a.ticks.segments, b.ticks.segments);
  for (const auto member : {&TickTrace::t, &TickTrace::com, &TickTrace::slip_loss, &TickTrace::actuator_work,
                            &TickTrace::mean_normal, &TickTrace::force, &TickTrace::impulse_max}) {
    EXPECT_EQ(a.ticks.*member, b.ticks.*member);
  }
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.t_end, b.t_end);
  EXPECT_EQ(a.ledger_tolerance_J, b.ledger_tolerance_J);
  EXPECT_EQ(a.stats.min_dt_s, b.stats.min_dt_s);
  EXPECT_EQ(a.stats.worst_complementarity, b.stats.worst_complementarity);
  EXPECT_EQ(a.wall_time_s, b.wall_time_s);
}

TEST(RunRecord, ThroughCborARunIsTheRunSimulatedToTheBit) {
  // Controller C (a controller trace) in the paper's narrowing (every contact state).
  Config c;
  c.controller.type = "shc_feedback";
  c.pipe.preset = "paper_narrowing";
  c.sim.duration_s = 3;
  const wormtune::Run run = simulate(c);
  ASSERT_EQ(run.status, RunStatus::ok);
  ASSERT_FALSE(run.controller_trace.empty());
  expect_same(run, through_cbor(run), c);

  // A failed run keeps its status and reason; a non-finite number or a -0 its value.
  Config torn;
  torn.controller.sine.amplitude_N = 1000;
  torn.controller.sine.clip_N = 1000;
  torn.controller.sine.ramp_s = 0;
  wormtune::Run failed = simulate(torn);
  ASSERT_EQ(failed.status, RunStatus::length_limit);
  failed.series.back().com = std::numeric_limits<double>::quiet_NaN();
  failed.series.back().x.front() = -0.0;
  failed.ticks.com.back() = -std::numeric_limits<double>::infinity();
  const wormtune::Run back = through_cbor(failed);
  EXPECT_EQ(back.status, RunStatus::length_limit);
  EXPECT_EQ(back.reason, failed.reason);
  EXPECT_TRUE(std::isnan(back.series.back().com));
  EXPECT_TRUE(std::signbit(back.series.back().x.front()));
  EXPECT_EQ(back.ticks.com.back(), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(series_csv(back), series_csv(failed));
}

TEST(RunRecord, RunAllKeepsTheWholeRecordOfARunThatAsksForIt) {
  Config c;
  c.sim.duration_s = 1;
  const auto outcome = [&](bool keep) {
    return run_all({RunSpec{.name = "run", .title = "run", .config = c, .keep_run = keep}},
                   RunnerOptions{.jobs = 1, .write_files = false, .progress = {}, .simulate = {}})
        .front();
  };
  EXPECT_EQ(outcome(false).run, nullptr);
  const RunOutcome kept = outcome(true);
  ASSERT_NE(kept.run, nullptr);
  const wormtune::Run alone = simulate(c);
  ASSERT_FALSE(alone.series.empty());
  wormtune::Run record = *kept.run;
  record.wall_time_s = alone.wall_time_s;
  expect_same(alone, record, c);
}

}  // namespace
}  // namespace wormtune
