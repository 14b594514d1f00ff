// A sweep job (`wormtune sweep SWEEP.yaml`): a design over config keys, each point run over
// scenarios and seeds and reduced to the metrics as a tuning job's objective reduces them.
// The format is a tuning job's (optim/tune/tune_job.h: base, parameters, scenarios, seeds,
// start_offset_m, objective, constraints; a parameter's start is unused) with `design`
// instead of algorithm, stop, polish and robustness:
//
//   design: {kind: grid, levels: 9}          9 values of every key (or [9, 5]: per key)
//   design: {kind: lhs, points: 200, seed: 1}
//   design: {kind: sobol, points: 256, seed: 1}   (seed 0: the unshifted sequence)
//
// A parameter may be an integer config key (body.segments) in a grid whose levels all fall
// on integers (n - 1 dividing upper - lower on a linear scale); a Latin hypercube or Sobol
// design over one is refused.
//
// Strict like every job: an unknown key or a wrong value throws ConfigError naming the
// file, the line and the key, before anything runs.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "optim/sweep/design.h"
#include "optim/tune/tune_job.h"

namespace wormtune {

struct SweepJob {
  TuneJob job;  // the objective's part: base, parameters (the swept keys), scenarios, seeds, ...
  Design design;
};

// `overrides` are --set "dotted.key=value" on the job's keys (design.* included).
SweepJob load_sweep_job(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
SweepJob parse_sweep_job(const std::string& yaml, const std::string& origin,
                         const std::vector<std::string>& overrides = {}, const std::filesystem::path& dir = ".");

// The resolved job (defaults included) as sweep.json's "job" and what a resumed directory
// must match.
nlohmann::json to_json(const SweepJob& sweep);

}  // namespace wormtune
