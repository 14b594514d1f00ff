// The fitted entries of a plan (PlanEntry::fit): the paper's own pipeline (section 5.1),
// a clipped sine fitted to another entry's output before it runs. reproduce() fits once
// the source entry's runs are done, and runs the fitted sine next.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optim/run/plan.h"
#include "optim/run/runner.h"
#include "optim/fit/sine_fit_report.h"

namespace wormtune {

struct EntryFit {
  std::size_t entry = 0;                // the fitted entry, an index into Plan::entries
  std::optional<SineFitReport> report;  // none: the fit could not be made
  std::string failure;                  // why not: no ok source run, bad data, the solver
  nlohmann::json file;                  // the fit file's content (fit_file_name)
  nlohmann::json summary;               // comparison.json's "fits" item
};

// Fits entry `e`'s sine (plan.entries[e].fit) to segment fit.segment of the source entry's
// ok runs in fit.pipe, one per seed, read back from their directories (series.csv's F{i}_N
// at output.every_s; force_trace.h). `runs` and `outcomes` are the expanded plan and what
// the runner returned for it (the fitted entries' outcomes are not read). Deterministic:
// the same run files give the same bits, so a resumed reproduction resolves the fitted
// runs as before.
EntryFit fit_entry(const Plan& plan, std::size_t e, const std::vector<PlannedRun>& runs,
                   const std::vector<RunOutcome>& outcomes);

// The fit's file beside the runs: fit_<entry>.json.
std::string fit_file_name(const PlanEntry& entry);

}  // namespace wormtune
