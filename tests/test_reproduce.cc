// The paper reproduction (optim/reproduce/reproduce.h): plan files, expansion into runs, parallel
// and resumable execution, and the comparison with the paper's Table 3.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <new>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>


#include "scratch_files.h"
#include "optim/fit/force_trace.h"
#include "optim/reproduce/reproduce.h"
#include "optim/run/runner.h"
#include "optim/fit/sine_fit_report.h"
#include "wormtune/config_yaml.h"
#include "wormtune/controller.h"

namespace wormtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

const fs::path kSourceDir = fs::path(__FILE__).parent_path().parent_path();

fs::path scratch_dir() { return testing_support::scratch_dir("wormtune_test_reproduce"); }
using testing_support::read_file;

std::string error_of(const std::string& yaml) {
  try {
    parse_plan(yaml, "plan.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

// Two sine controllers for 4.5 s, started near enough to the narrowing for the COM to
// enter it: every Table 3 quantity gets a value, in well under a second per run.
const std::string kTinyPlan = R"(base:
  body: {start_m: 0.25}
  sim: {duration_s: 4.5}
  output: {every_s: 0.02}
runs:
  - name: A
    label: eq. 6
    paper: A
  - name: wide
    paper: C
    controller:
      sine: {amplitude_N: 80.9, offset_N: 0.9}
)";

Reproduction run_plan(const Plan& plan, const fs::path& out, int jobs) {
  return reproduce(plan, {.out = out, .jobs = jobs, .progress = {}, .simulate = {}, .shard = {}});
}

std::vector<std::string> pipe_names(const PlanEntry& entry) {
  std::vector<std::string> names;
  for (const PlanPipe& pipe : entry.pipes) names.push_back(pipe.name);
  return names;
}


TEST(Plan, ShippedFileIsTheDefaultPlan) {
  const Plan shipped = load_plan(kSourceDir / "configs" / "paper_reproduce.yaml");
  const Plan built_in = default_plan();
  EXPECT_EQ(shipped.seeds, built_in.seeds);
  EXPECT_EQ(shipped.start_offset_m, built_in.start_offset_m);
  ASSERT_EQ(shipped.entries.size(), built_in.entries.size());
  for (std::size_t e = 0; e < shipped.entries.size(); ++e) {
    EXPECT_EQ(shipped.entries[e].name, built_in.entries[e].name);
    EXPECT_EQ(shipped.entries[e].label, built_in.entries[e].label);
    EXPECT_EQ(shipped.entries[e].paper, built_in.entries[e].paper);
    ASSERT_EQ(shipped.entries[e].fit.has_value(), built_in.entries[e].fit.has_value()) << shipped.entries[e].name;
    if (const auto& fit = shipped.entries[e].fit) {
      EXPECT_EQ(fit->entry, built_in.entries[e].fit->entry);
      EXPECT_EQ(fit->segment, built_in.entries[e].fit->segment);
      EXPECT_EQ(fit->pipe, built_in.entries[e].fit->pipe);
    }
  }
  // The runs' resolved configs cover the base, the controllers, the pipes and the seeds.
  const auto a = expand(shipped, "out"), b = expand(built_in, "out");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t r = 0; r < a.size(); ++r) {
    EXPECT_EQ(a[r].name, b[r].name);
    EXPECT_EQ(to_yaml(a[r].config), to_yaml(b[r].config)) << a[r].name;
  }
}

TEST(Plan, DefaultPlanRunsEveryControllerInBothPipesOverSeeds) {
  const Plan plan = default_plan();
  const auto runs = expand(plan, "out");
  EXPECT_EQ(runs.size(), 5u * 2u * 20u);
  std::set<std::string> names;
  for (const PlannedRun& r : runs) names.insert(r.name);
  for (const char* name : {"A_seed1_narrowing", "A_seed5_straight", "A_C_range_seed3_narrowing",
                           "B_seed1_straight", "C_seed2_narrowing", "C_seed5_straight",
                           "A_fit_seed20_straight"}) {
    EXPECT_TRUE(names.count(name)) << name;
  }
  for (const PlannedRun& r : runs) {
    EXPECT_EQ(r.config.body.segments, 12);
    EXPECT_EQ(r.config.pipe.preset, r.pipe);
    EXPECT_EQ(r.config.pipe.narrowings.size(), r.pipe == "paper_narrowing" ? 1u : 0u);
    EXPECT_EQ(r.config.output.dir, (fs::path("out") / r.name).string());
    ASSERT_TRUE(r.seed.has_value()) << r.name;
    EXPECT_EQ(r.config.seed, *r.seed);
    // Seeds 1..20 are the k = 0..19th: the k-th starts k * 0.1 um along.
    EXPECT_EQ(r.config.body.start_m, static_cast<double>(*r.seed - 1) * 1e-7) << r.name;
  }
  // A with C's range spans -80..50 N with eq. 6's share of the cycle clipped.
  const SineConfig& s = plan.entries[1].controller.sine;
  EXPECT_NEAR(s.offset_N - s.amplitude_N, -80.0, 1e-9);
  EXPECT_EQ(s.clip_N, 50.0);
  EXPECT_NEAR((s.clip_N - s.offset_N) / s.amplitude_N, 42.5 / 70.0, 1e-3);
  // A_fit is the paper's pipeline: a sine fitted to C's segment 6 in the narrowing pipe.
  const PlanEntry& fitted = plan.entries.back();
  ASSERT_TRUE(fitted.fit.has_value());
  EXPECT_EQ(fitted.paper, "A");
  EXPECT_EQ(fitted.controller.type, "sine");
  EXPECT_EQ(fitted.fit->entry, "C");
  EXPECT_EQ(fitted.fit->segment, 6);
  EXPECT_EQ(fitted.fit->pipe, "paper_narrowing");
}

TEST(Plan, FitMapsNameTheirSourceWithDefaults) {
  const Plan plan = parse_plan(
      "runs:\n  - {name: C, controller: {type: shc_feedback}}\n"
      "  - {name: A_fit, fit: {entry: C}}\n"
      "  - {name: A_fit4, fit: {entry: C, segment: 4, pipe: straight}}\n",
      "plan.yaml");
  EXPECT_FALSE(plan.entries[0].fit.has_value());
  ASSERT_TRUE(plan.entries[1].fit.has_value());
  EXPECT_EQ(plan.entries[1].fit->entry, "C");
  EXPECT_EQ(plan.entries[1].fit->segment, 6);
  EXPECT_EQ(plan.entries[1].fit->pipe, "paper_narrowing");
  EXPECT_EQ(plan.entries[2].fit->segment, 4);
  EXPECT_EQ(plan.entries[2].fit->pipe, "straight");
}

TEST(Plan, BadFitMapsNameTheLineAndTheKey) {
  const std::string c = "runs:\n  - {name: C, controller: {type: shc_feedback}}\n  - name: F\n";
  struct Case {
    std::string yaml, where, key, what;
  };
  const std::vector<Case> cases = {
      {c + "    fit: {entry: C, segmnt: 6}\n", "plan.yaml:4", "runs[1].fit.segmnt", "unknown key"},
      {c + "    fit: C\n", "plan.yaml:4", "runs[1].fit", "expected a map"},
      {c + "    fit: {segment: 6}\n", "plan.yaml:4", "runs[1].fit.entry", "missing"},
      {c + "    fit: {entry: D}\n", "plan.yaml:4", "runs[1].fit.entry", "another entry of the plan, got 'D'"},
      {c + "    fit: {entry: F}\n", "plan.yaml:4", "runs[1].fit.entry", "another entry"},
      {c + "    fit: {entry: C, segment: 13}\n", "plan.yaml:4", "runs[1].fit.segment", "1..12"},
      {c + "    fit: {entry: C, segment: 2.5}\n", "plan.yaml:4", "runs[1].fit.segment", "1..12"},
      {"runs:\n  - {name: C, controller: {type: shc_feedback}, pipes: [straight]}\n  - name: F\n"
       "    fit: {entry: C}\n",
       "plan.yaml:4", "runs[1].fit.pipe", "does not run in the pipe 'paper_narrowing'"},
      // The source must be an SHC controller: a sine has no output to fit that it lacks.
      {"runs:\n  - {name: A}\n  - name: F\n    fit: {entry: A}\n", "plan.yaml:4", "runs[1].fit.entry",
       "must be an SHC one"},
      // The fitted entry itself must be a sine.
      {c + "    controller: {type: shc}\n    fit: {entry: C}\n", "plan.yaml:5", "runs[1].fit",
       "controller.type must be sine, not shc"},
  };
  for (const Case& k : cases) {
    EXPECT_THAT(error_of(k.yaml), AllOf(HasSubstr(k.where + ": " + k.key + ": "), HasSubstr(k.what))) << k.yaml;
  }
}

TEST(Plan, ControllerOverridesApplyOnTopOfTheBase) {
  const Plan plan = parse_plan(R"(base:
  controller: {sine: {frequency_Hz: 0.5, clip_N: 40}}
seeds: [7, 3]
runs:
  - name: a
    controller: {sine: {clip_N: 45}}
    pipes: [straight]
  - name: b
    controller: {type: shc}
)",
                               "plan.yaml");
  EXPECT_EQ(plan.seeds, (std::vector<std::uint64_t>{7, 3}));
  EXPECT_EQ(plan.entries[0].controller.sine.frequency_Hz, 0.5);
  EXPECT_EQ(plan.entries[0].controller.sine.clip_N, 45.0);
  EXPECT_EQ(pipe_names(plan.entries[0]), std::vector<std::string>{"straight"});
  EXPECT_EQ(plan.entries[1].controller.type, "shc");
  EXPECT_EQ(plan.entries[1].controller.sine.clip_N, 40.0);
  EXPECT_EQ(pipe_names(plan.entries[1]), (std::vector<std::string>{"paper_narrowing", "straight"}));
  EXPECT_EQ(expand(plan, "o").back().name, "b_seed3_straight");
}

