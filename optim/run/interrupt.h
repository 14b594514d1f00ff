// SIGINT and SIGTERM as a request to stop, one mechanism for every job kind: once a job has
// called catch_interrupts(), a signal only sets a flag, and the job stops where its
// results stay whole: the runner starts no new run and abandons the running simulations
// (they write nothing, so a resume runs them again), tune stops after its running
// evaluation, gait after Ipopt's iteration. Each then throws Interrupted (tune writes its
// tune.json first), which the CLI turns into exit 130 and "run the same command again".
#pragma once

#include <atomic>
#include <stdexcept>

namespace wormtune {

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

// Installs the handlers of SIGINT and SIGTERM (again: no change).
void catch_interrupts();
// Gives SIGINT and SIGTERM their default action back and, if one came while they were
// caught, delivers it now: for a command that turns out not to stop cleanly (compare,
// bench) after main caught them from its first moment. (An MPI worker keeps them caught.)
void release_interrupts();
// Set by the handlers; a test may set and clear it.
std::atomic<bool>& interrupt_flag();
// Throws Interrupted if a signal asked to stop.
void stop_if_interrupted();

}  // namespace wormtune
