#include "optim/tune/tune.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <sstream>

#include "io/output_lock.h"
#include "io/results.h"
#include "optim/tune/draws.h"
#include "optim/tune/evaluation_log.h"
#include "optim/tune/nlopt_adapter.h"
#include "optim/run/interrupt.h"
#include "optim/tune/pagmo_adapter.h"
#include "optim/tune/robustness_runs.h"
#include "optim/tune/validation.h"
#include "optim/run/plan.h"
#include "optim/run/runner.h"
#include "optim/run/yaml_reader.h"
#include "wormtune/pipe.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// A population method's fitness, with the constraints folded in: a feasible success
// scores its objective (below 0.999e6), an infeasible success 0.999e6 + 1e3 v (v the sum
// of the violations, at most 1), a failure its penalty (1e6 and above), in that order.
double penalised(const Evaluation& e) {
  if (e.status != "ok" || feasible(e)) return e.objective;
  double v = 0;
  for (double g : e.constraints) v += std::max(g, 0.0);
  return 0.999 * kFailurePenalty + 1e3 * std::min(v, 1.0);
}

// The session: the distinct points in the order NLopt asked them, answered from the memo
// (which holds the earlier sessions' rows) or computed and logged.
class Session {
 public:
  Session(const TuneJob& job, const TuneOptions& options, Objective& objective, EvaluationLog& log)
      : job_(job), options_(options), objective_(objective), log_(log), start_(Clock::now()) {
    for (const LoggedEvaluation& row : log.rows()) objective.remember(row.evaluation);
    budget_ = 1 + static_cast<std::size_t>(job.global.evaluations) +
              (job.polish ? static_cast<std::size_t>(job.polish->evaluations) : 0);
  }

  // Answers NLopt at u in `stage`, whose budget of distinct points is `budget`.
  const Evaluation& ask(std::span<const double> u, const std::string& stage, std::size_t budget) {
    if (options_.stop != nullptr && options_.stop->load()) throw SolverStop("INTERRUPTED");
    auto key = bits_of(u);
    if (seen_.contains(key)) {
      // A memo answer is free, but an algorithm that only repeats itself has converged.
      if (++repeats_ > kMaxRepeats) throw SolverStop("REPEATS_ONLY");
      return evaluate(u);
    }
    repeats_ = 0;
    if (in_stage_ >= budget) throw SolverStop("MAXEVAL_REACHED");
    check_time();
    const bool from_log = objective_.known(u);
    const std::size_t computed_before = objective_.computed();
    const Evaluation& e = evaluate(u);
    computed_ += objective_.computed() - computed_before;
    record(stage, e, from_log);
    return e;
  }

  // Answers a population method's generation: its new distinct points, up to the budget,
  // computed as one batch and logged in order; then MAXEVAL_REACHED if the budget ended it.
  std::vector<const Evaluation*> ask_batch(const std::vector<std::vector<double>>& us, const std::string& stage,
                                           std::size_t budget) {
    if (options_.stop != nullptr && options_.stop->load()) throw SolverStop("INTERRUPTED");
    std::vector<std::vector<double>> fresh;
    std::set<std::vector<std::uint64_t>> queued;
    bool over = false;
    for (const std::vector<double>& u : us) {
      auto key = bits_of(u);
      if (seen_.contains(key) || queued.contains(key)) continue;
      if (in_stage_ + fresh.size() >= budget) {
        over = true;
        break;
      }
      queued.insert(std::move(key));
      fresh.push_back(u);
    }
    repeats_ = fresh.empty() ? repeats_ + us.size() : 0;
    if (repeats_ > kMaxRepeats) throw SolverStop("REPEATS_ONLY");
    if (!fresh.empty()) check_time();
    std::vector<bool> from_log;
    for (const std::vector<double>& u : fresh) from_log.push_back(objective_.known(u));
    const std::size_t computed_before = objective_.computed();
    std::vector<const Evaluation*> evaluations;
    try {
      evaluations = objective_.evaluate_batch(fresh);
    } catch (const Interrupted&) {  // as in evaluate()
      throw SolverStop("INTERRUPTED");
    }
    computed_ += objective_.computed() - computed_before;
    for (std::size_t i = 0; i < fresh.size(); ++i) record(stage, *evaluations[i], from_log[i]);
    if (over) throw SolverStop("MAXEVAL_REACHED");
    std::vector<const Evaluation*> out;
    for (const std::vector<double>& u : us) out.push_back(&objective_.evaluate(u));  // all in the memo now
    return out;
  }

