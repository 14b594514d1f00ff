// Closing the loop of the sine fit: the fitted controller A simulated in the pipes the
// source ran in, beside the source controller (the paper's comparison of A with the C it
// was fitted to, Table 3), as loop.json and loop.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optim/fit/force_trace.h"
#include "wormtune/config.h"

namespace wormtune {

// One run of the loop, as the runner left it.
struct LoopRun {
  nlohmann::json summary;  // its summary.json
  double force_min_N = 0;  // the actuator forces' range after the ramp, over all segments
  double force_max_N = 0;
};

// The run of `summary` whose every tick's forces are `trace` (ramp_s: controller.sine.ramp_s).
LoopRun loop_run(nlohmann::json summary, const ForceTrace& trace, double ramp_s);

// The pipes to close the loop in: the source's own, and for the paper's narrowing pipe the
// straight one too (the paper measures straight-pipe speed and COT there). Named
// "narrowing", "straight" or "source" (another profile).
struct LoopPipe {
  std::string name;
  PipeConfig pipe;
};
std::vector<LoopPipe> loop_pipes(const PipeConfig& source);

// The runs of one controller in one pipe (one per seed).
struct LoopCell {
  std::string controller;  // "source" or "fitted_sine"
  std::string pipe;
  std::vector<std::uint64_t> seeds;  // the source's seeds; the fitted sine's start-offset indices
  std::vector<LoopRun> runs;
};

// loop.json: per pipe and controller, each metric's mean, sd, n and values over the ok
// runs, and the paper's values of C and A where the paper measured them.
nlohmann::json loop_comparison(const std::vector<LoopCell>& cells, const std::string& source_controller);
// loop.md: the same as a table, with what is measured where.
std::string loop_markdown(const nlohmann::json& comparison);

}  // namespace wormtune
