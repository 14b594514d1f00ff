// The run's metrics (docs/model.md section 5): speeds, energy ledger, frictional cost of
// transport (eqs. 17-19), contact forces and solver diagnostics, computed once from a
// Run's per-tick trace. Every field becomes a key of summary.json under the same name.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/model.h"
#include "wormtune/run.h"

namespace wormtune {

// A real-valued metric is null (std::nullopt) when it cannot be computed (too few ticks,
// no progress, no narrowing) or would not be finite; it is never NaN or infinite.
// "Post-ramp" ticks are those with t >= controller.sine.ramp_s (all ticks if the run ends
// before the ramp does). "In the narrowing" means the COM lies in one of Pipe::features(),
// where the pipe is narrower than at its entrance (a widening counts as straight).
struct Summary {
  std::string controller;                          // config.controller.type
  int segments = 0;                                // n
  double sim_time_s = 0;                           // simulated time, Run::t_end
  std::optional<double> distance_m;                // COM travel, last tick minus first

  // Least-squares slopes of COM over time, on the post-ramp ticks.
  std::optional<double> speed_mps;                 // all of them
  std::optional<double> speed_straight_mps;        // those with the COM outside any narrowing
  std::optional<double> speed_narrowing_mps;       // those with the COM inside one

  // The energy ledger over the whole run.
  std::optional<double> slip_loss_J;
  std::optional<double> impact_loss_J;
  std::optional<double> numerical_dissipation_J;
  std::optional<double> actuator_work_J;
  std::optional<double> actuator_positive_work_J;  // summed where each actuator's power > 0
  std::optional<double> stored_energy_change_J;
  std::optional<double> energy_residual_J;         // work minus stored change minus losses
  std::optional<double> energy_tolerance_J;        // what |energy_residual_J| must not exceed (Run)
  std::optional<double> damper_loss_J;

  // Frictional cost of transport, J/(kg m), M = (n+1) m.
  std::optional<double> cot_steady_J_per_kg_m;     // eq. 17 over the post-ramp straight ticks
  std::optional<double> cot_max_J_per_kg_m;        // eq. 17, largest over 1 s windows
  std::optional<double> cot_worst_case_estimate;   // eq. 18
  std::optional<double> cot_nonanchoring_estimate; // eq. 19

  // Contact forces: per-wall normal forces are control-period means.
  std::optional<double> mean_normal_force_N;       // mean of the nonzero ones
  std::optional<double> max_normal_force_N;
  std::optional<double> max_impact_impulse_Ns;     // largest normal impulse of one step
  // Whether the COM got past the last narrowing; null for a pipe without one.
  std::optional<bool> passed_narrowing;
  // Where the pipe is narrower than at its entrance: [start, end] in m (Pipe::features).
  std::vector<std::array<double, 2>> narrowings_m;

  std::string status;                              // to_string(Run::status)
  std::string reason;                              // why, when status is not "ok"
  long steps = 0;                                  // accepted body steps
  double wall_time_s = 0;

  // Solver diagnostics (SolverStats).
  long halvings = 0;
  long event_refinements = 0;
  std::optional<double> newton_iterations_mean;    // per accepted step
  int newton_iterations_max = 0;
  std::optional<double> active_set_passes_mean;   // per accepted step
  int active_set_max = 0;
  std::optional<double> worst_complementarity;
  std::optional<double> min_dt_s;                  // null without an accepted step
};

Summary summarize(const Model& model, const Config& config, const Run& run);

}  // namespace wormtune