  // Runs one stage; returns its entry of tune.json's stages.
  json stage(const std::string& name, const TuneStage& stage, std::span<const double> start) {
    if (is_pagmo_name(stage.algorithm)) return population_stage(name, stage, start);
    in_stage_ = 0;
    repeats_ = 0;
    SolverProblem problem{.start = {start.begin(), start.end()},
                          .constraints = objective_.constraint_names().size(),
                          .evaluate = [&](std::span<const double> u, std::span<double> g) {
                            const Evaluation& e = ask(u, name, static_cast<std::size_t>(stage.evaluations));
                            std::copy(e.constraints.begin(), e.constraints.end(), g.begin());
                            return e.objective;
                          }};
    // No NLopt maxeval: its count includes repeated points, which the memo answers for
    // free, so the budget of distinct points (ask) ends the stage.
    SolverSettings settings{.algorithm = stage.algorithm, .local = stage.local, .seed = job_.algorithm_seed,
                            .ftol_rel = job_.ftol_rel, .xtol_rel = job_.xtol_rel,
                            .max_evaluations = 0, .population = stage.population};
    SolverResult r = solve(problem, settings);
    // One that has converged onto its own points before the budget is spent restarts from
    // the best with the next seed, as long as a restart finds new points.
    int restarts = 0;
    for (std::size_t before = 0; r.result == "REPEATS_ONLY" && in_stage_ > before; ++restarts) {
      before = in_stage_;
      repeats_ = 0;
      problem.start = best_->u;
      settings.seed = job_.algorithm_seed + static_cast<std::uint64_t>(restarts) + 1;
      r = solve(problem, settings);
    }
    if (r.result == "INTERRUPTED") interrupted_ = true;
    return {{"stage", name},
            {"algorithm", stage.algorithm},
            {"local", find_algorithm(stage.algorithm)->needs_local ? json(stage.local) : json()},
            {"auglag", r.auglag},
            {"result", r.result},
            {"restarts", restarts},
            {"evaluations", in_stage_}};
  }

  // A pagmo population method's stage (optim/tune/pagmo_adapter.h): whole generations.
  json population_stage(const std::string& name, const TuneStage& stage, std::span<const double> start) {
    in_stage_ = 0;
    repeats_ = 0;
    const BatchProblem problem{.start = {start.begin(), start.end()},
                               .evaluate = [&](const std::vector<std::vector<double>>& us) {
                                 std::vector<double> f;
                                 for (const Evaluation* e : ask_batch(us, name, static_cast<std::size_t>(stage.evaluations))) {
                                   f.push_back(penalised(*e));
                                 }
                                 return f;
                               }};
    const PopulationResult r = solve_population(problem, {.algorithm = stage.algorithm, .seed = job_.algorithm_seed,
                                                          .population = stage.population, .ftol_rel = job_.ftol_rel,
                                                          .xtol_rel = job_.xtol_rel});
    if (r.result == "INTERRUPTED") interrupted_ = true;
    return {{"stage", name},
            {"algorithm", stage.algorithm},
            {"local", nullptr},
            {"auglag", false},
            {"constraints", "penalty"},
            {"result", r.result},
            {"generations", r.generations},
            {"outside_batches", r.outside_batches},
            {"evaluations", in_stage_}};
  }

  // The objective at u; a signal that abandons its runs (optim/run/interrupt.h) ends the
  // solve as a stop does, the point unlogged, so that a resume computes it again.
  const Evaluation& evaluate(std::span<const double> u) {
    try {
      return objective_.evaluate(u);
    } catch (const Interrupted&) {
      throw SolverStop("INTERRUPTED");
    }
  }

