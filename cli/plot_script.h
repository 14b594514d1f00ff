// Running a matplotlib script of scripts/ on an output directory. Plots are a convenience:
// without Python or matplotlib the results stand, so a failure only warns.
#pragma once

#include <string>

namespace wormtune::cli {

// Runs /usr/bin/python3 `script` `dir` (script relative to the repository root, where
// wormtune is run from); warns on stderr if Python, the script or the plot is missing.
void run_plot_script(const std::string& script, const std::string& dir);

}  // namespace wormtune::cli