// A pipe may be any pipe config under a name: its keys override the preset's as in a config.
TEST(Plan, PipeMapsAreAnyPipeConfig) {
  const Plan plan = parse_plan(R"(runs:
  - name: a
    pipes:
      - straight
      - name: deep
        preset: paper_narrowing
        narrowings: [{start_m: 0.5, length_m: 0.4, min_radius_m: 0.024}]
)",
                               "plan.yaml");
  ASSERT_EQ(pipe_names(plan.entries[0]), (std::vector<std::string>{"straight", "deep"}));
  const PipeConfig& deep = plan.entries[0].pipes[1].config;
  EXPECT_EQ(deep.preset, "paper_narrowing");
  ASSERT_EQ(deep.narrowings.size(), 1u);
  EXPECT_EQ(deep.narrowings[0].min_radius_m, 0.024);
  EXPECT_EQ(deep.narrowings[0].start_m, 0.5);
  const auto runs = expand(plan, "o");
  EXPECT_EQ(runs.back().name, "a_deep");
  EXPECT_EQ(runs.back().config.pipe.narrowings[0].length_m, 0.4);
  EXPECT_THAT(error_of("runs:\n  - name: a\n    pipes:\n      - name: bad\n        radius_m: -1\n"),
              AllOf(HasSubstr("plan.yaml:5"), HasSubstr("runs[0].pipes[0].radius_m")));
  EXPECT_THAT(error_of("runs: [{name: a, pipes: [{preset: straight}]}]\n"),
              HasSubstr("runs[0].pipes[0].name: missing"));
}