  void start_point(std::span<const double> u0) {
    in_stage_ = 0;
    repeats_ = 0;
    try {
      ask(u0, "start", 1);
    } catch (const SolverStop&) {
      interrupted_ = true;
    }
  }

  bool interrupted() const { return interrupted_; }
  const Evaluation* best() const { return best_; }

 private:
  void check_time() const {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (job_.time_s > 0 && elapsed > job_.time_s) throw SolverStop("MAXTIME_REACHED");
  }

  // A distinct point of the stage, in the order asked: logged unless the log holds it.
  void record(const std::string& stage, const Evaluation& e, bool from_log) {
    if (!from_log) log_.append({log_.next_index(), stage, e});
    seen_.insert(bits_of(e.u));
    order_.push_back({stage, &e});
    ++in_stage_;
    if (best_ == nullptr || better(e, *best_)) best_ = &e;
    if (options_.progress) {
      const double t = std::chrono::duration<double>(Clock::now() - start_).count();
      options_.progress({.done = order_.size(), .budget = budget_, .stage = stage, .last = &e, .best = best_,
                         .last_infeasibility = objective_.infeasibility(e), .from_log = from_log, .elapsed_s = t,
                         .computed_per_s = t > 0 ? static_cast<double>(computed_) / t : 0.0});
    }
  }

 public:
  const Evaluation* first() const { return order_.empty() ? nullptr : order_.front().second; }
  std::vector<const Evaluation*> points() const {
    std::vector<const Evaluation*> list;
    for (const auto& o : order_) list.push_back(o.second);
    return list;
  }
  std::size_t count() const { return order_.size(); }
  std::size_t computed() const { return computed_; }
  std::size_t failed() const {
    return static_cast<std::size_t>(std::count_if(order_.begin(), order_.end(), [](const auto& o) { return o.second->status != "ok"; }));
  }
  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  const TuneJob& job_;
  const TuneOptions& options_;
  Objective& objective_;
  EvaluationLog& log_;
  Clock::time_point start_;
  std::set<std::vector<std::uint64_t>> seen_;
  std::vector<std::pair<std::string, const Evaluation*>> order_;  // memo entries never move
  const Evaluation* best_ = nullptr;
  // Consecutive memo answers after which a stage ends: an algorithm stuck on a few points
  // (a corner it clips to, a converged simplex) would otherwise ask them forever.
  static constexpr std::size_t kMaxRepeats = 10000;
  std::size_t in_stage_ = 0, computed_ = 0, budget_ = 0, repeats_ = 0;
  bool interrupted_ = false;
};

// One robustness check: the best point, and the start beside it, under `spec`. Its
// evaluations are logged in robustness_<name>.csv (as evaluations.csv is), so that a job
// interrupted here keeps them when it resumes, and their runs in robustness_<name>_runs.csv
// (optim/tune/robustness_runs.h); a logged evaluation without its runs there is computed
// again for them.
json robustness_check(const TuneOptions& options, const std::string& name, ObjectiveSpec spec, const Evaluation& start,
                      const Evaluation& best) {
  spec.jobs = options.jobs;
  Objective objective(std::move(spec));
  EvaluationLog log(options.out / ("robustness_" + name + ".csv"), objective);
  if (options.note) for (const std::string& note : log.notes()) options.note(note);
  const std::string runs_file = "robustness_" + name + "_runs.csv";
  RobustnessRuns runs(options.out / runs_file);
  std::map<std::vector<std::uint64_t>, std::size_t> logged;  // a point's row in the log
  for (const LoggedEvaluation& row : log.rows()) {
    logged[bits_of(row.evaluation.u)] = row.index;
    if (runs.holds(row.index, row.evaluation)) objective.remember(row.evaluation);
  }
  const auto at = [&](const Evaluation& point, const char* which) {
    if (options.stop != nullptr && options.stop->load()) throw Interrupted();
    const Evaluation& e = objective.evaluate(point.u);
    auto [row, fresh] = logged.try_emplace(bits_of(point.u), log.next_index());
    if (fresh) log.append({row->second, which, e});
    runs.set(which, row->second, objective, e);
    return evaluation_json(objective, e);
  };
  json best_json = at(best, "best");
  return {{"best", std::move(best_json)}, {"start", at(start, "start")}, {"runs", runs_file}};
}

