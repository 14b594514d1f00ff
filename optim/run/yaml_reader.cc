#include "optim/run/yaml_reader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "wormtune/config_yaml.h"

namespace wormtune {

std::optional<std::string> read_text(const std::filesystem::path& file) {
  if (!input_problem(file).empty()) return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string read_input(const std::filesystem::path& file, const std::string& what) {
  if (const std::string problem = input_problem(file); !problem.empty()) {
    throw ConfigError(file.string() + ": cannot read " + what + ": " + problem);
  }
  const auto text = read_text(file);
  if (!text) throw ConfigError(file.string() + ": cannot read " + what);
  return *text;
}

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ", ") + item;
  return s;
}

namespace {

std::string set_origin(const std::string& origin, const std::string& text) { return origin + ", --set " + text; }

// Whether `a` and `b` are the same dotted key, or one lies inside the other.
bool nested(const std::string& a, const std::string& b) {
  const auto inside = [](const std::string& inner, const std::string& outer) {
    return inner.size() > outer.size() && inner.starts_with(outer) &&
           (inner[outer.size()] == '.' || inner[outer.size()] == '[');
  };
  return a == b || inside(a, b) || inside(b, a);
}

}  // namespace

void apply_set(YAML::Node root, const std::string& text, const std::string& origin,
               const std::vector<std::string>& top_keys) {
  const auto eq = text.find('=');
  const std::string where = set_origin(origin, text);
  if (eq == std::string::npos || eq == 0) throw ConfigError(where + ": expected dotted.key=value");
  const std::string key = text.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::ParserException& e) {
    throw ConfigError(where, key, "invalid YAML: " + yaml_problem(e));
  }
  std::vector<std::string> parts;
  for (std::size_t begin = 0;;) {
    const auto dot = key.find('.', begin);
    parts.push_back(key.substr(begin, dot - begin));
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  if (std::find(top_keys.begin(), top_keys.end(), parts[0]) == top_keys.end()) {
    throw ConfigError(where, key,
                      "unknown key" + did_you_mean(parts[0], top_keys) + "; allowed at the top: " + join(top_keys));
  }
  std::vector<YAML::Node> path = {root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = path.back()[parts[i]];
    if (!next.IsDefined() || next.IsNull()) next = YAML::Node(YAML::NodeType::Map);
    if (!next.IsMap()) throw ConfigError(where, key, "'" + parts[i] + "' is not a map: set the whole value");
    path.back()[parts[i]] = next;
    path.push_back(next);
  }
  path.back()[parts.back()] = value;
}

ConfigError blame_set(const ConfigError& error, const std::vector<std::string>& sets, const std::string& origin,
                      const std::string& section) {
  if (error.key().empty()) return error;
  // The last --set of a key is the one that took effect.
  for (auto set = sets.rbegin(); set != sets.rend(); ++set) {
    const std::string& text = *set;
    const std::string key = text.substr(0, text.find('='));
    const bool in_section = !section.empty() && key.starts_with(section);
    if (nested(key, error.key()) || (in_section && nested(key.substr(section.size()), error.key()))) {
      return ConfigError(set_origin(origin, text), error.key(), error.problem());
    }
  }
  return error;
}

YAML::Node YamlReader::load() const {
  try {
    return YAML::Load(text_);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(origin_ + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + yaml_problem(e));
  }
}

std::string YamlReader::at(const YAML::Node& node) const {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? origin_ : origin_ + ":" + std::to_string(mark.line + 1);
}

void YamlReader::fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
  throw ConfigError(at(node), key, what);
}

void YamlReader::check_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                            const std::string& prefix) const {
  std::set<std::string> seen;
  for (const auto& entry : map) {
    const std::string name = entry.first.IsScalar() ? entry.first.Scalar() : "?";
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      const std::string where = prefix.empty() ? "at the top" : "in " + prefix.substr(0, prefix.size() - 1);
      fail(entry.first, prefix + name,
           "unknown key" + did_you_mean(name, allowed) + "; allowed " + where + ": " + join(allowed));
    }
    if (!seen.insert(name).second) fail(entry.first, prefix + name, "duplicate key");
  }
}

std::string YamlReader::read_string(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar() || node.Scalar().empty()) fail(node, key, "expected a non-empty string");
  return node.Scalar();
}

YAML::Node YamlReader::read_list(const YAML::Node& root, const std::string& key, const std::string& expected) const {
  const YAML::Node list = root[key];
  if (!list) throw ConfigError(origin_, key, "missing; expected " + expected);
  if (!list.IsSequence() || list.size() == 0) fail(list, key, "expected " + expected);
  return list;
}

std::string YamlReader::read_name(const YAML::Node& node, const std::string& key) const {
  const std::string name = read_string(node, key);
  const bool plain = std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-';
  });
  if (!plain) fail(node, key, "only letters, digits, '_' and '-': it names directories");
  // A run's directory is the name with "_seed<n>_narrowing", within a file name's 255 bytes.
  constexpr std::size_t kMaxNameLength = 200;
  if (name.size() > kMaxNameLength) {
    fail(node, key,
         "at most " + std::to_string(kMaxNameLength) + " characters (it names directories), got " +
             std::to_string(name.size()));
  }
  return name;
}

