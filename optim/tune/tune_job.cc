#include "optim/tune/tune_job.h"

#include <algorithm>
#include <cmath>
#include <charconv>
#include <iterator>
#include <map>

#include "optim/tune/nlopt_adapter.h"
#include "optim/tune/pagmo_adapter.h"
#include "optim/run/yaml_reader.h"
#include "wormtune/config_yaml.h"
#include "io/checksum.h"
#include "io/results.h"

namespace wormtune {
namespace {

using nlohmann::json;

const std::vector<std::string> kTopKeys = {"base",        "parameters", "scenarios", "seeds",
                                           "draw_seed",   "start_offset_m", "objective", "constraints",
                                           "algorithm",   "stop",        "polish",     "validation", "robustness",
                                           "run_time_limit_s"};

// A config's error at a config key of the job's `owner` ("base", "scenarios[0].set"):
// the key and the keys the problem suggests, as the job names them.
ConfigError in_job(const ConfigError& e, const std::string& where, const std::string& owner) {
  std::string problem = e.problem();
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"did you mean '", "did you mean '" + owner + "."},
                                 {"allowed in ", "allowed in " + owner + "."},
                                 {"allowed at the top", "allowed in " + owner}}) {
    if (const auto at = problem.find(from); at != std::string::npos) problem.replace(at, from.size(), to);
  }
  return ConfigError(where, owner + "." + e.key(), problem);
}

