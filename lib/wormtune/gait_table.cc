#include "wormtune/gait_table.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "wormtune/config_yaml.h"
#include "wormtune/csv_read.h"
#include "wormtune/number_text.h"

namespace wormtune {

namespace fs = std::filesystem;

std::vector<std::string> gait_columns(int n) {
  std::vector<std::string> columns{"t_s"};
  for (auto part : {csv_names("l", 1, n, "_m"), csv_names("x", 0, n, "_m"), csv_names("F", 1, n, "_N"),
                    csv_names("N", 1, n, "_N"), csv_names("T", 1, n, "_N"), csv_names("contact", 1, n, "")}) {
    columns.insert(columns.end(), part.begin(), part.end());
  }
  return columns;
}

namespace {

// What gait.json says of the gait beside it: its period and segment count.
struct GaitJson {
  double period_s;
  int segments;
};

GaitJson read_gait_json(const fs::path& path, const std::string& named_at, const std::string& key) {
  const std::string named = named_by(key, named_at);
  if (const std::string problem = input_problem(path); !problem.empty()) {
    throw ConfigError(named_at, key, "cannot read '" + path.string() + "': " + problem);  // before it is opened: a FIFO blocks
  }
  try {
    const YAML::Node json = YAML::LoadFile(path.string());  // JSON is YAML's flow style
    return {json["period_s"].as<double>(), json["schedule"]["segments"].as<int>()};
  } catch (const YAML::Exception& e) {
    throw ConfigError(path.string(), key,
                      "is not a gait.json of wormtune gait (needs period_s and schedule.segments): " + e.msg + named);
  }
}

}  // namespace

GaitReference read_gait_reference(const fs::path& given, double l0, double max_force_N, const std::string& named_at,
                                  const std::string& key) {
  const bool json = given.extension() == ".json";
  const fs::path path = json ? given.parent_path() / "gait.csv" : given;
  const auto header_problem = [](const std::vector<std::string>& h) -> std::string {
    const int n = (static_cast<int>(h.size()) - 2) / 6;
    if (n >= 1 && h == gait_columns(n)) return "";
    return "the header must be t_s,l1_m..ln_m,x0_m..xn_m,F1_N..Fn_N,N1_N..Nn_N,T1_N..Tn_N,contact1..contactn "
           "(a gait.csv of wormtune gait), got '" + csv_joined(h) + "'";
  };
  if (json && !fs::exists(given)) {
    throw ConfigError(named_at, key, "cannot read '" + given.string() + "': no such file");
  }
  const Csv csv = read_csv(path, named_at, key, header_problem);
  const std::string named = named_by(key, named_at), file = path.string();
  const int n = (static_cast<int>(csv.header.size()) - 2) / 6;
  const std::size_t rows = csv.rows.size();
  if (rows < 4) {
    throw ConfigError(file, key, "holds " + std::to_string(rows) + " rows: a gait needs at least 4" + named);
  }
  const double step = csv.rows[1][0];
  GaitReference g;
  g.period_s = step * static_cast<double>(rows);
  const auto at = [&](std::size_t r) { return file + ":" + std::to_string(csv.lines[r]); };
  const std::size_t l_at = 1, x_at = l_at + n, F_at = x_at + n + 1, N_at = F_at + n, T_at = N_at + n, c_at = T_at + n;
  for (std::size_t r = 0; r < rows; ++r) {
    const std::vector<double>& row = csv.rows[r];
    if (!(step > 0) || !(std::abs(row[0] - r * step) <= 1e-9 * g.period_s)) {
      throw ConfigError(at(r), key,
                        "t_s = " + shortest(row[0]) + " s, but a gait's rows are evenly spaced from 0 (row " +
                            std::to_string(r) + " at " + shortest(r * step) + " s)" + named);
    }
    for (int k = 0; k < n; ++k) {
      const std::string i = std::to_string(k + 1);
      const double l = row[l_at + k], c = row[c_at + k];
      if (!(l > 0 && l < 2 * l0)) {
        throw ConfigError(at(r), key, "l" + i + "_m = " + shortest(l) + " m is outside (0, 2 body.link_length_m)" + named);
      }
      for (std::size_t column : {F_at + k, N_at + k, T_at + k}) {
        if (!(std::abs(row[column]) <= max_force_N)) {
          throw ConfigError(at(r), key, csv.header[column] + " = " + shortest(row[column]) + " N is beyond +-" +
                                            shortest(max_force_N) + " N" + named);
        }
      }
      if (c != 0 && c != 1) throw ConfigError(at(r), key, "contact" + i + " = " + shortest(c) + " is not 0 or 1" + named);
    }
    const auto part = [&](std::size_t begin) { return std::vector<double>(row.begin() + begin, row.begin() + begin + n); };
    g.t_s.push_back(row[0]);
    g.length_m.push_back(part(l_at));
    g.x_m.emplace_back(row.begin() + x_at, row.begin() + x_at + n + 1);
    g.force_N.push_back(part(F_at));
    g.normal_N.push_back(part(N_at));
    g.tangential_N.push_back(part(T_at));
    g.contact.emplace_back(row.begin() + c_at, row.begin() + c_at + n);
  }
  for (int k = 0; k < n; ++k) {
    const std::string i = std::to_string(k + 1);
    // Periodic: the step from the last row back to the first is like the others.
    double largest = 0;
    int landings = 0;
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t next = (r + 1) % rows;
      if (next != 0) largest = std::max(largest, std::abs(g.length_m[next][k] - g.length_m[r][k]));
      landings += g.contact[next][k] && !g.contact[r][k];
    }
    const double wrap = std::abs(g.length_m[0][k] - g.length_m[rows - 1][k]);
    if (!(wrap <= 2 * largest + 1e-12 * l0)) {
      throw ConfigError(at(rows - 1), key,
                        "is not periodic: l" + i + "_m changes by " + shortest(wrap) + " m from the last row back to "
                            "the first, the other rows by at most " + shortest(largest) + " m (one period of a gait, "
                            "as wormtune gait writes it)" + named);
    }
    if (landings != 1) {
      throw ConfigError(file, key,
                        "segment " + i + " lands " + std::to_string(landings) + " times a period (contact" + i +
                            "): controller D needs each segment on the wall over one interval of the period" + named);
    }
  }
  if (json) {
    const GaitJson meta = read_gait_json(given, named_at, key);
    if (meta.segments != n || !(std::abs(meta.period_s - g.period_s) <= 1e-9 * g.period_s)) {
      throw ConfigError(given.string(), key,
                        "says " + std::to_string(meta.segments) + " segments and period_s = " + shortest(meta.period_s) +
                            " s, but the gait.csv beside it holds " + std::to_string(n) + " segments over " +
                            shortest(g.period_s) + " s" + named);
    }
  }
  // The start, laid out as PlaybackConfig::start: x, v (second order, one-sided), mode,
  // anchor, N, T.
  const std::vector<double>& r0 = csv.rows[0];
  const std::vector<double>& r1 = csv.rows[1];
  const std::vector<double>& r2 = csv.rows[2];
  std::vector<double>& s = g.start;
  for (int j = 0; j <= n; ++j) s.push_back(r0[x_at + j]);
  for (int j = 0; j <= n; ++j) s.push_back((-3 * r0[x_at + j] + 4 * r1[x_at + j] - r2[x_at + j]) / (2 * step));
  for (int k = 0; k < n; ++k) s.push_back(g.contact[0][k] ? 1.0 : 0.0);  // stick or free
  for (int k = 0; k < n; ++k) s.push_back(0.5 * (r0[x_at + k] + r0[x_at + k + 1]));
  for (int k = 0; k < n; ++k) s.push_back(g.contact[0][k] ? g.normal_N[0][k] : 0.0);
  for (int k = 0; k < n; ++k) s.push_back(g.contact[0][k] ? g.tangential_N[0][k] : 0.0);
  return g;
}

std::vector<double> gait_follower_start(const Config& config) {
  std::vector<double> s = config.controller.gait_follower.gait.start;
  if (s.empty()) return s;
  const std::size_t n = (s.size() - 2) / 6;
  const double shift = config.body.start_m;
  for (std::size_t j = 0; j <= n; ++j) s[j] += shift;
  for (std::size_t k = 0; k < n; ++k) s[2 * (n + 1) + n + k] += shift;
  return s;
}

}  // namespace wormtune