// The robustness checks' objectives, by their names in tune.json: fresh seeds (their start
// offsets continuing after the tuning seeds'), the held-out scenarios, a 4x finer step.
std::vector<std::pair<std::string, ObjectiveSpec>> robustness_specs(const TuneJob& job) {
  std::vector<std::pair<std::string, ObjectiveSpec>> checks;
  if (!job.robustness_seeds.empty()) {
    ObjectiveSpec spec = job.objective;
    spec.seeds = job.robustness_seeds;
    spec.first_offset_index = job.objective.seeds.size();  // fresh start offsets too
    checks.emplace_back("fresh_seeds", std::move(spec));
  }
  if (!job.held_out.empty()) {
    ObjectiveSpec spec = job.objective;
    spec.scenarios = job.held_out;
    checks.emplace_back("held_out", std::move(spec));
  }
  if (job.finer_step) {
    ObjectiveSpec spec = job.objective;
    for (Scenario& s : spec.scenarios) {
      const Config c = parse_config(spec.base_yaml, spec.origin, s.overrides);
      s.overrides.push_back("sim.dt_max_s=" + shortest(c.sim.dt_max_s / 4));
      s.overrides.push_back("sim.event_dt_s=" + shortest(c.sim.event_dt_s / 4));
    }
    checks.emplace_back("finer_step", std::move(spec));
  }
  return checks;
}

// The validation runs' objective: after the tuning and the fresh seeds' start offsets, so
// that a deterministic controller's validation runs are new runs too.
ObjectiveSpec validation_spec(const TuneJob& job) {
  const ValidationSpec& v = *job.validation;
  ObjectiveSpec spec = job.objective;
  spec.seeds = v.seeds;
  if (!v.scenarios.empty()) spec.scenarios = v.scenarios;
  spec.first_offset_index = job.objective.seeds.size() + job.robustness_seeds.size();
  return spec;
}

// The best point, and the start beside it, again: on fresh seeds, on the held-out
// scenarios, at a 4x finer step. Throws Interrupted if a signal stops it.
json robustness(const TuneJob& job, const TuneOptions& options, const Evaluation& start, const Evaluation& best) {
  json r = {{"fresh_seeds", nullptr}, {"held_out", nullptr}, {"finer_step", nullptr}};
  for (auto& [name, spec] : robustness_specs(job)) {
    const std::size_t first_offset_index = spec.first_offset_index;
    r[name] = robustness_check(options, name, std::move(spec), start, best);
    if (name == "fresh_seeds") r[name]["first_offset_index"] = first_offset_index;
  }
  return r;
}

// Every drawn run of the job at its start (optim/tune/draws.h): the tuning runs, the
// validation runs and the robustness checks' (the finer step's are the tuning draws).
void write_job_draws(const TuneJob& job, const fs::path& out, const Objective& tuning, std::span<const double> start) {
  std::vector<Objective> others;
  std::vector<std::string> names;
  if (job.validation) {
    others.emplace_back(validation_spec(job));
    names.push_back("validation");
  }
  for (auto& [name, spec] : robustness_specs(job)) {
    if (name == "finer_step") continue;
    others.emplace_back(std::move(spec));
    names.push_back(name);
  }
  std::vector<DrawnSet> sets = {{"tuning", &tuning}};
  for (std::size_t i = 0; i < others.size(); ++i) sets.push_back({names[i], &others[i]});
  write_draws(out, sets, start, job.base);
}

