// Runs one of scripts/plot_*.py on a command's output directory. Plots are a convenience:
// without Python or matplotlib the results stand, so a missing or failing script only warns.
#pragma once

#include <string>

namespace wormtune::cli {

// /usr/bin/python3 `script` `dir` from the repository root (the scripts read what the
// command wrote into dir and draw into it).
void run_plot_script(const std::string& script, const std::string& dir);

}  // namespace wormtune::cli
