// The objective layer and the tuner (optim/tune/parameters.h, objective.h, tune_job.h, tune.h):
// log scales, determinism across thread counts, memoisation, the ranking of failures, the
// job's validation, every algorithm on a CI job, improvement on the start, and tune.json
// the same to the bit when run twice or interrupted and resumed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/checksum.h"
#include "io/results.h"
#include "optim/tune/aggregate.h"
#include "optim/tune/distribution.h"
#include "optim/tune/nlopt_adapter.h"
#include "optim/tune/objective.h"
#include "optim/tune/pagmo_adapter.h"
#include "optim/tune/parameters.h"
#include "optim/run/runner.h"
#include "optim/tune/tune.h"
#include "optim/tune/tune_job.h"
#include "scratch_files.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

const fs::path kSourceDir = fs::path(__FILE__).parent_path().parent_path();
const fs::path kSineJob = kSourceDir / "configs/ci/tune_sine.yaml";
const fs::path kShcJob = kSourceDir / "configs/ci/tune_shc.yaml";

fs::path scratch_dir() { return testing_support::scratch_dir("wormtune_test_tune"); }
using testing_support::read_file;

TEST(Parameters, LogScaleMapsTheUnitIntervalGeometrically) {
  const Parameter p{.key = "k", .lower = 1e-6, .upper = 1e-2, .log = true, .start = 1e-3};
  EXPECT_EQ(to_value(p, 0.0), 1e-6);
  EXPECT_EQ(to_value(p, 1.0), 1e-2);
  EXPECT_NEAR(to_value(p, 0.5), 1e-4, 1e-4 * 1e-12);   // the geometric mean
  EXPECT_NEAR(to_value(p, 0.25), 1e-5, 1e-5 * 1e-12);  // a decade per quarter
  EXPECT_EQ(to_value(p, to_unit(p, 1e-3)), 1e-3);       // the start exactly
  EXPECT_NEAR(to_unit(p, 1e-4), 0.5, 1e-14);
  EXPECT_EQ(to_value(p, -1.0), 1e-6);  // clamped
  const Parameter lin{.key = "k", .lower = 2, .upper = 6, .log = false, .start = 3};
  EXPECT_EQ(to_value(lin, 0.5), 4.0);
  EXPECT_EQ(to_unit(lin, 5.0), 0.75);
}

// A one-scenario objective on the CI sine job's base, with `overrides`.
ObjectiveSpec sine_spec(const std::vector<std::string>& overrides, int jobs = 1) {
  ObjectiveSpec spec = load_tune_job(kSineJob).objective;
  spec.scenarios = {{"s", overrides, {}}};
  spec.jobs = jobs;
  return spec;
}

TEST(Objective, SameBitsAtOneAndTwoThreads) {
  ObjectiveSpec one = load_tune_job(kShcJob).objective;
  ObjectiveSpec two = one;
  one.jobs = 1;
  two.jobs = 2;
  Objective a(one), b(two);
  const std::vector<double> u = {0.3, 0.6, 0.45};
  const Evaluation& ea = a.evaluate(u);
  const Evaluation& eb = b.evaluate(u);
  ASSERT_EQ(ea.status, "ok") << ea.reason;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(ea.objective), std::bit_cast<std::uint64_t>(eb.objective));
  ASSERT_EQ(ea.scenarios.size(), eb.scenarios.size());
  for (std::size_t s = 0; s < ea.scenarios.size(); ++s) {
    EXPECT_EQ(ea.scenarios[s].value, eb.scenarios[s].value);
    EXPECT_EQ(ea.scenarios[s].value_sd, eb.scenarios[s].value_sd);
    EXPECT_EQ(ea.scenarios[s].runs, 2);  // two seeds
  }
  EXPECT_EQ(ea.constraints, eb.constraints);
}

TEST(Objective, MemoisesByTheExactBits) {
  Objective o(load_tune_job(kSineJob).objective);
  const std::vector<double> u = {0.5, 0.5};
  const Evaluation& first = o.evaluate(u);
  EXPECT_EQ(o.computed(), 1u);
  const Evaluation& again = o.evaluate(u);
  EXPECT_EQ(o.computed(), 1u);
  EXPECT_EQ(&first, &again);
  const std::vector<double> next = {0.5, std::nextafter(0.5, 1.0)};  // one ulp away: another point
  EXPECT_FALSE(o.known(next));
  o.evaluate(next);
  EXPECT_EQ(o.computed(), 2u);
}

// A stalled, a backward, a failed and a stuck run against a slow success: every failure is
// finite and ranks below the success; among failures the one that got farther ranks best.
TEST(Objective, FailuresRankBelowEverySuccessByHowFarTheWormGot) {
  const std::vector<double> u = {0.5, 0.5};
  const auto value = [&](const std::vector<std::string>& overrides) {
    Objective o(sine_spec(overrides));
    const Evaluation& e = o.evaluate(u);
    EXPECT_TRUE(std::isfinite(e.objective));
    return e;
  };
  // Parameters at u: amplitude 70 N, frequency ~0.89 Hz; each case overrides what it needs.
  const Evaluation slow = value({"controller.sine.offset_N=20", "controller.sine.clip_N=40"});
  const Evaluation stalled = value({"controller.sine.ramp_s=400"});
  const Evaluation backward = value({"controller.sine.waves=-2"});
  const Evaluation failed = value({"controller.sine.clip_N=5000", "controller.sine.offset_N=900", "controller.sine.ramp_s=0"});
  const Evaluation stuck = value({"pipe.narrowings=[{start_m: 0.3, length_m: 0.15, min_radius_m: 0.027}]"});
  ASSERT_EQ(slow.status, "ok") << slow.reason;
  EXPECT_LT(slow.objective, kFailurePenalty);
  for (const Evaluation* f : {&stalled, &backward, &failed, &stuck}) {
    EXPECT_EQ(f->status, "failed") << f->reason;
    EXPECT_GT(f->objective, slow.objective) << f->reason;
    EXPECT_GE(f->objective, kFailurePenalty);
    EXPECT_LE(f->objective, 2 * kFailurePenalty);
  }
  EXPECT_THAT(stalled.reason, HasSubstr("stalled or crawled backward"));
  EXPECT_THAT(backward.reason, HasSubstr("stalled or crawled backward"));
  EXPECT_THAT(failed.reason, HasSubstr("length_limit"));
  EXPECT_THAT(stuck.reason, HasSubstr("did not pass the narrowing"));
  // The stuck worm crawled up to the narrowing: farther than the others.
  EXPECT_GT(stuck.scenarios[0].progress, 0.2);
  EXPECT_LT(stuck.objective, stalled.objective);
  EXPECT_LT(stuck.objective, backward.objective);
  EXPECT_LT(stuck.objective, failed.objective);
}

