#include "optim/gait/gait_hessian.h"

#include <algorithm>
#include <map>
#include <utility>

namespace wormtune {

namespace {

// An affine form of z: sum of coefficient x z[variable] (plus a constant that no second
// derivative sees).
using Form = std::vector<std::pair<int, double>>;

// v d2/du2 of a term in one form u: v J_u^T J_u, lower triangle. Positions, not variables,
// are paired, so a variable that appears twice (a control and a wrap's stride) is summed.
template <class Sink>
void square(Sink& add, const Form& u, double v) {
  for (const auto& [i, ci] : u)
    for (const auto& [j, cj] : u)
      if (i >= j) add(i, j, v * ci * cj);
}

// v d2/du dw for two different forms: v (J_u^T J_w + J_w^T J_u), lower triangle.
template <class Sink>
void cross(Sink& add, const Form& u, const Form& w, double v) {
  for (const auto& [i, ci] : u)
    for (const auto& [j, cj] : w) add(std::max(i, j), std::min(i, j), (i == j ? 2.0 : 1.0) * v * ci * cj);
}

}  // namespace

GaitHessian::GaitHessian(const GaitProblem& problem) : p_(problem) {
  // The pattern: one pass records every (row, column) in call order, as the Jacobian's.
  std::map<std::pair<int, int>, int> slot;
  const std::vector<double> z = p_.initial_guess(), lambda(p_.constraints(), 1.0);
  terms(z, 1.0, lambda, [&](int row, int col, double) {
    auto [it, fresh] = slot.try_emplace({row, col}, static_cast<int>(rows_.size()));
    if (fresh) {
      rows_.push_back(row);
      cols_.push_back(col);
    }
    call_slot_.push_back(it->second);
  });
}

void GaitHessian::values(std::span<const double> z, double sigma, std::span<const double> lambda,
                         std::span<double> out) const {
  std::fill(out.begin(), out.end(), 0.0);
  std::size_t call = 0;
  terms(z, sigma, lambda, [&](int, int, double v) { out[call_slot_[call++]] += v; });
}

template <class Sink>
void GaitHessian::terms(std::span<const double> z, double sigma, std::span<const double> lambda, Sink&& add) const {
  const Model& model = p_.model_;
  const SegmentLaw& law = p_.law_;
  const int n = model.n, K = p_.spec_.schedule.knots, P = p_.points();
  const double T = z[p_.period_index()], S = z[p_.stride_index()];
  const double kt = model.k_torsion;
  const Form period{{p_.period_index(), 1.0}}, stride{{p_.stride_index(), 1.0}};
  // A segment's length (or its rate, or a node's acceleration) at knot interval k through
  // basis weights w of controls k-1..k+2; zero weights left out (the pattern of each u).
  const auto segment_form = [&](int s, int k, const double* w) {
    Form f;
    for (int m = 0; m < 4; ++m) {
      if (w[m] == 0.0) continue;
      p_.control_terms(s + 1, k - 1 + m, w[m], f);
      p_.control_terms(s, k - 1 + m, -w[m], f);
    }
    return f;
  };
  std::vector<double> N(n), Tt(n);
  std::vector<Form> l(n), v(n), g(n);
  std::vector<SegmentLaw::Jets> jet(n);
  std::vector<SegmentLaw::Thirds> third(n);
  double tt = 0.0;  // d2/dT2, summed over every term
  for (int pt = 0; pt < P; ++pt) {
    const int k = p_.point_knot(pt), row0 = pt * (n + 1);
    const SplineBasis b = spline_basis(p_.point_u(pt));
    const Kinematics q = p_.point_kinematics(z, pt);
    p_.point_contact_forces(z, pt, N, Tt);
    for (int s = 0; s < n; ++s) {
      const double len = q.x[s + 1] - q.x[s];
      jet[s] = law.jets(len);
      third[s] = law.thirds(len, jet[s]);
      l[s] = segment_form(s, k, b.w);
      v[s] = segment_form(s, k, b.d1);
      g[s] = {{p_.force_index(pt, s), 1.0}};
      if (p_.normal_index(pt, s) >= 0) g[s].push_back({p_.normal_index(pt, s), 1.0});
    }
    std::vector<double> theta(n + 1, 0.0);
    for (int s = 1; s < n; ++s) theta[s] = jet[s].angle.value - jet[s - 1].angle.value;
    // Q_s enters R_s with + and R_{s+1} with -: its multiplier.
    for (int s = 0; s < n; ++s) {
      const double mu = lambda[row0 + s] - lambda[row0 + s + 1];
      const SegmentLaw::Jets& j = jet[s];
      const double G = z[p_.force_index(pt, s)] + N[s], D = theta[s] - theta[s + 1];
      const double joints = (s >= 1 ? 1.0 : 0.0) + (s + 1 < n ? 1.0 : 0.0);
      const double p1 = j.angle.d1, p2 = j.angle.d2;
      square(add, l[s], mu * (-third[s].spring - G * third[s].height - kt * (D * third[s].angle + 3.0 * joints * p1 * p2)));
      cross(add, l[s], g[s], mu * -j.height.d2);
      if (s >= 1) {
        cross(add, l[s - 1], l[s], mu * kt * jet[s - 1].angle.d1 * p2);
        square(add, l[s - 1], mu * kt * jet[s - 1].angle.d2 * p1);
      }
      if (s + 1 < n) {
        cross(add, l[s + 1], l[s], mu * kt * jet[s + 1].angle.d1 * p2);
        square(add, l[s + 1], mu * kt * jet[s + 1].angle.d2 * p1);
      }
      // The damper, -c ldot_s = -c V K / T with V the rate's form: in V and T.
      const double alpha = -model.c_damper * mu * K;
      cross(add, v[s], period, -alpha / (T * T));
      tt += 2.0 * (-model.c_damper * mu) * (q.v[s + 1] - q.v[s]) / (T * T);
    }
    // Inertia, m a_j = m A K^2 / T^2 with A the acceleration's form: in A and T.
    for (int j = 0; j <= n; ++j) {
      const double beta = lambda[row0 + j] * model.m * K * K;
      Form a;
      for (int m = 0; m < 4; ++m)
        if (b.d2[m] != 0.0) p_.control_terms(j, k - 1 + m, b.d2[m], a);
      cross(add, a, period, -2.0 * beta / (T * T * T));
      tt += 6.0 * lambda[row0 + j] * model.m * q.a[j] / (T * T);
    }
  }
  if (p_.positive_work()) {
    // -lambda p with p = -F h'(l) ldot = -F h'(l) L K / T: in F, l, L and T.
    for (int qp = 0; qp < 2 * P; ++qp) {
      const GaitProblem::PowerPoint pt = p_.power_point(qp);
      for (int i = 0; i < n; ++i) {
        const double gam = lambda[p_.power_row_ + qp * n + i] * K;
        Form F{{p_.force_index(pt.p0, i), pt.f0}};
        if (pt.f1 != 0.0) F.push_back({p_.force_index(pt.p1, i), pt.f1});
        Form lf, L;
        for (int m = 0; m < 4; ++m) {
          if (pt.wx[m] == 0.0 && pt.wv[m] == 0.0) continue;
          p_.control_terms(i + 1, pt.k - 1 + m, pt.wx[m], lf);
          p_.control_terms(i, pt.k - 1 + m, -pt.wx[m], lf);
          p_.control_terms(i + 1, pt.k - 1 + m, pt.wv[m], L);
          p_.control_terms(i, pt.k - 1 + m, -pt.wv[m], L);
        }
        const GaitProblem::Power pw = p_.power_at(z, qp, i);
        double len = 0;
        for (int m = 0; m < 4; ++m)
          len += pt.wx[m] * (p_.control_value(z, i + 1, pt.k - 1 + m) - p_.control_value(z, i, pt.k - 1 + m));
        const SegmentLaw::Jets j = law.jets(len);
        const SegmentLaw::Thirds th = law.thirds(len, j);
        const double Fv = pt.f0 * z[p_.force_index(pt.p0, i)] + pt.f1 * z[p_.force_index(pt.p1, i)];
        const double Lv = pw.ldot * T / K, h1 = j.height.d1, h2 = j.height.d2;
        cross(add, F, lf, gam * h2 * Lv / T);
        cross(add, F, L, gam * h1 / T);
        cross(add, F, period, -gam * h1 * Lv / (T * T));
        square(add, lf, gam * Fv * th.height * Lv / T);
        cross(add, lf, L, gam * Fv * h2 / T);
        cross(add, lf, period, -gam * Fv * h2 * Lv / (T * T));
        cross(add, L, period, -gam * Fv * h1 / (T * T));
        tt += 2.0 * gam * Fv * h1 * Lv / (T * T * T);
      }
    }
  }
  // The objective.
  switch (p_.spec_.objective) {
    case GaitObjective::max_speed:  // -S / (T kSpeedScale)
      cross(add, stride, period, sigma / (T * T * kSpeedScale));
      tt += -2.0 * sigma * S / (T * T * T * kSpeedScale);
      break;
    case GaitObjective::min_force_squared: {  // alpha T sum F^2 / S
      const double alpha = sigma / (P * kForceSqScale);
      double sum = 0;
      for (int pt = 0; pt < P; ++pt)
        for (int i = 0; i < n; ++i) {
          const double F = z[p_.force_index(pt, i)];
          const Form f{{p_.force_index(pt, i), 1.0}};
          sum += F * F;
          square(add, f, 2.0 * alpha * T / S);
          cross(add, f, period, 2.0 * alpha * F / S);
          cross(add, f, stride, -2.0 * alpha * T * F / (S * S));
        }
      cross(add, period, stride, -alpha * sum / (S * S));
      square(add, stride, 2.0 * alpha * T * sum / (S * S * S));
      break;
    }
    case GaitObjective::min_positive_work: {  // alpha T sum w / (2 S)
      const double alpha = sigma / P;
      double sum = 0;
      for (int qp = 0; qp < 2 * P; ++qp)
        for (int i = 0; i < n; ++i) {
          const Form w{{p_.power_index(qp, i), 1.0}};
          sum += 0.5 * z[p_.power_index(qp, i)];
          cross(add, w, period, 0.5 * alpha / S);
          cross(add, w, stride, -0.5 * alpha * T / (S * S));
        }
      cross(add, period, stride, -alpha * sum / (S * S));
      square(add, stride, 2.0 * alpha * T * sum / (S * S * S));
      break;
    }
  }
  square(add, period, tt);
}

}  // namespace wormtune
