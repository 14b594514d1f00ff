#include "wormtune/simulate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "wormtune/gait_table.h"
#include "wormtune/playback_table.h"
#include "wormtune/segment.h"
#include "wormtune/stepper.h"

namespace wormtune {

namespace {

// Step sizes are dt_max / 2^level. Time inside a control period is counted in integer
// units of the finest step, so that every step lands exactly on the control ticks.
struct StepClock {
  StepClock(const SimConfig& sim) {
    per_period = static_cast<long>(std::llround(sim.control_dt_s / sim.dt_max_s));
    while (sim.dt_max_s / std::ldexp(1.0, finest + 1) >= sim.dt_min_s) ++finest;
    event_level = 0;
    while (event_level < finest && sim.dt_max_s / std::ldexp(1.0, event_level) > sim.event_dt_s * (1 + 1e-9))
      ++event_level;
  }
  long units_per_period() const { return per_period << finest; }
  long units(int level) const { return 1L << (finest - level); }
  long per_period;      // dt_max steps per control period
  int finest = 0;       // deepest level (dt >= dt_min)
  int event_level = 0;  // level at which contact events are accepted
};

double com(const std::vector<double>& x) {
  double s = 0.0;
  for (double xi : x) s += xi;
  return s / static_cast<double>(x.size());
}

void add(EnergyLedger& l, const StepEnergy& e) {
  l.actuator_work_J += e.actuator_work;
  l.external_work_J += e.external_work;
  l.spring_change_J += e.spring;
  l.torsion_change_J += e.torsion;
  l.kinetic_change_J += e.kinetic;
  l.slip_loss_J += e.slip;
  l.impact_loss_J += e.impact;
  l.damper_loss_J += e.damper;
  l.numerical_dissipation_J += e.numerical;
  l.actuator_positive_work_J += e.actuator_positive_work;
}

// The energies a state stores: kinetic, in the tan springs, in the torsion springs.
struct StoredEnergy {
  double kinetic_J = 0, spring_J = 0, torsion_J = 0;
  double total_J() const { return kinetic_J + spring_J + torsion_J; }
};

StoredEnergy stored_energy(const Model& model, const BodyState& s) {
  const SegmentLaw law{model.l0, model.K};
  StoredEnergy e;
  for (int k = 0; k < model.n; ++k) {
    const double l = s.x[k + 1] - s.x[k];
    e.spring_J += law.spring_energy(l);
    if (k + 1 < model.n) {
      const double th = law.angle(s.x[k + 2] - s.x[k + 1]) - law.angle(l);
      e.torsion_J += 0.5 * model.k_torsion * th * th;
    }
  }
  for (double v : s.v) e.kinetic_J += 0.5 * model.m * v * v;
  return e;
}

Sample sample(const Model& model, const BodyState& s, double t, const EnergyLedger& ledger,
              const std::vector<double>& mean_N, const std::vector<double>& mean_T,
              const std::vector<double>& force) {
  Sample out;
  out.t = t;
  out.com = com(s.x);
  out.x = s.x;
  out.normal = mean_N;
  out.tangential = mean_T;
  out.force = force;
  out.state = s.mode;
  for (int k = 0; k < model.n; ++k) out.length.push_back(s.x[k + 1] - s.x[k]);
  const StoredEnergy stored = stored_energy(model, s);
  out.kinetic_J = stored.kinetic_J;
  out.spring_J = stored.spring_J;
  out.torsion_J = stored.torsion_J;
  out.ledger = ledger;
  return out;
}

// The step that left the largest energy residual: how much, when it ended, and how close
// the body then came to a segment's singular length (0 or 2 l0).
struct WorstStep {
  double residual_J = 0, t_s = 0, singular_distance_m = 0;
};

double nearest_singular_end(const Model& model, const BodyState& s) {
  const SegmentLaw law{model.l0, model.K};
  double nearest = model.l0;
  for (int k = 0; k < model.n; ++k) {
    const double l = s.x[k + 1] - s.x[k];
    nearest = std::min(nearest, law.singular_distance(l, l));
  }
  return nearest;
}

std::string describe_open_ledger(double residual, double tolerance, const Model& model, const WorstStep& worst) {
  char text[640];
  std::snprintf(text, sizeof text,
                "the energy ledger did not close: residual %.3g J, beyond its tolerance %.3g J (%.0e of the "
                "work or of the energy stored at the start, and round-off); the largest step residual, %.3g J, "
                "came at t = %.6f s with a segment %.3g m from length 0 or 2 l0",
                residual, tolerance, kLedgerTolerance, worst.residual_J, worst.t_s, worst.singular_distance_m);
  // Where the laws' derivatives blow up, their round-off does too.
  if (!(worst.singular_distance_m < 1e-3 * model.l0)) {
    return std::string(text) + ". No segment was near a singular length: this is not expected, please report "
                               "it with the run's config.resolved.yaml";
  }
  return std::string(text) + ". Nearly flat rhombi are beyond what double precision resolves in the laws" +
         (model.c_damper == 0.0 ? " (an undamped body in free air gets there; body.damping_Ns_per_m keeps it away)"
                                : ": start or drive the body further from length 0 or 2 l0");
}

std::string describe_memory_limit(std::size_t bytes, std::size_t budget, double t) {
  char text[360];
  constexpr double gib = 1024.0 * 1024.0 * 1024.0;
  std::snprintf(text, sizeof text,
                "the run's record (the per-tick trace the metrics need, the time series, the controller's "
                "trace) and the text it is written as reached %.3g GiB at t = %.3f s, beyond its %.3g GiB budget: shorten sim.duration_s or "
                "sample less often (output.every_s)",
                static_cast<double>(bytes) / gib, t, static_cast<double>(budget) / gib);
  return text;
}

// `torn_in_free_air`: an undamped body, in a pipe too wide for any segment to touch, was
// driven to a length limit.
std::string describe_failure(const StepResult& r, double t, double dt, bool torn_in_free_air) {
  std::string what = r.outcome == StepResult::Outcome::length_limit
                         ? "a segment was driven to length 0 or 2 l0"
                         : "the contact step did not converge";
  char where[96];
  std::snprintf(where, sizeof where, " at t = %.6f s, even with the smallest step dt = %.3g s", t, dt);
  const std::string why =
      torn_in_free_air
          ? "; the pipe is too wide for any segment to touch, and with body.damping_Ns_per_m = 0 "
            "nothing off the wall dissipates the actuators' work: the free body's motion grows until a "
            "rhombus is pressed flat (a small damper, e.g. 0.1 N s/m, prevents that)"
          : "";
  return what + where + why;
}

}  // namespace

long control_ticks(const SimConfig& sim) {
  return std::max(1L, static_cast<long>(std::ceil(sim.duration_s / sim.control_dt_s - 1e-9)));
}

long sample_every_ticks(const Config& config) {
  return std::max(1L, std::lround(config.output.every_s / config.sim.control_dt_s));  // at most 1e9 (validate)
}

Run simulate(const Model& model, const Config& config, Controller& controller,
             const SimulateOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const int n = model.n;
  const SimConfig& sim = model.sim;
  const StepClock clock(sim);
  const double unit = sim.dt_max_s / std::ldexp(1.0, clock.finest);
  const long ticks_total = control_ticks(sim);
  const long sample_every = sample_every_ticks(config);

  Run run;
  run.ticks.segments = n;
  run.controller_trace_names = controller.trace_names();
  run.ticks.reserve(std::min(ticks_total, 100000L));  // most runs stop at the pipe's end
  Stepper stepper(model);
  BodyState s = options.initial_state ? *options.initial_state : initial_state(model);
  const double stored_at_start_J = stored_energy(model, s).total_J();
  bool head_was_inside = false;
  std::vector<double> force(n, 0.0), mean_N(n, 0.0), mean_T(n, 0.0), shift(n, 0.0), xbar_tick(n);
  std::vector<double> lengths(n);
  for (int k = 0; k < n; ++k) xbar_tick[k] = 0.5 * (s.x[k] + s.x[k + 1]);
  long total_newton = 0;
  WorstStep worst_step;
  // Every way out, a failure included, leaves the diagnostics complete; a run that got to
  // its end fails still if its ledger did not close.
  auto finish = [&]() -> Run {
    const double work = std::abs(run.ledger.actuator_work_J) + std::abs(run.ledger.external_work_J);
    run.ledger_tolerance_J =
        ledger_tolerance_J(work, stored_at_start_J, model.n * model.K * model.l0, run.stats.steps);
    if (run.status == RunStatus::ok && !(std::abs(run.ledger.residual_J()) <= run.ledger_tolerance_J)) {
      run.status = RunStatus::energy_ledger;
      run.reason = describe_open_ledger(run.ledger.residual_J(), run.ledger_tolerance_J, model, worst_step);
    }
    run.stats.newton_iterations = total_newton;
    run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return std::move(run);
  };
  int level = 0;
  double impulse_max = 0.0;
  double next_progress = 1.0;

  for (long tick = 0;; ++tick) {
    const double t = tick * sim.control_dt_s;
    // Control tick: the controller sees the state and the last period's contact forces.
    for (int k = 0; k < n; ++k) {
      double xb = 0.5 * (s.x[k] + s.x[k + 1]);
      shift[k] = xb - xbar_tick[k];
      xbar_tick[k] = xb;
      lengths[k] = s.x[k + 1] - s.x[k];
    }
    if (tick > 0) {
      run.ticks.t.push_back(t);
      run.ticks.com.push_back(com(s.x));
      run.ticks.slip_loss.push_back(run.ledger.slip_loss_J);
      run.ticks.actuator_work.push_back(run.ledger.actuator_work_J);
      run.ticks.mean_normal.insert(run.ticks.mean_normal.end(), mean_N.begin(), mean_N.end());
      run.ticks.force.insert(run.ticks.force.end(), force.begin(), force.end());
      run.ticks.impulse_max.push_back(impulse_max);
      auto trace = controller.trace();
      if (!trace.empty()) run.controller_trace.emplace_back(trace.begin(), trace.end());
    }
    run.t_end = t;
    if (tick % 1024 == 0) {
      // The record and the text it is written as: writing the results must fit too.
      const std::size_t bytes = run.record_bytes() + run.series_text_bytes() + run.trace_text_bytes();
      if (bytes > options.max_record_bytes) {
        run.status = RunStatus::memory_limit;
        run.reason = describe_memory_limit(bytes, options.max_record_bytes, t);
        return finish();
      }
    }
    // Out through the far end (the head leaves), or backward out of the entrance whole (the
    // head back before it, once it has been in: a body may start before the pipe).
    head_was_inside = head_was_inside || s.x[n] >= 0.0;
    const bool out_of_pipe =
        sim.stop_at_pipe_end && (s.x[n] > model.pipe.length() || (head_was_inside && s.x[n] < 0.0));
    const bool last = tick >= ticks_total || out_of_pipe;
    if (options.record_series && (tick % sample_every == 0 || last))  // the final state too
      run.series.push_back(sample(model, s, t, run.ledger, mean_N, mean_T, force));
    if (last) break;
    if (options.progress && t >= next_progress) {
      options.progress(t);
      next_progress += 1.0;
    }

    ControlInput in{t, sim.control_dt_s, s.x, s.v, lengths, mean_N, shift, s.mode};
    controller.tick(in, force);
    std::fill(mean_N.begin(), mean_N.end(), 0.0);
    std::fill(mean_T.begin(), mean_T.end(), 0.0);
    impulse_max = 0.0;

    // Body steps to the next tick, halving on failure and to localise contact events.
    for (long pos = 0; pos < clock.units_per_period();) {
      const double dt = sim.dt_max_s / std::ldexp(1.0, level);
      StepResult r = stepper.step(s, force, dt, level >= clock.event_level);
      if (r.outcome != StepResult::Outcome::accepted) {
        if (level == clock.finest) {
          run.status = r.outcome == StepResult::Outcome::length_limit ? RunStatus::length_limit
                                                                      : RunStatus::solver_failure;
          // Even a fully compressed rhombus (height 2 l0) stays off the narrowest wall.
          const bool torn_in_free_air = r.outcome == StepResult::Outcome::length_limit &&
                                        model.c_damper == 0.0 && model.l0 < model.pipe.narrowest()[1];
          run.reason = describe_failure(r, t + pos * unit, dt, torn_in_free_air);
          return finish();
        }
        ++level;
        ++run.stats.halvings;
        if (r.outcome == StepResult::Outcome::event_rejected) ++run.stats.event_refinements;
        continue;
      }
      add(run.ledger, r.energy);
      EnergyLedger step_ledger;
      add(step_ledger, r.energy);
      if (std::abs(step_ledger.residual_J()) > std::abs(worst_step.residual_J)) {
        const double t_end = t + (pos + clock.units(level)) * unit;
        worst_step = {step_ledger.residual_J(), t_end, nearest_singular_end(model, s)};
      }
      for (int k = 0; k < n; ++k) {
        mean_N[k] += s.N[k] * dt / sim.control_dt_s;
        mean_T[k] += s.T[k] * dt / sim.control_dt_s;
      }
      impulse_max = std::max(impulse_max, r.max_impulse);
      ++run.stats.steps;
      total_newton += r.newton_iterations;
      run.stats.newton_max = std::max(run.stats.newton_max, r.newton_iterations);
      run.stats.active_set_passes += r.active_set_passes;
      run.stats.active_set_max = std::max(run.stats.active_set_max, r.active_set_passes);
      run.stats.worst_complementarity = std::max(run.stats.worst_complementarity, r.complementarity);
      run.stats.min_dt_s = run.stats.steps == 1 ? dt : std::min(run.stats.min_dt_s, dt);
      pos += clock.units(level);
      // Grow back one level at a time, when the position is aligned to the larger step.
      if (level > 0 && pos % clock.units(level - 1) == 0) --level;
    }
    for (double xj : s.x) {
      if (!std::isfinite(xj)) {
        run.status = RunStatus::non_finite;
        run.reason = "non-finite node position at t = " + std::to_string(t) + " s";
        return finish();
      }
    }
  }
  return finish();
}

Run simulate(const Config& config, const SimulateOptions& options) {
  Model model(config);
  auto controller = make_controller(config);
  // A playback with a start state, and a gait follower (from its gait's row 0), start there.
  PlaybackConfig started;
  if (config.controller.type == "playback") started.start = config.controller.playback.start;
  if (config.controller.type == "gait_follower") started.start = gait_follower_start(config);
  if (!started.start.empty() && options.initial_state == nullptr) {
    const BodyState start = playback_start_state(started);
    SimulateOptions from_start = options;
    from_start.initial_state = &start;
    return simulate(model, config, *controller, from_start);
  }
  return simulate(model, config, *controller, options);
}

}  // namespace wormtune
