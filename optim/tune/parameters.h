// The parameters a tuning job varies: numeric config keys by their dotted path, each with
// bounds, a linear or log scale and a start. The optimiser works on the unit cube: u_i in
// [0, 1] maps onto [lower, upper] linearly, or geometrically on a log scale, so that a
// parameter spanning decades is searched evenly in its exponent. Values reach the config
// as "key=value" overrides of parse_config, so every numeric key works and a bad value
// gets the config's own error.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "wormtune/number_text.h"

namespace wormtune {

struct Parameter {
  std::string key;     // dotted config key, e.g. controller.shc.gamma
  double lower = 0;    // bounds, lower < upper
  double upper = 0;
  bool log = false;    // log scale: lower > 0
  double start = 0;    // in [lower, upper]
  bool integer = false;  // an integer key (a sweep's grid): integer bounds, values rounded
};

// The value at unit coordinate u (clamped to [0, 1]); exactly lower at 0, upper at 1 and
// the start at to_unit(start); an integer key's rounded to the nearest integer.
double to_value(const Parameter& p, double u);
// The unit coordinate of a value in [lower, upper].
double to_unit(const Parameter& p, double value);

// Every parameter's value at u.
std::vector<double> to_values(std::span<const Parameter> parameters, std::span<const double> u);
// "key=value" overrides with the values written shortest-exact (they parse back to the
// same doubles).
std::vector<std::string> to_overrides(std::span<const Parameter> parameters, std::span<const double> values);

}  // namespace wormtune
