// The drawn runs of a tuning job as files, so that every pipe a controller was tuned,
// validated or checked on can be looked at and run on its own. Written at the job's start,
// for every random scenario (optim/tune/distribution.h) of each set of runs:
//
//   draws/<run>.yaml              a tuning run's full config at the start point
//   draws/<set>/<run>.yaml        the same for the set's runs: validation, fresh_seeds (the
//                                 robustness stage's held-out draws), held_out (its scenarios)
//   draws/draws.csv               one row per drawn run: set, run, file, scenario, seed, the
//                                 pipe (length, radius, the narrowest narrowing, every feature
//                                 as start+length@radius), friction, body and start
//   draws/profiles.csv            set, draw, x_m, radius_m: each profile, every 5 mm along its
//                                 features and at their ends (straight between), which
//                                 scripts/plot_tune.py draws as draws.png
//
// `wormtune simulate draws/fresh_seeds/pipes_seed2001.yaml` runs one.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "optim/tune/objective.h"

namespace wormtune {

struct DrawnSet {
  std::string name;           // "tuning" (its files directly in draws/), "validation", ...
  const Objective* objective;
};

// Writes the files above for the sets' random scenarios at the parameters' values `start`;
// nothing if no set has a random scenario. A draw that names the `base`'s gait or playback
// tables names the copies in `out` (lib/io/results.h companion_files).
void write_draws(const std::filesystem::path& out, std::span<const DrawnSet> sets, std::span<const double> start,
                 const Config& base);

}  // namespace wormtune
