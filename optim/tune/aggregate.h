// Robust aggregates of the run values of one point (lower is better): what a tuning
// job's objective.aggregate reduces its runs to. Each sorts a copy, so the value does not
// depend on the order the runs came in.
#pragma once

#include <optional>
#include <span>
#include <string>

namespace wormtune {

enum class AggregateKind { mean, worst, cvar, quantile };

struct Aggregate {
  AggregateKind kind = AggregateKind::mean;
  double alpha = 0.1;  // cvar: the worst fraction, in (0, 1]
  double q = 0.9;      // quantile: in [0, 1]
};

const char* to_string(AggregateKind kind);
std::optional<AggregateKind> aggregate_from_string(const std::string& name);

// The mean of the worst (largest) alpha fraction of the values, the boundary value
// weighted by the fraction of it that falls inside: alpha n = 2.5 of 10 takes the two
// largest and half the third, over 2.5. alpha n < 1 is the largest value.
double cvar(std::span<const double> values, double alpha);
// The q-quantile, linear between order statistics: position (n - 1) q of the sorted values.
double quantile(std::span<const double> values, double q);
// One of the above (mean, max, cvar, quantile) of a non-empty list.
double aggregate(std::span<const double> values, const Aggregate& a);

}  // namespace wormtune
