// One period of a no-slip travelling-wave gait of the worm in a pipe of constant radius,
// as a nonlinear program in the project's own types (no solver in sight: ipopt_adapter.h
// hands it to Ipopt).
//
// Route: a reduced form on a C2 profile, not a transcription of the stepper. The decisions
// are the control points c_j^k of a periodic uniform cubic B-spline x_j(t) for every node j
// (K controls per period, c^{k+K} = c^k + stride), the stride, the period, and at each
// collocation point t_p = p T/(C K) (C = points_per_interval per knot interval; every C-th
// point is a knot t_k = k T/K) the actuator forces F and the per-wall contact forces N, T of
// the segments in contact there. The node equations of motion (docs/model.md eq. 3 with the
// damper, the same force terms as stepper.cc's residual, in continuous time) are equality
// constraints at every point, with the spline's exact position, velocity and acceleration:
// exact inverse dynamics of the profile, and the force split that statics leaves open (N against F at an
// anchor, T between adjacent anchors) stays a decision. Why not the stepper's own step as
// defects: with 20..60 knots per period the knot spacing is 17..50 ms, while the body's
// axial mode (node mass 0.1 kg between tan springs of 510..750 N/m at 25..40 mm) has a
// period of some 70..90 ms, so a defect of one implicit-midpoint step that long describes a
// different body and its optimum does not replay; the spline is exact between the knots,
// and the replay samples its inverse dynamics at 1 ms (gait_solution.h).
//
// The contact schedule (ContactSchedule) acts on the spline's control points, and the
// B-spline's convex-hull property makes it hold for all t, not only at the knots:
//  * an anchored segment has its length controls at lc (gap 0) and its midpoint controls
//    constant: its length is exactly lc and its contact point exactly still on the whole
//    interval where its four controls are anchored (zero slip by construction);
//  * a free segment's length controls lie in [max(lmin, lc), lmax]: its length, a convex
//    combination of them, never goes below lc (gap >= 0) nor above lmax;
//  * landing and release are C2 (length, rate and acceleration continuous): no impulses.
// Friction (two linear inequalities, |T| <= f mu_s N) and N >= normal_min hold at every
// point. With the knots alone (C = 1) the friction the dynamics need between them, on the
// replay's 1 ms grid, reached 1.13 mu_s N on the 6-segment gait and 1.22 at 5 Hz: the
// interior points bound it there too (docs/gait.md).
// Redundancy: adjacent anchored segments share a node, so only one midpoint-continuity
// equation is written per block of segments anchored at two successive controls (the
// block's lengths fix the rest); the tail node's first control is fixed at 0 (translation).
//
// Derivatives: the constraint Jacobian is exact and analytic (the segment laws' jets from
// wormtune/segment.h), its sparsity fixed by the schedule. The Lagrangian's Hessian is exact
// too (optim/gait/gait_hessian.h, with the laws' third derivatives): L-BFGS took about 3 to 9 times the
// iterations (docs/gait.md).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "wormtune/model.h"
#include "wormtune/segment.h"

