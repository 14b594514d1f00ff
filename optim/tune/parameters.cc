#include "optim/tune/parameters.h"

#include <algorithm>
#include <cmath>

namespace wormtune {

double to_value(const Parameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (u == to_unit(p, p.start)) return p.start;  // exactly: exp(log(x)) may miss x by an ulp
  if (u == 0.0) return p.lower;
  if (u == 1.0) return p.upper;
  const double v = p.log ? std::exp(std::log(p.lower) + u * (std::log(p.upper) - std::log(p.lower)))
                         : p.lower + u * (p.upper - p.lower);
  return std::clamp(p.integer ? std::round(v) : v, p.lower, p.upper);  // round-off must not leave the bounds
}

double to_unit(const Parameter& p, double value) {
  const double u = p.log ? (std::log(value) - std::log(p.lower)) / (std::log(p.upper) - std::log(p.lower))
                         : (value - p.lower) / (p.upper - p.lower);
  return std::clamp(u, 0.0, 1.0);
}

std::vector<double> to_values(std::span<const Parameter> parameters, std::span<const double> u) {
  std::vector<double> values(parameters.size());
  for (std::size_t i = 0; i < parameters.size(); ++i) values[i] = to_value(parameters[i], u[i]);
  return values;
}

std::vector<std::string> to_overrides(std::span<const Parameter> parameters, std::span<const double> values) {
  std::vector<std::string> overrides;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    overrides.push_back(parameters[i].key + "=" + shortest(values[i]));
  }
  return overrides;
}

}  // namespace wormtune
