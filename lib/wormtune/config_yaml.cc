#include "wormtune/config_yaml.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <concepts>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "wormtune/contact_state.h"
#include "wormtune/gait_table.h"
#include "wormtune/pipe.h"
#include "wormtune/playback_table.h"
#include "wormtune/segment.h"

namespace wormtune {
namespace {

using Table = std::vector<std::array<double, 2>>;
constexpr double inf = std::numeric_limits<double>::infinity();

// ---- Rules ------------------------------------------------------------------------------

// The allowed values of a number: an interval, optionally without 0. NaN and the
// infinities are never allowed.
struct Range {
  double lo = -inf;
  double hi = inf;
  bool lo_open = false;
  bool hi_open = false;
  bool nonzero = false;
};

constexpr Range any_finite{};
constexpr Range positive{.lo = 0, .lo_open = true};
constexpr Range non_negative{.lo = 0};
constexpr Range unit_open{.lo = 0, .hi = 1, .lo_open = true, .hi_open = true};
constexpr Range nonzero{.nonzero = true};
constexpr Range segment_count{.lo = 3, .hi = 10000};
// Bounds where a physical range exists (docs/configuration.md), some 10^3 to
// 10^4 times the paper's values: beyond them a run only meets the solver's limits (a
// force of -1e308 N failed there as a solver_failure), and the user should hear the key.
constexpr double kMaxForce_N = 1e5;  // the paper's forces stay within 100 N, its K is 13 N
constexpr Range force{.lo = -kMaxForce_N, .hi = kMaxForce_N};
constexpr Range force_size{.lo = 0, .hi = kMaxForce_N};
constexpr Range positive_force{.lo = 0, .hi = kMaxForce_N, .lo_open = true};
constexpr Range torsion_stiffness{.lo = 0, .hi = 1e4};  // N m/rad; the paper's is 1
constexpr Range damping{.lo = 0, .hi = 1e4};            // N s/m; the default is 0.1
// Positions within 10 km of the entrance (a body started 10 km before it ran as usual; one
// at -1e30 m, where a position's round-off dwarfs a step's motion, failed in the solver).
constexpr Range position{.lo = -1e4, .hi = 1e4};
// A narrowing's place and length, m: any pipe's, and far from where sampling its pieces
// (their length times a count) would overflow.
constexpr Range narrowing_start{.lo = -1e9, .hi = 1e9};
constexpr Range narrowing_length{.lo = 0, .hi = 1e9, .lo_open = true};
// The SHC's alpha (1/s: a time constant of 1 us or more), gamma and zeta; the paper's 200, 3, 0.025.
constexpr Range shc_gain{.lo = 0, .hi = 1e6, .lo_open = true};
constexpr Range shc_coupling{.lo = 0, .hi = 1e6};
constexpr Range control_period{.lo = 0, .hi = 1, .lo_open = true};  // s: the gait's period is about 1 s
// s: t / period_s stays finite over any run (a denormal period made the forces NaN).
constexpr Range playback_period{.lo = 1e-6, .hi = 1e9};
constexpr Range feedback_gain{.lo = 0, .hi = 1};        // eta = eps + kappa N^p; the paper's 3e-6
// The SHC's baseline noise: activations live in [0, 1] (1e300 overflowed the integrator).
constexpr Range shc_noise{.lo = 0, .hi = 1};
constexpr Range feedback_power{.lo = 0, .hi = 10, .lo_open = true};  // the paper's 1.5
constexpr Range wave_count{.lo = 1};
// Controller D's gains and thresholds (README of docs/follower.md gives their physics).
constexpr Range stiffness_gain{.lo = 0, .hi = 1e6};          // N/m; the segment springs are 500..5000 N/m
constexpr Range rate_gain{.lo = 0, .hi = 1e4};               // N s/m; a node's mass is 0.1 kg
constexpr Range normal_gain{.lo = 0, .hi = 1e4};             // 1/s; must stay below 1/control period
constexpr Range slip_gain{.lo = 0, .hi = 1e8};               // N/m of slip per control period
constexpr Range friction_margin{.lo = 0, .hi = 1, .lo_open = true};
constexpr Range friction_estimate{.lo = 0, .hi = 2, .lo_open = true};
constexpr Range steep_slope{.lo = 0};                            // x mu; large: never steep
constexpr Range touch_force{.lo = 0, .hi = 1e3, .lo_open = true};  // N
constexpr Range search_speed{.lo = 0, .hi = 1, .lo_open = true};   // m/s
constexpr Range wait_time{.lo = 0, .hi = 10};                      // s
constexpr Range rate_scale{.lo = 1, .hi = 10};

// The allowed values of a string; none listed means any non-empty string.
struct Choices {
  std::span<const std::string_view> allowed;
};

constexpr std::array<std::string_view, 2> pipe_presets{"straight", "paper_narrowing"};
constexpr std::array<std::string_view, 2> contact_rules{"paper", "complementarity"};
constexpr std::array<std::string_view, 5> controller_types{"sine", "shc", "shc_feedback", "playback", "gait_follower"};
constexpr std::array<std::string_view, 2> fbar_kinds{"dwell", "cycle"};
constexpr Choices any_text{};

// ---- The field list ---------------------------------------------------------------------

// The one map between Config and YAML: every field with its dotted key and its rule,
// each exactly once. Loading, writing, the unknown-key check and validation all walk it.
// Fields without a rule (bool, seed) accept every value of their type; the two lists
// carry their rules in Checker.
template <class C, class V>
requires std::same_as<std::remove_const_t<C>, Config>
void visit_fields(C& c, V& v) {
  v("seed", c.seed);

  auto& body = c.body;
  v("body.segments", body.segments, segment_count);
  v("body.node_mass_kg", body.node_mass_kg, positive);
  v("body.link_length_m", body.link_length_m, positive);
  v("body.spring_K_N", body.spring_K_N, positive_force);
  v("body.torsion_k_Nm_per_rad", body.torsion_k_Nm_per_rad, torsion_stiffness);
  v("body.damping_Ns_per_m", body.damping_Ns_per_m, damping);
  v("body.initial_length_m", body.initial_length_m, positive);
  v("body.start_m", body.start_m, position);

  auto& friction = c.friction;
  v("friction.mu_static", friction.mu_static, non_negative);
  v("friction.mu_kinetic", friction.mu_kinetic, non_negative);
  v("friction.mu_kinetic_backward", friction.mu_kinetic_backward, any_finite);

  auto& pipe = c.pipe;
  v("pipe.preset", pipe.preset, Choices{pipe_presets});
  v("pipe.length_m", pipe.length_m, positive);
  v("pipe.radius_m", pipe.radius_m, positive);
  v("pipe.narrowings", pipe.narrowings);
  v("pipe.table", pipe.table);

  auto& contact = c.contact;
  v("contact.new_contact_rule", contact.new_contact_rule, Choices{contact_rules});
  v("contact.new_contact_slide_speed_mps", contact.new_contact_slide_speed_mps, non_negative);

  auto& ctrl = c.controller;
  v("controller.type", ctrl.type, Choices{controller_types});
  v("controller.sine.amplitude_N", ctrl.sine.amplitude_N, force_size);
  v("controller.sine.offset_N", ctrl.sine.offset_N, force);
  v("controller.sine.clip_N", ctrl.sine.clip_N, positive_force);
  v("controller.sine.frequency_Hz", ctrl.sine.frequency_Hz, positive);
  v("controller.sine.waves", ctrl.sine.waves, nonzero);
  v("controller.sine.ramp_s", ctrl.sine.ramp_s, non_negative);
  v("controller.sine.ramp_offset", ctrl.sine.ramp_offset);
  v("controller.shc.alpha_per_s", ctrl.shc.alpha_per_s, shc_gain);
  v("controller.shc.gamma", ctrl.shc.gamma, shc_gain);
  v("controller.shc.zeta", ctrl.shc.zeta, shc_coupling);
  v("controller.shc.eps", ctrl.shc.eps, shc_noise);
  v("controller.shc.threshold", ctrl.shc.threshold, unit_open);
  v("controller.shc.waves", ctrl.shc.waves, wave_count);
  v("controller.anchor.G_max_N", ctrl.anchor.G_max_N, force_size);
  v("controller.anchor.P_s_N_per_m_s", ctrl.anchor.P_s_N_per_m_s, non_negative);
  v("controller.anchor.P_N_per_s", ctrl.anchor.P_N_per_s, non_negative);
  v("controller.anchor.eps_slip_m", ctrl.anchor.eps_slip_m, non_negative);
  v("controller.anchor.N_set_N", ctrl.anchor.N_set_N, force_size);
  v("controller.anchor.onset_after_decrement", ctrl.anchor.onset_after_decrement);
  v("controller.anchor.limit_jumps", ctrl.anchor.limit_jumps);
  v("controller.limits.max_N", ctrl.limits.max_N, force);
  v("controller.limits.min_N", ctrl.limits.min_N, force);
  v("controller.limits.max_rise_N", ctrl.limits.max_rise_N, positive_force);
  v("controller.limits.max_drop_N", ctrl.limits.max_drop_N, positive_force);
  v("controller.progress.R_N", ctrl.progress.R_N, positive_force);
  v("controller.progress.c1", ctrl.progress.c1, any_finite);
  v("controller.progress.c2", ctrl.progress.c2, any_finite);
  v("controller.progress.fbar", ctrl.progress.fbar, Choices{fbar_kinds});
  v("controller.progress.fbar_scale", ctrl.progress.fbar_scale, positive);
  v("controller.progress.jacobian_ratio", ctrl.progress.jacobian_ratio);
  v("controller.feedback.kappa", ctrl.feedback.kappa, feedback_gain);
  v("controller.feedback.p", ctrl.feedback.p, feedback_power);
  v("controller.playback.file", ctrl.playback.file);  // checked as it is read (read_playback_files)
  v("controller.playback.period_s", ctrl.playback.period_s, playback_period);
  v("controller.playback.start_file", ctrl.playback.start_file);
  auto& d = ctrl.gait_follower;
  v("controller.gait_follower.file", d.file);  // checked as it is read (read_gait_follower_file)
  v("controller.gait_follower.length_gain_N_per_m", d.length_gain_N_per_m, stiffness_gain);
  v("controller.gait_follower.rate_gain_N_s_per_m", d.rate_gain_N_s_per_m, rate_gain);
  v("controller.gait_follower.normal_gain_per_s", d.normal_gain_per_s, normal_gain);
  v("controller.gait_follower.slip_gain_N_per_m", d.slip_gain_N_per_m, slip_gain);
  v("controller.gait_follower.friction_margin", d.friction_margin, friction_margin);
  v("controller.gait_follower.mu_static_estimate", d.mu_static_estimate, friction_estimate);
  v("controller.gait_follower.steep_slope", d.steep_slope, steep_slope);
  v("controller.gait_follower.touch_normal_N", d.touch_normal_N, touch_force);
  v("controller.gait_follower.search_speed_mps", d.search_speed_mps, search_speed);
  v("controller.gait_follower.search_floor_m", d.search_floor_m, positive);
  v("controller.gait_follower.max_wait_s", d.max_wait_s, wait_time);
  v("controller.gait_follower.closure", d.closure);
  v("controller.gait_follower.max_rate_scale", d.max_rate_scale, rate_scale);

  auto& sim = c.sim;
  v("sim.duration_s", sim.duration_s, positive);
  v("sim.dt_max_s", sim.dt_max_s, positive);
  v("sim.dt_min_s", sim.dt_min_s, positive);
  v("sim.control_dt_s", sim.control_dt_s, control_period);
  v("sim.event_dt_s", sim.event_dt_s, positive);
  v("sim.stop_at_pipe_end", sim.stop_at_pipe_end);

  v("output.dir", c.output.dir, any_text);
  v("output.every_s", c.output.every_s, positive);
}

// One entry of pipe.narrowings; its keys are relative to the entry and all required.
template <class N, class V>
requires std::same_as<std::remove_const_t<N>, Narrowing>
void visit_fields(N& n, V& v) {
  v("start_m", n.start_m, narrowing_start);
  v("length_m", n.length_m, narrowing_length);
  v("min_radius_m", n.min_radius_m, positive);
}

// ---- Formatting and errors --------------------------------------------------------------

// Shortest text that reads back to the same double. A '.' is added to exponent forms
// ("1e-07" -> "1.0e-07") because YAML 1.1 readers (PyYAML) take "1e-07" for a string.
std::string format_number(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  std::array<char, 32> buf{};
  const auto end = std::to_chars(buf.data(), buf.data() + buf.size(), x).ptr;
  std::string s(buf.data(), end);
  const auto e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return s;
}

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ", ") + item;
  return s;
}

