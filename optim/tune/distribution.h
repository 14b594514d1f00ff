// A scenario's `random:` block: the pipe, friction, body and start a scenario draws per
// seed, so that a controller is tuned (and checked) on a distribution of pipes instead of a
// few fixed ones. A draw is a pure function of (the job's draw_seed, the scenario's name,
// the run's seed), on the project's portable Rng: the same pipe at every evaluation (common
// random numbers), on every platform. It comes out as config overrides, applied after the
// scenario's set and before the parameters, so every drawn run is a plain config.
//
//   length_m:   [lo, hi]  the pipe's length (default: the scenario's)
//   narrowings: {count: [lo, hi], length_m: [lo, hi] (default [0.1, 0.3]), radius_m: [lo, hi]}
//   widenings:  {count: [lo, hi], length_m: [lo, hi], radius_m: [lo, hi]}   (as narrowings)
//   features_from_m: where the first may begin (default: 0.12 m past the body's head at rest,
//               body.start_m + segments x initial_length_m; 0.6 m for the paper worm)
//   features_before_end_m: how far before the pipe's end the last must end (default: the
//               body's segments x link_length_m, 0.48 m for the paper worm, the farthest its
//               COM can be behind the head: a segment is shorter than 2 link lengths. A run
//               passes when its COM has left the last feature, and it ends when the head
//               leaves the pipe, so a feature nearer the end would fail a run for the draw's
//               sake, not the controller's). Both defaults are the scenario's base body's:
//               a job that tunes the body keeps them.
//   mu_static, mu_kinetic: [lo, hi]; mu_kinetic is drawn in [lo, min(hi, mu_static)]
//   node_mass, spring_K, torsion_k: f, the body's value times a factor uniform in [1-f, 1+f]
//   start_m:    [lo, hi]  added to the body's start (the start offset)
//
// The features are shuffled into equal slots of the stretch between features_from_m and
// features_before_end_m, each uniform in its slot, so none overlaps another.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optim/run/yaml_reader.h"
#include "wormtune/config.h"

namespace wormtune {

using Range = std::array<double, 2>;

struct FeatureDistribution {
  std::array<int, 2> count = {0, 0};
  Range length_m = {0.1, 0.3};  // clipped to its slot
  Range radius_m = {0, 0};  // the extreme radius
};

struct Distribution {
  std::optional<Range> length_m;
  FeatureDistribution narrowings, widenings;
  double features_from_m = 0, features_before_end_m = 0;  // when not given: from the body
  std::optional<Range> mu_static, mu_kinetic;
  double node_mass = 0, spring_K = 0, torsion_k = 0;  // +- fractions
  std::optional<Range> start_m;
};

// The block at `node` (key names it, e.g. "scenarios[1].random") for a scenario whose
// config without the draw is `scenario`. An impossible block (an inverted range, a count
// below 0, a narrowing's radius <= 0 or not below the entrance radius, a widening's not
// above it, mu_kinetic's lowest above mu_static's, features that cannot fit the shortest
// pipe) fails naming the file, the line and the key.
Distribution read_distribution(const YamlReader& reader, const YAML::Node& node, const std::string& key,
                               const Config& scenario);

// The overrides of one draw: scenario is the config without it (its radius, body values).
std::vector<std::string> draw(const Distribution& d, const Config& scenario, std::uint64_t draw_seed,
                              const std::string& scenario_name, std::uint64_t seed);

// tune.json's and job.json's form of a block.
nlohmann::json to_json(const Distribution& d);

}  // namespace wormtune