// With a start offset every entry runs once per seed, the k-th seed's runs k offsets along;
// without one, a deterministic entry runs once, at the base's start.
TEST(Plan, StartOffsetsGiveEveryEntryOneRunPerSeed) {
  const std::string runs =
      "runs:\n  - {name: a, pipes: [straight]}\n"
      "  - {name: b, controller: {type: shc}, pipes: [straight]}\n";
  const std::string base = "base:\n  body: {start_m: 0.25}\nseeds: [7, 3]\n";
  const auto with = expand(parse_plan(base + "start_offset_m: 2.0e-7\n" + runs, "plan.yaml"), "o");
  ASSERT_EQ(with.size(), 4u);
  const std::vector<std::pair<std::string, double>> expected = {
      {"a_seed7_straight", 0.25}, {"a_seed3_straight", 0.25 + 2e-7},
      {"b_seed7_straight", 0.25}, {"b_seed3_straight", 0.25 + 2e-7}};
  for (std::size_t r = 0; r < with.size(); ++r) {
    EXPECT_EQ(with[r].name, expected[r].first);
    EXPECT_EQ(with[r].config.body.start_m, expected[r].second) << with[r].name;
  }
  const auto without = expand(parse_plan(base + runs, "plan.yaml"), "o");
  ASSERT_EQ(without.size(), 3u);
  EXPECT_EQ(without[0].name, "a_straight");
  EXPECT_FALSE(without[0].seed.has_value());
  for (const PlannedRun& r : without) EXPECT_EQ(r.config.body.start_m, 0.25) << r.name;
}

TEST(Plan, ErrorsNameTheFileTheLineAndTheKey) {
  std::string many_seeds = "0";
  for (int seed = 1; seed <= 10000; ++seed) many_seeds += ", " + std::to_string(seed);
  struct Case {
    std::string yaml, where, key, what;
  };
  const std::vector<Case> cases = {
      {"bases: {}\nruns: [{name: a}]\n", "plan.yaml:1", "bases", "unknown key"},
      {"runs:\n  - name: a\n    contoller: {}\n", "plan.yaml:3", "runs[0].contoller",
       "allowed in runs[0]: name"},
      // Inside base, parse_config's own checks, at the plan's lines.
      {"seeds: [1]\nbase:\n  seed: 2\n  body:\n    segmnts: 3\nruns: [{name: a}]\n", "plan.yaml:5",
       "base.body.segmnts", "unknown key"},
      {"base:\n  sim: {duration_s: soon}\nruns: [{name: a}]\n", "plan.yaml:2", "base.sim.duration_s",
       "expected a number"},
      {"base:\n  sim:\n    duration_s: -1\nruns: [{name: a}]\n", "plan.yaml:3", "base.sim.duration_s", "> 0"},
      {"base:\n  output: {dir: elsewhere}\nruns: [{name: a}]\n", "plan.yaml:2", "base.output.dir",
       "a directory of its own"},
      {"base:\n  pipe: {preset: straight}\nruns: [{name: a}]\n", "plan.yaml:2", "base.pipe",
       "per entry"},
      {"runs:\n  - name: a\n    controller: {sine: {amplitud_N: 3}}\n", "plan.yaml:3",
       "runs[0].controller.sine.amplitud_N", "unknown key"},
      {"runs:\n  - name: a\n    controller: {sine: {amplitude_N: \"70\"}}\n", "plan.yaml:3",
       "runs[0].controller.sine.amplitude_N", "string"},
      {"runs:\n  - name: a\n    controller:\n      sine:\n        amplitude_N: -1\n", "plan.yaml:5",
       "runs[0].controller.sine.amplitude_N", "in [0, 1.0e+05]"},
      {"runs:\n  - name: a\n    controller: {type: shcc}\n", "plan.yaml:3", "runs[0].controller.type",
       "one of"},
      // Its run directories must fit a file name (found by tests/fuzz_configs.py).
      {"runs:\n  - name: " + std::string(201, 'a') + "\n", "plan.yaml:2", "runs[0].name", "at most 200 characters"},
      {"runs:\n  - name: a\n    controller: {sine.amplitude_N: 3}\n", "plan.yaml:3",
       "runs[0].controller.sine.amplitude_N", "plain name"},
      {"runs:\n  - name: a\n    controller:\n      type: sine\n      type: shc\n", "plan.yaml:5",
       "runs[0].controller.type", "duplicate key"},
      // An SHC entry on a body without whole waves of 4 segments, before anything runs.
      {"base:\n  body: {segments: 7}\nruns:\n  - name: b\n    controller: {type: shc}\n",
       "plan.yaml:2", "base.body.segments", "controller.shc.waves"},
      // The entry sets max_N; the min_N it conflicts with is the base's.
      {"base:\n  controller:\n    limits:\n      min_N: 40\nruns:\n  - name: a\n    controller:\n"
       "      limits: {max_N: 30}\n",
       "plan.yaml:4", "base.controller.limits.min_N", "must be < controller.limits.max_N = 30"},
      {"seeds: [1, x]\nruns: [{name: a}]\n", "plan.yaml:1", "seeds[1]", "non-negative integer"},
      {"seeds: [" + many_seeds + "]\nruns: [{name: a}]\n", "plan.yaml:1", "seeds", "at most 10000 seeds, got 10001"},
      {"seeds: [1, 1]\nruns: [{name: a}]\n", "plan.yaml:1", "seeds[1]", "duplicate"},
      {"start_offset_m: -1e-7\nruns: [{name: a}]\n", "plan.yaml:1", "start_offset_m", "[0, 0.001]"},
      {"start_offset_m: 0.01\nruns: [{name: a}]\n", "plan.yaml:1", "start_offset_m", "[0, 0.001]"},
      {"start_offset_m: .nan\nruns: [{name: a}]\n", "plan.yaml:1", "start_offset_m", "[0, 0.001]"},
      {"start_offset_m: \"1e-7\"\nruns: [{name: a}]\n", "plan.yaml:1", "start_offset_m", "got"},
      {"runs: [{name: a}]\nrun_time_limit_s: 0\n", "plan.yaml:2", "run_time_limit_s", "(0, 1e9] s, got '0'"},
      {"runs: [{name: a}]\nrun_time_limit_s: 2e9\n", "plan.yaml:2", "run_time_limit_s", "(0, 1e9] s"},
      {"runs: [{name: a}]\nrun_time_limit_s: .inf\n", "plan.yaml:2", "run_time_limit_s", "(0, 1e9] s"},
      {"runs: [{name: a}]\nrun_time_limit_s: soon\n", "plan.yaml:2", "run_time_limit_s", "got 'soon'"},
      {"runs: [{name: a, pipes: [bent]}]\n", "plan.yaml:1", "runs[0].pipes[0]", "paper_narrowing"},
      {"runs: [{name: a b}]\n", "plan.yaml:1", "runs[0].name", "letters"},
      {"runs: [{name: a}, {name: a}]\n", "plan.yaml:1", "runs[1].name", "duplicate"},
      {"runs: [{name: a, paper: B}]\n", "plan.yaml:1", "runs[0].paper", "A or C"},
      {"runs: [{label: x}]\n", "plan.yaml:1", "runs[0].name", "missing"},
      {"runs: [{name: a, label: \"x\\n| y\"}]\n", "plan.yaml:1", "runs[0].label", "must be one line"},
      {"seeds: [1]\n", "plan.yaml", "runs", "non-empty list"},
  };
  for (const Case& c : cases) {
    EXPECT_THAT(error_of(c.yaml), AllOf(HasSubstr(c.where + ": " + c.key + ": "), HasSubstr(c.what))) << c.yaml;
  }
  EXPECT_THAT(error_of("{runs: [{name: a}]}"), HasSubstr("block style"));
  EXPECT_THAT(error_of("runs: [\n"), AllOf(HasSubstr("plan.yaml:"), HasSubstr("invalid YAML")));
  EXPECT_THAT(error_of("- 1\n"), HasSubstr("must be a map"));
}