// The validation stage: the search's best K points on the validation runs, and which one
// won there (tune.json's "validation"); `best` becomes that one.
json validation_stage(const TuneJob& job, const std::vector<const Evaluation*>& points, const Objective& tuning,
                      int jobs, const Evaluation*& best) {
  const ValidationSpec& v = *job.validation;
  ObjectiveSpec spec = validation_spec(job);
  spec.jobs = jobs;
  Objective objective(std::move(spec));
  const Validated validated = validate(points, static_cast<std::size_t>(v.top), objective);
  json top = json::array();
  for (const ValidatedPoint& p : validated.top) {
    top.push_back({{"point", p.point},
                   {"tuning", evaluation_json(tuning, *p.tuning)},
                   {"validation", evaluation_json(objective, *p.validation)}});
  }
  best = validated.top[validated.chosen].tuning;
  return {{"seeds", v.seeds},
          {"first_offset_index", objective.spec().first_offset_index},
          {"chosen", validated.chosen},
          {"top", top}};
}

// A config section of `config` as a YAML node.
YAML::Node section(const Config& config, const char* name) { return YAML::Load(to_yaml(config))[name]; }

// best_plan.yaml: the start and the best as two entries, run in every scenario's pipe (a
// preset by its name where the scenario's pipe is one).
std::string best_plan(const TuneJob& job, const Objective& objective, const Evaluation& start, const Evaluation& best) {
  const ObjectiveSpec& spec = objective.spec();
  YAML::Node base = YAML::Load(to_yaml(naming_copies(job.base, "")));
  base.remove("pipe");
  base["output"].remove("dir");
  YAML::Node pipes(YAML::NodeType::Sequence);
  std::set<std::string> skipped;
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    const Config c = parse_config(spec.base_yaml, spec.origin, objective.scenario_overrides(start.values, s));
    for (const std::string& o : spec.scenarios[s].overrides) {
      if (!o.starts_with("pipe.")) skipped.insert(spec.scenarios[s].name);
    }
    YAML::Node pipe = section(c, "pipe");
    std::string name = spec.scenarios[s].name;
    for (const char* preset : {"paper_narrowing", "straight"}) {
      Config p = c;
      p.pipe = preset_pipe(preset).config;
      if (to_yaml(p) == to_yaml(c)) name = preset;
    }
    if (name == "paper_narrowing" || name == "straight") {
      pipes.push_back(name);
    } else {
      YAML::Node named(YAML::NodeType::Map);
      named["name"] = name;
      for (const auto& kv : pipe) named[kv.first] = kv.second;
      pipes.push_back(named);
    }
  }
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "base" << YAML::Value << base;
  out << YAML::Key << "seeds" << YAML::Value << YAML::Flow << spec.seeds;
  out << YAML::Key << "start_offset_m" << YAML::Value << spec.start_offset_m;
  out << YAML::Key << "runs" << YAML::Value << YAML::BeginSeq;
  for (const auto& [name, e] : {std::pair{"start", &start}, std::pair{"best", &best}}) {
    const Config c = naming_copies_of(
        parse_config(spec.base_yaml, spec.origin, objective.scenario_overrides(e->values, 0)), job.base, "");
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << name << YAML::Key << "label" << YAML::Value
        << std::string("the tuning job's ") + name << YAML::Key << "controller" << YAML::Value
        << section(c, "controller") << YAML::Key << "pipes" << YAML::Value << pipes << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  std::string header =
      "# Written by `wormtune tune`: the job's start against its best, in every scenario's pipe.\n"
      "# Run it with: wormtune reproduce best_plan.yaml --out DIR\n";
  for (const Parameter& p : spec.parameters) {
    if (!p.key.starts_with("controller.")) {
      header += "# Note: parameter " + p.key + " is not a controller key; a plan's entries set only the controller.\n";
    }
  }
  for (const std::string& name : skipped) {
    header += "# Note: scenario " + name + " sets keys beyond its pipe; here it runs with the base's.\n";
  }
  return header + out.c_str() + "\n";
}

// A JSON value in a message, cut short.
std::string shown(const json& value) {
  const std::string text = value.is_null() ? "absent" : value.dump();
  return text.size() > 60 ? text.substr(0, 57) + "..." : text;
}

