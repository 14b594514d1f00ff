// The compare table: what each column is, over which runs, and which directories it reads.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "io/results.h"
#include "optim/compare/result_table.h"
#include "scratch_files.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using testing_support::scratch_dir;

json summary(const char* status, double distance, double slip, double positive_work, json passed = nullptr) {
  return {{"status", status},         {"speed_mps", distance / 10.0}, {"distance_m", distance},
          {"slip_loss_J", slip},      {"cot_steady_J_per_kg_m", 0.5}, {"actuator_positive_work_J", positive_work},
          {"max_normal_force_N", 200}, {"passed_narrowing", passed}};
}

TEST(ResultTable, FiguresAreMeansOverTheRunsThatFinishedAndRatesPerMetreOfTravel) {
  const ResultRow row = summarize_runs("C", "reproduce", "dir",
                                       {summary("ok", 1.0, 4.0, 10.0, true), summary("ok", 2.0, 2.0, 30.0, false),
                                        summary("length_limit", 0.1, 100.0, 100.0, false)});
  EXPECT_EQ(row.runs, 3u);
  EXPECT_EQ(row.ok_runs, 2u);
  EXPECT_DOUBLE_EQ(*row.speed_mps, 0.15);
  EXPECT_DOUBLE_EQ(*row.slip_per_m_J_per_m, (4.0 / 1.0 + 2.0 / 2.0) / 2);
  EXPECT_DOUBLE_EQ(*row.positive_work_per_m_J_per_m, (10.0 + 15.0) / 2);
  EXPECT_EQ(*row.passed, 1u);
  EXPECT_EQ(*row.in_narrowing_pipe, 2u);
}

TEST(ResultTable, AWormThatDidNotMoveHasNoRatePerMetreAndAStraightPipeNoNarrowingColumn) {
  const ResultRow row = summarize_runs("stuck", "simulate", "dir", {summary("ok", 0.0, 3.0, 5.0)});
  EXPECT_FALSE(row.slip_per_m_J_per_m);
  EXPECT_FALSE(row.positive_work_per_m_J_per_m);
  EXPECT_FALSE(row.in_narrowing_pipe);
  // A distance too small to divide by gives no rate either, not inf.
  const ResultRow tiny = summarize_runs("tiny", "simulate", "dir", {summary("ok", 1e-320, 3.0, 5.0)});
  EXPECT_FALSE(tiny.slip_per_m_J_per_m);
  EXPECT_EQ(result_table_markdown({tiny}).find("inf"), std::string::npos) << result_table_markdown({tiny});
  EXPECT_NE(result_table_markdown({row}).find("| stuck | simulate | 1 | 0 | n/a | 0.500 | n/a | 200 | - |"),
            std::string::npos)
      << result_table_markdown({row});
}

TEST(ResultTable, ReadsARunDirectoryAndAReproductionByEntryAndPipe) {
  const auto dir = scratch_dir("result_table");
  const auto write = [](const std::filesystem::path& file, const json& j) { write_atomic(file, j.dump()); };
  write(dir / "run" / "summary.json", summary("ok", 1.0, 1.0, 2.0));
  const json runs = json::array({{{"name", "A_seed1_x"}, {"entry", "A"}, {"pipe", "x"}},
                                 {{"name", "B_seed1_x"}, {"entry", "B"}, {"pipe", "x"}},
                                 {{"name", "A_seed2_x"}, {"entry", "A"}, {"pipe", "x"}}});
  write(dir / "rep" / "comparison.json", {{"runs", runs}});
  write(dir / "rep" / "A_seed1_x" / "summary.json", summary("ok", 1.0, 1.0, 2.0));
  write(dir / "rep" / "A_seed2_x" / "summary.json", summary("ok", 1.0, 3.0, 2.0));
  write(dir / "rep" / "B_seed1_x" / "summary.json", summary("ok", 1.0, 7.0, 2.0));

  const auto single = read_result_rows(dir / "run");
  ASSERT_EQ(single.size(), 1u);
  EXPECT_EQ(single[0].name, "run");
  const auto rows = read_result_rows(dir / "rep");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].name, "A, x");
  EXPECT_EQ(rows[0].runs, 2u);
  EXPECT_DOUBLE_EQ(*rows[0].slip_per_m_J_per_m, 2.0);
  EXPECT_EQ(rows[1].name, "B, x");
  EXPECT_DOUBLE_EQ(*rows[1].slip_per_m_J_per_m, 7.0);
}

