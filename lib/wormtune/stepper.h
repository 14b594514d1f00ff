// One body step with exact Coulomb contact.
//
// Scheme: the energy-consistent implicit midpoint ("discrete gradient") step
//   q1 = q0 + dt (v0 + v1)/2,   M (v1 - v0)/dt = f_d(q0, q1) + contact forces,
// where each smooth force is the secant of its potential over the step, so that
// force x displacement is exactly the potential's change: the smooth part of the scheme
// neither adds nor removes energy (backward Euler would dissipate a large share of the
// actuator work). Contact is enforced on positions at the end of the step: every wall
// contact has gap g(q1) = 0 with N >= 0; a sticking contact point is held exactly at its
// anchor (zero creep); a sliding one carries T = -mu_k N sign(slip). After the step the
// velocities of the constrained directions are projected to zero in the kinetic-energy
// metric: that makes impacts inelastic and removes the midpoint rule's reflected velocity.
// The projection loss is the only energy the scheme removes on its own; it is booked as
// impact loss where a contact is new and as numerical dissipation elsewhere.
//
// The contact modes are found by an active-set iteration around a Newton solve of the
// smooth system for fixed modes. Unknowns are ordered along the body (x0, x1, N0, T0, x2,
// ...), so the Newton matrix is banded (6 below, 6 above) and a solve costs O(n).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "wormtune/banded.h"
#include "wormtune/contact_state.h"
#include "wormtune/model.h"
#include "wormtune/segment.h"

namespace wormtune {

// Everything a step mutates.
struct BodyState {
  std::vector<double> x, v;          // node positions and velocities, n+1
  std::vector<ContactState> mode;    // contact state of each segment, n
  std::vector<double> anchor;        // where each sticking contact point is held, n
  std::vector<double> N, T;          // per-wall normal and tangential force of the last step, n
};

BodyState initial_state(const Model& model);

// The energy each term of the ledger gained over one step.
struct StepEnergy {
  double actuator_work = 0, external_work = 0, spring = 0, torsion = 0, kinetic = 0;
  double slip = 0, impact = 0, damper = 0, numerical = 0;
  double actuator_positive_work = 0;  // each actuator's work where it is positive (not a ledger term)
};

struct StepResult {
  enum class Outcome { accepted, not_converged, length_limit, event_rejected };
  Outcome outcome = Outcome::not_converged;
  bool event = false;                // the contact modes changed in this step
  int newton_iterations = 0;
  int active_set_passes = 0;
  double complementarity = 0;        // worst complementarity residual at the end of the step
  double max_impulse = 0;            // largest per-wall normal impulse N dt
  StepEnergy energy;
};

// Preallocated scratch for one stepper; one per thread.
class Stepper {
 public:
  explicit Stepper(const Model& model);

  // Advances `s` by dt under the held actuator forces (n) and optional external axial forces
  // on the nodes (n+1, e.g. a payload; empty for none) if the step converges; on failure `s`
  // is unchanged. With accept_events false, a step in which the contact modes change is not
  // taken either (event_rejected), so that the caller can localise the event.
  StepResult step(BodyState& s, std::span<const double> force, double dt, bool accept_events = true,
                  std::span<const double> external = {});

  static constexpr double complementarity_tolerance = 1e-9;

  // The segments' values at the end of the last accepted step (U, h, phi) against their
  // evaluation afresh at its positions: the largest difference relative to each law's
  // scale (K l0, l0, 1), and how many segments took them from the last Newton iterate's
  // Taylor series. For tests.
  struct EndValuesCheck {
    double worst = 0;
    int carried = 0;
  };
  EndValuesCheck end_values_check() const;

  // Largest relative difference between the Newton Jacobian and central finite differences
  // of the residual, at the displacements u (and forces N, T) for the modes of `s`. For tests.
  double jacobian_mismatch(const BodyState& s, std::span<const double> force, double dt,
                           std::span<const double> u, std::span<const double> N, std::span<const double> T);
  // Largest relative difference between the second-order term of Chebyshev's correction,
  // (1/2) F''[d, d], and second central differences of the residual along d, where d is the
  // Newton step at the iterate (u, N, T) scaled to size_m in the displacements. For tests.
  double second_order_mismatch(const BodyState& s, std::span<const double> force, double dt,
                               std::span<const double> u, std::span<const double> N, std::span<const double> T,
                               double size_m);