// The dotted paths where two resolved jobs differ, each with its old and new value; the
// base config (a YAML text) by its first differing line.
void differences(const json& was, const json& now, const std::string& path, std::vector<std::string>& out) {
  if (was == now) return;
  if (was.is_object() && now.is_object()) {
    for (const auto& [key, value] : now.items()) differences(was.value(key, json()), value, path + "." + key, out);
    for (const auto& [key, value] : was.items()) {
      if (!now.contains(key)) differences(value, json(), path + "." + key, out);
    }
    return;
  }
  if (was.is_array() && now.is_array() && was.size() == now.size()) {
    for (std::size_t i = 0; i < now.size(); ++i) differences(was[i], now[i], path + "[" + std::to_string(i) + "]", out);
    return;
  }
  const auto multi_line = [](const json& j) { return j.is_string() && j.get<std::string>().find('\n') != std::string::npos; };
  if (multi_line(was) && multi_line(now)) {
    std::istringstream a(was.get<std::string>()), b(now.get<std::string>());
    for (std::string la, lb;;) {
      const bool more_a = static_cast<bool>(std::getline(a, la)), more_b = static_cast<bool>(std::getline(b, lb));
      if (!more_a && !more_b) break;
      if (!more_a) la = "(end)";
      if (!more_b) lb = "(end)";
      if (la != lb) {
        const auto trimmed = [](const std::string& line) { return line.substr(std::min(line.find_first_not_of(' '), line.size())); };
        out.push_back(path + " (line '" + trimmed(la) + "' -> '" + trimmed(lb) + "')");
        return;
      }
    }
  }
  out.push_back(path + " (" + shown(was) + " -> " + shown(now) + ")");
}

// Budgets may change between sessions: a point's evaluation does not depend on them (the
// objective is the job without its budgets), and a session counts a point the log answers
// as one it computes, so a session with new budgets asks NLopt's points in the order an
// uninterrupted run with them asks them, and ends with its tune.json. Rows of the old
// budgets' points that the new run never asks stay in the log. So may the per-run time
// limit, which changes no run.
bool may_resume(const std::vector<std::string>& changes) {
  return std::all_of(changes.begin(), changes.end(), [](const std::string& c) {
    return c.starts_with("stop.evaluations ") || c.starts_with("polish.evaluations ") ||
           c.starts_with("run_time_limit_s ");
  });
}

// A change's job.json path ("job.algorithm.evaluations (5 -> 9)") as the job file's key
// ("stop.evaluations (5 -> 9)"): job.json keeps a stage's algorithm and budget together.
std::string as_job_key(std::string change) {
  if (change.starts_with("job.")) change.erase(0, 4);
  for (const auto& [stored, key] : {std::pair{"algorithm.algorithm", "algorithm.name"},
                                    {"algorithm.evaluations", "stop.evaluations"},
                                    {"algorithm_seed", "algorithm.seed"},
                                    {"base_playback", "base.controller.playback"},
                                    {"base_gait", "base.controller.gait_follower"}}) {
    if (change.starts_with(std::string(stored) + " ") || change.starts_with(std::string(stored) + ".")) {
      return key + change.substr(std::string(stored).size());
    }
  }
  return change;
}

void check_job(const fs::path& out, const json& job) {
  const fs::path file = out / "job.json";
  if (const auto text = read_text(file)) {
    const json earlier = json::parse(*text, nullptr, false);
    if (earlier == job) return;
    std::vector<std::string> changes;
    if (earlier.is_object()) differences(earlier, job, "", changes);
    for (std::string& c : changes) c = as_job_key(c.substr(1));  // less the leading dot
    if (!changes.empty() && may_resume(changes)) {
      write_atomic(file, dump(job));
      return;
    }
    std::string changed = changes.empty() ? "its job.json is not a job's" : changes.front();
    for (std::size_t i = 1; i < std::min<std::size_t>(changes.size(), 3); ++i) changed += ", " + changes[i];
    if (changes.size() > 3) changed += " and " + std::to_string(changes.size() - 3) + " more";
    throw ConfigError(out.string() + ": holds a tuning of another job (changed: " + changed +
                      "); it resumes only the same job (its budgets, stop.evaluations and polish.evaluations, and "
                      "run_time_limit_s may change): use another --out, or delete it to start again");
  }
  if (fs::exists(out / "evaluations.csv")) {
    throw ConfigError(out.string() + ": has an evaluations.csv without job.json; use another --out");
  }
  write_atomic(file, dump(job));
}

}  // namespace

