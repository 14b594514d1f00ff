#include "optim/compare/result_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <utility>

#include "io/results.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const fs::path& file) {
  if (const std::string problem = input_problem(file); !problem.empty()) {
    throw ConfigError(file.string() + ": cannot read result file: " + problem);  // before it is opened: a FIFO blocks
  }
  std::ifstream in(file, std::ios::binary);
  const json j = json::parse(in, nullptr, false);
  if (!in || j.is_discarded() || !j.is_object()) {
    throw ConfigError(file.string() + ": cannot read it as a JSON object");
  }
  return j;
}


// Mean of the values that exist, and their sample standard deviation; null if none
// does (the sd: unless two do).
class Mean {
 public:
  void add(std::optional<double> v) {
    if (v) values_.push_back(*v);
  }
  std::optional<double> value() const {
    if (values_.empty()) return std::nullopt;
    double sum = 0;
    for (double v : values_) sum += v;
    return sum / static_cast<double>(values_.size());
  }
  std::optional<double> sd() const {
    if (values_.size() < 2) return std::nullopt;
    const double m = *value();
    double squares = 0;
    for (double v : values_) squares += (v - m) * (v - m);
    return std::sqrt(squares / static_cast<double>(values_.size() - 1));
  }

 private:
  std::vector<double> values_;
};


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

// Whether a tuning scenario's pipe has a narrowing, as tune.json says (null if it does not).
std::optional<bool> narrowing_in(const json& tune, const std::string& scenario) {
  for (const json& s : tune.value("scenarios", json::array())) {
    if (s.value("name", "") == scenario && s.contains("narrowings_m")) return !s["narrowings_m"].empty();
  }
  return std::nullopt;
}

// An evaluated point's rows (evaluation_json, as tune.json and sweep.json hold it): its
// mean metrics per scenario (a tuning or a sweep keeps no run files, so the forces are not
// there: run best_plan.yaml for them). `pipes` is the file with the scenarios' narrowings.
// In a narrowing, a run that succeeded passed it; a failed one counts as not passed (the
// point keeps why only for its first failure).
void point_rows(const std::string& name, const std::string& kind, const fs::path& dir, const json& point,
                const json& pipes, std::vector<ResultRow>& rows) {
  for (const json& scenario : point.value("scenarios", json::array())) {
    const json& metrics = scenario.value("metrics", json::object());
    const auto mean = [&](const char* key) { return json_number(metrics.value(key, json::object()), "mean"); };
    const auto sd = [&](const char* key) { return json_number(metrics.value(key, json::object()), "sd"); };
    ResultRow row;
    row.name = name + ", " + scenario.value("name", "");
    row.kind = kind;
    row.source = dir.string();
    row.runs = scenario.value("runs", 0u);
    row.ok_runs = scenario.value("ok", 0u);
    row.speed_mps = mean("speed");
    row.speed_sd_mps = sd("speed");
    row.slip_per_m_J_per_m = mean("slip_loss_per_m");
    row.slip_per_m_sd_J_per_m = sd("slip_loss_per_m");
    row.cot_steady_J_per_kg_m = mean("cot_steady");
    row.positive_work_per_m_J_per_m = mean("actuator_positive_work_per_m");  // absent from older tune.json
    if (narrowing_in(pipes, scenario.value("name", "")).value_or(false)) {
      row.in_narrowing_pipe = row.runs;
      row.passed = row.ok_runs;
    }
    rows.push_back(std::move(row));
  }
}

// The row of a tuning or a sweep interrupted before its first evaluation: it has none yet.
ResultRow none_yet(const std::string& name, const std::string& kind, const fs::path& dir, const json& result) {
  ResultRow row;
  row.name = name + ": none yet (" + result.value("status", "unfinished") + ")";
  row.kind = kind;
  row.source = dir.string();
  return row;
}

