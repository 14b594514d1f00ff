// wormtune sweep JOB: a design over config keys on the tuning objective (optim/sweep/), with
// progress lines, resume, shards, plots and exit codes.
#include <atomic>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "io/results.h"
#include "optim/run/interrupt.h"
#include "optim/sweep/sweep.h"
#include "plot_script.h"

namespace wormtune::cli {
namespace {

struct SweepArgs {
  std::string job;
  std::vector<std::string> sets;
  std::string out;  // default: results/sweep/<job file's stem>
  std::string shard;
  int jobs = default_jobs();
  bool no_plots = false;
  bool quiet = false;
};

constexpr const char* kPlotScript = "plot_sweep.py";

constexpr const char* kFooter = R"(A JOB is a tuning job's YAML (see 'wormtune tune --help': base, parameters, scenarios,
seeds, start_offset_m, objective, constraints, run_time_limit_s) with a design instead of
algorithm, stop, polish and robustness; see configs/sweep/*.yaml and docs/sweep.md:
  parameters: the swept keys: - {key: controller.shc.gamma, lower: 1.5, upper: 6, scale: log}
              an integer key (body.segments) in a grid only, its levels on integers
  design:     {kind: grid, levels: 9}   9 values of each key, bounds included ([9, 5]: per key)
              {kind: lhs, points: 200, seed: 1}     a Latin hypercube
              {kind: sobol, points: 256, seed: 1}   Sobol points, seeded digital shift (0: none)
Every point runs every scenario over the seeds and is reduced as the tuning objective
reduces it (the same failure rules and penalties); its row holds every metric's mean and
sd over the seeds per scenario.

Files in --out (default results/sweep/<job name>; each complete or absent):
  job.json     the resolved job (a directory holding another sweep is refused)
  sweep.csv    a row per point in the design's order: index, status, objective, the keys'
               values, constraints, per scenario value, seed sd, metrics (mean and sd),
               reason, u.<key>, the row's checksum (pandas reads it)
  sweep.json   the design, the keys and every point with its metrics and, for an SHC
               controller, shc-analyze's predicted onset interval (no wall times)
  timing.json  this session's wall time and points per second
  plots/       a heatmap per metric for two keys, curves with their seed spread for one,
               a scatter matrix for more: /usr/bin/python3 scripts/plot_sweep.py DIR

Resume: the same command into the same --out answers the points sweep.csv holds and goes
on. Shards (Slurm job arrays): --shard I/N evaluates every N-th point from the I-th into
sweep.shardIofN.csv; the command without --shard into the same --out then reads every
shard's rows, reruns none of them and writes sweep.csv and sweep.json, identical to an
unsharded sweep's. The points go to the runner in batches (the runs of a batch fill the
threads, and under mpirun the ranks, 32 times over; docs/cluster.md), a progress line a point.

Exit codes:
  0    finished (failed points are rows with their status and reason)
  1    another error, e.g. a file could not be written
  2    bad arguments, an invalid job or config, or --out holding another sweep
  3    finished, but no point succeeded
  130  interrupted (SIGINT or SIGTERM): the finished batches' points are kept, the running
       batch's runs abandoned; rerun to resume)";

std::string general(double v) {
  std::ostringstream s;
  s << std::setprecision(5) << v;
  return s.str();
}

// "[12/81] gamma=3.1 zeta=0.02: 0.58 (ok) | 1.2 points/s, 10 s elapsed, ~58 s left"
std::string progress_line(const SweepProgress& p, const std::vector<std::string>& keys) {
  std::ostringstream line;
  line << "[" << p.done << "/" << p.total << "] point " << p.index << ":";
  for (std::size_t i = 0; i < keys.size(); ++i) {
    line << " " << keys[i].substr(keys[i].rfind('.') + 1) << "=" << general(p.last->values[i]);
  }
  line << ": " << general(p.last->objective) << " (" << p.last->status << (p.from_log ? ", from the log" : "")
       << ") | " << fixed(p.computed_per_s, 2) << " points/s, " << fixed(p.elapsed_s, 0) << " s elapsed";
  if (p.computed_per_s > 0 && p.total > p.done) {
    line << ", ~" << fixed(static_cast<double>(p.total - p.done) / p.computed_per_s, 0) << " s left";
  }
  return line.str();
}

int run_sweep(const SweepArgs& args) {
  const SweepJob job = load_sweep_job(args.job, args.sets);
  use_run_time_limit(job.job.run_time_limit_s);
  const std::string out =
      args.out.empty() ? (std::filesystem::path("results/sweep") / std::filesystem::path(args.job).stem()).string() : args.out;
  catch_interrupts();
  SweepOptions options{.out = out, .jobs = args.jobs,
                       .shard = args.shard.empty() ? std::nullopt : parse_shard(args.shard),
                       .stop = &interrupt_flag(), .progress = {}};
  std::vector<std::string> keys;
  for (const Parameter& p : job.job.objective.parameters) keys.push_back(p.key);
  if (!args.quiet) options.progress = [&keys](const SweepProgress& p) { std::cerr << progress_line(p, keys) << "\n"; };
  const SweepResult r = sweep(job, options);
  std::cout << (r.interrupted ? "interrupted" : "finished") << " after " << r.points << " points (" << r.failed
            << " failed)" << (options.shard ? " of shard " + args.shard : "") << "; results in " << out << "\n";
  if (options.shard) {
    std::cout << "once every shard is done, the same command without --shard writes sweep.csv and sweep.json\n";
  } else if (!args.no_plots && !r.interrupted) {
    run_plot_script(kPlotScript, out);
  }
  if (r.interrupted) {
    std::cerr << "interrupted: run the same command again to resume\n";
    return kExitInterrupted;
  }
  return r.points > 0 && r.failed == r.points ? kExitRunFailed : kExitOk;
}

}  // namespace

Command add_sweep_command(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand("sweep", "a design map: a grid, Latin hypercube or Sobol design over config keys");
  sub->add_option("JOB", args->job, "a sweep job YAML file (configs/sweep/*.yaml)")->required()->check(CLI::ExistingFile);
  sub->add_option("--set", args->sets, "override a job key, e.g. design.levels=5 or base.sim.duration_s=4")
      ->type_name("KEY=VALUE");
  add_out_option(sub, args->out, "results/sweep/<job name>");
  sub->add_option("--shard", args->shard, "evaluate only every N-th point from the I-th (a Slurm array task)")
      ->type_name("I/N")
      ->check(CLI::Validator(
          [](const std::string& v) { return parse_shard(v) ? std::string() : "must be I/N with 1 <= I <= N"; }, ""));
  add_jobs_option(sub, args->jobs, "threads for a point's runs");
  sub->add_flag("--no-plots", args->no_plots, "do not run the plot script");
  sub->add_flag("--quiet", args->quiet, "no progress lines on stderr");
  sub->footer(kFooter);
  return {sub, [args] { return run_sweep(*args); }};
}

}  // namespace wormtune::cli
