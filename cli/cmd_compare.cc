// wormtune compare DIR...: the results of any commands side by side.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "io/output_lock.h"
#include "io/results.h"
#include "optim/compare/result_table.h"
#include "plot_script.h"

namespace wormtune::cli {
namespace {

using nlohmann::json;

struct CompareArgs {
  std::vector<std::string> dirs;
  std::string out = "results/compare";
  std::size_t sweep_best = 3;
  bool no_plots = false;
};

constexpr const char* kPlotScript = "plot_compare.py";

constexpr const char* kFooter =
    R"(Reads what the other commands wrote and puts it in one table, a row per result:
  a run directory (summary.json: simulate, a reproduce run, a replay)   one row
  a reproduce output (comparison.json)      a row per entry and pipe, means over seeds
  a tune output (tune.json)                 the start and the best point, a row per
                                            scenario (means over its seeds; a tuning keeps
                                            no runs: no forces, and no positive work in a
                                            tune.json older than 0.8.0; run its
                                            best_plan.yaml with reproduce for those)
  a fit-sine output (fit.json, runs/)       a row per controller and pipe of its runs
  a gait output (gait.json, replay/)        the optimum, and its open-loop replay
  a gait sweep (pareto.json)                each point's optimum and replay
  a sweep (sweep.json)                      its best points (--sweep-best, default 3:
                                            successes that meet the constraints first,
                                            then the lower objective; 0: every point in
                                            the design's order), a row per scenario, means
                                            over its seeds (no runs kept: no forces); the
                                            map itself: scripts/plot_sweep.py DIR
Columns: speed (summary.json speed_mps, after the ramp), slip loss per metre of COM travel,
steady cost of transport (eq. 17), positive actuator work per metre (what a motor that
cannot recover energy supplies), peak per-wall normal force (a control-period mean), and
whether the worm passed the narrowing (runs that did, of those in a pipe with one). A
figure over several runs is the mean over those that finished (status ok); "n/a" where
a run has no such figure (e.g. slip per metre of a worm that did not move).

Files written to --out (each complete or absent):
  compare.md    the table (also printed)
  compare.json  the same rows, numbers in SI units, null where there is none
  compare.png   speed against slip loss per metre, a point per row coloured by its kind,
                marked by its pipe, with error bars over the seeds (scripts/plot_compare.py)

Exit codes:
  0  the table was written
  1  another error, e.g. a file could not be written
  2  bad arguments, or a directory that holds no result this command can read (named))";

int run_compare(const CompareArgs& args) {
  std::vector<ResultRow> rows;
  for (const std::string& dir : args.dirs) {
    for (ResultRow& row : read_result_rows(dir, args.sweep_best)) rows.push_back(std::move(row));
  }
  const OutputLock lock(args.out, "compare");
  prepare_output_dir(args.out);
  json j = {{"wormtune_version", version()}, {"sources", args.dirs}, {"rows", json::array()}};
  for (const ResultRow& row : rows) j["rows"].push_back(to_json(row));
  const std::string md = result_table_markdown(rows);
  write_atomic(args.out + "/compare.json", j.dump(2) + "\n");
  write_atomic(args.out + "/compare.md", "# wormtune compare\n\n" + md + result_table_notes(rows));
  std::cout << md;
  if (!args.no_plots) run_plot_script(kPlotScript, args.out);
  return kExitOk;
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* sub = app.add_subcommand("compare", "a side-by-side table of any results: runs, reproductions, tunings, fits, gaits, sweeps");
  sub->add_option("DIR", args->dirs, "result directories written by other wormtune commands")
      ->required()
      ->type_name("DIR...");
  add_out_option(sub, args->out, args->out);
  sub->add_option("--sweep-best", args->sweep_best, "rows of a sweep directory: its K best points (0: every point)")
      ->check(CLI::Range(0, 1000000))
      ->type_name("K")
      ->capture_default_str();
  sub->add_flag("--no-plots", args->no_plots, "do not run the plot script");
  sub->footer(kFooter);
  return {sub, [args] { return run_compare(*args); }};
}

}  // namespace wormtune::cli
