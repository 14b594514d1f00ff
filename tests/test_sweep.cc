// wormtune sweep (optim/sweep/sweep.h): its points go to the runner in batches that fill
// the runner's slots (the ranks under MPI), and the rows are the same to the byte as
// without a pool, resumed or not.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "optim/run/runner.h"
#include "optim/sweep/sweep.h"
#include "scratch_files.h"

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
  CountingPool pool(1);
  EXPECT_EQ(run(dir).points, 6u);
  EXPECT_EQ(pool.calls, std::vector<std::size_t>({2}));  // one point, two seeds
  EXPECT_EQ(read_file(dir / "sweep.csv"), rows);
}

}  // namespace
}  // namespace wormtune
