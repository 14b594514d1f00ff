#include "optim/sweep/design.h"

#include <array>
#include <numeric>
#include <stdexcept>

#include "wormtune/rng.h"

namespace wormtune {
namespace {

// The designs' own random stream (rng.h: one stream per purpose).
constexpr std::uint64_t kDesignStream = 101;

std::vector<std::vector<double>> grid(const std::vector<int>& levels) {
  std::vector<std::vector<double>> points(1);
  for (const int n : levels) {  // the later keys vary faster
    std::vector<std::vector<double>> next;
    for (const auto& p : points) {
      for (int j = 0; j < n; ++j) {
        auto q = p;
        q.push_back(grid_level(j, n));
        next.push_back(std::move(q));
      }
    }
    points = std::move(next);
  }
  return points;
}

std::vector<std::vector<double>> latin_hypercube(std::size_t n, std::size_t dimension, std::uint64_t seed) {
  Rng rng(seed, kDesignStream);
  std::vector<std::vector<double>> points(n, std::vector<double>(dimension));
  for (std::size_t d = 0; d < dimension; ++d) {  // key by key: a permutation, then the places
    std::vector<std::size_t> stratum(n);
    std::iota(stratum.begin(), stratum.end(), 0);
    for (std::size_t i = n; i-- > 1;) {  // Fisher-Yates
      const auto j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(i + 1));
      std::swap(stratum[i], stratum[j]);
    }
    for (std::size_t i = 0; i < n; ++i) {
      points[i][d] = (static_cast<double>(stratum[i]) + rng.uniform()) / static_cast<double>(n);
    }
  }
  return points;
}

// Joe and Kuo (2008), new-joe-kuo-6.21201, dimensions 2..10: degree s, coefficients a, m_1..m_s.
struct Primitive {
  int s;
  unsigned a;
  std::array<unsigned, 5> m;
};
constexpr std::array<Primitive, kSobolMaxDimension - 1> kJoeKuo = {{{1, 0, {1}},
                                                                     {2, 1, {1, 3}},
                                                                     {3, 1, {1, 3, 1}},
                                                                     {3, 2, {1, 1, 1}},
                                                                     {4, 1, {1, 1, 3, 3}},
                                                                     {4, 4, {1, 3, 5, 13}},
                                                                     {5, 2, {1, 1, 5, 5, 17}},
                                                                     {5, 4, {1, 1, 5, 5, 5}},
                                                                     {5, 7, {1, 1, 7, 11, 19}}}};

std::vector<std::vector<double>> sobol(std::size_t n, std::size_t dimension, std::uint64_t seed) {
  constexpr int kBits = 32;
  std::vector<std::array<std::uint32_t, kBits>> v(dimension);
  for (int j = 0; j < kBits; ++j) v[0][j] = std::uint32_t{1} << (kBits - 1 - j);
  for (std::size_t d = 1; d < dimension; ++d) {
    const Primitive& p = kJoeKuo[d - 1];
    for (int j = 0; j < kBits; ++j) {
      if (j < p.s) {
        v[d][j] = p.m[j] << (kBits - 1 - j);
        continue;
      }
      std::uint32_t x = v[d][j - p.s] ^ (v[d][j - p.s] >> p.s);
      for (int k = 1; k < p.s; ++k) x ^= ((p.a >> (p.s - 1 - k)) & 1u) * v[d][j - k];
      v[d][j] = x;
    }
  }
  std::vector<std::uint32_t> x(dimension, 0);
  if (seed != 0) {
    Rng rng(seed, kDesignStream);
    for (auto& shift : x) shift = rng.next_u32();
  }
  std::vector<std::vector<double>> points;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> u(dimension);
    for (std::size_t d = 0; d < dimension; ++d) u[d] = static_cast<double>(x[d]) * 0x1.0p-32;
    points.push_back(std::move(u));
    int c = 0;  // Gray code order: flip the direction of i's lowest zero bit
    while ((i >> c) & 1u) ++c;
    if (c >= kBits) throw std::invalid_argument("sobol: more than 2^32 points");
    for (std::size_t d = 0; d < dimension; ++d) x[d] ^= v[d][c];
  }
  return points;
}

}  // namespace

double grid_level(int j, int n) { return n == 1 ? 0.5 : static_cast<double>(j) / (n - 1); }

std::size_t design_size(const Design& design) {
  if (design.kind != "grid") return design.points;
  std::size_t n = 1;
  for (const int l : design.levels) n *= static_cast<std::size_t>(l);
  return n;
}

std::vector<std::vector<double>> design_points(const Design& design, std::size_t dimension) {
  if (design.kind == "grid") {
    if (design.levels.size() != dimension) throw std::invalid_argument("grid: one level count per key");
    return grid(design.levels);
  }
  if (design.kind == "lhs") return latin_hypercube(design.points, dimension, design.seed);
  if (design.kind == "sobol") {
    if (dimension > kSobolMaxDimension) throw std::invalid_argument("sobol: at most 10 keys");
    return sobol(design.points, dimension, design.seed);
  }
  throw std::invalid_argument("unknown design " + design.kind);
}

}  // namespace wormtune
