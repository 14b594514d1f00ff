#include "optim/tune/objective.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "io/results.h"
#include "optim/run/plan.h"
#include "optim/run/runner.h"
#include "optim/analysis/shc_analysis.h"
#include "wormtune/config_yaml.h"
#include "wormtune/pipe.h"

namespace wormtune {
namespace {

using nlohmann::json;

json optional_json(const std::optional<double>& x) { return x ? json(*x) : json(); }

constexpr double kStall_m = 0.01;  // a run whose COM moved less than this forward stalled
constexpr double kBestFailure = kFailurePenalty;
constexpr double kNoSimulation = 2 * kFailurePenalty;
constexpr double kSuccessCap = 0.999 * kFailurePenalty;

struct MetricInfo {
  Metric metric;
  const char* name;
  const char* text;
};

constexpr MetricInfo kMetrics[kMetricCount] = {
    {Metric::slip_loss_per_m, "slip_loss_per_m",
     "slip loss over the run per metre of COM travel, J/m (summary.json slip_loss_J / distance_m)"},
    {Metric::cot_steady, "cot_steady",
     "steady frictional cost of transport, J/(kg m) (cot_steady_J_per_kg_m; needs straight pipe after the ramp)"},
    {Metric::cot_max, "cot_max", "largest cost of transport over 1 s windows, J/(kg m) (cot_max_J_per_kg_m)"},
    {Metric::speed, "speed", "mean COM speed after the ramp, m/s (speed_mps); maximised: it enters as -speed"},
    {Metric::actuator_work_per_m, "actuator_work_per_m",
     "net actuator work per metre of COM travel, J/m (actuator_work_J / distance_m: positive minus negative)"},
    {Metric::actuator_positive_work_per_m, "actuator_positive_work_per_m",
     "positive actuator work per metre of COM travel, J/m (actuator_positive_work_J / distance_m; as compare and gait report it)"},
};


// A run's metrics, in Metric order (null where the summary lacks what they need).
std::vector<std::optional<double>> metrics_of(const json& s) {
  const auto distance = json_number(s, "distance_m");
  const auto per_m = [&](const char* key) { return per_metre(json_number(s, key), distance); };
  return {per_m("slip_loss_J"), json_number(s, "cot_steady_J_per_kg_m"), json_number(s, "cot_max_J_per_kg_m"),
          json_number(s, "speed_mps"), per_m("actuator_work_J"), per_m("actuator_positive_work_J")};
}

// Why a run does not count as a success, or "" if it does.
std::string failure_of(const RunSpec& run, const json& s, const std::vector<std::optional<double>>& metrics,
                       const std::vector<Term>& terms) {
  if (s.value("status", "") != "ok") return run.title + ": " + s.value("status", "") + " (" + s.value("reason", "") + ")";
  const auto distance = json_number(s, "distance_m");
  if (!distance || *distance < kStall_m) {
    return run.title + ": stalled or crawled backward (COM moved " +
           (distance ? shortest(*distance) + " m" : std::string("nothing")) + ")";
  }
  if (s.value("passed_narrowing", json()) == json(false)) return run.title + ": did not pass the narrowing";
  for (const Term& t : terms) {
    if (!metrics[static_cast<std::size_t>(t.metric)]) {
      return run.title + std::string(": no value of ") + to_string(t.metric);
    }
  }
  return "";
}

Stat stat(const std::vector<double>& values) {
  Stat s;
  if (values.empty()) return s;
  double mean = 0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  s.mean = mean;
  if (values.size() > 1) {
    double ss = 0;
    for (double v : values) ss += (v - mean) * (v - mean);
    s.sd = std::sqrt(ss / static_cast<double>(values.size() - 1));
  }
  return s;
}

// The screen's violation: 0 inside the band, the relative distance outside it, 1 without
// a cycle (no saddle with an unstable and a stable direction, or no finite prediction).
double screen_violation(const ShcScreen& screen, const Config& config) {
  ShcParams p = shc_params_of(config);
  p.sim_time = 0;  // the prediction only: no SDE run
  try {
    const ShcAnalysis a = analyze_shc(p);
    const double interval = a.predicted_interval_s;
    if (!(a.lambda_u > 0) || !(a.lambda_s > 0) || !std::isfinite(interval) || !(interval > 0)) return 1.0;
    if (interval < screen.interval_min_s) return (screen.interval_min_s - interval) / screen.interval_min_s;
    if (interval > screen.interval_max_s) return std::min(1.0, (interval - screen.interval_max_s) / screen.interval_max_s);
    return 0.0;
  } catch (const std::exception&) {
    return 1.0;
  }
}

}  // namespace

const char* to_string(Metric m) { return kMetrics[static_cast<std::size_t>(m)].name; }

const char* describe(Metric m) { return kMetrics[static_cast<std::size_t>(m)].text; }

std::optional<Metric> metric_from_string(const std::string& name) {
  for (const MetricInfo& info : kMetrics) {
    if (name == info.name) return info.metric;
  }
  return std::nullopt;
}

bool feasible(const Evaluation& e) {
  if (e.status != "ok") return false;
  for (double g : e.constraints) {
    if (g > 0) return false;
  }
  return true;
}

bool better(const Evaluation& a, const Evaluation& b) {
  if (feasible(a) != feasible(b)) return feasible(a);
  return a.objective < b.objective;
}

std::vector<std::uint64_t> bits_of(std::span<const double> u) {
  std::vector<std::uint64_t> bits;
  for (double x : u) bits.push_back(std::bit_cast<std::uint64_t>(x));
  return bits;
}

Objective::Objective(ObjectiveSpec spec) : spec_(std::move(spec)) {
  for (const Scenario& s : spec_.scenarios) {
    const Config config = parse_config(spec_.base_yaml, spec_.origin, s.overrides);
    auto& draws = draws_.emplace_back();
    if (!s.random) continue;
    for (const std::uint64_t seed : spec_.seeds) {
      draws.push_back(draw(*s.random, config, spec_.draw_seed, s.name, seed));
      std::vector<std::string> overrides = s.overrides;
      overrides.insert(overrides.end(), draws.back().begin(), draws.back().end());
      try {
        parse_config(spec_.base_yaml, spec_.origin, overrides);
      } catch (const ConfigError& e) {
        throw ConfigError(spec_.origin + ": scenario " + s.name + "'s random: block draws an invalid config for seed " +
                          std::to_string(seed) + " (" + e.what() + "); narrow its ranges");
      }
    }
  }
}

std::vector<std::string> Objective::constraint_names() const {
  std::vector<std::string> names;
  if (spec_.min_speed_mps) names.push_back("min_speed");
  if (spec_.screen) names.push_back("shc_screen");
  if (spec_.min_pass_rate) names.push_back("pass_rate");
  return names;
}

std::vector<std::string> Objective::scenario_overrides(std::span<const double> values, std::size_t scenario) const {
  std::vector<std::string> overrides = spec_.scenarios[scenario].overrides;
  for (std::string& o : to_overrides(spec_.parameters, values)) overrides.push_back(std::move(o));
  return overrides;
}

Objective::Runs Objective::runs(std::span<const double> values) const {
  Runs out;
  for (std::size_t s = 0; s < spec_.scenarios.size(); ++s) {
    const Scenario& scenario = spec_.scenarios[s];
    const std::vector<std::string> overrides = scenario_overrides(values, s);
    const Config config = parse_config(spec_.base_yaml, spec_.origin, overrides);
    const std::vector<std::string> point = to_overrides(spec_.parameters, values);
    std::string context;
    for (const std::string& o : point) context += (context.empty() ? "" : ", ") + o;
    const bool per_seed = scenario.random || is_stochastic(config.controller) || spec_.start_offset_m > 0;
    const std::size_t seeds = per_seed ? spec_.seeds.size() : 1;
    for (std::size_t k = 0; k < seeds; ++k) {
      RunSpec run{.name = scenario.name, .title = scenario.name, .config = config, .context = context};
      if (scenario.random) {  // the draw goes before the parameters, like the scenario's set
        std::vector<std::string> drawn = scenario.overrides;
        drawn.insert(drawn.end(), draws_[s][k].begin(), draws_[s][k].end());
        drawn.insert(drawn.end(), point.begin(), point.end());
        run.config = parse_config(spec_.base_yaml, spec_.origin, drawn);
      }
      if (per_seed) {
        run.config.seed = spec_.seeds[k];
        run.config.body.start_m += static_cast<double>(spec_.first_offset_index + k) * spec_.start_offset_m;
        run.title += " seed " + std::to_string(spec_.seeds[k]);
        run.name += "_seed" + std::to_string(spec_.seeds[k]);
        validate(run.config, spec_.origin + ", scenario " + run.title);
      }
      out.runs.push_back(std::move(run));
      out.scenario.push_back(s);
      out.seed.push_back(per_seed ? spec_.seeds[k] : 0);
    }
  }
  return out;
}

bool Objective::known(std::span<const double> u) const { return memo_.contains(bits_of(u)); }

void Objective::remember(Evaluation evaluation) {
  auto key = bits_of(evaluation.u);
  memo_.insert_or_assign(std::move(key), std::move(evaluation));
}

const Evaluation& Objective::evaluate(std::span<const double> u) {
  if (const auto it = memo_.find(bits_of(u)); it != memo_.end()) return it->second;
  return *evaluate_batch({std::vector<double>(u.begin(), u.end())}).front();
}

Objective::Pending Objective::prepare(std::span<const double> u) const {
  Pending p;
  Evaluation& e = p.evaluation;
  e.u.assign(u.begin(), u.end());
  e.values = to_values(spec_.parameters, u);
  const double no_speed = spec_.min_speed_mps.value_or(0.0);
  double violation = 0;
  try {
    p.runs = runs(e.values);
    if (spec_.screen) violation = screen_violation(*spec_.screen, p.runs.runs.front().config);
  } catch (const ConfigError& error) {
    e.status = "invalid";
    e.reason = error.what();
  }
  if (spec_.min_speed_mps) e.constraints.push_back(no_speed);
  if (spec_.screen) e.constraints.push_back(violation);
  if (spec_.min_pass_rate) e.constraints.push_back(*spec_.min_pass_rate);  // nothing passed
  if (e.status.empty() && violation > 0) {
    e.status = "screened";
    e.reason = "the SHC screen rejects the network (violation " + shortest(violation) + ")";
  }
  if (!e.status.empty()) {
    p.runs = {};
    e.objective = kNoSimulation;
    for (const Scenario& s : spec_.scenarios) {
      e.scenarios.push_back({.name = s.name, .runs = 0, .ok = 0, .value = {}, .value_sd = {},
                             .metrics = std::vector<Stat>(kMetricCount), .progress = 0});
    }
  }
  return p;
}

void Objective::reduce(Pending& p, std::span<const RunOutcome> outcomes) const {
  Evaluation& e = p.evaluation;
  const std::vector<RunSpec>& runs = p.runs.runs;
  const std::vector<std::size_t>& scenario_of = p.runs.scenario;

  // Reduce in the runs' order: the same bits at any thread count.
  std::vector<std::vector<double>> f(spec_.scenarios.size());
  std::vector<std::vector<std::vector<double>>> m(spec_.scenarios.size(), std::vector<std::vector<double>>(kMetricCount));
  std::vector<double> progress(spec_.scenarios.size(), 0.0);
  std::vector<int> count(spec_.scenarios.size(), 0), ok(spec_.scenarios.size(), 0);
  std::vector<double> pooled;  // f of every successful run, in the runs' order
  double speed_sum = 0, progress_sum = 0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::size_t s = scenario_of[r];
    const json& summary = outcomes[r].summary;
    const auto metrics = metrics_of(summary);
    const double got = std::clamp(json_number(summary, "distance_m").value_or(0.0) / runs[r].config.pipe.length_m, 0.0, 1.0);
    progress[s] += got;
    progress_sum += got;
    speed_sum += json_number(summary, "speed_mps").value_or(0.0);
    ++count[s];
    const std::string failure = failure_of(runs[r], summary, metrics, spec_.terms);
    e.runs.push_back({.run = runs[r].name, .scenario = s, .seed = p.runs.seed[r], .status = summary.value("status", ""),
                      .failure = failure, .distance_m = json_number(summary, "distance_m"), .progress = got,
                      .metrics = metrics});
    if (!failure.empty()) {
      if (e.reason.empty()) e.reason = failure;
      continue;
    }
    ++ok[s];
    double value = 0;
    for (const Term& t : spec_.terms) {
      const double x = *metrics[static_cast<std::size_t>(t.metric)];
      value += t.weight * (t.metric == Metric::speed ? -x : x);
    }
    f[s].push_back(value);
    pooled.push_back(value);
    for (std::size_t i = 0; i < kMetricCount; ++i) {
      if (metrics[i]) m[s][i].push_back(*metrics[i]);
    }
  }