TEST(Aggregate, CvarAndQuantileOnKnownValues) {
  const std::vector<double> v = {3, 10, 1, 8, 5, 2, 9, 4, 7, 6};  // 1..10, shuffled
  EXPECT_EQ(cvar(v, 0.25), (10 + 9 + 0.5 * 8) / 2.5);              // two and a half of ten
  EXPECT_EQ(cvar(v, 0.3), (10 + 9 + 8) / 3.0);
  EXPECT_EQ(cvar(v, 0.1), 10);                                     // the worst one
  EXPECT_EQ(cvar(v, 0.01), 10);                                    // less than one run: still the worst
  EXPECT_EQ(cvar(v, 1.0), 5.5);                                    // all: the mean
  EXPECT_EQ(quantile(v, 0.5), 5.5);
  EXPECT_DOUBLE_EQ(quantile(v, 0.9), 9.1);                         // position 8.1 of 0..9
  EXPECT_EQ(quantile(v, 0.0), 1);
  EXPECT_EQ(quantile(v, 1.0), 10);
  EXPECT_EQ(aggregate(v, {.kind = AggregateKind::worst}), 10);
  EXPECT_EQ(aggregate(v, {.kind = AggregateKind::mean}), 5.5);
  EXPECT_EQ(aggregate(std::vector<double>{4.0}, {.kind = AggregateKind::quantile, .q = 0.3}), 4.0);
}

// Two scenarios of the deterministic sine (one run each), one of them blocked by a
// narrowing no worm passes: without min_pass_rate the point fails; with 0.5 it scores its
// passing run and meets the pass rate; with 0.6 it fails and violates it by 0.1.
TEST(Objective, MinPassRateScoresAPointThatFailsSomeRunsByTheOthers) {
  const std::vector<double> u = {0.5, 0.5};
  ObjectiveSpec spec = sine_spec({});
  spec.scenarios = {{"open", {}, {}}, {"blocked", {"pipe.narrowings=[{start_m: 0.3, length_m: 0.15, min_radius_m: 0.02}]"}, {}}};
  const Evaluation all = Objective(spec).evaluate(u);
  EXPECT_EQ(all.status, "failed");
  spec.min_pass_rate = 0.5;
  const Evaluation half = Objective(spec).evaluate(u);
  ASSERT_EQ(half.status, "ok") << half.reason;
  ASSERT_TRUE(half.scenarios[0].value.has_value());
  EXPECT_EQ(half.objective, *half.scenarios[0].value);
  EXPECT_EQ(half.scenarios[1].ok, 0);
  EXPECT_EQ(half.constraints.back(), 0.0);
  EXPECT_EQ(Objective(spec).constraint_names().back(), "pass_rate");
  spec.min_pass_rate = 0.6;
  const Evaluation most = Objective(spec).evaluate(u);
  EXPECT_EQ(most.status, "failed");
  EXPECT_DOUBLE_EQ(most.constraints.back(), 0.1);
  EXPECT_EQ(most.objective, all.objective);  // today's failure ranking
}

// Pooled over the runs of both scenarios (two seeds, start offsets: four runs): the worst
// run, not the worst scenario mean; the mean of four runs equals the mean of the two means.
TEST(Objective, AnAggregatePoolsTheRunsOfEveryScenario) {
  const std::vector<double> u = {0.5, 0.5};
  ObjectiveSpec spec = load_tune_job(kSineJob).objective;
  spec.seeds = {1, 2};
  spec.start_offset_m = 1e-4;
  const Evaluation two_level = Objective(spec).evaluate(u);
  ASSERT_EQ(two_level.status, "ok") << two_level.reason;
  spec.over_runs = Aggregate{.kind = AggregateKind::worst};
  const Evaluation worst = Objective(spec).evaluate(u);
  spec.over_runs = Aggregate{.kind = AggregateKind::mean};
  const Evaluation mean = Objective(spec).evaluate(u);
  spec.over_runs = Aggregate{.kind = AggregateKind::cvar, .alpha = 0.5};
  const Evaluation cvar_half = Objective(spec).evaluate(u);
  double worst_mean = 0;
  for (const ScenarioResult& s : two_level.scenarios) worst_mean = std::max(worst_mean, *s.value);
  EXPECT_GT(worst.objective, worst_mean);  // its seeds differ: the worst run is above its scenario's mean
  EXPECT_NEAR(mean.objective, two_level.objective, 1e-12 * two_level.objective);
  EXPECT_LT(cvar_half.objective, worst.objective);
  EXPECT_GT(cvar_half.objective, mean.objective);
}

const fs::path kRandomJob = kSourceDir / "configs/ci/tune_random.yaml";

// The draw is a pure function of (draw_seed, scenario name, seed) on the portable Rng:
// these exact overrides on every platform and compiler.
TEST(Distribution, GoldenDraw) {
  const TuneJob job = load_tune_job(kRandomJob);
  const Scenario& s = job.objective.scenarios[0];
  ASSERT_TRUE(s.random.has_value());
  const Config config = parse_config(job.objective.base_yaml, job.objective.origin, s.overrides);
  EXPECT_THAT(draw(*s.random, config, 1, "drawn", 1), ::testing::ElementsAre(
                  "pipe.length_m=0.8833708013846636",
                  "pipe.narrowings=[{start_m: 0.4848230866331374, length_m: 0.07898768557389946, min_radius_m: 0.03375035294177108}]",
                  "friction.mu_static=0.13120211086714048", "friction.mu_kinetic=0.10984882787218986",
                  "body.node_mass_kg=0.09421343539452025", "body.spring_K_N=13.989742063728766"));
  // Another seed, name or draw_seed: another pipe.
  const auto first = draw(*s.random, config, 1, "drawn", 1);
  EXPECT_NE(draw(*s.random, config, 1, "drawn", 2), first);
  EXPECT_NE(draw(*s.random, config, 1, "other", 1), first);
  EXPECT_NE(draw(*s.random, config, 2, "drawn", 1), first);
}

// A run passes when its COM has left the last feature and ends when the head leaves the
// pipe, so by default the features end the body's segments x link length (the farthest the
// COM can be behind the head) before the pipe's end: in every held-out draw of the robust
// jobs, and for another body its own distance.
TEST(Distribution, FeaturesEndWhereTheCOMCanClearThem) {
  const fs::path robust = kSourceDir / "configs/tune/robust_shc_c.yaml";
  for (const auto& [segments, clearance] : {std::pair{12, 0.48}, {8, 0.32}}) {
    const TuneJob job = load_tune_job(robust, {"base.body.segments=" + std::to_string(segments), "algorithm.name=GN_ISRES"});
    const Scenario& s = job.objective.scenarios[0];
    ASSERT_TRUE(s.random.has_value());
    EXPECT_DOUBLE_EQ(s.random->features_before_end_m, clearance);
    const Config config = parse_config(job.objective.base_yaml, job.objective.origin, s.overrides);
    int with_features = 0;
    for (std::uint64_t seed = 2001; seed <= 2100; ++seed) {
      std::vector<std::string> overrides = s.overrides;
      for (std::string& o : draw(*s.random, config, job.objective.draw_seed, s.name, seed)) overrides.push_back(std::move(o));
      const Config drawn = parse_config(job.objective.base_yaml, job.objective.origin, overrides);
      for (const Narrowing& n : drawn.pipe.narrowings) {
        EXPECT_LE(n.start_m + n.length_m, drawn.pipe.length_m - clearance + 1e-12) << seed;
      }
      with_features += !drawn.pipe.narrowings.empty();
    }
    EXPECT_GT(with_features, 80);
  }
}

