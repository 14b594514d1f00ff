// The no-slip gait problem (optim/gait/gait_problem.h) and its Ipopt solve.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "optim/gait/gait_hessian.h"
#include "optim/gait/gait_problem.h"
#include "optim/gait/ipopt_adapter.h"
#include "optim/gait/gait_solution.h"
#include "optim/gait/gait_starts.h"
#include "wormtune/config.h"
#include "wormtune/simulate.h"

namespace wormtune {
namespace {
using ::testing::HasSubstr;

Config small_body() {
  Config c;
  c.body.segments = 6;
  return c;
}

GaitSpec small_spec() {
  GaitSpec s;
  s.schedule = {6, 20, 3, 1};
  s.period_s = 1.0;
  return s;
}

// A point off the initial guess, so that every term of the Jacobian is exercised.
std::vector<double> perturbed(const GaitProblem& p) {
  std::vector<double> z = p.initial_guess();
  std::uint64_t state = 12345;
  for (int i = 0; i < p.variables(); ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = static_cast<double>(state >> 11) * 0x1p-53 - 0.5;
    z[i] += i < p.stride_index() ? 1e-3 * u : (i <= p.period_index() ? 0.01 * u : 5.0 * u);
  }
  return z;
}

TEST(GaitProblem, ConstraintJacobianMatchesFiniteDifferences) {
  for (bool free_period : {false, true}) {
    const Model model(small_body());
    GaitSpec spec = small_spec();
    spec.period_free = free_period;
    // Knots and midpoints; and three points per interval (u = 1/3, 2/3: every basis weight).
    spec.points_per_interval = free_period ? 3 : 2;
    spec.speed_required_mps = 0.05;
    // With the positive-work objective come its power rows (w >= -F dh/dt).
    spec.objective = free_period ? GaitObjective::min_positive_work : GaitObjective::max_speed;
    const GaitProblem p(model, spec);
    const std::vector<double> z = perturbed(p);
    std::vector<double> values(p.jacobian_rows().size());
    p.jacobian_values(z, values);
    // Dense central differences, column by column.
    const int m = p.constraints();
    std::vector<double> gp(m), gm(m);
    std::vector<std::vector<double>> fd(p.variables(), std::vector<double>(m));
    for (int j = 0; j < p.variables(); ++j) {
      std::vector<double> zp = z, zm = z;
      const double step = j < p.stride_index() ? 1e-7 : 1e-6;
      zp[j] += step;
      zm[j] -= step;
      p.constraint_values(zp, gp);
      p.constraint_values(zm, gm);
      for (int r = 0; r < m; ++r) fd[j][r] = (gp[r] - gm[r]) / (2 * step);
    }
    double worst = 0;
    std::vector<std::vector<double>> analytic(p.variables(), std::vector<double>(m, 0.0));
    for (std::size_t e = 0; e < values.size(); ++e) analytic[p.jacobian_cols()[e]][p.jacobian_rows()[e]] = values[e];
    for (int j = 0; j < p.variables(); ++j)
      for (int r = 0; r < m; ++r)
        worst = std::max(worst, std::abs(analytic[j][r] - fd[j][r]) / (1.0 + std::abs(fd[j][r])));
    EXPECT_LT(worst, 1e-5) << "free period " << free_period;
  }
}

// With one point per interval the problem is the knots-only one: its rows and variables.
TEST(GaitProblem, CollocationPointsAddTheirRows) {
  const Model model(small_body());
  GaitSpec spec = small_spec();
  spec.points_per_interval = 1;
  const GaitProblem knots(model, spec);
  spec.points_per_interval = 2;
  const GaitProblem mid(model, spec);
  EXPECT_EQ(knots.eom_rows(), 20 * 7);
  EXPECT_EQ(mid.eom_rows(), 40 * 7);
  EXPECT_EQ(mid.point_knot(3), 1);
  EXPECT_DOUBLE_EQ(mid.point_u(3), 0.5);
  // A segment in contact on an interval has its own N, T at the interval's midpoint, also
  // where it lands or lifts off (N = T = 0 at those knots).
  for (int k = 0; k < 20; ++k)
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(mid.normal_index(2 * k + 1, i) >= 0, spec.schedule.contact_on_interval(i, k));
      EXPECT_EQ(mid.normal_index(2 * k, i) >= 0, spec.schedule.contact_at_knot(i, k));
    }
}

TEST(GaitProblem, ObjectiveGradientMatchesFiniteDifferences) {
  for (GaitObjective o : {GaitObjective::max_speed, GaitObjective::min_positive_work, GaitObjective::min_force_squared}) {
    const Model model(small_body());
    GaitSpec spec = small_spec();
    spec.objective = o;
    spec.period_free = true;
    spec.points_per_interval = 3;
    const GaitProblem p(model, spec);
    const std::vector<double> z = perturbed(p);
    std::vector<double> grad(p.variables());
    p.objective_gradient(z, grad);
    double worst = 0;
    for (int j = 0; j < p.variables(); ++j) {
      std::vector<double> zp = z, zm = z;
      const double step = j < p.stride_index() ? 1e-7 : 1e-6;
      zp[j] += step;
      zm[j] -= step;
      const double fd = (p.objective(zp) - p.objective(zm)) / (2 * step);
      worst = std::max(worst, std::abs(grad[j] - fd) / (1.0 + std::abs(fd)));
    }
    EXPECT_LT(worst, 1e-5) << static_cast<int>(o);
  }
}

// The Lagrangian's Hessian against central differences of its analytic gradient
// sigma grad f + J^T lambda, with multipliers of either sign on every row, for each objective
// (the power rows come with min_positive_work), fixed and free period, 2 and 3 points.
TEST(GaitProblem, LagrangianHessianMatchesFiniteDifferences) {
  for (GaitObjective o : {GaitObjective::max_speed, GaitObjective::min_positive_work, GaitObjective::min_force_squared}) {
    const Model model(small_body());
    GaitSpec spec = small_spec();
    spec.objective = o;
    spec.period_free = o != GaitObjective::max_speed;
    spec.speed_required_mps = o == GaitObjective::max_speed ? 0.0 : 0.05;
    spec.points_per_interval = o == GaitObjective::min_force_squared ? 2 : 3;
    const GaitProblem p(model, spec);
    const GaitHessian hess(p);
    const std::vector<double> z = perturbed(p);
    const int nv = p.variables(), m = p.constraints();
    std::vector<double> lambda(m);
    std::uint64_t state = 777;
    for (double& l : lambda) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      l = static_cast<double>(state >> 11) * 0x1p-53 - 0.5;
    }
    const double sigma = 0.7;
    // grad L = sigma grad f + J^T lambda.
    const auto gradient = [&](const std::vector<double>& x) {
      std::vector<double> g(nv), jac(p.jacobian_rows().size());
      p.objective_gradient(x, g);
      for (double& v : g) v *= sigma;
      p.jacobian_values(x, jac);
      for (std::size_t e = 0; e < jac.size(); ++e) g[p.jacobian_cols()[e]] += lambda[p.jacobian_rows()[e]] * jac[e];
      return g;
    };
    std::vector<double> values(hess.rows().size());
    hess.values(z, sigma, lambda, values);
    std::vector<std::vector<double>> analytic(nv, std::vector<double>(nv, 0.0));
    for (std::size_t e = 0; e < values.size(); ++e) {
      ASSERT_GE(hess.rows()[e], hess.cols()[e]);  // the lower triangle
      analytic[hess.rows()[e]][hess.cols()[e]] += values[e];
    }
    double worst = 0, largest = 0;
    for (int c = 0; c < nv; ++c) {
      std::vector<double> zp = z, zm = z;
      const double step = c < p.stride_index() ? 1e-7 : 1e-6;
      zp[c] += step;
      zm[c] -= step;
      const std::vector<double> gp = gradient(zp), gm = gradient(zm);
      for (int r = c; r < nv; ++r) {
        const double fd = (gp[r] - gm[r]) / (2 * step);
        largest = std::max(largest, std::abs(fd));
        worst = std::max(worst, std::abs(analytic[r][c] - fd) / (1.0 + std::abs(fd)));
      }
    }
    std::printf("objective %d: %zu Hessian entries, worst relative error %.3g (largest entry %.3g)\n",
                static_cast<int>(o), values.size(), worst, largest);
    EXPECT_LT(worst, 1e-4) << static_cast<int>(o);
  }
}

