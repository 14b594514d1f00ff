// The `wormtune fit-sine` job: read or simulate the source, fit the clipped sine, write the
// fit's files, close the loop. The CLI only parses options and prints.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optim/fit/sine_fit_report.h"
#include "wormtune/config.h"

namespace wormtune {

struct FitSineJob {
  std::filesystem::path source;         // a config file (simulated first) or a run directory
  std::vector<std::string> overrides;   // --set, applied by load_config (config sources only)
  std::vector<std::uint64_t> seeds;     // a config source's seeds; empty: its own seed
  FitSineRequest request;
  std::filesystem::path out;            // results/<name>
  bool close_loop = true;
  // Keep the runs' per-tick series.csv and controller_trace.csv (about 9 MB per 14 s run);
  // else they are removed once fit.json (and loop.json) are written: a rerun simulates again.
  bool keep_series = false;
  int jobs = 1;                         // runs at once (the shared runner's threads)
  std::function<void(const std::string&)> progress;  // a line per run, as it finishes or is skipped
};

struct FitSineOutcome {
  SineFitReport report;
  Config source;             // the (first seed's) source config
  nlohmann::json loop;       // loop.json (null without close_loop)
  int failed_runs = 0;       // runs of the loop whose status is not ok
  int skipped_runs = 0;      // runs done before with the same resolved config: not rerun
};

// The default output directory of a source: results/fit-sine/<the config's or directory's name>.
std::filesystem::path default_fit_out(const std::filesystem::path& source);

// Writes into job.out: fit.json, fit_trace.csv, fitted_sine.yaml and, closing the loop,
// loop.json, loop.md and the runs as the shared runner writes them (run_all, on job.jobs
// threads): runs/source_<pipe>_seed<s>/ (a config source's first pipe's are the ones the
// fit reads) and runs/fitted_sine_<pipe>_offset<k>/ (the k-th starts k x 0.1 um further
// along). Every run records its series at every control tick (output.every_s =
// sim.control_dt_s): the fit and the force range read every tick's force from series.csv.
// A run whose directory holds the same resolved config is not rerun, so an interrupted
// job resumes. Throws FitInputError (bad input), ConfigError (a bad config or --set),
// FitFailure (also for a source run that left no forces).
FitSineOutcome run_fit_sine(const FitSineJob& job);

}  // namespace wormtune
