// Plans: which controllers run in which pipes over which seeds, read from a YAML file and
// expanded into the runner's runs. `reproduce` runs a plan; a tuning job writes one
// (best_plan.yaml) that compares its start with its best.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "optim/run/runner.h"
#include "wormtune/config.h"

namespace wormtune {

// A pipe of a plan: a preset by its name, or any pipe config under a name of its own.
struct PlanPipe {
  std::string name;  // the preset's name, or the map's name: part of the run names
  PipeConfig config;
};

// The presets by name: paper_narrowing (1.6 m, 38 -> 27 mm) and straight (1.6 m, 38 mm).
PlanPipe preset_pipe(const std::string& preset);
// Both presets, the default of an entry's pipes.
std::vector<PlanPipe> default_pipes();

// A sine entry's fit to another entry's output, made before it runs (the paper's own
// pipeline, section 5.1): its amplitude, offset, clip and frequency are fitted to segment
// `segment` of the `entry`'s runs in `pipe`, pooled over the plan's seeds; its wave count
// comes from the phases of every segment of the first seed's run (sine_fit_report.h).
struct PlanFit {
  std::string entry;                     // the source: another entry, an SHC controller
  int segment = 6;                       // 1..n from the tail; the paper's 6th
  std::string pipe = "paper_narrowing";  // one of the source's pipes (PlanPipe::name)
};

// One controller of a plan.
struct PlanEntry {
  std::string name;             // letters, digits, '_' and '-': a table column, a directory prefix
  std::string label;            // a description for tables and plots, or ""
  std::string paper;            // the paper's Table 3 column it stands for: "A", "C" or ""
  ControllerConfig controller;  // the base config's controller with the entry's overrides
  std::vector<PlanPipe> pipes;  // the pipes it runs in
  // Set: a sine fitted to another entry before it runs; `controller.sine` holds the ramp
  // until reproduce() puts the fit's amplitude, offset, clip, frequency and waves in.
  std::optional<PlanFit> fit;
};

struct Plan {
  // Seeds a plan may have: each is a run per entry and pipe, a few seconds of a core.
  static constexpr std::size_t max_seeds = 10000;
  Config base;                       // every run's config but its controller, pipe and seed
  std::vector<std::uint64_t> seeds;  // a stochastic controller runs once per seed
  // The k-th seed's runs (k = 0, 1, ...) start k * start_offset_m further along the pipe,
  // and with an offset the deterministic controllers run once per seed too. The stick/slip
  // decisions amplify round-off, so a start a hair away is another realisation of the same
  // gait; the spread over them shows how far one run's figures can be trusted. 0: none.
  double start_offset_m = 0.0;
  std::vector<PlanEntry> entries;
  // Under MPI, the seconds a run may take before it is abandoned and the job ends (given:
  // it replaces --run-time-limit's default; the option overrides it). No result holds it.
  std::optional<double> run_time_limit_s;
  std::string origin = "the built-in plan";  // its file, for the messages of expand()
};

// A plan file: a map with the keys
//   base:  a config (the keys of configs/*.yaml) except pipe; its controller section, if
//          any, is the starting point of every entry's controller
//   seeds: a list of distinct non-negative integers (default: [1])
//   start_offset_m: Plan::start_offset_m, in [0, 0.001] (default: 0)
//   runs:  a list of entries, each a map with name (required), label (default: none),
//          paper (A or C; default: none), controller (a map of controller keys that
//          override the base's) and pipes (default: [paper_narrowing, straight]): each a
//          preset's name or a map of pipe keys with a name, e.g.
//          {name: deep, preset: paper_narrowing, narrowings: [{start_m: 0.7,
//          length_m: 0.316, min_radius_m: 0.024}]}; and fit (default: none), a map
//          {entry: C, segment: 6, pipe: paper_narrowing} (PlanFit; segment and pipe
//          default to these): the entry's controller must be a sine, `entry` another
//          entry with an SHC controller (not itself fitted) that runs in that pipe
//   run_time_limit_s: Plan::run_time_limit_s, in (0, 1e9] s (default: --run-time-limit's 600)
// Strict like load_config: an unknown key or a wrong value throws ConfigError naming the
// file, the line and the key.
Plan load_plan(const std::filesystem::path& file);
// The same from YAML text; `origin` names it in error messages.
Plan parse_plan(const std::string& yaml, const std::string& origin);

// Whether runs of this controller depend on the seed: the SHC networks are noise-driven.
bool is_stochastic(const ControllerConfig& controller);
// Whether an entry of this plan runs once per seed: a stochastic one, or any with an offset.
bool runs_per_seed(const Plan& plan, const PlanEntry& entry);

// One simulation of an expanded plan.
struct PlannedRun : RunSpec {
  std::size_t entry = 0;              // index into Plan::entries
  std::string pipe;                   // the pipe's name (PlanPipe::name)
  std::optional<std::uint64_t> seed;  // set for an entry that runs once per seed
};

// Every entry in each of its pipes, once per seed if runs_per_seed, in plan order; each
// run's output.dir is out/name.
std::vector<PlannedRun> expand(const Plan& plan, const std::filesystem::path& out);

}  // namespace wormtune
