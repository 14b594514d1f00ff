#include "optim/tune/aggregate.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace wormtune {

const char* to_string(AggregateKind kind) {
  switch (kind) {
    case AggregateKind::mean: return "mean";
    case AggregateKind::worst: return "worst";
    case AggregateKind::cvar: return "cvar";
    case AggregateKind::quantile: return "quantile";
  }
  return "";
}

std::optional<AggregateKind> aggregate_from_string(const std::string& name) {
  for (AggregateKind k : {AggregateKind::mean, AggregateKind::worst, AggregateKind::cvar, AggregateKind::quantile}) {
    if (name == to_string(k)) return k;
  }
  return std::nullopt;
}

double cvar(std::span<const double> values, double alpha) {
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end(), std::greater<>());
  const double k = alpha * static_cast<double>(v.size());
  if (k <= 1) return v.front();
  const auto whole = static_cast<std::size_t>(std::floor(k));
  double sum = 0;
  for (std::size_t i = 0; i < whole; ++i) sum += v[i];
  if (whole < v.size()) sum += (k - static_cast<double>(whole)) * v[whole];
  return sum / k;
}

double quantile(std::span<const double> values, double q) {
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  const double h = static_cast<double>(v.size() - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= v.size()) return v.back();
  return v[lo] + (h - static_cast<double>(lo)) * (v[lo + 1] - v[lo]);
}

double aggregate(std::span<const double> values, const Aggregate& a) {
  switch (a.kind) {
    case AggregateKind::worst: return *std::max_element(values.begin(), values.end());
    case AggregateKind::cvar: return cvar(values, a.alpha);
    case AggregateKind::quantile: return quantile(values, a.q);
    case AggregateKind::mean: break;
  }
  double sum = 0;
  for (double x : values) sum += x;
  return sum / static_cast<double>(values.size());
}

}  // namespace wormtune