// A tune.json's start and best points.
std::vector<ResultRow> tune_rows(const fs::path& dir, const json& tune) {
  std::vector<ResultRow> rows;
  for (const char* point : {"start", "best"}) {
    const json& entry = tune.value(point, json());
    const std::string name = dir.filename().string() + " " + point;
    if (entry.is_object()) {
      point_rows(name, "tune", dir, entry, tune, rows);
    } else {
      rows.push_back(none_yet(name, "tune", dir, tune));
    }
  }
  return rows;
}

// A sweep.json's points: the `best` best (feasible successes first, then the lower
// objective, as a tuning ranks them), best first; or, with best 0, every point in the
// design's order. A point is named by its index and values: "map point 40 (gamma=3,
// zeta=0.02)". A sweep interrupted before its first point has a row saying so.
std::vector<ResultRow> design_rows(const fs::path& dir, const json& sweep, std::size_t best) {
  std::vector<json> points;
  for (const json& p : sweep.value("points", json::array())) points.push_back(p);
  const auto rank = [](const json& p) {
    const bool good = p.value("status", "") == "ok" && p.value("feasible", false);
    return std::make_pair(!good, p.value("objective", HUGE_VAL));
  };
  if (best > 0) {
    std::stable_sort(points.begin(), points.end(), [&](const json& a, const json& b) { return rank(a) < rank(b); });
    if (points.size() > best) points.resize(best);
  }
  std::vector<ResultRow> rows;
  for (const json& p : points) {
    std::string values;
    const json parameters = p.value("parameters", json::object());
    for (const auto& [key, value] : parameters.items()) {
      std::ostringstream v;
      v << std::setprecision(5) << (value.is_number() ? value.get<double>() : 0.0);
      values += (values.empty() ? "" : ", ") + key.substr(key.rfind('.') + 1) + "=" + v.str();
    }
    const std::string name = dir.filename().string() + " point " + std::to_string(p.value("index", 0u)) + " (" + values + ")";
    point_rows(name, "sweep", dir, p, sweep, rows);
  }
  if (points.empty()) rows.push_back(none_yet(dir.filename().string() + " points", "sweep", dir, sweep));
  return rows;
}

// A run directory's name without the seed or start offset it was run for.
std::string without_run_index(const std::string& name) {
  for (const char* tag : {"_seed", "_offset"}) {
    const auto at = name.rfind(tag);
    if (at != std::string::npos && at + std::string(tag).size() < name.size() &&
        name.find_first_not_of("0123456789", at + std::string(tag).size()) == std::string::npos) {
      return name.substr(0, at);
    }
  }
  return name;
}

// fit-sine's runs (runs/<controller>_<pipe>_seed<k>): a row per controller and pipe.
std::vector<ResultRow> fit_rows(const fs::path& dir) {
  std::vector<fs::path> run_dirs;
  if (fs::is_directory(dir / "runs")) {
    for (const auto& entry : fs::directory_iterator(dir / "runs")) {
      if (fs::exists(entry.path() / "summary.json")) run_dirs.push_back(entry.path());
    }
  }
  std::sort(run_dirs.begin(), run_dirs.end());  // directory order is the file system's
  std::vector<std::string> order;
  std::map<std::string, std::vector<json>> groups;
  for (const fs::path& run : run_dirs) {
    const std::string group = without_run_index(run.filename().string());
    if (!groups.contains(group)) order.push_back(group);
    groups[group].push_back(read_json(run / "summary.json"));
  }
  std::vector<ResultRow> rows;
  for (const std::string& group : order) {
    rows.push_back(summarize_runs(dir.filename().string() + " " + group, "fit-sine", dir.string(), groups[group]));
  }
  return rows;
}

