// Reading, validating and writing configs as YAML. Validation is strict: an unknown key,
// a value of the wrong type or out of its physical range throws ConfigError, whose
// message names the file and the dotted key.
#pragma once

#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>

#include "wormtune/config.h"

namespace wormtune {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads `file`, then applies each override "dotted.key=value" (value parsed as YAML),
// then validates. Keys absent from the file keep their defaults.
Config load_config(const std::filesystem::path& file, std::span<const std::string> overrides = {});
// The same from YAML text; `origin` names it in error messages.
Config parse_config(const std::string& yaml, const std::string& origin,
                    std::span<const std::string> overrides = {});
// Every key with its value (defaults included): load_config of this text gives `config` back.
std::string to_yaml(const Config& config);
// Checks ranges and cross-field rules; throws ConfigError naming `origin` and the key.
void validate(const Config& config, const std::string& origin);

}  // namespace wormtune
