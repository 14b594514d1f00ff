// An objective function for tuning: a point u of the unit cube (optim/tune/parameters.h) sets
// the parameters, every scenario runs over the job's seeds on the shared runner (in
// memory, in parallel), and the runs' metrics reduce, in a fixed order, to one finite
// value to minimise, plus constraint values and every scenario's metrics.
//
//   run value     f = sum_i w_i m_i over the job's terms (speed enters as -speed)
//   scenario      mean of f over its seeds (common random numbers: the same seeds at
//                 every point), with the sample sd over the seeds
//   objective     mean (or the worst) over the scenarios; or, with an aggregate, the mean,
//                 worst, CVaR or quantile of f over every run of every scenario, pooled
//
// A run fails if its status is not ok, if the COM moved less than 1 cm forward (a stall
// or a backward crawl), if it did not get past its pipe's last narrowing, or if a metric
// the objective needs is null. A point with a failed run scores
//   kFailurePenalty * (2 - g),  g = mean over all its runs of clamp(distance / pipe length, 0, 1)
// in [1e6, 2e6] (with min_pass_rate: a point whose share of successful runs is below it;
// one at or above it scores its successful runs, and the share is a constraint): below every success (whose values are capped just under 1e6) and, among
// failures, better the farther the worms got. A point the SHC screen rejects, or whose
// values the config rejects, scores 2e6 without a simulation. No value is NaN or infinite.
// Evaluations are memoised by the exact bits of u.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "optim/tune/aggregate.h"
#include "optim/tune/distribution.h"
#include "optim/tune/parameters.h"
#include "optim/run/runner.h"

namespace wormtune {

constexpr double kFailurePenalty = 1e6;

// actuator_work_per_m is the net work (positive minus negative); compare and gait report
// the positive work, actuator_positive_work_per_m.
enum class Metric { slip_loss_per_m, cot_steady, cot_max, speed, actuator_work_per_m, actuator_positive_work_per_m };
constexpr std::size_t kMetricCount = 6;
// Its name in jobs, CSV columns and tune.json: "slip_loss_per_m", ...
const char* to_string(Metric m);
std::optional<Metric> metric_from_string(const std::string& name);
// What it measures, for --help and docs/tuning.md.
const char* describe(Metric m);

struct Term {
  Metric metric = Metric::slip_loss_per_m;
  double weight = 1.0;
};

// A named set of config overrides ("dotted.key=value"), run over the job's seeds; with a
// distribution, each seed's run draws its own pipe, friction and body on top of them.
struct Scenario {
  std::string name;
  std::vector<std::string> overrides;
  std::optional<Distribution> random;
};

// The SHC screen: the network's saddle must have an unstable and a stable direction and
// its predicted onset-to-onset interval (shc-analyze's passage + transit) lie in the band.
struct ShcScreen {
  double interval_min_s = 0;
  double interval_max_s = 0;
};

struct ObjectiveSpec {
  std::string base_yaml;  // the base config as YAML; scenarios and parameters override it
  std::string origin;     // names the job in error messages
  std::vector<Parameter> parameters;
  std::vector<Scenario> scenarios;
  std::vector<std::uint64_t> seeds;
  std::uint64_t draw_seed = 1;  // the random scenarios' draws: (draw_seed, name, seed)
  double start_offset_m = 0;  // the k-th seed's runs start (first_offset_index + k) * this further along
  // 0 for the tuning seeds (Plan's convention); the robustness stage's fresh seeds continue
  // after them, so that a deterministic controller's fresh runs are new runs, not the tuning's.
  std::size_t first_offset_index = 0;
  std::vector<Term> terms;
  bool worst_case = false;               // over scenarios: the worst instead of the mean
  std::optional<Aggregate> over_runs;    // instead: pooled over every run of every scenario
  std::optional<double> min_pass_rate;   // constraint: successful runs / runs >= this, in (0, 1]
  std::optional<double> min_speed_mps;   // constraint: mean speed over all runs >= this
  std::optional<ShcScreen> screen;       // constraint, checked before anything simulates
  int jobs = 1;                          // threads for an evaluation's runs
};

struct Stat {
  std::optional<double> mean, sd;  // over the seeds of one scenario; sd needs two
};

struct ScenarioResult {
  std::string name;
  int runs = 0;
  int ok = 0;                               // runs that succeeded
  std::optional<double> value;              // mean f over its seeds, if every run succeeded
  std::optional<double> value_sd;
  std::vector<Stat> metrics;                // one per Metric, over the successful runs
  double progress = 0;                      // mean clamp(distance / pipe length, 0, 1)
};

// One run of an evaluation, as the robustness stage's runs files keep it.
struct RunRecord {
  std::string run;             // its name: <scenario>, or <scenario>_seed<k>
  std::size_t scenario = 0;    // its scenario's index
  std::uint64_t seed = 0;      // 0 where the scenario runs once
  std::string status;          // summary.json's
  std::string failure;         // why it is not a success (as Evaluation::reason says); "" if it is
  std::optional<double> distance_m;
  double progress = 0;         // clamp(distance / pipe length, 0, 1)
  std::vector<std::optional<double>> metrics;  // one per Metric
};

struct Evaluation {
  std::vector<double> u;       // the point
  std::vector<double> values;  // the parameters' values there
  double objective = 0;        // finite
  std::string status;          // "ok", "failed", "screened" or "invalid"
  std::string reason;          // for anything but ok: the first failure
  std::vector<double> constraints;  // g <= 0 is feasible, in constraint_names() order
  std::vector<ScenarioResult> scenarios;
  // Every run, in the runs' order, when computed in this session (a log's rows do not
  // hold them); none for a point that did not simulate.
  std::vector<RunRecord> runs;
};

class Objective {
 public:
  // Throws ConfigError if the base with a scenario's overrides is invalid.
  explicit Objective(ObjectiveSpec spec);

