#include "wormtune/playback_table.h"

#include <cmath>

#include "wormtune/config_yaml.h"
#include "wormtune/csv_read.h"
#include "wormtune/number_text.h"

namespace wormtune {

namespace fs = std::filesystem;

std::vector<std::string> playback_force_columns(int n) {
  std::vector<std::string> columns = csv_names("F", 1, n, "_N");
  columns.insert(columns.begin(), "t_s");
  return columns;
}

std::vector<std::string> playback_start_columns(int n) {
  std::vector<std::string> columns;
  for (auto part : {csv_names("x", 0, n, "_m"), csv_names("v", 0, n, "_mps"), csv_names("mode", 1, n, ""),
                    csv_names("anchor", 1, n, "_m"), csv_names("N", 1, n, "_N"), csv_names("T", 1, n, "_N")}) {
    columns.insert(columns.end(), part.begin(), part.end());
  }
  return columns;
}

std::vector<std::vector<double>> read_playback_forces(const fs::path& path, double period_s, double max_force_N,
                                                      const std::string& named_at, const std::string& key) {
  const auto header_problem = [](const std::vector<std::string>& h) -> std::string {
    if (h.size() >= 2 && h == playback_force_columns(static_cast<int>(h.size()) - 1)) return "";
    return "the header must be t_s,F1_N,...,Fn_N (one force per segment), got '" + csv_joined(h) + "'";
  };
  Csv csv = read_csv(path, named_at, key, header_problem);
  const std::string named = named_by(key, named_at);
  if (csv.rows.empty()) throw ConfigError(path.string(), key, "holds no rows: a table needs at least one" + named);
  std::vector<std::vector<double>> forces;
  const double rows = static_cast<double>(csv.rows.size());
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const std::string at = path.string() + ":" + std::to_string(csv.lines[r]);
    const std::vector<double>& row = csv.rows[r];
    const double t = r * period_s / rows;
    if (period_s > 0 && std::isfinite(period_s) && !(std::abs(row[0] - t) <= 1e-9 * period_s)) {
      throw ConfigError(at, key,
                        "t_s = " + shortest(row[0]) + " s, but row " + std::to_string(r) + " of " +
                            std::to_string(csv.rows.size()) + " belongs at r period_s / rows = " + shortest(t) +
                            " s (controller.playback.period_s = " + shortest(period_s) + ")" + named);
    }
    for (std::size_t c = 1; c < row.size(); ++c) {
      if (!(std::abs(row[c]) <= max_force_N)) {
        throw ConfigError(at, key,
                          csv.header[c] + " = " + shortest(row[c]) + " N is beyond +-" + shortest(max_force_N) + " N" +
                              named);
      }
    }
    forces.emplace_back(row.begin() + 1, row.end());
  }
  return forces;
}

std::vector<double> read_playback_start(const fs::path& path, const std::string& named_at, const std::string& key) {
  const auto header_problem = [](const std::vector<std::string>& h) -> std::string {
    const int n = (static_cast<int>(h.size()) - 2) / 6;
    if (n >= 1 && h == playback_start_columns(n)) return "";
    return "the header must be x0_m..xn_m,v0_mps..vn_mps,mode1..moden,anchor1_m..anchorn_m,N1_N..Nn_N,T1_N..Tn_N "
           "for a body of n segments, got '" + csv_joined(h) + "'";
  };
  Csv csv = read_csv(path, named_at, key, header_problem);
  const std::string named = named_by(key, named_at);
  if (csv.rows.size() != 1) {
    throw ConfigError(path.string(), key,
                      "holds " + std::to_string(csv.rows.size()) + " rows: a start state is one row" + named);
  }
  const std::vector<double>& row = csv.rows.front();
  const int n = (static_cast<int>(row.size()) - 2) / 6;
  for (int i = 0; i < n; ++i) {
    const double mode = row[2 * (n + 1) + i];
    if (!(mode == std::floor(mode) && mode >= 0 && mode <= 4)) {
      throw ConfigError(path.string() + ":" + std::to_string(csv.lines.front()), key,
                        "mode" + std::to_string(i + 1) + " = " + shortest(mode) +
                            " is not a contact state (0 free, 1 stick, 2 impact, 3 sliding backward, 4 sliding "
                            "forward)" + named);
    }
  }
  return row;
}

BodyState playback_start_state(const PlaybackConfig& p) {
  const std::size_t n = (p.start.size() - 2) / 6;
  const auto part = [&](std::size_t begin, std::size_t count) {
    return std::vector<double>(p.start.begin() + begin, p.start.begin() + begin + count);
  };
  BodyState s;
  s.x = part(0, n + 1);
  s.v = part(n + 1, n + 1);
  for (double mode : part(2 * (n + 1), n)) s.mode.push_back(static_cast<ContactState>(static_cast<int>(mode)));
  s.anchor = part(2 * (n + 1) + n, n);
  s.N = part(2 * (n + 1) + 2 * n, n);
  s.T = part(2 * (n + 1) + 3 * n, n);
  return s;
}

std::vector<double> playback_start_values(const BodyState& s) {
  std::vector<double> values = s.x;
  values.insert(values.end(), s.v.begin(), s.v.end());
  for (ContactState mode : s.mode) values.push_back(static_cast<int>(mode));
  for (const auto* part : {&s.anchor, &s.N, &s.T}) values.insert(values.end(), part->begin(), part->end());
  return values;
}

}  // namespace wormtune
