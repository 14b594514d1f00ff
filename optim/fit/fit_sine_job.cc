// The fit-sine job (fit_sine_job.h).
#include "optim/fit/fit_sine_job.h"

#include <iomanip>
#include <sstream>

#include "io/output_lock.h"
#include "io/results.h"
#include "optim/run/interrupt.h"
#include "optim/run/runner.h"
#include "optim/fit/sine_fit_loop.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace fs = std::filesystem;
using Kind = FitInputError::Kind;

constexpr double kStartOffset_m = 1e-7;  // the default plan's start_offset_m

namespace {

// One controller's runs in one pipe, before they run.
struct PlannedCell {
  std::string controller;  // "source" or "fitted_sine"
  std::string pipe;
  std::vector<std::uint64_t> seeds;  // the source's seeds; the fitted sine's start-offset indices
  std::vector<RunSpec> runs;
};

// Every run records its series at every control tick, so that the fit and the force range
// read from series.csv every tick's force, as the run had it in memory.
RunSpec run_spec(Config config, const std::string& name, const std::string& title, const fs::path& out) {
  config.output.every_s = config.sim.control_dt_s;
  config.output.dir = (out / "runs" / name).string();
  return {name, title, std::move(config)};
}

// The source's runs in one pipe, one per seed.
PlannedCell source_cell(const Config& source, const std::vector<std::uint64_t>& seeds, const LoopPipe& pipe,
                        const fs::path& out) {
  PlannedCell cell{"source", pipe.name, seeds, {}};
  for (std::uint64_t seed : seeds) {
    Config c = source;
    c.seed = seed;
    c.pipe = pipe.pipe;
    cell.runs.push_back(run_spec(c, "source_" + pipe.name + "_seed" + std::to_string(seed),
                                 source.controller.type + " seed " + std::to_string(seed) + ", " + pipe.name, out));
  }
  return cell;
}

// The sine is deterministic: as in reproduce's default plan, its k-th run starts k x 0.1 um
// further along, one per seed, so that its figures get the round-off spread of the
// stick/slip decisions too.
PlannedCell fitted_cell(const Config& fitted, std::size_t count, const LoopPipe& pipe, const fs::path& out) {
  PlannedCell cell{"fitted_sine", pipe.name, {}, {}};
  for (std::uint64_t k = 0; k < count; ++k) {
    Config c = fitted;
    c.pipe = pipe.pipe;
    c.body.start_m += static_cast<double>(k) * kStartOffset_m;
    cell.seeds.push_back(k);
    cell.runs.push_back(run_spec(c, "fitted_sine_" + pipe.name + "_offset" + std::to_string(k),
                                 "fitted sine offset " + std::to_string(k) + ", " + pipe.name, out));
  }
  return cell;
}

// "[3/10] shc_feedback seed 2, narrowing -> runs/source_narrowing_seed2: ok, 0.1 s"
std::string progress_line(const RunSpec& run, const RunOutcome& outcome, std::size_t done, std::size_t total) {
  const nlohmann::json& s = outcome.summary;
  std::ostringstream line;
  line << "[" << done << "/" << total << "] " << run.title << " -> runs/" << run.name << ": ";
  if (outcome.skipped) line << "skip, done before (";
  if (outcome.ok()) {
    line << "ok";
  } else {
    line << "FAILED, " << s.value("status", "") << ": " << s.value("reason", "");
  }
  if (outcome.skipped) return line.str() + ")";
  line << ", " << std::fixed << std::setprecision(1) << outcome.wall_time_s << " s";
  if (!outcome.redone.empty()) line << " (run again: " << outcome.redone << ")";
  return line.str();
}

// A run's every tick's forces, from the series.csv it wrote; none for a run that threw.
ForceTrace forces(const RunSpec& run) {
  const fs::path dir = run.config.output.dir;
  if (!fs::exists(dir / "series.csv")) return {};
  return read_run_directory(dir).trace;
}

// A cell run, with its runs' forces.
struct RanCell {
  LoopCell cell;
  std::vector<ForceTrace> traces;
};

// Every cell's runs at once on the shared runner, cell by cell.
std::vector<RanCell> run_cells(const std::vector<PlannedCell>& cells, const FitSineJob& job, FitSineOutcome& outcome) {
  std::vector<RunSpec> specs;
  for (const PlannedCell& cell : cells) specs.insert(specs.end(), cell.runs.begin(), cell.runs.end());
  RunnerOptions options{.jobs = job.jobs, .write_files = true, .progress = {}, .simulate = {}};
  if (job.progress)
    options.progress = [&](std::size_t i, const RunOutcome& o, std::size_t done, std::size_t total) {
      job.progress(progress_line(specs[i], o, done, total));
    };
  const std::vector<RunOutcome> outcomes = run_all(specs, options);
  std::vector<RanCell> out;
  std::size_t i = 0;
  for (const PlannedCell& planned : cells) {
    RanCell ran{{planned.controller, planned.pipe, planned.seeds, {}}, {}};
    for (const RunSpec& run : planned.runs) {
      outcome.skipped_runs += outcomes[i].skipped;
      ran.traces.push_back(forces(run));
      ran.cell.runs.push_back(loop_run(outcomes[i++].summary, ran.traces.back(), run.config.controller.sine.ramp_s));
    }
    out.push_back(std::move(ran));
  }
  return out;
}

// What the finished job no longer needs: its runs' per-tick time series (the fit and the
// loop have read them; summary.json stays, so compare still reads the runs).
void drop_series(const FitSineJob& job) {
  if (job.keep_series || !fs::is_directory(job.out / "runs")) return;
  for (const fs::directory_entry& run : fs::directory_iterator(job.out / "runs")) {
    for (const char* file : {"series.csv", "controller_trace.csv"}) fs::remove(run.path() / file);
  }
}

}  // namespace

