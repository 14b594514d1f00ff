// Geometry and elastic laws of one rhombus segment (docs/model.md section 1), and the secant
// ("discrete gradient") form of each, which makes the energy ledger close exactly:
// force x displacement over a step equals the potential's change over that step.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wormtune {

// A function's value and first two derivatives at one point.
struct Jet {
  double value, d1, d2;
};

struct SegmentLaw {
  SegmentLaw(double l0, double K)
      : l0(l0),
        K(K),
        energy_scale_(2.0 * K * l0 / std::numbers::pi),
        stiffness_(K * half_pi / l0),
        tan_factor_(2.0 * half_pi / (l0 * K)) {}
  double l0;  // link length
  double K;   // spring scale

  // Height h(l) = 2 sqrt(l0^2 - l^2/4) and its derivatives.
  double height(double l) const { return 2.0 * std::sqrt(l0 * l0 - 0.25 * l * l); }
  // Axial spring S(l) = K tan(pi/2 (l - l0)/l0): its derivative and its potential U.
  double dspring(double l) const {
    double c = std::cos(arg(l));
    return stiffness_ / (c * c);
  }
  double spring_energy(double l) const { return -energy_scale_ * std::log(std::cos(arg(l))); }
  // Link angle phi(l) = acos(l / 2 l0).
  double angle(double l) const { return std::acos(l / (2.0 * l0)); }
  bool admissible(double l) const { return l > 0.0 && l < 2.0 * l0; }
  // The distance of lengths a and b from the laws' singular ends, l = 0 and l = 2 l0 (the
  // tan spring's poles, where h vanishes): the scale on which the laws change, and so of
  // their Taylor series' convergence and of the secants' branch switch.
  double singular_distance(double a, double b) const { return std::min({a, b, 2.0 * l0 - a, 2.0 * l0 - b}); }

  // Each law with its first two derivatives, all three at once: the step evaluates them at
  // every Newton iterate, and they share their costly parts (one sincos, log, sqrt, acos).
  struct Jets {
    Jet spring, height, angle;
  };
  Jets jets(double l) const {
    const double a = arg(l), c = std::cos(a);
    return jets_from(l, c, std::sin(a), std::log(c), std::acos(l / (2.0 * l0)));
  }
  // The jets at l from the costly parts: cos and sin of arg(l), log of that cos, and
  // acos(l / 2 l0) (segment_batch.cc evaluates them four at a time).
  Jets jets_from(double l, double c, double sn, double log_c, double phi) const {
    const double h = height(l), h3 = h * h * h;
    return {{-energy_scale_ * log_c, K * sn / c, stiffness_ / (c * c)}, {h, -l / h, -1.0 / h - l * l / h3},
            {phi, -1.0 / h, -l / h3}};
  }
  double arg(double l) const { return half_pi * (l - l0) / l0; }
  // The third derivatives of the three laws at l, from their jets there (no libm): the
  // second-order terms of the step's Newton correction need them.
  struct Thirds {
    double spring, height, angle;
  };
  Thirds thirds(double l, const Jets& at) const {
    const double ih = 1.0 / at.height.value, ih3 = ih * ih * ih, l_ih2 = l * l * ih * ih;
    // S'' = 2 S' tan(arg) arg' with tan(arg) = S / K: the factor 2 arg' / K divided out once.
    return {at.spring.d2 * at.spring.d1 * tan_factor_, -3.0 * l * ih3 * (1.0 + l_ih2), -ih3 * (1.0 + 3.0 * l_ih2)};
  }

 private:
  static constexpr double half_pi = 0.5 * std::numbers::pi;
  // The laws' constant factors, divided out once (the same bits as in each evaluation).
  double energy_scale_;  // 2 K l0 / pi
  double stiffness_;     // K (pi/2) / l0
  double tan_factor_;    // 2 (pi/2) / (l0 K)
};

// Secant of a function f = F' over [a, b]: value = (F(b) - F(a))/(b - a), and its
// derivative with respect to b. For b close to a the difference quotient loses digits
// (relative error ~ eps F / (f d)), so there the secant is its expansion about b,
// f(b) - f'(b) d/2, whose error f'' d^2/6 is some 1e-13 relative at the switch and smaller
// below it, given `scale`, the distance over which f changes (for the segment laws their
// distance to the singular ends: with l0 instead, a nearly flat rhombus broke the energy
// ledger by 1e-4 of the work). The quotient is exact in energy, the expansion is not.
// `at_b` = {F, f, f'} at b and Fa = F(a) are passed in: a is the start of the step, the
// same for every Newton iterate, and the caller has the jet at b already.
struct Secant {
  double value;
  double d_db;
};

inline Secant secant(double a, double Fa, double b, const Jet& at_b, double scale) {
  const double d = b - a;
  if (std::abs(d) > 1e-6 * scale) {
    const double value = (at_b.value - Fa) / d;
    return {value, (at_b.d1 - value) / d};
  }
  return {at_b.d1 - 0.5 * at_b.d2 * d, 0.5 * at_b.d2};
}

// The secant's second derivative with respect to b, given f' and f'' at b: exact where the
// difference quotient is well conditioned, else its leading term f''(b)/3. It only shapes
// Newton's second-order correction, where a relative error of 1e-3 costs nothing.
// `inverse_d` is 1 / (b - a), or 0 where |b - a| <= 1e-3 scale.
inline double secant_d2(double inverse_d, const Secant& s, const Jet& at_b, double f2_b) {
  return inverse_d != 0.0 ? (at_b.d2 - 2.0 * s.d_db) * inverse_d : f2_b * (1.0 / 3.0);
}
inline double secant_d2_inverse(double a, double b, double scale) {
  return std::abs(b - a) > 1e-3 * scale ? 1.0 / (b - a) : 0.0;
}

}  // namespace wormtune
