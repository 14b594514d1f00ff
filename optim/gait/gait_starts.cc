#include "optim/gait/gait_starts.h"

#include <algorithm>
#include <cmath>

#include "wormtune/rng.h"
#include "wormtune/simulate.h"

namespace wormtune {

std::vector<double> perturbed_start(const GaitProblem& p, std::uint64_t seed) {
  const GaitSpec& spec = p.spec();
  const ContactSchedule& cs = spec.schedule;
  const int n = p.model().n, K = cs.knots;
  std::vector<double> z = p.initial_guess();
  Rng rng(seed, 7);
  const auto u = [&] { return 2.0 * rng.uniform() - 1.0; };  // in [-1, 1)
  const double lo = std::max(spec.length_min_m, p.lc()), hi = spec.length_max_m;
  std::vector<double> l(n);
  for (int k = 0; k < K; ++k) {
    for (int i = 0; i < n; ++i) l[i] = z[p.control(i + 1, k)] - z[p.control(i, k)];
    double x = z[p.control(0, k)];
    for (int i = 0; i < n; ++i) {
      if (!cs.anchored_control(i, k)) l[i] = std::clamp(l[i] + 0.25 * (hi - lo) * u(), lo, hi);
      x += l[i];
      z[p.control(i + 1, k)] = x;
    }
  }
  for (int q = 0; q < p.points(); ++q)
    for (int i = 0; i < n; ++i)
      z[p.force_index(q, i)] = std::clamp(z[p.force_index(q, i)] + 10.0 * u(), spec.force_min_N, spec.force_max_N);
  if (spec.period_free) {
    const double T = std::clamp(z[p.period_index()] * (1.0 + 0.2 * u()), spec.period_min_s, spec.period_max_s);
    if (spec.speed_required_mps > 0) z[p.stride_index()] *= T / z[p.period_index()];
    z[p.period_index()] = T;
  }
  p.fill_slacks(z);
  return z;
}

SimulatedStart simulated_start(const GaitProblem& p, Config config, const std::function<Run(const Config&)>& simulate_hook) {
  const GaitSpec& spec = p.spec();
  const ContactSchedule& cs = spec.schedule;
  const int n = p.model().n, K = cs.knots, P = p.points();
  const double T = spec.period_s, h = T / K;
  config.controller = ControllerConfig{};  // A
  config.controller.sine.frequency_Hz = 1.0 / T;
  config.controller.sine.waves = static_cast<double>(n) / cs.per_wave;
  config.controller.sine.ramp_s = 2.0 * T;
  config.sim.duration_s = config.controller.sine.ramp_s + 6.0 * T;
  config.sim.stop_at_pipe_end = false;
  config.output.every_s = config.sim.control_dt_s;
  const Run run = simulate_hook ? simulate_hook(config) : simulate(config);
  // Its last two periods are the window searched below: a failed or short run has none.
  if (run.status != RunStatus::ok) {
    return {{}, "start_failed: controller A's run: " + std::string(to_string(run.status)) + ": " + run.reason};
  }
  if (run.series.size() < 2 || run.t_end - 2.0 * T < run.series.front().t) {
    return {{}, "start_failed: controller A's run holds less than two periods"};
  }
  std::vector<double> z = p.initial_guess();
  const double dt = run.series[1].t - run.series[0].t;
  // The sample nearest t (clamped to the run).
  const auto at = [&](double t) -> const Sample& {
    const double r = std::round((t - run.series.front().t) / dt);
    return run.series[static_cast<std::size_t>(std::clamp(r, 0.0, static_cast<double>(run.series.size() - 1)))];
  };
  const auto touching = [](ContactState s) { return s != ContactState::free; };
  // The window [t0, t0 + T] within the last two periods whose contacts agree best with the
  // schedule's, on the intervals' middles (the first best: deterministic).
  const double first = run.t_end - 2.0 * T;
  double t0 = first;
  int best = -1;
  for (int s = 0; s < K; ++s) {
    const double start = first + s * h;
    int agree = 0;
    for (int k = 0; k < K; ++k) {
      const Sample& smp = at(start + (k + 0.5) * h);
      for (int i = 0; i < n; ++i) agree += touching(smp.state[i]) == cs.contact_on_interval(i, k);
    }
    if (agree > best) {
      best = agree;
      t0 = start;
    }
  }
  const double x0 = at(t0).x[0];
  for (int k = 0; k < K; ++k) {
    const Sample& smp = at(t0 + k * h);
    for (int j = 0; j <= n; ++j) z[p.control(j, k)] = smp.x[j] - x0;
  }
  z[p.stride_index()] = at(t0 + T).x[0] - x0;
  for (int q = 0; q < P; ++q) {
    const Sample& smp = at(t0 + q * T / P);
    for (int i = 0; i < n; ++i) {
      z[p.force_index(q, i)] = std::clamp(smp.force[i], spec.force_min_N, spec.force_max_N);
      if (const int c = p.normal_index(q, i); c >= 0 && touching(smp.state[i])) {
        z[c] = std::max(smp.normal[i], spec.normal_min_N);
        z[c + 1] = smp.tangential[i];
      }
    }
  }
  p.fill_slacks(z);
  return {z, ""};
}

}  // namespace wormtune
