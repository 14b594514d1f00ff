// wormtune tune JOB: NLopt over a tuning job's objective (optim/tune/tune.h), with progress
// lines, resume, plots and exit codes.
#include <atomic>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "io/results.h"
#include "optim/run/interrupt.h"
#include "optim/tune/nlopt_adapter.h"
#include "optim/tune/pagmo_adapter.h"
#include "optim/tune/tune.h"
#include "plot_script.h"

namespace wormtune::cli {
namespace {

using nlohmann::json;

struct TuneArgs {
  std::string job;
  std::vector<std::string> sets;
  std::string out;  // default: results/tune/<job file's stem>
  int jobs = default_jobs();
  bool no_plots = false;
  bool quiet = false;
};

constexpr const char* kPlotScript = "plot_tune.py";

std::string help_footer() {
  std::ostringstream s;
  s << R"(A JOB is a YAML map (see configs/tune/*.yaml; strict: unknown keys, wrong values and bad
bounds are errors naming the file, line and key, before anything runs). The keys marked
[required] must be there; every other one has a default:
  base:         a config (inline map) or a config file's path (relative to the job);
                default: every key's default (wormtune config --defaults)
  parameters:   [required] - {key: controller.shc.gamma, lower: 1.5, upper: 6, scale: log, start: 3}
                any real-valued config key; scale lin (default) or log (bounds > 0); start
                defaults to the base's value. NLopt searches the unit cube; a log scale
                maps it geometrically, so decades are searched evenly.
  scenarios:    - {name: narrowing, set: {pipe: {preset: paper_narrowing}}}
                named config overrides (any keys: pipe, friction, body, ...)
  seeds:        [1, 2, 3, 4, 5]  every scenario runs over them, the same at every point
  start_offset_m: the k-th seed's runs start k * this further along (also gives the sine a spread)
  objective:    [required] a metric, or {terms: [{metric, weight}], over_scenarios: mean | worst}, or
                {metric, aggregate: mean | worst | cvar (alpha: 0.1) | quantile (q: 0.9)} over
                every run of every scenario
  draw_seed:    1: the draws of scenarios with a random: block (pipes, friction, body per
                seed; docs/robust-tuning.md)
  constraints:  {min_speed_mps: 0.1, shc_screen: {interval_min_s: 0.05, interval_max_s: 1},
                 min_pass_rate: 0.99}
  algorithm:    [required] {name: GN_DIRECT_L, local: LN_BOBYQA (GN_MLSL_LDS only), seed: 1,
                 population: N (CRS2, ISRES, ESCH, MLSL; default NLopt's)}
  stop:         {evaluations: 100, time_s: 0, ftol_rel: 0, xtol_rel: 0}   (0: off); evaluations
                counts distinct points (0: the start alone)
  polish:       {algorithm: LN_BOBYQA, evaluations: 50}   a local search from the best
  validation:   {seeds: [not tuning seeds], scenarios: [...], top: 5}  the best 5 points again on
                these runs; the answer (best) is the best there (docs/robust-tuning.md)
  robustness:   {seeds: [fresh ones], scenarios: [held-out {name, set}], finer_step: true}
                the fresh seeds' start offsets continue after the tuning seeds' (the sixth
                offset after five seeds), so even a deterministic sine runs new runs on them
  run_time_limit_s: 600  under mpirun, the seconds a run may take: a run past it is
                abandoned and the job ends (--run-time-limit overrides
                it; it changes no result, and a job resumes under another limit)

Metrics (per run; a scenario's value is the mean over its seeds, with their sd):
)";
  for (std::size_t m = 0; m < kMetricCount; ++m) {
    s << "  " << to_string(static_cast<Metric>(m)) << "\n      " << describe(static_cast<Metric>(m)) << "\n";
  }
  s << R"(The objective is minimised: the weighted sum of the terms per run, averaged over the seeds,
then the mean (or the worst) over the scenarios; with aggregate:, the mean, worst, CVaR or
quantile over every run. A run fails if its status is not ok, it moved less than 1 cm
forward (stalled or went backward), did not pass its pipe's last narrowing, or lacks a
metric the objective needs. Without min_pass_rate a point with a failed run scores
1e6 * (2 - g), g the mean share of the pipe its runs covered: it ranks below every
success (which scores under 1e6), and the farther the worms got the better; with it, a
point whose pass rate reaches min_pass_rate scores its passing runs and one below keeps
that penalty. The SHC screen (shc-analyze's prediction, no body
simulated) and invalid values score 2e6. Constraints are g(x) <= 0: min_speed_mps
(mean speed over all runs), shc_screen (the predicted onset interval in the band) and
min_pass_rate (the share of runs that pass).

Algorithms (NLopt's names; the stochastic ones are seeded with algorithm.seed):
)";
  for (const AlgorithmInfo& a : algorithms()) {
    s << "  " << std::left << std::setw(15) << a.name << a.description
      << (a.constraints ? "" : "; with constraints, inside AUGLAG") << "\n";
  }
  s << "Population methods (pagmo2; whole generations on every thread, constraints as a penalty):\n";
  if (pagmo_algorithms().empty()) s << "  cmaes, xnes, pso, sade: not built in (this build has no pagmo)\n";
  for (const AlgorithmInfo& a : pagmo_algorithms()) s << "  " << std::left << std::setw(15) << a.name << a.description << "\n";
  s << R"(
Every distinct point is evaluated once (memoised by its exact bits). The start is
evaluated first, then the global stage, then the polish, then (with validation:) the best
points on the validation runs, then the robustness stage. Progress lines go to stderr.

Files in --out (default results/tune/<job name>; each complete or absent):
  job.json          the resolved job (with --set applied)
  evaluations.csv   one row per evaluation, appended and flushed: index, stage, status,
                    feasible, objective, the parameters, the constraints, each scenario's value, seed
                    sd, runs ok, progress and metrics (mean and sd), reason, the unit
                    coordinates u.<key> and the row's checksum (pandas reads it). A resume
                    checks every row: one that fails its checksum, holds a value that is not
                    a finite number or repeats an index goes to evaluations.rejected.csv and
                    its point is computed again; a gap keeps the rows after it (each said)
  tune.json         best and start with per-scenario metrics and seed spread, the stages
                    (algorithm, whether AUGLAG wrapped it, NLopt's result), where each
                    scenario's pipe narrows (narrowings_m, as summary.json has it), the robustness
                    re-evaluation of best and start (fresh seeds, held-out scenarios, 4x finer
                    step), the job and the version; no wall times (see timing.json)
  robustness_<check>.csv  the robustness stage's evaluations (fresh_seeds, held_out,
                    finer_step), logged as evaluations.csv is, so that a resume keeps them
  robustness_<check>_runs.csv  every run of those evaluations of best and start: scenario,
                    seed, success, status, distance, each metric and why a run failed (the
                    pass rates and CVaRs over the held-out draws; scripts/robust_claim.py)
  timing.json       this session's wall time and evaluations per second (git-ignored)
  best_config.yaml  the best in the first scenario: wormtune simulate best_config.yaml
  best_plan.yaml    start against best in every scenario's pipe: wormtune reproduce best_plan.yaml
  draws/            with random: scenarios, each drawn run as a config (simulate runs it):
                    <scenario>_seed<k>.yaml the tuning draws, validation/ and fresh_seeds/
                    (the held-out draws) and held_out/ theirs, draws.csv a row per draw (its
                    pipe, friction, body), profiles.csv the radius profiles draws.png shows
  convergence.png, parameters.png, pairs.png (and draws.png)   by scripts/plot_tune.py DIR

Interrupting (Ctrl-C, SIGTERM), at any stage, stops at once (the running evaluation is not
logged and is computed again on resume), writes tune.json with the best so far and exits
130; the robustness stage logs its evaluations in robustness_<check>.csv, so a resume
keeps them too. Running the same job into the same --out resumes: NLopt,
seeded, asks the same points again and evaluations.csv answers them, so tune.json ends
bit-identical to an uninterrupted run's (a time_s limit aside). A kill loses at most the
running evaluation (with cmaes, the running generation). A directory holding another job
(its job.json differs, or another wormtune version wrote it: results may differ between
versions) is refused,
naming the keys that changed; only the budgets (stop.evaluations, polish.evaluations) may
change: the log answers the points it holds, so a larger budget extends the run and ends
with the tune.json of an uninterrupted run with it (evaluations.csv keeps every row).

Exit codes:
  0    finished; the best point succeeded and meets the constraints
  1    another error, e.g. a file could not be written
  2    bad arguments, an invalid job or config, or --out holding another job
  3    finished, but no evaluated point succeeded and met the constraints
  130  interrupted (SIGINT or SIGTERM); rerun to resume)";
  return s.str();
}

std::string general(double v) {
  std::ostringstream s;
  s << std::setprecision(5) << v;
  return s.str();
}

std::string duration(double s) {
  if (s < 120) return fixed(s, 0) + " s";
  if (s < 7200) return fixed(s / 60, 1) + " min";
  return fixed(s / 3600, 1) + " h";
}

// What a point's status says in a progress line: "ok", "infeasible: mean speed 0.058 m/s <
// min_speed_mps 0.1", "failed: <reason>" (a long reason cut).
std::string point_status(const Evaluation& e, const std::string& infeasibility) {
  std::string why = e.status == "ok" ? infeasibility : e.reason;
  if (why.size() > 100) why = why.substr(0, 97) + "...";
  if (e.status == "ok") return why.empty() ? "ok" : "infeasible: " + why;
  return e.status + (why.empty() ? "" : ": " + why);
}

// "[12/501] global: 3.214 (ok) best 3.101 | 0.8 eval/s, 15 s elapsed, ~10 min left"
std::string progress_line(const TuneProgress& p) {
  std::ostringstream line;
  line << "[" << p.done << "/" << p.budget << "] " << p.stage << ": " << general(p.last->objective) << " ("
       << point_status(*p.last, p.last_infeasibility) << (p.from_log ? ", from the log" : "") << ")  best "
       << general(p.best->objective) << (feasible(*p.best) ? "" : " (none feasible yet)")
       << "  | " << fixed(p.computed_per_s, 2) << " eval/s, " << duration(p.elapsed_s) << " elapsed";
  if (p.computed_per_s > 0 && p.budget > p.done) {
    line << ", at most ~" << duration(static_cast<double>(p.budget - p.done) / p.computed_per_s) << " left";
  }
  return line.str();
}

void print_summary(const TuneResult& r, const std::string& out) {
  const json& s = r.summary;
  std::cout << (r.interrupted ? "interrupted" : "finished") << " after " << s["evaluations"] << " evaluations ("
            << s["failed"] << " failed)\n";
  for (const json& stage : s["stages"]) {
    std::cout << "  " << stage["stage"].get<std::string>() << ": " << stage["algorithm"].get<std::string>()
              << (stage["auglag"].get<bool>() ? " inside AUGLAG" : "") << ", " << stage["evaluations"]
              << " evaluations, " << stage["result"].get<std::string>() << "\n";
  }
  for (const char* which : {"start", "best"}) {
    const json& e = s[which];
    if (e.is_null()) continue;
    std::cout << "  " << which << ": " << general(e["objective"].get<double>()) << " (" << e["status"].get<std::string>()
              << (e["feasible"].get<bool>() ? "" : ", infeasible") << ")";
    for (const auto& [key, value] : e["parameters"].items()) std::cout << "  " << key << "=" << general(value.get<double>());
    std::cout << "\n";
  }
  if (const json& v = s.value("validation", json()); v.is_object()) {
    std::cout << "  validation (tuning -> validation value of the best " << v["top"].size() << "):";
    for (std::size_t r = 0; r < v["top"].size(); ++r) {
      const json& p = v["top"][r];
      std::cout << (r == v["chosen"].get<std::size_t>() ? "  [" : "  ") << general(p["tuning"]["objective"].get<double>())
                << " -> " << general(p["validation"]["objective"].get<double>())
                << (r == v["chosen"].get<std::size_t>() ? "]" : "");
    }
    std::cout << "  ([chosen] is the best)\n";
  }
  if (const json& rob = s["robustness"]; rob.is_object()) {
    for (const char* which : {"fresh_seeds", "held_out", "finer_step"}) {
      if (rob[which].is_null()) continue;
      const json& best = rob[which]["best"];
      const json& start = rob[which]["start"];
      std::cout << "  " << which << ": best " << general(best["objective"].get<double>()) << " ("
                << best["status"].get<std::string>() << "), start " << general(start["objective"].get<double>()) << " ("
                << start["status"].get<std::string>() << ")\n";
    }
  }
  std::string files;  // those there are: an interrupted tuning writes no best_config.yaml
  for (const char* file : {"tune.json", "evaluations.csv", "best_config.yaml", "best_plan.yaml"}) {
    if (std::filesystem::exists(std::filesystem::path(out) / file)) files += (files.empty() ? "" : ", ") + std::string(file);
  }
  std::cout << "results in " << out << " (" << files << ")\n";
}

int run_tune(const TuneArgs& args) {
  catch_interrupts();
  const TuneJob job = load_tune_job(args.job, args.sets);
  use_run_time_limit(job.run_time_limit_s);
  const std::string out =
      args.out.empty() ? (std::filesystem::path("results/tune") / std::filesystem::path(args.job).stem()).string() : args.out;
  TuneOptions options{.out = out, .jobs = args.jobs, .stop = &interrupt_flag(), .progress = {},
                      .note = [](const std::string& note) { std::cerr << "note: " << note << "\n"; }};
  if (!args.quiet) options.progress = [](const TuneProgress& p) { std::cerr << progress_line(p) << "\n"; };
  const TuneResult r = tune(job, options);
  print_summary(r, out);
  if (!args.no_plots) run_plot_script(kPlotScript, out);
  if (r.interrupted) {
    std::cerr << "interrupted: the best so far is in " << out << "/tune.json; run the same command again to resume\n";
    return kExitInterrupted;
  }
  if (!r.best_ok) {
    std::cerr << "no evaluated point succeeded and met the constraints; evaluations.csv says why\n";
    return kExitRunFailed;
  }
  return kExitOk;
}

}  // namespace

Command add_tune_command(CLI::App& app) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* sub = app.add_subcommand("tune", "tune a controller with NLopt or pagmo2 over scenarios and seeds (resumable)");
  sub->add_option("JOB", args->job, "a tuning job YAML file (configs/tune/*.yaml)")->required()->check(CLI::ExistingFile);
  sub->add_option("--set", args->sets, "override a job key, e.g. stop.evaluations=50 or base.sim.duration_s=4")
      ->type_name("KEY=VALUE");
  add_out_option(sub, args->out, "results/tune/<job name>");
  add_jobs_option(sub, args->jobs, "threads for an evaluation's runs");
  sub->add_flag("--no-plots", args->no_plots, "do not run the plot script");
  sub->add_flag("--quiet", args->quiet, "no progress lines on stderr");
  sub->footer(help_footer());
  return {sub, [args] { return run_tune(*args); }};
}

}  // namespace wormtune::cli
