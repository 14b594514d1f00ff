// Geometry and elastic laws of one rhombus segment (MODEL.md section 1), and the secant
// ("discrete gradient") form of each, which makes the energy ledger close exactly:
// force x displacement over a step equals the potential's change over that step.
#pragma once

#include <cmath>
#include <numbers>

namespace wormtune {

struct SegmentLaw {
  double l0;  // link length
  double K;   // spring scale

  // Height h(l) = 2 sqrt(l0^2 - l^2/4) and its derivatives.
  double height(double l) const { return 2.0 * std::sqrt(l0 * l0 - 0.25 * l * l); }
  double dheight(double l) const { return -l / height(l); }
  double d2height(double l) const {
    double h = height(l);
    return -1.0 / h - l * l / (h * h * h);
  }
  // Axial spring S(l) = K tan(pi/2 (l - l0)/l0), its derivative, its potential U.
  double spring(double l) const { return K * std::tan(arg(l)); }
  double dspring(double l) const {
    double c = std::cos(arg(l));
    return K * half_pi / l0 / (c * c);
  }
  double spring_energy(double l) const { return -(2.0 * K * l0 / std::numbers::pi) * std::log(std::cos(arg(l))); }
  // Link angle phi(l) = acos(l / 2 l0); dphi/dl = -1/h.
  double angle(double l) const { return std::acos(l / (2.0 * l0)); }
  double dangle(double l) const { return -1.0 / height(l); }
  double d2angle(double l) const {
    double h = height(l);
    return -l / (h * h * h);
  }
  bool admissible(double l) const { return l > 0.0 && l < 2.0 * l0; }

 private:
  static constexpr double half_pi = 0.5 * std::numbers::pi;
  double arg(double l) const { return half_pi * (l - l0) / l0; }
};

// Secant of a function f = F' over [a, b]: value = (F(b) - F(a))/(b - a), and its
// derivative with respect to b. For b close to a the difference quotient loses digits,
// so there it is integrated by 3-point Gauss-Legendre (exact to far below round-off).
struct Secant {
  double value;
  double d_db;
};

// Fa = F(a) is passed in: a is the start of the step, the same for every Newton iterate.
template <class Antiderivative, class Function, class Derivative>
Secant secant(double a, double Fa, double b, double scale, Antiderivative F, Function f, Derivative df) {
  double d = b - a;
  if (std::abs(d) > 1e-6 * scale) {
    double value = (F(b) - Fa) / d;
    return {value, (f(b) - value) / d};
  }
  // Nodes t in [0,1] and weights of 3-point Gauss-Legendre.
  constexpr double t[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
  constexpr double w[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  double value = 0.0, d_db = 0.0;
  for (int q = 0; q < 3; ++q) {
    double s = a + t[q] * d;
    value += w[q] * f(s);
    d_db += w[q] * t[q] * df(s);
  }
  return {value, d_db};
}

}  // namespace wormtune