namespace wormtune {

// Which segments touch the wall when. Phase p = 0..s-1 of the period (s segments per
// wave); in phase p segment i (0-based, tail first) is in contact iff (i + p) mod s < a, so
// the anchor block moves one segment toward the tail per phase (the body moves forward).
// Contact is decided per knot interval [t_k, t_{k+1}] by the phase of its middle.
// `overlap` knot intervals before a phase begins its new anchor lands already, so that each
// wave always holds one anchor with N > 0 while the other lands or lifts off (with none, the
// friction of a whole wave passed through zero at each handover and the replay slid).
struct ContactSchedule {
  int n = 12, knots = 60, per_wave = 6, anchors = 1, overlap = 1;
  bool phase_contact(int i, int k) const;  // the phase rule alone
  bool contact_on_interval(int i, int k) const;   // k any integer (periodic)
  // Control k of segment i is anchored iff an interval that needs it (k-2..k+1) is in contact.
  bool anchored_control(int i, int k) const;
  // In contact at the knot t_k with its own forces: on the intervals before and after it.
  // A segment lands and lifts off with N = T = 0: otherwise its friction would pass to the
  // other anchors in a jump at that instant, beyond what they hold (the 6-segment max-speed
  // gait needed 2.2 times mu_s N just after a release that the knots did not see).
  bool contact_at_knot(int i, int k) const { return contact_on_interval(i, k - 1) && contact_on_interval(i, k); }
};

enum class GaitObjective { max_speed, min_positive_work, min_force_squared };

struct GaitSpec {
  ContactSchedule schedule;
  double radius_m = 0.038;
  double length_min_m = 0.010, length_max_m = 0.070;  // bounds on the segment lengths
  double force_min_N = -80.0, force_max_N = 50.0;
  int points_per_interval = 2;     // collocation points per knot interval (1: the knots only)
  double friction_fraction = 1.0;  // anchors use at most this fraction of mu_s N (margin)
  double normal_min_N = 0.0;       // minimum anchor normal force (margin)
  double period_s = 1.0 / 0.95;    // the period, or its start value when free
  bool period_free = false;
  double period_min_s = 0.2, period_max_s = 5.0;
  GaitObjective objective = GaitObjective::max_speed;
  double speed_required_mps = 0;   // > 0: speed = stride / period is constrained to it
};

// Uniform cubic B-spline basis on [t_k, t_{k+1}], u in [0, 1): the weights of controls
// k-1..k+2 in the value, and in its first and second derivative (per h, h^2).
struct SplineBasis {
  double w[4], d1[4], d2[4];
};
SplineBasis spline_basis(double u);

// The objectives' units (their values are of order one in them).
constexpr double kSpeedScale = 0.1;    // m/s: the max-speed objective is -speed / kSpeedScale
constexpr double kForceSqScale = 1e3;  // N^2 s/m

// The contact length: a rhombus whose height is the pipe's diameter.
double contact_length(double l0, double radius_m);

// The node kinematics of the profile at one instant.
struct Kinematics {
  std::vector<double> x, v, a;  // n+1 each
};

// Residuals of the n+1 node equations m a_j - (forces on node j) at one instant, given the
// kinematics, actuator forces F (n) and per-wall N, T (n; zero for free segments). The same
// force terms as the stepper's: positive F lengthens, each wall's T acts on both nodes.
void node_residuals(const Model& model, const SegmentLaw& law, const Kinematics& q, std::span<const double> F,
                    std::span<const double> N, std::span<const double> T, std::span<double> out);

class GaitProblem {
  friend class GaitHessian;

 public:
  GaitProblem(const Model& model, const GaitSpec& spec);

  int variables() const { return n_vars_; }
  int constraints() const { return n_cons_; }
  void bounds(std::span<double> x_lo, std::span<double> x_hi, std::span<double> g_lo, std::span<double> g_hi) const;
  std::vector<double> initial_guess() const;
  // Sets the positive-power slacks of z (min_positive_work only) to max(0, power): a start
  // that satisfies their rows.
  void fill_slacks(std::vector<double>& z) const;
  // Scaling: each variable and constraint multiplied by its scale is of order one
  // (positions and strides in units of l0, forces in units of 10 N).
  std::vector<double> variable_scales() const;
  std::vector<double> constraint_scales() const;
  double objective(std::span<const double> z) const;
  void objective_gradient(std::span<const double> z, std::span<double> grad) const;
  void constraint_values(std::span<const double> z, std::span<double> g) const;
  // The Jacobian's fixed pattern (row, column), and its values in that order.
  const std::vector<int>& jacobian_rows() const { return rows_; }
  const std::vector<int>& jacobian_cols() const { return cols_; }
  void jacobian_values(std::span<const double> z, std::span<double> values) const;

  // The collocation points p = 0..points()-1: in knot interval point_knot(p) at the
  // fraction point_u(p) of it; knot k is point k C.
  int points() const { return spec_.points_per_interval * spec_.schedule.knots; }
  int point_knot(int p) const { return p / spec_.points_per_interval; }
  double point_u(int p) const { return double(p % spec_.points_per_interval) / spec_.points_per_interval; }
  // In contact at point p with its own N, T: at a knot, contact_at_knot; inside an interval,
  // contact on it.
  bool contact_at_point(int i, int p) const;