// The scalar at a dotted key of a config; undefined if there is none.
YAML::Node scalar_at(const Config& config, const std::string& key) {
  YAML::Node value = YAML::Load(to_yaml_every_section(config));  // a key of any section
  for (std::size_t begin = 0;;) {
    const auto dot = key.find('.', begin);
    if (!value.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    value.reset(value[key.substr(begin, dot - begin)]);
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  return value.IsScalar() ? value : YAML::Node(YAML::NodeType::Undefined);
}

// The number a scalar holds, if it holds one.
std::optional<double> number_in(const YAML::Node& scalar) {
  double x = 0;
  const std::string text = scalar.IsScalar() ? scalar.Scalar() : "";
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return x;
}

class JobReader : YamlReader {
 public:
  JobReader(const std::string& text, std::string origin, std::filesystem::path dir, bool integer_keys)
      : YamlReader(text, std::move(origin)), dir_(std::move(dir)), integer_keys_(integer_keys) {}

  // The job; an error at a key a --set gave (or inside it) names the --set, not a line.
  TuneJob read(const std::vector<std::string>& overrides) const {
    try {
      return read_job(overrides);
    } catch (const ConfigError& e) {
      std::vector<std::string> job_sets;  // a base.* error is the base config's, which names its --set
      std::copy_if(overrides.begin(), overrides.end(), std::back_inserter(job_sets),
                   [](const std::string& o) { return !o.starts_with("base."); });
      throw blame_set(e, job_sets, origin());
    }
  }

 private:
  TuneJob read_job(const std::vector<std::string>& overrides) const;

  double number(const YAML::Node& map, const std::string& name, const std::string& key, double fallback,
                double min, const std::string& expected) const {
    if (!map[name]) return fallback;
    const double x = read_number(map[name], key, expected);
    if (!(x >= min)) fail(map[name], key, "expected " + expected + ", got '" + YAML::Dump(map[name]) + "'");
    return x;
  }

  // Seeds none of which is a tuning seed.
  std::vector<std::uint64_t> new_seeds(const YAML::Node& node, const std::string& key,
                                       const std::vector<std::uint64_t>& tuning, const std::string& why) const {
    const std::vector<std::uint64_t> seeds = read_seeds(node, key, TuneJob::max_seeds);
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      if (std::find(tuning.begin(), tuning.end(), seeds[i]) != tuning.end()) {
        fail(node[i], key + "[" + std::to_string(i) + "]", "a tuning seed: " + why);
      }
    }
    return seeds;
  }

  int count(const YAML::Node& map, const std::string& name, const std::string& key, int fallback, int least = 1) const {
    if (!map[name]) return fallback;
    const std::uint64_t n = read_seed(map[name], key);
    if (n < static_cast<std::uint64_t>(least) || n > 1000000) {
      fail(map[name], key, "expected an integer in [" + std::to_string(least) + ", 1000000]");
    }
    return static_cast<int>(n);
  }

  std::string algorithm(const YAML::Node& node, const std::string& key, bool local_only) const {
    const std::string name = read_string(node, key);
    if (!local_only && is_pagmo_name(name) && !pagmo_built()) {
      fail(node, key, name + " is a pagmo2 algorithm, and this build has no pagmo (install libpagmo-dev and rebuild)");
    }
    const AlgorithmInfo* info = find_algorithm(name);
    std::vector<std::string> names;
    for (const AlgorithmInfo& a : algorithms()) {
      if (!local_only || !a.global) names.push_back(a.name);
    }
    if (!local_only) {
      for (const AlgorithmInfo& a : pagmo_algorithms()) {
        names.push_back(a.name);
        if (name == a.name) info = &a;
      }
    }
    if (info == nullptr || (local_only && info->global)) {
      fail(node, key, "expected one of " + join(names) + ", got '" + name + "'");
    }
    return name;
  }

  // The base's config text and where it comes from: the inline section, or a file.
  std::pair<std::string, std::string> base_source(const YAML::Node& root) const {
    const YAML::Node b = root["base"];
    if (!b || b.IsNull()) return {"", origin()};
    if (b.IsScalar()) {
      std::filesystem::path file = read_string(b, "base");
      if (file.is_relative()) file = dir_ / file;
      if (const std::string problem = input_problem(file); !problem.empty())
        fail(b, "base", "cannot read the config file " + file.string() + ": " + problem);
      const auto text = read_text(file);
      if (!text) fail(b, "base", "cannot read the config file " + file.string());
      return {*text, file.string()};
    }
    if (!b.IsMap()) fail(b, "base", "expected a map of config keys or the path of a config file");
    if (b.Mark().is_null()) fail(b, "base", "--set the base's keys one by one (base.key=value)");
    return {section_text(root, b), origin()};
  }

  Scenario scenario(const YAML::Node& node, const std::string& key, const std::string& base_yaml,
                    const std::string& base_origin, const std::vector<std::string>& base_overrides) const {
    if (!node.IsMap()) fail(node, key, "expected a map with name, set and random");
    check_keys(node, {"name", "set", "random"}, key + ".");
    if (!node["name"]) fail(node, key + ".name", "missing; every scenario needs a name");
    Scenario s{.name = read_name(node["name"], key + ".name"), .overrides = base_overrides, .random = {}};
    if (const YAML::Node set = node["set"]; set && !set.IsNull()) {
      if (!set.IsMap()) fail(set, key + ".set", "expected a map of config keys");
      std::vector<std::string> overrides;
      std::map<std::string, std::string> lines;
      flatten(set, "", key + ".set", overrides, lines);
      s.overrides.insert(s.overrides.end(), overrides.begin(), overrides.end());
      try {
        parse_config(base_yaml, base_origin, s.overrides);
      } catch (const ConfigError& e) {
        if (const std::string* line = line_of(lines, e.key())) {
          throw in_job(e, *line, key + ".set");
        }
        throw;
      }
    }
    if (const YAML::Node random = node["random"]; random && !random.IsNull()) {
      s.random = read_distribution(*this, random, key + ".random", parse_config(base_yaml, base_origin, s.overrides));
    }
    return s;
  }

  std::vector<Scenario> scenarios(const YAML::Node& node, const std::string& key, const std::string& base_yaml,
                                  const std::string& base_origin, const std::vector<std::string>& base_overrides,
                                  bool required) const {
    if (!node.IsSequence() || (required && node.size() == 0)) fail(node, key, "expected a list of {name, set} maps");
    std::vector<Scenario> list;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string item = key + "[" + std::to_string(i) + "]";
      Scenario s = scenario(node[i], item, base_yaml, base_origin, base_overrides);
      for (const Scenario& other : list) {
        if (other.name == s.name) fail(node[i], item + ".name", "duplicate name '" + s.name + "'");
      }
      list.push_back(std::move(s));
    }
    return list;
  }

  // A parameter: its key must be a numeric (real-valued) config key, or for a sweep an
  // integer one with integer bounds; its values at the bounds and the start must be valid
  // configs.
  Parameter parameter(const YAML::Node& node, const std::string& key, const std::string& base_yaml,
                      const std::string& base_origin, const std::vector<std::string>& base_overrides) const {
    if (!node.IsMap()) fail(node, key, "expected a map with key, lower, upper, scale, start");
    check_keys(node, {"key", "lower", "upper", "scale", "start"}, key + ".");
    for (const char* required : {"key", "lower", "upper"}) {
      if (!node[required]) fail(node, key + "." + required, "missing; every parameter needs key, lower and upper");
    }
    Parameter p;
    p.key = read_string(node["key"], key + ".key");
    const auto probe = [&](const YAML::Node& at_node, const std::string& at_key, const std::string& value) {
      std::vector<std::string> overrides = base_overrides;
      overrides.push_back(p.key + "=" + value);
      try {
        return parse_config(base_yaml, base_origin, overrides);
      } catch (const ConfigError& e) {
        fail(at_node, at_key, "'" + p.key + "' = " + value + ": " + (e.key().empty() ? e.what() : e.key() + ": " + e.problem()));
      }
    };
    // A real-valued key holds a number in the base (a choice or a string does not) and
    // takes 0.5 (a bool does not); the config says which keys hold integers.
    const YAML::Node held = scalar_at(parse_config(base_yaml, base_origin, base_overrides), p.key);
    const std::optional<double> base_value = number_in(held);
    const std::string not_real = "a parameter needs a real-valued config key";
    if (held.IsScalar() && !base_value) {
      fail(node["key"], key + ".key", "'" + p.key + "' is not numeric (it holds '" + held.Scalar() + "'): " + not_real);
    }
    if (p.key == "seed") {
      fail(node["key"], key + ".key", "a parameter cannot be the seed: each run's comes from the job's seeds (seeds: [1, 2, 3])");
    }
    p.integer = is_integer_key(p.key);
    if (p.integer && !integer_keys_) {
      fail(node["key"], key + ".key",
           "a tuning parameter must be real-valued; " + p.key + " is an integer (a sweep's grid takes it: docs/sweep.md)");
    }
    if (!p.integer) probe(node["key"], key + ".key", "0.5");
    if (!base_value) fail(node["key"], key + ".key", "'" + p.key + "' holds no number in the base: " + not_real);
    const std::string bound = p.integer ? "an integer (" + p.key + " is one)" : "a finite number";
    for (const auto& [name, x] : {std::pair<const char*, double*>{"lower", &p.lower}, {"upper", &p.upper}}) {
      *x = read_number(node[name], key + "." + name, bound);
      if (p.integer && std::round(*x) != *x) {
        fail(node[name], key + "." + name, "expected " + bound + ", got " + shortest(*x));
      }
    }
    if (!(p.lower < p.upper)) fail(node["upper"], key + ".upper", "must be > lower = " + shortest(p.lower));
    if (node["scale"]) {
      const std::string scale = read_string(node["scale"], key + ".scale");
      if (scale != "lin" && scale != "log") fail(node["scale"], key + ".scale", "expected lin or log");
      p.log = scale == "log";
    }
    if (p.log && !(p.lower > 0)) fail(node["lower"], key + ".lower", "a log scale needs bounds > 0");
    probe(node["lower"], key + ".lower", shortest(p.lower));
    probe(node["upper"], key + ".upper", shortest(p.upper));
    if (node["start"]) {
      p.start = read_number(node["start"], key + ".start", bound);
    } else {
      p.start = *base_value;
    }
    if (!(p.start >= p.lower && p.start <= p.upper)) {
      fail(node["start"] ? node["start"] : node, key + ".start",
           "the start " + shortest(p.start) + " lies outside [" + shortest(p.lower) + ", " + shortest(p.upper) + "]" +
               (node["start"] ? "" : " (it is the base's value; give a start)"));
    }
    probe(node["start"] ? node["start"] : node, key + ".start", shortest(p.start));
    return p;
  }

  void objective(const YAML::Node& node, ObjectiveSpec& spec) const {
    const auto metric = [&](const YAML::Node& n, const std::string& key) {
      const std::string name = read_string(n, key);
      const auto m = metric_from_string(name);
      if (!m) {
        std::vector<std::string> names;
        for (std::size_t i = 0; i < kMetricCount; ++i) names.push_back(to_string(static_cast<Metric>(i)));
        fail(n, key, "expected one of " + join(names) + ", got '" + name + "'");
      }
      return *m;
    };
    if (node.IsScalar()) {
      spec.terms = {{metric(node, "objective"), 1.0}};
      return;
    }
    if (!node.IsMap()) {
      fail(node, "objective", "expected a metric's name or a map with metric or terms, over_scenarios or aggregate");
    }
    check_keys(node, {"metric", "terms", "over_scenarios", "aggregate", "alpha", "q"}, "objective.");
    if (node["metric"] && node["terms"]) fail(node["terms"], "objective.terms", "give metric or terms, not both");
    if (node["metric"]) spec.terms = {{metric(node["metric"], "objective.metric"), 1.0}};
    if (const YAML::Node terms = node["terms"]) {
      if (!terms.IsSequence() || terms.size() == 0) fail(terms, "objective.terms", "expected a list of {metric, weight}");
      for (std::size_t i = 0; i < terms.size(); ++i) {
        const std::string key = "objective.terms[" + std::to_string(i) + "]";
        if (!terms[i].IsMap()) fail(terms[i], key, "expected a map with metric and weight");
        check_keys(terms[i], {"metric", "weight"}, key + ".");
        if (!terms[i]["metric"]) fail(terms[i], key + ".metric", "missing");
        const double weight = terms[i]["weight"] ? read_number(terms[i]["weight"], key + ".weight", "a number") : 1.0;
        // Larger weights overflow the sum over runs (1e308 logged inf).
        if (!(std::abs(weight) <= 1e6)) fail(terms[i]["weight"], key + ".weight", "a weight in [-1e6, 1e6]");
        spec.terms.push_back({metric(terms[i]["metric"], key + ".metric"), weight});
      }
    }
    if (spec.terms.empty()) fail(node, "objective", "needs a metric or terms");
    if (node["over_scenarios"]) {
      const std::string over = read_string(node["over_scenarios"], "objective.over_scenarios");
      if (over != "mean" && over != "worst") fail(node["over_scenarios"], "objective.over_scenarios", "expected mean or worst");
      spec.worst_case = over == "worst";
    }
    if (node["aggregate"]) {
      if (node["over_scenarios"]) {
        fail(node["aggregate"], "objective.aggregate", "pools the runs of every scenario: give it or over_scenarios, not both");
      }
      const auto kind = aggregate_from_string(read_string(node["aggregate"], "objective.aggregate"));
      if (!kind) fail(node["aggregate"], "objective.aggregate", "expected mean, worst, cvar or quantile");
      spec.over_runs = Aggregate{.kind = *kind};
    }
    const auto fraction = [&](const char* name, AggregateKind needs, double low, bool low_open) {
      const std::string key = std::string("objective.") + name;
      if (!node[name]) return;
      if (!spec.over_runs || spec.over_runs->kind != needs) {
        fail(node[name], key, std::string("belongs to aggregate: ") + to_string(needs));
      }
      const std::string range = low_open ? "a fraction in (0, 1]" : "a fraction in [0, 1]";
      const double x = read_number(node[name], key, range);
      if (!(low_open ? x > low : x >= low) || !(x <= 1)) fail(node[name], key, "expected " + range + ", got " + shortest(x));
      (needs == AggregateKind::cvar ? spec.over_runs->alpha : spec.over_runs->q) = x;
    };
    fraction("alpha", AggregateKind::cvar, 0, true);
    fraction("q", AggregateKind::quantile, 0, false);
  }

  void constraints(const YAML::Node& node, ObjectiveSpec& spec, const Config& base) const {
    if (!node.IsMap()) fail(node, "constraints", "expected a map with min_speed_mps, shc_screen, min_pass_rate");
    check_keys(node, {"min_speed_mps", "shc_screen", "min_pass_rate"}, "constraints.");
    if (const YAML::Node p = node["min_pass_rate"]) {
      const double x = read_number(p, "constraints.min_pass_rate", "a fraction in (0, 1]");
      if (!(x > 0 && x <= 1)) fail(p, "constraints.min_pass_rate", "expected a fraction in (0, 1], got " + shortest(x));
      spec.min_pass_rate = x;
    }
    if (node["min_speed_mps"]) {
      spec.min_speed_mps = number(node, "min_speed_mps", "constraints.min_speed_mps", 0, 0, "a speed >= 0 in m/s");
    }
    if (const YAML::Node s = node["shc_screen"]) {
      if (!s.IsMap()) fail(s, "constraints.shc_screen", "expected a map with interval_min_s, interval_max_s");
      check_keys(s, {"interval_min_s", "interval_max_s"}, "constraints.shc_screen.");
      if (base.controller.type == "sine") {
        fail(s, "constraints.shc_screen", "screens an SHC network; the base's controller.type is sine");
      }
      ShcScreen screen;
      screen.interval_min_s = number(s, "interval_min_s", "constraints.shc_screen.interval_min_s", 0, 0, "a time >= 0 in s");
      screen.interval_max_s = number(s, "interval_max_s", "constraints.shc_screen.interval_max_s", 1e9, 0, "a time in s");
      if (!(screen.interval_max_s > screen.interval_min_s)) {
        fail(s, "constraints.shc_screen.interval_max_s", "must be > interval_min_s");
      }
      spec.screen = screen;
    }
  }

  std::filesystem::path dir_;
  bool integer_keys_;
};