  // Without min_pass_rate every run must succeed; with it, the scenarios' values are over
  // their successful runs, and a scenario without one leaves the two-level aggregate.
  const double pass_rate = static_cast<double>(pooled.size()) / static_cast<double>(runs.size());
  const bool passed = spec_.min_pass_rate ? !pooled.empty() && pass_rate >= *spec_.min_pass_rate
                                          : pooled.size() == runs.size();
  double aggregate = spec_.worst_case ? -HUGE_VAL : 0.0;
  int counted = 0;
  for (std::size_t s = 0; s < spec_.scenarios.size(); ++s) {
    ScenarioResult result{.name = spec_.scenarios[s].name, .runs = count[s], .ok = ok[s], .value = {},
                          .value_sd = {}, .metrics = {}, .progress = progress[s] / count[s]};
    for (std::size_t i = 0; i < kMetricCount; ++i) result.metrics.push_back(stat(m[s][i]));
    if (ok[s] == count[s] || (spec_.min_pass_rate && ok[s] > 0)) {
      const Stat v = stat(f[s]);
      result.value = v.mean;
      result.value_sd = v.sd;
      aggregate = spec_.worst_case ? std::max(aggregate, *v.mean) : aggregate + *v.mean;
      ++counted;
    }
    e.scenarios.push_back(std::move(result));
  }
  if (!spec_.worst_case) aggregate /= static_cast<double>(counted);
  if (spec_.over_runs && passed) aggregate = wormtune::aggregate(pooled, *spec_.over_runs);
  const double mean_progress = progress_sum / static_cast<double>(runs.size());
  if (passed && std::isfinite(aggregate)) {
    e.status = "ok";
    e.objective = std::min(aggregate, kSuccessCap);
  } else {
    e.status = "failed";
    if (e.reason.empty()) e.reason = "a value is not finite";
    e.objective = kBestFailure * (2.0 - mean_progress);
  }
  if (spec_.min_speed_mps) {
    e.constraints[0] = *spec_.min_speed_mps - speed_sum / static_cast<double>(runs.size());
  }
  if (spec_.min_pass_rate) e.constraints.back() = *spec_.min_pass_rate - pass_rate;
}

