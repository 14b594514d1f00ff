// The band LU against a dense LU (Eigen): diagonally dominant bands, saddle-point bands with
// zero diagonals that need row interchanges, switched-off unknowns, singular matrices, and
// factors reused for a second right-hand side.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

#include "wormtune/banded.h"
#include "wormtune/rng.h"

namespace wormtune {
namespace {

constexpr int kBand = 6;
using Band = BandedMatrix<kBand, kBand>;

// A random matrix with the band's shape; `zero_diagonal_every` > 0 zeroes every so many
// diagonal entries (like the step's contact rows, whose own unknown is absent from them).
Eigen::MatrixXd random_band(int n, Rng& rng, double diagonal, int zero_diagonal_every = 0) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - kBand); j <= std::min(n - 1, i + kBand); ++j) a(i, j) = 2.0 * rng.uniform() - 1.0;
  for (int i = 0; i < n; ++i) {
    a(i, i) += diagonal;
    if (zero_diagonal_every > 0 && i % zero_diagonal_every == 1) a(i, i) = 0.0;
  }
  return a;
}

Band load(const Eigen::MatrixXd& a) {
  Band band(static_cast<int>(a.rows()));
  band.clear();
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j)
      if (a(i, j) != 0.0) band.add(i, j, a(i, j));
  return band;
}

Eigen::VectorXd band_solve(Band& band, const Eigen::VectorXd& b) {
  std::vector<double> x(b.data(), b.data() + b.size());
  band.solve(x);
  return Eigen::Map<Eigen::VectorXd>(x.data(), b.size());
}

Eigen::VectorXd random_vector(int n, Rng& rng) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = 2.0 * rng.uniform() - 1.0;
  return v;
}

TEST(BandedMatrix, SolvesDiagonallyDominantBandsLikeADenseLU) {
  Rng rng(7, 0);
  for (int n : {1, 2, 7, 13, 40}) {
    const Eigen::MatrixXd a = random_band(n, rng, 20.0);
    const Eigen::VectorXd b = random_vector(n, rng);
    Band band = load(a);
    ASSERT_TRUE(band.factor()) << "n = " << n;
    const Eigen::VectorXd x = band_solve(band, b);
    EXPECT_LT((x - a.partialPivLu().solve(b)).norm(), 1e-13 * x.norm()) << "n = " << n;
  }
}

TEST(BandedMatrix, PivotsZeroDiagonalsAwayAndKeepsTheResidualSmall) {
  Rng rng(8, 0);
  for (int n : {9, 25, 61}) {
    const Eigen::MatrixXd a = random_band(n, rng, 0.0, 3);
    const Eigen::VectorXd b = random_vector(n, rng);
    Band band = load(a);
    ASSERT_TRUE(band.factor()) << "n = " << n;
    const Eigen::VectorXd x = band_solve(band, b);
    const Eigen::VectorXd dense = a.partialPivLu().solve(b);
    EXPECT_LT((a * x - b).norm(), 1e-12 * (a.norm() * x.norm())) << "n = " << n;
    EXPECT_LT((x - dense).norm(), 1e-9 * dense.norm()) << "n = " << n;
  }
}

TEST(BandedMatrix, ReusesItsFactorsForAnotherRightHandSide) {
  Rng rng(9, 0);
  const Eigen::MatrixXd a = random_band(30, rng, 0.5, 4);
  Band band = load(a);
  ASSERT_TRUE(band.factor());
  for (int rhs = 0; rhs < 3; ++rhs) {
    const Eigen::VectorXd b = random_vector(30, rng);
    const Eigen::VectorXd x = band_solve(band, b);
    EXPECT_LT((a * x - b).norm(), 1e-12 * (a.norm() * x.norm())) << "right-hand side " << rhs;
  }
}

TEST(BandedMatrix, SwitchedOffUnknownsDropOutAndSolveToZero) {
  Rng rng(10, 0);
  const int n = 20;
  const Eigen::MatrixXd a = random_band(n, rng, 15.0);
  const Eigen::VectorXd b = random_vector(n, rng);
  std::vector<char> active(n, 1);
  std::vector<int> kept;
  for (int i = 0; i < n; ++i) {
    active[i] = (i % 3 != 2);
    if (active[i]) kept.push_back(i);
  }
  Band band(n);
  band.set_active(active);
  band.clear();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (a(i, j) != 0.0) band.add(i, j, a(i, j));
  ASSERT_TRUE(band.factor());
  const Eigen::VectorXd x = band_solve(band, b);
  const int m = static_cast<int>(kept.size());
  Eigen::MatrixXd reduced(m, m);
  Eigen::VectorXd rb(m);
  for (int r = 0; r < m; ++r) {
    rb(r) = b(kept[r]);
    for (int c = 0; c < m; ++c) reduced(r, c) = a(kept[r], kept[c]);
  }
  const Eigen::VectorXd expected = reduced.partialPivLu().solve(rb);
  for (int r = 0; r < m; ++r) EXPECT_NEAR(x(kept[r]), expected(r), 1e-13 * expected.norm());
  for (int i = 0; i < n; ++i) {
    if (!active[i]) {
      EXPECT_EQ(x(i), 0.0) << "unknown " << i;
    }
  }
}

TEST(BandedMatrix, ReportsASingularMatrix) {
  Rng rng(11, 0);
  Eigen::MatrixXd a = random_band(12, rng, 10.0);
  a.col(5).setZero();
  Band band = load(a);
  EXPECT_FALSE(band.factor());
}

}  // namespace
}  // namespace wormtune
