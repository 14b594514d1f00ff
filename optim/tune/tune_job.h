// A tuning job (`wormtune tune JOB.yaml`): what to vary, where to run it, what to
// minimise, and how NLopt searches. The job format:
//
//   base:        a config (inline map, the keys of configs/*.yaml) or the path of a config
//                file (relative to the job file); scenarios and parameters override it
//   parameters:  a list of {key, lower, upper, scale (lin or log, default lin), start
//                (default: the base's value)}; key: any real-valued config key (an
//                integer key, e.g. body.segments, is refused: a sweep's grid takes it)
//   scenarios:   a list of {name, set, random}: set is a map of config keys overriding the base
//                (pipe, friction, body, ...); default: one scenario "base" without overrides
//   seeds:       the seeds every scenario runs over, the same at every point (default [1])
//   draw_seed:   with a scenario's random: block (optim/tune/distribution.h), the draws' seed (default 1)
//   start_offset_m: the k-th seed's runs start k * this further along, in [0, 0.001]
//   objective:   {terms: [{metric, weight}], over_scenarios: mean | worst, or aggregate: mean |
//                worst | cvar (alpha) | quantile (q) over every run; docs/robust-tuning.md}, or a metric's
//                name alone; metrics: slip_loss_per_m, cot_steady, cot_max, speed
//                (maximised), actuator_work_per_m (net), actuator_positive_work_per_m
//   constraints: {min_speed_mps: v, shc_screen: {interval_min_s, interval_max_s}, min_pass_rate}
//   algorithm:   {name, local (for GN_MLSL_LDS; default LN_BOBYQA), seed (default 1),
//                population (of the stochastic global algorithms; default NLopt's)}
//   stop:        {evaluations (default 100; 0: no global search, the start alone, e.g. to run
//                a given controller through a job's validation and robustness runs), time_s,
//                ftol_rel, xtol_rel (0: off)}
//   polish:      {algorithm (a local one), evaluations}: a local search from the best
//   validation:  {seeds, scenarios, top (default 5)}: the best `top` points again on these
//                seeds (not tuning seeds), the answer chosen there; docs/robust-tuning.md
//   robustness:  {seeds: fresh seeds, scenarios: held-out {name, set}, finer_step: true};
//                the fresh seeds' start offsets continue after the tuning seeds' (k = 5, 6,
//                ... after five), so a deterministic controller's fresh runs are new ones
//   run_time_limit_s: under MPI, the seconds a run may take before it is abandoned and
//                the job ends (default: --run-time-limit's 600);
//                --run-time-limit overrides it. It changes no result: a job resumes under
//                another limit
//
// Strict: an unknown key, a wrong value, a key that is not a real-valued config key, empty
// bounds, a log scale with a bound <= 0 or a start outside the bounds throw ConfigError
// naming the job file, the line and the key, before anything runs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "optim/tune/objective.h"
#include "wormtune/config.h"

namespace wormtune {

struct TuneStage {
  std::string algorithm;   // NLopt's name
  std::string local;       // for GN_MLSL_LDS
  int population = 0;      // 0: NLopt's default
  int evaluations = 0;     // budget of distinct points
};

// The selection on validation runs: the best `top` distinct points of the search again,
// on seeds disjoint from the tuning seeds (and optionally other scenarios); the answer is
// the best of them there.
struct ValidationSpec {
  std::vector<std::uint64_t> seeds;
  std::vector<Scenario> scenarios;  // empty: the tuning scenarios
  int top = 5;
};

struct TuneJob {
  static constexpr std::size_t max_seeds = 1000;
  Config base;                        // the resolved base (with --set base.* applied)
  ObjectiveSpec objective;            // base, parameters, scenarios, seeds, terms, constraints
  TuneStage global;
  std::optional<TuneStage> polish;
  std::uint64_t algorithm_seed = 1;
  double time_s = 0;                  // wall-time limit, 0: none
  double ftol_rel = 0, xtol_rel = 0;
  std::vector<std::uint64_t> robustness_seeds;     // fresh seeds; empty: none
  std::vector<Scenario> held_out;                  // held-out scenarios
  bool finer_step = true;                          // re-evaluate the best at dt_max_s / 4
  std::optional<ValidationSpec> validation;
  std::optional<double> run_time_limit_s;          // given: job.json holds it (older jobs' stays as it was)
};

// Reads a job; `overrides` are --set "dotted.key=value" on the job's keys (base.* reach
// the base config).
TuneJob load_tune_job(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
// integer_keys: the parameters may be integer config keys (a sweep's grid, which keeps their
// values integers); a tuning job's must be real-valued.
TuneJob parse_tune_job(const std::string& yaml, const std::string& origin,
                       const std::vector<std::string>& overrides = {},
                       const std::filesystem::path& dir = ".", bool integer_keys = false);

// Everything the job resolved to (defaults included): tune.json's "job", and what a
// resumed directory must match.
nlohmann::json to_json(const TuneJob& job);

}  // namespace wormtune
