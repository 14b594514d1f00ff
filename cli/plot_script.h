// Runs one of the plot scripts (scripts/plot_*.py) on a command's output directory. Plots
// are a convenience: without Python or matplotlib the results stand, so a missing or
// failing script only warns.
#pragma once

#include <string>

namespace wormtune::cli {

// /usr/bin/python3 <script> `dir` (the scripts read what the command wrote into dir and
// draw into it). `name` is the script's file name, looked up beside an installed wormtune
// (<prefix>/share/wormtune/scripts/), else in the source tree's scripts/ it was built from,
// so that it does not matter where wormtune runs from.
void run_plot_script(const std::string& name, const std::string& dir);

}  // namespace wormtune::cli