 private:
  void begin(const BodyState& s, double dt);
  void load_iterate(std::span<const double> u, std::span<const double> N, std::span<const double> T);
  double& unknown(int idx);
  void select_newton_unknowns();
  bool newton(const BodyState& s0, std::span<const double> force, double dt, StepResult& r);
  struct Sizes {
    double x = 0, f = 0;
  };
  Sizes sizes(std::span<const double> d) const;
  void assemble(const BodyState& s0, std::span<const double> force, double dt, bool jacobian);
  void second_order(std::span<const double> d, std::span<const double> force, double dt, std::span<double> out);
  std::span<const double> external_;  // the current step's external node forces, or empty
  bool update_modes(double dt);
  void change_mode(int k, ContactState next);
  void arrest_stopped_slips(double dt);
  double project_velocities(std::span<const char> constrained);
  double complementarity() const;

  const Model& model_;
  SegmentLaw law_;
  int n_;
  BandedMatrix<6, 6> jac_, proj_;  // the band of the unknown ordering (stepper.cc)
  double length1(int k) const { return start_[k].l + (u_[k + 1] - u_[k]); }
  double xbar1(int k) const { return start_[k].xbar + 0.5 * (u_[k] + u_[k + 1]); }
  double gap1(int k) const { return 2.0 * model_.pipe.radius(xbar1(k)) - law_.height(length1(k)); }

  // Trial end-of-step values; the unknowns are the displacements u = x1 - x0, which keeps
  // full relative precision however small the step.
  std::vector<double> u_, v1_, N_, T_;
  std::vector<ContactState> mode_;
  std::vector<double> anchor_;
  std::vector<char> fresh_;          // contact is new this step (was free at its start)
  std::vector<int> tries_;           // modes tried for a new contact in this step
  struct Proposal {                  // a mode change update_modes considers
    int segment, rank;
    double severity;
    ContactState next;
  };
  std::vector<Proposal> proposals_;
  std::vector<char> mask_;           // contacts a velocity projection constrains
  std::vector<char> active_;         // unknowns of the system being solved, 3n+1
  std::vector<double> residual_, delta_;
  // A segment at one state: length, contact point, spring energy, height, link angle, pipe
  // radius and slope there, friction-cone factor sqrt(1 + r'^2).
  struct SegmentAt {
    double l, xbar, U, h, phi, r, slope, cone;
  };
  SegmentAt segment_at(double l, double xbar, const SegmentLaw::Jets& law) const;
  SegmentLaw::Jets laws_at_end(int k, double l) const;
  bool carries_to_end(int k, double l) const;
  // At the start of the step, and at the committed end (a memo: the next step starts from
  // it when it is given the state this one left, which gives the same values).
  std::vector<SegmentAt> start_, end_;
  std::vector<double> x1_;              // the committed end positions
  std::vector<double> end_x_;           // the positions end_ belongs to (the last commit)
  std::vector<double> vb0s_;            // contact point velocities at the start
  // Of the current iterate: length, the segment laws there, the wall under the contact
  // point, and the joint angles at mid-step (n+1).
  std::vector<double> l1s_;
  std::vector<SegmentLaw::Jets> jets1_;
  std::vector<Jet> wall1_;
  std::vector<double> theta_mid_;
  // The secants at the iterate (of the spring energy, height and link angle over the
  // length, of the radius over the contact point), and the joint angles' derivatives along
  // a correction (n+1).
  struct Secants {
    Secant S, H, P, R;
  };
  std::vector<Secants> secants1_;
  std::vector<double> theta1_, theta2_;
  std::vector<double> free_gap1_;  // the free segments' gaps, from update_modes' last pass
};

}  // namespace wormtune