fs::path default_fit_out(const fs::path& source) {
  const fs::path clean = source.lexically_normal();
  const std::string name = (clean.has_filename() ? clean : clean.parent_path()).stem().string();
  return fs::path("results") / "fit-sine" / name;
}

FitSineOutcome run_fit_sine(const FitSineJob& job) {
  FitSineOutcome outcome;
  std::vector<ForceTrace> traces;
  std::vector<std::uint64_t> seeds = job.seeds;
  std::vector<LoopCell> cells;
  const OutputLock lock(job.out, "fit-sine");
  prepare_output_dir(job.out);
  remove_earlier_results(job.out, {"fit.json", "fit_trace.csv", "fitted_sine.yaml", "loop.json", "loop.md", "fit.png"});
  if (fs::is_directory(job.source)) {
    if (!job.overrides.empty() || !job.seeds.empty())
      throw FitInputError(Kind::bad_option, "--set and --seeds need a config source, not a run directory");
    RunDirectory dir = read_run_directory(job.source);
    outcome.source = dir.config;
    seeds = {dir.config.seed};
    traces.push_back(std::move(dir.trace));
  } else {
    outcome.source = load_config(job.source, job.overrides);
    check_segment(job.request.segment, outcome.source.body.segments);  // before any run
    if (seeds.empty()) seeds = {outcome.source.seed};
    RanCell ran = std::move(
        run_cells({source_cell(outcome.source, seeds, loop_pipes(outcome.source.pipe).front(), job.out)}, job, outcome)
            .front());
    for (std::size_t k = 0; k < seeds.size(); ++k)
      if (ran.traces[k].t.empty())
        throw FitFailure("the source run of seed " + std::to_string(seeds[k]) + " left no forces to fit (" +
                         ran.cell.runs[k].summary.value("status", "") + ": " +
                         ran.cell.runs[k].summary.value("reason", "") + ")");
    traces = std::move(ran.traces);
    cells.push_back(std::move(ran.cell));
  }

  stop_if_interrupted();
  outcome.report = fit_sine_report(traces, seeds, outcome.source.controller.sine, job.request);
  Config fitted = fitted_sine_run_config(outcome.source, outcome.report);
  fitted.seed = seeds.front();
  fitted.output.dir = (job.out / "fitted_sine").string();
  validate(fitted, "the fitted sine");
  // Beside the fit, what reruns it: the source, its overrides and seeds, the options, the version.
  nlohmann::json fit = to_json(outcome.report);
  fit["rerun"] = {{"source", job.source.string()},
                  {"set", job.overrides},
                  {"seeds", seeds},
                  {"window_given", job.request.window.has_value()},
                  {"loss", job.request.fit.loss},
                  {"loss_scale_N", job.request.fit.loss_scale_N},
                  {"phase_starts", job.request.fit.phase_starts},
                  {"wormtune_version", version()}};
  write_atomic(job.out / "fit.json", fit.dump(2) + "\n");
  write_atomic(job.out / "fit_trace.csv", fit_trace_csv(outcome.report, traces.front()));
  write_atomic(job.out / "fitted_sine.yaml",
               "# Controller A fitted by 'wormtune fit-sine " + job.source.string() + "' (see fit.json).\n" +
                   to_yaml(fitted));
  if (!job.close_loop) {
    drop_series(job);
    return outcome;
  }

  // The loop: the source in the other pipes (a run directory's in all of them: rerun from
  // its config), then the fitted sine in each.
  const std::vector<LoopPipe> pipes = loop_pipes(outcome.source.pipe);
  std::vector<PlannedCell> loop;
  for (std::size_t p = cells.size(); p < pipes.size(); ++p)
    loop.push_back(source_cell(outcome.source, seeds, pipes[p], job.out));
  for (const LoopPipe& pipe : pipes) loop.push_back(fitted_cell(fitted, seeds.size(), pipe, job.out));
  for (RanCell& ran : run_cells(loop, job, outcome)) cells.push_back(std::move(ran.cell));
  for (const LoopCell& cell : cells)
    for (const LoopRun& run : cell.runs) outcome.failed_runs += run.summary.value("status", "") != "ok";
  outcome.loop = loop_comparison(cells, outcome.source.controller.type);
  write_atomic(job.out / "loop.json", outcome.loop.dump(2) + "\n");
  write_atomic(job.out / "loop.md", loop_markdown(outcome.loop));
  drop_series(job);
  return outcome;
}

}  // namespace wormtune