TEST(ResultTable, ReadsATuningAGaitWithItsReplayAndAFitsRunsByControllerAndPipe) {
  const auto dir = scratch_dir("result_table");
  const auto write = [](const std::filesystem::path& file, const json& j) { write_atomic(file, j.dump()); };
  const auto scenario = [](const char* name, double slip) {
    return json{{"name", name}, {"runs", 5}, {"ok", 4},
                {"metrics", {{"speed", {{"mean", 0.12}}}, {"slip_loss_per_m", {{"mean", slip}}},
                             {"cot_steady", {{"mean", nullptr}}}, {"actuator_positive_work_per_m", {{"mean", 40.5}}}}}};
  };
  // Where each scenario's pipe narrows: whether it has a narrowing to pass.
  const json pipes = {{{"name", "narrowing"}, {"narrowings_m", {{0.7, 1.016}}}},
                      {{"name", "straight"}, {"narrowings_m", json::array()}}};
  write(dir / "tuned" / "tune.json", {{"start", {{"scenarios", {scenario("narrowing", 6.0), scenario("straight", 5.0)}}}},
                                      {"best", {{"scenarios", {scenario("narrowing", 0.3), scenario("straight", 0.2)}}}},
                                      {"scenarios", pipes}});
  const auto tuned = read_result_rows(dir / "tuned");
  ASSERT_EQ(tuned.size(), 4u);
  EXPECT_EQ(tuned[0].name, "tuned start, narrowing");
  EXPECT_EQ(tuned[2].name, "tuned best, narrowing");
  EXPECT_DOUBLE_EQ(*tuned[2].slip_per_m_J_per_m, 0.3);
  EXPECT_EQ(tuned[2].ok_runs, 4u);
  EXPECT_FALSE(tuned[2].cot_steady_J_per_kg_m);
  EXPECT_DOUBLE_EQ(*tuned[2].positive_work_per_m_J_per_m, 40.5);
  // The four successes passed the narrowing, the failure counts as not passed; the
  // straight pipe has none to pass.
  EXPECT_EQ(tuned[2].in_narrowing_pipe, 5u);
  EXPECT_EQ(tuned[2].passed, 4u);
  EXPECT_FALSE(tuned[3].in_narrowing_pipe);
  EXPECT_THAT(result_table_markdown(tuned), HasSubstr("| 4 of 5 |"));

  write(dir / "gait" / "gait.json", {{"ipopt", {{"status", "Solve_Succeeded"}}}, {"speed_mps", 0.17},
                                     {"slip_loss_per_m_J", 0.0}, {"actuator_positive_work_per_m_J", 56.9},
                                     {"peak_normal_force_N", 63.1}});
  write(dir / "gait" / "replay" / "summary.json", summary("ok", 1.0, 0.05, 50.0));
  const auto gait = read_result_rows(dir / "gait");
  ASSERT_EQ(gait.size(), 2u);
  EXPECT_EQ(gait[0].name, "gait optimum");
  EXPECT_EQ(gait[0].ok_runs, 1u);
  EXPECT_DOUBLE_EQ(*gait[0].positive_work_per_m_J_per_m, 56.9);
  EXPECT_EQ(gait[1].name, "gait replay");
  EXPECT_DOUBLE_EQ(*gait[1].slip_per_m_J_per_m, 0.05);

  write(dir / "fit" / "fit.json", json::object());
  write(dir / "fit" / "runs" / "source_narrowing_seed2" / "summary.json", summary("ok", 1.0, 4.0, 1.0));
  write(dir / "fit" / "runs" / "source_narrowing_seed1" / "summary.json", summary("ok", 1.0, 6.0, 1.0));
  write(dir / "fit" / "runs" / "fitted_sine_narrowing_offset0" / "summary.json", summary("ok", 1.0, 7.0, 1.0));
  const auto fit = read_result_rows(dir / "fit");
  ASSERT_EQ(fit.size(), 2u);
  EXPECT_EQ(fit[0].name, "fit fitted_sine_narrowing");
  EXPECT_EQ(fit[1].name, "fit source_narrowing");
  EXPECT_EQ(fit[1].runs, 2u);
  EXPECT_DOUBLE_EQ(*fit[1].slip_per_m_J_per_m, 5.0);
}

