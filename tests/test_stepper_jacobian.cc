// The Newton Jacobian of the step against central finite differences of the residual
// (Stepper::jacobian_mismatch), on states with every contact mode at once in the narrowing
// pipe (sloped walls: the r' and r'' terms are exercised), on both branches of the secants:
// difference quotients for displacements ~1e-4 m and expansions about the end for ~1e-9 m.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/model.h"
#include "wormtune/pipe.h"
#include "wormtune/stepper.h"

namespace wormtune {
namespace {

// Central differences with h = 1e-9 l0 on residuals of size ~w u (w = 2m/dt^2 = 2e5) lose
// ~eps |r| / h ~ 1e-4 relative to the entries' scale floor (1e-6 w); the lead measured
// 2.4e-4 at u ~ 1e-4 and 3e-7 at u ~ 1e-9. A wrong term in the Jacobian shows as O(1).
constexpr double kJacobianRel = 1e-3;

struct Probe {
  BodyState state;
  std::vector<double> u, N, T, force;
};

// A 12-segment body straddling the converging part of the paper's narrowing, with lengths
// between 25 and 45 mm, the modes cycling free / stick / slide forward / slide backward,
// and displacements u_j = scale * pattern_j (pattern differences >= 0.1, so that every
// length changes by at least 0.1 scale: one branch of the secants throughout).
Probe make_probe(const Model& model, double scale, double x_start) {
  const int n = model.n;
  Probe p;
  p.state = initial_state(model);
  BodyState& s = p.state;
  s.x[0] = x_start;
  for (int j = 1; j <= n; ++j) s.x[j] = s.x[j - 1] + 0.025 + 0.02 * (0.5 + 0.5 * std::sin(1.7 * j));
  for (int j = 0; j <= n; ++j) s.v[j] = 0.05 * std::cos(0.9 * j);
  const ContactState cycle[4] = {ContactState::free, ContactState::stick, ContactState::slide_forward,
                                 ContactState::slide_backward};
  p.N.assign(n, 0.0);
  p.T.assign(n, 0.0);
  p.force.resize(n);
  for (int k = 0; k < n; ++k) {
    s.mode[k] = cycle[k % 4];
    s.anchor[k] = 0.5 * (s.x[k] + s.x[k + 1]) + 1e-6 * (k % 3);
    if (on_wall(s.mode[k])) {
      p.N[k] = 10.0 + 2.0 * k;
      p.T[k] = 0.1 * (k % 5) - 0.2;
    }
    s.N[k] = p.N[k];
    s.T[k] = p.T[k];
    p.force[k] = 30.0 * std::sin(0.8 * k) - 10.0;
  }
  p.u.resize(n + 1);
  for (int j = 0; j <= n; ++j) p.u[j] = scale * (0.3 * j + 0.5 * ((j * 7) % 3));  // steps of >= 0.1 scale
  return p;
}

Config narrowing_body() {
  Config c;
  c.pipe = paper_narrowing_pipe();
  return c;
}

double mismatch(const Model& model, Probe& p, double dt) {
  Stepper stepper(model);
  return stepper.jacobian_mismatch(p.state, p.force, dt, p.u, p.N, p.T);
}

// Converging, mid-narrowing and diverging walls, at two steps, with displacements of size
// u_scale (1e-4 m takes the secants' difference quotient, 1e-9 m their expansion).
void expect_jacobian_matches(double u_scale) {
  const Model model(narrowing_body());
  for (double x_start : {0.62, 0.75, 0.86}) {
    for (double dt : {1e-3, 2.5e-4}) {
      Probe p = make_probe(model, u_scale, x_start);
      const double m = mismatch(model, p, dt);
      std::printf("[ measured ] Jacobian mismatch, u ~ %.0e m, start %.2f m, dt %.2g s: %.3e\n", u_scale, x_start,
                  dt, m);
      EXPECT_LT(m, kJacobianRel) << "start " << x_start << ", dt " << dt;
    }
  }
}

TEST(StepperJacobian, MatchesFiniteDifferencesOnTheSecantBranch) { expect_jacobian_matches(1e-4); }

TEST(StepperJacobian, MatchesFiniteDifferencesOnTheExpansionBranch) { expect_jacobian_matches(1e-9); }

// Chebyshev's second-order term against central second differences of the residual along
// the Newton step d: their own error is fourth order, (|d| / 0.02 m)^2, plus round-off.
// With displacements ~1e-4 m every length changes by more than 1e-3 of its distance to
// the laws' singular ends, so the secants take their exact second derivative, and |d| =
// 1e-5 m: measured 6e-6 at worst, against 1e-2 (the torsion's cross term, the smallest) to
// O(1) for a term left out. With displacements ~5e-6 m the lengths change by less than
// 1e-3 of that distance, the secants take their leading term f''/3 (the laws' third
// derivatives), exact to O(5e-6 m / 0.02 m), and |d| = 3e-6 m: there the differences'
// round-off, eps U / (dl |d|^2), dominates (measured 9e-4 at worst, falling as the sizes
// grow), against O(1) for wrong third derivatives. The wall's third derivative is left
// out: only sliding contacts on sloped walls feel it.
void expect_second_order_matches(double u_scale, double d_size, double tolerance) {
  const Model model(narrowing_body());
  for (double x_start : {0.62, 0.75, 0.86}) {
    for (double dt : {1e-3, 2.5e-4}) {
      Probe p = make_probe(model, u_scale, x_start);
      Stepper stepper(model);
      const double m = stepper.second_order_mismatch(p.state, p.force, dt, p.u, p.N, p.T, d_size);
      std::printf("[ measured ] second-order mismatch, u ~ %.0e m, start %.2f m, dt %.2g s: %.3e\n", u_scale,
                  x_start, dt, m);
      EXPECT_LT(m, tolerance) << "start " << x_start << ", dt " << dt;
    }
  }
}

TEST(StepperJacobian, SecondOrderTermMatchesSecondDifferences) { expect_second_order_matches(1e-4, 1e-5, 1e-4); }

TEST(StepperJacobian, SecondOrderTermMatchesOnTheLeadingTermBand) { expect_second_order_matches(5e-6, 3e-6, 3e-3); }

TEST(StepperJacobian, ProbesCoverEveryModeOnSlopedWalls) {
  // Guards the two tests above against a probe that silently stopped testing anything.
  const Model model(narrowing_body());
  Probe p = make_probe(model, 1e-4, 0.75);
  int modes[5] = {0, 0, 0, 0, 0};
  double steepest = 0.0;
  for (int k = 0; k < model.n; ++k) {
    ++modes[static_cast<int>(p.state.mode[k])];
    const double l = p.state.x[k + 1] - p.state.x[k];
    EXPECT_GT(l, 0.0);
    EXPECT_LT(l, 2.0 * model.l0);
    if (on_wall(p.state.mode[k]))
      steepest = std::max(steepest, std::abs(model.pipe.slope(0.5 * (p.state.x[k] + p.state.x[k + 1]))));
  }
  EXPECT_GT(modes[0], 0);
  EXPECT_GT(modes[1], 0);
  EXPECT_GT(modes[3], 0);
  EXPECT_GT(modes[4], 0);
  EXPECT_GT(steepest, 0.05);
  for (int k = 0; k < model.n; ++k) EXPECT_GE(std::abs(p.u[k + 1] - p.u[k]), 0.09e-4);
}

}  // namespace
}  // namespace wormtune
