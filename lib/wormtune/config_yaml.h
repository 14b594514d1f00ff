// Reading, validating and writing configs as YAML. Validation is strict: an unknown key,
// a value of the wrong type or out of its physical range throws ConfigError, whose
// message names the file and the dotted key.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "wormtune/config.h"

namespace YAML {
class ParserException;
}

namespace wormtune {

class ConfigError : public std::runtime_error {
 public:
  // A message without a key, e.g. about a file that cannot be read.
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
  // "where: key: problem", where names the file (and line) and key the dotted config key.
  ConfigError(const std::string& where, const std::string& key, const std::string& problem)
      : std::runtime_error(where + ": " + key + ": " + problem), where_(where), key_(key), problem_(problem) {}
  const std::string& where() const { return where_; }
  const std::string& key() const { return key_; }  // empty for a message without a key
  const std::string& problem() const { return problem_; }

 private:
  std::string where_, key_, problem_;
};

// Loads `file`, then applies each override "dotted.key=value" (value parsed as YAML),
// then validates. Keys absent from the file keep their defaults.
Config load_config(const std::filesystem::path& file, std::span<const std::string> overrides = {});

// Why `file` cannot be an input file: "no such file", "not a regular file" (a directory,
// a FIFO or a device would block or read forever), "larger than 256 MiB"; "" if it can be.
// Checked before the file is opened. A result file the program wrote itself (a run's
// series.csv) may be of any size: max_bytes = kAnySize.
inline constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{256} << 20;
inline constexpr std::uintmax_t kAnySize = std::numeric_limits<std::uintmax_t>::max();
std::string input_problem(const std::filesystem::path& file, std::uintmax_t max_bytes = kMaxInputBytes);
// The same from YAML text; `origin` names it in error messages.
Config parse_config(const std::string& yaml, const std::string& origin,
                    std::span<const std::string> overrides = {});
// Whether a config key holds a file path (controller.playback.file, .start_file): relative
// to the file that holds it, or to the current directory when given by a --set.
bool is_path_key(const std::string& key);
// Every key with its value (defaults included) but the sections of the controllers it does
// not run where they hold their defaults: a run reads none of them (they change no result),
// and a new key or default of one controller then leaves the others' resolved configs as
// they were. controller.sine.ramp_s stays whatever the controller: the metrics' post-ramp
// window (and fit-sine's) reads it for every run. load_config of this text gives `config` back.
std::string to_yaml(const Config& config);
// Every key of every section (`wormtune config --defaults`).
std::string to_yaml_every_section(const Config& config);
// Checks ranges and cross-field rules; throws ConfigError naming `origin` and the key.
void validate(const Config& config, const std::string& origin);

// Every config key, in the order of to_yaml, with the values it allows in words ("a number
// > 0", "one of sine, shc, ...").
std::vector<std::pair<std::string, std::string>> config_allowed_values();
// Whether a config key is an integer count with a range (body.segments,
// controller.shc.waves); not seed, the one other integer, which each run is given.
bool is_integer_key(const std::string& key);

// " (did you mean 'x'?)" for the name among `known` nearest to `name` within two edits, or
// "" (for the job readers' unknown keys, as the config's own have it).
std::string did_you_mean(const std::string& name, const std::vector<std::string>& known);

// What a YAML parse error says, in words (for the plan reader too).
std::string yaml_problem(const YAML::ParserException& e);

}  // namespace wormtune
