// wormtune gait JOB.yaml: optimal no-slip gaits with Ipopt, checked and replayed.
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "optim/gait/gait_job.h"
#include "optim/run/interrupt.h"
#include "plot_script.h"

namespace wormtune::cli {
namespace {

struct GaitArgs {
  std::string job;
  std::vector<std::string> sets;
  std::string out;  // default results/gait/<name>
  bool no_plots = false;
  bool quiet = false;
};

constexpr const char* kFooter = R"--(
Finds one period of a travelling-wave gait whose anchors never slip, the fastest (at a
fixed frequency, or with the frequency free) or the cheapest at a required speed, with
Ipopt; checks it against the body's equations of motion; and replays its actuator forces
open loop in the simulator's full contact model (docs/gait.md).

%JOB%

--set KEY=VALUE overrides a job key by its dotted path, the value read as YAML (knots=30,
frequency.Hz=1.2, 'sweep.speeds_mps=[0.05, 0.1]', model.sim.dt_max_s=5e-4); an error in
the value names the --set.

Files in results/gait/<name>/ (or --out; each one complete or absent):
  gait.json   Ipopt's status and iterations, the objective, every start's status
              and objective and their spread (starts, start_spread, the start kept),
              speed, stride, period, the geometric stride bound, peak forces, worst slip,
              gap, complementarity and friction use, the equations-of-motion residual (at
              the collocation points and on the fine grid), positive actuator work and
              integral of F^2 per metre, and the replay's speed per period, slip loss and
              deviation from the trajectory
  timing.json Ipopt's wall time, and each start's (not results: they differ between runs)
  gait.csv    one period on the replay's control grid: lengths, node positions, actuator,
              normal and friction forces and contact flags per segment
  replay/     the replay as 'wormtune simulate' writes a run (summary.json, series.csv,
              config.resolved.yaml of controller.type playback with its force table and
              start state: 'wormtune simulate replay/config.resolved.yaml' replays it again)
  plots/      lengths and forces over one period, the contact schedule (and for a sweep
              pareto.png), by /usr/bin/python3 scripts/plot_gait.py DIR
  For a sweep: one such directory per speed (v0.100/ ...) and pareto.json.

Exit codes:
  0  solved and replayed
  1  another error, e.g. a result file could not be written
  2  bad arguments or an invalid job (the message names the file, line and key)
  3  Ipopt did not succeed (its status is in gait.json, which is still written) or a
     replay failed (its summary.json says why))--";

std::string footer() {
  std::string f = kFooter;
  f.replace(f.find("%JOB%"), 5, gait_job_reference());
  return f;
}

int run_gait(const GaitArgs& args) {
  catch_interrupts();
  const GaitJob job = load_gait_job(args.job, args.sets);
  use_run_time_limit(job.run_time_limit_s);
  const std::string out = args.out.empty() ? "results/gait/" + job.name : args.out;
  const GaitOutcome outcome = run_gait_job(job, out, [&](const std::string& line) {
    if (!args.quiet) std::cout << line << "\n" << std::flush;
  });
  if (!args.no_plots) run_plot_script("plot_gait.py", out);
  if (!args.quiet) std::cout << "results  " << out << "\n";
  for (const std::string& failed : outcome.failed) std::cerr << "error: Ipopt did not succeed: " << failed << "\n";
  if (!outcome.replayed) std::cerr << "error: a replay failed (see replay/summary.json)\n";
  return outcome.solved && outcome.replayed ? kExitOk : kExitRunFailed;
}

}  // namespace

Command add_gait_command(CLI::App& app) {
  auto args = std::make_shared<GaitArgs>();
  CLI::App* sub = app.add_subcommand("gait", "optimal no-slip gaits with Ipopt, replayed in the simulator");
  sub->add_option("JOB", args->job, "the job file (YAML, keys below)")->required();
  sub->add_option("--set", args->sets, "override a job key, its value read as YAML (knots=30); repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  add_out_option(sub, args->out, "results/gait/<name>");
  sub->add_flag("--no-plots", args->no_plots, "write no plots");
  sub->add_flag("--quiet", args->quiet, "no progress output");
  sub->footer(footer());
  return {sub, [args] { return run_gait(*args); }};
}

}  // namespace wormtune::cli
