// evaluations.csv, the tuning job's study: one row per distinct point evaluated, appended
// and flushed as each evaluation ends, so that a killed job loses at most the running one.
// Numbers are written shortest-exact, so that a row read back is the evaluation to the bit
// (wall times aside): a resumed job answers NLopt's points from it.
//
// Columns: index, stage, status, objective, the parameters' values by key, the constraint
// values by name, then per scenario <name>.value, .value_sd, .ok, .runs, .progress and
// every metric's mean and sd (<name>.<metric>, <name>.<metric>_sd), then reason, the unit
// coordinates u.<key>, and the row's checksum (io/checksum.h) of everything before it. An
// empty cell is a missing value. No wall times: the log is a result, the same in every
// session (tune's timing.json has the session's).
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "optim/tune/objective.h"

namespace wormtune {

// A CSV cell holding any text: in quotes, a quote doubled, a line break a space.
std::string quoted(const std::string& text);

struct LoggedEvaluation {
  std::size_t index = 0;
  std::string stage;  // "start", "global", "polish"
  Evaluation evaluation;
};

class EvaluationLog {
 public:
  // Opens `file` for appending, after reading the rows it holds. A torn last row (a kill
  // mid-write) is cut off; a row that fails its checksum, holds a value that is not a
  // finite number or repeats an index is set aside in <stem>.rejected.csv, so that its
  // point is computed again; a gap in the indices keeps the rows after it. notes() says
  // each. Throws ConfigError if its header is not this objective's.
  EvaluationLog(const std::filesystem::path& file, const Objective& objective);
  ~EvaluationLog();
  EvaluationLog(const EvaluationLog&) = delete;
  EvaluationLog& operator=(const EvaluationLog&) = delete;

  const std::vector<LoggedEvaluation>& rows() const { return rows_; }
  // What the reading found to say: rows refused and why, gaps.
  const std::vector<std::string>& notes() const { return notes_; }
  // The index for the next row: one after the last row's.
  std::size_t next_index() const;
  // Appends a row and flushes it to disk; throws if the file was deleted meanwhile.
  void append(const LoggedEvaluation& row);
  // Cuts the log to its rows before the first gap in their indices (rewritten whole) and
  // returns how many it keeps: for a log whose indices are places in a fixed order (a
  // sweep's points), whose rows after a gap are then appended again in their place, so
  // that the file stays in that order.
  std::size_t keep_until_gap();

 private:
  std::string header() const;
  std::string row_text(const LoggedEvaluation& row) const;
  LoggedEvaluation parse_row(const std::vector<std::string>& cells) const;

  const Objective& objective_;
  std::filesystem::path file_;
  std::FILE* out_ = nullptr;
  std::vector<LoggedEvaluation> rows_;
  std::vector<std::string> notes_;
};

}  // namespace wormtune
