#include "optim/gait/gait_problem.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace wormtune {

namespace {

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
int mod(int a, int b) { return a - b * floor_div(a, b); }

constexpr double kForceScale = 10.0;    // N
constexpr double kPowerScale = 1.0;     // W

// A segment's generalised force Q (lengthening it; stepper.cc's Q in continuous time) and
// its partial derivatives with respect to the lengths of segments s-1, s, s+1.
struct SegmentForce {
  double Q, dQ[3], dh;  // dh = h'(l): dQ/dF = dQ/dN = -dh
};

std::vector<SegmentForce> segment_forces(const Model& model, const SegmentLaw& law, const Kinematics& q,
                                         std::span<const double> F, std::span<const double> N) {
  const int n = model.n;
  std::vector<SegmentLaw::Jets> jet(n);
  std::vector<double> theta(n + 1, 0.0);  // theta[s]: joint between s-1 and s; 0 at the ends
  for (int s = 0; s < n; ++s) jet[s] = law.jets(q.x[s + 1] - q.x[s]);
  for (int s = 1; s < n; ++s) theta[s] = jet[s].angle.value - jet[s - 1].angle.value;
  std::vector<SegmentForce> out(n);
  const double kt = model.k_torsion;
  for (int s = 0; s < n; ++s) {
    const SegmentLaw::Jets& j = jet[s];
    const double ldot = q.v[s + 1] - q.v[s], dtheta = theta[s] - theta[s + 1], p1 = j.angle.d1;
    const double joints = (s >= 1 ? 1.0 : 0.0) + (s + 1 < n ? 1.0 : 0.0);
    SegmentForce& f = out[s];
    f.dh = j.height.d1;
    f.Q = -j.spring.d1 - (F[s] + N[s]) * j.height.d1 - model.c_damper * ldot - kt * dtheta * p1;
    f.dQ[1] = -j.spring.d2 - (F[s] + N[s]) * j.height.d2 - kt * (joints * p1 * p1 + dtheta * j.angle.d2);
    f.dQ[0] = s >= 1 ? kt * jet[s - 1].angle.d1 * p1 : 0.0;
    f.dQ[2] = s + 1 < n ? kt * jet[s + 1].angle.d1 * p1 : 0.0;
  }
  return out;
}

}  // namespace

SplineBasis spline_basis(double u) {
  const double u2 = u * u, u3 = u2 * u, r = 1.0 - u;
  return {{r * r * r / 6.0, (3 * u3 - 6 * u2 + 4) / 6.0, (-3 * u3 + 3 * u2 + 3 * u + 1) / 6.0, u3 / 6.0},
          {-0.5 * r * r, 1.5 * u2 - 2 * u, -1.5 * u2 + u + 0.5, 0.5 * u2},
          {r, 3 * u - 2, -3 * u + 1, u}};
}

bool ContactSchedule::phase_contact(int i, int k) const {
  const int kk = mod(k, knots);
  const int phase = static_cast<int>(std::floor((kk + 0.5) * per_wave / knots));
  return (i + phase) % per_wave < anchors;
}

bool ContactSchedule::contact_on_interval(int i, int k) const {
  for (int j = k; j <= k + overlap; ++j)
    if (phase_contact(i, j)) return true;
  return false;
}

bool ContactSchedule::anchored_control(int i, int k) const {
  for (int j = k - 2; j <= k + 1; ++j)
    if (contact_on_interval(i, j)) return true;
  return false;
}

double contact_length(double l0, double radius_m) { return 2.0 * std::sqrt(l0 * l0 - radius_m * radius_m); }

void node_residuals(const Model& model, const SegmentLaw& law, const Kinematics& q, std::span<const double> F,
                    std::span<const double> N, std::span<const double> T, std::span<double> out) {
  const int n = model.n;
  const std::vector<SegmentForce> f = segment_forces(model, law, q, F, N);
  for (int j = 0; j <= n; ++j) {
    double r = model.m * q.a[j];
    if (j < n) r += f[j].Q - T[j];
    if (j >= 1) r += -f[j - 1].Q - T[j - 1];
    out[j] = r;
  }
}

