// Reading a run's forces (optim/fit/force_trace.h): a run directory written by write_results
// reads back as the Run's own per-tick forces, dated by their tick; bad directories get
// their named errors.
#include <gtest/gtest.h>

#include <fstream>

#include "io/results.h"
#include "optim/fit/force_trace.h"
#include "scratch_files.h"
#include "wormtune/metrics.h"
#include "wormtune/model.h"
#include "wormtune/simulate.h"

namespace wormtune {
namespace {

using testing_support::read_file;
using testing_support::scratch_dir;

// A short sine run written as simulate writes it, every 10 ms.
std::filesystem::path write_run(const std::filesystem::path& dir, Config* out = nullptr) {
  Config config;
  config.sim.duration_s = 0.5;
  const wormtune::Run run = simulate(config);
  write_results(dir, config, run, summarize(Model(config), config, run));
  if (out) *out = config;
  return dir;
}

FitInputError::Kind kind_of(const std::filesystem::path& dir) {
  try {
    read_run_directory(dir);
  } catch (const FitInputError& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no error for " << dir;
  return FitInputError::Kind::bad_option;
}

TEST(ForceTrace, ARunDirectoryReadsBackTheTicksForces) {
  Config config;
  const auto dir = write_run(scratch_dir("force_trace"), &config);
  const RunDirectory read = read_run_directory(dir);
  const wormtune::Run run = simulate(config);
  const ForceTrace ticks = force_trace(run, config);
  ASSERT_EQ(read.trace.segments(), 12);
  ASSERT_EQ(read.trace.t.size(), 50u);  // rows at 0.01..0.5 s; the row at t = 0 has no force yet
  for (std::size_t r = 0; r < read.trace.t.size(); ++r) {
    const std::size_t k = 10 * r + 9;  // tick k + 1 is the row's time
    EXPECT_DOUBLE_EQ(read.trace.t[r], ticks.t[k]);
    for (int i = 0; i < 12; ++i) EXPECT_EQ(read.trace.F[i][r], ticks.F[i][k]);
  }
}

// fit-sine's runs record their series at every control tick, and the fit reads their
// forces back from series.csv: that must be the Run's own trace, bit for bit, every tick.
TEST(ForceTrace, ASeriesAtEveryTickReadsBackAsTheRunsOwnTrace) {
  Config config;
  config.controller.type = "shc_feedback";  // a force that is not a smooth function of time
  config.sim.duration_s = 0.5;
  config.output.every_s = config.sim.control_dt_s;
  const auto dir = scratch_dir("force_trace") / "every_tick";
  const wormtune::Run run = simulate(config);
  write_results(dir, config, run, summarize(Model(config), config, run));
  const ForceTrace ticks = force_trace(run, config);
  const RunDirectory read = read_run_directory(dir);
  ASSERT_EQ(ticks.t.size(), 500u);
  EXPECT_EQ(read.trace.t, ticks.t);
  EXPECT_EQ(read.trace.F, ticks.F);
}

TEST(ForceTrace, BadDirectoriesGetTheirNamedErrors) {
  const auto area = scratch_dir("force_trace");
  EXPECT_EQ(kind_of(area / "absent"), FitInputError::Kind::not_a_run);
  std::filesystem::create_directories(area / "empty");
  EXPECT_EQ(kind_of(area / "empty"), FitInputError::Kind::not_a_run);

  const auto run = write_run(area / "run");
  const std::string series = read_file(run / "series.csv");
  auto with_series = [&](const std::string& name, const std::string& text) {
    const auto dir = area / name;
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(run / "config.resolved.yaml", dir / "config.resolved.yaml");
    std::ofstream(dir / "series.csv") << text;
    return dir;
  };
  std::string no_f6 = series;
  no_f6.replace(no_f6.find("F6_N"), 4, "G6_N");
  EXPECT_EQ(kind_of(with_series("no_f6", no_f6)), FitInputError::Kind::missing_column);
  std::string nan = series;  // the last column (F12_N) of the fourth row: nan
  std::size_t end = 0;
  for (int row = 0; row < 4; ++row) end = nan.find('\n', end + 1);
  const std::size_t last = nan.rfind(',', end) + 1;
  nan.replace(last, end - last, "nan");
  EXPECT_EQ(kind_of(with_series("nan", nan)), FitInputError::Kind::non_finite);
  // Time must increase: two rows swapped, or one repeated, is not a trace to fit.
  std::vector<std::string> rows;
  for (std::size_t b = 0, e; (e = series.find('\n', b)) != std::string::npos; b = e + 1) rows.push_back(series.substr(b, e - b + 1));
  ASSERT_GT(rows.size(), 20u);
  const auto joined = [](const std::vector<std::string>& r) {
    std::string text;
    for (const std::string& row : r) text += row;
    return text;
  };
  std::vector<std::string> swapped = rows, repeated = rows;
  std::swap(swapped[10], swapped[15]);
  repeated.insert(repeated.begin() + 12, repeated[12]);
  EXPECT_EQ(kind_of(with_series("swapped", joined(swapped))), FitInputError::Kind::bad_time);
  EXPECT_EQ(kind_of(with_series("repeated", joined(repeated))), FitInputError::Kind::bad_time);
  // A CRLF file reads as its LF original.
  std::string crlf;
  for (const std::string& row : rows) crlf += row.substr(0, row.size() - 1) + "\r\n";
  const ForceTrace from_crlf = read_run_directory(with_series("crlf", crlf)).trace;
  const ForceTrace from_lf = read_run_directory(run).trace;
  EXPECT_EQ(from_crlf.t, from_lf.t);
  EXPECT_EQ(from_crlf.F, from_lf.F);
  std::filesystem::remove(area / "nan" / "series.csv");
  EXPECT_EQ(kind_of(area / "nan"), FitInputError::Kind::not_a_run);  // no forces at all
}

// Without series.csv, a controller_trace.csv with F{i}_N columns holds the forces.
TEST(ForceTrace, AControllerTraceWithForcesIsReadToo) {
  const auto area = scratch_dir("force_trace");
  const auto run = write_run(area / "run");
  const auto dir = area / "trace_only";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(run / "config.resolved.yaml", dir / "config.resolved.yaml");
  std::ofstream csv(dir / "controller_trace.csv");
  csv << "t_s,a1";
  for (int i = 1; i <= 12; ++i) csv << ",F" << i << "_N";
  csv << "\n";
  for (int k = 1; k <= 3; ++k) {
    csv << k * 0.001 << ",0.5";
    for (int i = 1; i <= 12; ++i) csv << "," << 10 * k + i;
    csv << "\n";
  }
  csv.close();
  const RunDirectory read = read_run_directory(dir);
  ASSERT_EQ(read.trace.t.size(), 3u);
  EXPECT_DOUBLE_EQ(read.trace.t[2], 0.002);  // dated by the tick that set it
  EXPECT_EQ(read.trace.F[11][2], 42.0);
}

TEST(ForceTrace, ASegmentOutsideTheBodyIsAnError) {
  Config config;
  config.sim.duration_s = 0.1;
  const ForceTrace trace = force_trace(simulate(config), config);
  EXPECT_THROW(trace.window(0, 0, 1), FitInputError);
  EXPECT_THROW(trace.window(13, 0, 1), FitInputError);
  EXPECT_EQ(trace.window(12, 0.05, 1).t.size(), 50u);  // ticks 0.05..0.099 s
}

}  // namespace
}  // namespace wormtune