// Common random numbers: every point runs the same drawn pipes, friction and bodies (only
// the parameters differ), and each seed its own; a second objective draws them again.
TEST(Distribution, TheSameDrawsAtEveryEvaluation) {
  const TuneJob job = load_tune_job(kRandomJob);
  const Objective a(job.objective), b(job.objective);
  const auto at = a.runs(std::vector<double>{40, 0.5});
  const auto elsewhere = a.runs(std::vector<double>{100, 1.8});
  const auto again = b.runs(std::vector<double>{40, 0.5});
  ASSERT_EQ(at.runs.size(), 4u);
  for (std::size_t r = 0; r < at.runs.size(); ++r) {
    const Config& c = at.runs[r].config;
    Config other = elsewhere.runs[r].config;
    EXPECT_NE(other.controller.sine.amplitude_N, c.controller.sine.amplitude_N);
    other.controller = c.controller;
    EXPECT_EQ(to_yaml(other), to_yaml(c)) << r;  // all but the parameters
    EXPECT_EQ(to_yaml(again.runs[r].config), to_yaml(c)) << r;
    if (r > 0) {
      EXPECT_NE(at.runs[r - 1].config.pipe.length_m, c.pipe.length_m);  // each seed its own pipe
    }
  }
}

// The sine draws no noise: only the start offsets tell its seeds apart. Seeds 3 and 4 with
// the offsets continued after two seeds are the last two runs of the four-seed objective.
TEST(Objective, OffsetBaseContinuesTheStartOffsets) {
  ObjectiveSpec all = sine_spec({"pipe.narrowings=[{start_m: 0.25, length_m: 0.15, min_radius_m: 0.035}]"});
  all.start_offset_m = 1e-7;
  all.seeds = {1, 2, 3, 4};
  ObjectiveSpec first = all, rest = all, rest_at_zero = all;
  first.seeds = {1, 2};
  rest.seeds = rest_at_zero.seeds = {3, 4};
  rest.first_offset_index = 2;
  const std::vector<double> u = {0.5, 0.5};
  const auto value = [&](const ObjectiveSpec& spec) {
    Objective o(spec);
    const Evaluation& e = o.evaluate(u);
    EXPECT_EQ(e.status, "ok") << e.reason;
    return e.objective;
  };
  const double v_all = value(all), v_first = value(first), v_rest = value(rest);
  EXPECT_NEAR(v_all, (v_first + v_rest) / 2, 1e-12 * std::abs(v_all));
  EXPECT_NE(v_rest, v_first);                // other offsets, other runs
  EXPECT_EQ(value(rest_at_zero), v_first);   // the old offsets: the tuning's own runs again
}

// actuator_positive_work_per_m is summary.json's positive work (what compare and gait
// report) per metre of travel; actuator_work_per_m stays the net work, smaller by the
// negative work the actuators do.
TEST(Objective, PositiveWorkPerMetreIsTheSummarysPositiveWorkOverTheDistance) {
  ObjectiveSpec spec = sine_spec({});
  spec.terms = {{Metric::actuator_positive_work_per_m, 1.0}};
  Objective o(spec);
  const std::vector<double> u = {0.5, 0.5};
  const Evaluation& e = o.evaluate(u);
  ASSERT_EQ(e.status, "ok") << e.reason;
  const RunSpec run{.name = "s", .title = "s", .config = parse_config(spec.base_yaml, spec.origin, o.scenario_overrides(e.values, 0))};
  const auto outcomes = run_all({run}, {.jobs = 1, .write_files = false, .progress = {}, .simulate = {}});
  const auto& summary = outcomes[0].summary;
  const double expected = summary["actuator_positive_work_J"].get<double>() / summary["distance_m"].get<double>();
  const auto& metrics = e.scenarios[0].metrics;
  EXPECT_EQ(e.objective, expected);
  EXPECT_EQ(*metrics[static_cast<std::size_t>(Metric::actuator_positive_work_per_m)].mean, expected);
  const double net = *metrics[static_cast<std::size_t>(Metric::actuator_work_per_m)].mean;
  EXPECT_EQ(net, summary["actuator_work_J"].get<double>() / summary["distance_m"].get<double>());
  EXPECT_LT(net, expected);
}

TEST(Objective, ScreenRejectsANetworkWithoutItsDwellBeforeSimulating) {
  ObjectiveSpec spec = load_tune_job(kShcJob).objective;
  spec.screen = ShcScreen{.interval_min_s = 10.0, .interval_max_s = 20.0};  // no network dwells that long here
  Objective o(spec);
  const Evaluation& e = o.evaluate(std::vector<double>{0.5, 0.5, 0.5});
  EXPECT_EQ(e.status, "screened");
  EXPECT_EQ(e.objective, 2 * kFailurePenalty);
  EXPECT_GT(e.constraints.back(), 0.0);
  EXPECT_EQ(e.scenarios[0].runs, 0);  // nothing simulated
}

