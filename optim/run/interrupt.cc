#include "optim/run/interrupt.h"

#include <csignal>

namespace wormtune {
namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};  // the last one caught
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "set from a signal handler");

extern "C" void on_signal(int signal) {
  g_signal.store(signal);
  g_interrupted.store(true);
}

}  // namespace

void catch_interrupts() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

void release_interrupts() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (g_interrupted.load() && g_signal.load() != 0) std::raise(g_signal.load());
}

std::atomic<bool>& interrupt_flag() { return g_interrupted; }

void stop_if_interrupted() {
  if (g_interrupted.load()) throw Interrupted();
}

}  // namespace wormtune