TEST(Plan, ARunThatStartsInTheWallNamesItselfAndItsOffset) {
  // Offsets of 1 mm move the 300th seed's body into the narrowing (from 0.76 m on).
  std::string seeds = "1";
  for (int seed = 2; seed <= 500; ++seed) seeds += ", " + std::to_string(seed);
  const Plan plan =
      parse_plan("start_offset_m: 0.001\nseeds: [" + seeds + "]\nruns:\n  - {name: a, pipes: [paper_narrowing]}\n",
                 "plan.yaml");
  try {
    expand(plan, "out");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "base.body.start_m");
    EXPECT_THAT(e.what(), AllOf(HasSubstr("plan.yaml (run a seed 300 narrowing, started 299 start_offset_m further"),
                                HasSubstr("inside the pipe wall")));
  }
}

// Two entries or pipes that make one run name are named, with the plan's file and key.
TEST(Plan, RunsOfOneNameNameTheirEntriesAndPipes) {
  const Plan plan = parse_plan("runs:\n  - {name: a, pipes: [paper_narrowing, {name: narrowing, radius_m: 0.04}]}\n",
                               "plan.yaml");
  try {
    expand(plan, "out");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("plan.yaml: runs[0].name: runs[0] (a) in pipe paper_narrowing and runs[0] (a) "
                                          "in pipe narrowing both make a run named a_narrowing")));
  }
}

TEST(Plan, LoadNamesTheMissingFile) {
  EXPECT_THROW(
      {
        try {
          load_plan("absent_plan.yaml");
        } catch (const ConfigError& e) {
          EXPECT_THAT(e.what(), HasSubstr("absent_plan.yaml"));
          throw;
        }
      },
      ConfigError);
}

TEST(Reproduce, ResultsDoNotDependOnTheThreadCount) {
  const fs::path dir = scratch_dir();
  const Plan plan = parse_plan(kTinyPlan, "tiny");
  const Reproduction one = run_plan(plan, dir / "jobs1", 1);
  const Reproduction two = run_plan(plan, dir / "jobs2", 2);
  ASSERT_EQ(one.runs.size(), 4u);
  ASSERT_TRUE(one.all_ok() && two.all_ok());
  for (std::size_t r = 0; r < one.runs.size(); ++r) {
    const std::string& name = one.runs[r].name;
    EXPECT_FALSE(one.outcomes[r].skipped || two.outcomes[r].skipped);
    EXPECT_EQ(one.outcomes[r].summary, two.outcomes[r].summary);
    EXPECT_EQ(read_file(dir / "jobs1" / name / "series.csv"),
              read_file(dir / "jobs2" / name / "series.csv"))
        << name;
  }
  EXPECT_EQ(read_file(dir / "jobs1" / "comparison.json"),
            read_file(dir / "jobs2" / "comparison.json"));
  EXPECT_EQ(read_file(dir / "jobs1" / "comparison.md"), read_file(dir / "jobs2" / "comparison.md"));
}

