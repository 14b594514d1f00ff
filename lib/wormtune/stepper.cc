#include "wormtune/stepper.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wormtune/segment_batch.h"

namespace wormtune {

namespace {

// Unknown layout along the body: [x0, x1, N0, T0, x2, N1, T1, x3, ...] (segment k joins
// nodes k and k+1). A segment's forces come after both its nodes, so that by the time
// elimination reaches them, their pivots are the contact's own (well-scaled) Schur
// complement and the LU needs no row interchanges.
constexpr int ix(int node) { return node == 0 ? 0 : 3 * node - 2; }
constexpr int iN(int seg) { return 3 * seg + 2; }
constexpr int iT(int seg) { return 3 * seg + 3; }

// A vanishing tangential compliance (m/N) of sticking contacts, anchored where the stick
// began: it makes the forces of adjacent sticking segments (statically indeterminate)
// unique, the least-squares choice, while the contact point moves by at most
// compliance * |T| (1 nm at 10 N), without accumulating. Much smaller values amplify the
// round-off of the gap (1e-17 m) into the indeterminate forces by 1/compliance.
constexpr double stick_compliance = 1e-10;
// The same role for the multipliers of the velocity projection.
constexpr double projection_compliance = 1e-12;
constexpr int max_newton = 30;
// A block of contacts that reverses its slip changes one mode per pass, two passes each.
constexpr int max_active_set_passes = 96;

}  // namespace

BodyState initial_state(const Model& model) {
  BodyState s;
  int n = model.n;
  s.x.resize(n + 1);
  for (int j = 0; j <= n; ++j) s.x[j] = model.body.start_m + j * model.body.initial_length_m;
  s.v.assign(n + 1, 0.0);
  s.mode.assign(n, ContactState::free);
  s.anchor.assign(n, 0.0);
  s.N.assign(n, 0.0);
  s.T.assign(n, 0.0);
  return s;
}

Stepper::Stepper(const Model& model)
    : model_(model),
      law_{model.l0, model.K},
      n_(model.n),
      jac_(3 * model.n + 1),
      proj_(3 * model.n + 1),
      u_(n_ + 1), v1_(n_ + 1), N_(n_), T_(n_), mode_(n_), anchor_(n_), fresh_(n_), tries_(n_), mask_(n_), active_(3 * n_ + 1, 1),
      residual_(3 * n_ + 1), delta_(3 * n_ + 1),
      start_(n_), end_(n_), x1_(n_ + 1), end_x_(n_ + 1, std::numeric_limits<double>::quiet_NaN()), vb0s_(n_),
      l1s_(n_), jets1_(n_), wall1_(n_), theta_mid_(n_ + 1), secants1_(n_), theta1_(n_ + 1), theta2_(n_ + 1),
      free_gap1_(n_) {
  proposals_.reserve(n_);  // no allocation in a step
}

// A segment's quantities at one state (the start or the committed end of a step): length
// l, contact point xbar, given its laws at l.
Stepper::SegmentAt Stepper::segment_at(double l, double xbar, const SegmentLaw::Jets& law) const {
  const Jet wall = model_.pipe.jet(xbar);
  return {l, xbar, law.spring.value, law.height.value, law.angle.value, wall.value, wall.d1,
          std::sqrt(1.0 + wall.d1 * wall.d1)};
}

// Whether Newton's last correction moved segment k's length to l by less than 1e-5 of its
// distance to the laws' singular ends (l -> 0, and l -> 2 l0 where the tan spring and the
// height's derivatives blow up).
bool Stepper::carries_to_end(int k, double l) const {
  return std::abs(l - l1s_[k]) <= 1e-5 * law_.singular_distance(l, l);
}

// Segment k's laws at its committed length l: then those of the last Newton iterate,
// carried over that correction by their Taylor series to third order, whose quartic term
// is below 1e-20 of each value: the evaluation at l to round-off, without its sincos, log
// and acos (only the values are used; the derivatives are carried one order less). Else
// evaluated afresh.
SegmentLaw::Jets Stepper::laws_at_end(int k, double l) const {
  if (!carries_to_end(k, l)) return law_.jets(l);
  const SegmentLaw::Jets& at = jets1_[k];
  const SegmentLaw::Thirds third = law_.thirds(l1s_[k], at);
  const double d = l - l1s_[k];
  auto carry = [d](const Jet& f, double f3) -> Jet {
    return {f.value + d * (f.d1 + 0.5 * d * (f.d2 + d * f3 / 3.0)), f.d1 + d * (f.d2 + 0.5 * d * f3),
            f.d2 + d * f3};
  };
  return {carry(at.spring, third.spring), carry(at.height, third.height), carry(at.angle, third.angle)};
}

// Contact modes start as they ended the last step (a new impact now counts as a stick);
// forces are warm-started from the last step and positions from the velocities. The
// segments' start values are the last step's end values when the state is the one that
// step left (they were computed for its ledger), else they are evaluated here.
void Stepper::begin(const BodyState& s, double dt) {
  const bool continues = std::equal(s.x.begin(), s.x.end(), end_x_.begin());
  for (int k = 0; k < n_; ++k) {
    mode_[k] = s.mode[k] == ContactState::impact ? ContactState::stick : s.mode[k];
    anchor_[k] = s.anchor[k];
    fresh_[k] = 0;
    tries_[k] = 0;
    bool contact = on_wall(mode_[k]);
    N_[k] = contact ? s.N[k] : 0.0;
    T_[k] = contact ? s.T[k] : 0.0;
    const double l = s.x[k + 1] - s.x[k];
    start_[k] = continues ? end_[k] : segment_at(l, 0.5 * (s.x[k] + s.x[k + 1]), law_.jets(l));
    vb0s_[k] = 0.5 * (s.v[k] + s.v[k + 1]);
  }
  for (int j = 0; j <= n_; ++j) u_[j] = dt * s.v[j];
  // Constant velocity can stretch a nearly flat segment past 2 l0, where its laws are
  // undefined (and the step would fail for nothing): shorten the guess until every length
  // is admissible, as Newton's own line search does; the start state itself is.
  auto admissible = [&](double scale) {
    for (int k = 0; k < n_; ++k)
      if (!law_.admissible(start_[k].l + scale * (u_[k + 1] - u_[k]))) return false;
    return true;
  };
  double scale = 1.0;
  while (!admissible(scale) && scale > 0x1p-30) scale *= 0.5;
  if (scale < 1.0)
    for (double& uj : u_) uj *= scale;
}

StepResult Stepper::step(BodyState& s, std::span<const double> force, double dt, bool accept_events,
                         std::span<const double> external) {
  StepResult r;
  const double m = model_.m;
  begin(s, dt);
  external_ = external;

  // Active set: solve for fixed modes, then correct the modes that the solution violates.
  bool consistent = false;
  for (int pass = 1; pass <= max_active_set_passes && !consistent; ++pass) {
    r.active_set_passes = pass;
    if (!newton(s, force, dt, r)) return r;
    consistent = update_modes(dt);
  }
  if (!consistent) {
    r.outcome = StepResult::Outcome::not_converged;
    return r;
  }
  r.complementarity = complementarity();
  if (r.complementarity > complementarity_tolerance) {
    r.outcome = StepResult::Outcome::not_converged;
    return r;
  }
  arrest_stopped_slips(dt);
  for (int k = 0; k < n_; ++k) {
    ContactState before = s.mode[k] == ContactState::impact ? ContactState::stick : s.mode[k];
    r.event = r.event || mode_[k] != before;
  }
  if (r.event && !accept_events) {
    r.outcome = StepResult::Outcome::event_rejected;
    return r;
  }

  // Every segment at the positions the step commits: one evaluation serves the ledger's end
  // terms, the velocity projection and the next step's start values (so that the stored
  // energies telescope exactly from step to step).
  for (int j = 0; j <= n_; ++j) x1_[j] = s.x[j] + u_[j];
  // Newton kept the lengths start + (u_{k+1} - u_k) admissible; the positions x0 + u can
  // still round a length onto 0 or 2 l0, where the laws are not defined. Checked before
  // end_, the next step's memo, is overwritten.
  for (int k = 0; k < n_; ++k) {
    if (!law_.admissible(x1_[k + 1] - x1_[k])) {
      r.outcome = StepResult::Outcome::length_limit;
      return r;
    }
  }
  for (int k = 0; k < n_; ++k) {
    const double l = x1_[k + 1] - x1_[k];
    end_[k] = segment_at(l, 0.5 * (x1_[k] + x1_[k + 1]), laws_at_end(k, l));
  }

  // Energy ledger of the step.
  StepEnergy& e = r.energy;
  for (int k = 0; k < n_; ++k) {
    const SegmentAt &a = start_[k], &b = end_[k];
    const double dl = length1(k) - a.l;
    const double work = -force[k] * (b.h - a.h);
    e.actuator_work += work;
    e.actuator_positive_work += std::max(work, 0.0);
    e.spring += b.U - a.U;
    e.damper += model_.c_damper * dl * dl / dt;
    e.slip -= 2.0 * T_[k] * (xbar1(k) - a.xbar);
    if (N_[k] != 0.0) {
      const double g0 = 2.0 * a.r - a.h, g1 = 2.0 * b.r - b.h;
      (fresh_[k] ? e.impact : e.numerical) -= N_[k] * (g1 - g0);
      r.max_impulse = std::max(r.max_impulse, N_[k] * dt);
    }
  }
  for (int k = 0; k + 1 < n_; ++k) {
    const double th0 = start_[k + 1].phi - start_[k].phi, th1 = end_[k + 1].phi - end_[k].phi;
    e.torsion += 0.5 * model_.k_torsion * (th1 * th1 - th0 * th0);
  }
  double kinetic0 = 0.0, kinetic1 = 0.0;
  for (int j = 0; j <= n_; ++j) {
    if (!external_.empty()) e.external_work += external_[j] * u_[j];
    v1_[j] = 2.0 * u_[j] / dt - s.v[j];
    kinetic0 += 0.5 * m * s.v[j] * s.v[j];
  }
  // Inelastic end of step: first the contacts that kept their mode (what the scheme removes
  // there is numerical, and vanishes as dt shrinks), then with the new contacts and the
  // changed modes added (an impact, e.g. a sliding neighbour arrested by a landing). The
  // two projections are nested in the kinetic-energy metric, so their losses add up exactly.
  bool any_change = false;
  for (int k = 0; k < n_; ++k) {
    const ContactState before = s.mode[k] == ContactState::impact ? ContactState::stick : s.mode[k];
    mask_[k] = on_wall(mode_[k]) && !fresh_[k] && mode_[k] == before;
    any_change = any_change || (on_wall(mode_[k]) && !mask_[k]);
  }
  e.numerical += project_velocities(mask_);
  if (any_change) {
    for (int k = 0; k < n_; ++k) mask_[k] = on_wall(mode_[k]);
    e.impact += project_velocities(mask_);
  }
  for (int j = 0; j <= n_; ++j) kinetic1 += 0.5 * m * v1_[j] * v1_[j];
  e.kinetic = kinetic1 - kinetic0;

  // Commit.
  for (int k = 0; k < n_; ++k) {
    s.mode[k] = (fresh_[k] && sticking(mode_[k])) ? ContactState::impact : mode_[k];
    s.anchor[k] = anchor_[k];
    const bool contact = on_wall(mode_[k]);  // a free segment's forces are exactly zero,
    s.N[k] = contact ? N_[k] : 0.0;          // not Newton's round-off
    s.T[k] = contact ? T_[k] : 0.0;
  }
  s.x = x1_;
  end_x_ = x1_;
  s.v = v1_;
  r.outcome = StepResult::Outcome::accepted;
  return r;
}

// The unknowns of the Newton system: every displacement, and N and T of the contacts.
void Stepper::select_newton_unknowns() {
  for (int j = 0; j <= n_; ++j) active_[ix(j)] = 1;
  for (int k = 0; k < n_; ++k) active_[iN(k)] = active_[iT(k)] = on_wall(mode_[k]);
  jac_.set_active(active_);
}

// The largest displacement and the largest force in a vector of the unknowns' layout.
Stepper::Sizes Stepper::sizes(std::span<const double> d) const {
  Sizes z;
  for (int j = 0; j <= n_; ++j) z.x = std::max(z.x, std::abs(d[ix(j)]));
  for (int k = 0; k < n_; ++k) z.f = std::max({z.f, std::abs(d[iN(k)]), std::abs(d[iT(k)])});
  return z;
}

// Newton's method on the smooth system of the current modes; keeps every length inside
// (0, 2 l0), where the spring law is defined.
bool Stepper::newton(const BodyState& s0, std::span<const double> force, double dt, StepResult& r) {
  select_newton_unknowns();
  const double tol_x = 1e-12 * model_.l0;
  // Forces are resolved no better than a few ulps of length times the stiffest coupling:
  // the inertia 2m/dt^2, or 1/compliance for the indeterminate forces of adjacent sticks.
  const double length_resolution = 16.0 * std::numeric_limits<double>::epsilon() * model_.l0;
  const double tol_f =
      1e-9 * model_.K + length_resolution * (2.0 * model_.m / (dt * dt) + 1.0 / stick_compliance);
  double dx_last = 0.0, df_last = 0.0;  // the previous full correction's sizes, 0 if none
  bool corrected_last = false;           // whether it had Chebyshev's correction
  for (int it = 1; it <= max_newton; ++it) {
    ++r.newton_iterations;
    assemble(s0, force, dt, true);
    if (!jac_.factor()) {
      r.outcome = StepResult::Outcome::not_converged;
      return false;
    }
    for (std::size_t i = 0; i < residual_.size(); ++i) delta_[i] = -residual_[i];
    jac_.solve(delta_);
    // Chebyshev's correction of the Newton step d: -J^-1 (1/2) F''[d, d] (residual_ serves
    // as its scratch), which makes the iteration converge cubically. Where it is not small
    // against d, the quadratic model is not to be trusted and the step stays Newton's; a
    // step within 1000 tolerances needs none (Newton's own error after it is far below them).
    const Sizes newton_step = sizes(delta_);
    bool corrected = false;
    if (newton_step.x > 1e3 * tol_x || newton_step.f > 1e3 * tol_f) {
      second_order(delta_, force, dt, residual_);
      for (double& ci : residual_) ci = -ci;
      jac_.solve(residual_);
      const Sizes correction = sizes(residual_);
      corrected = correction.x <= 0.5 * newton_step.x && correction.f <= 0.5 * std::max(newton_step.f, tol_f);
      if (corrected)
        for (std::size_t i = 0; i < delta_.size(); ++i) delta_[i] += residual_[i];
    }
    double alpha = 1.0;
    auto admissible = [&](double a) {
      for (int k = 0; k < n_; ++k) {
        double l = length1(k) + a * (delta_[ix(k + 1)] - delta_[ix(k)]);
        if (!law_.admissible(l)) return false;
      }
      return true;
    };
    while (!admissible(alpha)) {
      alpha *= 0.5;
      if (alpha < 1e-6) {
        r.outcome = StepResult::Outcome::length_limit;
        return false;
      }
    }
    // Whether the step reaches more than 1e-3 of some segment's way to the laws' singular
    // ends: below that, their Taylor series converge fast and the corrections' ratios
    // measure the order of convergence.
    bool far_reaching = false;
    for (int k = 0; k < n_; ++k) {
      const double l = length1(k);
      const double change = std::abs(delta_[ix(k + 1)] - delta_[ix(k)]);
      far_reaching = far_reaching || change > 1e-3 * law_.singular_distance(l, l);
    }
    for (int j = 0; j <= n_; ++j) u_[j] += alpha * delta_[ix(j)];
    for (int k = 0; k < n_; ++k) {
      N_[k] += alpha * delta_[iN(k)];
      T_[k] += alpha * delta_[iT(k)];
    }
    const auto [dx, df] = sizes(delta_);
    if (!std::isfinite(dx) || !std::isfinite(df)) {
      r.outcome = StepResult::Outcome::not_converged;
      return false;
    }
    if (alpha == 1.0 && dx <= tol_x && df <= tol_f) return true;
    // Converging with order p (2 for Newton, 3 after two corrected steps in a row), each
    // next correction is about the last one times its ratio to the one before to the power
    // p; the forces also shrink with the positions (they are set by them through the stiff
    // couplings), so the slower of the two ratios is taken for them. When both predicted
    // corrections are far inside their tolerances, one more iteration (a third of a step's
    // cost) would change the iterate by less. The ratios, not the correction's own size,
    // measure the order: where a law's second derivative vanishes (the spring's at l0) the
    // correction is small but the error is set by the third. They are trusted only for a
    // step that reaches less than 1e-3 of the way to a singular end: further out a lucky
    // ratio (after a line search, on a nearly flat rhombus) would stop Newton short.
    if (alpha == 1.0 && dx_last > 0.0 && !far_reaching) {
      const bool cubic = corrected && corrected_last;
      auto power = [cubic](double ratio) { return ratio * ratio * (cubic ? ratio : 1.0); };
      const double cx = power(dx / dx_last);
      const double cf = df_last > 0.0 ? std::max(cx, power(df / df_last)) : cx;
      if (dx * cx <= tol_x / 16 && df * cf <= tol_f / 16) return true;
    }
    dx_last = alpha == 1.0 ? dx : 0.0;
    df_last = alpha == 1.0 ? df : 0.0;
    corrected_last = corrected;
  }
  r.outcome = StepResult::Outcome::not_converged;
  return false;
}

// Residual (and Jacobian) of the step equations at the current iterate.
//   node j:     m (2 (x1 - x0)/dt - 2 v0)/dt - f_j = 0
//   segment k:  normal row   g_k(x1) = 0 on the wall,  N_k = 0 free
//               tangent row  xbar1 - anchor + c T = 0 sticking,
//                            T + mu cone sigma N = 0 sliding,  T = 0 free
// where f is the sum of the secant forces. Constraint rows are scaled by w = 2m/dt^2 to
// balance the matrix for pivoting.
void Stepper::assemble(const BodyState& s0, std::span<const double> force, double dt, bool jacobian) {
  const double m = model_.m, kt = model_.k_torsion, c = model_.c_damper, l0 = model_.l0;
  const double w = 2.0 * m / (dt * dt);
  const Pipe& pipe = model_.pipe;
  std::fill(residual_.begin(), residual_.end(), 0.0);
  if (jacobian) jac_.clear();

  for (int j = 0; j <= n_; ++j) {
    residual_[ix(j)] = m * (2.0 * u_[j] / dt - 2.0 * s0.v[j]) / dt - (external_.empty() ? 0.0 : external_[j]);
    if (jacobian) jac_.add(ix(j), ix(j), w);
  }
  // Each segment's laws and the wall under each contact at the iterate, evaluated once
  // (no wall force acts on a free segment: its N and T are exactly zero).
  for (int k = 0; k < n_; ++k) {
    l1s_[k] = length1(k);
    if (on_wall(mode_[k])) wall1_[k] = pipe.jet(xbar1(k));
  }
  jets_at(law_, l1s_, jets1_);
  // Joint angles at the midpoint of the step: theta_mid_[k] is the joint between segments
  // k-1 and k (theta_mid_[0] = theta_mid_[n] = 0, no joint at the ends).
  theta_mid_[0] = theta_mid_[n_] = 0.0;
  for (int k = 1; k < n_; ++k)
    theta_mid_[k] = 0.5 * ((start_[k].phi - start_[k - 1].phi) + (jets1_[k].angle.value - jets1_[k - 1].angle.value));

  for (int k = 0; k < n_; ++k) {
    const double la = start_[k].l, lb = l1s_[k], scale = law_.singular_distance(la, lb);
    const SegmentLaw::Jets& at = jets1_[k];
    const Secant S = secant(la, start_[k].U, lb, at.spring, scale);
    const Secant H = secant(la, start_[k].h, lb, at.height, scale);
    const Secant P = secant(la, start_[k].phi, lb, at.angle, scale);
    const bool contact = on_wall(mode_[k]);
    const double xb0 = start_[k].xbar, xb1 = xbar1(k);
    const Secant R = contact ? secant(xb0, start_[k].r, xb1, wall1_[k], l0) : Secant{};
    secants1_[k] = {S, H, P, R};

    // Generalised force lengthening segment k: spring, actuator, damper, wall, torsion.
    const double dtheta = theta_mid_[k] - theta_mid_[k + 1];  // dE_torsion/dphi_k / kt
    const double Q = -S.value - (force[k] + N_[k]) * H.value - c * (lb - la) / dt - kt * dtheta * P.value;
    const double A = contact ? N_[k] * R.value + T_[k] : 0.0;  // axial wall force on each of the two nodes
    residual_[ix(k)] += Q - A;
    residual_[ix(k + 1)] += -Q - A;

    // Constraint rows; a free segment's N and T are not unknowns (select_newton_unknowns).
    double mu = 0.0, sigma = 0.0;
    if (contact) {
      residual_[iN(k)] = w * (2.0 * wall1_[k].value - at.height.value);
      if (sticking(mode_[k])) {
        residual_[iT(k)] = w * ((xb0 - anchor_[k]) + 0.5 * (u_[k] + u_[k + 1]) + stick_compliance * T_[k]);
      } else {
        sigma = mode_[k] == ContactState::slide_forward ? 1.0 : -1.0;
        mu = sigma > 0 ? model_.mu_k_forward : model_.mu_k_backward;
        residual_[iT(k)] = T_[k] + mu * start_[k].cone * sigma * N_[k];
      }
    }
    if (!jacobian) continue;

    // d(residual)/d(l1) of this segment's own terms, through l1 = x_{k+1} - x_k.
    const int a = (k >= 1) ? 1 : 0, b = (k + 1 < n_) ? 1 : 0;
    const double dphi1 = at.angle.d1;
    const double dQ_dl = -S.d_db - (force[k] + N_[k]) * H.d_db - c / dt -
                         kt * (0.5 * (a + b) * dphi1 * P.value + dtheta * P.d_db);
    auto add_length_derivative = [&](int seg, double dQ) {  // Q_k's dependence on l1_seg
      jac_.add(ix(k), ix(seg + 1), dQ);
      jac_.add(ix(k), ix(seg), -dQ);
      jac_.add(ix(k + 1), ix(seg + 1), -dQ);
      jac_.add(ix(k + 1), ix(seg), dQ);
    };
    add_length_derivative(k, dQ_dl);
    // Torsion couples the neighbours' lengths through the joint angles.
    if (a) add_length_derivative(k - 1, kt * 0.5 * jets1_[k - 1].angle.d1 * P.value);
    if (b) add_length_derivative(k + 1, kt * 0.5 * jets1_[k + 1].angle.d1 * P.value);
    if (!contact) continue;
    // Wall force terms: dQ/dN = -H, dA/dN = R, dA/dT = 1, dA/dxbar1 = N dR.
    for (int node : {k, k + 1}) {
      double side = node == k ? 1.0 : -1.0;
      jac_.add(ix(node), iN(k), side * (-H.value) - R.value);
      jac_.add(ix(node), iT(k), -1.0);
      jac_.add(ix(node), ix(k), -0.5 * N_[k] * R.d_db);
      jac_.add(ix(node), ix(k + 1), -0.5 * N_[k] * R.d_db);
    }
    const double gslope = wall1_[k].d1, dg_dl = -at.height.d1;
    jac_.add(iN(k), ix(k), w * (gslope - dg_dl));
    jac_.add(iN(k), ix(k + 1), w * (gslope + dg_dl));
    if (sticking(mode_[k])) {
      jac_.add(iT(k), ix(k), 0.5 * w);
      jac_.add(iT(k), ix(k + 1), 0.5 * w);
      jac_.add(iT(k), iT(k), w * stick_compliance);
    } else {
      jac_.add(iT(k), iT(k), 1.0);
      jac_.add(iT(k), iN(k), mu * start_[k].cone * sigma);
    }
  }
}

// Half the residual's second directional derivative along d, (1/2) F''[d, d], at the
// iterate of the last assemble(): the quadratic term of the residual's Taylor series, which
// Chebyshev's correction removes. Only the segments' laws and the wall are nonlinear (the
// inertia and the tangent rows are linear), and their third derivatives are algebraic in
// the jets, so this costs no libm. The wall's third derivative is left out (the secant of r
// takes its exact second derivative where the contact point moved more than 1e-3 l0, else
// zero): that only slows the correction's convergence on sloped walls.
void Stepper::second_order(std::span<const double> d, std::span<const double> force, double dt,
                           std::span<double> out) {
  const double kt = model_.k_torsion, l0 = model_.l0, w = 2.0 * model_.m / (dt * dt);
  auto dl = [&](int k) { return d[ix(k + 1)] - d[ix(k)]; };
  std::fill(out.begin(), out.end(), 0.0);
  // The joint angles' first and second derivatives along d (zero at the ends).
  theta1_[0] = theta1_[n_] = theta2_[0] = theta2_[n_] = 0.0;
  for (int k = 1; k < n_; ++k) {
    const double e = dl(k), e_before = dl(k - 1);
    theta1_[k] = 0.5 * (jets1_[k].angle.d1 * e - jets1_[k - 1].angle.d1 * e_before);
    theta2_[k] = 0.5 * (jets1_[k].angle.d2 * e * e - jets1_[k - 1].angle.d2 * e_before * e_before);
  }
  for (int k = 0; k < n_; ++k) {
    const double la = start_[k].l, lb = l1s_[k], e = dl(k), e2 = e * e;
    const SegmentLaw::Jets& at = jets1_[k];
    const SegmentLaw::Thirds third = law_.thirds(lb, at);
    const Secants& sc = secants1_[k];
    const double inverse_d = secant_d2_inverse(la, lb, law_.singular_distance(la, lb));
    const double S2 = secant_d2(inverse_d, sc.S, at.spring, third.spring);
    const double H2 = secant_d2(inverse_d, sc.H, at.height, third.height);
    const double P2 = secant_d2(inverse_d, sc.P, at.angle, third.angle);
    const bool contact = on_wall(mode_[k]);
    const double dN = contact ? d[iN(k)] : 0.0;
    const double dtheta = theta_mid_[k] - theta_mid_[k + 1];
    const double D1 = theta1_[k] - theta1_[k + 1], D2 = theta2_[k] - theta2_[k + 1];
    const double Q2 = -S2 * e2 - (force[k] + N_[k]) * H2 * e2 - 2.0 * dN * sc.H.d_db * e -
                      kt * (D2 * sc.P.value + 2.0 * D1 * sc.P.d_db * e + dtheta * P2 * e2);
    double A2 = 0.0;
    if (contact) {
      const double db = 0.5 * (d[ix(k)] + d[ix(k + 1)]);
      const double R2 = secant_d2(secant_d2_inverse(start_[k].xbar, xbar1(k), l0), sc.R, wall1_[k], 0.0);
      A2 = 2.0 * dN * sc.R.d_db * db + N_[k] * R2 * db * db;
      out[iN(k)] = 0.5 * w * (2.0 * wall1_[k].d2 * db * db - at.height.d2 * e2);
    }
    out[ix(k)] += 0.5 * (Q2 - A2);
    out[ix(k + 1)] += 0.5 * (-Q2 - A2);
  }
}

Stepper::EndValuesCheck Stepper::end_values_check() const {
  EndValuesCheck check;
  for (int k = 0; k < n_; ++k) {
    const SegmentAt& e = end_[k];
    const SegmentLaw::Jets fresh = law_.jets(e.l);
    check.worst = std::max({check.worst, std::abs(e.U - fresh.spring.value) / (model_.K * model_.l0),
                            std::abs(e.h - fresh.height.value) / model_.l0,
                            std::abs(e.phi - fresh.angle.value)});
    check.carried += carries_to_end(k, e.l);
  }
  return check;
}

// The test probes' iterate: displacements u and, of the contacts, forces N and T.
void Stepper::load_iterate(std::span<const double> u, std::span<const double> N, std::span<const double> T) {
  std::copy(u.begin(), u.end(), u_.begin());
  std::copy(N.begin(), N.end(), N_.begin());
  std::copy(T.begin(), T.end(), T_.begin());
}

// The iterate's variable of unknown idx (the inverse of ix, iN, iT).
double& Stepper::unknown(int idx) {
  if (idx <= 1) return u_[idx];
  const int seg = (idx - 2) / 3, kind = (idx - 2) % 3;
  return kind == 0 ? N_[seg] : (kind == 1 ? T_[seg] : u_[seg + 2]);
}

double Stepper::jacobian_mismatch(const BodyState& s, std::span<const double> force, double dt,
                                  std::span<const double> u, std::span<const double> N,
                                  std::span<const double> T) {
  begin(s, dt);
  external_ = {};
  auto is_displacement = [](int idx) { return idx <= 1 || (idx - 2) % 3 == 2; };
  load_iterate(u, N, T);
  select_newton_unknowns();
  assemble(s, force, dt, true);
  const int size = 3 * n_ + 1;
  double worst = 0.0;
  std::vector<double> plus(size), minus(size);
  for (int col = 0; col < size; ++col) {
    if (!active_[col]) continue;
    const double h = is_displacement(col) ? 1e-9 * model_.l0 : 1e-6;
    load_iterate(u, N, T);
    unknown(col) += h;
    assemble(s, force, dt, false);
    plus = residual_;
    load_iterate(u, N, T);
    unknown(col) -= h;
    assemble(s, force, dt, false);
    minus = residual_;
    load_iterate(u, N, T);
    assemble(s, force, dt, true);
    for (int row = 0; row < size; ++row) {
      if (!active_[row]) continue;
      double fd = (plus[row] - minus[row]) / (2 * h);
      double an = jac_.at(row, col);
      double scale = std::max({std::abs(fd), std::abs(an), 1e-6 * 2.0 * model_.m / (dt * dt)});
      worst = std::max(worst, std::abs(fd - an) / scale);
    }
  }
  return worst;
}

double Stepper::second_order_mismatch(const BodyState& s, std::span<const double> force, double dt,
                                      std::span<const double> u, std::span<const double> N,
                                      std::span<const double> T, double size_m) {
  begin(s, dt);
  external_ = {};
  load_iterate(u, N, T);
  select_newton_unknowns();
  assemble(s, force, dt, true);
  if (!jac_.factor()) return std::numeric_limits<double>::infinity();
  const int size = 3 * n_ + 1;
  std::vector<double> d(size), base(size), term(size);
  for (int i = 0; i < size; ++i) d[i] = -residual_[i];
  jac_.solve(d);
  double largest = 0.0;
  for (int j = 0; j <= n_; ++j) largest = std::max(largest, std::abs(d[ix(j)]));
  for (double& di : d) di *= size_m / largest;
  second_order(d, force, dt, term);  // at the iterate of the last assemble()
  for (int i = 0; i < size; ++i) base[i] = active_[i] ? unknown(i) : 0.0;
  auto residual_along = [&](double a) {
    for (int i = 0; i < size; ++i)
      if (active_[i]) unknown(i) = base[i] + a * d[i];
    assemble(s, force, dt, false);
    return residual_;
  };
  const std::vector<double> plus = residual_along(1.0), minus = residual_along(-1.0), mid = residual_along(0.0);
  double scale = 0.0;
  for (int row = 0; row < size; ++row) scale = std::max(scale, std::abs(term[row]));
  double worst = 0.0;
  for (int row = 0; row < size; ++row) {
    if (!active_[row]) continue;
    const double fd = 0.5 * (plus[row] - 2.0 * mid[row] + minus[row]);
    worst = std::max(worst, std::abs(fd - term[row]) / std::max({std::abs(fd), std::abs(term[row]), 1e-3 * scale}));
  }
  return worst;
}

// Checks the solution against the contact laws and changes the modes that violate them
// worst, in the paper's order of priority: penetrations first, then negative normal forces,
// then sticks beyond their friction cone, then slips that reversed. Changing every
// violation at once makes neighbouring contacts cycle, so a pass goes through the
// violations in that order, worst first within a kind, and changes each one that is at
// least `apart` segments from those already changed (distant contacts barely interact;
// with one change per pass, the passes per step grew with the body's length). Returns true
// if nothing needed to change.
bool Stepper::update_modes(double dt) {
  constexpr int apart = 3;
  auto propose = [&](int k, int rank, double severity, ContactState next) {
    proposals_.push_back({k, rank, severity, next});
  };
  proposals_.clear();
  for (int k = 0; k < n_; ++k) {
    const double shift = 0.5 * (u_[k] + u_[k + 1]);
    if (!on_wall(mode_[k])) {
      const double g = free_gap1_[k] = gap1(k);
      if (g >= 0.0 || tries_[k] >= 3) continue;  // a contact that no mode could hold fails the step
      // A new contact: the paper's rule decides stick or slide by the contact point's
      // speed; the complementarity rule lets the solution decide (stick first, mu_k test).
      bool slides = model_.paper_new_contact_rule && std::abs(shift) > model_.new_contact_slide_speed * dt;
      propose(k, 0, -g,
              !slides ? ContactState::stick
                      : (shift > 0 ? ContactState::slide_forward : ContactState::slide_backward));
    } else if (N_[k] < 0.0) {
      // A new contact that pulls on the wall in one mode may push in another: a stick that
      // needs N < 0 tries sliding against its T, then the other way, before it lets go.
      ContactState next = ContactState::free;
      if (fresh_[k] && tries_[k] < 3) {
        if (sticking(mode_[k]))
          next = T_[k] > 0 ? ContactState::slide_backward : ContactState::slide_forward;
        else if (tries_[k] < 2)
          next = mode_[k] == ContactState::slide_forward ? ContactState::slide_backward : ContactState::slide_forward;
      }
      propose(k, 1, -N_[k], next);
    } else if (sticking(mode_[k])) {
      double mu = (fresh_[k] && !model_.paper_new_contact_rule)
                      ? (T_[k] > 0 ? model_.mu_k_backward : model_.mu_k_forward)
                      : model_.mu_s;
      double excess = std::abs(T_[k]) - mu * start_[k].cone * N_[k];
      if (excess > 0.0)
        propose(k, 2, excess, T_[k] > 0 ? ContactState::slide_backward : ContactState::slide_forward);
    } else {
      const double sigma = mode_[k] == ContactState::slide_forward ? 1.0 : -1.0;
      if (sigma * shift < 0.0) propose(k, 3, std::abs(shift), ContactState::stick);  // it stopped
    }
  }
  if (proposals_.empty()) return true;
  std::sort(proposals_.begin(), proposals_.end(), [](const Proposal& a, const Proposal& b) {
    if (a.rank != b.rank) return a.rank < b.rank;
    return a.severity != b.severity ? a.severity > b.severity : a.segment < b.segment;
  });
  int changed = 0;
  for (const Proposal& p : proposals_) {
    const bool near_a_change = std::any_of(proposals_.begin(), proposals_.begin() + changed, [&](const Proposal& q) {
      return std::abs(q.segment - p.segment) < apart;
    });
    if (near_a_change) continue;
    change_mode(p.segment, p.next);
    proposals_[changed++] = p;  // the changed ones collect at the front
  }
  return false;
}

void Stepper::change_mode(int k, ContactState next) {
  const bool was_free = !on_wall(mode_[k]);
  mode_[k] = next;
  if (was_free) fresh_[k] = 1;
  if (fresh_[k]) ++tries_[k];
  if (!on_wall(next)) {
    fresh_[k] = 0;
    N_[k] = T_[k] = 0.0;
  }
  if (sticking(next)) anchor_[k] = start_[k].xbar;
}

// A slip that moved forward over the step but whose end-of-step velocity (midpoint rule:
// 2 shift/dt - v0) points backward, and would not without its friction impulse 2 T dt
// on its two nodes, was stopped by friction within the step: it sticks from the end of the
// step on, where the velocity projection arrests it, instead of leaving the step sliding
// backward (Coulomb friction cannot reverse a slip).
void Stepper::arrest_stopped_slips(double dt) {
  for (int k = 0; k < n_; ++k) {
    if (!on_wall(mode_[k]) || sticking(mode_[k])) continue;
    const double sigma = mode_[k] == ContactState::slide_forward ? 1.0 : -1.0;
    const double v_end = 2.0 * 0.5 * (u_[k] + u_[k + 1]) / dt - vb0s_[k];
    const double v_unrubbed = v_end - T_[k] * dt / model_.m;
    if (sigma * v_end < 0.0 && sigma * v_unrubbed >= 0.0) {
      mode_[k] = ContactState::stick;
      anchor_[k] = xbar1(k);
    }
  }
}

// Projects v1_ onto {J v = 0} for the masked contacts (normal, and tangential where they
// stick) in the kinetic-energy metric. Returns the kinetic energy removed.
double Stepper::project_velocities(std::span<const char> constrained) {
  if (std::none_of(constrained.begin(), constrained.end(), [](char c) { return c; })) return 0.0;
  const double m = model_.m;
  for (int k = 0; k < n_; ++k) {
    active_[iN(k)] = constrained[k];
    active_[iT(k)] = constrained[k] && sticking(mode_[k]);
  }
  proj_.set_active(active_);
  proj_.clear();
  std::vector<double>& rhs = delta_;
  std::fill(rhs.begin(), rhs.end(), 0.0);
  double before = 0.0;
  for (int j = 0; j <= n_; ++j) {
    proj_.add(ix(j), ix(j), m);
    rhs[ix(j)] = m * v1_[j];
    before += 0.5 * m * v1_[j] * v1_[j];
  }
  for (int k = 0; k < n_; ++k) {
    if (!constrained[k]) continue;
    const double gs = end_[k].slope, gl = end_[k].l / end_[k].h;  // d(gap)/dx, -d(gap)/dl
    const double jn[2] = {gs - gl, gs + gl};
    for (int side = 0; side < 2; ++side) {
      proj_.add(ix(k + side), iN(k), jn[side]);
      proj_.add(iN(k), ix(k + side), jn[side]);
    }
    proj_.add(iN(k), iN(k), -projection_compliance);
    if (sticking(mode_[k])) {
      for (int side = 0; side < 2; ++side) {
        proj_.add(ix(k + side), iT(k), 0.5);
        proj_.add(iT(k), ix(k + side), 0.5);
      }
      proj_.add(iT(k), iT(k), -projection_compliance);
    }
  }
  if (!proj_.factor()) return 0.0;
  proj_.solve(rhs);
  double after = 0.0;
  for (int j = 0; j <= n_; ++j) {
    v1_[j] = rhs[ix(j)];
    after += 0.5 * m * v1_[j] * v1_[j];
  }
  return before - after;
}

// Worst violation of the contact laws at the end of the step (dimensionless: gaps in l0,
// forces in K). The free segments' gaps are those of update_modes' last pass, which saw
// the same iterate and modes.
double Stepper::complementarity() const {
  double worst = 0.0;
  for (int k = 0; k < n_; ++k) {
    const double g = (on_wall(mode_[k]) ? gap1(k) : free_gap1_[k]) / model_.l0;
    if (!on_wall(mode_[k])) {
      worst = std::max(worst, -g);
      continue;
    }
    worst = std::max({worst, std::abs(g), -N_[k] / model_.K});
    if (sticking(mode_[k]) && !fresh_[k])
      worst = std::max(worst, (std::abs(T_[k]) - model_.mu_s * start_[k].cone * N_[k]) / model_.K);
  }
  return worst;
}

}  // namespace wormtune
