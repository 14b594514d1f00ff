// What a simulation run produces: status, energy ledger, solver statistics, and the
// traces the metrics and the output files are made from.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "wormtune/contact_state.h"

namespace wormtune {

enum class RunStatus {
  ok,                 // ran to the end (duration, or head left the pipe)
  solver_failure,     // a step did not converge even at dt_min
  length_limit,       // a segment was forced to length 0 or 2 l0
  non_finite,         // a NaN or infinity appeared in the state
  energy_ledger,      // the energy ledger did not close (ledger_tolerance_J)
  memory_limit,       // the run's record outgrew its budget (SimulateOptions::max_record_bytes)
};

// The ledger's closing tolerance, relative to the energies of the run.
constexpr double kLedgerTolerance = 1e-8;

// The largest energy residual a run may end with: kLedgerTolerance of the larger of the work
// done on the body and the energy it stored at the start, plus round-off, which a body
// doing no work still makes: 16 ulps of its springs' energy scale n K l0 times the square
// root of the steps (round-off adds up like a random walk).
double ledger_tolerance_J(double work_J, double stored_at_start_J, double springs_scale_J, long steps);

const char* to_string(RunStatus s);

// Energy terms accumulated over the run, each exactly computable from the discrete
// scheme, so that actuator work = stored change + all losses closes to round-off.
struct EnergyLedger {
  double actuator_work_J = 0;        // sum -F dh
  double external_work_J = 0;        // work of external node forces (loads), if any
  double spring_change_J = 0;        // change of sum U(l)
  double torsion_change_J = 0;       // change of sum k theta^2 / 2
  double kinetic_change_J = 0;       // change of sum m v^2 / 2
  double slip_loss_J = 0;            // work against friction, eq. 4 (>= 0)
  double impact_loss_J = 0;          // inelastic impacts of new contacts (>= 0)
  double damper_loss_J = 0;          // viscous damper (>= 0)
  double numerical_dissipation_J = 0;  // what the scheme itself dissipates (>= 0)
  // Not a term of the balance: each actuator's work summed over the steps where it was
  // positive, what a motor that cannot recover energy must supply (>= actuator_work_J).
  double actuator_positive_work_J = 0;

  double stored_change_J() const { return spring_change_J + torsion_change_J + kinetic_change_J; }
  double residual_J() const {
    return actuator_work_J + external_work_J - stored_change_J() - slip_loss_J - impact_loss_J - damper_loss_J -
           numerical_dissipation_J;
  }
};

struct SolverStats {
  long steps = 0;                    // accepted body steps
  long halvings = 0;                 // steps rejected and retried at half the size
  long event_refinements = 0;        // of those, rejected to localise a contact event
  long newton_iterations = 0;        // over accepted steps
  int newton_max = 0;                // most Newton iterations in one accepted step
  long active_set_passes = 0;        // over accepted steps (1 when no mode changed)
  int active_set_max = 0;            // most active-set passes in one accepted step
  double worst_complementarity = 0;  // max over steps of the complementarity residual
  double min_dt_s = 0;               // smallest accepted step
};

// One row per control tick: what the metrics need.
struct TickTrace {
  int segments = 0;
  std::vector<double> t;             // tick time
  std::vector<double> com;           // centre of mass
  std::vector<double> slip_loss;     // cumulative slip loss
  std::vector<double> actuator_work; // cumulative actuator work
  std::vector<double> mean_normal;   // [tick * n + i] per-wall N averaged over the period
  std::vector<double> force;         // [tick * n + i] actuator force held over the period
  std::vector<double> impulse_max;   // largest normal impulse of one step in the period

  // Room for `ticks` ticks: growing these as the run goes copied them into fresh pages over
  // and over, about a tenth of a paper trial's time.
  void reserve(long ticks) {
    for (auto* v : {&t, &com, &slip_loss, &actuator_work, &impulse_max}) v->reserve(ticks);
    mean_normal.reserve(ticks * segments);
    force.reserve(ticks * segments);
  }
};

// Time-series sample at the output interval (forces are control-period means).
struct Sample {
  double t = 0, com = 0;
  double kinetic_J = 0, spring_J = 0, torsion_J = 0;  // stored energies at t
  EnergyLedger ledger;                                 // every ledger term, from t = 0 to t
  std::vector<double> x, length, normal, tangential, force;
  std::vector<ContactState> state;
};

struct Run {
  RunStatus status = RunStatus::ok;
  std::string reason;                // human-readable cause when status != ok
  double t_end = 0;
  EnergyLedger ledger;
  double ledger_tolerance_J = 0;     // what |ledger.residual_J()| must not exceed
  SolverStats stats;
  TickTrace ticks;
  std::vector<Sample> series;
  std::vector<std::vector<double>> controller_trace;  // per tick, e.g. SHC activations
  std::vector<std::string> controller_trace_names;    // one per value of a tick's trace
  double wall_time_s = 0;

  // About how many bytes the record above holds: it grows with the simulated time.
  std::size_t record_bytes() const;
  // At most how many bytes series.csv and controller_trace.csv take as text: lib/io renders
  // each whole before it writes it, so the memory guard counts them with the record.
  std::size_t series_text_bytes() const;
  std::size_t trace_text_bytes() const;
};

}  // namespace wormtune