std::string job_error(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    parse_tune_job(yaml, "job.yaml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TuneJob, EachBadJobGetsItsError) {
  const std::string head = "objective: speed\nalgorithm: {name: GN_DIRECT_L}\nparameters:\n";
  struct Case {
    std::string parameters, where, key, problem;
  };
  const std::vector<Case> cases = {
      {"  - {key: controller.sine.amplitde_N, lower: 1, upper: 2}\n", "job.yaml:4", "parameters[0].key", "amplitde_N"},
      {"  - {key: controller.type, lower: 1, upper: 2}\n", "job.yaml:4", "parameters[0].key",
       "'controller.type' is not numeric (it holds 'sine')"},
      {"  - {key: body.segments, lower: 6, upper: 12}\n", "job.yaml:4", "parameters[0].key",
       "a tuning parameter must be real-valued; body.segments is an integer"},
      {"  - {key: seed, lower: 1, upper: 3}\n", "job.yaml:4", "parameters[0].key", "a parameter cannot be the seed"},
      {"  - {key: output.dir, lower: 1, upper: 2}\n", "job.yaml:4", "parameters[0].key", "is not numeric"},
      {"  - {key: controller.sine.amplitude_N, lower: 80, upper: 60}\n", "job.yaml:4", "parameters[0].upper", "must be > lower"},
      {"  - {key: controller.sine.offset_N, lower: 0, upper: 10, scale: log}\n", "job.yaml:4", "parameters[0].lower", "log scale"},
      {"  - {key: controller.sine.amplitude_N, lower: 10, upper: 60}\n", "job.yaml:4", "parameters[0].start", "outside"},
      {"  - {key: controller.sine.amplitude_N, lower: 10, upper: 90,\n     start: 95}\n", "job.yaml:5", "parameters[0].start", "outside"},
      {"  - {key: controller.sine.clip_N, lower: -5, upper: 60}\n", "job.yaml:4", "parameters[0].lower", "clip_N"},
      {"  - {key: controller.sine.amplitude_N, lower: 10, upper: 90, scael: log}\n", "job.yaml:4", "parameters[0].scael", "unknown key"},
  };
  for (const Case& c : cases) {
    EXPECT_THAT(job_error(head + c.parameters), AllOf(HasSubstr(c.where + ": " + c.key), HasSubstr(c.problem)))
        << c.parameters;
  }
  const std::string param = "  - {key: controller.sine.amplitude_N, lower: 10, upper: 90}\n";
  EXPECT_THAT(job_error("objective: speed\nalgorithm: {name: GN_DIRECT}\nparameters:\n" + param),
              AllOf(HasSubstr("job.yaml:2: algorithm.name"), HasSubstr("GN_DIRECT_L")));
  EXPECT_THAT(job_error("objective: slip\nalgorithm: {name: GN_DIRECT_L}\nparameters:\n" + param),
              AllOf(HasSubstr("job.yaml:1: objective"), HasSubstr("slip_loss_per_m")));
  EXPECT_THAT(job_error(head + param + "scenarios:\n  - name: s\n    set: {friction: {mu_static: -1}}\n"),
              HasSubstr("job.yaml:7: scenarios[0].set.friction.mu_static"));
  EXPECT_THAT(job_error(head + param + "stop: {evaluatons: 5}\n"), HasSubstr("job.yaml:5: stop.evaluatons: unknown key"));
  EXPECT_THAT(job_error(head + param + "constraints: {shc_screen: {interval_min_s: 0.1, interval_max_s: 1}}\n"),
              HasSubstr("controller.type is sine"));
  EXPECT_THAT(job_error(head + param, {"stop.evaluations=1000001"}), HasSubstr("stop.evaluations: expected an integer in [0, 1000000]"));
  EXPECT_THAT(job_error(head + param, {"validation={seeds: [7], top: 0}"}), HasSubstr("validation.top: expected an integer in [1, 1000000]"));
  // A --set's error names the --set, not the job file's first line.
  EXPECT_THAT(job_error(head + param, {"stop.evaluations=abc"}),
              AllOf(HasSubstr("job.yaml, --set stop.evaluations=abc: stop.evaluations"), Not(HasSubstr("job.yaml:1"))));
  EXPECT_THAT(job_error(head + param, {"stop.evaluations=30", "stop.evaluations=abc"}),
              HasSubstr("job.yaml, --set stop.evaluations=abc: stop.evaluations"));  // the last one took effect
  EXPECT_THAT(job_error(head + param, {"robustness={seeds: [1, x]}"}),
              HasSubstr("job.yaml, --set robustness={seeds: [1, x]}: robustness.seeds"));
  EXPECT_THAT(job_error(head + param, {"base.sim.duration_s=-1"}), HasSubstr("sim.duration_s"));
  // A weight that overflows the objective's sum (1e308 logged inf).
  EXPECT_THAT(job_error(head + param, {"objective={terms: [{metric: speed, weight: 1e308}]}"}),
              HasSubstr("objective.terms[0].weight: a weight in [-1e6, 1e6]"));
  // A misspelt base key's hint keeps the job's prefix.
  EXPECT_THAT(job_error("base:\n  body: {segmnts: 8}\n" + head + param),
              AllOf(HasSubstr("job.yaml:2: base.body.segmnts"), HasSubstr("did you mean 'base.body.segments'")));
  EXPECT_THAT(job_error(head + param, {"base.body.segmnts=8"}),
              AllOf(HasSubstr("job.yaml, --set base.body.segmnts=8: base.body.segmnts"),
                    HasSubstr("did you mean 'base.body.segments'")));
  EXPECT_THAT(job_error(head + param + "scenarios:\n  - name: s\n    set: {body: {segmnts: 8}}\n"),
              HasSubstr("did you mean 'scenarios[0].set.body.segments'"));
  const std::vector<std::array<std::string, 2>> bad_sets = {
      {"objective={metric: speed, aggregate: cvar, over_scenarios: mean}", "objective.aggregate: pools the runs"},
      {"objective={metric: speed, aggregate: median}", "objective.aggregate: expected mean, worst, cvar or quantile"},
      {"objective={metric: speed, aggregate: cvar, alpha: 0}", "objective.alpha: expected a fraction in (0, 1]"},
      {"objective={metric: speed, aggregate: cvar, q: 0.5}", "objective.q: belongs to aggregate: quantile"},
      {"objective={metric: speed, aggregate: quantile, q: 1.5}", "objective.q: expected a fraction in [0, 1]"},
      {"constraints={min_pass_rate: 0}", "constraints.min_pass_rate: expected a fraction in (0, 1]"},
      {"algorithm={name: cmaes, population: 4}",
       pagmo_built() ? "algorithm.population: pagmo's cmaes needs a population of at least 7"
                     : "algorithm.name: cmaes is a pagmo2 algorithm, and this build has no pagmo"},
  };
  for (const auto& [set, error] : bad_sets) EXPECT_THAT(job_error(head + param, {set}), HasSubstr(error)) << set;
  EXPECT_EQ(job_error(head + param, {"objective={metric: speed, aggregate: cvar, alpha: 0.2}", "constraints={min_pass_rate: 0.9}"}),
            "no error");
  // Each impossible random: block, at its file line and key.
  const std::string drawn = head + param + "scenarios:\n  - name: d\n    random:\n";
  const std::vector<std::array<std::string, 2>> bad_blocks = {
      {"      length_m: [2.0, 1.6]\n", "job.yaml:8: scenarios[0].random.length_m: an inverted range"},
      {"      length_m: [1.6, 9.2e18]\n", "job.yaml:8: scenarios[0].random.length_m: expected values <= 1000"},
      {"      narrowings: {count: [-1, 2], radius_m: [0.02, 0.03]}\n", "job.yaml:8: scenarios[0].random.narrowings.count: a count below 0"},
      {"      narrowings: {count: [3, 1], radius_m: [0.02, 0.03]}\n", "job.yaml:8: scenarios[0].random.narrowings.count: an inverted range"},
      {"      narrowings: {count: [0, 2], radius_m: [0, 0.03]}\n", "job.yaml:8: scenarios[0].random.narrowings.radius_m: a narrowing's radius must be > 0"},
      {"      narrowings: {count: [0, 2], radius_m: [0.03, 0.04]}\n",
       "job.yaml:8: scenarios[0].random.narrowings.radius_m: a narrowing's radius must be below the entrance radius"},
      {"      widenings: {count: [0, 2], radius_m: [0.03, 0.04]}\n",
       "job.yaml:8: scenarios[0].random.widenings.radius_m: a widening's radius must be above the entrance radius"},
      {"      mu_static: [0.08, 0.1]\n      mu_kinetic: [0.09, 0.1]\n",
       "job.yaml:9: scenarios[0].random.mu_kinetic: mu_kinetic (from 0.09) could exceed mu_static (from 0.08)"},
      {"      mu_static: [0.05, 0.1]\n", "job.yaml:8: scenarios[0].random.mu_static: mu_kinetic (from 0.1) could exceed"},
      {"      narrowings: {count: [0, 9], length_m: [0.2, 0.3], radius_m: [0.02, 0.03]}\n",
       "job.yaml:8: scenarios[0].random: 9 features of at least 0.2 m do not fit"},
      {"      spring_K: 1.5\n", "job.yaml:8: scenarios[0].random.spring_K: expected a fraction in [0, 1)"},
      {"      lenght_m: [1, 2]\n", "job.yaml:8: scenarios[0].random.lenght_m"},
  };
  for (const auto& [block, error] : bad_blocks) EXPECT_THAT(job_error(drawn + block), HasSubstr(error)) << block;
  EXPECT_EQ(job_error(drawn + "      length_m: [1.6, 2.4]\n      narrowings: {count: [0, 3], radius_m: [0.024, 0.034]}\n"),
            "no error");
  EXPECT_THAT(job_error(head + param + "seeds: [1, 2]\nvalidation: {seeds: [3, 2]}\n"),
              HasSubstr("job.yaml:6: validation.seeds[1]: a tuning seed"));
  EXPECT_THAT(job_error(head + param + "validation: {top: 3}\n"), HasSubstr("validation.seeds: missing"));
  EXPECT_THAT(job_error(head + param + "validation: {seeds: [5], top: 0}\n"), HasSubstr("validation.top"));
  EXPECT_EQ(job_error(head + param), "no error");
}

TuneResult run_job(const fs::path& job, const fs::path& out, const std::vector<std::string>& sets = {},
                   const std::atomic<bool>* stop = nullptr, std::function<void(const TuneProgress&)> progress = {},
                   std::vector<std::string>* notes = nullptr) {
  return tune(load_tune_job(job, sets),
              {.out = out, .jobs = 2, .stop = stop, .progress = std::move(progress),
               .note = [notes](const std::string& note) { if (notes) notes->push_back(note); }});
}

TEST(Tune, EveryAlgorithmRunsACiJob) {
  const fs::path dir = scratch_dir();
  for (const AlgorithmInfo& a : algorithms()) {
    const TuneResult r = run_job(kSineJob, dir / a.name, {"algorithm.name=" + std::string(a.name), "stop.evaluations=12",
                                                          "robustness.finer_step=false"});
    EXPECT_FALSE(r.interrupted);
    EXPECT_TRUE(r.best_ok) << a.name;
    const auto& stage = r.summary["stages"][0];
    EXPECT_EQ(stage["algorithm"], a.name);
    EXPECT_EQ(stage["auglag"], !a.constraints) << a.name;  // the job has a speed constraint
    EXPECT_GE(r.summary["evaluations"].get<int>(), 4) << a.name;
    EXPECT_LE(r.summary["evaluations"].get<int>(), 13) << a.name;
  }
}

// GN_CRS2_LM inside AUGLAG converges onto the CI job's lower corner after 94 distinct
// points and then asks the same ones again and again: the memo answers them for free, the
// stage restarts from the best with the next seed, and the budget of distinct points is
// spent (NLopt's own count, repeats included, stopped it at 94 or fewer of 100).
TEST(Tune, TheBudgetCountsDistinctPointsWhenTheAlgorithmRepeats) {
  const TuneResult r = run_job(kShcJob, scratch_dir(), {"stop.evaluations=100", "robustness.finer_step=false"});
  const auto& stage = r.summary["stages"][0];
  EXPECT_EQ(stage["algorithm"], "GN_CRS2_LM");
  EXPECT_EQ(stage["result"], "MAXEVAL_REACHED");
  EXPECT_EQ(stage["evaluations"], 100);
  EXPECT_GE(stage["restarts"], 1);
  EXPECT_EQ(r.summary["evaluations"], 101);  // the start and 100 distinct points
}

// The CI sine's best points on a tighter narrowing than it was tuned on: the search's best
// (rank 0) is not the best there, and the answer is the one that is, as a fresh
// evaluation of each on the validation runs shows; tune.json's best is that point.
TEST(Tune, ValidationChoosesThePointThatIsBetterOnTheValidationRuns) {
  const std::vector<std::string> sets = {
      "stop.evaluations=20", "robustness.finer_step=false",
      "validation={seeds: [21], top: 5, scenarios: [{name: tight, set: {pipe: {narrowings: "
      "[{start_m: 0.25, length_m: 0.15, min_radius_m: 0.031}]}}}]}"};
  const TuneResult r = run_job(kSineJob, scratch_dir(), sets);
  const json& v = r.summary["validation"];
  ASSERT_EQ(v["top"].size(), 5u);
  const TuneJob job = load_tune_job(kSineJob, sets);
  ObjectiveSpec spec = job.objective;
  spec.seeds = job.validation->seeds;
  spec.scenarios = job.validation->scenarios;
  Objective validation(spec);
  std::vector<double> fresh;
  for (const json& p : v["top"]) fresh.push_back(validation.evaluate(p["tuning"]["u"].get<std::vector<double>>()).objective);
  const auto winner = static_cast<std::size_t>(std::min_element(fresh.begin(), fresh.end()) - fresh.begin());
  EXPECT_NE(winner, 0u);  // the search's best is not the best on validation
  EXPECT_EQ(v["chosen"], winner);
  EXPECT_EQ(v["top"][winner]["validation"]["objective"], fresh[winner]);
  EXPECT_EQ(r.summary["best"]["u"], v["top"][winner]["tuning"]["u"]);
  EXPECT_LT(v["top"][0]["tuning"]["objective"].get<double>(), r.summary["best"]["objective"].get<double>());
}

// pagmo's four population methods on the robust CI job: whole generations, every point of
// the second pass answered from its batch, the budget of distinct points spent exactly,
// and tune.json the same to the bit at 1 and 2 threads. A build without pagmo (the
// sanitizer suite's) refuses each of them by name instead.
TEST(Tune, PopulationMethodsRunWholeGenerationsTheSameAtOneAndTwoThreads) {
  if (!pagmo_built()) {
    for (const std::string name : {"cmaes", "xnes", "pso", "sade"}) {
      std::string error;
      try {
        load_tune_job(kSourceDir / "configs/ci/tune_cmaes.yaml", {"algorithm.name=" + name});
      } catch (const std::exception& e) {
        error = e.what();
      }
      EXPECT_NE(error.find("algorithm.name: " + name + " is a pagmo2 algorithm, and this build has no pagmo"),
                std::string::npos) << error;
    }
    return;
  }
  const fs::path dir = scratch_dir();
  for (const AlgorithmInfo& a : pagmo_algorithms()) {
    const std::vector<std::string> sets = {"algorithm.name=" + std::string(a.name), "stop.evaluations=20",
                                           "seeds=[1]", "robustness.seeds=[11]"};
    const TuneJob job = load_tune_job(kSourceDir / "configs/ci/tune_cmaes.yaml", sets);
    const TuneResult one = tune(job, {.out = dir / a.name / "1", .jobs = 1, .stop = nullptr, .progress = {}, .note = {}});
    const TuneResult two = tune(job, {.out = dir / a.name / "2", .jobs = 2, .stop = nullptr, .progress = {}, .note = {}});
    const json& stage = one.summary["stages"][0];
    EXPECT_EQ(stage["result"], "MAXEVAL_REACHED") << a.name;
    EXPECT_EQ(stage["evaluations"], 20) << a.name;  // the first 7 (the start among them) and two of 7
    EXPECT_EQ(stage["outside_batches"], 0) << a.name;
    EXPECT_EQ(stage["generations"], 2) << a.name;
    EXPECT_LT(one.summary["best"]["objective"].get<double>(), one.summary["start"]["objective"].get<double>()) << a.name;
    EXPECT_EQ(read_file(dir / a.name / "1" / "tune.json"), read_file(dir / a.name / "2" / "tune.json")) << a.name;
  }
}

TEST(Tune, ACiJobImprovesOnItsStart) {
  const TuneResult r = run_job(kShcJob, scratch_dir());
  ASSERT_TRUE(r.best_ok);
  const auto& start = r.summary["start"];
  const auto& best = r.summary["best"];
  ASSERT_EQ(start["status"], "ok") << start["reason"];
  EXPECT_LT(best["objective"].get<double>(), start["objective"].get<double>());
  EXPECT_TRUE(r.summary["robustness"]["fresh_seeds"].is_object());
  EXPECT_TRUE(r.summary["robustness"]["finer_step"].is_object());
}

TEST(Tune, RunTwiceGivesTheSameTuneJson) {
  const fs::path dir = scratch_dir();
  run_job(kShcJob, dir / "a");
  run_job(kShcJob, dir / "b");
  EXPECT_EQ(read_file(dir / "a" / "tune.json"), read_file(dir / "b" / "tune.json"));
  // Run again into a finished directory: every point comes from the log, nothing is computed.
  run_job(kShcJob, dir / "a");
  EXPECT_EQ(read_file(dir / "a" / "tune.json"), read_file(dir / "b" / "tune.json"));
  EXPECT_THAT(read_file(dir / "a" / "timing.json"), HasSubstr("\"computed\": 0"));
}

TEST(Tune, InterruptedJobResumesToTheSameTuneJson) {
  const fs::path dir = scratch_dir();
  run_job(kShcJob, dir / "whole");
  std::atomic<bool> stop{false};
  const TuneResult cut = run_job(kShcJob, dir / "cut", {}, &stop, [&](const TuneProgress& p) {
    if (p.done == 7) stop = true;
  });
  EXPECT_TRUE(cut.interrupted);
  EXPECT_EQ(cut.summary["status"], "interrupted");
  EXPECT_EQ(cut.summary["evaluations"], 7);
  const TuneResult resumed = run_job(kShcJob, dir / "cut");
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_EQ(read_file(dir / "cut" / "tune.json"), read_file(dir / "whole" / "tune.json"));
}

// The robustness stage's fresh seeds are new runs even for the deterministic sine: their
// start offsets continue after the tuning seeds', so the narrowing's value differs.
TEST(Tune, FreshSeedsAreFreshForADeterministicSine) {
  const TuneResult r = run_job(kSineJob, scratch_dir(),
                               {"stop.evaluations=2", "start_offset_m=1e-7", "seeds=[1, 2]", "robustness.seeds=[3, 4]",
                                "robustness.finer_step=false", "robustness.scenarios=[]"});
  const auto& tuned = r.summary["best"]["scenarios"][1];
  const auto& fresh = r.summary["robustness"]["fresh_seeds"]["best"]["scenarios"][1];
  ASSERT_EQ(tuned["name"], "narrowing");
  ASSERT_TRUE(tuned["value"].is_number() && fresh["value"].is_number());
  EXPECT_NE(tuned["value"].get<double>(), fresh["value"].get<double>());
  EXPECT_EQ(r.summary["robustness"]["fresh_seeds"]["first_offset_index"], 2);
  // Where each scenario's pipe narrows: the straight one nowhere, the other at 0.25-0.40 m.
  EXPECT_TRUE(r.summary["scenarios"][0]["narrowings_m"].empty());
  ASSERT_EQ(r.summary["scenarios"][1]["narrowings_m"].size(), 1u);
  EXPECT_NEAR(r.summary["scenarios"][1]["narrowings_m"][0][0].get<double>(), 0.25, 1e-9);
}

// A changed job is refused, naming what changed; a changed budget resumes.
TEST(Tune, AChangedJobRefusesTheOldDirectory) {
  const fs::path dir = scratch_dir();
  run_job(kSineJob, dir, {"stop.evaluations=5", "robustness.finer_step=false"});
  const auto refusal = [&](const std::vector<std::string>& sets) -> std::string {
    try {
      run_job(kSineJob, dir, sets);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "resumed into another job's directory";
  };
  EXPECT_THAT(refusal({"stop.evaluations=5", "robustness.finer_step=false", "objective=speed"}),
              AllOf(HasSubstr("another job"), HasSubstr("changed: objective.terms[0].metric (\"slip_loss_per_m\" -> \"speed\")")));
  EXPECT_THAT(refusal({"stop.evaluations=5", "robustness.finer_step=false", "base.sim.duration_s=3.5"}),
              HasSubstr("changed: base (line 'duration_s: 4' -> 'duration_s: 3.5')"));
  EXPECT_THAT(refusal({"stop.evaluations=5"}), HasSubstr("changed: robustness.finer_step (false -> true)"));
  // Named by the job file's keys, not job.json's (which keeps a stage's name and budget together).
  EXPECT_THAT(refusal({"stop.evaluations=6", "robustness.finer_step=false", "algorithm.name=GN_CRS2_LM"}),
              HasSubstr("changed: algorithm.name (\"GN_DIRECT_L\" -> \"GN_CRS2_LM\"), stop.evaluations (5 -> 6)"));
  EXPECT_THAT(refusal({"stop.evaluations=5", "robustness.finer_step=false", "algorithm.seed=7"}),
              HasSubstr("changed: algorithm.seed (1 -> 7)"));
}

// run_time_limit_s (under MPI, how long a run may take on another rank) is in job.json
// only when given, so an older job's stays as it was, and a job resumes under another
// limit, or none: it changes no run.
TEST(Tune, TheRunTimeLimitIsAJobKeyUnderWhichAJobResumes) {
  EXPECT_FALSE(to_json(load_tune_job(kSineJob)).contains("run_time_limit_s"));
  EXPECT_EQ(to_json(load_tune_job(kSineJob, {"run_time_limit_s=30"})).value("run_time_limit_s", 0.0), 30.0);
  const std::string job = "objective: speed\nalgorithm: {name: GN_DIRECT_L}\nparameters:\n"
                          "  - {key: controller.sine.amplitude_N, lower: 10, upper: 90}\nrun_time_limit_s: 0\n";
  EXPECT_THAT(job_error(job), AllOf(HasSubstr("job.yaml:5: run_time_limit_s"), HasSubstr("(0, 1e9]")));
  const fs::path dir = scratch_dir();
  const std::vector<std::string> small = {"stop.evaluations=5", "robustness.finer_step=false"};
  run_job(kSineJob, dir, small);
  const std::string answer = testing_support::read_file(dir / "tune.json");
  std::vector<std::string> limited = small;
  limited.push_back("run_time_limit_s=30");
  EXPECT_FALSE(run_job(kSineJob, dir, limited).interrupted);
  EXPECT_THAT(testing_support::read_file(dir / "job.json"), HasSubstr("\"run_time_limit_s\": 30"));
  run_job(kSineJob, dir, small);
  EXPECT_EQ(testing_support::read_file(dir / "tune.json"), answer);
}

// A log whose columns are not the job's (another job's, or another wormtune's) is refused,
// naming the first column that differs.
TEST(Tune, ALogWithOtherColumnsIsRefusedNamingTheColumn) {
  const fs::path dir = scratch_dir();
  const std::vector<std::string> sets = {"stop.evaluations=2", "robustness.finer_step=false"};
  run_job(kSineJob, dir, sets);
  std::string log = read_file(dir / "evaluations.csv");
  const std::string column = ",narrowing.actuator_positive_work_per_m,";
  ASSERT_NE(log.find(column), std::string::npos);
  log.replace(log.find(column), column.size(), ",narrowing.work,");
  write_atomic(dir / "evaluations.csv", log);
  try {
    run_job(kSineJob, dir, sets);
    FAIL() << "resumed from a log with other columns";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("its columns are not this job's"),
                                HasSubstr("is 'narrowing.work', this job's is 'narrowing.actuator_positive_work_per_m'")));
  }
}

