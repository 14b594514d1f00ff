// The sweep designs: a grid's order and bounds, a Latin hypercube's strata, Sobol points
// against the published sequence and its stratification, seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "optim/sweep/design.h"

namespace wormtune {
namespace {

TEST(Design, GridHasEveryCombinationFirstKeySlowest) {
  const auto p = design_points({.kind = "grid", .levels = {3, 2, 1}, .points = 0, .seed = 1}, 3);
  ASSERT_EQ(p.size(), 6u);
  EXPECT_EQ(p[0], (std::vector<double>{0.0, 0.0, 0.5}));
  EXPECT_EQ(p[1], (std::vector<double>{0.0, 1.0, 0.5}));
  EXPECT_EQ(p[2], (std::vector<double>{0.5, 0.0, 0.5}));
  EXPECT_EQ(p[5], (std::vector<double>{1.0, 1.0, 0.5}));
}

// Each of the n strata [j/n, (j+1)/n) of every key holds exactly one of the n points.
void expect_stratified(const std::vector<std::vector<double>>& p, std::size_t dimension) {
  const std::size_t n = p.size();
  for (std::size_t d = 0; d < dimension; ++d) {
    std::vector<int> hits(n, 0);
    for (const auto& u : p) {
      ASSERT_GE(u[d], 0.0);
      ASSERT_LT(u[d], 1.0);
      ++hits[static_cast<std::size_t>(std::floor(u[d] * static_cast<double>(n)))];
    }
    EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; })) << "key " << d;
  }
}

TEST(Design, LatinHypercubeUsesEveryStratumOnceAndFollowsItsSeed) {
  const Design d{.kind = "lhs", .levels = {}, .points = 37, .seed = 5};
  const auto p = design_points(d, 4);
  ASSERT_EQ(p.size(), 37u);
  expect_stratified(p, 4);
  EXPECT_EQ(design_points(d, 4), p);
  Design other = d;
  other.seed = 6;
  EXPECT_NE(design_points(other, 4), p);
}

TEST(Design, SobolMatchesTheSequenceOfJoeAndKuo) {
  // The unshifted sequence's first points (e.g. scipy.stats.qmc.Sobol(scramble=False)).
  const auto p = design_points({.kind = "sobol", .levels = {}, .points = 8, .seed = 0}, 3);
  const std::vector<std::vector<double>> expected = {{0, 0, 0},          {0.5, 0.5, 0.5},     {0.75, 0.25, 0.25},
                                                     {0.25, 0.75, 0.75}, {0.375, 0.375, 0.625}, {0.875, 0.875, 0.125},
                                                     {0.625, 0.125, 0.875}, {0.125, 0.625, 0.375}};
  EXPECT_EQ(p, expected);
}

TEST(Design, SobolPointsStratifyEveryKeyAndTheShiftKeepsIt) {
  // 2^m points of a (t, s)-sequence put one point in each 1/2^m of every key, shifted or not.
  for (const std::uint64_t seed : {0u, 3u}) {
    const auto p = design_points({.kind = "sobol", .levels = {}, .points = 64, .seed = seed}, kSobolMaxDimension);
    expect_stratified(p, kSobolMaxDimension);
  }
}

}  // namespace
}  // namespace wormtune
