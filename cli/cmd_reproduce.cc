// wormtune reproduce [PLAN]: the paper's controller comparison (its Table 3) with plots.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "io/results.h"
#include "plot_script.h"
#include "optim/reproduce/reproduce.h"
#include "optim/run/interrupt.h"
#include "optim/run/runner.h"
#include "optim/run/shard.h"

namespace wormtune::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ReproduceArgs {
  std::string plan;
  std::string out = "results/reproduce";
  int jobs = default_jobs();
  int seeds = 0;  // 0: the plan's own
  std::string shard;  // "i/n", or "" for the whole plan
  bool no_plots = false;
  bool quiet = false;
};

constexpr const char* kPlotScript = "plot_reproduce.py";

constexpr const char* kFooter =
    R"(Without PLAN, runs the built-in default plan (the same as configs/paper_reproduce.yaml):
  A          clipped sine, eq. 6: A = 70 N, b = 7.5 N, clip 50 N, 0.95 Hz, 2 waves
  A_C_range  the same waveform over C's force range -80..50 N (A = 80.9 N, b = 0.9 N)
  B          SHC network without feedback (controller.type shc)
  C          SHC network with contact-force feedback (controller.type shc_feedback)
  A_fit      the paper's own pipeline: a clipped sine FITTED to C's segment-6 force in
             the narrowing pipe, pooled over the seeds (A, b, clip, f; waves from the
             phases of every segment), then run like the others
each in the paper's 1.6 m pipe with its 38 -> 27 mm narrowing and in the straight 38 mm
pipe, 12 segments, each once per seed (1-20). B and C are noise-driven; every controller's
k-th run (k = 0..19) starts k x 0.1 um further along the pipe, which gives the sines a
spread too: the stick/slip decisions amplify round-off, so each start is another
realisation of the same gait. A PLAN file has the keys base (a config), seeds,
start_offset_m, runs and run_time_limit_s (under mpirun, the seconds a run may take: a run
past it is abandoned and the job ends; default 600, --run-time-limit overrides it); an entry with
fit: {entry: C, segment: 6, pipe: paper_narrowing} is a sine fitted to that entry's runs
before it runs. See configs/paper_reproduce.yaml; configs/paper_reproduce_extended.yaml is
the same plan with controller D (gait_follower, docs/follower.md) beside them.

Two stages on one runner: first every entry without a fit, then the fits (from the source
runs' series.csv, sampled at output.every_s) and the fitted entries' runs.

The runs go in parallel (--jobs); each is a pure function of its config, so the results
are the same at any thread count. A run whose directory already holds a summary.json
written by this version of wormtune for the same resolved config (output.dir aside, so a
moved or renamed --out still counts), beside the files it lists with their sizes and
checksums, is not rerun ("skip"): an interrupted reproduction resumes where it stopped. A
run whose series.csv or controller_trace.csv changed since is run again ("run again:"
says what changed). The version is all that is compared of the program: after a
change to the simulator that keeps it, use a new --out or delete the old one.

Files in the output directory (each one complete or absent):
  <run>/           one directory per run, as 'wormtune simulate' writes it: summary.json,
                   series.csv, config.resolved.yaml, controller_trace.csv (SHC)
  fit_<entry>.json a fitted entry's fit, as 'wormtune fit-sine' writes fit.json (A, b, c,
                   f, phi with standard errors, b/A, c/A, the seeds' and segments' fits,
                   the wave, the fitted sine), and the source runs it was read from
  comparison.json  ours beside the paper's Table 3 for every controller (mean, sd, n and
                   the values over seeds), the C/A ratios, C's differences to the
                   others with their standard errors, an index of the runs, and "fits":
                   each fit's A, b, c, f, b/A and c/A beside the paper's 0.10 and 0.70
  comparison.md    the same as tables, how each value is measured, and the explanation of
                   the differences
  plots/           Figs. 7/8, 10, 11 and 12 of the paper from our runs, and Table 3
                   over the seeds (table3_spread.png), drawn by
                   /usr/bin/python3 scripts/plot_reproduce.py DIR (from the install's
                   share/wormtune/scripts/ or the source tree, wherever wormtune runs;
                   without Python or matplotlib a warning, and no plots)

Exit codes:
  0  every run finished
  1  another error, e.g. a result file could not be written
  2  bad arguments, or an invalid plan or config (the message names the file and the key)
  3  some run failed (solver failure, length limit, non-finite state, an energy ledger
     that did not close, a record beyond its memory budget, or an error); every run's
     summary.json is still written, and so are the comparison files; a fit that cannot
     be made (no finished source run, bad data) gives its entry's runs the status
     fit_failed and its reason in fit_<entry>.json)";

// "2 threads", or under mpirun "3 ranks x 2 threads".
std::string threads_text(int jobs) {
  const std::size_t ranks = run_slots(jobs) / static_cast<std::size_t>(std::max(jobs, 1));
  const std::string threads = std::to_string(jobs) + (jobs == 1 ? " thread" : " threads");
  return ranks > 1 ? std::to_string(ranks) + " ranks x " + threads : threads;
}