  // Where things live in z.
  int control(int j, int k) const { return k * (model_.n + 1) + j; }  // 0 <= k < K
  int stride_index() const { return (model_.n + 1) * spec_.schedule.knots; }
  int period_index() const { return stride_index() + 1; }
  int force_index(int p, int i) const { return force_start_[p] + i; }
  int normal_index(int p, int i) const { return contact_slot_[p * model_.n + i]; }  // -1: free there
  int tangential_index(int p, int i) const { return normal_index(p, i) + 1; }
  // The positive part of segment i's actuator power at power point q (min_positive_work
  // only): a variable w >= 0 with w >= -F dh/dt, so that the objective sum w is smooth and,
  // at the optimum, the positive work itself. Points q = 2p are the collocation points,
  // q = 2p + 1 the midpoints between them (F linear there): the knots alone let the
  // optimiser hide positive power between them (0.75 J/m at the knots, 33 J/m on a 1 ms grid).
  int power_index(int q, int i) const { return power_start_ + q * model_.n + i; }

  // Appends (variable, coefficient) of d times node j's control k (k periodic: the control,
  // and the stride past a wrap) to `out`.
  void control_terms(int j, int k, double d, std::vector<std::pair<int, double>>& out) const;

  // Node positions, velocities, accelerations at time t in [0, T) (any t, from the spline).
  Kinematics kinematics(std::span<const double> z, double t) const;
  // The same at collocation point p.
  Kinematics point_kinematics(std::span<const double> z, int p) const;

  const Model& model() const { return model_; }
  const GaitSpec& spec() const { return spec_; }
  double lc() const { return lc_; }
  // Rows of each constraint family, for reports.
  int eom_rows() const { return eom_rows_; }

 private:
  // Calls add(row, column, value) for every Jacobian term, the same calls at every z.
  template <class Sink>
  void jacobian(std::span<const double> z, Sink&& add) const;
  double objective_value_and_gradient(std::span<const double> z, std::span<double> grad) const;
  // At u in [0, 1] of knot interval k, from its controls k-1..k+2.
  Kinematics spline_kinematics(std::span<const double> z, int k, double u) const;
  // The per-wall N and T of every segment at collocation point p (zero where it is free).
  void point_contact_forces(std::span<const double> z, int p, std::vector<double>& N, std::vector<double>& T) const;
  // Segment i's actuator power -F h'(l) ldot at power point q, and its derivatives; a
  // point's weights of controls k-1..k+2 in l and in ldot (per h), and of the forces at
  // collocation points p0, p1.
  struct Power {
    double p, dF, dl, dldot, ldot;
  };
  struct PowerPoint {
    int k;
    double wx[4], wv[4];
    int p0, p1;
    double f0, f1;
  };
  PowerPoint power_point(int q) const;
  Power power_at(std::span<const double> z, int q, int i) const;
  double control_value(std::span<const double> z, int j, int k) const;  // k periodic
  // Adds d(value)/d(control j at k) for a periodic k: the control and, past a wrap, stride.
  template <class Sink>
  void add_control(Sink& add, int row, int j, int k, double d) const;

  const Model& model_;
  GaitSpec spec_;
  SegmentLaw law_;
  double lc_;
  int n_vars_ = 0, n_cons_ = 0, eom_rows_ = 0;
  std::vector<int> force_start_, contact_slot_;
  // Linear rows: anchored lengths, midpoint continuity, free length bounds.
  struct LinearRow {
    std::vector<std::pair<int, int>> terms;  // (node, control k) pairs with coefficients below
    std::vector<double> coef;
    double lo, hi;
  };
  std::vector<LinearRow> linear_;
  int friction_start_ = 0, speed_row_ = -1, power_start_ = -1, power_row_ = -1;
  bool positive_work() const { return spec_.objective == GaitObjective::min_positive_work; }
  std::vector<std::pair<int, int>> friction_;  // (point, segment) of each friction row pair
  std::vector<int> rows_, cols_;
  std::vector<int> call_slot_;  // the Jacobian entry each call of jacobian() adds to
};

}  // namespace wormtune
