#include "optim/tune/evaluation_log.h"


#include <charconv>
#include <system_error>

#include "optim/run/yaml_reader.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

std::string cell(const std::optional<double>& x) { return x ? shortest(*x) : ""; }

std::string quoted(const std::string& text) {
  std::string q = "\"";
  for (char c : text) {
    if (c == '"') q += "\"\"";
    else q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return q + "\"";
}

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

double to_double(const std::string& text) {
  double x = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) throw BadRow{};
  return x;
}

std::optional<double> to_optional(const std::string& text) {
  if (text.empty()) return std::nullopt;
  return to_double(text);
}

}  // namespace

std::string EvaluationLog::header() const {
  const ObjectiveSpec& spec = objective_.spec();
  std::string h = "index,stage,status,objective";
  for (const Parameter& p : spec.parameters) h += "," + p.key;
  for (const std::string& c : objective_.constraint_names()) h += "," + c;
  for (const Scenario& s : spec.scenarios) {
    for (const char* column : {"value", "value_sd", "ok", "runs", "progress"}) h += "," + s.name + "." + column;
    for (std::size_t m = 0; m < kMetricCount; ++m) {
      const std::string name = s.name + "." + to_string(static_cast<Metric>(m));
      h += "," + name + "," + name + "_sd";
    }
  }
  h += ",wall_time_s,reason";
  for (const Parameter& p : spec.parameters) h += ",u." + p.key;
  return h;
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
  add(shortest(e.wall_time_s));
  add(quoted(e.reason));
  for (double u : e.u) add(shortest(u));
  r += '\n';
  return r;
}

LoggedEvaluation EvaluationLog::parse_row(const std::vector<std::string>& cells) const {
  const ObjectiveSpec& spec = objective_.spec();
  const std::size_t n = spec.parameters.size(), nc = objective_.constraint_names().size();
  const std::size_t per_scenario = 5 + 2 * kMetricCount;
  if (cells.size() != 4 + n + nc + spec.scenarios.size() * per_scenario + 2 + n) throw BadRow{};
  LoggedEvaluation row;
  std::size_t i = 0;
  row.index = static_cast<std::size_t>(to_double(cells[i++]));
  row.stage = cells[i++];
  Evaluation& e = row.evaluation;
  e.status = cells[i++];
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
  e.wall_time_s = to_double(cells[i++]);
  e.reason = cells[i++];
  for (std::size_t k = 0; k < n; ++k) e.u.push_back(to_double(cells[i++]));
  return row;
}

EvaluationLog::EvaluationLog(const std::filesystem::path& file, const Objective& objective) : objective_(objective) {
  std::size_t good = 0;  // bytes of whole, readable rows
  if (const auto text = read_text(file); text && !text->empty()) {
    const auto end_of_header = text->find('\n');
    if (end_of_header == std::string::npos || text->substr(0, end_of_header) != header()) {
      throw ConfigError(file.string() + ": its columns are not this job's (" +
                        first_difference(split(text->substr(0, end_of_header)), split(header())) +
                        "; another job's, or one written by a wormtune with other columns); use another --out");
    }
    good = end_of_header + 1;
    for (std::size_t begin = good; begin < text->size();) {
      const auto end = text->find('\n', begin);
      if (end == std::string::npos) break;  // torn
      try {
        LoggedEvaluation row = parse_row(split(text->substr(begin, end - begin)));
        if (row.index != rows_.size()) break;
        rows_.push_back(std::move(row));
      } catch (const BadRow&) {
        break;
      }
      begin = good = end + 1;
    }
    std::filesystem::resize_file(file, good);
  }
  out_ = std::fopen(file.c_str(), "ab");
  if (out_ == nullptr) {
    throw std::system_error(errno, std::generic_category(), "cannot open " + file.string());
  }
  if (good == 0) {
    const std::string h = header() + "\n";
    std::fwrite(h.data(), 1, h.size(), out_);
    std::fflush(out_);
  }
}

EvaluationLog::~EvaluationLog() {
  if (out_ != nullptr) std::fclose(out_);
}

void EvaluationLog::append(const LoggedEvaluation& row) {
  const std::string text = row_text(row);
  if (std::fwrite(text.data(), 1, text.size(), out_) != text.size() || std::fflush(out_) != 0) {
    throw std::system_error(errno, std::generic_category(), "cannot append to evaluations.csv");
  }
  rows_.push_back(row);
}

}  // namespace wormtune
