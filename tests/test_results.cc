// Result files: atomic writes, the CSV series, the summary JSON, the files of a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "scratch_files.h"
#include "io/checksum.h"
#include "io/output_lock.h"
#include "io/results.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {
namespace fs = std::filesystem;

fs::path scratch_dir() { return testing_support::scratch_dir("wormtune_test_results"); }
using testing_support::read_file;

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep)) parts.push_back(part);
  return parts;
}

double parse_double(const std::string& s) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  EXPECT_EQ(r.ec, std::errc{}) << s;
  EXPECT_EQ(r.ptr, s.data() + s.size()) << s;
  return v;
}

TEST(WriteAtomic, CreatesDirectoriesAndReplacesWhole) {
  const fs::path dir = scratch_dir();
  const fs::path file = dir / "a" / "b" / "out.txt";
  write_atomic(file, "a longer first version\n");
  write_atomic(file, "second\n");
  EXPECT_EQ(read_file(file), "second\n");
  EXPECT_EQ(entries(file.parent_path()), std::vector<std::string>{"out.txt"});  // no temp file
}

TEST(WriteAtomic, FailureLeavesNoTemporaryFile) {
  const fs::path dir = scratch_dir();
  fs::create_directory(dir / "taken");  // a directory cannot be renamed over
  EXPECT_THROW(write_atomic(dir / "taken", "x"), std::system_error);
  EXPECT_EQ(entries(dir), std::vector<std::string>{"taken"});
}

