// wormtune sweep (optim/sweep/sweep.h): its points go to the runner in batches that fill
// the runner's slots (the ranks under MPI), and the rows are the same to the byte as
// without a pool, resumed or not; an integer key is swept in a grid of integers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "optim/run/runner.h"
#include "optim/sweep/sweep.h"
#include "scratch_files.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

namespace fs = std::filesystem;
using testing_support::read_file;
using testing_support::scratch_dir;
using ::testing::HasSubstr;
using ::testing::Not;

// 6 points x 2 seeds of short runs.
constexpr const char* kJob = R"(base:
  body: {segments: 6}
  pipe: {length_m: 0.6}
  controller:
    type: sine
    sine: {ramp_s: 0.5}
  sim: {duration_s: 1.5}
parameters:
  - {key: controller.sine.amplitude_N, lower: 40, upper: 100}
  - {key: controller.sine.frequency_Hz, lower: 0.6, upper: 1.5, scale: log}
seeds: [1, 2]
start_offset_m: 1.0e-7
objective: slip_loss_per_m
design: {kind: grid, levels: [3, 2]}
)";

// A pool that stands for `processes` processes: it simulates here, and records how many
// runs each call hands it.
class CountingPool : public RunPool {
 public:
  explicit CountingPool(int processes) : processes_(processes) { set_run_pool(this); }
  ~CountingPool() override { set_run_pool(nullptr); }
  void compute(const std::vector<RunSpec>& runs, const std::vector<std::size_t>& todo, int, bool write_files,
               const std::function<void(std::size_t, ComputedRun)>& done) override {
    calls.push_back(todo.size());
    for (const std::size_t i : todo) done(i, compute_run(runs[i], write_files));
  }
  int processes() const override { return processes_; }
  std::vector<std::size_t> calls;

 private:
  int processes_;
};

SweepResult run(const fs::path& out, const std::vector<std::string>& sets = {}) {
  return sweep(parse_sweep_job(kJob, "sweep.yaml", sets),
               {.out = out, .jobs = 1, .shard = {}, .stop = nullptr, .progress = {}});
}

TEST(Sweep, PointsGoToTheRunnerInBatchesThatFillItsSlotsWithTheSameRows) {
  const fs::path dir = scratch_dir("sweep");
  const std::vector<std::string> map = {"design.levels=[4, 5]"};  // 20 points, 40 runs
  ASSERT_EQ(run(dir / "alone", map).points, 20u);
  const std::string rows = read_file(dir / "alone" / "sweep.csv");
  {
    // One process of one thread: 32 runs (16 points) a batch.
    CountingPool one(1);
    run(dir / "one", map);
    EXPECT_EQ(one.calls, std::vector<std::size_t>({32, 8}));
  }
  EXPECT_EQ(read_file(dir / "one" / "sweep.csv"), rows);
  {
    // Four processes of one thread: 32 rounds of 4 slots hold every point's runs at once.
    CountingPool four(4);
    run(dir / "four", map);
    EXPECT_EQ(four.calls, std::vector<std::size_t>({40}));
  }
  EXPECT_EQ(read_file(dir / "four" / "sweep.csv"), rows);
  EXPECT_EQ(read_file(dir / "four" / "sweep.json"), read_file(dir / "alone" / "sweep.json"));

  // Stopped after two points: the resume computes the other 18, 16 points (32 runs) a
  // batch on one slot, and ends with the same rows.
  const fs::path log = dir / "four" / "sweep.csv";
  std::string kept;
  {
    std::ifstream in(log);
    std::string line;
    for (int n = 0; n < 3 && std::getline(in, line); ++n) kept += line + "\n";
  }
  std::ofstream(log, std::ios::trunc) << kept;
  CountingPool one(1);
  EXPECT_EQ(run(dir / "four", map).points, 20u);
  EXPECT_EQ(one.calls, std::vector<std::size_t>({32, 4}));
  EXPECT_EQ(read_file(log), rows);
}

// run_time_limit_s changes no point: a sweep resumes under another limit (job.json then
// holds the new one) and computes nothing again.
TEST(Sweep, ResumesUnderAnotherRunTimeLimit) {
  const fs::path dir = scratch_dir("sweep");
  run(dir);
  const std::string rows = read_file(dir / "sweep.csv");
  EXPECT_THAT(read_file(dir / "job.json"), Not(HasSubstr("run_time_limit_s")));
  CountingPool pool(1);
  EXPECT_EQ(run(dir, {"run_time_limit_s=30"}).points, 6u);
  EXPECT_TRUE(pool.calls.empty());
  EXPECT_THAT(read_file(dir / "job.json"), HasSubstr("\"run_time_limit_s\": 30"));
  EXPECT_EQ(read_file(dir / "sweep.csv"), rows);
}

// A damaged middle row (set aside as it fails its checksum) costs only its point: the rows
// after it answer theirs from the log and are written again after it, so that the log ends
// as the uninterrupted one, in the design's order, each point once.
TEST(Sweep, ADamagedMiddleRowIsComputedAgainAndTheRowsStayInOrder) {
  const fs::path dir = scratch_dir("sweep");
  run(dir);
  const std::string rows = read_file(dir / "sweep.csv");
  std::string damaged = rows;
  const std::size_t second_row = damaged.find('\n', damaged.find('\n') + 1) + 1;
  damaged[damaged.find(',', second_row) + 1] = 'x';  // its stage
  std::ofstream(dir / "sweep.csv", std::ios::trunc) << damaged;
  // A resume stopped before it computes the damaged row's point keeps every good row on
  // disk (none is dropped to be written again later).
  const std::atomic<bool> stop{true};
  const SweepResult stopped = sweep(parse_sweep_job(kJob, "sweep.yaml", {}), {.out = dir, .jobs = 1, .shard = {}, .stop = &stop, .progress = {}});
  EXPECT_TRUE(stopped.interrupted);
  std::string without = rows;
  const std::size_t third_row = without.find('\n', second_row) + 1;
  without.erase(second_row, third_row - second_row);
  EXPECT_EQ(read_file(dir / "sweep.csv"), without);
  CountingPool pool(1);
  EXPECT_EQ(run(dir).points, 6u);
  EXPECT_EQ(pool.calls, std::vector<std::size_t>({2}));  // one point, two seeds
  EXPECT_EQ(read_file(dir / "sweep.csv"), rows);
}