// A job resumed with a larger budget ends with the tune.json of an uninterrupted run with
// that budget, computing only the points the log does not hold; the old polish's rows stay
// in the log unasked.
TEST(Tune, ALargerBudgetResumesToTheLongerRunsTuneJson) {
  const fs::path dir = scratch_dir();
  const std::vector<std::string> sets = {"polish.algorithm=LN_BOBYQA", "polish.evaluations=3", "robustness.finer_step=false"};
  const auto with = [&](const std::string& budget) {
    std::vector<std::string> all = sets;
    all.push_back("stop.evaluations=" + budget);
    return all;
  };
  run_job(kSineJob, dir / "extended", with("5"));
  const TuneResult extended = run_job(kSineJob, dir / "extended", with("9"));
  const TuneResult whole = run_job(kSineJob, dir / "whole", with("9"));
  EXPECT_EQ(extended.summary["stages"][0]["evaluations"], 9);
  EXPECT_EQ(read_file(dir / "extended" / "tune.json"), read_file(dir / "whole" / "tune.json"));
  const auto timing = nlohmann::json::parse(read_file(dir / "extended" / "timing.json"));
  EXPECT_GE(timing["from_log"].get<int>(), 6);  // the start and the first five global points
  EXPECT_EQ(timing["from_log"].get<int>() + timing["computed"].get<int>(), whole.summary["evaluations"].get<int>());
  EXPECT_THAT(read_file(dir / "extended" / "job.json"), HasSubstr("\"evaluations\": 9"));
}

