// Force traces from a Run or from a run directory's CSV files (force_trace.h).
#include "optim/fit/force_trace.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

#include "io/results.h"
#include "optim/run/yaml_reader.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace fs = std::filesystem;
using Kind = FitInputError::Kind;

namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> cells;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma - start));
    if (comma == std::string_view::npos) return cells;
    start = comma + 1;
  }
}

// A run directory's file, before it is opened (a FIFO would block the read): a regular file
// of any size (the run wrote it).
void check_regular(const fs::path& file) {
  if (const std::string problem = input_problem(file, kAnySize); !problem.empty())
    throw FitInputError(Kind::not_a_run, file.string() + ": cannot read it: " + problem);
}

// t_s and F1_N..F{n}_N of a CSV file with a header row; rows before the first tick dropped.
ForceTrace read_csv(const fs::path& file, int segments, double control_dt) {
  check_regular(file);
  std::ifstream in(file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::istringstream lines(text);
  std::string header;
  std::getline(lines, header);
  if (!header.empty() && header.back() == '\r') header.pop_back();  // a CRLF file
  const std::vector<std::string_view> names = split(header);
  std::vector<std::string> wanted = {"t_s"};
  for (int i = 1; i <= segments; ++i) wanted.push_back("F" + std::to_string(i) + "_N");
  std::vector<std::size_t> column;
  for (const std::string& name : wanted) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
      throw FitInputError(Kind::missing_column, file.string() + ": no column '" + name + "' (the forces of " +
                                                    std::to_string(segments) + " segments need t_s and F1_N..F" +
                                                    std::to_string(segments) + "_N)");
    column.push_back(static_cast<std::size_t>(it - names.begin()));
  }
  ForceTrace trace;
  trace.origin = file.string();
  trace.F.resize(segments);
  std::string line;
  double last_t = -std::numeric_limits<double>::infinity();
  for (long row = 2; std::getline(lines, line); ++row) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string_view> cells = split(line);
    std::vector<double> v(column.size());
    for (std::size_t c = 0; c < column.size(); ++c) {
      const std::string_view cell = column[c] < cells.size() ? cells[column[c]] : std::string_view();
      const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v[c]);
      if (ec != std::errc{} || end != cell.data() + cell.size() || !std::isfinite(v[c]))
        throw FitInputError(Kind::non_finite, file.string() + ": line " + std::to_string(row) + ", column " +
                                                  wanted[c] + ": '" + std::string(cell) + "' is not a finite number");
    }
    // Swapped blocks or a repeated row would give a fit of another signal.
    if (!(v[0] > last_t))
      throw FitInputError(Kind::bad_time, file.string() + ": line " + std::to_string(row) + ": t_s = " +
                                              std::string(cells[column[0]]) + " s does not increase on the line before's");
    last_t = v[0];
    if (v[0] < control_dt * (1 - 1e-9)) continue;  // before the first tick: no force set yet
    trace.t.push_back(v[0] - control_dt);
    for (int i = 0; i < segments; ++i) trace.F[i].push_back(v[i + 1]);
  }
  return trace;
}

bool has_column(const fs::path& file, const std::string& name) {
  check_regular(file);
  std::ifstream in(file);
  std::string header;
  std::getline(in, header);
  if (!header.empty() && header.back() == '\r') header.pop_back();
  const auto names = split(header);
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

void check_segment(int segment, int segments) {
  if (segment < 1 || segment > segments)
    throw FitInputError(Kind::bad_option, "segment " + std::to_string(segment) + " is not one of the body's 1.." +
                                              std::to_string(segments) + " (numbered from the tail)");
}

TraceView ForceTrace::window(int segment, double t0, double t1) const {
  check_segment(segment, segments());
  const auto first = std::lower_bound(t.begin(), t.end(), t0);
  const auto last = std::upper_bound(t.begin(), t.end(), t1);
  const auto i0 = static_cast<std::size_t>(first - t.begin());
  const auto count = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, last - first));
  return {std::span<const double>(t).subspan(i0, count), std::span<const double>(F[segment - 1]).subspan(i0, count)};
}

ForceTrace force_trace(const Run& run, const Config& config) {
  const int n = run.ticks.segments;
  ForceTrace trace;
  trace.origin = "the simulated run";
  trace.F.resize(n);
  for (std::size_t k = 0; k < run.ticks.t.size(); ++k) {
    trace.t.push_back(run.ticks.t[k] - config.sim.control_dt_s);
    for (int i = 0; i < n; ++i) trace.F[i].push_back(run.ticks.force[k * n + i]);
  }
  return trace;
}

RunDirectory read_run_directory(const fs::path& dir) {
  const fs::path resolved = dir / "config.resolved.yaml";
  if (!fs::is_directory(dir) || !fs::exists(resolved))
    throw FitInputError(Kind::not_a_run, "'" + dir.string() +
                                             "' is not a run directory: it has no config.resolved.yaml (give a "
                                             "config file, or a directory 'wormtune simulate' wrote)");
  // A run's forces are read only as they were written.
  if (fs::exists(dir / "summary.json")) check_regular(dir / "summary.json");
  if (const auto text = read_text(dir / "summary.json")) {
    const nlohmann::json summary = nlohmann::json::parse(*text, nullptr, false);
    if (summary.contains("files"))
      if (const auto changed = check_result_files(dir, summary))
        throw FitInputError(Kind::not_a_run, "'" + dir.string() + "': " + *changed + "; run it again");
  }
  RunDirectory out{load_config(resolved), {}};
  const int n = out.config.body.segments;
  const fs::path series = dir / "series.csv", trace = dir / "controller_trace.csv";
  if (fs::exists(series)) {
    out.trace = read_csv(series, n, out.config.sim.control_dt_s);
  } else if (fs::exists(trace) && has_column(trace, "F1_N")) {
    out.trace = read_csv(trace, n, out.config.sim.control_dt_s);
  } else {
    throw FitInputError(Kind::not_a_run, "'" + dir.string() +
                                             "' holds no forces: neither series.csv nor a controller_trace.csv with "
                                             "F{i}_N columns");
  }
  return out;
}

std::array<double, 2> default_window(const ForceTrace& trace, int segment, double ramp_s) {
  const double end = trace.t.empty() ? 0.0 : trace.t.back();
  const double f = estimate_frequency(trace.window(segment, ramp_s, end));
  return {ramp_s + 2.0 / f, end};
}

}  // namespace wormtune