// A gait's optimum (gait.json: no slip by construction) and its replay's run.
std::vector<ResultRow> gait_rows(const fs::path& dir, const std::string& name) {
  const json gait = read_json(dir / "gait.json");
  ResultRow row;
  row.name = name + " optimum";
  row.kind = "gait";
  row.source = dir.string();
  // An optimum Ipopt did not reach is shown all the same, counted as "0 ok of 1".
  const std::string status = gait.value("ipopt", json::object()).value("status", "");
  row.runs = 1;
  row.ok_runs = status == "Solve_Succeeded" || status == "Solved_To_Acceptable_Level" ? 1 : 0;
  row.speed_mps = json_number(gait, "speed_mps");
  row.slip_per_m_J_per_m = json_number(gait, "slip_loss_per_m_J");
  row.cot_steady_J_per_kg_m = json_number(gait, "cot_steady_J_per_kg_m");
  row.positive_work_per_m_J_per_m = json_number(gait, "actuator_positive_work_per_m_J");
  row.peak_normal_N = json_number(gait, "peak_normal_force_N");
  std::vector<ResultRow> rows = {row};
  if (fs::exists(dir / "replay" / "summary.json")) {
    rows.push_back(summarize_runs(name + " replay", "gait replay", (dir / "replay").string(),
                                  {read_json(dir / "replay" / "summary.json")}));
  }
  return rows;
}

// A sweep's points (pareto.json's front, each a directory of its own).
std::vector<ResultRow> sweep_rows(const fs::path& dir, const json& pareto) {
  std::vector<ResultRow> rows;
  for (const json& point : pareto.value("front", json::array())) {
    const std::string sub = point.value("dir", "");
    if (!fs::exists(dir / sub / "gait.json")) continue;  // a point whose solve wrote nothing
    for (ResultRow& row : gait_rows(dir / sub, dir.filename().string() + " " + sub)) rows.push_back(std::move(row));
  }
  return rows;
}

std::string cell(std::optional<double> v, double scale, int digits) { return v ? fixed(*v * scale, digits) : "n/a"; }
// " ± sd" over the runs (seeds), or nothing for one run.
std::string spread(std::optional<double> sd, double scale, int digits) {
  return sd ? " ± " + fixed(*sd * scale, digits) : "";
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
    const auto distance = json_number(s, "distance_m");
    speed.add(json_number(s, "speed_mps"));
    slip.add(per_metre(json_number(s, "slip_loss_J"), distance));
    cot.add(json_number(s, "cot_steady_J_per_kg_m"));
    work.add(per_metre(json_number(s, "actuator_positive_work_J"), distance));
    peak.add(json_number(s, "max_normal_force_N"));
    if (const json& p = s.value("passed_narrowing", json()); p.is_boolean()) {
      row.in_narrowing_pipe = row.in_narrowing_pipe.value_or(0) + 1;
      row.passed = row.passed.value_or(0) + (p.get<bool>() ? 1 : 0);
    }
  }
  row.speed_mps = speed.value();
  row.speed_sd_mps = speed.sd();
  row.slip_per_m_J_per_m = slip.value();
  row.slip_per_m_sd_J_per_m = slip.sd();
  row.cot_steady_J_per_kg_m = cot.value();
  row.positive_work_per_m_J_per_m = work.value();
  row.peak_normal_N = peak.value();
  return row;
}

namespace {

// read_result_rows, by the file that says what wrote `dir`.
std::vector<ResultRow> result_rows(const fs::path& dir, std::size_t sweep_best) {
  if (!fs::is_directory(dir)) throw ConfigError(dir.string() + ": not a directory");
  if (fs::exists(dir / "comparison.json")) return reproduce_rows(dir, read_json(dir / "comparison.json"));
  if (fs::exists(dir / "tune.json")) return tune_rows(dir, read_json(dir / "tune.json"));
  if (fs::exists(dir / "fit.json")) return fit_rows(dir);
  if (fs::exists(dir / "gait.json")) return gait_rows(dir, dir.filename().string());
  if (fs::exists(dir / "pareto.json")) return sweep_rows(dir, read_json(dir / "pareto.json"));
  if (fs::exists(dir / "sweep.json")) return design_rows(dir, read_json(dir / "sweep.json"), sweep_best);
  if (fs::exists(dir / "summary.json")) {
    return {summarize_runs(dir.filename().string(), "simulate", dir.string(), {read_json(dir / "summary.json")})};
  }
  throw ConfigError(dir.string() +
                    ": not a result directory: it holds none of summary.json (a run), "
                    "comparison.json (reproduce), tune.json (tune), fit.json (fit-sine), gait.json "
                    "or pareto.json (gait), sweep.json (sweep)");
}

}  // namespace