// run_time_limit_s (under MPI, how long a run may take) is read, and no result holds it:
// the files of a plan with it are those of the plan without it, byte for byte.
TEST(Reproduce, ThePlansRunTimeLimitIsInNoResult) {
  const std::string plan = "base:\n  sim: {duration_s: 0.1}\nruns: [{name: a, pipes: [straight]}]\n";
  EXPECT_FALSE(parse_plan(plan, "plan.yaml").run_time_limit_s.has_value());
  const Plan limited = parse_plan(plan + "run_time_limit_s: 30\n", "plan.yaml");
  EXPECT_EQ(limited.run_time_limit_s, 30.0);
  const fs::path dir = scratch_dir();
  ASSERT_TRUE(run_plan(limited, dir / "limited", 1).all_ok());
  ASSERT_TRUE(run_plan(parse_plan(plan, "plan.yaml"), dir / "plain", 1).all_ok());
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir / "limited")) {
    const std::string file = entry.path().filename().string();
    if (!entry.is_regular_file() || file == ".wormtune.lock" || file == "timing.json") continue;  // wall times
    const fs::path name = fs::relative(entry.path(), dir / "limited");
    std::string text = read_file(entry.path());  // a run's output.dir aside
    for (auto at = text.find("/limited/"); at != std::string::npos; at = text.find("/limited/")) text.replace(at, 9, "/plain/");
    EXPECT_EQ(text, read_file(dir / "plain" / name)) << name;
    EXPECT_THAT(text, Not(HasSubstr("run_time_limit"))) << name;
    ++files;
  }
  EXPECT_EQ(files, 5u);  // comparison.json, comparison.md, the run's summary, config, series
}

TEST(Reproduce, ResumeSkipsRunsFinishedWithTheSameConfig) {
  const fs::path dir = scratch_dir();
  Plan plan = parse_plan(kTinyPlan, "tiny");
  const Reproduction first = run_plan(plan, dir, 2);
  const fs::path summary = dir / "A_straight" / "summary.json";
  const auto written = fs::last_write_time(summary);

  plan.entries[1].controller.sine.frequency_Hz = 1.1;  // only the second entry changes
  const Reproduction again = run_plan(plan, dir, 2);
  for (std::size_t r = 0; r < again.runs.size(); ++r) {
    const bool changed = again.runs[r].entry == 1;
    EXPECT_EQ(again.outcomes[r].skipped, !changed) << again.runs[r].name;
    if (!changed) {
      EXPECT_EQ(again.outcomes[r].summary, first.outcomes[r].summary);
    }
  }
  EXPECT_EQ(fs::last_write_time(summary), written);

  // The same directory by another name is the same run: output.dir is not compared, and
  // the resolved config is rewritten to name the directory as it is now called.
  const fs::path renamed_dir = dir / "." / "A_straight" / "..";
  const Reproduction renamed = run_plan(plan, renamed_dir, 2);
  for (std::size_t r = 0; r < renamed.runs.size(); ++r) {
    EXPECT_TRUE(renamed.outcomes[r].skipped) << renamed.runs[r].name;
  }
  EXPECT_EQ(fs::last_write_time(summary), written);
  EXPECT_EQ(load_config(dir / "A_straight" / "config.resolved.yaml").output.dir, (renamed_dir / "A_straight").string());

  // A result of another version is not taken: its program may have changed.
  json older = json::parse(read_file(summary));
  older["wormtune_version"] = "0.0.1";
  std::ofstream(summary) << older.dump(2);
  const Reproduction newer = run_plan(plan, dir, 2);
  for (std::size_t r = 0; r < newer.runs.size(); ++r) {
    EXPECT_EQ(newer.outcomes[r].skipped, newer.runs[r].name != "A_straight") << newer.runs[r].name;
  }
}

TEST(Reproduce, ComparisonHasEveryTable3Quantity) {
  const fs::path dir = scratch_dir();
  const Reproduction r = run_plan(parse_plan(kTinyPlan, "tiny"), dir, 2);
  const json c = json::parse(read_file(dir / "comparison.json"));
  EXPECT_EQ(c, r.comparison);

  std::map<std::string, json> by_key;
  for (const json& q : c["quantities"]) by_key[q["key"]] = q;
  for (const char* key :
       {"speed_straight", "speed_narrowing", "slip_loss", "cot_steady", "cot_max"}) {
    ASSERT_TRUE(by_key.count(key)) << key;
    const json& q = by_key[key];
    EXPECT_TRUE(q["paper"]["A"]["value"].is_number() && q["paper"]["C"]["value"].is_number())
        << key;
    for (const char* entry : {"A", "wide"}) {
      const json& ours = q["ours"][entry];
      EXPECT_EQ(ours["n"], 1) << key << " " << entry;
      EXPECT_TRUE(ours["mean"].is_number()) << key << " " << entry;
      EXPECT_TRUE(ours["sd"].is_null()) << key << " " << entry;  // one run: no spread
    }
  }
  EXPECT_EQ(by_key["speed_straight"]["paper"]["C"]["value"], 160.0);
  EXPECT_EQ(by_key["cot_max"]["paper"]["A"]["text"], "> 30");
  // Ours in the table's units: mm/s from the summaries' m/s.
  const json& speed = by_key["speed_straight"]["ours"]["A"]["mean"];
  const auto straight = std::find_if(r.runs.begin(), r.runs.end(),
                                     [](const PlannedRun& p) { return p.name == "A_straight"; });
  EXPECT_DOUBLE_EQ(speed.get<double>(),
                   r.outcomes[straight - r.runs.begin()].summary["speed_mps"].get<double>() * 1e3);

  // The C/A ratios of slip loss, steady and max COT, each against the paper's.
  ASSERT_EQ(c["ratios"].size(), 3u);
  EXPECT_EQ(c["ratios"][0]["quantity"], "slip_loss");
  EXPECT_EQ(c["ratios"][0]["paper"], 0.6);
  const json& slip = by_key["slip_loss"]["ours"];
  EXPECT_DOUBLE_EQ(c["ratios"][0]["ours"][0]["value"].get<double>(),
                   slip["wide"]["mean"].get<double>() / slip["A"]["mean"].get<double>());

  const std::string md = read_file(dir / "comparison.md");
  for (const char* text :
       {"| speed, straight pipe | mm/s | 100 | 160 |", "| ratio | paper C / A | wide / A |",
        "## How each value is measured", "## Differences explained", "**Ordering"}) {
    EXPECT_THAT(md, HasSubstr(text));
  }
}