// The inverse dynamics' node equations against the simulator's: a body driven by the sine
// controller (20 N, lengths well inside (0, 2 l0)) in a pipe too wide to touch (N = T = 0),
// stepped at dt; its accelerations by central differences of the positions leave residuals
// in node_residuals of the scheme's second order: a quarter of them at half the step. A
// sign error in any force term (spring, actuator, damper, torsion) leaves newtons at any dt.
double worst_node_residual(double dt) {
  Config c = small_body();
  c.pipe.radius_m = 0.05;  // > l0: never touches
  c.sim.duration_s = 0.3;
  c.sim.dt_max_s = c.sim.control_dt_s = c.sim.event_dt_s = dt;
  c.output.every_s = dt;
  c.controller.sine.ramp_s = 0.0;
  c.controller.sine.amplitude_N = 20.0;
  const Model model(c);
  const wormtune::Run run = simulate(c);
  EXPECT_EQ(run.status, RunStatus::ok);
  const SegmentLaw law(model.l0, model.K);
  std::vector<double> zero(6, 0.0), res(7);
  double worst = 0;
  for (std::size_t r = 1; r + 1 < run.series.size(); ++r) {
    const Sample &a = run.series[r - 1], &b = run.series[r], &d = run.series[r + 1];
    if (std::abs(b.t - a.t - dt) > 1e-9 || std::abs(d.t - b.t - dt) > 1e-9) continue;  // the final sample
    Kinematics q{b.x, std::vector<double>(7), std::vector<double>(7)};
    for (int j = 0; j < 7; ++j) {
      q.v[j] = (d.x[j] - a.x[j]) / (2 * dt);
      q.a[j] = (d.x[j] - 2 * b.x[j] + a.x[j]) / (dt * dt);
    }
    // A sample's force is the one held over the step into it: the mean of two acts at b.
    std::vector<double> F(6);
    for (int i = 0; i < 6; ++i) F[i] = 0.5 * (b.force[i] + d.force[i]);
    node_residuals(model, law, q, F, zero, zero, res);
    for (double v : res) worst = std::max(worst, std::abs(v));
  }
  return worst;
}

