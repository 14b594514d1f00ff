#include "optim/run/interrupt.h"

#include <csignal>

namespace wormtune {
namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

extern "C" void on_signal(int) { g_interrupted.store(true); }

}  // namespace

void catch_interrupts() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

std::atomic<bool>& interrupt_flag() { return g_interrupted; }

void stop_if_interrupted() {
  if (g_interrupted.load()) throw Interrupted();
}

}  // namespace wormtune
