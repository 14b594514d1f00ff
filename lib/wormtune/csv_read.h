// A strict reader of the small numeric CSV files a config names (playback tables, gaits):
// a header row, then rows of finite numbers. A problem is a ConfigError at the CSV's line,
// under the config key that names the file.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace wormtune {

// A CSV of numbers under a header row, with each row's line in the file.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<int> lines;
};

// What an error in such a file adds: which key named it, where.
std::string named_by(const std::string& key, const std::string& named_at);

// Reads `path` strictly: a header, then rows of as many finite numbers (blank lines and a
// trailing '\r' aside). `header_problem` returns why a header is not the expected one, or "".
Csv read_csv(const std::filesystem::path& path, const std::string& named_at, const std::string& key,
             const std::function<std::string(const std::vector<std::string>&)>& header_problem);

// "F1_N", ..., "Fn_N" style names, `first` the first index.
std::vector<std::string> csv_names(const std::string& prefix, int first, int last, const std::string& unit);
std::string csv_joined(const std::vector<std::string>& cells);

}  // namespace wormtune