std::vector<const Evaluation*> Objective::evaluate_batch(const std::vector<std::vector<double>>& points) {
  std::vector<Pending> pending;
  std::set<std::vector<std::uint64_t>> queued;
  for (const std::vector<double>& u : points) {
    auto key = bits_of(u);
    if (!memo_.contains(key) && queued.insert(std::move(key)).second) pending.push_back(prepare(u));
  }
  std::vector<RunSpec> all;
  for (const Pending& p : pending) all.insert(all.end(), p.runs.runs.begin(), p.runs.runs.end());
  const std::vector<RunOutcome> outcomes =
      all.empty() ? std::vector<RunOutcome>{}
                  : run_all(all, {.jobs = spec_.jobs, .write_files = false, .progress = {}, .simulate = {}});
  // Reduced point by point in the batch's order: the same bits as one at a time.
  std::size_t offset = 0;
  for (Pending& p : pending) {
    if (!p.evaluation.status.empty()) continue;
    reduce(p, std::span(outcomes).subspan(offset, p.runs.runs.size()));
    offset += p.runs.runs.size();
  }
  for (Pending& p : pending) {
    memo_.emplace(bits_of(p.evaluation.u), std::move(p.evaluation));
    ++computed_;
  }
  std::vector<const Evaluation*> out;
  for (const std::vector<double>& u : points) out.push_back(&memo_.at(bits_of(u)));
  return out;
}