// The log is checked row by row: a row that fails its checksum (an edited value), a
// non-finite value under a right checksum, and a deleted middle row each cost one point
// computed again, said, and the rows after them are kept; tune.json ends as an
// uninterrupted run's.
TEST(Tune, ACorruptedLogCostsOnlyItsBadRows) {
  const fs::path dir = scratch_dir();
  const std::vector<std::string> sets = {"stop.evaluations=5", "robustness.finer_step=false"};
  run_job(kSineJob, dir / "whole", sets);
  const std::string whole = read_file(dir / "whole" / "evaluations.csv");
  std::vector<std::string> lines;
  for (std::size_t b = 0, e; (e = whole.find('\n', b)) != std::string::npos; b = e + 1) lines.push_back(whole.substr(b, e - b));
  ASSERT_EQ(lines.size(), 7u);  // the header, the start and five global points
  // Row 2's objective (its fourth cell) replaced, its checksum kept or made right.
  const auto with_objective = [&](const std::string& objective, bool reseal) {
    std::string row = lines[3];
    std::size_t at = 0;
    for (int c = 0; c < 3; ++c) at = row.find(',', at) + 1;
    row.replace(at, row.find(',', at) - at, objective);
    if (reseal) row = row.substr(0, row.rfind(',')) + "," + checksum(row.substr(0, row.rfind(',')));
    return row;
  };
  const auto resumed = [&](const std::string& name, const std::string& row2, const std::string& said) {
    std::string log;
    for (std::size_t l = 0; l < lines.size(); ++l) {
      if (l != 3) log += lines[l] + "\n";
      else if (!row2.empty()) log += row2 + "\n";
    }
    fs::copy(dir / "whole", dir / name, fs::copy_options::recursive);
    write_atomic(dir / name / "evaluations.csv", log);
    std::vector<std::string> notes;
    run_job(kSineJob, dir / name, sets, nullptr, {}, &notes);
    EXPECT_EQ(read_file(dir / name / "tune.json"), read_file(dir / "whole" / "tune.json")) << name;
    const auto timing = nlohmann::json::parse(read_file(dir / name / "timing.json"));
    EXPECT_EQ(timing["computed"], 1) << name;  // only the bad row's point
    std::string all;
    for (const std::string& n : notes) all += n + "\n";
    EXPECT_THAT(all, HasSubstr(said)) << name;
  };
  resumed("edited", with_objective("0.5", false), "evaluations.csv line 4: fails its checksum");
  resumed("minus_inf", with_objective("-inf", true), "evaluations.csv line 4: a cell that is not a finite number");
  resumed("nan", with_objective("nan", true), "evaluations.csv line 4: a cell that is not a finite number");
  resumed("deleted", "", "evaluations.csv: row 2 missing");
  EXPECT_THAT(read_file(dir / "edited" / "evaluations.rejected.csv"), HasSubstr(with_objective("0.5", false)));
  // A log saved with CRLF line ends (an editor's) is the same log.
  fs::copy(dir / "whole", dir / "crlf", fs::copy_options::recursive);
  std::string crlf;
  for (const std::string& line : lines) crlf += line + "\r\n";
  write_atomic(dir / "crlf" / "evaluations.csv", crlf);
  run_job(kSineJob, dir / "crlf", sets);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "crlf" / "timing.json"))["computed"], 0);
  EXPECT_EQ(read_file(dir / "crlf" / "tune.json"), read_file(dir / "whole" / "tune.json"));
}