TuneResult tune(const TuneJob& job, const TuneOptions& options) {
  const json job_json = {{"wormtune_version", version()}, {"job", to_json(job)}};
  const OutputLock lock(options.out, "tune");
  prepare_output_dir(options.out);
  check_job(options.out, job_json);
  // Written only by a session that ends: an earlier one's is not this one's best.
  remove_earlier_results(options.out, {"best_config.yaml", "best_plan.yaml"});
  ObjectiveSpec spec = job.objective;
  spec.jobs = options.jobs;
  Objective objective(std::move(spec));
  EvaluationLog log(options.out / "evaluations.csv", objective);
  if (options.note) for (const std::string& note : log.notes()) options.note(note);
  Session session(job, options, objective, log);

  std::vector<double> u0, start_values;
  for (const Parameter& p : job.objective.parameters) {
    u0.push_back(to_unit(p, p.start));
    start_values.push_back(p.start);
  }
  // The base's gait or playback tables beside the configs this job writes, which name them there.
  write_present(options.out, companion_files(job.base));
  write_job_draws(job, options.out, objective, start_values);
  session.start_point(u0);
  json stages = json::array();
  if (!session.interrupted() && job.global.evaluations > 0) stages.push_back(session.stage("global", job.global, u0));
  if (job.polish && !session.interrupted()) stages.push_back(session.stage("polish", *job.polish, session.best()->u));

  TuneResult result;
  result.interrupted = session.interrupted();
  const Evaluation* best = session.best();
  json validation;
  if (job.validation && best != nullptr && !result.interrupted) {
    try {
      validation = validation_stage(job, session.points(), objective, options.jobs, best);
    } catch (const Interrupted&) {
      result.interrupted = true;  // its runs are not logged: a resume validates again
    }
  }
  json summary = {{"wormtune_version", version()},
                  {"status", result.interrupted ? "interrupted" : "finished"},
                  {"evaluations", session.count()},
                  {"failed", session.failed()},
                  {"stages", stages},
                  {"scenarios", scenario_pipes(objective)},
                  {"start", session.first() ? evaluation_json(objective, *session.first()) : json()},
                  {"best", best ? evaluation_json(objective, *best) : json()},
                  {"robustness", nullptr},
                  {"job", job_json["job"]}};
  if (job.validation) summary["validation"] = validation;  // only then: other jobs' tune.json stays as it was
  if (best != nullptr && !result.interrupted) {
    try {
      summary["robustness"] = robustness(job, options, *session.first(), *best);
    } catch (const Interrupted&) {
      result.interrupted = true;
      summary["status"] = "interrupted";
    }
  }
  if (best != nullptr && !result.interrupted) {
    Config best_config = naming_copies_of(
        parse_config(job.objective.base_yaml, job.objective.origin, objective.scenario_overrides(best->values, 0)),
        job.base, "");
    best_config.output.dir = (options.out / "best_run").string();
    write_atomic(options.out / "best_config.yaml", to_yaml(best_config));
    write_atomic(options.out / "best_plan.yaml", best_plan(job, objective, *session.first(), *best));
  }
  write_atomic(options.out / "tune.json", dump(summary));
  const double wall = session.elapsed_s();
  write_atomic(options.out / "timing.json",
               dump({{"wall_time_s", wall},
                     {"computed", session.computed()},
                     {"from_log", session.count() - session.computed()},
                     {"computed_per_s", wall > 0 ? static_cast<double>(session.computed()) / wall : 0.0},
                     {"jobs", options.jobs}}));
  result.best_ok = best != nullptr && feasible(*best);
  result.summary = std::move(summary);
  return result;
}

}  // namespace wormtune