std::string number(const json& summary, const char* key, double scale, int digits) {
  const json& v = summary.value(key, json());
  if (!v.is_number()) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v.get<double>() * scale;
  return s.str();
}

// "[3/22] C seed 2 narrowing: 118 mm/s, slip 5.1 J, 0.3 s"
std::string progress_line(const PlannedRun& run, const RunOutcome& outcome, std::size_t done,
                          std::size_t total) {
  const json& s = outcome.summary;
  const std::string result =
      outcome.ok()
          ? number(s, "speed_mps", 1e3, 0) + " mm/s, slip " + number(s, "slip_loss_J", 1, 1) + " J"
          : "FAILED, " + s.value("status", "") + ": " + s.value("reason", "");
  std::ostringstream line;
  line << "[" << done << "/" << total << "] " << run.title << ": ";
  if (outcome.skipped) {
    line << "skip, done before (" << result << ")";
  } else {
    line << result << ", " << fixed(outcome.wall_time_s, 1) << " s";
    if (!outcome.redone.empty()) line << " (run again: " << outcome.redone << ")";
  }
  return line.str();
}

int run_reproduce(const ReproduceArgs& args) {
  catch_interrupts();
  Plan plan = args.plan.empty() ? default_plan() : load_plan(args.plan);
  use_run_time_limit(plan.run_time_limit_s);
  if (args.seeds > 0) {
    plan.seeds.clear();
    for (int s = 1; s <= args.seeds; ++s) plan.seeds.push_back(static_cast<std::uint64_t>(s));
  }
  ReproduceOptions options{.out = args.out, .jobs = args.jobs, .progress = {}, .simulate = {},
                           .shard = args.shard.empty() ? std::nullopt : parse_shard(args.shard)};
  if (!args.quiet) {
    options.progress = [](const PlannedRun& run, const RunOutcome& outcome, std::size_t done,
                          std::size_t total) {
      std::cerr << progress_line(run, outcome, done, total) << "\n";
    };
  }
  const auto start = std::chrono::steady_clock::now();
  const Reproduction r = reproduce(plan, options);
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
  const auto failed = std::count_if(r.ran.begin(), r.ran.end(), [&](std::size_t i) { return !r.outcomes[i].ok(); });
  if (options.shard) {
    std::cout << "shard " << args.shard << ": " << r.ran.size() << " of " << r.runs.size() << " runs (" << failed
              << " failed) in " << std::fixed << std::setprecision(1) << wall.count() << " s; results in " << args.out
              << "\nonce every shard is done, the same command without --shard assembles the comparison\n";
    return failed > 0 ? kExitRunFailed : kExitOk;
  }

  std::cout << comparison_tables(r.comparison) << "\n"
            << r.runs.size() << " runs in " << std::fixed << std::setprecision(1) << wall.count()
            << " s on " << threads_text(args.jobs) << "; results in " << args.out
            << " (comparison.md, comparison.json, one directory per run)\n";
  if (!args.no_plots) run_plot_script(kPlotScript, args.out);

  if (failed > 0) {
    std::cerr << failed << " of " << r.runs.size()
              << " runs failed; their summary.json says why (see comparison.md)\n";
    return kExitRunFailed;
  }
  return kExitOk;
}

}  // namespace

Command add_reproduce_command(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* sub = app.add_subcommand(
      "reproduce", "the paper's controller comparison (Table 3) with plots: the main job");
  sub->add_option("PLAN", args->plan, "a plan YAML file; without it, the built-in default plan")
      ->check(CLI::ExistingFile);
  add_out_option(sub, args->out, args->out);
  add_jobs_option(sub, args->jobs, "runs at once");
  sub->add_option("--seeds", args->seeds,
                  "run each controller once per seed 1..N instead of the plan's seeds (the "
                  "deterministic ones only with a start offset)")
      ->type_name("N")
      ->check(CLI::Range(1, static_cast<int>(Plan::max_seeds)));
  sub->add_option("--shard", args->shard,
                  "run only the I-th of N parts of the runs (every N-th run; the fitted entries "
                  "wait for the whole), e.g. a Slurm array task: --shard $SLURM_ARRAY_TASK_ID/N "
                  "into one --out; then the same command without --shard assembles the rest")
      ->type_name("I/N")
      ->check(CLI::Validator(
          [](const std::string& v) { return parse_shard(v) ? std::string() : "must be I/N with 1 <= I <= N"; }, ""));
  sub->add_flag("--no-plots", args->no_plots, "do not run the plot script");
  sub->add_flag("--quiet", args->quiet, "no progress lines on stderr (the tables still print)");
  sub->footer(kFooter);
  return {sub, [args] { return run_reproduce(*args); }};
}

}  // namespace wormtune::cli