// The rows of a CSV that wormtune wrote, by column name; a quoted cell only last (the
// runs files' failure), its quotes dropped.
std::vector<std::map<std::string, std::string>> csv_rows(const fs::path& file) {
  std::istringstream in(read_file(file));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::size_t b = 0, e = 0; e != std::string::npos; b = e + 1) header.push_back(line.substr(b, (e = line.find(',', b)) - b));
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    auto& row = rows.emplace_back();
    std::size_t b = 0;
    for (std::size_t c = 0; c < header.size(); ++c) {
      const bool quoted_cell = line[b] == '"';
      const std::size_t e = quoted_cell ? line.size() : std::min(line.find(',', b), line.size());
      row[header[c]] = quoted_cell ? line.substr(b + 1, e - b - 2) : line.substr(b, e - b);
      b = e + 1;
    }
  }
  return rows;
}

// Every drawn run is a file: the validation and the held-out (fresh seeds') draws beside the
// tuning draws, each the config its run simulates (a held-out draw simulated on its own gives
// the start's run in the runs file, to the bit), none the pipe of another; and
// stop.evaluations = 0 evaluates the start alone, so its robustness runs are the start's.
TEST(Draws, TheValidationAndHeldOutDrawsAreFilesOfTheirRuns) {
  const fs::path dir = scratch_dir();
  const TuneResult r = run_job(kRandomJob, dir, {"stop.evaluations=0", "validation={seeds: [21, 22], top: 2}"});
  EXPECT_EQ(r.summary["evaluations"], 1);
  EXPECT_TRUE(r.summary["stages"].empty());
  EXPECT_EQ(r.summary["best"]["u"], r.summary["start"]["u"]);
  const auto draws = csv_rows(dir / "draws" / "draws.csv");
  ASSERT_EQ(draws.size(), 10u);  // 4 tuning, 2 validation, 4 fresh seeds
  std::map<std::string, int> per_set;
  std::set<std::string> pipes;
  for (const auto& d : draws) {
    ++per_set[d.at("set")];
    pipes.insert(d.at("length_m") + " " + d.at("features"));
    EXPECT_TRUE(fs::is_regular_file(dir / "draws" / d.at("file"))) << d.at("file");
  }
  EXPECT_EQ(per_set, (std::map<std::string, int>{{"fresh_seeds", 4}, {"tuning", 4}, {"validation", 2}}));
  EXPECT_EQ(pipes.size(), 10u);  // no held-out or validation pipe is a tuning pipe
  EXPECT_EQ(draws[9].at("file"), "fresh_seeds/drawn_seed14.yaml");
  EXPECT_EQ(draws[9].at("narrowings"), "2");
  const Config drawn = load_config(dir / "draws" / "fresh_seeds" / "drawn_seed14.yaml");
  const auto outcome = run_all({{.name = "drawn", .title = "drawn", .config = drawn}}, {.jobs = 1, .write_files = false,
                                                                                         .progress = {}, .simulate = {}});
  const auto runs = csv_rows(dir / "robustness_fresh_seeds_runs.csv");
  ASSERT_EQ(runs.size(), 8u);  // the start's four runs as best and as start
  const auto& start14 = runs[7];
  ASSERT_EQ(start14.at("point") + " " + start14.at("run"), "start drawn_seed14");
  EXPECT_EQ(start14.at("distance_m"), shortest(outcome[0].summary["distance_m"].get<double>()));
  EXPECT_EQ(std::stod(start14.at("slip_loss_per_m")),
            outcome[0].summary["slip_loss_J"].get<double>() / outcome[0].summary["distance_m"].get<double>());
  std::set<std::string> sets_profiled;
  for (const auto& p : csv_rows(dir / "draws" / "profiles.csv")) sets_profiled.insert(p.at("set"));
  EXPECT_EQ(sets_profiled, (std::set<std::string>{"fresh_seeds", "tuning", "validation"}));
}

