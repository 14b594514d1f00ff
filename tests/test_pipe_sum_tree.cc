// The approximate sum validation takes where many raised cosines overlap: against the sum
// over every one of them, on random nested pipes of narrowings and widenings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "wormtune/pipe_sum_tree.h"
#include "wormtune/rng.h"

namespace wormtune {
namespace {

using Term = PipeSumTree::Term;

// The definition, term by term as Pipe::jet adds them; and the sum of the |depth| of the
// terms whose support (edges included) holds x, the scale of the bound.
struct Exact {
  double sum = 0.0, depths = 0.0;
  int covering = 0;  // the terms whose support holds x inside (start < x < start + length)
};
Exact exact_sum(const std::vector<Term>& terms, double x) {
  Exact e;
  for (const Term& t : terms) {
    if (x < t.start || x > t.start + t.length) continue;
    e.depths += std::abs(t.depth);
    e.covering += x > t.start && x < t.start + t.length;
    const double u = (x - t.start) / t.length;
    if (u > 0.0 && u < 1.0) e.sum += t.depth * (1.0 - std::cos(2.0 * std::numbers::pi * u));
  }
  return e;
}

// Long raised cosines piled up, short ones inside them (1e-9 to 0.1 m, nested in turn), and
// some anywhere;
// a third of them widenings.
std::vector<Term> nested_terms(Rng& rng) {
  std::vector<Term> terms;
  const auto depth = [&] { return (rng.uniform() < 1.0 / 3 ? -1.0 : 1.0) * 0.004 * rng.uniform(); };
  const int piled = 1 + static_cast<int>(rng.uniform() * 60), inside = static_cast<int>(rng.uniform() * 40);
  for (int i = 0; i < piled; ++i) terms.push_back({0.8 + 0.2 * rng.uniform(), 0.4 + 0.8 * rng.uniform(), depth()});
  for (int i = 0; i < inside; ++i) {
    const double length = std::pow(10.0, -9.0 + 8.0 * rng.uniform());
    terms.push_back({1.0 + 0.2 * rng.uniform(), length, depth()});
    if (rng.uniform() < 0.3) terms.push_back({terms.back().start + 0.25 * length, 0.5 * length, depth()});
  }
  for (int i = 0; i < 10; ++i) terms.push_back({-0.2 + 2.5 * rng.uniform(), 0.01 + 0.5 * rng.uniform(), depth()});
  return terms;
}

TEST(PipeSumTree, IsTheSumOfTheCoveringRaisedCosinesToWithin1e12OfTheirDepths) {
  // At random places, every edge and an ulp either side of it, and the middles: where more
  // than 8 terms cover the piece of x it gives their sum to within 1e-12 of their depths
  // (its degree 20 interpolates a whole period to 5e-16; what is left is round-off), else none.
  Rng rng(22, 7);
  double worst = 0.0;
  long approximated = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const std::vector<Term> terms = nested_terms(rng);
    const PipeSumTree tree(terms, 8);
    std::vector<double> edges, xs;
    for (const Term& t : terms) edges.insert(edges.end(), {t.start, t.start + t.length});
    for (const double edge : edges) xs.insert(xs.end(), {edge, std::nextafter(edge, -1.0), std::nextafter(edge, 3.0)});
    for (const Term& t : terms) xs.push_back(t.start + 0.5 * t.length);
    for (int i = 0; i < 400; ++i) xs.push_back(-0.3 + 2.7 * rng.uniform());
    for (const double x : xs) {
      const Exact want = exact_sum(terms, x);
      const std::optional<double> got = tree.sum(x);
      if (std::find(edges.begin(), edges.end(), x) == edges.end()) {
        ASSERT_EQ(got.has_value(), want.covering > 8) << "trial " << trial << ", x = " << x;
      }
      if (!got) continue;
      ++approximated;
      ASSERT_LE(std::abs(*got - want.sum), 1e-12 * want.depths) << "trial " << trial << ", x = " << x;
      worst = std::max(worst, std::abs(*got - want.sum) / want.depths);
    }
    // Each term in at most 2 log2(pieces) nodes, kDegree + 1 raised cosines in each.
    const double bound = 2.0 * std::log2(2.0 * terms.size()) * (PipeSumTree::kDegree + 1) * terms.size();
    EXPECT_LE(static_cast<double>(tree.evaluations()), bound) << "trial " << trial;
  }
  EXPECT_GT(approximated, 10000) << "too few places were covered by more than 8";
  std::cout << "worst error: " << worst << " of the depths\n";
}

TEST(PipeSumTree, APieceOverAWholePeriodIsInterpolatedToRoundOff) {
  // The worst case of the degree: 9 raised cosines of one support, one piece over their
  // whole period (degree 16 would err by 2e-12 of their depth, degree 20 by 5e-16 + round-off).
  const std::vector<Term> terms(9, Term{0.5, 0.3, 0.002});
  const PipeSumTree tree(terms, 8);
  double worst = 0.0;
  for (int i = 1; i < 1000; ++i) {
    const double x = 0.5 + 0.3 * i / 1000;
    ASSERT_TRUE(tree.sum(x)) << x;
    worst = std::max(worst, std::abs(*tree.sum(x) - exact_sum(terms, x).sum));
  }
  EXPECT_LE(worst, 1e-13 * 9 * 0.002);
  EXPECT_GT(worst, 0.0) << "not the polynomial";
}

TEST(PipeSumTree, FewOverlapsAndTermsThatAreNotFiniteAreLeftToTheExactSum) {
  // 8 piled: none tabulated; 9: their common stretch.
  std::vector<Term> terms;
  for (int i = 0; i < 8; ++i) terms.push_back({1.0 + 0.01 * i, 0.5, 0.001});
  EXPECT_FALSE(PipeSumTree(terms, 8).sum(1.3));
  terms.push_back({1.2, 0.2, -0.002});
  const PipeSumTree nine(terms, 8);
  EXPECT_FALSE(nine.sum(1.19));
  EXPECT_FALSE(nine.sum(1.41));
  ASSERT_TRUE(nine.sum(1.3));
  EXPECT_NEAR(*nine.sum(1.3), exact_sum(terms, 1.3).sum, 1e-15);
  EXPECT_FALSE(PipeSumTree(terms, 8).sum(std::nan("")));
  terms.push_back({1.0, std::numeric_limits<double>::infinity(), 0.001});
  EXPECT_FALSE(PipeSumTree(terms, 8).sum(1.3));
}

}  // namespace
}  // namespace wormtune
