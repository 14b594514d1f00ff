// controller.type playback as a config: its CSV files read strictly (file, line, key),
// found beside the config, written beside a run's config.resolved.yaml, and rerun from
// there bit for bit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

#include "io/results.h"
#include "optim/run/plan.h"
#include "optim/run/runner.h"
#include "optim/tune/tune.h"
#include "optim/tune/tune_job.h"
#include "scratch_files.h"
#include "wormtune/config_yaml.h"
#include "wormtune/metrics.h"
#include "wormtune/model.h"
#include "wormtune/pipe.h"
#include "wormtune/playback_table.h"
#include "wormtune/simulate.h"

namespace wormtune {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::scratch_dir;

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A 3-segment body's table: two rows over a 0.5 s period.
const std::string kTable = "t_s,F1_N,F2_N,F3_N\n0,10,-5,0\n0.25,-10,5,2.5\n";
const std::string kConfig =
    "body: {segments: 3}\ncontroller:\n  type: playback\n  playback: {file: forces.csv, period_s: 0.5}\n"
    "sim: {duration_s: 1.5}\n";

// The ConfigError of loading dir/config.yaml, or "" (and a failure) if it loads.
std::string error_of(const fs::path& dir, const std::string& config, const std::string& table) {
  write(dir / "config.yaml", config);
  write(dir / "forces.csv", table);
  try {
    load_config(dir / "config.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << config << table;
  return "";
}

TEST(PlaybackConfig, ReadsTheTableBesideTheConfigAndPlaysIt) {
  const fs::path dir = scratch_dir("playback");
  write(dir / "forces.csv", kTable);
  write(dir / "config.yaml", kConfig);
  const fs::path elsewhere = scratch_dir("playback_cwd");
  const fs::path cwd = fs::current_path();
  fs::current_path(elsewhere);  // relative to the config's directory, not the current one
  const Config c = load_config(dir / "config.yaml");
  fs::current_path(cwd);
  const PlaybackConfig& p = c.controller.playback;
  ASSERT_EQ(p.forces.size(), 2u);
  EXPECT_EQ(p.forces[1], (std::vector<double>{-10, 5, 2.5}));
  EXPECT_EQ(fs::path(p.file), fs::absolute(dir / "forces.csv").lexically_normal());
  // The controller the run uses is the table's: 0.125 s into a period, halfway between the rows.
  std::vector<double> f(3);
  ControlInput in;
  in.t = 0.625;  // a period later
  make_controller(c)->tick(in, f);
  EXPECT_DOUBLE_EQ(f[0], 0.0);
  EXPECT_DOUBLE_EQ(f[2], 1.25);
}

TEST(PlaybackConfig, BadTablesNameTheFileTheLineAndTheKey) {
  const fs::path dir = scratch_dir("playback");
  const std::string table = (dir / "forces.csv").string();
  const std::string key = "controller.playback.file";
  struct Case {
    std::string config, table, where, what;
  };
  const std::string nan_row = "t_s,F1_N,F2_N,F3_N\n0,10,-5,0\n0.25,-10,nan,2.5\n";
  for (const Case& c : {
           Case{kConfig, "t_s,F1_N,F2_N,F3_N\n0,10,-5,0\n0.25,-10,5\n", table + ":3", "a row of 3 values under a header of 4"},
           Case{kConfig, nan_row, table + ":3", "F2_N: 'nan' is not a finite number"},
           Case{kConfig, "t_s,F1_N,F2_N,F3_N\n0,10,-5,0\n0.25,-10,five,2.5\n", table + ":3", "'five' is not a number"},
           Case{kConfig, "t_s,F1,F2,F3\n0,1,2,3\n", table + ":1", "the header must be t_s,F1_N,...,Fn_N"},
           Case{kConfig, "t_s,F1_N,F2_N,F3_N\n", table, "holds no rows"},
           Case{kConfig, "t_s,F1_N,F2_N,F3_N\n0,10,-5,0\n0.3,-10,5,2.5\n", table + ":3", "belongs at r period_s / rows = 0.25"},
           Case{kConfig, "t_s,F1_N,F2_N,F3_N\n0,10,-5,1e6\n", table + ":2", "F3_N = 1e+06 N is beyond +-1e+05 N"},
           Case{kConfig, "t_s,F1_N,F2_N\n0,10,-5\n", "config.yaml:4", "holds 2 force columns, but body.segments = 3"},
       }) {
    SCOPED_TRACE(c.table);
    EXPECT_THAT(error_of(dir, c.config, c.table), AllOf(HasSubstr(c.where + ": " + key), HasSubstr(c.what)));
  }
}

TEST(PlaybackConfig, BadKeysNameTheConfigLine) {
  const fs::path dir = scratch_dir("playback");
  struct Case {
    std::string config, key, what;
  };
  for (const Case& c : {
           Case{"body: {segments: 3}\ncontroller:\n  type: playback\n  playback: {file: absent.csv}\n",
                "config.yaml:4: controller.playback.file", "absent.csv': no such file"},
           Case{"controller: {type: playback}\n", "controller.playback.file", "must name a force table"},
           Case{"body: {segments: 3}\ncontroller:\n  type: playback\n  playback:\n    file: forces.csv\n"
                "    period_s: -0.5\n",
                "config.yaml:6: controller.playback.period_s", "must be a finite number in [1.0e-06, 1.0e+09], got -0.5"},
           Case{"body: {segments: 3}\ncontroller:\n  type: playback\n  playback:\n    file: forces.csv\n"
                "    period_s: 0\n",
                "config.yaml:6: controller.playback.period_s", "in [1.0e-06, 1.0e+09]"},
           // A denormal period overflowed t / period_s to inf and the forces to NaN.
           Case{"body: {segments: 3}\ncontroller:\n  type: playback\n  playback:\n    file: forces.csv\n"
                "    period_s: 5e-324\n",
                "config.yaml:6: controller.playback.period_s", "in [1.0e-06, 1.0e+09]"},
           Case{"body: {segments: 3}\ncontroller:\n  playback: {file: forces.csv, period_s: 0.5}\n",
                "config.yaml:3: controller.playback.file", "read by controller.type playback only, not sine"},
       }) {
    SCOPED_TRACE(c.config);
    EXPECT_THAT(error_of(dir, c.config, kTable), AllOf(HasSubstr(c.key), HasSubstr(c.what)));
  }
}

TEST(PlaybackConfig, BadStartStatesAreNamed) {
  const fs::path dir = scratch_dir("playback");
  const std::string start = (dir / "start.csv").string();
  const std::string with_start =
      "body: {segments: 3}\ncontroller:\n  type: playback\n  playback: {file: forces.csv, period_s: 0.5, "
      "start_file: start.csv}\n";
  const std::string header = "x0_m,x1_m,x2_m,x3_m,v0_mps,v1_mps,v2_mps,v3_mps,mode1,mode2,mode3,anchor1_m,anchor2_m,"
                             "anchor3_m,N1_N,N2_N,N3_N,T1_N,T2_N,T3_N\n";
  struct Case {
    std::string csv, where, what;
  };
  for (const Case& c : {
           Case{header + "0,0.04,0.08,0.12,0,0,0,0,0,7,0,0,0,0,0,0,0,0,0,0\n", start + ":2", "mode2 = 7 is not a contact state"},
           Case{header, start, "holds 0 rows"},
           Case{"x0_m,x1_m\n0,1\n", start + ":1", "the header must be x0_m..xn_m"},
           Case{header + "0,0.04,0.03,0.12,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n", "config.yaml:4",
                "gives segment 2 the length -0.01"},
           Case{header + "0,0.04,0.08,0.09,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n", "config.yaml:4",
                "puts segment 3 inside the pipe wall"},
       }) {
    SCOPED_TRACE(c.csv);
    write(dir / "start.csv", c.csv);
    EXPECT_THAT(error_of(dir, with_start, kTable),
                AllOf(HasSubstr(c.where + ": controller.playback.start_file"), HasSubstr(c.what)));
  }
}

// A start state's contact columns agree with the geometry: a segment on the wall touches it
// and holds its anchor near its middle, N >= 0, and a free segment carries no force.
TEST(PlaybackConfig, StartStatesMatchTheWall) {
  const fs::path dir = scratch_dir("playback_wall");
  const std::string with_start =
      "body: {segments: 3}\ncontroller:\n  type: playback\n  playback: {file: forces.csv, period_s: 0.5, "
      "start_file: start.csv}\n";
  const std::string header = "x0_m,x1_m,x2_m,x3_m,v0_mps,v1_mps,v2_mps,v3_mps,mode1,mode2,mode3,anchor1_m,anchor2_m,"
                             "anchor3_m,N1_N,N2_N,N3_N,T1_N,T2_N,T3_N\n";
  // Segment 1 just touches the wall (h(l) = 2 sqrt(l0^2 - l^2/4) = 2 r); 2 and 3 are free.
  const Config defaults;
  const double l0 = defaults.body.link_length_m, r = Pipe(defaults.pipe).radius(0.0);
  const double touch = 2 * std::sqrt(l0 * l0 - r * r), free_l = defaults.body.initial_length_m;
  const auto exact = [](double v) {
    std::ostringstream out;
    out << std::setprecision(17) << v;
    return out.str();
  };
  const auto row = [&](const std::string& mode1, double anchor1, const std::string& contact) {
    return header + "0," + exact(touch) + "," + exact(touch + free_l) + "," +
           exact(touch + 2 * free_l) + ",0,0,0,0," + mode1 + ",0,0," + exact(anchor1) + ",0,0," +
           contact + "\n";
  };
  write(dir / "forces.csv", kTable);
  write(dir / "config.yaml", with_start);
  write(dir / "start.csv", row("1", touch / 2, "2,0,0,0.5,0,0"));
  EXPECT_NO_THROW(load_config(dir / "config.yaml"));  // the state a run could be in
  struct Case {
    std::string csv, what;
  };
  for (const Case& c : {
           Case{row("1", touch / 2, "-2,0,0,0.5,0,0"), "N1_N = -2 N < 0"},
           Case{row("1", touch / 2, "2,0,0,0.5,3,0"), "the free segment 2 (mode2 = 0) N2_N = 0 N and T2_N = 3 N"},
           Case{row("1", touch / 2, "2,1,0,0.5,0,0"), "the free segment 2 (mode2 = 0) N2_N = 1 N"},
           Case{row("1", touch / 2 + 2 * l0, "2,0,0,0.5,0,0"), "holds segment 1's anchor1_m"},
           Case{header + "0,0.04,0.08,0.12,0,0,0,0,2,0,0,0.02,0,0,2,0,0,0,0,0\n", "puts segment 1 on the wall (mode1 = 2)"},
       }) {
    SCOPED_TRACE(c.csv);
    write(dir / "start.csv", c.csv);
    EXPECT_THAT(error_of(dir, with_start, kTable),
                AllOf(HasSubstr("config.yaml:4: controller.playback.start_file"), HasSubstr(c.what),
                      HasSubstr((dir / "start.csv").string())));
  }
}

// A run from a start state writes its table and start beside its config; the config reruns
// the run bit for bit from another directory, and names the copies, not the originals.
TEST(PlaybackConfig, AResolvedConfigRerunsFromItsOwnCopies) {
  const fs::path dir = scratch_dir("playback");
  write(dir / "forces.csv", kTable);
  write(dir / "config.yaml", kConfig);
  Config c = load_config(dir / "config.yaml");
  BodyState start = initial_state(Model(c));
  start.x[3] += 0.01;  // segment 3 starts stretched and moving
  start.v[3] = 0.02;
  c.controller.playback.start = playback_start_values(start);
  const wormtune::Run first = simulate(c);
  ASSERT_EQ(first.status, RunStatus::ok) << first.reason;
  write_results(dir / "run", c, first, summarize(Model(c), c, first));
  const std::string resolved = read_file(dir / "run" / "config.resolved.yaml");
  EXPECT_THAT(resolved, AllOf(HasSubstr("file: playback_forces.csv"), HasSubstr("start_file: playback_start.csv")));
  fs::rename(dir / "run", dir / "moved");
  const Config again = load_config(dir / "moved" / "config.resolved.yaml");
  EXPECT_EQ(again.controller.playback.forces, c.controller.playback.forces);
  EXPECT_EQ(again.controller.playback.start, c.controller.playback.start);
  const wormtune::Run second = simulate(again);
  EXPECT_EQ(series_csv(second), series_csv(first));
  EXPECT_NE(series_csv(second), series_csv(simulate(load_config(dir / "config.yaml"))));  // the start mattered
}

// The runner resumes a playback run by what its table holds: an unchanged table skips the
// run (from any current directory), a changed one runs it again, and the directory keeps
// naming its own copies.
TEST(PlaybackConfig, AResumedRunComparesTheTablesNotTheirNames) {
  const fs::path dir = scratch_dir("playback");
  write(dir / "forces.csv", kTable);
  write(dir / "config.yaml", kConfig);
  const auto run_once = [&] {
    Config c = load_config(dir / "config.yaml");
    c.output.dir = (dir / "run").string();
    return run_all({RunSpec{.name = "run", .title = "run", .config = c}}, RunnerOptions{}).front();
  };
  ASSERT_FALSE(run_once().skipped);
  const fs::path cwd = fs::current_path();
  fs::current_path(scratch_dir("playback_cwd"));  // no playback_forces.csv here
  const RunOutcome again = run_once();
  fs::current_path(cwd);
  EXPECT_TRUE(again.skipped);
  EXPECT_THAT(read_file(dir / "run" / "config.resolved.yaml"), HasSubstr("file: playback_forces.csv"));
  write(dir / "forces.csv", "t_s,F1_N,F2_N,F3_N\n0,20,-5,0\n0.25,-10,5,2.5\n");
  EXPECT_FALSE(run_once().skipped);  // a new table is a new run
  EXPECT_THAT(read_file(dir / "run" / "playback_forces.csv"), HasSubstr("0,20,-5,0"));
}

// A path inside a plan's entry or a tune job's scenario counts from that file's directory,
// as one in a config does, not from the current directory (they reach parse_config as
// overrides, like a --set, which does count from the current directory).
TEST(PlaybackConfig, APlanOrTuneJobFindsTheTableBesideItself) {
  const fs::path dir = scratch_dir("playback_jobs");
  write(dir / "forces.csv", kTable);
  write(dir / "plan.yaml",
        "base: {body: {segments: 3}, sim: {duration_s: 1.5}}\n"
        "runs:\n  - {name: P, controller: {type: playback, playback: {file: forces.csv, period_s: 0.5}}}\n"
        "  - {name: S, controller: {type: sine, playback: {file: \"\", start_file: \"\"}}}\n");  // "": none
  write(dir / "job.yaml",
        "base: {body: {segments: 3}, controller: {type: sine}}\n"
        "parameters: [{key: controller.sine.amplitude_N, lower: 30, upper: 110}]\n"
        "scenarios:\n  - {name: p, set: {controller: {type: playback, playback: {file: forces.csv, period_s: 0.5}}}}\n"
        "objective: {terms: [{metric: speed, weight: -1}]}\nalgorithm: {name: GN_DIRECT_L}\n");
  const fs::path cwd = fs::current_path();
  fs::current_path(scratch_dir("playback_jobs_cwd"));  // no forces.csv here
  const auto plan = [&] { return load_plan(dir / "plan.yaml"); };
  const auto job = [&] { return load_tune_job(dir / "job.yaml"); };
  std::string plan_error, job_error;
  try {
    EXPECT_EQ(plan().entries.front().controller.playback.forces.size(), 2u);
  } catch (const ConfigError& e) {
    plan_error = e.what();
  }
  try {
    job();
  } catch (const ConfigError& e) {
    job_error = e.what();
  }
  fs::current_path(cwd);
  EXPECT_EQ(plan_error, "");
  EXPECT_EQ(job_error, "");
}

// A tune job's job.json holds its base's playback table, not just its path: a changed table
// refuses to resume the evaluations of the old one, naming the key.
TEST(PlaybackConfig, ATuneJobRefusesToResumeWithAChangedTable) {
  const fs::path dir = scratch_dir("playback_tune");
  write(dir / "forces.csv", kTable);
  write(dir / "job.yaml",
        "base: {body: {segments: 3}, sim: {duration_s: 1.0},\n"
        "       controller: {type: playback, playback: {file: forces.csv, period_s: 0.5}}}\n"
        "parameters: [{key: sim.duration_s, lower: 0.8, upper: 1.2}]\n"
        "scenarios: [{name: straight}]\n"
        "objective: speed\nalgorithm: {name: GN_DIRECT_L}\nstop: {evaluations: 1}\n"
        "robustness: {scenarios: [], finer_step: false}\n");
  const auto run = [&] { return tune(load_tune_job(dir / "job.yaml"), {.out = dir / "out", .jobs = 1, .stop = nullptr, .progress = {}, .note = {}}); };
  run();
  EXPECT_NO_THROW(run());  // the same table resumes
  write(dir / "forces.csv", "t_s,F1_N,F2_N,F3_N\n0,20,-5,0\n0.25,-10,5,2.5\n");
  try {
    run();
    ADD_FAILURE() << "resumed the evaluations of another table";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("changed: base.controller.playback.file (line '0,10,-5,0' -> '0,20,-5,0')"));
  }
}

}  // namespace
}  // namespace wormtune