GaitProblem::GaitProblem(const Model& model, const GaitSpec& spec)
    : model_(model), spec_(spec), law_(model.l0, model.K), lc_(contact_length(model.l0, spec.radius_m)) {
  const ContactSchedule& cs = spec_.schedule;
  const int n = model.n, K = cs.knots, P = points();
  if (cs.n != n) throw std::invalid_argument("the schedule's segment count differs from the body's");
  if (spec_.points_per_interval < 1) throw std::invalid_argument("points_per_interval must be at least 1");
  n_vars_ = period_index() + 1;
  force_start_.resize(P);
  contact_slot_.assign(P * n, -1);
  for (int p = 0; p < P; ++p) {
    force_start_[p] = n_vars_;
    n_vars_ += n;
    for (int i = 0; i < n; ++i) {
      if (!contact_at_point(i, p)) continue;
      contact_slot_[p * n + i] = n_vars_;
      n_vars_ += 2;
      friction_.push_back({p, i});
    }
  }
  if (positive_work()) {
    power_start_ = n_vars_;
    n_vars_ += 2 * P * n;
  }
  eom_rows_ = P * (n + 1);
  // Linear rows on the controls.
  const double lfree_lo = std::max(spec_.length_min_m, lc_);
  for (int k = 0; k < K; ++k) {
    for (int i = 0; i < n; ++i) {
      const bool anchored = cs.anchored_control(i, k);
      const double lo = anchored ? lc_ : lfree_lo, hi = anchored ? lc_ : spec_.length_max_m;
      linear_.push_back({{{i + 1, k}, {i, k}}, {1.0, -1.0}, lo, hi});
    }
    // One midpoint continuity per block of segments anchored at controls k-1 and k.
    for (int i = 0; i < n; ++i) {
      const bool held = cs.anchored_control(i, k) && cs.anchored_control(i, k - 1);
      const bool held_before = i > 0 && cs.anchored_control(i - 1, k) && cs.anchored_control(i - 1, k - 1);
      if (held && !held_before)
        linear_.push_back({{{i, k}, {i + 1, k}, {i, k - 1}, {i + 1, k - 1}}, {0.5, 0.5, -0.5, -0.5}, 0.0, 0.0});
    }
  }
  friction_start_ = eom_rows_ + static_cast<int>(linear_.size());
  n_cons_ = friction_start_ + 2 * static_cast<int>(friction_.size());
  if (spec_.speed_required_mps > 0) speed_row_ = n_cons_++;
  if (positive_work()) {
    power_row_ = n_cons_;
    n_cons_ += 2 * P * n;
  }

  // The Jacobian's pattern: one pass at the initial guess records every (row, column) in
  // call order; jacobian_values makes the same calls.
  std::map<std::pair<int, int>, int> slot;
  const std::vector<double> z0 = initial_guess();
  jacobian(z0, [&](int row, int col, double) {
    auto [it, fresh] = slot.try_emplace({row, col}, static_cast<int>(rows_.size()));
    if (fresh) {
      rows_.push_back(row);
      cols_.push_back(col);
    }
    call_slot_.push_back(it->second);
  });
}