// The C entry against each other one: the difference of the means and its standard error,
// sqrt(sd^2/n + sd'^2/n'), from the summaries of the runs of each entry.
TEST(Reproduce, DifferencesCarryTheirStandardErrors) {
  const Plan plan = parse_plan(R"(seeds: [1, 2, 3]
start_offset_m: 1.0e-7
runs:
  - {name: a, paper: A, pipes: [straight]}
  - {name: c, paper: C, pipes: [straight]}
)",
                               "plan.yaml");
  const auto runs = expand(plan, "o");
  ASSERT_EQ(runs.size(), 6u);
  const std::vector<double> speeds = {0.150, 0.152, 0.157, 0.160, 0.161, 0.165};  // a, a, a, c, c, c
  std::vector<RunOutcome> outcomes;
  for (double v : speeds) outcomes.push_back({{{"status", "ok"}, {"speed_mps", v}}, false, {}, 0});
  const json c = compare(plan, runs, outcomes);
  const json& d = c["differences"][0];
  EXPECT_EQ(d["quantity"], "speed_straight");
  ASSERT_EQ(d["ours"].size(), 1u);
  EXPECT_EQ(d["ours"][0]["minuend"], "c");
  EXPECT_EQ(d["ours"][0]["subtrahend"], "a");
  // Means 153 and 162 mm/s, sds sqrt(13) and sqrt(7) mm/s.
  EXPECT_NEAR(d["ours"][0]["value"].get<double>(), 9.0, 1e-9);
  EXPECT_NEAR(d["ours"][0]["se"].get<double>(), std::sqrt(13.0 / 3 + 7.0 / 3), 1e-9);
  EXPECT_THAT(comparison_tables(c), AllOf(HasSubstr("| difference | unit | c - a |"),
                                          HasSubstr("| speed, straight pipe | mm/s | +9.0 ± 2.6 |")));
  // Without a spread there is no standard error.
  const json& slip = c["differences"][2]["ours"][0];
  EXPECT_TRUE(slip["value"].is_null() && slip["se"].is_null());
}

TEST(Reproduce, FailedRunsKeepTheirSummaryAndLeaveTheComparison) {
  const fs::path dir = scratch_dir();
  // 1 kN drives the segments to their length limits: the simulation stops (no exception).
  const Plan plan = parse_plan(R"(base:
  sim: {duration_s: 1.0}
runs:
  - {name: ok, pipes: [straight]}
  - {name: violent, controller: {sine: {amplitude_N: 1000, clip_N: 1000, ramp_s: 0}}, pipes: [straight]}
)",
                               "plan.yaml");
  const Reproduction r = run_plan(plan, dir, 2);
  EXPECT_FALSE(r.all_ok());
  EXPECT_TRUE(r.outcomes[0].ok());
  EXPECT_EQ(r.outcomes[1].summary["status"], "length_limit");
  for (const PlannedRun& run : r.runs) {
    EXPECT_TRUE(fs::exists(dir / run.name / "summary.json")) << run.name;
  }

  const json& speed = r.comparison["quantities"][0]["ours"];
  EXPECT_EQ(speed["ok"]["n"], 1);
  EXPECT_EQ(speed["violent"]["n"], 0);
  EXPECT_EQ(speed["violent"]["runs"], 1);
  EXPECT_THAT(read_file(dir / "comparison.md"),
              AllOf(HasSubstr("## Failed runs"), HasSubstr("violent_straight: length_limit")));
}