std::string Objective::infeasibility(const Evaluation& e) const {
  if (e.status != "ok") return "";
  const auto words = [](double x) {  // three digits: this is for reading
    std::ostringstream s;
    s << std::setprecision(3) << x;
    return s.str();
  };
  std::string why;
  const std::vector<std::string> names = constraint_names();
  for (std::size_t k = 0; k < e.constraints.size(); ++k) {
    if (!(e.constraints[k] > 0)) continue;
    if (!why.empty()) why += "; ";
    if (names[k] == "min_speed" && spec_.min_speed_mps)
      why += "mean speed " + words(*spec_.min_speed_mps - e.constraints[k]) + " m/s < min_speed_mps " +
             words(*spec_.min_speed_mps);
    else
      why += names[k] + " violated by " + words(e.constraints[k]);
  }
  return why;
}

nlohmann::json evaluation_json(const Objective& objective, const Evaluation& e) {
  const ObjectiveSpec& spec = objective.spec();
  json parameters = json::object(), constraints = json::object(), scenarios = json::array();
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) parameters[spec.parameters[i].key] = e.values[i];
  const auto names = objective.constraint_names();
  for (std::size_t i = 0; i < names.size(); ++i) constraints[names[i]] = e.constraints[i];
  for (const ScenarioResult& s : e.scenarios) {
    json metrics = json::object();
    for (std::size_t m = 0; m < kMetricCount; ++m) {
      metrics[to_string(static_cast<Metric>(m))] = {{"mean", optional_json(s.metrics[m].mean)},
                                                    {"sd", optional_json(s.metrics[m].sd)}};
    }
    scenarios.push_back({{"name", s.name},
                         {"value", optional_json(s.value)},
                         {"value_sd", optional_json(s.value_sd)},
                         {"ok", s.ok},
                         {"runs", s.runs},
                         {"progress", s.progress},
                         {"metrics", metrics}});
  }
  return {{"status", e.status},     {"reason", e.reason},          {"objective", e.objective},
          {"feasible", feasible(e)}, {"parameters", parameters},    {"u", e.u},
          {"constraints", constraints}, {"scenarios", scenarios}};
}

json scenario_pipes(const Objective& objective) {
  const ObjectiveSpec& spec = objective.spec();
  std::vector<double> start;
  for (const Parameter& p : spec.parameters) start.push_back(p.start);
  json list = json::array();
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    const Config c = parse_config(spec.base_yaml, spec.origin, objective.scenario_overrides(start, s));
    list.push_back({{"name", spec.scenarios[s].name}, {"narrowings_m", Pipe(c.pipe).features()}});
  }
  return list;
}

}  // namespace wormtune