[[noreturn]] void fail(const std::string& where, const std::string& key, const std::string& what) {
  throw ConfigError(where, key, what);
}

// Where a YAML value came from, for error messages.
struct Source {
  std::string name;  // the file, or the file and the --set text
  bool has_lines;    // whether node marks are lines of `name` (not of a --set value)

  std::string at(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    return has_lines && !mark.is_null() ? name + ":" + std::to_string(mark.line + 1) : name;
  }
};

// Describes what a node holds, for "expected X, got Y".
std::string describe_node(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(node.size()) + (node.size() == 1 ? " item" : " items");
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    default:
      return "nothing (null)";
  }
}

// "> 0", "in (0, 1)", ...; empty when any finite number is allowed.
std::string describe(const Range& r) {
  std::string s;
  if (r.hi < inf) {
    s = std::string("in ") + (r.lo_open ? "(" : "[") + format_number(r.lo) + ", " +
        format_number(r.hi) + (r.hi_open ? ")" : "]");
  } else if (r.lo > -inf) {
    s = (r.lo_open ? "> " : ">= ") + format_number(r.lo);
  }
  if (r.nonzero) s += s.empty() ? "!= 0" : " and != 0";
  return s;
}

bool allows(const Range& r, double x) {
  return std::isfinite(x) && (r.lo_open ? x > r.lo : x >= r.lo) &&
         (r.hi_open ? x < r.hi : x <= r.hi) && !(r.nonzero && x == 0);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}

