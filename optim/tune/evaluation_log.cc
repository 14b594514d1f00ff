#include "optim/tune/evaluation_log.h"

#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

#include "io/checksum.h"
#include "io/output_lock.h"
#include "io/results.h"
#include "optim/run/yaml_reader.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

std::string cell(const std::optional<double>& x) { return x ? shortest(*x) : ""; }

// The cells of one CSV line (quotes as quoted() writes them).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells(1);
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

// "column 23 is 'x', this job's is 'y'": where a log's header departs from the job's.
std::string first_difference(const std::vector<std::string>& found, const std::vector<std::string>& wanted) {
  for (std::size_t i = 0; i < std::max(found.size(), wanted.size()); ++i) {
    const std::string f = i < found.size() ? "'" + found[i] + "'" : "missing";
    const std::string w = i < wanted.size() ? "'" + wanted[i] + "'" : "none";
    if (f != w) return "column " + std::to_string(i + 1) + " is " + f + ", this job's is " + w;
  }
  return "the same columns";
}

struct BadRow {};

// Every logged number is finite: an objective, a metric or a coordinate that is not (an
// edited cell, "nan" or "inf") is not an answer to believe.
double to_double(const std::string& text) {
  double x = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || !std::isfinite(x)) throw BadRow{};
  return x;
}

// A row's text with its checksum as the last cell, of everything before it: whatever the
// columns, an edited, truncated or spliced row fails it.
std::string sealed(const std::string& row) { return row + ',' + checksum(row) + '\n'; }

// The row before its checksum cell, if the checksum is right.
std::optional<std::string> unsealed(const std::string& line) {
  const auto comma = line.rfind(',');
  if (comma == std::string::npos) return std::nullopt;
  std::string row = line.substr(0, comma);
  if (line.compare(comma + 1, std::string::npos, checksum(row)) != 0) return std::nullopt;
  return row;
}

// "rows 3..5", "row 3"
std::string rows_named(std::size_t first, std::size_t last) {
  return first == last ? "row " + std::to_string(first) : "rows " + std::to_string(first) + ".." + std::to_string(last);
}

std::optional<double> to_optional(const std::string& text) {
  if (text.empty()) return std::nullopt;
  return to_double(text);
}

}  // namespace

