#include "wormtune/rng.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

namespace wormtune {
namespace {

// pcg32 reference output for seed 42, stream 54 (pcg-c-basic's pcg32-demo): pins the
// integer generator itself.
TEST(Rng, IntegersMatchPcg32Reference) {
  Rng rng(42, 54);
  const std::uint32_t expected[] = {0xa15c02b7, 0x7b47f409, 0xba1d3330,
                                    0x83d2f293, 0xbfa4784b, 0xcbed606e};
  for (std::uint32_t e : expected) EXPECT_EQ(rng.next_u32(), e);
}

// Uniforms are integer arithmetic: exact on any platform.
TEST(Rng, UniformsAreFixed) {
  Rng rng(1, 1);
  EXPECT_EQ(rng.uniform(), 0.7871484498223924);
  EXPECT_EQ(rng.uniform(), 0.75058211936790076);
  EXPECT_EQ(rng.uniform(), 0.68556322679442927);
  EXPECT_EQ(rng.uniform(), 0.18779058163341522);
}

// Normals go through std::log, deterministic per platform but not across libms: compare
// to a few ulps, which still catches any change of generator or method.
TEST(Rng, NormalsAreFixed) {
  Rng rng(1, 1);
  const double expected[] = {0.78520614135723166,  0.68521567559806118, 0.5777513454068296,
                             -0.97206442583479158, 0.4478664871906648,  0.45384464860707557};
  for (double e : expected) EXPECT_DOUBLE_EQ(rng.normal(), e);
}

TEST(Rng, SameSeedAndStreamRepeat) {
  Rng a(7, 3);
  Rng b(7, 3);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.normal(), b.normal());
}

TEST(Rng, StreamsAndSeedsDiffer) {
  Rng s1(7, 1);
  Rng s2(7, 2);
  Rng other_seed(8, 1);
  int same_stream = 0;
  int same_seed = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint32_t x = s1.next_u32();
    same_stream += x == s2.next_u32();
    same_seed += x == other_seed.next_u32();
  }
  EXPECT_LE(same_stream, 1);  // two 32-bit streams agree by chance about 1000/2^32 times
  EXPECT_LE(same_seed, 1);
}

// 1e5 normals: the sample mean has standard error 1/sqrt(1e5) = 0.0032 and the sample
// variance sqrt(2/1e5) = 0.0045; allow 5 standard errors.
TEST(Rng, NormalMomentsWithinStatisticalBounds) {
  Rng rng(2024, 5);
  const int count = 100000;
  double sum = 0.0;
  double sum_sq = 0.0;
  double sum_4 = 0.0;
  for (int i = 0; i < count; ++i) {
    const double x = rng.normal();
    sum += x;
    sum_sq += x * x;
    sum_4 += x * x * x * x;
  }
  const double mean = sum / count;
  const double variance = sum_sq / count - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(count));
  EXPECT_NEAR(variance, 1.0, 5.0 * std::sqrt(2.0 / count));
  EXPECT_NEAR(sum_4 / count, 3.0, 5.0 * std::sqrt(96.0 / count));  // Var(x^4) = 105 - 9
}

TEST(Rng, UniformInUnitInterval) {
  Rng rng(3, 9);
  double lo = 1.0;
  double hi = 0.0;
  double sum = 0.0;
  const int count = 100000;
  for (int i = 0; i < count; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1.0 - 1e-3);
  EXPECT_NEAR(sum / count, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / count));
}

}  // namespace
}  // namespace wormtune