// ---- Known keys -------------------------------------------------------------------------

// The dotted keys of a struct's fields (collected from visit_fields) and the sections
// (key prefixes such as "controller.sine") between them.
class KeySet {
 public:
  template <class S>
  static KeySet of() {
    S defaults{};
    KeySet keys;
    visit_fields(defaults, keys);
    return keys;
  }

  template <class T, class... Rule>
  void operator()(std::string_view key, const T&, const Rule&...) {
    leaves_.emplace_back(key);
  }

  const std::vector<std::string>& leaves() const { return leaves_; }
  bool is_leaf(const std::string& key) const {
    return std::find(leaves_.begin(), leaves_.end(), key) != leaves_.end();
  }
  bool is_section(const std::string& key) const { return !children(key + ".").empty(); }

  // The distinct names directly under `section` (which is "" or ends with '.').
  std::vector<std::string> children(const std::string& section) const {
    std::vector<std::string> names;
    for (const auto& leaf : leaves_) {
      if (!leaf.starts_with(section)) continue;
      std::string name =
          leaf.substr(section.size(), leaf.find('.', section.size()) - section.size());
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    return names;
  }

  // The known key or section nearest to `key` within edit distance 2, or "".
  std::string closest(const std::string& key) const {
    std::string best;
    std::size_t best_distance = 3;
    for (const auto& leaf : leaves_) {
      for (auto dot = leaf.find('.');; dot = leaf.find('.', dot + 1)) {
        const std::string candidate = leaf.substr(0, dot);  // each section, then the leaf
        const std::size_t d = edit_distance(key, candidate);
        if (d < best_distance) {
          best = candidate;
          best_distance = d;
        }
        if (dot == std::string::npos) break;
      }
    }
    return best;
  }

  // "unknown key (did you mean ...?); allowed in <section>: ..." for `key` (relative to the set).
  // The keys allowed are those of the deepest known section the key lies in.
  std::string unknown(const std::string& key, const std::string& prefix) const {
    const std::string near = closest(key);
    std::string section;
    for (auto dot = key.find('.'); dot != std::string::npos && is_section(key.substr(0, dot));
         dot = key.find('.', dot + 1))
      section = key.substr(0, dot + 1);
    std::string where = prefix + section;
    if (!where.empty()) where.pop_back();  // the trailing '.'
    return "unknown key" + (near.empty() ? "" : " (did you mean '" + prefix + near + "'?)") + "; allowed " +
           (where.empty() ? "at the top" : "in " + where) + ": " + join(children(section));
  }

 private:
  std::vector<std::string> leaves_;
};

const KeySet& config_keys() {
  static const KeySet keys = KeySet::of<Config>();
  return keys;
}

const KeySet& narrowing_keys() {
  static const KeySet keys = KeySet::of<Narrowing>();
  return keys;
}

// Rejects, at any depth of `map`, keys that `keys` does not know, duplicates, and
// sections that are not maps. `prefix` is prepended to keys in messages.
void check_keys(const YAML::Node& map, const KeySet& keys, const std::string& prefix,
                const Source& source, const std::string& section = "") {
  std::set<std::string> seen;
  for (const auto& entry : map) {
    const YAML::Node& name = entry.first;
    const YAML::Node& value = entry.second;
    if (!name.IsScalar()) fail(source.at(name), prefix + section, "a key must be a plain name");
    const std::string key = section + name.Scalar();
    const std::string shown = prefix + key;
    if (name.Scalar().find('.') != std::string::npos) {
      fail(source.at(name), shown, "a key may not contain '.'; write nested maps instead");
    }
    if (!seen.insert(name.Scalar()).second) fail(source.at(name), shown, "duplicate key");
    if (keys.is_leaf(key)) continue;
    if (!keys.is_section(key)) fail(source.at(name), shown, keys.unknown(key, prefix));
    if (value.IsMap()) {
      check_keys(value, keys, prefix, source, key + ".");
    } else if (!value.IsNull()) {
      fail(source.at(value), shown,
           "expected a map of the keys " + join(keys.children(key + ".")) + ", got " +
               describe_node(value));
    }
  }
}

// ---- Loading ----------------------------------------------------------------------------

// The location each key was set at, so validation can point at the line.
class Locations {
 public:
  explicit Locations(std::string origin) : origin_(std::move(origin)) {}
  void set(const std::string& key, std::string where) { where_[key] = std::move(where); }
  bool has(const std::string& key) const { return where_.contains(key); }
  std::string operator()(const std::string& key) const {
    const auto it = where_.find(key);
    return it == where_.end() ? origin_ : it->second;
  }

 private:
  std::string origin_;
  std::map<std::string, std::string> where_;
};

using Where = std::function<std::string(const std::string& key)>;

// A --set value, which replaces whatever the file has at its key.
struct Override {
  YAML::Node value;
  Source source;
};
using Overrides = std::map<std::string, Override>;

// YAML::LoadAll without its endless loop: after a stray ',' outside a flow collection,
// yaml-cpp 0.7's parser reports an empty document without consuming the ',', and LoadAll
// asks for the next one forever, allocating as it goes (jbeder/yaml-cpp#1040). So the
// documents are walked once first: one that starts where the last one did is that case.
std::vector<YAML::Node> load_all(const std::string& text) {
  struct DocumentStarts : YAML::EventHandler {
    std::vector<YAML::Mark> marks;
    void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  };
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  while (parser.HandleNextDocument(starts)) {
    const auto& m = starts.marks;
    if (m.size() >= 2 && m.back().pos == m[m.size() - 2].pos) {
      const auto pos = static_cast<std::size_t>(m.back().pos);
      throw YAML::ParserException(m.back(), "unexpected '" + text.substr(pos, 1) + "'");
    }
  }
  return YAML::LoadAll(text);
}

YAML::Node parse_yaml(const std::string& text, const Source& source, const std::string& key) {
  auto error = [&key](const std::string& where, const std::string& problem) {
    return key.empty() ? ConfigError(where + ": " + problem) : ConfigError(where, key, problem);
  };
  try {
    std::vector<YAML::Node> documents = load_all(text);
    while (documents.size() > 1 && documents.back().IsNull()) documents.pop_back();  // a trailing ---
    if (documents.size() > 1) {
      throw error(source.at(documents[1]), "holds " + std::to_string(documents.size()) +
                                               " YAML documents (separated by ---): a config is one document");
    }
    return documents.empty() ? YAML::Node() : documents.front();
  } catch (const YAML::ParserException& e) {
    const std::string where =
        source.has_lines ? source.name + ":" + std::to_string(e.mark.line + 1) : source.name;
    throw error(where, "invalid YAML: " + yaml_problem(e));
  }
}

// How a --set names itself where a key was set: "file, --set key=value".
constexpr std::string_view kSetMarker = ", --set ";

Overrides parse_overrides(std::span<const std::string> texts, const std::string& origin) {
  Overrides overrides;
  for (const auto& text : texts) {
    const Source source{origin + std::string(kSetMarker) + text, false};
    const auto eq = text.find('=');
    if (eq == std::string::npos) {
      throw ConfigError(source.name + ": expected dotted.key=value, found no '='");
    }
    const std::string key = text.substr(0, eq);
    const KeySet& keys = config_keys();
    if (keys.is_section(key)) fail(source.name, key, "is a section; --set its keys one by one");
    if (const auto bracket = key.find('['); bracket != std::string::npos && keys.is_leaf(key.substr(0, bracket))) {
      const std::string list = key.substr(0, bracket);
      const std::string example = list == "pipe.table" ? "[[0, 0.038], [0.7, 0.038], [0.86, 0.027], [1.02, 0.038]]"
                                                       : "[{start_m: 0.5, length_m: 0.2, min_radius_m: 0.03}]";
      fail(source.name, key,
           "list entries cannot be set one by one; set the whole list, e.g. --set '" + list + "=" + example + "'");
    }
    if (!keys.is_leaf(key)) fail(source.name, key, keys.unknown(key, ""));
    overrides.insert_or_assign(key, Override{parse_yaml(text.substr(eq + 1), source, key), source});
  }
  return overrides;
}

// Quoted scalars and explicit !!str are strings even when they look like numbers.
bool is_string_scalar(const YAML::Node& node) {
  return node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str";
}

// Reads the values a YAML map holds into the fields visit_fields hands it; absent keys
// keep their current values, or are an error if `required` (for narrowing entries).
class Loader {
 public:
  Loader(const YAML::Node& map, const Source& source, std::string prefix, Locations& locations,
         const Overrides* overrides, bool required)
      : map_(map),
        source_(source),
        prefix_(std::move(prefix)),
        locations_(locations),
        overrides_(overrides),
        required_(required) {}