void GaitProblem::bounds(std::span<double> x_lo, std::span<double> x_hi, std::span<double> g_lo,
                         std::span<double> g_hi) const {
  const double inf = 1e20;
  const int n = model_.n, P = points();
  std::fill(x_lo.begin(), x_lo.end(), -inf);
  std::fill(x_hi.begin(), x_hi.end(), inf);
  x_lo[control(0, 0)] = x_hi[control(0, 0)] = 0.0;  // translation
  x_lo[stride_index()] = -1.0;
  x_hi[stride_index()] = 1.0;
  if (spec_.period_free) {
    x_lo[period_index()] = spec_.period_min_s;
    x_hi[period_index()] = spec_.period_max_s;
  } else {
    x_lo[period_index()] = x_hi[period_index()] = spec_.period_s;
  }
  for (int p = 0; p < P; ++p) {
    for (int i = 0; i < n; ++i) {
      x_lo[force_index(p, i)] = spec_.force_min_N;
      x_hi[force_index(p, i)] = spec_.force_max_N;
      if (normal_index(p, i) >= 0) x_lo[normal_index(p, i)] = spec_.normal_min_N;
    }
  }
  std::fill(g_lo.begin(), g_lo.begin() + eom_rows_, 0.0);
  std::fill(g_hi.begin(), g_hi.begin() + eom_rows_, 0.0);
  for (std::size_t r = 0; r < linear_.size(); ++r) {
    g_lo[eom_rows_ + r] = linear_[r].lo;
    g_hi[eom_rows_ + r] = linear_[r].hi;
  }
  for (std::size_t f = 0; f < friction_.size(); ++f) {
    const int r = friction_start_ + 2 * static_cast<int>(f);
    g_lo[r] = -inf;  // T - frac mu N <= 0
    g_hi[r] = 0.0;
    g_lo[r + 1] = 0.0;  // T + frac mu N >= 0
    g_hi[r + 1] = inf;
  }
  if (speed_row_ >= 0) g_lo[speed_row_] = g_hi[speed_row_] = 0.0;
  if (positive_work()) {
    std::fill(x_lo.begin() + power_start_, x_lo.begin() + power_start_ + 2 * P * n, 0.0);
    std::fill(g_lo.begin() + power_row_, g_lo.end(), 0.0);  // w - p >= 0
    std::fill(g_hi.begin() + power_row_, g_hi.end(), inf);
  }
}

// A kinematic start: anchored segments at lc, free ones at the middle of their range
// (raised-cosine in between, as the schedule's controls switch), nodes stacked from the tail
// with the tail moving at the stride this profile would give; forces zero, N at 10 N.
std::vector<double> GaitProblem::initial_guess() const {
  const ContactSchedule& cs = spec_.schedule;
  const int n = model_.n, K = cs.knots;
  std::vector<double> z(n_vars_, 0.0);
  const double lfree = 0.5 * (std::max(spec_.length_min_m, lc_) + spec_.length_max_m);
  const double stride = std::max(0.0, (cs.per_wave - cs.anchors - 1) * (lfree - lc_));
  const double period = spec_.speed_required_mps > 0 ? std::max(spec_.period_min_s, std::min(spec_.period_max_s, stride / spec_.speed_required_mps))
                                                     : spec_.period_s;
  for (int k = 0; k < K; ++k) {
    double x = stride * k / K;
    z[control(0, k)] = k == 0 ? 0.0 : x;
    for (int i = 0; i < n; ++i) {
      x += cs.anchored_control(i, k) ? lc_ : lfree;
      z[control(i + 1, k)] = x;
    }
  }
  for (int p = 0; p < points(); ++p)
    for (int i = 0; i < n; ++i)
      if (normal_index(p, i) >= 0) z[normal_index(p, i)] = std::max(10.0, spec_.normal_min_N);
  z[stride_index()] = spec_.speed_required_mps > 0 ? spec_.speed_required_mps * period : stride;
  z[period_index()] = period;
  fill_slacks(z);
  return z;
}

void GaitProblem::fill_slacks(std::vector<double>& z) const {
  if (!positive_work()) return;
  for (int q = 0; q < 2 * points(); ++q)
    for (int i = 0; i < model_.n; ++i) z[power_index(q, i)] = std::max(0.0, power_at(z, q, i).p);
}

std::vector<double> GaitProblem::variable_scales() const {
  std::vector<double> s(n_vars_, 1.0 / kForceScale);
  std::fill(s.begin(), s.begin() + stride_index() + 1, 1.0 / model_.l0);
  s[period_index()] = 1.0;
  if (positive_work()) std::fill(s.begin() + power_start_, s.end(), 1.0 / kPowerScale);
  return s;
}

std::vector<double> GaitProblem::constraint_scales() const {
  std::vector<double> s(n_cons_, 1.0 / kForceScale);
  std::fill(s.begin() + eom_rows_, s.begin() + friction_start_, 1.0 / model_.l0);
  if (speed_row_ >= 0) s[speed_row_] = 1.0 / model_.l0;
  if (positive_work()) std::fill(s.begin() + power_row_, s.end(), 1.0 / kPowerScale);
  return s;
}

double GaitProblem::control_value(std::span<const double> z, int j, int k) const {
  const int K = spec_.schedule.knots;
  return z[control(j, mod(k, K))] + floor_div(k, K) * z[stride_index()];
}