// A run that throws gets a summary.json with status "error" and the reason, and no config
// to resume from, so that the next reproduction runs it again. A valid config throws only
// when the run cannot get its resources, which the stand-in simulation here plays.
TEST(Reproduce, RunsThatThrowAreRecordedAsErrorsAndRetried) {
  const fs::path dir = scratch_dir();
  const Plan plan = parse_plan(R"(base:
  sim: {duration_s: 0.01}
runs:
  - {name: huge, pipes: [straight]}
)",
                               "plan.yaml");
  const auto out_of_memory = [](const Config&, const SimulateOptions&) -> wormtune::Run { throw std::runtime_error("no memory for the run"); };
  const Reproduction r = reproduce(plan, {.out = dir, .jobs = 1, .progress = {}, .simulate = out_of_memory, .shard = {}});
  EXPECT_FALSE(r.all_ok());
  EXPECT_EQ(r.outcomes[0].summary["status"], "error");
  EXPECT_EQ(r.outcomes[0].summary["reason"], "no memory for the run");
  const fs::path run_dir = dir / "huge_straight";
  EXPECT_TRUE(fs::exists(run_dir / "summary.json"));
  EXPECT_FALSE(fs::exists(run_dir / "config.resolved.yaml"));

  const json& speed = r.comparison["quantities"][0]["ours"];
  EXPECT_EQ(speed["huge"]["n"], 0);
  EXPECT_EQ(speed["huge"]["runs"], 1);
  EXPECT_THAT(read_file(dir / "comparison.md"), HasSubstr("huge_straight: error"));

  // The next reproduction runs it again (it is not skipped), and then it is done.
  const Reproduction again = run_plan(plan, dir, 1);
  EXPECT_FALSE(again.outcomes[0].skipped);
  EXPECT_TRUE(again.outcomes[0].ok()) << again.outcomes[0].summary["reason"];
  EXPECT_TRUE(run_plan(plan, dir, 1).outcomes[0].skipped);
}

// In memory (an objective's runs), running out of memory is not a failed run to score: it
// stops the job, naming the run and its point, so that a resume computes the point again.
TEST(Runner, AnInMemoryRunOutOfMemoryStopsTheJob) {
  RunSpec spec{.name = "r", .title = "narrowing seed 1", .config = Config{}, .context = "controller.shc.gamma=2"};
  spec.config.sim.duration_s = 0.01;
  const auto no_memory = [](const Config&, const SimulateOptions&) -> wormtune::Run { throw std::bad_alloc(); };
  try {
    run_all({spec}, {.jobs = 1, .write_files = false, .progress = {}, .simulate = no_memory});
    ADD_FAILURE() << "scored as a failed run";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("'narrowing seed 1' (at controller.shc.gamma=2): out of memory"), HasSubstr("to resume")));
  }
}

// The whole default reproduction: every run finishes and every controller gets every
// Table 3 quantity, the noise-driven ones with a spread over the seeds.
// C over two seeds in the narrowing pipe, 7 s (the ramp, two periods, then the fit's
// window), and a sine fitted to its segment 6 in both pipes.
const std::string kFitPlan = R"(base:
  sim: {duration_s: 7.0}
  output: {every_s: 0.01}
seeds: [1, 2]
runs:
  - name: C
    paper: C
    controller: {type: shc_feedback}
    pipes: [paper_narrowing]
  - name: A_fit
    paper: A
    fit: {entry: C, segment: 6, pipe: paper_narrowing}
)";

TEST(Reproduce, AFittedEntryRunsTheSineFittedToItsSourceAndResumes) {
  const fs::path dir = scratch_dir();
  const Plan plan = parse_plan(kFitPlan, "fit plan");
  const Reproduction r = run_plan(plan, dir, 2);
  ASSERT_TRUE(r.all_ok());
  ASSERT_EQ(r.runs.size(), 4u);  // C in one pipe over two seeds; the deterministic sine once per pipe

  // The fit, made independently from C's run directories, is the one written and run.
  std::vector<ForceTrace> traces;
  for (const char* run : {"C_seed1_narrowing", "C_seed2_narrowing"}) {
    traces.push_back(read_run_directory(dir / run).trace);
  }
  const std::vector<std::uint64_t> seeds = {1, 2};
  const SineFitReport expected = fit_sine_report(traces, seeds, SineConfig{}, FitSineRequest{});
  const json file = json::parse(read_file(dir / "fit_A_fit.json"));
  EXPECT_EQ(file["fit"]["A_N"]["value"].get<double>(), expected.pooled.A.value);
  EXPECT_EQ(file["source"]["seeds"], json(seeds));
  // C's segment 6 swings by tens of newtons at about the sine's rate: not eq. 6's defaults.
  EXPECT_GT(expected.fitted.amplitude_N, 20.0);
  EXPECT_LT(expected.fitted.amplitude_N, 90.0);
  EXPECT_NE(expected.fitted.amplitude_N, SineConfig{}.amplitude_N);
  EXPECT_GT(expected.fitted.frequency_Hz, 0.7);
  EXPECT_LT(expected.fitted.frequency_Hz, 1.3);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    if (plan.entries[r.runs[i].entry].name != "A_fit") continue;
    const SineConfig& run = load_config(dir / r.runs[i].name / "config.resolved.yaml").controller.sine;
    EXPECT_EQ(run.amplitude_N, expected.fitted.amplitude_N) << r.runs[i].name;
    EXPECT_EQ(run.offset_N, expected.fitted.offset_N) << r.runs[i].name;
    EXPECT_EQ(run.clip_N, expected.fitted.clip_N) << r.runs[i].name;
    EXPECT_EQ(run.frequency_Hz, expected.fitted.frequency_Hz) << r.runs[i].name;
    EXPECT_EQ(run.waves, expected.fitted.waves) << r.runs[i].name;
    EXPECT_EQ(r.runs[i].config.controller.sine.amplitude_N, expected.fitted.amplitude_N);
  }

  // comparison.json reports the fit beside the paper's ratios; C is compared with A_fit.
  const json& fit = r.comparison["fits"].at(0);
  EXPECT_EQ(fit["entry"], "A_fit");
  EXPECT_EQ(fit["source"], "C");
  EXPECT_EQ(fit["b_over_A"]["value"].get<double>(), expected.pooled.b_over_A());
  EXPECT_EQ(fit["b_over_A"]["paper"], 0.10);
  EXPECT_EQ(fit["c_over_A"]["paper"], 0.70);
  EXPECT_EQ(fit["A_N"]["se"].get<double>(), expected.pooled.A.se);
  EXPECT_EQ(fit["A_N"]["over_seeds"]["sd"].get<double>(), expected.A.sd);
  EXPECT_EQ(r.comparison["ratios"][0]["ours"][0]["denominator"], "A_fit");
  EXPECT_THAT(read_file(dir / "comparison.md"), HasSubstr("Fit of A_fit to C's segment 6"));

  // A rerun skips every run, the fitted ones too: the fit comes out the same.
  const auto written = fs::last_write_time(dir / "A_fit_straight" / "summary.json");
  const Reproduction again = run_plan(plan, dir, 1);
  for (std::size_t i = 0; i < again.runs.size(); ++i) {
    EXPECT_TRUE(again.outcomes[i].skipped) << again.runs[i].name;
  }
  EXPECT_EQ(fs::last_write_time(dir / "A_fit_straight" / "summary.json"), written);
  EXPECT_EQ(json::parse(read_file(dir / "fit_A_fit.json")), file);

  // A source run whose series.csv was truncated, or edited to the same size, is not
  // believed: it runs again and says why, and the fit comes out the same.
  const std::string series = read_file(dir / "C_seed1_narrowing" / "series.csv");
  std::ofstream(dir / "C_seed1_narrowing" / "series.csv") << series.substr(0, series.size() / 2);
  std::string edited = read_file(dir / "C_seed2_narrowing" / "series.csv");
  const auto digit = edited.find_first_of("123456789", edited.size() / 2);
  edited[digit] = edited[digit] == '1' ? '2' : '1';
  std::ofstream(dir / "C_seed2_narrowing" / "series.csv") << edited;
  const Reproduction checked = run_plan(plan, dir, 1);
  for (std::size_t i = 0; i < checked.runs.size(); ++i) {
    const std::string& name = checked.runs[i].name;
    EXPECT_EQ(checked.outcomes[i].skipped, name.starts_with("A_fit")) << name;
    if (name == "C_seed1_narrowing") {
      EXPECT_THAT(checked.outcomes[i].redone, HasSubstr("series.csv is " + std::to_string(series.size() / 2) + " bytes"));
    }
    if (name == "C_seed2_narrowing") {
      EXPECT_THAT(checked.outcomes[i].redone, HasSubstr("series.csv does not match the checksum"));
    }
  }
  EXPECT_EQ(read_file(dir / "C_seed1_narrowing" / "series.csv"), series);
  EXPECT_EQ(json::parse(read_file(dir / "fit_A_fit.json")), file);
  // Read as a fit's source, a changed run directory is refused.
  std::ofstream(dir / "C_seed1_narrowing" / "series.csv") << series.substr(0, series.size() / 2);
  EXPECT_THROW(read_run_directory(dir / "C_seed1_narrowing"), FitInputError);
}