// What a write under a held lock threw, or "" if it wrote.
template <class Write>
std::string refusal(Write write) {
  try {
    write();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(WriteAtomic, DoesNotCreateALockedOutputDirectoryAgainOnceItIsDeleted) {
  const fs::path root = scratch_dir(), dir = root / "out";
  {
    const OutputLock lock(dir, "test");
    write_atomic(dir / "runs" / "a.json", "{}\n");
    prepare_output_dir(dir / "runs" / "b");
    fs::remove_all(dir);  // as a user's rm -r during the job
    const std::string said = "the output directory " + fs::weakly_canonical(dir).string() +
                             " was deleted while the job ran: not creating it again to write ";
    EXPECT_EQ(refusal([&] { write_atomic(dir / "tune.json", "{}\n"); }), said + "tune.json");
    EXPECT_EQ(refusal([&] { write_atomic(dir / "draws" / "draws.csv", "x\n"); }), said + "draws.csv");
    EXPECT_EQ(refusal([&] { prepare_output_dir(dir / "runs" / "c"); }), said + "c");
    EXPECT_FALSE(fs::exists(dir));
    write_atomic(root / "beside" / "x.txt", "x");  // a directory it does not lock is written
    // Its lock file alone deleted: another job may lock the directory now, so nothing is
    // written into it either.
    fs::create_directories(dir);
    EXPECT_NE(refusal([&] { write_atomic(dir / "tune.json", "{}\n"); }).find(".wormtune.lock was deleted while the job ran"),
              std::string::npos);
  }
  write_atomic(dir / "tune.json", "{}\n");  // once the job has ended, anyone may
}

TEST(WriteAtomic, DoesNotCreateALockedOutputDirectoryAgainOnceItIsMoved) {
  const fs::path root = scratch_dir(), dir = root / "out";
  {
    const OutputLock lock(dir, "test");
    write_atomic(dir / "runs" / "a.json", "{}\n");
    const fs::path old_name = fs::weakly_canonical(dir);
    fs::rename(dir, root / "moved");  // as a user's mv during the job: its lock file moves with it
    const std::string now = fs::weakly_canonical(root / "moved").string();
    const std::string said = "the output directory " + old_name.string() + " was moved to " + now +
                             " while the job ran: not writing ";
    const std::string resume = " under its old name (to go on, resume the job with --out " + now + ")";
    EXPECT_EQ(refusal([&] { write_atomic(dir / "tune.json", "{}\n"); }), said + "tune.json" + resume);
    EXPECT_EQ(refusal([&] { prepare_output_dir(dir / "runs" / "b"); }), said + "b" + resume);
    EXPECT_FALSE(fs::exists(dir));
    // Another directory made at its name is not the one it locked either.
    fs::create_directories(dir);
    EXPECT_EQ(refusal([&] { write_atomic(dir / "tune.json", "{}\n"); }), said + "tune.json" + resume);
    EXPECT_EQ(entries(dir), std::vector<std::string>{});
    EXPECT_EQ(entries(root / "moved"), (std::vector<std::string>{".wormtune.lock", "runs"}));
  }
  write_atomic(dir / "tune.json", "{}\n");  // once the job has ended, anyone may
}

// Values whose shortest decimal forms are long or extreme.
const std::vector<double> kAwkward = {0.1, 1.0 / 3, std::numbers::pi, -2.5e17, 1e-300,
                                      5e-324, -0.0, 123456789.123456789};

wormtune::Run two_segment_run() {
  wormtune::Run run;
  run.ticks.segments = 2;
  Sample s;
  s.t = kAwkward[0];
  s.com = kAwkward[1];
  s.kinetic_J = kAwkward[2];
  s.spring_J = kAwkward[3];
  s.torsion_J = kAwkward[4];
  s.ledger.actuator_work_J = kAwkward[5];
  s.ledger.external_work_J = -kAwkward[1];
  s.ledger.slip_loss_J = kAwkward[6];
  s.ledger.impact_loss_J = kAwkward[0];
  s.ledger.damper_loss_J = kAwkward[2];
  s.ledger.numerical_dissipation_J = kAwkward[5];
  s.x = {0.0, 0.04, 0.08 + 1e-17};
  s.length = {0.04, kAwkward[7]};
  s.state = {ContactState::stick, ContactState::slide_forward};
  s.normal = {70.25, 0};
  s.tangential = {-6.1, 0};
  s.force = {-80, 50};
  run.series = {s, s};
  run.series[1].t = 0.2;
  return run;
}

TEST(SeriesCsv, HeaderNamesEveryColumn) {
  const auto lines = split(series_csv(two_segment_run()), '\n');
  ASSERT_EQ(lines.size(), 3u);
  const std::vector<std::string> header = {
      "t_s",           "com_m",         "kinetic_J",     "spring_J",
      "torsion_J",     "actuator_work_J", "external_work_J", "slip_loss_J",
      "impact_loss_J", "damper_loss_J", "numerical_dissipation_J",
      "x0_m",          "x1_m",          "x2_m",          "l1_m",
      "l2_m",          "state1",        "state2",        "N1_N",
      "N2_N",          "T1_N",          "T2_N",          "F1_N",
      "F2_N"};
  EXPECT_EQ(split(lines[0], ','), header);
}

TEST(SeriesCsv, RowsParseBackToTheSameDoubles) {
  const wormtune::Run run = two_segment_run();
  const auto row = split(split(series_csv(run), '\n')[1], ',');
  ASSERT_EQ(row.size(), 24u);
  std::vector<double> values;
  for (const auto& field : row) values.push_back(parse_double(field));
  const Sample& s = run.series[0];
  const std::vector<double> expected = {
      s.t, s.com, s.kinetic_J, s.spring_J, s.torsion_J, s.ledger.actuator_work_J,
      s.ledger.external_work_J, s.ledger.slip_loss_J, s.ledger.impact_loss_J,
      s.ledger.damper_loss_J, s.ledger.numerical_dissipation_J, s.x[0], s.x[1], s.x[2], s.length[0], s.length[1], 1, 4,
      s.normal[0], s.normal[1], s.tangential[0], s.tangential[1], s.force[0], s.force[1]};
  ASSERT_EQ(values.size(), expected.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    EXPECT_EQ(values[k], expected[k]) << "column " << k;
    EXPECT_EQ(std::signbit(values[k]), std::signbit(expected[k])) << "column " << k;
  }
}

TEST(SeriesCsv, RejectsASampleOfAnotherBody) {
  wormtune::Run run = two_segment_run();
  run.series[1].force.push_back(0);
  EXPECT_THROW(series_csv(run), std::invalid_argument);
}

TEST(ControllerTraceCsv, TimeThenOneNamedColumnPerValue) {
  wormtune::Run run;
  run.ticks.t = {0.0, 0.001};
  run.controller_trace = {{1.0, 0.5, 0.25}, {0.9, 0.1, 1e-12}};
  run.controller_trace_names = {"a1", "anchor1", "eta1"};
  EXPECT_EQ(controller_trace_csv(run), "t_s,a1,anchor1,eta1\n0,1,0.5,0.25\n0.001,0.9,0.1,1e-12\n");
  run.controller_trace_names.pop_back();
  EXPECT_THROW(controller_trace_csv(run), std::invalid_argument);
}

// Every key summary.json must have, in the order of the list in metrics.h.
const std::vector<std::string> kSummaryKeys = {
    "wormtune_version", "controller", "segments", "sim_time_s", "distance_m", "speed_mps", "speed_straight_mps",
    "speed_narrowing_mps", "slip_loss_J", "impact_loss_J", "numerical_dissipation_J",
    "actuator_work_J", "actuator_positive_work_J", "stored_energy_change_J", "energy_residual_J", "energy_tolerance_J", "damper_loss_J",
    "cot_steady_J_per_kg_m", "cot_max_J_per_kg_m", "cot_worst_case_estimate",
    "cot_nonanchoring_estimate", "mean_normal_force_N", "max_normal_force_N",
    "max_impact_impulse_Ns", "passed_narrowing", "narrowings_m", "status", "reason", "steps",
    "halvings", "event_refinements", "newton_iterations_mean", "newton_iterations_max",
    "active_set_passes_mean", "active_set_max", "worst_complementarity", "min_dt_s"};

TEST(SummaryJson, HasEveryKeyAndNullsForMissingValues) {
  Summary s;
  s.controller = "shc_feedback";
  s.segments = 12;
  s.speed_mps = 0.16;
  s.passed_narrowing = true;
  s.status = "solver_failure";
  s.reason = "no convergence at t = 3.2 s";
  s.steps = 42;
  const nlohmann::json j = to_json(s);
  for (const auto& key : kSummaryKeys) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.size(), kSummaryKeys.size());
  EXPECT_EQ(j["controller"], "shc_feedback");
  EXPECT_EQ(j["segments"], 12);
  EXPECT_EQ(j["speed_mps"], 0.16);
  EXPECT_TRUE(j["speed_narrowing_mps"].is_null());
  EXPECT_TRUE(j["cot_max_J_per_kg_m"].is_null());
  EXPECT_EQ(j["passed_narrowing"], true);
  EXPECT_EQ(j["status"], "solver_failure");
  EXPECT_EQ(j["reason"], "no convergence at t = 3.2 s");
  EXPECT_EQ(j["steps"], 42);
  EXPECT_FALSE(j.contains("wall_time_s"));  // not a result: timing.json beside it
}

TEST(WriteResults, WritesEveryFileAndARerunnableConfig) {
  const fs::path dir = scratch_dir() / "run";
  Config config;
  config.seed = 99;
  config.output.dir = "somewhere/else";
  wormtune::Run run = two_segment_run();
  run.ticks.t = {0.0};
  run.controller_trace = {{0.95}};
  run.controller_trace_names = {"a1"};
  Summary summary;
  summary.status = "ok";
  summary.wall_time_s = 1.25;
  const nlohmann::json written = write_results(dir, config, run, summary);

  EXPECT_EQ(entries(dir), (std::vector<std::string>{"config.resolved.yaml", "controller_trace.csv",
                                                     "series.csv", "summary.json", "timing.json"}));
  nlohmann::json expected_summary = to_json(summary);
  expected_summary["files"] = {
      {"series.csv", {{"bytes", series_csv(run).size()}, {"checksum", checksum(series_csv(run))}}},
      {"controller_trace.csv",
       {{"bytes", controller_trace_csv(run).size()}, {"checksum", checksum(controller_trace_csv(run))}}}};
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "summary.json")), expected_summary);
  EXPECT_EQ(written, expected_summary);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "timing.json"))["wall_time_s"], 1.25);
  EXPECT_EQ(read_file(dir / "series.csv"), series_csv(run));
  EXPECT_EQ(check_result_files(dir, written), std::nullopt);
  std::ofstream(dir / "controller_trace.csv", std::ios::app) << "1";
  EXPECT_EQ(check_result_files(dir, written).value_or("").rfind("controller_trace.csv is ", 0), 0u);

  // Rerunning the resolved config writes to the same place and changes nothing else.
  const Config reread = load_config(dir / "config.resolved.yaml");
  EXPECT_EQ(reread.output.dir, dir.string());
  EXPECT_EQ(reread.seed, 99u);
  Config expected = config;
  expected.output.dir = dir.string();
  EXPECT_EQ(to_yaml(reread), to_yaml(expected));

  // A run without a controller trace leaves no stale one behind.
  run.controller_trace.clear();
  write_results(dir, config, run, summary);
  EXPECT_FALSE(fs::exists(dir / "controller_trace.csv"));
}

