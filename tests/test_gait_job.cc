// `wormtune gait` jobs (optim/gait/gait_job.h): the starts, their spread, and Ipopt's progress.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optim/gait/gait_job.h"
#include "wormtune/config_yaml.h"
#include "scratch_files.h"

namespace wormtune {
namespace {

using testing_support::read_file;
using testing_support::scratch_dir;

// configs/ci/gait_small.yaml with one replayed period.
constexpr const char* kSmallJob = R"(
name: small
model:
  body: {segments: 6}
schedule: {per_wave: 3, anchors: 1}
knots: 20
frequency: {Hz: 1.0}
objective: max_speed
starts: {perturbed: 2, controller_A: true}
replay: {periods: 1}
ipopt: {progress_s: 0}
)";

// Every start is reported with its optimum; the max-speed optimum is the same from all of
// them (the spread is round-off), and the kinematic start, the first, is kept on a tie.
TEST(GaitJob, ReportsEveryStartAndTheSpread) {
  const GaitJob job = parse_gait_job(kSmallJob, "test");
  const auto dir = scratch_dir("gait_job");
  std::vector<std::string> lines;
  const GaitOutcome outcome = run_gait_job(job, dir, [&](const std::string& l) { lines.push_back(l); });
  EXPECT_TRUE(outcome.solved);
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "gait.json"));
  ASSERT_EQ(j["starts"].size(), 4u);
  const std::vector<std::string> names{"kinematic", "perturbed_1", "perturbed_2", "controller_A"};
  for (std::size_t s = 0; s < 4; ++s) {
    EXPECT_EQ(j["starts"][s]["start"], names[s]);
    EXPECT_EQ(j["starts"][s]["status"], "Solve_Succeeded");
  }
  EXPECT_EQ(j["start_spread"]["succeeded"], 4);
  EXPECT_LT(j["start_spread"]["objective_relative_spread"].get<double>(), 1e-9);
  EXPECT_EQ(j["start"], "kinematic");
  EXPECT_EQ(j["schedule"]["points_per_interval"], 2);
  EXPECT_LE(j["worst_friction_use"].get<double>(), 1.01);
  // progress_s 0: a progress line per iteration of each start (iterations 0..n), named by
  // the output directory, then the gait's own line.
  const std::string label = dir.filename().string();
  int progress = 0, expected = 0;
  for (const auto& s : j["starts"]) expected += s["iterations"].get<int>() + 1;
  for (const std::string& l : lines) progress += l.rfind("  " + label + ", start ", 0) == 0;
  EXPECT_EQ(progress, expected);
  EXPECT_EQ(lines.back().rfind(label + ": Solve_Succeeded (start kinematic)", 0), 0u) << lines.back();
}

// An unsolved gait names Ipopt's status and its gait.json; a controller-A run that fails
// (a spring too weak for A's forces) is a start_failed entry, not a start.
TEST(GaitJob, FailuresAreNamed) {
  const GaitJob job = parse_gait_job(kSmallJob, "test",
                                     {"ipopt.max_iterations=2", "starts.perturbed=0", "model.body.spring_K_N=0.01"});
  const auto dir = scratch_dir("gait_job_failures");
  const GaitOutcome outcome = run_gait_job(job, dir, [](const std::string&) {});
  EXPECT_FALSE(outcome.solved);
  ASSERT_EQ(outcome.failed.size(), 1u);
  EXPECT_EQ(outcome.failed[0], "Maximum_Iterations_Exceeded (" + (dir / "gait.json").string() + ")");
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "gait.json"));
  ASSERT_EQ(j["starts"].size(), 2u);
  EXPECT_EQ(j["starts"][1]["start"], "controller_A");
  EXPECT_EQ(j["starts"][1]["status"].get<std::string>().rfind("start_failed: controller A's run: ", 0), 0u)
      << j["starts"][1]["status"];
}

TEST(GaitJob, ValidatesTheNewKeys) {
  for (const char* bad : {"starts: {perturbed: -1}", "starts: {perturbed: 1, seeds: 2}", "points_per_interval: 0",
                          "points_per_interval: 9", "ipopt: {progress_s: -1}", "starts: {controller_A: 3}",
                          "ipopt: {linear_solver: ma57}"}) {
    EXPECT_THROW(parse_gait_job(bad, "test"), ConfigError) << bad;
  }
  const GaitJob job = parse_gait_job("points_per_interval: 3\nstarts: {perturbed: 4}", "test");
  EXPECT_EQ(job.spec.points_per_interval, 3);
  EXPECT_EQ(job.perturbed_starts, 4);
  EXPECT_FALSE(job.controller_start);
  EXPECT_THROW(parse_gait_job("objective: min_positive_work\nsweep: {speeds_mps: [0.03, 0.03]}", "test"), ConfigError);
  // A narrow pipe against the default bounds blames the radius, the key the job set.
  try {
    parse_gait_job("pipe_radius_m: 0.01", "test");
    ADD_FAILURE() << "a 10 mm pipe passed";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "pipe_radius_m") << e.what();
  }
}

// A sweep's speeds each get a directory of their own, named as before where 3 decimals do.
TEST(GaitJob, SweepDirectoriesAreDistinctForDistinctSpeeds) {
  using Names = std::vector<std::string>;
  EXPECT_EQ(sweep_dir_names({0.05, 0.1, 0.15}), (Names{"v0.050", "v0.100", "v0.150"}));
  EXPECT_EQ(sweep_dir_names({0.03, 0.0304}), (Names{"v0.0300", "v0.0304"}));
  EXPECT_EQ(sweep_dir_names({1e-300, 2e-300}), (Names{"v1e-300", "v2e-300"}));
  const Names close = sweep_dir_names({0.1, std::nextafter(0.1, 1.0)});
  EXPECT_NE(close[0], close[1]);
}

}  // namespace
}  // namespace wormtune
