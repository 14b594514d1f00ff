#include "optim/sweep/sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "io/output_lock.h"
#include "io/results.h"
#include "optim/analysis/shc_analysis.h"
#include "optim/run/interrupt.h"
#include "optim/run/runner.h"
#include "optim/run/yaml_reader.h"
#include "optim/tune/evaluation_log.h"
#include "optim/tune/parameters.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// A directory holds one sweep: its job.json must be this one's, but for the per-run time
// limit (which changes no point: the new one is written).
void check_job(const fs::path& out, const json& job) {
  const fs::path file = out / "job.json";
  if (const auto text = read_text(file)) {
    const json earlier = json::parse(*text, nullptr, false);
    if (earlier == job) return;
    const auto without_limit = [](json j) {
      if (j.is_object() && j.contains("job") && j["job"].is_object()) j["job"].erase("run_time_limit_s");
      return j;
    };
    if (without_limit(earlier) == without_limit(job)) {
      write_atomic(file, dump(job));
      return;
    }
    std::string changed;
    if (earlier.is_object() && earlier.contains("job")) {
      for (const auto& [key, value] : job["job"].items()) {
        if (earlier["job"].value(key, json()) != value) changed += (changed.empty() ? "" : ", ") + key;
      }
    }
    throw ConfigError(out.string() + ": holds another sweep (changed: " +
                      (changed.empty() ? std::string("its job.json is not a sweep's") : changed) +
                      "); use another --out, or delete it to start again");
  }
  write_atomic(file, dump(job));
}

// How many times over a batch of points fills the runner's slots with runs.
constexpr std::size_t kBatchRounds = 32;

// The runs a point takes (scenarios x seeds, or one run a scenario for a deterministic
// controller without start offsets), as the point u has them.
std::size_t runs_per_point(const Objective& objective, std::span<const double> u) {
  const ObjectiveSpec& spec = objective.spec();
  try {
    return std::max<std::size_t>(1, objective.runs(to_values(spec.parameters, u)).runs.size());
  } catch (const ConfigError&) {  // the config rejects this point: the most a point can take
    return std::max<std::size_t>(1, spec.scenarios.size() * spec.seeds.size());
  }
}

// "shard2of8": a shard's files are sweep.shard2of8.csv and timing.shard2of8.json.
std::string shard_tag(const Shard& shard) {
  return "shard" + std::to_string(shard.index) + "of" + std::to_string(shard.count);
}

// shc-analyze's predicted onset-to-onset interval of the point's network (first scenario),
// or null for a sine or a network without a cycle.
json predicted_interval(const Objective& objective, const Evaluation& e) {
  const ObjectiveSpec& spec = objective.spec();
  try {
    const Config c = parse_config(spec.base_yaml, spec.origin, objective.scenario_overrides(e.values, 0));
    if (c.controller.type != "shc" && c.controller.type != "shc_feedback") return nullptr;
    ShcParams p = shc_params_of(c);
    p.sim_time = 0;  // the prediction only
    const ShcAnalysis a = analyze_shc(p);
    return std::isfinite(a.predicted_interval_s) && a.predicted_interval_s > 0 ? json(a.predicted_interval_s) : json();
  } catch (const std::exception&) {
    return nullptr;
  }
}

}  // namespace

