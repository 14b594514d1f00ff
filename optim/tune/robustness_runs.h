// robustness_<check>_runs.csv: every run of the robustness stage's evaluations of the best
// point and the start (for the held-out draws: which draws a controller fails, and why), so
// that pass rates, CVaRs and failures over the check's runs can be computed from the files.
//
// Columns: evaluation (the evaluation's index in robustness_<check>.csv), point (best or
// start; a point that is both has both blocks), run, scenario, seed, success (1 or 0),
// status (summary.json's), distance_m, progress, each metric by name (empty where a run
// lacks it), then failure (why it is not a success, quoted; "" for a success). Written whole
// after each evaluation. A logged evaluation whose runs the file lacks (a job of wormtune
// 0.10.0 or older, or a deleted file) is computed again for them; the log is not touched.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "optim/tune/objective.h"

namespace wormtune {

class RobustnessRuns {
 public:
  // Reads the rows `file` holds (none if it is missing or has other columns).
  explicit RobustnessRuns(std::filesystem::path file);

  // Whether it holds every run of the evaluation logged at `index`.
  bool holds(std::size_t index, const Evaluation& e) const;
  // `point`'s block: the runs of the evaluation logged at `index`, from e's runs where it
  // has them (computed in this session), else those the file held. Rewrites the file.
  void set(const std::string& point, std::size_t index, const Objective& objective, const Evaluation& e);

 private:
  std::filesystem::path file_;
  std::map<std::size_t, std::vector<std::string>> held_;  // by evaluation: each row after its point
  std::vector<std::pair<std::string, std::size_t>> points_;  // the blocks, in order
};

}  // namespace wormtune
