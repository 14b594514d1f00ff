// Closed-form segment geometry (docs/model.md 1) for the physics tests, written out apart from
// the library's SegmentLaw so that the tests check it against an independent formula.
#pragma once

#include <cmath>
#include <numbers>

namespace wormtune::closed_form {

constexpr double l0 = 0.040, K = 13.0;
inline double height(double l) { return 2.0 * std::sqrt(l0 * l0 - 0.25 * l * l); }
inline double spring(double l) { return K * std::tan(0.5 * std::numbers::pi * (l - l0) / l0); }
inline double contact_length(double r) { return 2.0 * std::sqrt(l0 * l0 - r * r); }
// P = -S(l) + (N + F) l/h = 0 on the wall (h = 2r, equal lengths so torsion vanishes).
inline double static_normal(double r, double F) {
  const double l = contact_length(r);
  return spring(l) * height(l) / l - F;
}

}  // namespace wormtune::closed_form