TEST(ResultTable, ADirectoryWithoutResultsOrWithABrokenFileIsANamedError) {
  const auto dir = scratch_dir("result_table");
  const auto expect_error = [](const std::filesystem::path& d, const std::string& names) {
    try {
      read_result_rows(d);
      ADD_FAILURE() << d << " was read";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
    }
  };
  expect_error(dir / "absent", "absent: not a directory");
  std::filesystem::create_directories(dir / "empty");
  expect_error(dir / "empty", "empty: not a result directory");
  write_atomic(dir / "broken" / "summary.json", "{\"status\": ");
  expect_error(dir / "broken", "summary.json: cannot read it as a JSON object");
  // A file of another shape names its directory (a tune.json whose scenarios are a number).
  write_atomic(dir / "odd" / "tune.json", R"({"start": {"scenarios": 5}})");
  expect_error(dir / "odd", "odd: a result file of an unexpected shape");
}

// A sweep's rows: its best points (successes that meet the constraints first, then the
// lower objective), a row per scenario named by the point's index and values; 0: all.
TEST(ResultTable, ASweepListsItsBestPointsOrEveryPoint) {
  const auto dir = scratch_dir("result_table") / "map";
  const auto point = [](int index, double gamma, const char* status, bool feasible, double objective) {
    return json{{"index", index}, {"status", status}, {"feasible", feasible}, {"objective", objective},
                {"parameters", {{"controller.shc.gamma", gamma}}},
                {"scenarios", {{{"name", "narrowing"}, {"runs", 3}, {"ok", status == std::string("ok") ? 3 : 1},
                                {"metrics", {{"slip_loss_per_m", {{"mean", objective}, {"sd", 0.1}}}}}}}}};
  };
  write_atomic(dir / "sweep.json",
               json{{"scenarios", {{{"name", "narrowing"}, {"narrowings_m", {{0.7, 1.016}}}}}},
                    {"points", {point(0, 1.5, "ok", true, 5.0), point(1, 3, "failed", false, 1.5e6),
                                point(2, 4.5, "ok", false, 1.0), point(3, 6, "ok", true, 4.0)}}}
                   .dump());
  const std::vector<ResultRow> best = read_result_rows(dir, 2);
  ASSERT_EQ(best.size(), 2u);
  EXPECT_EQ(best[0].name, "map point 3 (gamma=6), narrowing");
  EXPECT_EQ(best[0].kind, "sweep");
  EXPECT_DOUBLE_EQ(*best[0].slip_per_m_J_per_m, 4.0);
  EXPECT_DOUBLE_EQ(*best[0].slip_per_m_sd_J_per_m, 0.1);
  EXPECT_EQ(best[0].passed, 3u);
  EXPECT_EQ(best[1].name, "map point 0 (gamma=1.5), narrowing");
  const std::vector<ResultRow> all = read_result_rows(dir, 0);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[1].name, "map point 1 (gamma=3), narrowing");
  EXPECT_EQ(all[1].passed, 1u);
  EXPECT_EQ(all[2].name, "map point 2 (gamma=4.5), narrowing");
}

// A tuning interrupted before its first evaluation has no best yet: a row says so.
TEST(ResultTable, ATuningWithoutABestYetIsARowSayingSo) {
  const auto dir = scratch_dir("result_table") / "early";
  write_atomic(dir / "tune.json", R"({"status": "interrupted", "start": null, "best": null, "scenarios": []})");
  const std::vector<ResultRow> rows = read_result_rows(dir);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].name, "early best: none yet (interrupted)");
  EXPECT_EQ(rows[1].runs, 0u);
  EXPECT_FALSE(rows[1].speed_mps.has_value());
}

// So has a sweep interrupted before its first point (sweep.json without points).
TEST(ResultTable, ASweepWithoutAPointYetIsARowSayingSo) {
  const auto dir = scratch_dir("result_table") / "cut";
  write_atomic(dir / "sweep.json", R"({"status": "interrupted", "points": [], "scenarios": []})");
  for (const std::size_t best : {0u, 3u}) {
    const std::vector<ResultRow> rows = read_result_rows(dir, best);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].name, "cut points: none yet (interrupted)");
    EXPECT_EQ(rows[0].kind, "sweep");
    EXPECT_EQ(rows[0].runs, 0u);
    EXPECT_FALSE(rows[0].speed_mps.has_value());
  }
}

}  // namespace
}  // namespace wormtune
