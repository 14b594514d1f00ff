// `wormtune tune`: a job's objective (optim/tune/objective.h) minimised by NLopt
// (optim/tune/nlopt_adapter.h): the start first, then the global stage, then an optional local
// polish from the best point, then, with a validation block, the best K points again on the
// validation runs and the best there chosen, then the best re-evaluated for robustness (fresh seeds,
// held-out scenarios, a 4x finer step). Every distinct point is a row of evaluations.csv;
// a job run again into the same directory resumes: NLopt, seeded, asks the same points
// again and the log answers them, so the final tune.json is the same to the bit.
//
// Files in the output directory (each written atomically, or appended and flushed):
//   job.json           the resolved job; a directory holding another job's is refused,
//                      naming what changed, unless only the budgets did (see check_job)
//   evaluations.csv    one row per evaluation (optim/tune/evaluation_log.h); rows a resume
//                      refused go to evaluations.rejected.csv
//   robustness_<check>.csv  the robustness stage's evaluations, logged the same way
//   robustness_<check>_runs.csv  every run of them (optim/tune/robustness_runs.h)
//   draws/             every drawn run of the job as a config (optim/tune/draws.h)
//   tune.json          best (with validation: the chosen) and start (parameters, objective, constraints, per-scenario
//                      metrics with their seed spread), the stages with NLopt's results,
//                      where each scenario's pipe narrows,
//                      the robustness re-evaluations of best and start, the job; no wall
//                      times, so that a
//                      resumed job's is bit-identical to an uninterrupted one's
//   timing.json        wall time and evaluations per second of this session
//   best_config.yaml   the best parameters in the first scenario: `wormtune simulate` runs it
//   best_plan.yaml     start against best in every scenario's pipe: `wormtune reproduce` runs it
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "optim/tune/objective.h"
#include "optim/tune/tune_job.h"

namespace wormtune {

struct TuneProgress {
  std::size_t done = 0;      // distinct points so far
  std::size_t budget = 0;    // the most there will be: start + global + polish
  std::string stage;
  const Evaluation* last = nullptr;
  const Evaluation* best = nullptr;
  std::string last_infeasibility;  // why `last` ran but misses its constraints; "" if it meets them
  bool from_log = false;     // answered by an earlier session's row
  double elapsed_s = 0;
  double computed_per_s = 0;  // evaluations computed in this session per second
};

struct TuneOptions {
  std::filesystem::path out;
  int jobs = 1;                                 // threads for an evaluation's runs
  const std::atomic<bool>* stop = nullptr;      // when set: stop after the running evaluation
  std::function<void(const TuneProgress&)> progress;
  std::function<void(const std::string&)> note;  // what a resume found in the log (refused rows, gaps)
};

struct TuneResult {
  nlohmann::json summary;    // tune.json
  bool interrupted = false;
  bool best_ok = false;      // the best point's status is ok and it meets the constraints
};

// Runs (or resumes) the job. Throws ConfigError if options.out holds another job's files.
TuneResult tune(const TuneJob& job, const TuneOptions& options);

}  // namespace wormtune
