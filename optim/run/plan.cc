#include "optim/run/plan.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "optim/run/yaml_reader.h"
#include "wormtune/config_yaml.h"
#include "wormtune/pipe.h"

namespace wormtune {
namespace {

constexpr double kMaxStartOffset = 1e-3;  // m; Plan::start_offset_m

// Does `check` (a parse or validation of the base's config) with its errors naming the keys
// as the plan has them: base.<key>.
template <class Check>
auto in_base(const Check& check) {
  try {
    return check();
  } catch (const ConfigError& e) {
    if (e.key().empty()) throw;
    throw ConfigError(e.where(), "base." + e.key(), e.problem());
  }
}

// Reads a plan's YAML, naming the origin and the line of each node in its errors.
class PlanReader : YamlReader {
 public:
  using YamlReader::YamlReader;

  Plan read() const;

 private:
  double read_start_offset(const YAML::Node& node) const {
    const std::string expected =
        "a number of metres in [0, 0.001] (a perturbation of the start; the start itself is "
        "base.body.start_m)";
    const double offset = read_number(node, "start_offset_m", expected);
    if (!(offset >= 0.0 && offset <= kMaxStartOffset)) {
      fail(node, "start_offset_m", "expected " + expected + ", got '" + YAML::Dump(node) + "'");
    }
    return offset;
  }

  PlanPipe read_pipe(const YAML::Node& node, const std::string& key, const std::string& base) const {
    if (node.IsScalar()) {
      const std::string name = read_string(node, key);
      if (name != "paper_narrowing" && name != "straight") {
        fail(node, key, "expected a pipe preset (paper_narrowing, straight) or a map of pipe keys with a name");
      }
      return preset_pipe(name);
    }
    if (!node.IsMap()) fail(node, key, "expected a pipe preset's name or a map of pipe keys with a name");
    if (!node["name"]) fail(node, key + ".name", "missing; a pipe map needs a name (it names the runs)");
    PlanPipe pipe{.name = read_name(node["name"], key + ".name"), .config = {}};
    YAML::Node keys(YAML::NodeType::Map);
    for (const auto& entry : node) {
      if (entry.first.Scalar() != "name") keys[entry.first] = entry.second;
    }
    std::vector<std::string> overrides;
    std::map<std::string, std::string> lines;
    flatten(keys, "pipe.", key, overrides, lines);
    pipe.config = with_overrides(base, overrides, lines, node, key, "pipe.").pipe;
    return pipe;
  }

  std::vector<PlanPipe> read_pipes(const YAML::Node& node, const std::string& key, const std::string& base) const {
    if (!node.IsSequence() || node.size() == 0) {
      fail(node, key, "expected a non-empty list of pipes (paper_narrowing, straight, or pipe maps)");
    }
    std::vector<PlanPipe> pipes;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string item = key + "[" + std::to_string(i) + "]";
      PlanPipe pipe = read_pipe(node[i], item, base);
      for (const PlanPipe& other : pipes) {
        if (other.name == pipe.name) fail(node[i], item, "duplicate pipe");
      }
      pipes.push_back(std::move(pipe));
    }
    return pipes;
  }

  PlanEntry read_entry(const YAML::Node& node, const std::string& key, const std::string& base,
                       const Config& base_config) const {
    if (!node.IsMap()) {
      fail(node, key, "expected a map with name, label, paper, controller, pipes, fit");
    }
    check_keys(node, {"name", "label", "paper", "controller", "pipes", "fit"}, key + ".");
    PlanEntry entry;
    if (!node["name"]) fail(node, key + ".name", "missing; every entry needs a name");
    entry.name = read_name(node["name"], key + ".name");
    if (node["label"]) entry.label = read_string(node["label"], key + ".label");
    // A label is one line of a table (a newline would end the Markdown table row).
    if (entry.label.find_first_of("\n\r|") != std::string::npos)
      fail(node["label"], key + ".label", "must be one line without '|' (it is a cell of comparison.md's tables)");
    if (node["paper"]) {
      entry.paper = read_string(node["paper"], key + ".paper");
      if (entry.paper != "A" && entry.paper != "C") {
        fail(node["paper"], key + ".paper", "expected A or C (the paper's Table 3 columns)");
      }
    }
    entry.controller = base_config.controller;
    if (const YAML::Node c = node["controller"]; c && !c.IsNull()) {
      if (!c.IsMap()) fail(c, key + ".controller", "expected a map of controller keys");
      std::vector<std::string> overrides;
      std::map<std::string, std::string> lines;
      flatten(c, "controller.", key, overrides, lines);
      entry.controller = with_overrides(base, overrides, lines, c, key).controller;
    }
    entry.pipes = node["pipes"] ? read_pipes(node["pipes"], key + ".pipes", base) : default_pipes();
    if (node["fit"]) entry.fit = read_fit(node["fit"], key + ".fit", base_config.body.segments);
    return entry;
  }

