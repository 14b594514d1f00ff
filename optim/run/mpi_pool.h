// The MPI backend of the shared runner (a RunPool, optim/run/runner.h). Under mpirun or
// srun, rank 0 runs the command as it runs alone and writes every file; the other ranks
// only simulate: they take batches of runs from rank 0 (handed out as ranks fall idle,
// several short runs per message), simulate each with compute_run on --jobs threads and
// send back its summary and, for a file-writing run, its result files' contents (in
// several messages if they outgrow one: optim/run/pool_reply.h). Rank 0 simulates on its
// own --jobs threads too, once every other rank has its first batch, and run_all places
// every result by its index, so every output is bit-identical to the one-process run at
// any rank count.
//
// Faults: a run past the time limit on any rank (abandoned: every rank keeps the limit per
// run), or a batch that does not come back within its runs' limits and a few seconds (a
// rank died, hung or lost its node), ends the job with an error naming the rank and the
// runs (by their point, where a tuning's or a sweep's titles repeat); rank 0 has kept every
// finished result (a plan's runs, a tuning's or a sweep's points), so the same command resumes.
//
// Signals (optim/run/interrupt.h): a SIGINT or SIGTERM on any rank stops the job as on the
// threads: no new batch goes out, every rank abandons its running runs and sends back its
// finished ones, and compute throws Interrupted once every batch is back; the session then
// ends cleanly (rank 0 exits 130), and the same command resumes.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace wormtune {

class MpiSession {
 public:
  // Starts MPI if the environment says mpirun or srun started this process (and MPI was
  // built in); otherwise does nothing and the runner keeps its threads. On rank 0 with
  // other ranks, sets the runner's pool.
  MpiSession(int& argc, char**& argv);
  // Rank 0: stops the workers and finalizes MPI, or aborts the job after a fault (a hung
  // rank would never stop).
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const;  // 0 without MPI
  int size() const;  // 1 without MPI
  // A rank other than 0: it serves rank 0 (serve()) instead of running the command.
  bool worker() const { return rank() > 0; }
  // A worker's loop: simulates what rank 0 sends until it says stop; the exit code. It
  // catches SIGINT and SIGTERM (mpirun and Slurm signal every rank).
  int serve();

  class State;

 private:
  std::unique_ptr<State> state_;
};

// A fault that ended an MPI job (compute's faults above); rank 0 has already printed its
// error, so the CLI only exits 1.
struct MpiFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "MPI (Open MPI v4.1.4)", as `wormtune --version` reports it.
std::string mpi_library_version();

}  // namespace wormtune
