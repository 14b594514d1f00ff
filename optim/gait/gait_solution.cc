#include "optim/gait/gait_solution.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "wormtune/playback_table.h"
#include "wormtune/simulate.h"

namespace wormtune {

namespace {

// A segment's forces at collocation point q as the knot interval it ends or begins sees
// them: in contact on it, the point's own; free on it, F + N (the force that holds the same
// generalised force free).
struct PointForces {
  double F, N, T;
};
PointForces point_forces(const GaitProblem& p, const std::vector<double>& z, int q, int i, bool contact) {
  const int P = p.points(), qq = ((q % P) + P) % P;
  const int c = p.normal_index(qq, i);
  const double F = z[p.force_index(qq, i)], N = c >= 0 ? z[c] : 0.0, T = c >= 0 ? z[c + 1] : 0.0;
  return contact ? PointForces{F, N, T} : PointForces{F + N, 0.0, 0.0};
}

}  // namespace

std::vector<GaitSample> sample_gait(const GaitProblem& p, const std::vector<double>& z, int samples) {
  const Model& model = p.model();
  const SegmentLaw law(model.l0, model.K);
  const int n = model.n, P = p.points();
  const double period = z[p.period_index()], dt = period / P;
  std::vector<GaitSample> out;
  out.reserve(samples);
  for (int r = 0; r < samples; ++r) {
    const double t = r * period / samples;
    const int q0 = std::min(P - 1, static_cast<int>(std::floor(t / dt))), k = p.point_knot(q0);
    const double u = t / dt - q0;
    const Kinematics q = p.kinematics(z, t);
    GaitSample s{t, q.x, q.v, std::vector<double>(n), std::vector<double>(n), std::vector<double>(n),
                 std::vector<double>(n), std::vector<char>(n)};
    std::vector<int> contacts;
    for (int i = 0; i < n; ++i) {
      s.length[i] = q.x[i + 1] - q.x[i];
      const bool contact = p.spec().schedule.contact_on_interval(i, k);
      s.contact[i] = contact;
      const PointForces a = point_forces(p, z, q0, i, contact), b = point_forces(p, z, q0 + 1, i, contact);
      s.F[i] = (1 - u) * a.F + u * b.F;
      s.N[i] = (1 - u) * a.N + u * b.N;
      s.T[i] = (1 - u) * a.T + u * b.T;
      if (contact) contacts.push_back(i);
    }
    // The least change of (F, T) that zeroes the node residuals: they are linear in both.
    std::vector<double> res(n + 1);
    node_residuals(model, law, q, s.F, s.N, s.T, res);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 1, n + static_cast<int>(contacts.size()));
    for (int i = 0; i < n; ++i) {
      const double dh = law.jets(s.length[i]).height.d1;  // R_i has +Q_i, R_{i+1} has -Q_i; dQ/dF = -h'
      A(i, i) = -dh;
      A(i + 1, i) = dh;
    }
    // A contact's change of T is weighted by its N (in units of 10 N): one landing or lifting
    // off, with N near zero, keeps the T it interpolates instead of an equal share.
    std::vector<double> weight(contacts.size());
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      weight[c] = std::max(s.N[contacts[c]], 0.0) / 10.0 + 1e-9;
      A(contacts[c], n + c) = -weight[c];
      A(contacts[c] + 1, n + c) = -weight[c];
    }
    const Eigen::VectorXd R = Eigen::Map<const Eigen::VectorXd>(res.data(), n + 1);
    const Eigen::VectorXd d = A.completeOrthogonalDecomposition().solve(-R);
    for (int i = 0; i < n; ++i) s.F[i] += d[i];
    for (std::size_t c = 0; c < contacts.size(); ++c) s.T[contacts[c]] += weight[c] * d[n + c];
    out.push_back(std::move(s));
  }
  return out;
}

