#include "optim/sweep/sweep_job.h"

#include <algorithm>
#include <cmath>

#include "io/results.h"
#include "optim/run/yaml_reader.h"
#include "optim/tune/parameters.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

using nlohmann::json;

// The tuning job's keys that a sweep has no use for.
const std::vector<std::string> kSearchKeys = {"algorithm", "stop", "polish", "robustness"};

class SweepReader : YamlReader {
 public:
  SweepReader(const std::string& text, std::string origin) : YamlReader(text, std::move(origin)) {}

  // The design, from the file's `design` map with the design.* --sets applied.
  Design design(YAML::Node root, const std::vector<std::string>& sets, const std::vector<Parameter>& parameters) const {
    const std::size_t dimension = parameters.size();
    YAML::Node node = root["design"];
    if (!node) fail(root, "design", "missing: {kind: grid, levels: N}, {kind: lhs, points: N} or {kind: sobol, points: N}");
    if (!node.IsMap()) fail(node, "design", "expected a map with kind and levels (grid) or points (lhs, sobol)");
    // The --sets go into the file's own design map, whose other keys keep their lines; an
    // error at a key a --set gave names the --set (parse_sweep_job).
    for (const std::string& set : sets) {
      const auto eq = set.find('=');
      if (eq == std::string::npos) throw ConfigError("--set " + set + ": expected KEY=VALUE");
      node[set.substr(7, eq - 7)] = YAML::Load(set.substr(eq + 1));
    }
    Design d;
    d.kind = node["kind"] ? read_string(node["kind"], "design.kind") : "grid";
    if (d.kind == "grid") {
      check_keys(node, {"kind", "levels"}, "design.");
      const YAML::Node levels = node["levels"];
      if (!levels) fail(node, "design.levels", "missing: the values per key, e.g. 9 or [9, 5]");
      for (std::size_t k = 0; k < dimension; ++k) {
        const YAML::Node l = levels.IsSequence() ? levels[k] : levels;
        if (levels.IsSequence() && levels.size() != dimension) {
          fail(levels, "design.levels", "expected one count per parameter (" + std::to_string(dimension) + ")");
        }
        const std::uint64_t n = read_seed(l, "design.levels");
        if (n < 1 || n > 100000) fail(l, "design.levels", "expected an integer in [1, 100000]");
        d.levels.push_back(static_cast<int>(n));
        if (parameters[k].integer) integer_levels(l, parameters[k], d.levels.back());
      }
    } else if (d.kind == "lhs" || d.kind == "sobol") {
      check_keys(node, {"kind", "points", "seed"}, "design.");
      if (!node["points"]) fail(node, "design.points", "missing: how many points");
      d.points = read_seed(node["points"], "design.points");
      if (d.points < 1) fail(node["points"], "design.points", "expected an integer >= 1");
      if (node["seed"]) d.seed = read_seed(node["seed"], "design.seed");
      for (const Parameter& p : parameters) {
        if (p.integer) {
          fail(node["kind"] ? node["kind"] : node, "design.kind",
               std::string(d.kind == "lhs" ? "a Latin hypercube" : "a Sobol sequence") + " needs real-valued keys; " + p.key +
                   " is an integer: sweep it in a grid");
        }
      }
      if (d.kind == "sobol" && dimension > kSobolMaxDimension) {
        fail(node, "design.kind", "sobol takes at most " + std::to_string(kSobolMaxDimension) + " parameters, got " +
                                      std::to_string(dimension));
      }
    } else {
      fail(node["kind"], "design.kind", "expected grid, lhs or sobol, got '" + d.kind + "'");
    }
    if (design_size(d) > kMaxDesignPoints) {
      fail(node, "design", std::to_string(design_size(d)) + " points; at most " + std::to_string(kMaxDesignPoints));
    }
    return d;
  }

