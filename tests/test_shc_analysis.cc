#include "optim/analysis/shc_analysis.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

namespace wormtune {
namespace {

void print(const char* label, const ShcAnalysis& a) {
  std::printf(
      "%s: lambda_u %.1f lambda_s %.1f | Stone-Holmes passage %.5f s, CVODE escape %.5f s, "
      "transit %.5f s, gap %.5f s | predicted interval %.5f above %.5f cycle %.4f | "
      "SDE interval %.5f above %.5f cycle %.4f (%d intervals)\n",
      label, a.lambda_u, a.lambda_s, a.passage_s, a.escape_s, a.transit_s, a.gap_s,
      a.predicted_interval_s, a.predicted_above_s, a.predicted_cycle_s, a.sim_interval_s,
      a.sim_above_s, a.sim_cycle_s, a.sim_intervals);
}

ShcParams quick() {  // analysis only: the SDE part kept short
  ShcParams p;
  p.sim_time = 3.0;
  return p;
}

// At the saddle with nodes k and k+6 at 1 (the one the 2-wave cycle visits) the Jacobian
// is block triangular, its eigenvalues the diagonal: -alpha twice (radial), +alpha twice
// (the successors k-1, k+5: uninhibited), -alpha (g + z - 1) twice (the predecessors) and
// -alpha (2g - 1) for the other six.
TEST(ShcAnalysis, SaddleEigenvaluesTwelveNodesTwoWaves) {
  const ShcParams p = quick();
  const ShcAnalysis a = analyze_shc(p);
  const double alpha = p.alpha;
  const double expected[12] = {-alpha * (2 * p.gamma - 1),
                               -alpha * (2 * p.gamma - 1),
                               -alpha * (2 * p.gamma - 1),
                               -alpha * (2 * p.gamma - 1),
                               -alpha * (2 * p.gamma - 1),
                               -alpha * (2 * p.gamma - 1),
                               -alpha * (p.gamma + p.zeta - 1),
                               -alpha * (p.gamma + p.zeta - 1),
                               -alpha,
                               -alpha,
                               alpha,
                               alpha};
  ASSERT_EQ(a.eigenvalues.size(), 12);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(a.eigenvalues(i), expected[i], 1e-9 * alpha) << i;
  EXPECT_NEAR(a.lambda_u, alpha, 1e-9 * alpha);
  EXPECT_NEAR(a.lambda_s, alpha, 1e-9 * alpha);  // the radial one is the weakest stable
}

// One wave: node k alone at 1. Eigenvalues -alpha (radial) and alpha (1 - C[j][k]):
// +alpha for the successor (C = 0), alpha (1 - g) for the ten others.
TEST(ShcAnalysis, SaddleEigenvaluesOneWave) {
  ShcParams p = quick();
  p.waves = 1;
  const ShcAnalysis a = analyze_shc(p);
  ASSERT_EQ(a.eigenvalues.size(), 12);
  for (int i = 0; i < 10; ++i)
    EXPECT_NEAR(a.eigenvalues(i), p.alpha * (1 - p.gamma), 1e-9 * p.alpha);
  EXPECT_NEAR(a.eigenvalues(10), -p.alpha, 1e-9 * p.alpha);
  EXPECT_NEAR(a.eigenvalues(11), p.alpha, 1e-9 * p.alpha);
}

// The closed form (small noise) and the quadrature (large noise) of the Stone-Holmes mean
// agree where the code switches (Z = 10; measured 1.6e-4 apart, the closed form's
// O(1/Z^2) term), and the closed form tends to ln(delta/eps)/lambda_u.
TEST(ShcAnalysis, StoneHolmesFormsAgree) {
  const double lu = 200.0, ls = 405.0, delta = 0.04;
  const double eps_switch = delta * std::sqrt(lu) / 10.0;
  const double above = stone_holmes_passage_time(delta, eps_switch * 0.999, lu, ls);
  const double below = stone_holmes_passage_time(delta, eps_switch * 1.001, lu, ls);
  EXPECT_NEAR(above / below, 1.0, 1e-3);
  const double tiny = stone_holmes_passage_time(delta, 1e-12, lu, ls);
  const double lead = std::log(delta / 1e-12) / lu;
  EXPECT_NEAR(tiny - lead, (std::log(4 * lu) - std::log1p(lu / ls) + 0.5772156649) / (2 * lu),
              1e-12);
  EXPECT_GT(stone_holmes_passage_time(delta, 1e-3, lu, ls),
            stone_holmes_passage_time(delta, 1e-2, lu, ls));
}

// The noise-free escape from the noise-equivalent displacement reproduces the Stone-Holmes
// passage: measured 0.13869 s against 0.13848 s (0.15%, the nonlinearity near delta).
TEST(ShcAnalysis, CvodeEscapeMatchesStoneHolmes) {
  const ShcAnalysis a = analyze_shc(quick());
  print("n = 12, 2 waves, CVODE only", a);
  EXPECT_NEAR(a.escape_s / a.passage_s, 1.0, 0.003);
  EXPECT_GT(a.transit_s, 0.0);
  EXPECT_GT(a.gap_s, 0.0);  // a node turns off before its successor turns on
}

// The prediction (Stone-Holmes passage + CVODE transit, delta = 0.04) against the SDE at
// dt = 0.1 ms, where Euler-Maruyama is within about 1% of the continuous SDE. Measured:
// interval 0.16286 vs 0.16355 s (-0.4%), above 0.13870 vs 0.13931 s (-0.4%), cycle 0.9772 vs
// 0.9813 s (-0.4%); tolerance 1%. (The prediction moves by about +-2.5% for delta from 0.01 to
// 0.1: its own uncertainty.)
TEST(ShcAnalysis, StoneHolmesPredictsTheSdeAtSmallStep) {
  ShcParams p;
  p.dt = 1e-4;
  p.sim_time = 200.0;
  const ShcAnalysis a = analyze_shc(p);
  print("n = 12, 2 waves, dt = 0.1 ms", a);
  EXPECT_NEAR(a.sim_interval_s / a.predicted_interval_s, 1.0, 0.01);
  EXPECT_NEAR(a.sim_above_s / a.predicted_above_s, 1.0, 0.01);
  EXPECT_NEAR(a.sim_cycle_s / a.predicted_cycle_s, 1.0, 0.01);
}

// The Stone-Holmes ln(1/eps) law over six decades of noise. Measured at eta = 1e-6:
// predicted 0.09379 s, SDE 0.09380 s; tolerance 1%.
TEST(ShcAnalysis, StoneHolmesFollowsTheNoiseLevel) {
  ShcParams p;
  p.dt = 1e-4;
  p.sim_time = 100.0;
  p.eta = 1e-6;
  const ShcAnalysis a = analyze_shc(p);
  print("n = 12, 2 waves, eta = 1e-6, dt = 0.1 ms", a);
  EXPECT_NEAR(a.sim_interval_s / a.predicted_interval_s, 1.0, 0.01);
}

// At the paper's dt = 1 ms the SDE's dwells are longer than the continuous prediction,
// because Euler-Maruyama grows at ln(1 + alpha dt)/dt = 182 1/s instead of 200 (see
// test_shc). Measured (100 s): SDE interval 0.17752 s against 0.16286 s predicted (+9.0%);
// the escape alone slowed by 200/182.3 would give +9.3%.
TEST(ShcAnalysis, EulerMaruyamaAtOneMillisecondIsSlower) {
  ShcParams p;
  p.sim_time = 100.0;
  const ShcAnalysis a = analyze_shc(p);
  print("n = 12, 2 waves, dt = 1 ms", a);
  EXPECT_NEAR(a.sim_interval_s / a.predicted_interval_s, 1.09, 0.015);
}

// Other layouts, same rule: measured (dt = 0.1 ms) one wave: SDE 0.1592 s vs 0.1630 s
// predicted (-2.4%); 18 nodes, 3 waves: 0.1658 vs 0.1628 s (+1.9%). Tolerance 3%.
TEST(ShcAnalysis, OtherLayouts) {
  ShcParams one = quick();
  one.waves = 1;
  one.dt = 1e-4;
  one.sim_time = 200.0;
  const ShcAnalysis a1 = analyze_shc(one);
  print("n = 12, 1 wave, dt = 0.1 ms", a1);
  EXPECT_NEAR(a1.sim_interval_s / a1.predicted_interval_s, 1.0, 0.03);
  EXPECT_NEAR(a1.predicted_cycle_s, 12 * a1.predicted_interval_s, 1e-12);

  ShcParams three = one;
  three.n = 18;
  three.waves = 3;
  const ShcAnalysis a3 = analyze_shc(three);
  print("n = 18, 3 waves, dt = 0.1 ms", a3);
  EXPECT_NEAR(a3.sim_interval_s / a3.predicted_interval_s, 1.0, 0.03);
}

}  // namespace
}  // namespace wormtune
