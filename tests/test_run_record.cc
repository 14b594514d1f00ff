// A run's whole record as JSON (optim/run/run_record.h), what an MPI rank sends back of a
// run whose record a job reads (gait's replays): through CBOR, as the ranks send it, it is
// the run simulated, every number to the bit; and run_all keeps the record when asked. A
// worker's reply in messages of at most 2 GiB (optim/run/pool_reply.h), at a small limit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "io/results.h"
#include "optim/run/pool_reply.h"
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

// A batch of three runs of 1000 bytes of files each, as a worker replies, and its titles.
json reply_of_three(bool interrupted) {
  json runs = json::array();
  for (std::size_t i : {4u, 7u, 9u}) runs.push_back({{"i", i}, {"files", json::array({json::array({"series.csv", std::string(1000, 'x')})})}});
  return {{"runs", runs}, {"interrupted", interrupted}};
}
const json kBatchOfThree = {{"runs", {{{"i", 4}, {"title", "A seed 1"}}, {{"i", 7}, {"title", "A seed 2"}}, {{"i", 9}, {"title", "B seed 1"}}}}};

// Within the limit a reply is one message, as it was; over it, parts of whole runs each
// within it, in order, only the last without "more" and with the batch's "interrupted";
// a run larger than a message alone is a fatal reply naming it and its size.
TEST(PoolReply, AReplyOverTheMessageLimitGoesInPartsOrNamesTheRunTooLarge) {
  const json reply = reply_of_three(true);
  const auto one = reply_messages(reply, kBatchOfThree);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(json::from_cbor(one[0]), reply);

  const std::size_t limit = 2500;  // two runs' 2 x ~1020 bytes and a frame fit, not three
  const auto parts = reply_messages(reply, kBatchOfThree, limit);
  ASSERT_EQ(parts.size(), 2u);
  std::vector<std::size_t> indices;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    EXPECT_LE(parts[k].size(), limit);
    const json part = json::from_cbor(parts[k]);
    EXPECT_EQ(part.value("more", false), k == 0) << part.dump().substr(0, 80);
    EXPECT_EQ(part.contains("interrupted"), k == 1);
    for (const json& run : part.at("runs")) {
      EXPECT_EQ(run.at("files"), reply["runs"][indices.size()].at("files"));
      indices.push_back(run.at("i"));
    }
  }
  EXPECT_EQ(indices, (std::vector<std::size_t>{4, 7, 9}));
  EXPECT_TRUE(json::from_cbor(parts.back()).at("interrupted").get<bool>());

  json big = reply_of_three(false);
  big["runs"][1]["files"][0][1] = std::string(3000, 'y');
  const auto fatal = reply_messages(big, kBatchOfThree, limit);
  ASSERT_EQ(fatal.size(), 1u);
  const std::string why = json::from_cbor(fatal[0]).at("fatal");
  EXPECT_NE(why.find("its result for 'A seed 2' is 30"), std::string::npos) << why;
  EXPECT_NE(why.find("more than an MPI message holds (2500 bytes"), std::string::npos) << why;
  // A fatal reply stays as it is.
  const json error = {{"fatal", "cannot read the gait"}};
  EXPECT_EQ(json::from_cbor(reply_messages(error, kBatchOfThree, 10).at(0)), error);
}

}  // namespace
}  // namespace wormtune