// The robustness stage's runs file holds every run of the best and the start: its
// successes are tune.json's, their mean slip loss its mean, the first failure its reason.
// Without the file (a job of wormtune 0.10.0) a resume computes the runs again, adds no
// row to the check's log, and ends with the same tune.json.
TEST(Tune, TheRobustnessRunsFileHoldsEveryRunAndIsComputedAgainWhenMissing) {
  const fs::path dir = scratch_dir();
  // Held-out seed 17 is a draw the start fails (it does not get through its narrowing).
  const std::vector<std::string> sets = {"stop.evaluations=4", "robustness.seeds=[11, 12, 13, 17]"};
  run_job(kRandomJob, dir, sets);
  const json summary = json::parse(read_file(dir / "tune.json"));
  const json& check = summary["robustness"]["fresh_seeds"];
  EXPECT_EQ(check["runs"], "robustness_fresh_seeds_runs.csv");
  const auto runs = csv_rows(dir / "robustness_fresh_seeds_runs.csv");
  ASSERT_EQ(runs.size(), 8u);
  for (const char* point : {"best", "start"}) {
    int ok = 0;
    double slip = 0;
    std::string first_failure;
    for (const auto& run : runs) {
      if (run.at("point") != point) continue;
      if (run.at("success") == "1") {
        ++ok;
        slip += std::stod(run.at("slip_loss_per_m"));
      } else if (first_failure.empty()) {
        first_failure = run.at("failure");
      }
    }
    const json& s = check[point]["scenarios"][0];
    EXPECT_EQ(ok, s["ok"].get<int>()) << point;
    EXPECT_NEAR(slip / ok, s["metrics"]["slip_loss_per_m"]["mean"].get<double>(), 1e-12) << point;
    EXPECT_EQ(first_failure, check[point]["reason"].get<std::string>()) << point;
  }
  EXPECT_NE(check["start"]["scenarios"][0]["ok"], 4);  // the start fails one of the four: a failure to compare
  const std::string log = read_file(dir / "robustness_fresh_seeds.csv");
  const std::string file = read_file(dir / "robustness_fresh_seeds_runs.csv");
  fs::remove(dir / "robustness_fresh_seeds_runs.csv");
  run_job(kRandomJob, dir, sets);
  EXPECT_EQ(read_file(dir / "robustness_fresh_seeds_runs.csv"), file);
  EXPECT_EQ(read_file(dir / "robustness_fresh_seeds.csv"), log);
  EXPECT_EQ(json::parse(read_file(dir / "tune.json")), summary);
}

// The shipped robust jobs draw their 100 held-out pipes (robustness.seeds) apart from their
// 16 tuning and 16 validation pipes, and the three jobs draw the same ones: A, B and C are
// tuned, chosen and checked on the same pipes.
TEST(Distribution, TheShippedRobustJobsHeldOutDrawsAreNewAndTheSameForEachController) {
  std::vector<std::vector<std::vector<std::string>>> per_job;
  for (const char* name : {"robust_sine_a", "robust_shc_b", "robust_shc_c"}) {
    const TuneJob job = load_tune_job(kSourceDir / "configs/tune" / (std::string(name) + ".yaml"), {"algorithm.name=GN_ISRES"});
    const Scenario& s = job.objective.scenarios.at(0);
    ASSERT_TRUE(s.random.has_value()) << name;
    const Config config = parse_config(job.objective.base_yaml, job.objective.origin, s.overrides);
    auto& draws = per_job.emplace_back();
    for (const auto* seeds : {&job.objective.seeds, &job.validation->seeds, &job.robustness_seeds}) {
      for (const std::uint64_t seed : *seeds) draws.push_back(draw(*s.random, config, job.objective.draw_seed, s.name, seed));
    }
    EXPECT_EQ(job.robustness_seeds.size(), 100u) << name;
    const std::set<std::vector<std::string>> distinct(draws.begin(), draws.end());
    EXPECT_EQ(distinct.size(), draws.size()) << name;  // 132 pipes, none twice
  }
  EXPECT_EQ(per_job[0], per_job[2]);
  EXPECT_EQ(per_job[1], per_job[2]);
}

}  // namespace
}  // namespace wormtune
