// Runs one of scripts/plot_*.py on a result directory with Debian's Python. Plots are a
// convenience: without Python or matplotlib the results stand, so a failure only warns.
#pragma once

#include <string>

namespace wormtune::cli {

// `script` relative to the repository root (wormtune runs from there), e.g.
// "scripts/plot_gait.py"; `dir` the result directory it reads and draws into.
void run_plot_script(const char* script, const std::string& dir);

}  // namespace wormtune::cli
