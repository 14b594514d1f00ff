// The designs of a sweep: points of the unit cube [0, 1]^d (one coordinate per swept key,
// mapped to its bounds and scale as a tuning job maps them, optim/tune/parameters.h).
//
//   grid    every combination of `levels[k]` evenly spaced values of key k, bounds
//           included (one level: the middle); the first key varies slowest
//   lhs     a Latin hypercube of `points`: each key's range cut into `points` equal
//           strata, each stratum used once, at a uniform place within it; seeded
//   sobol   the first `points` of the Sobol sequence (Joe and Kuo's direction numbers,
//           up to kSobolMaxDimension keys), XOR-shifted by a seeded random digit string
//           per key (seed 0: unshifted, the first point the cube's corner 0)
// Every draw is from the project's portable Rng, so a design is the same on every machine.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace wormtune {

struct Design {
  std::string kind = "grid";  // grid, lhs or sobol
  std::vector<int> levels;    // grid: per key, >= 1
  std::size_t points = 0;     // lhs, sobol: >= 1
  std::uint64_t seed = 1;     // lhs, sobol
};

inline constexpr std::size_t kSobolMaxDimension = 10;
// The most points a design may have: each is an evaluation over every scenario and seed.
inline constexpr std::size_t kMaxDesignPoints = 1000000;

// The design's points, in their order, each with `dimension` coordinates in [0, 1].
std::vector<std::vector<double>> design_points(const Design& design, std::size_t dimension);
// How many points the design has.
std::size_t design_size(const Design& design);
// The unit coordinate of a grid's level j of n: j / (n - 1), or the middle for one level.
double grid_level(int j, int n);

}  // namespace wormtune