  template <class T, class... Rule>
  void operator()(std::string_view key, T& field, const Rule&...) {
    const std::string full = prefix_ + std::string(key);
    if (overrides_ != nullptr) {
      if (const auto it = overrides_->find(full); it != overrides_->end()) {
        locations_.set(full, it->second.source.name);
        read(it->second.value, field, full, it->second.source);
        return;
      }
    }
    const auto found = lookup(std::string(key));
    if (!found) {
      if (required_) {
        fail(source_.at(map_), full,
             "missing; every entry needs " + join(narrowing_keys().leaves()));
      }
      return;
    }
    const auto& [name, value] = *found;
    locations_.set(full, source_.at(name));
    read(value, field, full, source_);
  }

 private:
  // The key node and the value at a dotted key, if present. check_keys has made sure every
  // section on the way is a map or null.
  std::optional<std::pair<YAML::Node, YAML::Node>> lookup(const std::string& key) const {
    YAML::Node map = map_;
    std::size_t begin = 0;
    while (true) {
      const auto dot = key.find('.', begin);
      const std::string part = key.substr(begin, dot - begin);
      if (!map.IsMap()) return std::nullopt;
      const auto entry = std::find_if(map.begin(), map.end(),
                                      [&](const auto& kv) { return kv.first.Scalar() == part; });
      if (entry == map.end()) return std::nullopt;
      if (dot == std::string::npos) return std::pair{entry->first, entry->second};
      map.reset(entry->second);  // reset, not =: assigning a Node would overwrite the tree
      begin = dot + 1;
    }
  }

  [[noreturn]] static void wrong_type(const YAML::Node& node, const std::string& key,
                                      const Source& source, const std::string& expected) {
    fail(source.at(node), key, "expected " + expected + ", got " + describe_node(node));
  }

  static void require_scalar(const YAML::Node& node, const std::string& key, const Source& source,
                             const std::string& expected, bool numeric) {
    if (!node.IsScalar()) wrong_type(node, key, source, expected);
    if (numeric && is_string_scalar(node)) {
      fail(source.at(node), key,
           "expected " + expected + ", got the string \"" + node.Scalar() + "\"");
    }
  }

  static void read(const YAML::Node& node, double& x, const std::string& key,
                   const Source& source) {
    require_scalar(node, key, source, "a number", true);
    try {
      x = node.as<double>();
    } catch (const YAML::BadConversion&) {  // yaml-cpp's message has no key and no line
      wrong_type(node, key, source, "a number");
    }
  }

  // Integers are parsed as decimal: yaml-cpp's own conversion would read "010" as octal.
  template <std::integral T>
  static void read_integer(const YAML::Node& node, T& x, const std::string& key,
                           const Source& source) {
    const std::string expected = std::is_signed_v<T> ? "an integer" : "a non-negative integer";
    require_scalar(node, key, source, expected, true);
    std::string_view text = node.Scalar();
    if (text.starts_with('+')) text.remove_prefix(1);
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), x);
    if (error == std::errc::result_out_of_range) {
      fail(source.at(node), key, expected + " out of range: " + node.Scalar());
    }
    if (error != std::errc() || end != text.data() + text.size()) {
      wrong_type(node, key, source, expected);
    }
  }

  static void read(const YAML::Node& node, int& x, const std::string& key, const Source& source) {
    read_integer(node, x, key, source);
  }

  static void read(const YAML::Node& node, std::uint64_t& x, const std::string& key,
                   const Source& source) {
    read_integer(node, x, key, source);
  }

  // Only YAML 1.2's true/false: yaml-cpp would also take yes/no/on/off/y/n.
  static void read(const YAML::Node& node, bool& x, const std::string& key, const Source& source) {
    require_scalar(node, key, source, "true or false", true);
    const std::string& s = node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") {
      x = true;
    } else if (s == "false" || s == "False" || s == "FALSE") {
      x = false;
    } else {
      wrong_type(node, key, source, "true or false");
    }
  }

  static void read(const YAML::Node& node, std::string& x, const std::string& key,
                   const Source& source) {
    require_scalar(node, key, source, "a string", false);
    x = node.Scalar();
  }

  void read(const YAML::Node& node, std::vector<Narrowing>& list, const std::string& key,
            const Source& source) {
    const std::string expected = "a list of {" + join(narrowing_keys().leaves()) + "} maps";
    if (!node.IsSequence()) wrong_type(node, key, source, expected);
    list.assign(node.size(), Narrowing{});
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string entry_key = key + "[" + std::to_string(i) + "]";
      if (!node[i].IsMap())
        wrong_type(node[i], entry_key, source, "a map of " + join(narrowing_keys().leaves()));
      check_keys(node[i], narrowing_keys(), entry_key + ".", source);
      Loader entry(node[i], source, entry_key + ".", locations_, nullptr, true);
      visit_fields(list[i], entry);
    }
  }

  void read(const YAML::Node& node, Table& table, const std::string& key, const Source& source) {
    if (!node.IsSequence()) wrong_type(node, key, source, "a list of [x_m, r_m] pairs");
    table.assign(node.size(), {});
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string row_key = key + "[" + std::to_string(i) + "]";
      const YAML::Node row = node[i];
      if (!row.IsSequence() || row.size() != 2)
        wrong_type(row, row_key, source, "an [x_m, r_m] pair");
      locations_.set(row_key, source.at(row));
      read(row[0], table[i][0], row_key + "[0]", source);
      read(row[1], table[i][1], row_key + "[1]", source);
    }
  }

  YAML::Node map_;
  const Source& source_;
  std::string prefix_;
  Locations& locations_;
  const Overrides* overrides_;
  bool required_;
};