TuneJob JobReader::read_job(const std::vector<std::string>& overrides) const {
  YAML::Node root = load();
  // An empty job is at its first line.
  if (!root.IsMap()) {
    throw ConfigError((root.Mark().is_null() ? origin() + ":1" : at(root)) + ": the job must be a map of the keys " +
                      join(kTopKeys));
  }
  if (root.Style() == YAML::EmitterStyle::Flow) {
    throw ConfigError(origin() + ": write the job in block style, one top-level key per line");
  }
  std::vector<std::string> base_overrides;
  for (const std::string& o : overrides) {
    if (o.starts_with("base.")) {
      base_overrides.push_back(o.substr(5));
    } else {
      apply_set(root, o, origin(), kTopKeys);
    }
  }
  check_keys(root, kTopKeys, "");

  TuneJob job;
  ObjectiveSpec& spec = job.objective;
  const auto [base_yaml, base_origin] = base_source(root);
  spec.base_yaml = base_yaml;
  spec.origin = base_origin;
  job.base = [&, &base_yaml = base_yaml, &base_origin = base_origin] {
    try {
      return parse_config(base_yaml, base_origin, base_overrides);
    } catch (const ConfigError& e) {
      if (e.key().empty() || base_origin != origin()) throw;
      std::string where = e.where();  // a --set of the base as the user wrote it: base.key=value
      if (const auto set = where.find(", --set "); set != std::string::npos) where.insert(set + 8, "base.");
      throw in_job(e, where, "base");
    }
  }();

  if (const YAML::Node s = root["scenarios"]) {
    spec.scenarios = scenarios(s, "scenarios", base_yaml, base_origin, base_overrides, true);
  } else {
    spec.scenarios = {{"base", base_overrides, {}}};
  }
  const YAML::Node params = read_list(root, "parameters", "a non-empty list of {key, lower, upper, scale, start}");
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string key = "parameters[" + std::to_string(i) + "]";
    Parameter p = parameter(params[i], key, base_yaml, base_origin, base_overrides);
    for (const Parameter& other : spec.parameters) {
      if (other.key == p.key) fail(params[i]["key"], key + ".key", "duplicate parameter " + p.key);
    }
    spec.parameters.push_back(std::move(p));
  }
  spec.seeds = root["seeds"] ? read_seeds(root["seeds"], "seeds", TuneJob::max_seeds) : std::vector<std::uint64_t>{1};
  if (root["draw_seed"]) spec.draw_seed = read_seed(root["draw_seed"], "draw_seed");
  spec.start_offset_m = number(root, "start_offset_m", "start_offset_m", 0, 0, "a number of metres in [0, 0.001]");
  if (spec.start_offset_m > 1e-3) fail(root["start_offset_m"], "start_offset_m", "expected a number of metres in [0, 0.001]");
  if (!root["objective"]) throw ConfigError(origin(), "objective", "missing; e.g. objective: slip_loss_per_m");
  objective(root["objective"], spec);
  if (root["constraints"]) constraints(root["constraints"], spec, job.base);

  const YAML::Node alg = root["algorithm"];
  if (!alg || !alg.IsMap()) {
    if (alg) fail(alg, "algorithm", "expected a map with name, local, seed");
    throw ConfigError(origin(), "algorithm", "missing; e.g. algorithm: {name: GN_DIRECT_L}");
  }
  check_keys(alg, {"name", "local", "seed", "population"}, "algorithm.");
  if (!alg["name"]) fail(alg, "algorithm.name", "missing");
  job.global.algorithm = algorithm(alg["name"], "algorithm.name", false);
  job.global.local = alg["local"] ? algorithm(alg["local"], "algorithm.local", true) : "LN_BOBYQA";
  if (alg["local"] && (is_pagmo_name(job.global.algorithm) || !find_algorithm(job.global.algorithm)->needs_local)) {
    fail(alg["local"], "algorithm.local", "only GN_MLSL_LDS runs a local algorithm");
  }
  if (alg["seed"]) job.algorithm_seed = read_seed(alg["seed"], "algorithm.seed");
  job.global.population = count(alg, "population", "algorithm.population", 0);
  if (is_pagmo_name(job.global.algorithm) && job.global.population > 0 && job.global.population < kPagmoMinPopulation) {
    fail(alg["population"], "algorithm.population",
         "pagmo's " + job.global.algorithm + " needs a population of at least " + std::to_string(kPagmoMinPopulation));
  }

  const YAML::Node stop = root["stop"] ? root["stop"] : YAML::Node(YAML::NodeType::Map);
  if (!stop.IsMap()) fail(stop, "stop", "expected a map with evaluations, time_s, ftol_rel, xtol_rel");
  check_keys(stop, {"evaluations", "time_s", "ftol_rel", "xtol_rel"}, "stop.");
  job.global.evaluations = count(stop, "evaluations", "stop.evaluations", 100, 0);  // 0: the start only
  job.time_s = number(stop, "time_s", "stop.time_s", 0, 0, "a time >= 0 in s (0: none)");
  job.ftol_rel = number(stop, "ftol_rel", "stop.ftol_rel", 0, 0, "a tolerance >= 0 (0: off)");
  job.xtol_rel = number(stop, "xtol_rel", "stop.xtol_rel", 0, 0, "a tolerance >= 0 (0: off)");

  if (const YAML::Node polish = root["polish"]; polish && !polish.IsNull()) {
    if (!polish.IsMap()) fail(polish, "polish", "expected a map with algorithm, evaluations");
    check_keys(polish, {"algorithm", "evaluations"}, "polish.");
    if (!polish["algorithm"]) fail(polish, "polish.algorithm", "missing");
    job.polish = TuneStage{.algorithm = algorithm(polish["algorithm"], "polish.algorithm", true), .local = "", .population = 0,
                           .evaluations = count(polish, "evaluations", "polish.evaluations", 50)};
  }
  if (const YAML::Node v = root["validation"]; v && !v.IsNull()) {
    if (!v.IsMap()) fail(v, "validation", "expected a map with seeds, scenarios, top");
    check_keys(v, {"seeds", "scenarios", "top"}, "validation.");
    if (!v["seeds"]) fail(v, "validation.seeds", "missing; validation needs seeds other than the tuning seeds");
    ValidationSpec validation;
    validation.seeds = new_seeds(v["seeds"], "validation.seeds", spec.seeds, "validation seeds must be disjoint from them");
    if (v["scenarios"]) {
      validation.scenarios = scenarios(v["scenarios"], "validation.scenarios", base_yaml, base_origin, base_overrides, true);
    }
    validation.top = count(v, "top", "validation.top", 5);
    job.validation = std::move(validation);
  }
  if (root["run_time_limit_s"]) job.run_time_limit_s = read_run_time_limit(root["run_time_limit_s"]);
  if (const YAML::Node r = root["robustness"]; r && !r.IsNull()) {
    if (!r.IsMap()) fail(r, "robustness", "expected a map with seeds, scenarios, finer_step");
    check_keys(r, {"seeds", "scenarios", "finer_step"}, "robustness.");
    if (r["seeds"]) {
      job.robustness_seeds = new_seeds(r["seeds"], "robustness.seeds", spec.seeds, "fresh seeds must be new");
    }
    if (r["scenarios"]) {
      job.held_out = scenarios(r["scenarios"], "robustness.scenarios", base_yaml, base_origin, base_overrides, false);
    }
    if (r["finer_step"]) job.finer_step = read_bool(r["finer_step"], "robustness.finer_step");
  }
  return job;
}

