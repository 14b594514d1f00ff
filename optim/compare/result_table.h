// The side-by-side table of `wormtune compare`: whatever the other commands wrote, read
// back and put in the same columns. A directory is recognised by its files:
//   summary.json     a run of `simulate` (or any run directory): one row
//   comparison.json  a `reproduce` output: one row per entry and pipe, means over its runs
//   tune.json        a `tune` output: the start and the best point, a row per scenario
//   fit.json         a `fit-sine` output: its runs (runs/), a row per controller and pipe
//   gait.json        a `gait` output: the optimum, and its open-loop replay (replay/)
//   pareto.json      a `gait` sweep: each point's optimum and replay
//   sweep.json       a `sweep` (design map): its best few points (or all), a row per scenario
// Each row's figures are means over the runs that finished (status ok).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wormtune {

struct ResultRow {
  std::string name;    // what is compared: "C, paper_narrowing", a run directory's name
  std::string kind;    // what wrote it: "simulate", "reproduce", ...
  std::string source;  // the directory it was read from
  std::size_t runs = 0, ok_runs = 0;             // runs it stands for, and those that finished
  std::optional<double> speed_mps;               // summary.json speed_mps
  std::optional<double> speed_sd_mps;            // its sd over the runs (seeds); null for one run
  std::optional<double> slip_per_m_J_per_m;      // slip_loss_J / distance_m (null without progress)
  std::optional<double> slip_per_m_sd_J_per_m;   // its sd over the runs
  std::optional<double> cot_steady_J_per_kg_m;   // cot_steady_J_per_kg_m
  std::optional<double> positive_work_per_m_J_per_m;  // actuator_positive_work_J / distance_m
  std::optional<double> peak_normal_N;           // max_normal_force_N
  // Runs that got past the pipe's last narrowing, of those in a pipe with one (null: none).
  std::optional<std::size_t> passed, in_narrowing_pipe;
};

// The rows `dir` stands for; of a sweep, its `sweep_best` best points (0: every point, in
// the design's order). Throws ConfigError naming `dir` when it holds none of the files
// above or one of them cannot be read.
std::vector<ResultRow> read_result_rows(const std::filesystem::path& dir, std::size_t sweep_best = 3);

// A row from run summaries (summary.json contents), means over the ok ones.
ResultRow summarize_runs(std::string name, std::string kind, std::string source,
                         const std::vector<nlohmann::json>& summaries);

nlohmann::json to_json(const ResultRow& row);
// The rows as a Markdown table, one line per row, in the order given.
std::string result_table_markdown(const std::vector<ResultRow>& rows);
// What each kind of row in `rows` stands for, and what n/a means: the notes under the table.
std::string result_table_notes(const std::vector<ResultRow>& rows);

}  // namespace wormtune