// ---- Writing ----------------------------------------------------------------------------

// The one key of a controller's section that every run reads, whatever its controller: the
// start of the metrics' post-ramp window (metrics.cc) and of fit-sine's default window.
constexpr std::string_view kReadByEveryRun = "controller.sine.ramp_s";

// Emits each field under its key, opening and closing the nested maps the dotted keys name.
class Writer {
 public:
  // Leaves out the keys under the `skipped` sections ("controller.shc.") but kReadByEveryRun.
  Writer(YAML::Emitter& out, std::vector<std::string> skipped) : out_(out), skipped_(std::move(skipped)) {}

  template <class T, class... Rule>
  void operator()(std::string_view key, const T& x, const Rule&...) {
    for (const std::string& section : skipped_) {
      if (key.starts_with(section) && key != kReadByEveryRun) return;
    }
    std::vector<std::string> sections;
    std::size_t begin = 0;
    for (auto dot = key.find('.'); dot != std::string_view::npos; dot = key.find('.', begin)) {
      sections.emplace_back(key.substr(begin, dot - begin));
      begin = dot + 1;
    }
    enter(sections);
    out_ << YAML::Key << std::string(key.substr(begin)) << YAML::Value;
    emit(x);
  }

  void close() { enter({}); }

 private:
  // Closes the open sections that `sections` does not share, then opens the rest of it.
  void enter(const std::vector<std::string>& sections) {
    std::size_t common = 0;
    while (common < open_.size() && common < sections.size() && open_[common] == sections[common]) {
      ++common;
    }
    for (; open_.size() > common; open_.pop_back()) out_ << YAML::EndMap;
    for (; open_.size() < sections.size(); open_.push_back(sections[open_.size()])) {
      out_ << YAML::Key << sections[open_.size()] << YAML::Value << YAML::BeginMap;
    }
  }

  void emit(double x) { out_ << format_number(x); }
  void emit(int x) { out_ << x; }
  void emit(std::uint64_t x) { out_ << x; }
  void emit(bool x) { out_ << x; }
  void emit(const std::string& x) { out_ << x; }

  void emit(const std::vector<Narrowing>& list) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (const auto& n : list) {
      out_ << YAML::Flow << YAML::BeginMap;
      Writer entry(out_, {});
      visit_fields(n, entry);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }

  void emit(const Table& table) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (const auto& [x, r] : table) {
      out_ << YAML::Flow << YAML::BeginSeq << format_number(x) << format_number(r) << YAML::EndSeq;
    }
    out_ << YAML::EndSeq;
  }

  YAML::Emitter& out_;
  std::vector<std::string> skipped_;
  std::vector<std::string> open_;
};

// ---- Validation -------------------------------------------------------------------------

// Checks each field against the rule visit_fields gives it.
class Checker {
 public:
  Checker(const Where& where, std::string prefix) : where_(where), prefix_(std::move(prefix)) {}

  void operator()(std::string_view key, double x, const Range& r) const {
    if (!allows(r, x)) {
      const std::string d = describe(r);
      fail_at(key,
              "must be a finite number" + (d.empty() ? "" : " " + d) + ", got " + format_number(x));
    }
  }

  void operator()(std::string_view key, int x, const Range& r) const {
    if (!allows(r, x))
      fail_at(key, "must be an integer " + describe(r) + ", got " + std::to_string(x));
  }

  void operator()(std::string_view key, const std::string& s, const Choices& c) const {
    if (c.allowed.empty()) {
      if (s.empty()) fail_at(key, "must not be empty");
    } else if (std::find(c.allowed.begin(), c.allowed.end(), s) == c.allowed.end()) {
      std::vector<std::string> names(c.allowed.begin(), c.allowed.end());
      fail_at(key, "must be one of " + join(names) + ", got '" + s + "'");
    }
  }

  void operator()(std::string_view key, const std::vector<Narrowing>& list) const {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Checker entry(where_, full(key) + "[" + std::to_string(i) + "].");
      visit_fields(list[i], entry);
    }
  }

  // Empty means no table; otherwise >= 2 rows, x strictly increasing, r > 0.
  void operator()(std::string_view key, const Table& table) const {
    if (table.size() == 1) fail_at(key, "must have at least 2 [x_m, r_m] rows (or none), got 1");
    for (std::size_t i = 0; i < table.size(); ++i) {
      const std::string row = std::string(key) + "[" + std::to_string(i) + "]";
      const auto [x, r] = table[i];
      if (!std::isfinite(x)) fail_at(row, "x_m must be a finite number, got " + format_number(x));
      if (!allows(positive, r))
        fail_at(row, "r_m must be a finite number > 0, got " + format_number(r));
      if (i > 0 && !(x > table[i - 1][0])) {
        fail_at(row, "x_m must be greater than the previous row's (" +
                         format_number(table[i - 1][0]) + "): x must increase strictly, got " +
                         format_number(x));
      }
    }
  }

  template <class T>
  void operator()(std::string_view, const T&) const {}  // bool, seed: any value of the type

 private:
  std::string full(std::string_view key) const { return prefix_ + std::string(key); }
  [[noreturn]] void fail_at(std::string_view key, const std::string& what) const {
    fail(where_(full(key)), full(key), what);
  }

  const Where& where_;
  std::string prefix_;
};

