// Geometry and elastic laws of one rhombus segment (MODEL.md section 1), and the secant
// ("discrete gradient") form of each, which makes the energy ledger close exactly:
// force x displacement over a step equals the potential's change over that step.
#pragma once

#include <cmath>
#include <numbers>

namespace wormtune {

// A function's value and first two derivatives at one point.
struct Jet {
  double value, d1, d2;
};

struct SegmentLaw {
  SegmentLaw(double l0, double K)
      : l0(l0), K(K), energy_scale_(2.0 * K * l0 / std::numbers::pi), stiffness_(K * half_pi / l0) {}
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

  // Each law with its first two derivatives, all three at once: the step evaluates them at
  // every Newton iterate, and they share their costly parts (one sincos, log, sqrt, acos).
  struct Jets {
    Jet spring, height, angle;
  };
  Jets jets(double l) const {
    const double a = arg(l), c = std::cos(a), sn = std::sin(a);
    const double h = height(l), h3 = h * h * h;
    return {{-energy_scale_ * std::log(c), K * sn / c, stiffness_ / (c * c)},
            {h, -l / h, -1.0 / h - l * l / h3},
            {std::acos(l / (2.0 * l0)), -1.0 / h, -l / h3}};
  }

 private:
  static constexpr double half_pi = 0.5 * std::numbers::pi;
  double arg(double l) const { return half_pi * (l - l0) / l0; }
  // The laws' constant factors, divided out once (the same bits as in each evaluation).
  double energy_scale_;  // 2 K l0 / pi
  double stiffness_;     // K (pi/2) / l0
};

// Secant of a function f = F' over [a, b]: value = (F(b) - F(a))/(b - a), and its
// derivative with respect to b. For b close to a the difference quotient loses digits
// (relative error ~ eps F / (f d)), so there the secant is its expansion about b,
// f(b) - f'(b) d/2, whose error f'' d^2/6 is some 1e-13 relative at the switch and smaller
// below it. `at_b` = {F, f, f'} at b and Fa = F(a) are passed in: a is the start of the
// step, the same for every Newton iterate, and the caller has the jet at b already.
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

}  // namespace wormtune
