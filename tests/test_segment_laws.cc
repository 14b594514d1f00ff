// The segment laws' jets and their secants (segment.h) against references in long double:
// the step's forces are these secants, so their accuracy is the force accuracy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "wormtune/segment.h"
#include "wormtune/segment_batch.h"

namespace wormtune {
namespace {

constexpr double l0 = 0.04, K = 13.0;
const SegmentLaw law{l0, K};

// f = F' of each law in long double: S(l), h'(l), phi'(l).
long double spring(long double l) {
  return K * std::tan(std::numbers::pi_v<long double> / 2 * (l - l0) / l0);
}
long double height_slope(long double l) { return -l / (2 * std::sqrt(l0 * l0 - l * l / 4)); }
long double angle_slope(long double l) { return -1 / (2 * std::sqrt(l0 * l0 - l * l / 4)); }

// (1/d) int_a^b f by 5-point Gauss-Legendre in long double: exact far below double
// round-off for the intervals here (d <= 1e-3 l0, away from the laws' singular ends).
template <class F>
long double mean_over(F f, long double a, long double b) {
  const long double t[5] = {-0.9061798459386639928L, -0.5384693101056830910L, 0.0L, 0.5384693101056830910L,
                            0.9061798459386639928L};
  const long double w[5] = {0.2369268850561890875L, 0.4786286704993664680L, 0.5688888888888888889L,
                            0.4786286704993664680L, 0.2369268850561890875L};
  long double sum = 0;
  for (int q = 0; q < 5; ++q) sum += w[q] * f((a + b) / 2 + t[q] * (b - a) / 2);
  return sum / 2;
}

struct LawCase {
  const char* name;
  long double (*f)(long double);
  Jet (*jet)(double);
  double (*F)(double);
  double scale;  // of f, for the errors: the spring's force vanishes at l0
};

const LawCase kLaws[] = {
    {"spring", spring, [](double l) { return law.jets(l).spring; }, [](double l) { return law.jets(l).spring.value; }, K},
    {"height", height_slope, [](double l) { return law.jets(l).height; }, [](double l) { return law.height(l); }, 1.0},
    {"angle", angle_slope, [](double l) { return law.jets(l).angle; }, [](double l) { return law.angle(l); }, 1.0 / l0},
};

TEST(SegmentLaws, JetsAreTheirValuesDerivatives) {
  for (const LawCase& c : kLaws) {
    for (double l : {0.012, 0.025, 0.04, 0.055, 0.07}) {
      const double h = 1e-6 * l0;
      const Jet j = c.jet(l);
      const double d1 = (c.F(l + h) - c.F(l - h)) / (2 * h);
      const double d2 = (c.jet(l + h).d1 - c.jet(l - h).d1) / (2 * h);
      EXPECT_NEAR(j.d1, d1, 1e-7 * std::abs(j.d1) + 1e-9) << c.name << " at l = " << l;
      EXPECT_NEAR(j.d2, d2, 1e-6 * std::abs(j.d2) + 1e-6) << c.name << " at l = " << l;
      EXPECT_NEAR(j.d1, static_cast<double>(c.f(l)), 1e-14 * std::abs(j.d1) + 1e-15) << c.name << " at l = " << l;
    }
  }
}

// Both branches of the secant (difference quotient above |d| = 1e-6 l0, expansion about b
// below) against the mean of f over [a, b], from 1e-3 l0 down to 1e-13 l0, relative to the
// law's scale (K, 1, 1/l0). The quotient's error is round-off amplified by F/(f d), largest
// at the switch (~1e-10); the expansion's is f'' d^2/6, at most ~1e-13. A wrong expansion (e.g. f(b) alone,
// error f' d/2) would show at 1e-7.
TEST(SegmentLaws, SecantsAreTheMeanForceOnBothBranches) {
  for (const LawCase& c : kLaws) {
    for (double a : {0.025, 0.04, 0.06}) {
      double worst_quotient = 0.0, worst_expansion = 0.0;
      for (double rel = 1e-3; rel > 1e-13; rel /= 3.0) {
        for (double sign : {-1.0, 1.0}) {
          const double b = a + sign * rel * l0;
          const Secant s = secant(a, c.F(a), b, c.jet(b), l0);
          const long double exact = mean_over(c.f, a, b);
          const double err = static_cast<double>(std::abs(s.value - exact)) / c.scale;
          double& worst = std::abs(b - a) > 1e-6 * l0 ? worst_quotient : worst_expansion;
          worst = std::max(worst, err);
        }
      }
      std::printf("[ measured ] %s secant at l = %.3f: quotient %.2e, expansion %.2e (of its scale)\n", c.name, a,
                  worst_quotient, worst_expansion);
      EXPECT_LT(worst_quotient, 1e-9) << c.name << " at " << a;
      EXPECT_LT(worst_expansion, 1e-12) << c.name << " at " << a;
    }
  }
}

// The secant's derivative in b (the Newton Jacobian's entry) against central differences
// of the secant value, on the quotient branch where they are well conditioned, and against
// f'/2 (its limit) on the expansion branch.
TEST(SegmentLaws, SecantDerivativesMatch) {
  for (const LawCase& c : kLaws) {
    const double a = 0.03;
    for (double rel : {1e-2, 1e-3}) {
      const double b = a + rel * l0, h = 1e-4 * rel * l0;
      const double fd = (secant(a, c.F(a), b + h, c.jet(b + h), l0).value -
                         secant(a, c.F(a), b - h, c.jet(b - h), l0).value) /
                        (2 * h);
      const double an = secant(a, c.F(a), b, c.jet(b), l0).d_db;
      EXPECT_NEAR(an, fd, 1e-4 * std::abs(an)) << c.name << ", d = " << rel << " l0";
    }
    const double b = a + 1e-9 * l0;
    EXPECT_NEAR(secant(a, c.F(a), b, c.jet(b), l0).d_db, 0.5 * c.jet(a).d2, 1e-6 * std::abs(c.jet(a).d2))
        << c.name;
  }
}

// The third derivatives (Chebyshev's correction needs them) against central differences of
// the second derivatives, over the admissible range: the differences' error is (h/L)^2 ~
// 1e-8 plus round-off, eps / (h/L) ~ 1e-12 relative (measured: 3e-8 at worst); a wrong
// term or factor is O(1).
TEST(SegmentLaws, ThirdDerivativesAreTheSlopesOfTheSecond) {
  double worst = 0.0;
  for (double f = 0.02; f < 1.98; f += 0.01) {
    const double l = f * l0, h = 1e-4 * law.singular_distance(l, l);
    const SegmentLaw::Jets at = law.jets(l), plus = law.jets(l + h), minus = law.jets(l - h);
    const SegmentLaw::Thirds third = law.thirds(l, at);
    const double fd[3] = {(plus.spring.d2 - minus.spring.d2) / (2 * h), (plus.height.d2 - minus.height.d2) / (2 * h),
                          (plus.angle.d2 - minus.angle.d2) / (2 * h)};
    const double an[3] = {third.spring, third.height, third.angle};
    const double scale[3] = {K / (l0 * l0), 1.0 / (l0 * l0), 1.0 / (l0 * l0 * l0)};  // each law's scale / l0^3
    for (int i = 0; i < 3; ++i) {
      const double rel = std::abs(an[i] - fd[i]) / std::max(std::abs(fd[i]), scale[i]);
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 1e-6) << "l = " << l << ", law " << i;
    }
  }
  std::printf("[ measured ] third derivatives against differences: %.2e at worst\n", worst);
}

// The laws four at a time (libmvec) against one at a time, over the whole admissible range
// including 1e-6 l0 from the singular ends: every jet within 8 ulps of its own size or of
// its law's scale (libmvec promises 4 per function; a lane mixed up or a wrong formula in
// jets_from is off by O(1)). Measured on the development machine: 3 ulps at worst. Where
// the CPU or the build has no vector path, jets_at must be the scalar law to the bit.
TEST(SegmentLawsBatch, VectorPathAgreesWithTheScalarLaws) {
  std::vector<double> lengths;
  for (double f = 1e-6; f < 2.0; f *= 1.07) lengths.push_back(f * l0);
  for (double f = 1e-6; f < 1.0; f *= 1.07) lengths.push_back((2.0 - f) * l0);
  lengths.push_back(0.9 * l0);  // not a multiple of four: the padded tail too
  ASSERT_NE(lengths.size() % 4, 0u);
  std::vector<SegmentLaw::Jets> vector(lengths.size()), scalar(lengths.size());
  jets_at(law, lengths, vector, true);
  jets_at(law, lengths, scalar, false);
  constexpr double eps = std::numeric_limits<double>::epsilon();
  double worst = 0.0;
  auto compare = [&](const Jet& v, const Jet& s, double scale, double l) {
    const double parts[3][2] = {{v.value, s.value}, {v.d1, s.d1}, {v.d2, s.d2}};
    for (int i = 0; i < 3; ++i) {
      const double size = std::max(std::abs(parts[i][1]), scale / std::pow(l0, i));
      const double ulps = std::abs(parts[i][0] - parts[i][1]) / (eps * size);
      worst = std::max(worst, ulps);
      EXPECT_LE(ulps, 8.0) << "l = " << l << ", derivative " << i;
    }
  };
  for (std::size_t k = 0; k < lengths.size(); ++k) {
    compare(vector[k].spring, scalar[k].spring, K * l0, lengths[k]);
    compare(vector[k].height, scalar[k].height, l0, lengths[k]);
    compare(vector[k].angle, scalar[k].angle, 1.0, lengths[k]);
  }
  if (!vector_laws_available()) {
    EXPECT_EQ(worst, 0.0) << "the fallback is not the scalar law";
  }
  std::printf("[ measured ] vector laws against scalar: %.2f ulps at worst over %zu lengths\n", worst,
              lengths.size());
}

// A length's jets do not depend on its place among the others (in a group of four or in
// the padded tail): mirrored or translated bodies see the same laws.
TEST(SegmentLawsBatch, ALengthsJetsDoNotDependOnItsPlace) {
  const std::vector<double> lengths = {0.031, 0.017, 0.031, 0.052, 0.017, 0.031, 0.052};
  std::vector<SegmentLaw::Jets> out(lengths.size());
  jets_at(law, lengths, out);
  auto same_jet = [](const Jet& a, const Jet& b) { return a.value == b.value && a.d1 == b.d1 && a.d2 == b.d2; };
  auto same = [&](const SegmentLaw::Jets& a, const SegmentLaw::Jets& b) {
    return same_jet(a.spring, b.spring) && same_jet(a.height, b.height) && same_jet(a.angle, b.angle);
  };
  EXPECT_TRUE(same(out[0], out[2]));  // lanes 0 and 2
  EXPECT_TRUE(same(out[0], out[5]));  // lane 0 and the tail
  EXPECT_TRUE(same(out[1], out[4]));
  EXPECT_TRUE(same(out[3], out[6]));
  std::vector<SegmentLaw::Jets> alone(1);
  jets_at(law, std::span<const double>(lengths.data() + 3, 1), alone);
  EXPECT_TRUE(same(out[3], alone[0]));
}

}  // namespace
}  // namespace wormtune