// Rules between fields, checked once every field is within its own range.
void check_relations(const Config& c, const Where& where) {
  const auto complain = [&](const std::string& key, const std::string& what) {
    fail(where(key), key, what);
  };
  // The first of `keys` that a --set gave a value (the latest word), else the first the file
  // did (a key left at its default is where the origin is), else the first.
  const auto first_set = [&](std::initializer_list<const char*> keys) -> std::string {
    const std::string unset = where("");
    for (const char* key : keys)
      if (where(key).find(kSetMarker) != std::string::npos) return key;
    for (const char* key : keys)
      if (where(key) != unset) return key;
    return *keys.begin();
  };
  const BodyConfig& b = c.body;
  if (!(b.initial_length_m < 2 * b.link_length_m)) {
    complain("body.initial_length_m",
             "must be < 2 * body.link_length_m = " + format_number(2 * b.link_length_m) +
                 " (a rhombus cannot stretch further), got " + format_number(b.initial_length_m));
  }
  const FrictionConfig& f = c.friction;
  if (f.mu_kinetic > f.mu_static) {
    complain("friction.mu_kinetic",
             "must be <= friction.mu_static = " + format_number(f.mu_static) +
                 " (mu_k > mu_s is not allowed), got " + format_number(f.mu_kinetic));
  }
  if (f.mu_kinetic_backward > f.mu_static) {
    complain("friction.mu_kinetic_backward",
             "must be < 0 (same as mu_kinetic) or in [0, friction.mu_static = " +
                 format_number(f.mu_static) + "] (mu_k > mu_s is not allowed), got " +
                 format_number(f.mu_kinetic_backward));
  }
  const SimConfig& s = c.sim;
  const std::string order =
      " (0 < sim.dt_min_s <= sim.event_dt_s <= sim.dt_max_s <= sim.control_dt_s)";
  if (s.event_dt_s < s.dt_min_s) {
    complain("sim.event_dt_s", "must be >= sim.dt_min_s = " + format_number(s.dt_min_s) + order +
                                   ", got " + format_number(s.event_dt_s));
  }
  if (s.dt_max_s < s.event_dt_s) {
    complain("sim.dt_max_s", "must be >= sim.event_dt_s = " + format_number(s.event_dt_s) + order +
                                 ", got " + format_number(s.dt_max_s));
  }
  if (s.control_dt_s < s.dt_max_s) {
    complain("sim.control_dt_s", "must be >= sim.dt_max_s = " + format_number(s.dt_max_s) + order +
                                     ", got " + format_number(s.control_dt_s));
  }
  // The step clock counts a control period in units of the finest step, in 64 bits.
  if (s.control_dt_s / s.dt_min_s > 0x1p50) {
    complain("sim.dt_min_s", "must be >= sim.control_dt_s / 2^50 = " + format_number(s.control_dt_s * 0x1p-50) +
                                 " (steps are halved at most 50 times within a control period), got " +
                                 format_number(s.dt_min_s));
  }
  // Tick counts are longs, and a run's traces are reserved by them.
  for (const auto& [key, value] : {std::pair{"sim.duration_s", s.duration_s}, {"output.every_s", c.output.every_s}}) {
    if (value / s.control_dt_s > 1e9) {
      complain(key, "must be at most 1e9 control periods (sim.control_dt_s = " + format_number(s.control_dt_s) +
                        " s), got " + format_number(value) + " s");
    }
  }
  const double steps = s.control_dt_s / s.dt_max_s;
  if (std::abs(steps - std::round(steps)) > 1e-9 * steps) {
    complain("sim.control_dt_s",
             "must be an integer multiple of sim.dt_max_s = " + format_number(s.dt_max_s) +
                 ", got " + format_number(s.control_dt_s) + " (" + format_number(steps) +
                 " steps)");
  }
  const ForceLimitConfig& l = c.controller.limits;
  if (!(l.min_N < l.max_N)) {
    complain("controller.limits.min_N",
             "must be < controller.limits.max_N = " + format_number(l.max_N) + ", got " +
                 format_number(l.min_N));
  }
  // The body must start clear of the wall (touching is fine): a segment that starts inside
  // a narrowing would be shot out of it by the first step's impact.
  const Pipe pipe(c.pipe);
  if (const auto [x, r] = pipe.narrowest(); !(r > 0.0)) {
    complain("pipe.narrowings", "overlap so that their depths add up to more than pipe.radius_m: the radius is " +
                                    format_number(r) + " m at x = " + format_number(x) +
                                    " m (it must stay > 0 everywhere)");
  }
  const SegmentLaw law{b.link_length_m, b.spring_K_N};
  const double height = law.height(b.initial_length_m);
  for (int k = 0; k < b.segments; ++k) {
    const double xbar = b.start_m + (k + 0.5) * b.initial_length_m, diameter = 2.0 * pipe.radius(xbar);
    if (height > diameter * (1.0 + 1e-9)) {
      // Blame a key the user set: the body's placement or size, or the pipe's profile.
      complain(first_set({"body.start_m", "body.segments", "body.initial_length_m", "body.link_length_m",
                          "pipe.radius_m", "pipe.narrowings", "pipe.table", "pipe.preset"}),
               "puts segment " + std::to_string(k + 1) + " (of 1.." + std::to_string(b.segments) +
                   ", from the tail) inside the pipe wall: at x = " + format_number(xbar) + " m its height " +
                   format_number(height) + " m exceeds the pipe's diameter " + format_number(diameter) +
                   " m (move the body, lengthen body.initial_length_m, or widen the pipe)");
    }
  }
  // A run that stops at the pipe's far end must start short of it, or it stops before its
  // first step.
  const double head = b.start_m + b.segments * b.initial_length_m;
  if (c.sim.stop_at_pipe_end && !(head <= pipe.length())) {
    const bool tail_outside = !(b.start_m < pipe.length());
    complain(tail_outside ? "body.start_m" : "body.segments",
             "puts the head at x = " + format_number(head) + " m, beyond the pipe's far end at " +
                 format_number(pipe.length()) + " m, where the run stops before its first step" +
                 " (body.segments = " + std::to_string(b.segments) + " of body.initial_length_m = " +
                 format_number(b.initial_length_m) + " m from body.start_m = " + format_number(b.start_m) +
                 " m): shorten or move the body, lengthen the pipe, or set sim.stop_at_pipe_end: false");
  }
  // Eq. 8 needs whole waves of at least 4 nodes: self, predecessor, successor and an
  // inhibited node. Checked here so that B and C fail on the config, not mid-batch.
  const ControllerConfig& ctrl = c.controller;
  const int waves = ctrl.shc.waves;
  if ((ctrl.type == "shc" || ctrl.type == "shc_feedback") &&
      (b.segments % waves != 0 || b.segments / waves < 4)) {
    complain("body.segments",
             "must be a whole multiple of controller.shc.waves = " + std::to_string(waves) +
                 " with at least 4 segments (SHC nodes) per wave (controller.type " + ctrl.type +
                 "), got " + std::to_string(b.segments));
  }
}

// Reads controller.playback's files into the config. A path from the file is relative to its
// directory `dir`, one from a --set to the current directory; both are kept absolute, so
// that to_yaml's text finds them from anywhere.
std::filesystem::path resolve_path(std::string& file, const std::string& key, const std::filesystem::path& dir,
                                   const Locations& where) {
  std::filesystem::path path = file;
  if (path.is_relative() && where(key).find(kSetMarker) == std::string::npos) path = dir / path;
  file = std::filesystem::absolute(path).lexically_normal().string();
  return std::filesystem::path(file);
}

void read_playback_files(PlaybackConfig& p, const std::filesystem::path& dir, const Locations& where) {
  const auto resolve = [&](std::string& file, const std::string& key) { return resolve_path(file, key, dir, where); };
  const std::string table = "controller.playback.file", start = "controller.playback.start_file";
  if (!p.file.empty()) {
    // An invalid period is its own key's error (validate_at), not a t_s grid's.
    const double period = allows(playback_period, p.period_s) ? p.period_s : 0.0;
    p.forces = read_playback_forces(resolve(p.file, table), period, kMaxForce_N, where(table), table);
  }
  if (!p.start_file.empty()) {
    p.start = read_playback_start(resolve(p.start_file, start), where(start), start);
  }
}

// Reads controller.gait_follower.file into the config, its path resolved as a playback's.
void read_gait_follower_file(Config& c, const std::filesystem::path& dir, const Locations& where) {
  GaitFollowerConfig& d = c.controller.gait_follower;
  const std::string key = "controller.gait_follower.file";
  if (d.file.empty()) return;
  const double l0 = allows(positive, c.body.link_length_m) ? c.body.link_length_m : inf;
  d.gait = read_gait_reference(resolve_path(d.file, key, dir, where), l0, kMaxForce_N, where(key), key);
}

