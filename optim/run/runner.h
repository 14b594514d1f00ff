// The shared runner: a list of runs, each a name, a title and a resolved config, executed
// on a few threads. Every run is a pure function of its config, so the outcomes do not
// depend on the thread count. A file-writing run leaves its result files (write_results)
// in its config's output.dir and is not rerun while they stand as they were written; an in-memory run (for an
// objective function) records no time series and writes nothing.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/results.h"
#include "wormtune/config.h"
#include "wormtune/run.h"
#include "wormtune/simulate.h"

namespace wormtune {

struct RunSpec {
  std::string name;   // its directory under the job's output: "C_seed2_narrowing"
  std::string title;  // for progress lines: "C seed 2 narrowing"
  Config config;      // resolved; output.dir is where a file-writing run writes
  // In memory: hand back the run's whole record, its series recorded (RunOutcome::run),
  // for a job that reads the Run itself (gait's replays and its controller-A start).
  bool keep_run = false;
  // Where the run comes from, where titles repeat (a tuning's or a sweep's point, whose runs
  // are titled by scenario and seed), for an error that names it: "controller.shc.gamma=2.3,
  // controller.shc.zeta=0.02". In no output.
  std::string context = {};
};

// A run as an error names it: "'base seed 2' (at controller.shc.gamma=2.3, ...)".
std::string run_label(const RunSpec& run);

// What a run left: the content of its summary.json.
struct RunOutcome {
  nlohmann::json summary;
  bool skipped = false;  // it had run before with the same resolved config: not rerun
  std::string redone;    // it had, but its files changed since (what changed): run again
  double wall_time_s = 0;  // of the simulation, if it ran (not in the summary: see write_results)
  std::shared_ptr<const Run> run = nullptr;  // its record, if it ran and its RunSpec says keep_run
  bool ok() const;       // its status is "ok"
};

struct RunnerOptions {
  int jobs = 1;             // runs at once
  bool write_files = true;  // write each run's results and resume from them; else memory only
  // Called as each run finishes or is skipped, one call at a time; `done` counts the runs
  // finished so far, this one included; `index` is the run's place in the list.
  std::function<void(std::size_t index, const RunOutcome& outcome, std::size_t done, std::size_t total)>
      progress;
  // One run's simulation; empty: wormtune::simulate. A test stands in one that throws, as
  // a run that cannot get its memory would, to see it recorded and retried.
  std::function<Run(const Config&, const SimulateOptions&)> simulate;
};

// A run as simulated, before anything is written: what the process that simulates it
// (this one, or an MPI rank) hands back to the one that writes the files.
struct ComputedRun {
  nlohmann::json summary;            // the summary's JSON (an error's, if it threw)
  std::optional<std::string> error;  // it threw: why
  ResultFiles files;                 // writing files and no error: its result files
  double wall_time_s = 0;            // of the simulation (not in the summary: see write_results)
  std::shared_ptr<const Run> run = nullptr;  // RunSpec::keep_run and no error: the whole record
};

// Simulates `spec` (recording the series if write_files or keep_run, rendering its files
// if write_files, keeping the record if keep_run) with
// `simulate` (empty: wormtune::simulate). Pure: reads and writes no file.
ComputedRun compute_run(const RunSpec& spec, bool write_files,
                        const std::function<Run(const Config&, const SimulateOptions&)>& simulate = {});

// Where run_all's simulations go when it is set: a pool of processes (the MPI backend,
// optim/run/mpi_pool.h), which computes the runs and hands them back. run_all keeps the
// resume, the file writing and the order; a pool changes no output, only where the runs
// are simulated. Runs with a RunnerOptions::simulate of their own stay on the threads.
class RunPool {
 public:
  virtual ~RunPool() = default;
  // Computes runs[i] for every i in `todo` with compute_run, using `jobs` threads per
  // process, and calls done(i, result) for each as it comes back, one call at a time.
  virtual void compute(const std::vector<RunSpec>& runs, const std::vector<std::size_t>& todo, int jobs,
                       bool write_files, const std::function<void(std::size_t, ComputedRun)>& done) = 0;
  // The processes that simulate (this one included), each on `jobs` threads.
  virtual int processes() const = 0;
  // How long a run may take on another process before the pool counts it lost.
  virtual void set_run_time_limit(double /*seconds*/) {}
};
// The process's pool, chosen once by the CLI (nullptr: this process's threads).
void set_run_pool(RunPool* pool);
// How many runs run_all simulates at once with `jobs` threads a process (times the pool's
// processes): what a caller fills when it batches its runs.
std::size_t run_slots(int jobs);
// The pool's per-run time limit (--run-time-limit, a job's run_time_limit_s); without a
// pool, nothing: a thread's run cannot be lost.
void set_run_time_limit(double seconds);

// Runs every run and returns their outcomes in the list's order. A run that throws gets
// the status "error" and the reason (and, writing files, a summary.json saying so), but
// an in-memory run out of memory (std::bad_alloc) throws: for an objective it is the
// machine's limit, not the point's. Throws on a result file that cannot be written, and
// Interrupted once a signal asked to stop (optim/run/interrupt.h).
std::vector<RunOutcome> run_all(const std::vector<RunSpec>& runs, const RunnerOptions& options);

// Calls work(i) for every i in [0, count), on up to `jobs` threads (this one included).
void parallel_for(std::size_t count, int jobs, const std::function<void(std::size_t)>& work);

// JSON text as every result file has it: indented, invalid UTF-8 replaced, a final newline.
std::string dump(const nlohmann::json& j);

}  // namespace wormtune