GaitChecks check_gait(const GaitProblem& p, const std::vector<double>& z, const std::vector<GaitSample>& samples) {
  const Model& model = p.model();
  const SegmentLaw law(model.l0, model.K);
  const int n = model.n;
  GaitChecks c{};
  c.stride_m = z[p.stride_index()];
  c.period_s = z[p.period_index()];
  c.speed_mps = c.stride_m / c.period_s;
  c.min_force_N = 1e300;
  c.min_anchor_normal_N = 1e300;
  c.worst_friction_excess_N = -1e300;
  const double two_r = 2.0 * p.spec().radius_m;
  // Each contact's point where it began (a contact open at t = 0 is checked from there: the
  // wrap itself is exact, by the periodicity of the controls).
  std::vector<double> anchor(n, 0.0), res(n + 1);
  std::vector<char> was(n, 0);
  double work = 0, net_work = 0, force_sq = 0;
  const double dt = c.period_s / samples.size();
  for (const GaitSample& s : samples) {
    for (int i = 0; i < n; ++i) {
      const double xbar = 0.5 * (s.x[i] + s.x[i + 1]), gap = two_r - law.height(s.length[i]);
      if (s.contact[i] && !was[i]) anchor[i] = xbar;
      was[i] = s.contact[i];
      if (s.contact[i]) {
        c.worst_slip_m = std::max(c.worst_slip_m, std::abs(xbar - anchor[i]));
        c.worst_gap_m = std::max(c.worst_gap_m, std::abs(gap));
        c.worst_complementarity_Nm = std::max(c.worst_complementarity_Nm, std::abs(gap * s.N[i]));
        if (s.N[i] >= kFrictionUseMinNormal_N)
          c.worst_friction_use = std::max(c.worst_friction_use, std::abs(s.T[i]) / (model.mu_s * s.N[i]));
        c.worst_friction_excess_N = std::max(c.worst_friction_excess_N, std::abs(s.T[i]) - model.mu_s * s.N[i]);
        c.peak_normal_N = std::max(c.peak_normal_N, s.N[i]);
        c.min_anchor_normal_N = std::min(c.min_anchor_normal_N, s.N[i]);
      } else {
        c.worst_gap_m = std::max(c.worst_gap_m, std::max(0.0, -gap));
      }
      c.peak_force_N = std::max(c.peak_force_N, s.F[i]);
      c.min_force_N = std::min(c.min_force_N, s.F[i]);
      const double ldot = s.v[i + 1] - s.v[i];
      const double power = -s.F[i] * law.jets(s.length[i]).height.d1 * ldot;
      work += std::max(0.0, power) * dt;
      net_work += power * dt;
      force_sq += s.F[i] * s.F[i] * dt;
    }
    const Kinematics q{s.x, s.v, p.kinematics(z, s.t).a};
    node_residuals(model, law, q, s.F, s.N, s.T, res);
    for (double r : res) c.eom_residual_samples_N = std::max(c.eom_residual_samples_N, std::abs(r));
  }
  std::vector<double> g(p.constraints());
  p.constraint_values(z, g);
  for (int r = 0; r < p.eom_rows(); ++r) c.eom_residual_points_N = std::max(c.eom_residual_points_N, std::abs(g[r]));
  c.positive_work_per_m_J = work / c.stride_m;
  c.net_work_per_m_J = net_work / c.stride_m;
  c.force_squared_per_m = force_sq / c.stride_m;
  return c;
}

BodyState state_at(const GaitProblem& p, const GaitSample& s) {
  BodyState b = initial_state(p.model());
  b.x = s.x;
  b.v = s.v;
  for (int i = 0; i < p.model().n; ++i) {
    if (!s.contact[i]) continue;
    b.mode[i] = ContactState::stick;
    b.anchor[i] = 0.5 * (s.x[i] + s.x[i + 1]);
    b.N[i] = s.N[i];
    b.T[i] = s.T[i];
  }
  return b;
}

Config replay_config(const GaitProblem& p, const std::vector<GaitSample>& samples, Config config, int periods) {
  PlaybackConfig& playback = config.controller.playback;
  playback.forces.clear();
  for (const GaitSample& s : samples) playback.forces.push_back(s.F);
  playback.period_s = samples.size() * (samples.size() > 1 ? samples[1].t - samples[0].t : 0.0);
  playback.start = playback_start_values(state_at(p, samples.front()));
  config.controller.type = "playback";
  config.controller.sine.ramp_s = playback.period_s;  // the metrics' "post-ramp" ticks: after the first period
  config.sim.duration_s = periods * playback.period_s;
  config.sim.stop_at_pipe_end = false;
  return config;
}

Run replay_gait(const GaitProblem& p, const std::vector<GaitSample>& samples, Config config, int periods) {
  return simulate(replay_config(p, samples, std::move(config), periods));
}

double replay_deviation_m(const GaitProblem& p, const std::vector<double>& z, const Run& run) {
  const double period = z[p.period_index()];
  double worst = 0;
  for (const Sample& s : run.series) {
    if (s.t > period + 1e-12) break;
    const Kinematics q = p.kinematics(z, s.t);  // past T, the periodic controls add the stride
    for (std::size_t j = 0; j < s.x.size(); ++j) worst = std::max(worst, std::abs(s.x[j] - q.x[j]));
  }
  return worst;
}

std::vector<double> speed_per_period(const Run& run, double period_s) {
  std::vector<double> speeds;
  const std::vector<double>& t = run.ticks.t;
  std::size_t start = 0;
  for (int k = 1;; ++k) {
    const auto end = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), k * period_s - 1e-9) - t.begin());
    if (end >= t.size()) break;
    speeds.push_back((run.ticks.com[end] - run.ticks.com[start]) / (t[end] - t[start]));
    start = end;
  }
  return speeds;
}

}  // namespace wormtune
