// What every job file reader (plans, tuning jobs) needs from a YAML document: where a node
// is (file:line), strict keys, typed scalars and lists, and a section handed to
// parse_config as a config of its own, so that its errors point into the job file.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/config_yaml.h"

namespace wormtune {

// The contents of `file`, or nothing if it cannot be read or is no input (input_problem).
std::optional<std::string> read_text(const std::filesystem::path& file);
// The contents of an input file the user named (`what`: "job file"); else ConfigError
// saying why ("results/x: cannot read job file: not a regular file").
std::string read_input(const std::filesystem::path& file, const std::string& what);

// "a, b, c"
std::string join(const std::vector<std::string>& items);

// A --set on a job file: "dotted.key=value" (the value read as YAML) set in the job's tree
// `root`, creating the maps on the way; the key's first part must be one of `top_keys`. Its
// own errors name it: "origin, --set dotted.key=value: key: problem".
void apply_set(YAML::Node root, const std::string& text, const std::string& origin,
               const std::vector<std::string>& top_keys);

// `error` as the last --set among `sets` whose key it is about (the same key, one inside it or
// one around it) would name it, or `error` itself: the job file's line of a value a --set
// replaced names the wrong thing. A set under `section` ("model.") also owns the key without
// it (a section parse_config read as a config of its own).
ConfigError blame_set(const ConfigError& error, const std::vector<std::string>& sets, const std::string& origin,
                      const std::string& section = "");

class YamlReader {
 public:
  YamlReader(const std::string& text, std::string origin) : text_(text), origin_(std::move(origin)) {}

  const std::string& origin() const { return origin_; }

  // The document; a YAML syntax error throws ConfigError at its line.
  YAML::Node load() const;
  // "file:line" of a node, or the file for a node without a mark.
  std::string at(const YAML::Node& node) const;
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const;

  // Rejects keys of `map` not in `allowed`, and duplicates; `prefix` ("runs[0].") names them.
  void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                  const std::string& prefix) const;
  std::string read_string(const YAML::Node& node, const std::string& key) const;
  // The non-empty list at the top-level key `key` of `root`; "expected <expected>" if it
  // is missing, empty or not a list.
  YAML::Node read_list(const YAML::Node& root, const std::string& key, const std::string& expected) const;
  // A plain name: letters, digits, '_' and '-' (it names directories and columns).
  std::string read_name(const YAML::Node& node, const std::string& key) const;
  std::uint64_t read_seed(const YAML::Node& node, const std::string& key) const;
  // A non-empty list of at most max_seeds distinct seeds.
  std::vector<std::uint64_t> read_seeds(const YAML::Node& node, const std::string& key,
                                        std::size_t max_seeds) const;
  // A finite number; `expected` says what, e.g. "a number of metres in [0, 0.001]".
  double read_number(const YAML::Node& node, const std::string& key, const std::string& expected) const;
  bool read_bool(const YAML::Node& node, const std::string& key) const;
  // A job's top-level run_time_limit_s (every job kind's: under MPI, the seconds a run may
  // take before it is abandoned and the job ends; docs/cluster.md): a time in (0, 1e9] s.
  double read_run_time_limit(const YAML::Node& node) const;

  // The value of the top-level key `section` as a config document of its own, at the same
  // lines and columns as in the file, so that parse_config's messages point into the file.
  // It reaches from the value to the next top-level key; needs block style at the top.
  std::string section_text(const YAML::Node& root, const YAML::Node& section) const;

  // A map of config keys as "prefix.dotted.key=value" overrides for parse_config, and where
  // in the file each dotted key is; `owner` ("runs[0]") names the map in messages.
  void flatten(const YAML::Node& map, const std::string& prefix, const std::string& owner,
               std::vector<std::string>& out, std::map<std::string, std::string>& lines) const;

  // Where flatten found `key`; a list's item (pipe.narrowings[0].length_m) is at its list's
  // line (pipe.narrowings), which flatten passes on whole. Null if neither.
  static const std::string* line_of(const std::map<std::string, std::string>& lines, const std::string& key);

  // parse_config of the base section's text with `overrides` that flatten made from the map
  // at `owner_node`. An error names the key where the map set it, as owner.key (less the
  // overrides' prefix `strip`); else it is the base's (or a default's) that the overrides
  // conflict with, e.g. the body's segment count with the SHC's waves: base.key, at the
  // base's line if it has one, else at the map.
  Config with_overrides(const std::string& base, const std::vector<std::string>& overrides,
                        const std::map<std::string, std::string>& lines, const YAML::Node& owner_node,
                        const std::string& owner, const std::string& strip = "") const;

 private:
  const std::string& text_;
  std::string origin_;
};

}  // namespace wormtune