std::uint64_t YamlReader::read_seed(const YAML::Node& node, const std::string& key) const {
  std::uint64_t seed = 0;
  const std::string text = node.IsScalar() && node.Tag() != "!" ? node.Scalar() : "";
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), seed);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) {
    fail(node, key, "expected a non-negative integer, got '" + YAML::Dump(node) + "'");
  }
  return seed;
}

std::vector<std::uint64_t> YamlReader::read_seeds(const YAML::Node& node, const std::string& key,
                                                  std::size_t max_seeds) const {
  if (!node.IsSequence() || node.size() == 0) fail(node, key, "expected a non-empty list of integers");
  if (node.size() > max_seeds) {
    fail(node, key, "at most " + std::to_string(max_seeds) + " seeds, got " + std::to_string(node.size()));
  }
  std::vector<std::uint64_t> seeds;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    const std::uint64_t seed = read_seed(node[i], item);
    if (std::find(seeds.begin(), seeds.end(), seed) != seeds.end()) fail(node[i], item, "duplicate seed");
    seeds.push_back(seed);
  }
  return seeds;
}

double YamlReader::read_number(const YAML::Node& node, const std::string& key,
                               const std::string& expected) const {
  double x = 0.0;
  const std::string text = node.IsScalar() && node.Tag() != "!" ? node.Scalar() : "";
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || !std::isfinite(x)) {
    fail(node, key, "expected " + expected + ", got '" + YAML::Dump(node) + "'");
  }
  return x;
}

double YamlReader::read_run_time_limit(const YAML::Node& node) const {
  const double seconds = read_number(node, "run_time_limit_s", "a time in (0, 1e9] s");
  if (!(seconds > 0 && seconds <= 1e9)) {
    fail(node, "run_time_limit_s", "expected a time in (0, 1e9] s, got '" + YAML::Dump(node) + "'");
  }
  return seconds;
}

bool YamlReader::read_bool(const YAML::Node& node, const std::string& key) const {
  const std::string text = node.IsScalar() && node.Tag() != "!" ? node.Scalar() : "";
  if (text != "true" && text != "false") {
    fail(node, key, "expected true or false, got '" + YAML::Dump(node) + "'");
  }
  return text == "true";
}

std::string YamlReader::section_text(const YAML::Node& root, const YAML::Node& section) const {
  const YAML::Mark begin = section.Mark();
  std::size_t end = text_.size();
  for (const auto& entry : root) {
    const auto pos = static_cast<std::size_t>(entry.first.Mark().pos);
    if (pos > static_cast<std::size_t>(begin.pos)) end = std::min(end, pos);
  }
  return std::string(static_cast<std::size_t>(begin.line), '\n') +
         std::string(static_cast<std::size_t>(begin.column), ' ') +
         text_.substr(static_cast<std::size_t>(begin.pos), end - static_cast<std::size_t>(begin.pos));
}

void YamlReader::flatten(const YAML::Node& map, const std::string& prefix, const std::string& owner,
                         std::vector<std::string>& out, std::map<std::string, std::string>& lines) const {
  for (const auto& entry : map) {
    const std::string key = prefix + entry.first.Scalar();
    if (!entry.first.IsScalar() || entry.first.Scalar().find_first_of(".=") != std::string::npos) {
      fail(entry.first, owner + "." + key, "a key is a plain name; write nested maps instead");
    }
    if (!lines.emplace(key, at(entry.first)).second) fail(entry.first, owner + "." + key, "duplicate key");
    if (entry.second.IsMap()) {
      flatten(entry.second, key + ".", owner, out, lines);
      continue;
    }
    YAML::Emitter value;
    value << YAML::Flow;
    // A path written in this file counts from its directory, not from where the program
    // runs (as a --set's would, in parse_config): so it is made absolute here ("" is none).
    if (entry.second.IsScalar() && is_path_key(key) && !entry.second.Scalar().empty() &&
        std::filesystem::path(entry.second.Scalar()).is_relative()) {
      const std::filesystem::path dir = std::filesystem::path(origin_).parent_path();
      value << YAML::DoubleQuoted << std::filesystem::absolute(dir / entry.second.Scalar()).lexically_normal().string();
    } else if (entry.second.IsScalar() && entry.second.Tag() == "!") {
      // A quoted value stays a string: parse_config rejects "70" where a number is due.
      value << YAML::DoubleQuoted << entry.second.Scalar();
    } else {
      value << entry.second;
    }
    out.push_back(key + "=" + value.c_str());
  }
}

const std::string* YamlReader::line_of(const std::map<std::string, std::string>& lines, const std::string& key) {
  // Not a map's line for its keys: a key the map did not set is the base's, not the map's.
  for (const std::string& k : {key, key.substr(0, key.find('['))}) {
    if (const auto line = lines.find(k); line != lines.end()) return &line->second;
  }
  return nullptr;
}

Config YamlReader::with_overrides(const std::string& base, const std::vector<std::string>& overrides,
                                  const std::map<std::string, std::string>& lines, const YAML::Node& owner_node,
                                  const std::string& owner, const std::string& strip) const {
  try {
    return parse_config(base, origin_, overrides);
  } catch (const ConfigError& e) {
    if (e.key().empty()) throw;
    if (const std::string* line = line_of(lines, e.key())) {
      throw ConfigError(*line, owner + "." + e.key().substr(strip.size()), e.problem());
    }
    throw ConfigError(e.where() != origin_ ? e.where() : at(owner_node), "base." + e.key(), e.problem());
  }
}

}  // namespace wormtune
