// The reproduction of the paper's controller comparison (Daltorio et al. 2013, Table 3;
// MODEL.md section 6). A plan names the controllers to compare and the pipes to run them
// in; a stochastic controller (the SHC networks carry noise) runs once per seed.
// reproduce() runs the plan on a few threads, writes each run's result files and then
// comparison.json and comparison.md, which put the metrics beside the paper's.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/run.h"

namespace wormtune {

// One controller of the comparison.
struct PlanEntry {
  std::string name;             // letters, digits, '_' and '-': a table column, a directory prefix
  std::string label;            // a description for tables and plots, or ""
  std::string paper;            // the paper's Table 3 column it stands for: "A", "C" or ""
  ControllerConfig controller;  // the base config's controller with the entry's overrides
  std::vector<std::string> pipes;  // the pipe presets it runs in (paper_narrowing, straight)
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
  std::string origin = "the built-in plan";  // its file, for the messages of expand()
};

// The paper's comparison: A (eq. 6), A with C's force range, B and C over seeds 1-20
// (start offsets of 0.1 um), each in the paper's narrowing pipe and in the straight pipe.
// configs/paper_reproduce.yaml is the same plan as a file.
Plan default_plan();

// A plan file: a map with the keys
//   base:  a config (the keys of configs/*.yaml) except pipe; its controller section, if
//          any, is the starting point of every entry's controller
//   seeds: a list of distinct non-negative integers (default: [1])
//   start_offset_m: Plan::start_offset_m, in [0, 0.001] (default: 0)
//   runs:  a list of entries, each a map with name (required), label (default: none),
//          paper (A or C; default: none), controller (a map of controller keys that
//          override the base's) and pipes (default: [paper_narrowing, straight])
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
struct PlannedRun {
  std::string name;                   // its directory under the output: "C_seed2_narrowing"
  std::string title;                  // for progress lines: "C seed 2 narrowing"
  std::size_t entry = 0;              // index into Plan::entries
  std::string pipe;                   // the pipe preset
  std::optional<std::uint64_t> seed;  // set for an entry that runs once per seed
  Config config;                      // resolved; output.dir is out/name
};

// Every entry in each of its pipes, once per seed if runs_per_seed, in plan order.
std::vector<PlannedRun> expand(const Plan& plan, const std::filesystem::path& out);

// What a run left: the content of its summary.json.
struct RunOutcome {
  nlohmann::json summary;
  bool skipped = false;  // it had run before with the same resolved config: not rerun
  bool ok() const;       // its status is "ok"
};

struct ReproduceOptions {
  std::filesystem::path out = "results/reproduce";
  int jobs = 1;  // runs at once
  // Called as each run finishes or is skipped, one call at a time; done counts the runs
  // finished so far, this one included.
  std::function<void(const PlannedRun& run, const RunOutcome& outcome, std::size_t done,
                     std::size_t total)>
      progress;
  // One run's simulation; empty: wormtune::simulate. A test stands in one that throws, as
  // a run that cannot get its memory would, to see it recorded and retried.
  std::function<Run(const Config&)> simulate;
};

struct Reproduction {
  std::vector<PlannedRun> runs;
  std::vector<RunOutcome> outcomes;  // one per run, in the same order
  nlohmann::json comparison;         // comparison.json
  bool all_ok() const;
};

// Runs the plan (each run is a pure function of its config, so the results do not depend
// on options.jobs), writes out/<run>/ with write_results for each run, then
// out/comparison.json and out/comparison.md. A run that throws (e.g. out of memory) gets
// a summary.json with status "error" and the reason. Throws on an output file that cannot
// be written.
Reproduction reproduce(const Plan& plan, const ReproduceOptions& options);

// The comparison with the paper's Table 3, from the runs' summaries. For each quantity
// and entry: mean, sample sd, n and the values over the entry's ok runs; the paper's
// values; the ratios of the paper's C to A entries; the differences of the paper's C
// entries to every other entry, with their standard errors. Also an index of the runs
// and entries (the plot script reads it).
nlohmann::json compare(const Plan& plan, const std::vector<PlannedRun>& runs,
                       const std::vector<RunOutcome>& outcomes);
// The comparison's tables as Markdown (comparison.md has them, and the CLI prints them).
std::string comparison_tables(const nlohmann::json& comparison);
// comparison.md: the tables, then the hand-written explanation of the differences.
std::string comparison_markdown(const nlohmann::json& comparison);

}  // namespace wormtune