SweepResult sweep(const SweepJob& job, const SweepOptions& options) {
  const json job_json = {{"wormtune_version", version()}, {"job", to_json(job)}};
  // Shards run at once into one directory, each its own rows: each takes its own lock.
  const OutputLock lock(options.out, "sweep",
                        options.shard ? OutputLock::shard_lock_name(options.shard->index, options.shard->count)
                                      : OutputLock::kFileName);
  prepare_output_dir(options.out);
  check_job(options.out, job_json);
  ObjectiveSpec spec = job.job.objective;
  spec.jobs = options.jobs;
  Objective objective(std::move(spec));
  const std::vector<std::vector<double>> points = design_points(job.design, objective.dimension());

  // The shards' rows answer the unsharded sweep's points; its own log, its resume.
  std::vector<std::unique_ptr<EvaluationLog>> shard_logs;
  if (!options.shard) {
    for (const auto& entry : fs::directory_iterator(options.out)) {
      const std::string name = entry.path().filename().string();
      if (!name.starts_with("sweep.shard") || !name.ends_with(".csv")) continue;
      shard_logs.push_back(std::make_unique<EvaluationLog>(entry.path(), objective));
      for (const LoggedEvaluation& row : shard_logs.back()->rows()) objective.remember(row.evaluation);
    }
  }
  EvaluationLog log(options.out / (options.shard ? "sweep." + shard_tag(*options.shard) + ".csv" : "sweep.csv"), objective);
  // A log's rows are numbered 0, 1, ... (EvaluationLog): a point's place among this run's
  // points, which for the unsharded sweep is its index in the design.
  // Every logged row answers its point; a refused row's point is computed again and its
  // row put back in its place (EvaluationLog::append).
  for (const LoggedEvaluation& row : log.rows()) objective.remember(row.evaluation);

  SweepResult result;
  std::vector<std::size_t> mine;  // this shard's points, in the design's order
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!options.shard || options.shard->holds(k)) mine.push_back(k);
  }
  // Points go to the objective in batches whose runs fill the runner's slots (threads,
  // times the ranks under MPI) kBatchRounds times over: one run_all call each, so the
  // ranks stay busy, while an interrupt abandons at most one batch's runs.
  const std::size_t batch_points =
      mine.empty() ? 1 : std::max<std::size_t>(1, kBatchRounds * run_slots(options.jobs) / runs_per_point(objective, points[mine.front()]));
  std::size_t computed = 0;
  const auto start = Clock::now();
  std::vector<const Evaluation*> evaluated(points.size(), nullptr);
  for (std::size_t first = 0; first < mine.size();) {
    if (options.stop != nullptr && options.stop->load()) {
      result.interrupted = true;
      break;
    }
    // The next points up to batch_points of them to compute; those the logs answer ride along.
    std::vector<std::vector<double>> batch;
    std::vector<bool> from_log;
    std::size_t fresh = 0, end = first;
    for (; end < mine.size() && (fresh < batch_points || objective.known(points[mine[end]])); ++end) {
      batch.push_back(points[mine[end]]);
      from_log.push_back(objective.known(batch.back()));
      fresh += !from_log.back();
    }
    const std::size_t before = objective.computed();
    std::vector<const Evaluation*> evaluations;
    try {
      evaluations = objective.evaluate_batch(batch);
    } catch (const Interrupted&) {  // its runs abandoned, its points unlogged: a resume computes them
      result.interrupted = true;
      break;
    }
    computed += objective.computed() - before;
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    for (std::size_t j = 0; j < batch.size(); ++j) {
      const std::size_t k = mine[first + j];
      const Evaluation& e = *evaluations[j];
      log.append({.index = result.points, .stage = "sweep", .evaluation = e});
      evaluated[k] = &e;
      ++result.points;
      result.failed += e.status != "ok";
      if (options.progress) {
        options.progress({.index = k, .done = result.points, .total = mine.size(), .last = &e, .from_log = from_log[j],
                          .elapsed_s = t, .computed_per_s = t > 0 ? static_cast<double>(computed) / t : 0.0});
      }
    }
    first = end;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  write_atomic(options.out / (options.shard ? "timing." + shard_tag(*options.shard) + ".json" : "timing.json"),
               dump({{"wall_time_s", wall},
                     {"computed", computed},
                     {"from_log", result.points - computed},
                     {"computed_per_s", wall > 0 ? static_cast<double>(computed) / wall : 0.0},
                     {"jobs", options.jobs}}));
  if (options.shard) return result;

  json keys = json::array(), rows = json::array();
  for (const Parameter& p : objective.spec().parameters) keys.push_back(p.key);
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (evaluated[k] == nullptr) continue;
    json row = evaluation_json(objective, *evaluated[k]);
    for (const Parameter& p : objective.spec().parameters) {  // an integer key's values as integers
      if (p.integer) row["parameters"][p.key] = std::llround(row["parameters"][p.key].get<double>());
    }
    row["index"] = k;
    row["shc_predicted_interval_s"] = predicted_interval(objective, *evaluated[k]);
    rows.push_back(std::move(row));
  }
  result.summary = {{"wormtune_version", version()},
                    {"status", result.interrupted ? "interrupted" : "finished"},
                    {"design", job_json["job"]["design"]},
                    {"keys", keys},
                    {"scenarios", scenario_pipes(objective)},
                    {"points", rows},
                    {"evaluated", result.points},
                    {"failed", result.failed},
                    {"job", job_json["job"]}};
  write_atomic(options.out / "sweep.json", dump(result.summary));
  return result;
}

}  // namespace wormtune