std::string quoted(const std::string& text) {
  std::string q = "\"";
  for (char c : text) {
    if (c == '"') q += "\"\"";
    else q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return q + "\"";
}

std::string EvaluationLog::header() const {
  const ObjectiveSpec& spec = objective_.spec();
  std::string h = "index,stage,status,feasible,objective";
  for (const Parameter& p : spec.parameters) h += "," + p.key;
  for (const std::string& c : objective_.constraint_names()) h += "," + c;
  for (const Scenario& s : spec.scenarios) {
    for (const char* column : {"value", "value_sd", "ok", "runs", "progress"}) h += "," + s.name + "." + column;
    for (std::size_t m = 0; m < kMetricCount; ++m) {
      const std::string name = s.name + "." + to_string(static_cast<Metric>(m));
      h += "," + name + "," + name + "_sd";
    }
  }
  h += ",reason";
  for (const Parameter& p : spec.parameters) h += ",u." + p.key;
  return h + ",checksum";
}

std::string EvaluationLog::row_text(const LoggedEvaluation& row) const {
  const Evaluation& e = row.evaluation;
  std::string r = std::to_string(row.index);
  const auto add = [&r](const std::string& cell_text) {
    r += ',';
    r += cell_text;
  };
  add(row.stage);
  add(e.status);
  add(feasible(e) ? "1" : "0");  // derived: ok and every constraint met
  add(shortest(e.objective));
  for (double v : e.values) add(shortest(v));
  for (double g : e.constraints) add(shortest(g));
  for (const ScenarioResult& s : e.scenarios) {
    add(cell(s.value));
    add(cell(s.value_sd));
    add(std::to_string(s.ok));
    add(std::to_string(s.runs));
    add(shortest(s.progress));
    for (const Stat& m : s.metrics) {
      add(cell(m.mean));
      add(cell(m.sd));
    }
  }
  add(quoted(e.reason));
  for (double u : e.u) add(shortest(u));
  return sealed(r);
}

LoggedEvaluation EvaluationLog::parse_row(const std::vector<std::string>& cells) const {
  const ObjectiveSpec& spec = objective_.spec();
  const std::size_t n = spec.parameters.size(), nc = objective_.constraint_names().size();
  const std::size_t per_scenario = 5 + 2 * kMetricCount;
  if (cells.size() != 5 + n + nc + spec.scenarios.size() * per_scenario + 1 + n) throw BadRow{};
  LoggedEvaluation row;
  std::size_t i = 0;
  const double index = to_double(cells[i++]);
  if (index < 0 || index > 1e15 || index != std::floor(index)) throw BadRow{};
  row.index = static_cast<std::size_t>(index);
  row.stage = cells[i++];
  Evaluation& e = row.evaluation;
  e.status = cells[i++];
  const std::string feasible_cell = cells[i++];  // derived from the others: checked below
  e.objective = to_double(cells[i++]);
  for (std::size_t k = 0; k < n; ++k) e.values.push_back(to_double(cells[i++]));
  for (std::size_t k = 0; k < nc; ++k) e.constraints.push_back(to_double(cells[i++]));
  for (const Scenario& s : spec.scenarios) {
    ScenarioResult r;
    r.name = s.name;
    r.value = to_optional(cells[i++]);
    r.value_sd = to_optional(cells[i++]);
    r.ok = static_cast<int>(to_double(cells[i++]));
    r.runs = static_cast<int>(to_double(cells[i++]));
    r.progress = to_double(cells[i++]);
    for (std::size_t m = 0; m < kMetricCount; ++m) {
      Stat st;
      st.mean = to_optional(cells[i++]);
      st.sd = to_optional(cells[i++]);
      r.metrics.push_back(st);
    }
    e.scenarios.push_back(std::move(r));
  }
  e.reason = cells[i++];
  for (std::size_t k = 0; k < n; ++k) e.u.push_back(to_double(cells[i++]));
  if (feasible_cell != (feasible(e) ? "1" : "0")) throw BadRow{};
  return row;
}

EvaluationLog::EvaluationLog(const std::filesystem::path& file, const Objective& objective)
    : objective_(objective), file_(file) {
  const std::string name = file.filename().string();
  std::string kept, rejected;  // whole rows that pass, and those that do not
  bool torn = false;
  if (auto text = read_text(file); text && !text->empty()) {
    std::vector<std::string> lines;
    for (std::size_t begin = 0; begin < text->size();) {
      const auto end = text->find('\n', begin);
      if (end == std::string::npos) {
        torn = true;  // a kill mid-write: cut off
        break;
      }
      lines.push_back(text->substr(begin, end - begin));
      if (!lines.back().empty() && lines.back().back() == '\r') lines.back().pop_back();  // a CRLF file
      begin = end + 1;
    }
    if (lines.empty() || lines.front() != header()) {
      const std::string found = lines.empty() ? std::string() : lines.front();
      throw ConfigError(file.string() + ": its columns are not this job's (" + first_difference(split(found), split(header())) +
                        "; another job's, or one written by a wormtune with other columns); use another --out");
    }
    for (std::size_t l = 1; l < lines.size(); ++l) {
      const std::string at = name + " line " + std::to_string(l + 1);
      const auto row_text = unsealed(lines[l]);
      std::optional<LoggedEvaluation> row;
      try {
        if (row_text) row = parse_row(split(*row_text));
      } catch (const BadRow&) {
        notes_.push_back(at + ": a cell that is not a finite number or not of its column; its point is computed again");
      }
      if (!row_text) notes_.push_back(at + ": fails its checksum (edited or damaged); its point is computed again");
      if (row && !rows_.empty() && row->index <= rows_.back().index) {
        notes_.push_back(at + ": repeats index " + std::to_string(row->index) + "; its point is computed again");
        row.reset();
      }
      if (!row) {
        rejected += lines[l] + '\n';
        continue;
      }
      const std::size_t expected = rows_.empty() ? 0 : rows_.back().index + 1;
      if (row->index > expected) {
        notes_.push_back(name + ": " + rows_named(expected, row->index - 1) +
                         " missing (deleted?); the rows after are kept, the missing points computed again if asked");
      }
      kept += lines[l] + '\n';
      rows_.push_back(std::move(*row));
    }
  }
  // The log holds only rows that pass (rejected ones are kept beside it, for the record).
  if (!rejected.empty()) {
    const auto copy = file.parent_path() / (file.stem().string() + ".rejected.csv");
    write_atomic(copy, read_text(copy).value_or(header() + "\n") + rejected);
    notes_.push_back(name + ": the rows it refused are in " + copy.filename().string());
  }
  if (!rejected.empty() || torn || rows_.empty()) write_atomic(file, header() + "\n" + kept);
  out_ = std::fopen(file.c_str(), "ab");
  if (out_ == nullptr) {
    throw std::system_error(errno, std::generic_category(), "cannot open " + file.string());
  }
}

EvaluationLog::~EvaluationLog() {
  if (out_ != nullptr) std::fclose(out_);
}

std::size_t EvaluationLog::next_index() const { return rows_.empty() ? 0 : rows_.back().index + 1; }

void EvaluationLog::append(const LoggedEvaluation& row) {
  // A log deleted under a running job (its directory removed) would take rows nowhere; one
  // whose directory was moved, away from the job's other results.
  struct stat st {};
  if (::fstat(::fileno(out_), &st) != 0 || st.st_nlink == 0) {
    throw std::runtime_error(file_.string() + " was deleted while the job ran; its rows since are lost");
  }
  check_output_dir_kept(file_);
  const auto at = std::lower_bound(rows_.begin(), rows_.end(), row.index,
                                   [](const LoggedEvaluation& r, std::size_t index) { return r.index < index; });
  if (at != rows_.end() && at->index == row.index) return;  // on disk already (a resumed log's row)
  if (at != rows_.end()) {
    // It fills a gap: the whole log again, in index order, in one atomic write, so that no
    // row on disk is ever dropped, even for a moment.
    rows_.insert(at, row);
    std::string text = header() + "\n";
    for (const LoggedEvaluation& r : rows_) text += row_text(r);
    std::fclose(out_);
    out_ = nullptr;
    write_atomic(file_, text);
    out_ = std::fopen(file_.c_str(), "ab");
    if (out_ == nullptr) throw std::system_error(errno, std::generic_category(), "cannot open " + file_.string());
    return;
  }
  const std::string text = row_text(row);
  if (std::fwrite(text.data(), 1, text.size(), out_) != text.size() || std::fflush(out_) != 0) {
    throw std::system_error(errno, std::generic_category(), "cannot append to " + file_.string());
  }
  rows_.push_back(row);
}

}  // namespace wormtune
