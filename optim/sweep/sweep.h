// `wormtune sweep`: every point of a sweep job's design (optim/sweep/sweep_job.h) evaluated
// by the tuning objective (optim/tune/objective.h: the same scenarios, seeds, failure
// rules and reduction), in the design's order, on the shared runner (threads or MPI), in
// batches of points whose runs fill the runner's slots (Objective::evaluate_batch: each
// point the same to the bit as alone).
//
// Files in the output directory (each written atomically, or appended and flushed):
//   job.json     the resolved job; a directory holding another sweep's is refused
//   sweep.csv    one row per point in the design's order (the columns of a tuning job's
//                evaluations.csv, optim/tune/evaluation_log.h; stage "sweep", index the
//                point's); a rerun answers the points it holds, so an interrupted sweep
//                resumes
//   sweep.json   the design, the keys, where each scenario's pipe narrows, every point
//                (parameters, u, status, objective, constraints, every scenario's
//                metrics with their seed sd and, for an SHC controller, shc-analyze's
//                predicted onset interval) and the job; no wall times
//   timing.json  this session's wall time and points per second
// With a shard i/n, only every n-th point from the i-th is evaluated, into
// sweep.shard<i>of<n>.csv (its rows numbered within the shard; and timing.shard<i>of<n>.json),
// and nothing else is written; the unsharded sweep into the same
// directory reads every shard's rows and writes the whole (rerunning none of them).
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>

#include "optim/run/shard.h"
#include "optim/sweep/sweep_job.h"

namespace wormtune {

struct SweepProgress {
  std::size_t index = 0;  // the point's place in the design
  std::size_t done = 0;   // points so far (this shard's)
  std::size_t total = 0;  // this shard's points
  const Evaluation* last = nullptr;
  bool from_log = false;  // answered by an earlier session's (or a shard's) row
  double elapsed_s = 0;
  double computed_per_s = 0;  // points computed in this session per second
};

struct SweepOptions {
  std::filesystem::path out;
  int jobs = 1;                             // threads per process for a point's runs
  std::optional<Shard> shard;               // set: only this shard's points
  const std::atomic<bool>* stop = nullptr;  // when set: stop after the running batch
  std::function<void(const SweepProgress&)> progress;
};

struct SweepResult {
  nlohmann::json summary;  // sweep.json (null for a shard)
  std::size_t points = 0;  // evaluated (or answered) in this run
  std::size_t failed = 0;  // of them, not ok
  bool interrupted = false;
};

// Runs (or resumes) the sweep. Throws ConfigError if options.out holds another sweep.
SweepResult sweep(const SweepJob& job, const SweepOptions& options);

}  // namespace wormtune
