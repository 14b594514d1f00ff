// Preloaded into wormtune (LD_PRELOAD) by expect_interrupts.sh: SIGTERM from a shared
// library's static constructor, before main, as a signal that comes while the libraries'
// constructors run (libpagmo's take tens of ms) would.
#include <csignal>

namespace {
[[gnu::constructor]] void raise_sigterm() { std::raise(SIGTERM); }
}  // namespace
