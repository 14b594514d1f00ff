// Runs a plot script of scripts/ on a result directory. Plots are a convenience: without
// Python or matplotlib the results stand, so a failure only warns.
#pragma once

#include <string>

namespace wormtune::cli {

// /usr/bin/python3 SCRIPT DIR, from the repository root (where scripts/ is).
void run_plot_script(const char* script, const std::string& dir);

}  // namespace wormtune::cli