  const ObjectiveSpec& spec() const { return spec_; }
  std::size_t dimension() const { return spec_.parameters.size(); }
  // "min_speed", "shc_screen", "pass_rate": the constraints the spec has, in order.
  std::vector<std::string> constraint_names() const;

  // Why a point that ran ("ok") misses its constraints, in words ("mean speed 0.058 m/s
  // < min_speed_mps 0.1"); "" for a feasible point or one that did not run.
  std::string infeasibility(const Evaluation& e) const;

  // The evaluation at u, from the memo if u was evaluated (or remembered) before.
  const Evaluation& evaluate(std::span<const double> u);
  // The evaluations at every point, in order: what the memo lacks is computed with all its
  // runs in one run_all call (a whole generation on every thread), reduced point by point
  // in order, so each is the same to the bit as evaluate's.
  std::vector<const Evaluation*> evaluate_batch(const std::vector<std::vector<double>>& points);
  // Puts an evaluation (e.g. read back from a log) into the memo.
  void remember(Evaluation evaluation);
  // Whether u is in the memo.
  bool known(std::span<const double> u) const;
  // Evaluations computed (not answered from the memo) so far.
  std::size_t computed() const { return computed_; }

  // The configs of a point's runs, one per scenario (before the seeds): what best_config
  // writes. Throws ConfigError if the config rejects the values.
  std::vector<std::string> scenario_overrides(std::span<const double> values, std::size_t scenario) const;

  struct Runs {
    std::vector<RunSpec> runs;           // every scenario over its seeds, in order
    std::vector<std::size_t> scenario;   // each run's scenario
    std::vector<std::uint64_t> seed;     // each run's seed (0 where a scenario runs once)
  };
  // The runs of a point with these parameter values. Throws ConfigError if a config
  // rejects them.
  Runs runs(std::span<const double> values) const;

 private:
  struct Pending {
    Evaluation evaluation;  // its status set already if nothing is to simulate
    Runs runs;
  };
  Pending prepare(std::span<const double> u) const;
  void reduce(Pending& p, std::span<const RunOutcome> outcomes) const;

  ObjectiveSpec spec_;
  std::vector<std::vector<std::vector<std::string>>> draws_;  // [scenario][seed]: its draw
  std::map<std::vector<std::uint64_t>, Evaluation> memo_;
  std::size_t computed_ = 0;
};

// Whether e succeeded and meets every constraint.
bool feasible(const Evaluation& e);
// Whether a is better than b: feasible successes first, then the lower objective.
bool better(const Evaluation& a, const Evaluation& b);
// An evaluation as tune.json and sweep.json hold it: status, reason, objective, feasible,
// the parameters by key, u, the constraints by name, every scenario's value and metrics.
nlohmann::json evaluation_json(const Objective& objective, const Evaluation& e);
// Where each scenario's pipe narrows (summary.json's narrowings_m), at the parameters'
// starts: what a reader of tune.json or sweep.json (compare) needs to know which scenarios
// have a narrowing to pass. [{name, narrowings_m}, ...]
nlohmann::json scenario_pipes(const Objective& objective);

// The memo key: the bits of each coordinate.
std::vector<std::uint64_t> bits_of(std::span<const double> u);

}  // namespace wormtune