// A file name of 255 bytes, the most a file system takes, still gets a temporary file.
TEST(WriteAtomic, WritesAFileOfTheLongestName) {
  const fs::path file = scratch_dir() / std::string(255, 'n');
  write_atomic(file, "whole");
  EXPECT_EQ(read_file(file), "whole");
  EXPECT_EQ(entries(file.parent_path()), std::vector<std::string>{std::string(255, 'n')});
}

TEST(WriteResults, RemovesTheTemporaryFilesOfKilledWriters) {
  const fs::path dir = scratch_dir() / "run";
  fs::create_directories(dir);
  const std::string alive = std::to_string(::getpid());
  // A pid above Linux's largest (2^22) belongs to no process.
  for (const std::string& name : std::vector<std::string>{
           ".series.csv.tmp.999999999.0", ".summary.json.tmp.999999999.3", ".series.csv.tmp." + alive + ".7",
           ".notes.txt.tmp.999999999.0", ".series.csv.tmp.x.0", ".series.csv.tmp.-5.0"}) {
    std::ofstream(dir / name) << "partial";
  }
  Summary summary;
  summary.status = "ok";
  write_results(dir, Config{}, two_segment_run(), summary);
  std::vector<std::string> left = {".notes.txt.tmp.999999999.0", ".series.csv.tmp." + alive + ".7",
                                   ".series.csv.tmp.-5.0", ".series.csv.tmp.x.0", "config.resolved.yaml",
                                   "series.csv", "summary.json", "timing.json"};
  std::sort(left.begin(), left.end());
  EXPECT_EQ(entries(dir), left);
}

}  // namespace
}  // namespace wormtune
