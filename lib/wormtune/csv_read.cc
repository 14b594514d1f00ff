#include "wormtune/csv_read.h"

#include <charconv>
#include <cmath>
#include <fstream>

#include "wormtune/config_yaml.h"

namespace wormtune {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t begin = 0;
  for (auto comma = line.find(','); comma != std::string::npos; comma = line.find(',', begin)) {
    cells.push_back(line.substr(begin, comma - begin));
    begin = comma + 1;
  }
  cells.push_back(line.substr(begin));
  return cells;
}

}  // namespace

std::string named_by(const std::string& key, const std::string& named_at) {
  return " (the file " + key + " names at " + named_at + ")";
}

Csv read_csv(const fs::path& path, const std::string& named_at, const std::string& key,
             const std::function<std::string(const std::vector<std::string>&)>& check_header) {
  const std::string file = path.string(), named = named_by(key, named_at);
  if (const std::string problem = input_problem(path); !problem.empty()) {
    throw ConfigError(named_at, key, "cannot read '" + file + "': " + problem);  // before it is opened: a FIFO blocks
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(named_at, key, "cannot read '" + file + "': not readable");
  Csv csv;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto fail = [&](const std::string& problem) {
      throw ConfigError(file + ":" + std::to_string(number), key, problem + named);
    };
    std::vector<std::string> cells = split(line);
    if (csv.header.empty()) {
      csv.header = std::move(cells);
      if (const std::string problem = check_header(csv.header); !problem.empty()) fail(problem);
      continue;
    }
    if (cells.size() != csv.header.size()) {
      fail("a row of " + std::to_string(cells.size()) + " values under a header of " +
           std::to_string(csv.header.size()) + " columns");
    }
    std::vector<double> row(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string& text = cells[c];
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), row[c]);
      if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
        fail(csv.header[c] + ": '" + text + "' is not a number");
      }
      if (!std::isfinite(row[c])) fail(csv.header[c] + ": '" + text + "' is not a finite number");
    }
    csv.rows.push_back(std::move(row));
    csv.lines.push_back(number);
  }
  if (csv.header.empty()) throw ConfigError(file + ":1", key, "empty: expected a header row" + named);
  return csv;
}

std::vector<std::string> csv_names(const std::string& prefix, int first, int last, const std::string& unit) {
  std::vector<std::string> out;
  for (int i = first; i <= last; ++i) out.push_back(prefix + std::to_string(i) + unit);
  return out;
}

std::string csv_joined(const std::vector<std::string>& cells) {
  std::string s;
  for (const std::string& c : cells) {
    if (!s.empty()) s += ',';
    s += c;
  }
  return s;
}

}  // namespace wormtune