TEST(GaitProblem, NodeEquationsMatchTheSimulator) {
  const double coarse = worst_node_residual(1e-4), fine = worst_node_residual(5e-5);
  std::printf("worst node residual %.3g N at 0.1 ms, %.3g N at 0.05 ms (m a reaches some 77 N)\n", coarse, fine);
  EXPECT_LT(fine, 0.1);
  EXPECT_NEAR(coarse / fine, 4.0, 0.5);
}

// The small problem (as configs/ci/gait_small.yaml): 6 segments, 2 waves of 3, one anchor
// per wave, 20 knots. Solved once for the tests below.
struct SmallSolve {
  Model model{small_body()};
  GaitProblem problem{model, small_spec()};
  IpoptResult result = solve_with_ipopt(problem, IpoptOptions{}, problem.initial_guess());
  std::vector<GaitSample> samples = sample_gait(problem, result.z, 1000);
  GaitChecks checks = check_gait(problem, result.z, samples);
};
const SmallSolve& small_solve() {
  static const SmallSolve s;
  return s;
}

TEST(GaitProblem, SmallMaxSpeedGaitSolvesWithoutSlip) {
  const SmallSolve& s = small_solve();
  EXPECT_EQ(s.result.status, "Solve_Succeeded");
  EXPECT_LT(s.checks.worst_slip_m, 1e-9);
  EXPECT_LT(s.checks.worst_gap_m, 1e-9);
  EXPECT_LT(s.checks.eom_residual_points_N, 1e-6);
  EXPECT_LT(s.checks.eom_residual_samples_N, 1e-9);
  for (int p = 0; p < s.problem.points(); ++p)
    for (int i = 0; i < 6; ++i) {
      if (const int c = s.problem.normal_index(p, i); c >= 0) {
        EXPECT_LE(std::abs(s.result.z[c + 1]), s.model.mu_s * s.result.z[c] + 1e-6);
      }
    }
  EXPECT_LE(s.checks.peak_force_N, 50.0 + 1e-6);
  EXPECT_GE(s.checks.min_force_N, -80.0 - 1e-6);
}

// Friction is constrained at the knots and the interval midpoints; on the fine grid (1 ms)
// the friction the dynamics need stays within the cone too, to a stated 1%. With the knots
// alone it reached 1.13 mu_s N here (0.86 with the midpoints).
TEST(GaitProblem, FrictionHoldsBetweenTheCollocationPoints) {
  const SmallSolve& s = small_solve();
  std::printf("worst friction use on the fine grid %.4f of mu_s N, excess %.3g N\n", s.checks.worst_friction_use,
              s.checks.worst_friction_excess_N);
  EXPECT_LE(s.checks.worst_friction_use, s.problem.spec().friction_fraction + 0.01);
  // Also where N is below the ratio's floor (landing, lift-off): |T| - mu_s N stays below a
  // hundredth of the floor's friction, so no contact outside the ratio slips either.
  EXPECT_LT(s.checks.worst_friction_excess_N, 0.01 * s.model.mu_s * kFrictionUseMinNormal_N);
}

