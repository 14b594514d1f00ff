// A solved gait on a fine time grid, its checks against the body's equations, and its
// open-loop replay in the simulator.
#pragma once

#include <vector>

#include "optim/gait/gait_problem.h"
#include "wormtune/config.h"
#include "wormtune/run.h"
#include "wormtune/stepper.h"

namespace wormtune {

// One instant of the gait: node positions and velocities, segment lengths, actuator and
// per-wall contact forces, contact flags.
struct GaitSample {
  double t;
  std::vector<double> x, v, length, F, N, T;
  std::vector<char> contact;
};

// The gait at `samples` instants t = r T / samples of one period. The profile is the
// spline's; the forces are its exact inverse dynamics: N and T interpolated linearly between
// the collocation points (zero where a segment is free), F likewise (a segment that lands or
// lifts off interpolates towards F + N, the force the free side needs) and then corrected, with the tangential forces, by the least change that satisfies
// the node equations exactly.
std::vector<GaitSample> sample_gait(const GaitProblem& p, const std::vector<double>& z, int samples);

constexpr double kFrictionUseMinNormal_N = 0.01;

struct GaitChecks {
  double speed_mps, stride_m, period_s;
  double peak_force_N, min_force_N, peak_normal_N, min_anchor_normal_N;
  double worst_slip_m;            // largest move of a contact point while it is in contact
  double worst_gap_m;             // largest |gap| in contact, or penetration when free
  double worst_complementarity_Nm;  // largest gap x N
  // Largest |T| / (mu_s N) in contact where N >= kFrictionUseMinNormal_N: a segment that
  // lands or lifts off passes through N = T = 0, where the ratio of two round-offs means
  // nothing; the excess below covers those instants in newtons.
  double worst_friction_use;
  double worst_friction_excess_N;  // largest |T| - mu_s N in contact (<= 0: inside the cone)
  double eom_residual_points_N;   // largest node-equation residual at the collocation points
  double eom_residual_samples_N;  // the same on the fine grid (the correction's round-off)
  double positive_work_per_m_J;   // integral of max(0, -F dh/dt) over a period, per stride
  double net_work_per_m_J;        // integral of -F dh/dt (what the damper takes), per stride
  double force_squared_per_m;     // integral of sum F^2 dt over a period, per stride (N^2 s/m)
};
GaitChecks check_gait(const GaitProblem& p, const std::vector<double>& z, const std::vector<GaitSample>& samples);

// The body's state at sample s: on the trajectory, anchors sticking where they are.
BodyState state_at(const GaitProblem& p, const GaitSample& s);

// The replay's config: `config` (its body must be the problem's; its time step and contact
// rules apply) with controller.type playback, the sampled actuator forces as its table,
// the trajectory's state at t = 0 as its start, and `periods` periods to run. It is what
// replay/config.resolved.yaml holds: 'wormtune simulate' on it replays the gait again.
Config replay_config(const GaitProblem& p, const std::vector<GaitSample>& samples, Config config, int periods);

// The replay: simulate(replay_config(...)), the forces open loop in the full contact model.
Run replay_gait(const GaitProblem& p, const std::vector<GaitSample>& samples, Config config, int periods);

// Largest distance of a replayed node from the optimised trajectory over the first period.
double replay_deviation_m(const GaitProblem& p, const std::vector<double>& z, const Run& run);

// The replay's COM speed over each period (from the ticks).
std::vector<double> speed_per_period(const Run& run, double period_s);

}  // namespace wormtune