  // The fit map's own keys; check_fit looks at the entry it names once all are read.
  PlanFit read_fit(const YAML::Node& node, const std::string& key, int segments) const {
    if (!node.IsMap()) fail(node, key, "expected a map {entry: NAME, segment: 1..n, pipe: PIPE}");
    check_keys(node, {"entry", "segment", "pipe"}, key + ".");
    PlanFit fit;
    if (!node["entry"]) fail(node, key + ".entry", "missing; name the entry whose output is fitted");
    fit.entry = read_name(node["entry"], key + ".entry");
    if (const YAML::Node s = node["segment"]) {
      const std::string expected = "a segment number 1.." + std::to_string(segments) + " (from the tail)";
      const double segment = read_number(s, key + ".segment", expected);
      if (!(segment >= 1 && segment <= segments && segment == std::floor(segment))) {
        fail(s, key + ".segment", "expected " + expected + ", got '" + YAML::Dump(s) + "'");
      }
      fit.segment = static_cast<int>(segment);
    }
    if (node["pipe"]) fit.pipe = read_name(node["pipe"], key + ".pipe");
    return fit;
  }

  // A fitted entry is a sine; its source another entry, an SHC one, not itself fitted,
  // that runs in the fit's pipe.
  void check_fit(const Plan& plan, const PlanEntry& entry, const YAML::Node& node, const std::string& key) const {
    const PlanFit& fit = *entry.fit;
    if (entry.controller.type != "sine") {
      fail(node, key, "a fitted entry's controller.type must be sine, not " + entry.controller.type);
    }
    const auto source = std::find_if(plan.entries.begin(), plan.entries.end(),
                                     [&](const PlanEntry& e) { return e.name == fit.entry; });
    if (source == plan.entries.end() || source->name == entry.name) {
      fail(node["entry"], key + ".entry", "expected the name of another entry of the plan, got '" + fit.entry + "'");
    }
    if (!is_stochastic(source->controller)) {
      fail(node["entry"], key + ".entry",
           "'" + fit.entry + "' is a " + source->controller.type +
               " controller; the fit's source must be an SHC one (shc, shc_feedback)");
    }
    if (std::none_of(source->pipes.begin(), source->pipes.end(),
                     [&](const PlanPipe& p) { return p.name == fit.pipe; })) {
      fail(node["pipe"] ? node["pipe"] : node, key + ".pipe",
           "'" + fit.entry + "' does not run in the pipe '" + fit.pipe + "'");
    }
  }
};

Plan PlanReader::read() const {
  const YAML::Node root = load();  // const: lookups of absent keys must not insert them
  // An empty plan is at its first line.
  const std::string top = root.Mark().is_null() ? origin() + ":1" : at(root);
  if (!root.IsMap()) {
    throw ConfigError(top + ": the plan must be a map of the keys base, seeds, start_offset_m, runs, run_time_limit_s");
  }
  // section_text cuts the base out line by line: that needs one top-level key per line.
  if (root.Style() == YAML::EmitterStyle::Flow) {
    throw ConfigError(top + ": write the plan in block style, one top-level key per line");
  }
  check_keys(root, {"base", "seeds", "start_offset_m", "runs", "run_time_limit_s"}, "");

  Plan plan;
  std::string base;
  if (const YAML::Node b = root["base"]; b && !b.IsNull()) {
    if (!b.IsMap()) fail(b, "base", "expected a map of config keys");
    for (const auto& entry : b) {
      if (entry.first.Scalar() == "pipe") {
        fail(entry.first, "base.pipe", "the pipes are chosen per entry (runs[].pipes)");
      }
      if (entry.first.Scalar() == "output" && entry.second.IsMap() && entry.second["dir"]) {
        fail(entry.second["dir"], "base.output.dir",
             "each run writes to a directory of its own under reproduce's --out");
      }
    }
    base = section_text(root, b);
  }
  plan.base = in_base([&] { return parse_config(base, origin()); });
  plan.seeds = root["seeds"] ? read_seeds(root["seeds"], "seeds", Plan::max_seeds) : std::vector<std::uint64_t>{1};
  if (root["start_offset_m"]) plan.start_offset_m = read_start_offset(root["start_offset_m"]);
  if (root["run_time_limit_s"]) plan.run_time_limit_s = read_run_time_limit(root["run_time_limit_s"]);

  const YAML::Node runs = read_list(root, "runs", "a non-empty list of entries");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string key = "runs[" + std::to_string(i) + "]";
    PlanEntry entry = read_entry(runs[i], key, base, plan.base);
    for (const PlanEntry& other : plan.entries) {
      if (other.name == entry.name) fail(runs[i], key + ".name", "duplicate name '" + entry.name + "'");
    }
    plan.entries.push_back(std::move(entry));
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string key = "runs[" + std::to_string(i) + "]";
    if (plan.entries[i].fit) check_fit(plan, plan.entries[i], runs[i]["fit"], key + ".fit");
  }
  return plan;
}