// The geometric bound on the stride. The anchors never slip, and at each handover the new
// anchor lands right behind the old one, lc further back: each wave's anchor block walks
// back one segment and lc per phase, s phases per period. Segment i next anchors where the
// block of the wave ahead (segment i+s, at X_{i+s}) has walked back s times, so the stride is
// X_{i+s} - s lc - X_i = D - s lc, where D, the distance between the two waves' anchors, is
// constant (both are still). D spans s segment lengths (half of each anchor's own); at a
// handover a + 1 of them sit at lc and the other s - a - 1 at most at lmax, so
//   stride <= (s - a - 1) (lmax - lc).
TEST(GaitProblem, MaxSpeedStrideMeetsTheGeometricBound) {
  const SmallSolve& s = small_solve();
  const ContactSchedule& cs = s.problem.spec().schedule;
  const double bound = (cs.per_wave - cs.anchors - 1) * (s.problem.spec().length_max_m - s.problem.lc());
  EXPECT_LE(s.checks.stride_m, bound + 1e-8);
  EXPECT_GT(s.checks.stride_m, 0.95 * bound);
}

// The optimum does not depend on the start: from the kinematic guess perturbed (positions
// by up to 0.5 mm, forces by up to 2.5 N) Ipopt finds the same stride and period.
TEST(GaitProblem, MaxSpeedOptimumDoesNotDependOnTheStart) {
  const SmallSolve& s = small_solve();
  const IpoptResult r = solve_with_ipopt(s.problem, IpoptOptions{}, perturbed(s.problem));
  EXPECT_EQ(r.status, "Solve_Succeeded");
  EXPECT_NEAR(r.z[s.problem.stride_index()], s.checks.stride_m, 1e-7);
}

// The same from the job's other starts: the kinematic profile perturbed (free lengths by up
// to a quarter of their range, forces by 10 N), and a simulated cycle of controller A (at
// 0.29 m/s and slipping, far from the no-slip optimum).
TEST(GaitProblem, MaxSpeedOptimumDoesNotDependOnTheJobStarts) {
  const SmallSolve& s = small_solve();
  for (const std::vector<double>& z : {perturbed_start(s.problem, 1), simulated_start(s.problem, small_body()).z}) {
    const IpoptResult r = solve_with_ipopt(s.problem, IpoptOptions{}, z);
    EXPECT_EQ(r.status, "Solve_Succeeded");
    EXPECT_NEAR(r.z[s.problem.stride_index()], s.checks.stride_m, 1e-7);
  }
}

// A start is deterministic, and the perturbed ones differ by seed.
TEST(GaitProblem, StartsAreDeterministic) {
  const SmallSolve& s = small_solve();
  EXPECT_EQ(perturbed_start(s.problem, 2), perturbed_start(s.problem, 2));
  EXPECT_NE(perturbed_start(s.problem, 1), perturbed_start(s.problem, 2));
  EXPECT_EQ(simulated_start(s.problem, small_body()).z, simulated_start(s.problem, small_body()).z);
}

// A controller-A run that fails gives no start, and says why.
TEST(GaitProblem, AFailedControllerRunGivesNoStart) {
  const SmallSolve& s = small_solve();
  EXPECT_EQ(simulated_start(s.problem, small_body()).failure, "");
  Config weak = small_body();
  weak.body.spring_K_N = 0.01;
  const SimulatedStart failed = simulated_start(s.problem, weak);
  EXPECT_THAT(failed.failure, HasSubstr("start_failed: controller A's run: "));
  EXPECT_TRUE(failed.z.empty());
}

// Open loop, the simulator's contact model follows the optimised trajectory over a period.
TEST(GaitProblem, ReplayFollowsTheOptimisedTrajectory) {
  const SmallSolve& s = small_solve();
  Config config = small_body();
  config.output.every_s = 0.001;
  const wormtune::Run run = replay_gait(s.problem, s.samples, config, 1);
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  const double deviation = replay_deviation_m(s.problem, s.result.z, run);
  std::printf("replay deviation over one period %.3g m, slip loss %.3g J\n", deviation, run.ledger.slip_loss_J);
  // Open loop, nothing pulls the replay back: it drifts by some 0.3 mm over the period
  // (0.6% of the 45 mm stride; 3 mm with the knots alone, whose friction between them
  // exceeded the cone).
  EXPECT_LT(deviation, 1e-3);
}

}  // namespace
}  // namespace wormtune