std::string sweep_error(const std::string& yaml, const std::vector<std::string>& sets) {
  try {
    parse_sweep_job(yaml, "sweep.yaml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

// kJob with another design line.
std::string with_design(const std::string& design) {
  std::string yaml = kJob;
  const std::string grid = "design: {kind: grid, levels: [3, 2]}";
  return yaml.replace(yaml.find(grid), grid.size(), design);
}

// An integer key (the worm's segments) is swept in a grid of integers, written as integers
// in sweep.csv and sweep.json, the same to the byte at any thread count. Levels between
// integers, a design that cannot keep them integers and a bound that is none are refused,
// naming the key.
TEST(Sweep, AnIntegerKeyIsSweptInAGridOfIntegers) {
  const std::string keys =
      "parameters=[{key: body.segments, lower: 4, upper: 8}, {key: controller.sine.amplitude_N, lower: 40, upper: 100}]";
  const SweepJob job = parse_sweep_job(kJob, "sweep.yaml", {keys, "seeds=[1]"});  // levels [3, 2]: 6 runs
  ASSERT_TRUE(job.job.objective.parameters[0].integer);
  EXPECT_FALSE(job.job.objective.parameters[1].integer);
  const fs::path dir = scratch_dir("sweep");
  for (const int jobs : {1, 2}) {
    sweep(job, {.out = dir / std::to_string(jobs), .jobs = jobs, .shard = {}, .stop = nullptr, .progress = {}});
  }
  const std::string rows = read_file(dir / "1" / "sweep.csv");
  EXPECT_EQ(read_file(dir / "2" / "sweep.csv"), rows);
  EXPECT_EQ(read_file(dir / "2" / "sweep.json"), read_file(dir / "1" / "sweep.json"));
  std::istringstream in(rows);
  std::vector<std::string> segments;
  for (std::string line; std::getline(in, line);) {  // the sixth column (before any quoted reason)
    std::size_t at = 0;
    for (int c = 0; c < 5; ++c) at = line.find(',', at) + 1;
    segments.push_back(line.substr(at, line.find(',', at) - at));
  }
  EXPECT_EQ(segments, std::vector<std::string>({"body.segments", "4", "4", "6", "6", "8", "8"}));
  const nlohmann::json summary = nlohmann::json::parse(read_file(dir / "1" / "sweep.json"));
  ASSERT_EQ(summary["points"].size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    const nlohmann::json& value = summary["points"][k]["parameters"]["body.segments"];
    EXPECT_TRUE(value.is_number_integer()) << value;
    EXPECT_EQ(value, 4 + 2 * static_cast<int>(k / 2));
  }
  EXPECT_EQ(summary["job"]["parameters"][0]["integer"], true);
  EXPECT_FALSE(summary["job"]["parameters"][1].contains("integer"));  // a real key's entry as before

  const std::vector<std::array<std::string, 2>> bad = {
      {"design.levels=[4, 2]",
       "design.levels: body.segments is an integer: 4 levels over [4, 8] put level 2 at 5.333; give a count n of "
       "levels with n - 1 dividing 4: 2, 3, 5"},
      {"design.levels=[9, 2]", "put level 2 at 4.5 (more levels than integers)"},
      {"design.levels=[1, 2]", ""},  // the middle, 6
  };
  for (const auto& [set, error] : bad) {
    EXPECT_THAT(sweep_error(kJob, {keys, set}), error.empty() ? HasSubstr("no error") : HasSubstr(error)) << set;
  }
  EXPECT_THAT(sweep_error(with_design("design: {kind: lhs, points: 5}"), {keys}),
              HasSubstr("sweep.yaml:14: design.kind: a Latin hypercube needs real-valued keys; body.segments is an "
                        "integer: sweep it in a grid"));
  EXPECT_THAT(sweep_error(with_design("design: {kind: sobol, points: 4}"), {keys}),
              HasSubstr("a Sobol sequence needs real-valued keys; body.segments is an integer"));
  EXPECT_THAT(sweep_error(kJob, {"parameters=[{key: body.segments, lower: 4, upper: 8.5}]"}),
              HasSubstr("parameters[0].upper: expected an integer (body.segments is one), got 8.5"));
  // A log scale's levels must fall on integers too: 8, 16, 32 do, 8, 11.3, 16 do not.
  const std::string log = "parameters=[{key: body.segments, lower: 8, upper: 32, scale: log}, "
                          "{key: controller.sine.amplitude_N, lower: 40, upper: 100}]";
  EXPECT_EQ(sweep_error(kJob, {log, "base.body.segments=16", "base.pipe.length_m=2"}), "no error");
  EXPECT_THAT(sweep_error(kJob, {log, "base.body.segments=16", "base.pipe.length_m=2", "design.levels=[4, 2]"}),
              HasSubstr("its log scale's levels must fall on integers, or give it scale lin"));
}

}  // namespace
}  // namespace wormtune