// How far a start state's segment on the wall may be clear of it, m: above a gait's
// round-off (the 12 replay starts under results/gait pass), far below any real gap.
constexpr double kContactGap_m = 1e-9;

// A start state (laid out as PlaybackConfig::start, from `file`, which `key` names) against
// the body and the pipe.
void check_start_state(const Config& c, const std::vector<double>& values, const std::string& start,
                       const std::string& file, const Where& where) {
  const BodyConfig& b = c.body;
  const auto complain = [&](const std::string& key, const std::string& what) { fail(where(key), key, what); };
  const std::size_t n = (values.size() - 2) / 6;
  if (n != static_cast<std::size_t>(b.segments)) {
    complain(start, "is the state of " + std::to_string(n) + " segments, but body.segments = " +
                        std::to_string(b.segments) + " (" + file + ")");
  }
  // Every segment in (0, 2 l0) and clear of the wall (an anchor touches it: gap 0 to round-off).
  const SegmentLaw law{b.link_length_m, b.spring_K_N};
  const Pipe pipe(c.pipe);
  for (std::size_t k = 0; k < n; ++k) {
    const double l = values[k + 1] - values[k], xbar = 0.5 * (values[k] + values[k + 1]);
    const std::string segment = "segment " + std::to_string(k + 1);
    if (!(l > 0 && l < 2 * b.link_length_m)) {
      complain(start, "gives " + segment + " the length " + format_number(l) +
                          " m, outside (0, 2 body.link_length_m) (" + file + ")");
    }
    if (law.height(l) > 2.0 * pipe.radius(xbar) * (1.0 + 1e-6)) {
      complain(start, "puts " + segment + " inside the pipe wall at x = " + format_number(xbar) + " m (" +
                          file + ")");
    }
    // The contact columns must agree with the geometry, or the stepper starts from a state
    // it could never reach: a segment on the wall touches it (gap within kContactGap_m, the
    // round-off of a gait's solution), holds its contact point within a segment length of
    // its middle, and is pressed (N >= 0); a free one carries no force.
    const std::size_t mode_at = 2 * (n + 1), anchor_at = mode_at + n, N_at = anchor_at + n, T_at = N_at + n;
    const auto mode = static_cast<ContactState>(static_cast<int>(values[mode_at + k]));
    const double gap = 2.0 * pipe.radius(xbar) - law.height(l), N = values[N_at + k], T = values[T_at + k];
    const std::string i = std::to_string(k + 1), in_file = " (" + file + ")";
    if (!(N >= 0)) complain(start, "gives N" + i + "_N = " + format_number(N) + " N < 0: a wall only pushes" + in_file);
    if (!on_wall(mode)) {
      if (N != 0 || T != 0) {
        complain(start, "gives the free " + segment + " (mode" + i + " = 0) N" + i + "_N = " + format_number(N) +
                            " N and T" + i + "_N = " + format_number(T) + " N: a free segment carries none" + in_file);
      }
      continue;
    }
    if (!(gap <= kContactGap_m)) {
      complain(start, "puts " + segment + " on the wall (mode" + i + " = " + std::to_string(static_cast<int>(mode)) +
                          ") " + format_number(gap) + " m clear of it (at most " + format_number(kContactGap_m) +
                          " m)" + in_file);
    }
    if (sticking(mode) && !(std::abs(values[anchor_at + k] - xbar) <= b.link_length_m)) {
      complain(start, "holds " + segment + "'s anchor" + i + "_m = " + format_number(values[anchor_at + k]) +
                          " m more than body.link_length_m from its middle at x = " + format_number(xbar) + " m" +
                          in_file);
    }
  }
}

// A playback's table and start state against the body (once the body's keys are valid).
void check_playback(const Config& c, const Where& where) {
  const PlaybackConfig& p = c.controller.playback;
  const BodyConfig& b = c.body;
  const std::string table = "controller.playback.file", start = "controller.playback.start_file";
  const auto complain = [&](const std::string& key, const std::string& what) { fail(where(key), key, what); };
  if (c.controller.type != "playback") {
    for (const auto& [key, file] : {std::pair{table, p.file}, {start, p.start_file}}) {
      if (!file.empty()) complain(key, "is read by controller.type playback only, not " + c.controller.type);
    }
    return;
  }
  if (p.forces.empty()) complain(table, "must name a force table (CSV) for controller.type playback");
  if (const std::size_t columns = p.forces.front().size(); columns != static_cast<std::size_t>(b.segments)) {
    complain(table, "holds " + std::to_string(columns) + " force columns, but body.segments = " +
                        std::to_string(b.segments) + " (" + p.file + ")");
  }
  if (!p.start.empty()) check_start_state(c, p.start, start, p.start_file, where);
}

// Controller D's gait against the body; its start state as a playback's.
void check_gait_follower(const Config& c, const Where& where) {
  const GaitFollowerConfig& d = c.controller.gait_follower;
  const std::string key = "controller.gait_follower.file";
  if (c.controller.type != "gait_follower") {
    if (!d.file.empty()) fail(where(key), key, "is read by controller.type gait_follower only, not " + c.controller.type);
    return;
  }
  if (d.gait.length_m.empty()) {
    fail(where(key), key, "must name a gait (the gait.csv or gait.json of wormtune gait) for controller.type gait_follower");
  }
  if (const std::size_t n = d.gait.length_m.front().size(); n != static_cast<std::size_t>(c.body.segments)) {
    fail(where(key), key, "is a gait of " + std::to_string(n) + " segments, but body.segments = " +
                              std::to_string(c.body.segments) + " (" + d.file + ")");
  }
  if (!(d.search_floor_m < 2 * c.body.link_length_m)) {
    const std::string floor = "controller.gait_follower.search_floor_m";
    fail(where(floor), floor, "must be < 2 body.link_length_m = " + format_number(2 * c.body.link_length_m) +
                                  ", got " + format_number(d.search_floor_m));
  }
  if (!(d.normal_gain_per_s * c.sim.control_dt_s < 1)) {
    const std::string gain = "controller.gait_follower.normal_gain_per_s";
    fail(where(gain), gain, "must be < 1 / sim.control_dt_s = " + format_number(1 / c.sim.control_dt_s) +
                                " (a larger gain overshoots within one control period), got " +
                                format_number(d.normal_gain_per_s));
  }
  check_start_state(c, gait_follower_start(c), key, d.file, where);
}

void validate_at(const Config& config, const Where& where) {
  const Checker check(where, "");
  visit_fields(config, check);
  check_relations(config, where);
  check_playback(config, where);
  check_gait_follower(config, where);
}


// The values each key allows, in words, from the rule visit_fields gives it.
class AllowedValues {
 public:
  void operator()(std::string_view key, double, const Range& r) { add(key, "a number " + or_any(describe(r))); }
  void operator()(std::string_view key, int, const Range& r) { add(key, "an integer " + describe(r)); }
  void operator()(std::string_view key, const std::string&, const Choices& c) {
    add(key, c.allowed.empty() ? "any text" : "one of " + join({c.allowed.begin(), c.allowed.end()}));
  }
  void operator()(std::string_view key, const std::vector<Narrowing>&) {
    add(key, "a list of {start_m in [-1e9, 1e9], length_m in (0, 1e9], min_radius_m > 0}");
  }
  void operator()(std::string_view key, const Table&) {
    add(key, "none, or >= 2 rows [x_m, r_m], x increasing, r > 0");
  }
  void operator()(std::string_view key, const bool&) { add(key, "true or false"); }
  template <class T>
  void operator()(std::string_view key, const T&) {
    add(key, std::is_integral_v<T> ? "an integer >= 0" : "a file path, or \"\" for none");
  }
  std::vector<std::pair<std::string, std::string>> entries;