template <class Sink>
void GaitProblem::add_control(Sink& add, int row, int j, int k, double d) const {
  const int K = spec_.schedule.knots, wraps = floor_div(k, K);
  add(row, control(j, mod(k, K)), d);
  if (wraps != 0) add(row, stride_index(), wraps * d);
}

bool GaitProblem::contact_at_point(int i, int p) const {
  const int k = point_knot(p);
  return p % spec_.points_per_interval == 0 ? spec_.schedule.contact_at_knot(i, k)
                                            : spec_.schedule.contact_on_interval(i, k);
}

void GaitProblem::control_terms(int j, int k, double d, std::vector<std::pair<int, double>>& out) const {
  auto append = [&](int, int col, double v) { out.push_back({col, v}); };
  add_control(append, 0, j, k, d);
}

Kinematics GaitProblem::point_kinematics(std::span<const double> z, int p) const {
  return spline_kinematics(z, point_knot(p), point_u(p));
}

Kinematics GaitProblem::kinematics(std::span<const double> z, double t) const {
  const double s = t / (z[period_index()] / spec_.schedule.knots);
  const int k = static_cast<int>(std::floor(s));
  return spline_kinematics(z, k, s - k);
}

Kinematics GaitProblem::spline_kinematics(std::span<const double> z, int k, double u) const {
  const int n = model_.n;
  const double h = z[period_index()] / spec_.schedule.knots;
  const SplineBasis b = spline_basis(u);
  Kinematics q{std::vector<double>(n + 1, 0.0), std::vector<double>(n + 1, 0.0), std::vector<double>(n + 1, 0.0)};
  for (int j = 0; j <= n; ++j) {
    for (int m = 0; m < 4; ++m) {
      const double c = control_value(z, j, k - 1 + m);
      q.x[j] += b.w[m] * c;
      q.v[j] += b.d1[m] * c / h;
      q.a[j] += b.d2[m] * c / (h * h);
    }
  }
  return q;
}

double GaitProblem::objective(std::span<const double> z) const {
  std::vector<double> grad(n_vars_);
  // The gradient pass computes the value too; one code path for both.
  return objective_value_and_gradient(z, grad);
}

void GaitProblem::objective_gradient(std::span<const double> z, std::span<double> grad) const {
  objective_value_and_gradient(z, grad);
}

double GaitProblem::objective_value_and_gradient(std::span<const double> z, std::span<double> grad) const {
  std::fill(grad.begin(), grad.end(), 0.0);
  const int n = model_.n, P = points();
  const double stride = z[stride_index()], T = z[period_index()], dt = T / P;
  const int is = stride_index(), it = period_index();
  if (spec_.objective == GaitObjective::max_speed) {
    grad[is] = -1.0 / (T * kSpeedScale);
    grad[it] = stride / (T * T * kSpeedScale);
    return -stride / (T * kSpeedScale);
  }
  // dt sum / stride (per metre) of F^2, or of the power's positive parts w; dt is the
  // spacing of the collocation points.
  const bool work = positive_work();
  const double scale = work ? 1.0 : kForceSqScale, factor = dt / (stride * scale);
  double sum = 0.0;
  for (int p = 0; p < P; ++p) {
    for (int i = 0; i < n; ++i) {
      if (work) {  // the points and the midpoints between them, dt/2 each
        for (int q : {2 * p, 2 * p + 1}) {
          sum += 0.5 * z[power_index(q, i)];
          grad[power_index(q, i)] = 0.5 * factor;
        }
      } else {
        const double F = z[force_index(p, i)];
        sum += F * F;
        grad[force_index(p, i)] = 2.0 * F * factor;
      }
    }
  }
  const double value = sum * factor;
  grad[it] = value / T;
  grad[is] = -value / stride;
  return value;
}

GaitProblem::PowerPoint GaitProblem::power_point(int q) const {
  const int p = q / 2, C = spec_.points_per_interval;
  const bool between = q % 2 == 1;  // F linear between the collocation points
  PowerPoint pt{point_knot(p), {}, {}, p, (p + 1) % points(), between ? 0.5 : 1.0, between ? 0.5 : 0.0};
  const SplineBasis b = spline_basis(point_u(p) + (between ? 0.5 / C : 0.0));
  for (int m = 0; m < 4; ++m) {
    pt.wx[m] = b.w[m];
    pt.wv[m] = b.d1[m];
  }
  return pt;
}