json scenarios_json(const std::vector<Scenario>& scenarios) {
  json list = json::array();
  for (const Scenario& s : scenarios) {
    list.push_back({{"name", s.name}, {"overrides", s.overrides}});
    if (s.random) list.back()["random"] = to_json(*s.random);  // only then: older jobs' job.json stays
  }
  return list;
}

}  // namespace

TuneJob load_tune_job(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return parse_tune_job(read_input(file, "job file"), file.string(), overrides, file.parent_path().empty() ? "." : file.parent_path());
}

TuneJob parse_tune_job(const std::string& yaml, const std::string& origin, const std::vector<std::string>& overrides,
                       const std::filesystem::path& dir, bool integer_keys) {
  return JobReader(yaml, origin, dir, integer_keys).read(overrides);
}

json to_json(const TuneJob& job) {
  const ObjectiveSpec& s = job.objective;
  json parameters = json::array();
  for (const Parameter& p : s.parameters) {
    parameters.push_back({{"key", p.key}, {"lower", p.lower}, {"upper", p.upper}, {"scale", p.log ? "log" : "lin"},
                          {"start", p.start}});
    if (p.integer) parameters.back()["integer"] = true;  // only then: real-valued jobs' job.json stays
  }
  json terms = json::array();
  for (const Term& t : s.terms) terms.push_back({{"metric", to_string(t.metric)}, {"weight", t.weight}});
  json constraints = json::object();
  if (s.min_speed_mps) constraints["min_speed_mps"] = *s.min_speed_mps;
  if (s.min_pass_rate) constraints["min_pass_rate"] = *s.min_pass_rate;
  if (s.screen) {
    constraints["shc_screen"] = {{"interval_min_s", s.screen->interval_min_s},
                                 {"interval_max_s", s.screen->interval_max_s}};
  }
  const auto stage = [](const TuneStage& t) {
    return json{{"algorithm", t.algorithm}, {"local", t.local}, {"population", t.population},
                {"evaluations", t.evaluations}};
  };
  json out = {{"base", to_yaml(naming_copies(job.base, ""))},  // a path would tie the job to one checkout
          {"parameters", parameters},
          {"scenarios", scenarios_json(s.scenarios)},
          {"seeds", s.seeds},
          {"start_offset_m", s.start_offset_m},
          {"objective", {{"terms", terms}, {"over_scenarios", s.worst_case ? "worst" : "mean"}}},
          {"constraints", constraints},
          {"algorithm", stage(job.global)},
          {"algorithm_seed", job.algorithm_seed},
          {"stop", {{"time_s", job.time_s}, {"ftol_rel", job.ftol_rel}, {"xtol_rel", job.xtol_rel}}},
          {"polish", job.polish ? stage(*job.polish) : json()},
          {"robustness",
           {{"seeds", job.robustness_seeds}, {"scenarios", scenarios_json(job.held_out)}, {"finer_step", job.finer_step}}}};
  const auto drawn = [](const std::vector<Scenario>& list) {
    return std::any_of(list.begin(), list.end(), [](const Scenario& x) { return x.random.has_value(); });
  };
  const bool validation_drawn = job.validation && drawn(job.validation->scenarios);
  if (drawn(s.scenarios) || drawn(job.held_out) || validation_drawn) out["draw_seed"] = s.draw_seed;
  if (const auto& v = job.validation) {
    out["validation"] = {{"seeds", v->seeds}, {"scenarios", scenarios_json(v->scenarios)}, {"top", v->top}};
  }
  if (job.run_time_limit_s) out["run_time_limit_s"] = *job.run_time_limit_s;  // only when given, as below
  if (const auto& a = s.over_runs) {  // only when given: older jobs' job.json stays as it was
    out["objective"].erase("over_scenarios");
    out["objective"]["aggregate"] = to_string(a->kind);
    if (a->kind == AggregateKind::cvar) out["objective"]["alpha"] = a->alpha;
    if (a->kind == AggregateKind::quantile) out["objective"]["q"] = a->q;
  }
  // The base's text names a playback's files only: their content too, so that a changed
  // table refuses to resume the old evaluations.
  if (const PlaybackConfig& p = job.base.controller.playback; job.base.controller.type == "playback") {
    out["base_playback"] = {{"file", playback_forces_csv(p)}, {"start_file", playback_start_csv(p)}};
  }
  // ... and controller D's gait, by its checksum (a gait is a megabyte of text).
  if (job.base.controller.type == "gait_follower") {
    out["base_gait"] = {{"file_checksum", checksum(gait_csv(job.base.controller.gait_follower.gait))}};
  }
  return out;
}

}  // namespace wormtune