  // An integer key's n levels must fall on integers: its values are rounded, so levels
  // between integers would space them unevenly or repeat one.
  void integer_levels(const YAML::Node& at, const Parameter& p, int n) const {
    Parameter real = p;
    real.integer = false;
    for (int j = 0; j < n; ++j) {
      const double v = to_value(real, grid_level(j, n));
      if (std::abs(v - std::round(v)) <= 1e-9 * std::max(1.0, std::abs(v))) continue;
      const double span = p.upper - p.lower;
      std::string hint = "give a count n of levels with n - 1 dividing " + shortest(span) + ": 2";
      for (int m = 3, listed = 1; m <= span + 1 && m <= 100000; ++m) {
        if (std::fmod(span, m - 1) != 0) continue;
        hint += ++listed > 8 ? ", ..." : ", " + std::to_string(m);
        if (listed > 8) break;
      }
      fail(at, "design.levels",
           p.key + " is an integer: " + std::to_string(n) + (n == 1 ? " level" : " levels") + " over [" + shortest(p.lower) + ", " + shortest(p.upper) +
               "] put level " + std::to_string(j + 1) + " at " + shortest(std::round(v * 1000) / 1000) +
               (n - 1 > span ? " (more levels than integers)" : "") + "; " +
               (p.log ? "its log scale's levels must fall on integers, or give it scale lin" : hint));
    }
  }

  // The file for the tuning job's reader: the design's lines blanked (the line numbers stay),
  // after checking that no search key is there, and the algorithm it requires (unused) after
  // the last line.
  std::string without_design(const std::string& text, const YAML::Node& root) const {
    std::vector<int> key_lines;
    int design_line = -1;
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (std::find(kSearchKeys.begin(), kSearchKeys.end(), key) != kSearchKeys.end()) {
        fail(it->first, key, "is a tuning job's key; a sweep's points come from its design");
      }
      key_lines.push_back(it->first.Mark().line);
      if (key == "design") design_line = it->first.Mark().line;
    }
    constexpr const char* kAlgorithm = "\nalgorithm: {name: LN_BOBYQA}\n";
    if (design_line < 0) return text + kAlgorithm;
    int end = INT32_MAX;
    for (const int line : key_lines) {
      if (line > design_line) end = std::min(end, line);
    }
    std::string out;
    int line = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') ++line;
      if (text[i] == '\n' || line < design_line || line >= end) out += text[i];
    }
    return out + kAlgorithm;
  }

  YAML::Node root() const {
    YAML::Node r = load();
    if (!r.IsMap()) fail(r, "", "expected a map with base, parameters, design, ...");
    return r;
  }
};

}  // namespace

SweepJob parse_sweep_job(const std::string& yaml, const std::string& origin, const std::vector<std::string>& overrides,
                         const std::filesystem::path& dir) {
  const SweepReader reader(yaml, origin);
  const YAML::Node root = reader.root();
  std::vector<std::string> design_sets, job_sets;
  for (const std::string& o : overrides) (o.starts_with("design.") ? design_sets : job_sets).push_back(o);
  SweepJob sweep;
  sweep.job = parse_tune_job(reader.without_design(yaml, root), origin, job_sets, dir, true);
  try {
    sweep.design = reader.design(root, design_sets, sweep.job.objective.parameters);
  } catch (const ConfigError& e) {
    throw blame_set(e, design_sets, origin);  // a --set's value has no line in the file
  }
  return sweep;
}

SweepJob load_sweep_job(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return parse_sweep_job(read_input(file, "job file"), file.string(), overrides, file.parent_path().empty() ? "." : file.parent_path());
}

json to_json(const SweepJob& sweep) {
  json j = to_json(sweep.job);
  for (const std::string& key : kSearchKeys) j.erase(key);
  j.erase("algorithm_seed");
  for (json& p : j["parameters"]) p.erase("start");
  const Design& d = sweep.design;
  j["design"] = d.kind == "grid" ? json{{"kind", d.kind}, {"levels", d.levels}}
                                 : json{{"kind", d.kind}, {"points", d.points}, {"seed", d.seed}};
  return j;
}

}  // namespace wormtune