std::vector<ResultRow> read_result_rows(const fs::path& dir, std::size_t sweep_best) {
  try {
    return result_rows(dir, sweep_best);
  } catch (const json::exception& e) {  // a result file of another shape than this version writes
    throw ConfigError(dir.string() + ": a result file of an unexpected shape (" + e.what() + ")");
  }
}

json to_json(const ResultRow& row) {
  const auto nullable = [](const auto& v) { return v ? json(*v) : json(); };
  return {{"name", row.name},
          {"kind", row.kind},
          {"source", row.source},
          {"runs", row.runs},
          {"ok_runs", row.ok_runs},
          {"speed_mps", nullable(row.speed_mps)},
          {"speed_sd_mps", nullable(row.speed_sd_mps)},
          {"slip_per_m_J_per_m", nullable(row.slip_per_m_J_per_m)},
          {"slip_per_m_sd_J_per_m", nullable(row.slip_per_m_sd_J_per_m)},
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
    md += "| " + r.name + " | " + r.kind + " | " + runs + " | " + cell(r.speed_mps, 1e3, 0) + spread(r.speed_sd_mps, 1e3, 0) + " | " +
          cell(r.slip_per_m_J_per_m, 1, 2) + spread(r.slip_per_m_sd_J_per_m, 1, 2) + " | " + cell(r.cot_steady_J_per_kg_m, 1, 3) + " | " +
          cell(r.positive_work_per_m_J_per_m, 1, 2) + " | " + cell(r.peak_normal_N, 1, 0) + " | " +
          passed_cell(r) + " |\n";
  }
  return md;
}

std::string result_table_notes(const std::vector<ResultRow>& rows) {
  static const std::vector<std::pair<std::string, std::string>> notes = {
      {"simulate", "one run as `wormtune simulate` wrote it: no spread"},
      {"reproduce", "an entry of `wormtune reproduce` in one pipe: the mean ± sd over its runs (seeds, "
                    "and start offsets 0.1 um apart for the deterministic sine)"},
      {"tune", "the start or the best point of a tuning in one of its scenarios: the mean ± sd over the "
               "job's seeds; a tuning keeps no runs, so no forces (run its best_plan.yaml with reproduce)"},
      {"fit-sine", "a controller of `wormtune fit-sine`'s loop in one pipe: the source over its seeds, or "
                   "the fitted sine over its start offsets, mean ± sd"},
      {"sweep", "a point of a design map (`wormtune sweep`) in one of its scenarios: the mean ± sd over the "
                "job's seeds; the best few points (compare --sweep-best), or all; a sweep keeps no runs, so no forces"},
      {"gait", "an optimal no-slip gait (Ipopt): one period of the optimum, no slip by construction"},
      {"gait replay", "that gait's forces replayed open loop in the simulator: one run"},
  };
  std::string md;
  for (const auto& [kind, note] : notes) {
    if (std::any_of(rows.begin(), rows.end(), [&](const ResultRow& r) { return r.kind == kind; }))
      md += "* " + kind + ": " + note + "\n";
  }
  return md.empty() ? "" : "\nWhat each row is (the `from` column):\n\n" + md +
                               "\nn/a: the figure does not exist for that row (e.g. a tuning's forces, or slip per "
                               "metre of a worm that did not move), which is not 0.\n";
}

}  // namespace wormtune