 private:
  static std::string or_any(const std::string& d) { return d.empty() ? "(any finite)" : d; }
  void add(std::string_view key, std::string what) { entries.emplace_back(std::string(key), std::move(what)); }
};

// The keys of the integer fields with a range (AllowedValues' "an integer in ...").
struct IntegerKeys {
  void operator()(std::string_view key, int, const Range&) { keys.emplace_back(key); }
  template <class T, class... Rule>
  void operator()(std::string_view, const T&, const Rule&...) {}
  std::vector<std::string> keys;
};

}  // namespace

bool is_path_key(const std::string& key) {
  return key == "controller.playback.file" || key == "controller.playback.start_file" ||
         key == "controller.gait_follower.file";
}

std::string input_problem(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  std::error_code error;
  if (!std::filesystem::exists(file, error)) return "no such file";
  if (!std::filesystem::is_regular_file(file, error)) return "not a regular file";
  const std::uintmax_t bytes = std::filesystem::file_size(file, error);
  if (error) return "of a size that cannot be read";
  if (bytes > max_bytes) return "larger than " + std::to_string(max_bytes >> 20) + " MiB";
  return "";
}

Config load_config(const std::filesystem::path& file, std::span<const std::string> overrides) {
  if (const std::string problem = input_problem(file); !problem.empty()) {
    throw ConfigError(file.string() + ": cannot read config file: " + problem);
  }
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw ConfigError(file.string() + ": cannot read config file");
  return parse_config(text.str(), file.string(), overrides);
}

Config parse_config(const std::string& yaml, const std::string& origin,
                    std::span<const std::string> overrides) {
  const Source file{origin, true};
  const YAML::Node root = parse_yaml(yaml, file, "");
  if (!root.IsMap() && !root.IsNull()) {
    throw ConfigError(file.at(root) + ": the config must be a map of the keys " +
                      join(config_keys().children("")) + ", got " + describe_node(root));
  }
  if (root.IsMap()) check_keys(root, config_keys(), "", file);
  const Overrides parsed_overrides = parse_overrides(overrides, origin);

  Locations locations(origin);
  Loader loader(root, file, "", locations, &parsed_overrides, false);
  Config config;
  visit_fields(config, loader);
  // A preset supplies the pipe's defaults: load again on top of them so explicit keys win.
  if (config.pipe.preset == "paper_narrowing") {
    config = Config{};
    config.pipe = paper_narrowing_pipe();
    visit_fields(config, loader);
  }
  // Unless set, contact events are localised to the largest step (no refinement): a finer
  // dt_max_s alone is then a finer run, not a conflict with event_dt_s's default. A file
  // that states event_dt_s = dt_max_s (as every resolved config does) says the same "no
  // refinement", so a --set of dt_max_s alone carries event_dt_s along too.
  const auto file_sim = [&](const char* key, double fallback) {
    const YAML::Node sim = root.IsMap() ? root["sim"] : YAML::Node();
    const YAML::Node v = sim && sim.IsMap() ? sim[key] : YAML::Node();
    try {
      return v && v.IsScalar() ? v.as<double>() : fallback;
    } catch (const YAML::Exception&) {
      return std::numeric_limits<double>::quiet_NaN();  // the loader has rejected it already
    }
  };
  const SimConfig defaults;
  const bool refinement_off_in_file =
      file_sim("event_dt_s", defaults.event_dt_s) == file_sim("dt_max_s", defaults.dt_max_s);
  if (!locations.has("sim.event_dt_s") ||
      (parsed_overrides.contains("sim.dt_max_s") && !parsed_overrides.contains("sim.event_dt_s") &&
       refinement_off_in_file)) {
    config.sim.event_dt_s = config.sim.dt_max_s;
  }
  read_playback_files(config.controller.playback, std::filesystem::path(origin).parent_path(), locations);
  read_gait_follower_file(config, std::filesystem::path(origin).parent_path(), locations);
  validate_at(config, std::cref(locations));
  return config;
}

namespace {

std::string yaml_without(const Config& config, std::vector<std::string> skipped) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  Writer writer(out, std::move(skipped));
  visit_fields(config, writer);
  writer.close();
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

// The controller sections that `c`'s type does not read and that hold their defaults.
std::vector<std::string> unused_default_sections(const ControllerConfig& c) {
  const ControllerConfig d;
  const bool shc = c.type == "shc" || c.type == "shc_feedback";
  std::vector<std::string> skipped;
  const auto unless = [&](bool read, bool is_default, const char* section) {
    if (!read && is_default) skipped.push_back(std::string("controller.") + section + ".");
  };
  SineConfig sine = c.sine;
  sine.ramp_s = d.sine.ramp_s;  // written whatever the controller (kReadByEveryRun)
  unless(c.type == "sine", sine == d.sine, "sine");
  unless(shc, c.shc == d.shc, "shc");
  unless(shc, c.anchor == d.anchor, "anchor");
  unless(shc || c.type == "gait_follower", c.limits == d.limits, "limits");
  unless(shc, c.progress == d.progress, "progress");
  unless(c.type == "shc_feedback", c.feedback == d.feedback, "feedback");
  unless(c.type == "playback", c.playback == d.playback, "playback");
  unless(c.type == "gait_follower", c.gait_follower == d.gait_follower, "gait_follower");
  return skipped;
}

}  // namespace

std::string to_yaml(const Config& config) { return yaml_without(config, unused_default_sections(config.controller)); }

std::string to_yaml_every_section(const Config& config) { return yaml_without(config, {}); }

void validate(const Config& config, const std::string& origin) {
  validate_at(config, [&origin](const std::string&) { return origin; });
}

std::vector<std::pair<std::string, std::string>> config_allowed_values() {
  Config defaults;
  AllowedValues allowed;
  visit_fields(defaults, allowed);
  return allowed.entries;
}

bool is_integer_key(const std::string& key) {
  IntegerKeys integers;
  Config defaults;
  visit_fields(defaults, integers);
  return std::find(integers.keys.begin(), integers.keys.end(), key) != integers.keys.end();
}

std::string did_you_mean(const std::string& name, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = 3;
  for (const std::string& k : known) {
    const std::size_t d = edit_distance(name, k);
    if (d < best_distance) {
      best = k;
      best_distance = d;
    }
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::string yaml_problem(const YAML::ParserException& e) {
  // yaml-cpp's own message for too deep a nesting is "bad file".
  if (const auto* deep = dynamic_cast<const YAML::DeepRecursion*>(&e)) {
    return "nested deeper than the " + std::to_string(deep->depth() - 1) + " levels the reader allows";
  }
  return e.msg;
}

}  // namespace wormtune