TEST(Reproduce, AFitWithoutSourceRunsFailsItsEntryByName) {
  const fs::path dir = scratch_dir();
  ReproduceOptions options{.out = dir, .jobs = 1, .progress = {}, .simulate = {}, .shard = {}};
  options.simulate = [](const Config& config, const SimulateOptions& o) -> wormtune::Run {
    if (config.controller.type != "sine") throw std::runtime_error("out of memory");
    return simulate(config, o);
  };
  const Reproduction r = reproduce(parse_plan(kFitPlan, "fit plan"), options);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const bool fitted = r.runs[i].name.rfind("A_fit", 0) == 0;
    EXPECT_EQ(r.outcomes[i].summary["status"], fitted ? "fit_failed" : "error") << r.runs[i].name;
    EXPECT_FALSE(fs::exists(dir / r.runs[i].name / "summary.json") && fitted) << r.runs[i].name;
  }
  EXPECT_EQ(r.comparison["fits"][0]["status"], "fit_failed");
  EXPECT_THAT(r.comparison["fits"][0]["reason"].get<std::string>(), HasSubstr("no run of C"));
  EXPECT_THAT(read_file(dir / "comparison.md"), HasSubstr("failed, no run of C"));
}

TEST(Reproduce, DefaultPlanGivesEveryQuantityForEveryController) {
  const fs::path dir = scratch_dir();
  Plan plan = default_plan();
  plan.seeds.resize(2);  // of its 20, so that each entry has a spread (all 20: cli_reproduce_matches_committed)
  const Reproduction r = run_plan(plan, dir, 2);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    EXPECT_TRUE(r.outcomes[i].ok()) << r.runs[i].name << ": " << r.outcomes[i].summary["reason"];
  }
  for (const json& q : r.comparison["quantities"]) {
    for (const auto& [entry, ours] : q["ours"].items()) {
      EXPECT_EQ(ours["n"], ours["runs"]) << q["key"] << " " << entry;
      EXPECT_TRUE(ours["sd"].is_number()) << q["key"] << " " << entry;
    }
  }
  ASSERT_EQ(r.comparison["fits"].size(), 1u);
  EXPECT_EQ(r.comparison["fits"][0]["status"], "ok") << r.comparison["fits"][0]["reason"];
  for (const json& ratio : r.comparison["ratios"]) {
    ASSERT_EQ(ratio["ours"].size(), 3u);  // C / A, C / A_C_range and C / A_fit
    for (const json& pair : ratio["ours"]) {
      EXPECT_TRUE(pair["value"].is_number()) << ratio["quantity"];
    }
  }
}

}  // namespace
}  // namespace wormtune
