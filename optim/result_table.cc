#include "optim/result_table.h"

#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <utility>

#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const json j = json::parse(in, nullptr, false);
  if (!in || j.is_discarded() || !j.is_object()) {
    throw ConfigError(file.string() + ": cannot read it as a JSON object");
  }
  return j;
}

std::optional<double> number(const json& j, const char* key) {
  const json& v = j.value(key, json());
  return v.is_number() ? std::optional<double>(v.get<double>()) : std::nullopt;
}

// Mean of the values that exist; null if none does.
class Mean {
 public:
  void add(std::optional<double> v) {
    if (!v) return;
    sum_ += *v;
    ++n_;
  }
  std::optional<double> value() const {
    return n_ > 0 ? std::optional<double>(sum_ / static_cast<double>(n_)) : std::nullopt;
  }

 private:
  double sum_ = 0;
  std::size_t n_ = 0;
};

std::optional<double> per_metre(std::optional<double> value, std::optional<double> distance) {
  if (!value || !distance || !(*distance > 0)) return std::nullopt;  // standing still has no rate
  return *value / *distance;
}

std::vector<ResultRow> reproduce_rows(const fs::path& dir, const json& comparison) {
  const json& runs = comparison.value("runs", json());
  if (!runs.is_array()) throw ConfigError((dir / "comparison.json").string() + ": no runs index");
  // Rows in the order the entries and pipes first appear in the plan's runs.
  std::vector<std::pair<std::string, std::string>> order;
  std::map<std::pair<std::string, std::string>, std::vector<json>> summaries;
  for (const json& run : runs) {
    const auto key = std::make_pair(run.value("entry", ""), run.value("pipe", ""));
    if (!summaries.contains(key)) order.push_back(key);
    summaries[key].push_back(read_json(dir / run.value("name", "") / "summary.json"));
  }
  std::vector<ResultRow> rows;
  for (const auto& key : order) {
    rows.push_back(summarize_runs(key.first + ", " + key.second, "reproduce", dir.string(), summaries[key]));
  }
  return rows;
}

std::string fixed(std::optional<double> v, double scale, int digits) {
  if (!v) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << *v * scale;
  return s.str();
}

std::string passed_cell(const ResultRow& row) {
  if (!row.in_narrowing_pipe) return "-";
  if (*row.in_narrowing_pipe == 1) return *row.passed == 1 ? "yes" : "no";
  return std::to_string(*row.passed) + " of " + std::to_string(*row.in_narrowing_pipe);
}

}  // namespace

ResultRow summarize_runs(std::string name, std::string kind, std::string source,
                         const std::vector<json>& summaries) {
  ResultRow row;
  row.name = std::move(name);
  row.kind = std::move(kind);
  row.source = std::move(source);
  Mean speed, slip, cot, work, peak;
  for (const json& s : summaries) {
    ++row.runs;
    if (s.value("status", "") != "ok") continue;
    ++row.ok_runs;
    const auto distance = number(s, "distance_m");
    speed.add(number(s, "speed_mps"));
    slip.add(per_metre(number(s, "slip_loss_J"), distance));
    cot.add(number(s, "cot_steady_J_per_kg_m"));
    work.add(per_metre(number(s, "actuator_positive_work_J"), distance));
    peak.add(number(s, "max_normal_force_N"));
    if (const json& p = s.value("passed_narrowing", json()); p.is_boolean()) {
      row.in_narrowing_pipe = row.in_narrowing_pipe.value_or(0) + 1;
      row.passed = row.passed.value_or(0) + (p.get<bool>() ? 1 : 0);
    }
  }
  row.speed_mps = speed.value();
  row.slip_per_m_J_per_m = slip.value();
  row.cot_steady_J_per_kg_m = cot.value();
  row.positive_work_per_m_J_per_m = work.value();
  row.peak_normal_N = peak.value();
  return row;
}

std::vector<ResultRow> read_result_rows(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw ConfigError(dir.string() + ": not a directory");
  if (fs::exists(dir / "comparison.json")) return reproduce_rows(dir, read_json(dir / "comparison.json"));
  if (fs::exists(dir / "summary.json")) {
    return {summarize_runs(dir.filename().string(), "simulate", dir.string(), {read_json(dir / "summary.json")})};
  }
  throw ConfigError(dir.string() +
                    ": not a result directory: it holds none of summary.json (a run) or "
                    "comparison.json (reproduce)");
}

json to_json(const ResultRow& row) {
  const auto nullable = [](const auto& v) { return v ? json(*v) : json(); };
  return {{"name", row.name},
          {"kind", row.kind},
          {"source", row.source},
          {"runs", row.runs},
          {"ok_runs", row.ok_runs},
          {"speed_mps", nullable(row.speed_mps)},
          {"slip_per_m_J_per_m", nullable(row.slip_per_m_J_per_m)},
          {"cot_steady_J_per_kg_m", nullable(row.cot_steady_J_per_kg_m)},
          {"positive_work_per_m_J_per_m", nullable(row.positive_work_per_m_J_per_m)},
          {"peak_normal_N", nullable(row.peak_normal_N)},
          {"passed_narrowing", nullable(row.passed)},
          {"in_narrowing_pipe", nullable(row.in_narrowing_pipe)}};
}

std::string result_table_markdown(const std::vector<ResultRow>& rows) {
  std::string md =
      "| result | from | runs | speed (mm/s) | slip loss (J/m) | steady COT (J/(kg m)) | "
      "positive actuator work (J/m) | peak normal force (N) | passed narrowing |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const ResultRow& r : rows) {
    const std::string runs = r.ok_runs == r.runs ? std::to_string(r.runs)
                                                 : std::to_string(r.ok_runs) + " ok of " + std::to_string(r.runs);
    md += "| " + r.name + " | " + r.kind + " | " + runs + " | " + fixed(r.speed_mps, 1e3, 0) + " | " +
          fixed(r.slip_per_m_J_per_m, 1, 2) + " | " + fixed(r.cot_steady_J_per_kg_m, 1, 3) + " | " +
          fixed(r.positive_work_per_m_J_per_m, 1, 2) + " | " + fixed(r.peak_normal_N, 1, 0) + " | " +
          passed_cell(r) + " |\n";
  }
  return md;
}

}  // namespace wormtune