GaitProblem::Power GaitProblem::power_at(std::span<const double> z, int q, int i) const {
  const PowerPoint pt = power_point(q);
  const double h = z[period_index()] / spec_.schedule.knots;
  double l = 0, ldot = 0;
  for (int m = 0; m < 4; ++m) {
    const double dl = control_value(z, i + 1, pt.k - 1 + m) - control_value(z, i, pt.k - 1 + m);
    l += pt.wx[m] * dl;
    ldot += pt.wv[m] * dl / h;
  }
  const double F = pt.f0 * z[force_index(pt.p0, i)] + pt.f1 * z[force_index(pt.p1, i)];
  const SegmentLaw::Jets j = law_.jets(l);
  return {-F * j.height.d1 * ldot, -j.height.d1 * ldot, -F * j.height.d2 * ldot, -F * j.height.d1, ldot};
}

void GaitProblem::point_contact_forces(std::span<const double> z, int p, std::vector<double>& N,
                                       std::vector<double>& T) const {
  for (int i = 0; i < model_.n; ++i) {
    const int c = normal_index(p, i);
    N[i] = c >= 0 ? z[c] : 0.0;
    T[i] = c >= 0 ? z[c + 1] : 0.0;
  }
}

void GaitProblem::constraint_values(std::span<const double> z, std::span<double> g) const {
  const int n = model_.n, P = points();
  std::vector<double> N(n), T(n), r(n + 1);
  for (int p = 0; p < P; ++p) {
    const Kinematics q = point_kinematics(z, p);
    point_contact_forces(z, p, N, T);
    node_residuals(model_, law_, q, z.subspan(force_index(p, 0), n), N, T, r);
    std::copy(r.begin(), r.end(), g.begin() + p * (n + 1));
  }
  for (std::size_t row = 0; row < linear_.size(); ++row) {
    double v = 0.0;
    for (std::size_t t = 0; t < linear_[row].terms.size(); ++t)
      v += linear_[row].coef[t] * control_value(z, linear_[row].terms[t].first, linear_[row].terms[t].second);
    g[eom_rows_ + row] = v;
  }
  const double bound = spec_.friction_fraction * model_.mu_s;
  for (std::size_t f = 0; f < friction_.size(); ++f) {
    const int c = normal_index(friction_[f].first, friction_[f].second);
    g[friction_start_ + 2 * f] = z[c + 1] - bound * z[c];
    g[friction_start_ + 2 * f + 1] = z[c + 1] + bound * z[c];
  }
  if (speed_row_ >= 0) g[speed_row_] = z[stride_index()] - spec_.speed_required_mps * z[period_index()];
  if (positive_work())
    for (int q = 0; q < 2 * P; ++q)
      for (int i = 0; i < n; ++i) g[power_row_ + q * n + i] = z[power_index(q, i)] - power_at(z, q, i).p;
}

void GaitProblem::jacobian_values(std::span<const double> z, std::span<double> values) const {
  std::fill(values.begin(), values.end(), 0.0);
  std::size_t call = 0;
  jacobian(z, [&](int, int, double v) { values[call_slot_[call++]] += v; });
}