// A run's config as expand() made it: what can go wrong there comes from the base (say a
// body that the k-th start offset moves into the narrowing's wall).
void validate_run(const PlannedRun& run, std::size_t k, const Plan& plan) {
  const std::string offset = k > 0 && plan.start_offset_m > 0.0
                                 ? ", started " + std::to_string(k) + " start_offset_m further along"
                                 : "";
  in_base([&] { validate(run.config, plan.origin + " (run " + run.title + offset + ")"); });
}

}  // namespace

PlanPipe preset_pipe(const std::string& preset) {
  return {preset, preset == "paper_narrowing" ? paper_narrowing_pipe() : PipeConfig{}};
}

std::vector<PlanPipe> default_pipes() { return {preset_pipe("paper_narrowing"), preset_pipe("straight")}; }

Plan load_plan(const std::filesystem::path& file) {
  return parse_plan(read_input(file, "plan file"), file.string());
}

Plan parse_plan(const std::string& yaml, const std::string& origin) {
  Plan plan = PlanReader(yaml, origin).read();
  plan.origin = origin;
  return plan;
}

bool is_stochastic(const ControllerConfig& controller) { return controller.type != "sine"; }

bool runs_per_seed(const Plan& plan, const PlanEntry& entry) {
  return is_stochastic(entry.controller) || plan.start_offset_m > 0.0;
}

std::vector<PlannedRun> expand(const Plan& plan, const std::filesystem::path& out) {
  std::vector<PlannedRun> runs;
  std::map<std::string, std::string> named;  // run name -> the entry and pipe that made it
  for (std::size_t e = 0; e < plan.entries.size(); ++e) {
    const PlanEntry& entry = plan.entries[e];
    std::vector<std::optional<std::uint64_t>> seeds = {std::nullopt};
    if (runs_per_seed(plan, entry)) {
      if (plan.seeds.empty()) throw ConfigError("plan: no seeds for " + entry.name);
      seeds.assign(plan.seeds.begin(), plan.seeds.end());
    }
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      const auto& seed = seeds[k];
      for (const PlanPipe& pipe : entry.pipes) {
        const std::string where = pipe.name == "paper_narrowing" ? "narrowing" : pipe.name;
        const std::string seed_text = seed ? std::to_string(*seed) : "";
        PlannedRun run;
        run.name = entry.name + (seed ? "_seed" + seed_text : "") + "_" + where;
        run.title = entry.name + (seed ? " seed " + seed_text : "") + " " + where;
        run.config = plan.base;
        run.entry = e;
        run.pipe = pipe.name;
        run.seed = seed;
        run.config.controller = entry.controller;
        run.config.pipe = pipe.config;
        if (seed) run.config.seed = *seed;
        run.config.body.start_m += static_cast<double>(k) * plan.start_offset_m;
        run.config.output.dir = (out / run.name).string();
        validate_run(run, k, plan);
        const std::string made = "runs[" + std::to_string(e) + "] (" + entry.name + ") in pipe " + pipe.name;
        if (const auto [it, fresh] = named.emplace(run.name, made); !fresh) {
          throw ConfigError(plan.origin + ": runs[" + std::to_string(e) + "].name: " + it->second + " and " + made +
                            " both make a run named " + run.name + ": rename an entry or a pipe");
        }
        runs.push_back(std::move(run));
      }
    }
  }
  return runs;
}

}  // namespace wormtune
