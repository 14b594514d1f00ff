// The reproduction of the paper's controller comparison (Daltorio et al. 2013, Table 3;
// docs/model.md section 6). A plan names the controllers to compare and the pipes to run them
// in; a stochastic controller (the SHC networks carry noise) runs once per seed.
// reproduce() runs the plan on the shared runner (optim/run/runner.h), which writes each
// run's result files, and then writes comparison.json and comparison.md, which put the
// metrics beside the paper's.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "optim/run/plan.h"
#include "optim/run/runner.h"
#include "optim/run/shard.h"

namespace wormtune {

// The paper's comparison: A (eq. 6), A with C's force range, B, C, and A_fit (the sine
// fitted to C's segment 6 in the narrowing pipe, the paper's own pipeline) over seeds 1-20
// (start offsets of 0.1 um), each in the paper's narrowing pipe and in the straight pipe.
// configs/paper_reproduce.yaml is the same plan as a file.
Plan default_plan();

struct ReproduceOptions {
  std::filesystem::path out = "results/reproduce";
  int jobs = 1;  // runs at once
  // Called as each run finishes or is skipped, one call at a time; done counts the runs
  // finished so far, this one included.
  std::function<void(const PlannedRun& run, const RunOutcome& outcome, std::size_t done,
                     std::size_t total)>
      progress;
  // One run's simulation (RunnerOptions::simulate); empty: wormtune::simulate.
  std::function<Run(const Config&, const SimulateOptions&)> simulate;
  // Set: run only this shard's part of the first stage's runs and write nothing else; the
  // unsharded reproduction then finds them done, runs the fits and writes the comparison.
  std::optional<Shard> shard;
};

struct Reproduction {
  std::vector<PlannedRun> runs;
  std::vector<RunOutcome> outcomes;  // one per run, in the same order
  std::vector<std::size_t> ran;      // the runs run (or skipped): all, or a shard's
  nlohmann::json comparison;         // comparison.json
  bool all_ok() const;
};

// Runs the plan (each run is a pure function of its config, so the results do not depend
// on options.jobs; with a shard, only its part of the first stage, and returns), writes out/<run>/ with write_results for each run, then
// out/comparison.json and out/comparison.md. In two stages on the one runner: first every
// entry without a fit; then each fitted entry's fit (optim/reproduce/plan_fit.h), written to
// out/fit_<entry>.json, and the fitted sines' runs (a fit that fails gives its runs the
// status fit_failed). A run that throws (e.g. out of memory) gets
// a summary.json with status "error" and the reason. Throws on an output file that cannot
// be written.
Reproduction reproduce(const Plan& plan, const ReproduceOptions& options);

// The comparison with the paper's Table 3, from the runs' summaries. For each quantity
// and entry: mean, sample sd, n and the values over the entry's ok runs; the paper's
// values; the ratios of the paper's C to A entries; the differences of the paper's C
// entries to every other entry, with their standard errors. Also an index of the runs
// and entries (the plot script reads it), and `fits`, the fitted entries' fits
// (EntryFit::summary, optim/reproduce/plan_fit.h) as comparison.json's "fits".
nlohmann::json compare(const Plan& plan, const std::vector<PlannedRun>& runs,
                       const std::vector<RunOutcome>& outcomes,
                       const nlohmann::json& fits = nlohmann::json::array());
// The comparison's tables as Markdown (comparison.md has them, and the CLI prints them).
std::string comparison_tables(const nlohmann::json& comparison);
// comparison.md: the tables, then the hand-written explanation of the differences.
std::string comparison_markdown(const nlohmann::json& comparison);

}  // namespace wormtune
