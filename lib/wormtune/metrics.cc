#include "wormtune/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

namespace wormtune {
namespace {

// COT windows (eq. 17) span one second, about one wave period, as in the paper's Fig. 10.
constexpr double kCotWindow_s = 1.0;
// Tick times are sums of control periods: allow for their rounding when a window closes.
constexpr double kTimeTolerance_s = 1e-9;
// Below this COM progress a cost of transport is a ratio of noise, not a metric.
constexpr double kMinProgress_m = 1e-3;

std::optional<double> finite(double v) {
  if (std::isfinite(v)) return v;
  return std::nullopt;
}

// Ticks chosen for a metric, as maximal stretches of consecutive ticks [first, last).
using Stretches = std::vector<std::pair<std::size_t, std::size_t>>;

template <class Keep>
Stretches select(std::size_t ticks, Keep keep) {
  Stretches s;
  for (std::size_t k = 0; k < ticks; ++k) {
    if (!keep(k)) continue;
    if (!s.empty() && s.back().second == k) {
      s.back().second = k + 1;
    } else {
      s.emplace_back(k, k + 1);
    }
  }
  return s;
}

std::size_t count(const Stretches& s) {
  std::size_t c = 0;
  for (auto [first, last] : s) c += last - first;
  return c;
}

// Least-squares slope of y(t) with one intercept per stretch: a gap between stretches
// (the straight pipe before and after a narrowing, where the worm was slower) must not
// tilt the fit. Null if no stretch spans any time.
std::optional<double> slope(const std::vector<double>& t, const std::vector<double>& y,
                            const Stretches& stretches) {
  double sxy = 0, sxx = 0;
  for (auto [first, last] : stretches) {
    const double len = static_cast<double>(last - first);
    double tm = 0, ym = 0;
    for (std::size_t k = first; k < last; ++k) {
      tm += t[k] / len;
      ym += y[k] / len;
    }
    for (std::size_t k = first; k < last; ++k) {
      sxy += (t[k] - tm) * (y[k] - ym);
      sxx += (t[k] - tm) * (t[k] - tm);
    }
  }
  if (!(sxx > 0)) return std::nullopt;
  return finite(sxy / sxx);
}

// What slip loss and COM gained over ticks [first, last).
struct Gain {
  double loss = 0, progress = 0;
};

Gain gain(const TickTrace& tr, std::size_t first, std::size_t last) {
  return {tr.slip_loss[last - 1] - tr.slip_loss[first], tr.com[last - 1] - tr.com[first]};
}

// Eq. 17 from finite gains, (1/M) dL/dCOM; null below kMinProgress_m of progress (standing
// or sliding back), where the ratio would blow up or change sign.
std::optional<double> cot(Gain g, double mass) {
  if (!(g.progress >= kMinProgress_m)) return std::nullopt;
  return finite(g.loss / (mass * g.progress));
}

// The steady COT: the gains summed over the stretches.
std::optional<double> steady_cot(const TickTrace& tr, const Stretches& stretches, double mass) {
  Gain total;
  for (auto [first, last] : stretches) {
    const Gain g = gain(tr, first, last);
    total.loss += g.loss;
    total.progress += g.progress;
  }
  return cot(total, mass);
}

// The largest COT over the windows of kCotWindow_s that start at each tick of
// [first, last); windows with too little progress are skipped (see cot()).
std::optional<double> max_window_cot(const TickTrace& tr, std::size_t first, std::size_t last,
                                     double mass) {
  std::optional<double> best;
  std::size_t end = first;
  for (std::size_t begin = first; begin < last; ++begin) {
    while (end < last && tr.t[end] - tr.t[begin] < kCotWindow_s - kTimeTolerance_s) ++end;
    if (end == last) break;
    const auto c = cot(gain(tr, begin, end + 1), mass);
    if (c && (!best || *c > *best)) best = c;
  }
  return best;
}

// The anchors of eq. 19: at each tick, the two segments with the most compressive force.
enum class Anchors { include, exclude };

// Mean over the chosen ticks of the summed per-wall normal force.
double mean_normal_sum(const TickTrace& tr, const Stretches& stretches, Anchors anchors) {
  const auto n = static_cast<std::size_t>(tr.segments);
  double total = 0;
  for (auto [first, last] : stretches) {
    for (std::size_t k = first; k < last; ++k) {
      const double* N = &tr.mean_normal[k * n];
      const double* F = &tr.force[k * n];
      std::size_t a1 = 0, a2 = 1;  // most and second most negative force
      if (F[a2] < F[a1]) std::swap(a1, a2);
      for (std::size_t i = 2; i < n; ++i) {
        if (F[i] < F[a1]) {
          a2 = a1;
          a1 = i;
        } else if (F[i] < F[a2]) {
          a2 = i;
        }
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (anchors == Anchors::include || (i != a1 && i != a2)) total += N[i];
      }
    }
  }
  return total / static_cast<double>(count(stretches));
}

// Eqs. 18-19: 2 mu_k sum_i mean_t(N_i) / (M v), N per wall (two walls).
std::optional<double> cot_estimate(const TickTrace& tr, const Stretches& stretches,
                                   Anchors anchors, double mu_k, double mass,
                                   std::optional<double> speed) {
  if (!speed || !(*speed > 0) || stretches.empty()) return std::nullopt;
  return finite(2 * mu_k * mean_normal_sum(tr, stretches, anchors) / (mass * *speed));
}

// A run that failed before its first tick may leave the trace empty and unsized.
void check_trace(const TickTrace& tr, int n) {
  const std::size_t ticks = tr.t.size();
  if (ticks == 0) return;
  const auto per_segment = ticks * static_cast<std::size_t>(n);
  if (tr.segments != n || n < 2 || tr.com.size() != ticks || tr.slip_loss.size() != ticks ||
      tr.actuator_work.size() != ticks || tr.impulse_max.size() != ticks ||
      tr.mean_normal.size() != per_segment || tr.force.size() != per_segment) {
    throw std::invalid_argument("summarize: the tick trace does not match the model's segments");
  }
}

void summarize_speed_and_cot(const Model& model, const Config& config, const Run& run,
                             Summary& s) {
  const TickTrace& tr = run.ticks;
  const std::size_t ticks = tr.t.size();
  const double mass = (model.n + 1) * model.m;
  const auto& features = model.pipe.features();
  // The stretches are in order and apart: only the last one starting at or before the COM
  // can hold it.
  auto in_narrowing = [&](std::size_t k) {
    const auto after = std::upper_bound(features.begin(), features.end(), tr.com[k],
                                        [](double x, const auto& f) { return x < f[0]; });
    return after != features.begin() && tr.com[k] >= (after - 1)->at(0) && tr.com[k] <= (after - 1)->at(1);
  };

  // The ramp is a start-up transient (sine.ramp_s serves every controller for now); a run
  // too short to leave it is measured whole.
  auto start = static_cast<std::size_t>(
      std::lower_bound(tr.t.begin(), tr.t.end(), config.controller.sine.ramp_s) - tr.t.begin());
  if (ticks - start < 2) start = 0;
  const Stretches post = {{start, ticks}};
  const auto straight = select(ticks, [&](auto k) { return k >= start && !in_narrowing(k); });
  const auto narrowing = select(ticks, [&](auto k) { return k >= start && in_narrowing(k); });

  s.speed_mps = slope(tr.t, tr.com, post);
  s.speed_straight_mps = slope(tr.t, tr.com, straight);
  s.speed_narrowing_mps = slope(tr.t, tr.com, narrowing);

  s.cot_steady_J_per_kg_m = steady_cot(tr, straight, mass);
  s.cot_max_J_per_kg_m = max_window_cot(tr, start, ticks, mass);
  // The segments that drag along the wall are mostly the progressing ones, sliding forward.
  const double mu_k = model.mu_k_forward;
  // The estimates divide by the speed: like eq. 17 they need kMinProgress_m of progress.
  const bool progressed = gain(tr, start, ticks).progress >= kMinProgress_m;
  const auto speed = progressed ? s.speed_mps : std::nullopt;
  s.cot_worst_case_estimate = cot_estimate(tr, post, Anchors::include, mu_k, mass, speed);
  s.cot_nonanchoring_estimate = cot_estimate(tr, post, Anchors::exclude, mu_k, mass, speed);

  if (!features.empty()) {
    double last_end = features.front()[1];
    for (const auto& f : features) last_end = std::max(last_end, f[1]);
    // The COM has come out of the last narrowing (its narrowing speed is complete). Not the
    // tail: in the paper's 1.6 m pipe the head leaves the pipe before the tail is through.
    s.passed_narrowing = tr.com.back() > last_end;
  }
}

void summarize_contact(const TickTrace& tr, Summary& s) {
  double sum = 0;
  std::size_t nonzero = 0;
  for (double N : tr.mean_normal) {
    if (N != 0) {
      sum += N;
      ++nonzero;
    }
  }
  if (nonzero > 0) s.mean_normal_force_N = finite(sum / static_cast<double>(nonzero));
  if (!tr.mean_normal.empty()) {
    s.max_normal_force_N = finite(*std::max_element(tr.mean_normal.begin(), tr.mean_normal.end()));
  }
  if (!tr.impulse_max.empty()) {
    s.max_impact_impulse_Ns =
        finite(*std::max_element(tr.impulse_max.begin(), tr.impulse_max.end()));
  }
}

void summarize_ledger(const EnergyLedger& e, Summary& s) {
  s.slip_loss_J = finite(e.slip_loss_J);
  s.impact_loss_J = finite(e.impact_loss_J);
  s.numerical_dissipation_J = finite(e.numerical_dissipation_J);
  s.actuator_work_J = finite(e.actuator_work_J);
  s.actuator_positive_work_J = finite(e.actuator_positive_work_J);
  s.stored_energy_change_J = finite(e.stored_change_J());
  s.energy_residual_J = finite(e.residual_J());
  s.damper_loss_J = finite(e.damper_loss_J);
}

void summarize_solver(const SolverStats& st, Summary& s) {
  s.steps = st.steps;
  s.halvings = st.halvings;
  s.event_refinements = st.event_refinements;
  s.newton_iterations_max = st.newton_max;
  s.active_set_max = st.active_set_max;
  s.worst_complementarity = finite(st.worst_complementarity);
  if (st.steps > 0) {
    s.newton_iterations_mean =
        static_cast<double>(st.newton_iterations) / static_cast<double>(st.steps);
    s.active_set_passes_mean =
        static_cast<double>(st.active_set_passes) / static_cast<double>(st.steps);
    s.min_dt_s = finite(st.min_dt_s);
  }
}

}  // namespace

Summary summarize(const Model& model, const Config& config, const Run& run) {
  check_trace(run.ticks, model.n);
  Summary s;
  s.controller = config.controller.type;
  s.segments = model.n;
  s.narrowings_m = model.pipe.features();
  s.sim_time_s = run.t_end;
  s.status = to_string(run.status);
  s.reason = run.reason;
  s.wall_time_s = run.wall_time_s;
  summarize_ledger(run.ledger, s);
  s.energy_tolerance_J = finite(run.ledger_tolerance_J);
  summarize_solver(run.stats, s);
  if (!run.ticks.t.empty()) {
    s.distance_m = finite(run.ticks.com.back() - run.ticks.com.front());
    summarize_speed_and_cot(model, config, run, s);
    summarize_contact(run.ticks, s);
  }
  return s;
}

}  // namespace wormtune
