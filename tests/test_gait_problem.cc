// The no-slip gait problem (optim/gait_problem.h) and its Ipopt solve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "optim/gait_problem.h"
#include "optim/ipopt_adapter.h"
#include "wormtune/config.h"

namespace wormtune {
namespace {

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
    spec.speed_required_mps = 0.05;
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

TEST(GaitProblem, ObjectiveGradientMatchesFiniteDifferences) {
  for (GaitObjective o : {GaitObjective::max_speed, GaitObjective::min_positive_work, GaitObjective::min_force_squared}) {
    const Model model(small_body());
    GaitSpec spec = small_spec();
    spec.objective = o;
    spec.period_free = true;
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

TEST(GaitProblem, SmallMaxSpeedGaitSolves) {
  const Model model(small_body());
  const GaitSpec spec = small_spec();
  const GaitProblem p(model, spec);
  IpoptOptions options;
  options.print_level = std::getenv("GAIT_PRINT") ? 5 : 0;
  options.max_iterations = std::getenv("GAIT_PRINT") ? 300 : 3000;
  if (const char* e = std::getenv("GAIT_OPT")) {
    std::string a = e;
    for (std::size_t p = 0; p < a.size();) {
      std::size_t c = a.find(',', p), q = a.find('=', p);
      if (c == std::string::npos) c = a.size();
      options.extra.push_back({a.substr(p, q - p), a.substr(q + 1, c - q - 1)});
      p = c + 1;
    }
  }
  const IpoptResult r = solve_with_ipopt(p, options, p.initial_guess());
  EXPECT_EQ(r.status, "Solve_Succeeded");
  std::printf("iterations %d, %.3f s, stride %.4f m\n", r.iterations, r.seconds, r.z[p.stride_index()]);
}

}  // namespace
}  // namespace wormtune
