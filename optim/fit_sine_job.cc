// The fit-sine job (fit_sine_job.h).
#include "optim/fit_sine_job.h"

#include "io/results.h"
#include "optim/sine_fit_loop.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace fs = std::filesystem;
using Kind = FitInputError::Kind;

constexpr double kStartOffset_m = 1e-7;  // the default plan's start_offset_m

namespace {

std::string run_name(const std::string& controller, const std::string& pipe, const std::uint64_t* seed) {
  return controller + "_" + pipe + (seed ? "_seed" + std::to_string(*seed) : "");
}

// The source's runs in one pipe, one per seed.
LoopCell simulate_source(const Config& source, const std::vector<std::uint64_t>& seeds, const FitSineJob& job,
                         const LoopPipe& pipe) {
  LoopCell cell{"source", pipe.name, seeds, {}};
  for (std::uint64_t seed : seeds) {
    Config c = source;
    c.seed = seed;
    c.pipe = pipe.pipe;
    const std::string name = run_name("source", pipe.name, &seed);
    if (job.progress)
      job.progress("simulating " + source.controller.type + ", seed " + std::to_string(seed) + ", " + pipe.name +
                   " pipe -> runs/" + name);
    cell.runs.push_back(simulate_and_write(c, job.out / "runs" / name));
  }
  return cell;
}

}  // namespace

fs::path default_fit_out(const fs::path& source) {
  const fs::path clean = source.lexically_normal();
  const std::string name = (clean.has_filename() ? clean : clean.parent_path()).stem().string();
  return fs::path("results") / ("fit_" + name);
}

FitSineOutcome run_fit_sine(const FitSineJob& job) {
  FitSineOutcome outcome;
  std::vector<ForceTrace> traces;
  std::vector<std::uint64_t> seeds = job.seeds;
  std::vector<LoopCell> cells;
  prepare_output_dir(job.out);
  if (fs::is_directory(job.source)) {
    if (!job.overrides.empty() || !job.seeds.empty())
      throw FitInputError(Kind::bad_option, "--set and --seeds need a config source, not a run directory");
    RunDirectory dir = read_run_directory(job.source);
    outcome.source = dir.config;
    seeds = {dir.config.seed};
    traces.push_back(std::move(dir.trace));
  } else {
    outcome.source = load_config(job.source, job.overrides);
    if (seeds.empty()) seeds = {outcome.source.seed};
    cells.push_back(simulate_source(outcome.source, seeds, job, loop_pipes(outcome.source.pipe).front()));
    for (LoopRun& run : cells[0].runs) traces.push_back(std::move(run.trace));
  }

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
  if (!job.close_loop) return outcome;

  // The loop: the source in the other pipes (a run directory's in all of them: rerun from
  // its config), then the fitted sine in each.
  const std::vector<LoopPipe> pipes = loop_pipes(outcome.source.pipe);
  for (std::size_t p = cells.size(); p < pipes.size(); ++p)
    cells.push_back(simulate_source(outcome.source, seeds, job, pipes[p]));
  // The sine is deterministic: as in reproduce's default plan, its k-th run starts k x 0.1 um
  // further along, one per seed, so that its figures get the round-off spread of the
  // stick/slip decisions too.
  for (const LoopPipe& pipe : pipes) {
    LoopCell cell{"fitted_sine", pipe.name, {}, {}};
    for (std::uint64_t k = 0; k < seeds.size(); ++k) {
      Config c = fitted;
      c.pipe = pipe.pipe;
      c.body.start_m += static_cast<double>(k) * kStartOffset_m;
      const std::string name = "fitted_sine_" + pipe.name + "_offset" + std::to_string(k);
      if (job.progress) job.progress("simulating the fitted sine, " + pipe.name + " pipe -> runs/" + name);
      cell.seeds.push_back(k);
      cell.runs.push_back(simulate_and_write(c, job.out / "runs" / name));
    }
    cells.push_back(std::move(cell));
  }
  for (const LoopCell& cell : cells)
    for (const LoopRun& run : cell.runs) outcome.failed_runs += run.summary.status != "ok";
  outcome.loop = loop_comparison(cells, outcome.source.controller.type);
  write_atomic(job.out / "loop.json", outcome.loop.dump(2) + "\n");
  write_atomic(job.out / "loop.md", loop_markdown(outcome.loop));
  return outcome;
}

}  // namespace wormtune