template <class Sink>
void GaitProblem::jacobian(std::span<const double> z, Sink&& add) const {
  const int n = model_.n, K = spec_.schedule.knots, P = points();
  const double T = z[period_index()], h = T / K;
  const double m = model_.m, c = model_.c_damper;
  std::vector<double> N(n), Tt(n);
  for (int pt = 0; pt < P; ++pt) {
    const int k = point_knot(pt);
    const SplineBasis b = spline_basis(point_u(pt));
    // At a knot (u = 0) control k+2 has no weight: it is left out of the pattern.
    const int controls = pt % spec_.points_per_interval == 0 ? 3 : 4;
    const Kinematics q = point_kinematics(z, pt);
    point_contact_forces(z, pt, N, Tt);
    const std::vector<SegmentForce> f = segment_forces(model_, law_, q, z.subspan(force_index(pt, 0), n), N);
    // d(Q_s)/d(l_t) for |s - t| <= 1.
    auto dQ = [&](int s, int t) { return (s < 0 || s >= n || t < s - 1 || t > s + 1) ? 0.0 : f[s].dQ[t - s + 1]; };
    for (int j = 0; j <= n; ++j) {
      const int row = pt * (n + 1) + j;
      // R_j = m a_j + Q_j - Q_{j-1} - T_j - T_{j-1}.
      auto dR_dl = [&](int t) { return (j < n ? dQ(j, t) : 0.0) - (j >= 1 ? dQ(j - 1, t) : 0.0); };
      double dR_dT = 0.0;
      for (int p = std::max(0, j - 2); p <= std::min(n, j + 2); ++p) {
        const double dx = (p >= 1 ? dR_dl(p - 1) : 0.0) - (p < n ? dR_dl(p) : 0.0);
        // Damper: Q_s has -c (v_{s+1} - v_s).
        double dv = 0.0;
        if (j < n) dv += p == j + 1 ? -c : (p == j ? c : 0.0);
        if (j >= 1) dv -= p == j ? -c : (p == j - 1 ? c : 0.0);
        const double da = p == j ? m : 0.0;
        for (int w = 0; w < controls; ++w)
          add_control(add, row, p, k - 1 + w, dx * b.w[w] + dv * b.d1[w] / h + da * b.d2[w] / (h * h));
        dR_dT += dv * q.v[p] * (-1.0 / T) + da * q.a[p] * (-2.0 / T);
      }
      add(row, period_index(), dR_dT);
      for (int s : {j - 1, j}) {
        if (s < 0 || s >= n) continue;
        const double side = s == j ? 1.0 : -1.0;  // +Q_j, -Q_{j-1}
        add(row, force_index(pt, s), -side * f[s].dh);
        if (normal_index(pt, s) >= 0) {
          add(row, normal_index(pt, s), -side * f[s].dh);
          add(row, tangential_index(pt, s), -1.0);
        }
      }
    }
  }
  for (std::size_t r = 0; r < linear_.size(); ++r)
    for (std::size_t t = 0; t < linear_[r].terms.size(); ++t)
      add_control(add, eom_rows_ + static_cast<int>(r), linear_[r].terms[t].first, linear_[r].terms[t].second,
                  linear_[r].coef[t]);
  const double bound = spec_.friction_fraction * model_.mu_s;
  for (std::size_t fr = 0; fr < friction_.size(); ++fr) {
    const int s = normal_index(friction_[fr].first, friction_[fr].second), row = friction_start_ + 2 * static_cast<int>(fr);
    add(row, s, -bound);
    add(row, s + 1, 1.0);
    add(row + 1, s, bound);
    add(row + 1, s + 1, 1.0);
  }
  if (speed_row_ >= 0) {
    add(speed_row_, stride_index(), 1.0);
    add(speed_row_, period_index(), -spec_.speed_required_mps);
  }
  if (!positive_work()) return;
  for (int qp = 0; qp < 2 * P; ++qp) {
    const PowerPoint pt = power_point(qp);
    for (int i = 0; i < n; ++i) {
      const int row = power_row_ + qp * n + i;
      const Power pw = power_at(z, qp, i);
      add(row, power_index(qp, i), 1.0);
      add(row, force_index(pt.p0, i), -pw.dF * pt.f0);
      if (pt.f1 != 0.0) add(row, force_index(pt.p1, i), -pw.dF * pt.f1);
      // l and ldot through the controls k-1..k+2 of nodes i+1 (+) and i (-); ldot through T.
      for (int m = 0; m < 4; ++m) {
        if (pt.wx[m] == 0.0 && pt.wv[m] == 0.0) continue;
        const double d = -(pw.dl * pt.wx[m] + pw.dldot * pt.wv[m] / h);
        add_control(add, row, i + 1, pt.k - 1 + m, d);
        add_control(add, row, i, pt.k - 1 + m, -d);
      }
      add(row, period_index(), pw.dldot * pw.ldot / T);
    }
  }
}

}  // namespace wormtune
