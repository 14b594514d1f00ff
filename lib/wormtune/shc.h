// The stable heteroclinic channel (SHC) network of eqs. 7-9: a Lotka-Volterra ring whose
// activity dwells near one saddle after another, noise deciding when it leaves.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/rng.h"

namespace wormtune {

// The connection matrix C of eq. 8 (rho = alpha C), circulant: C(i, (i+d) mod n) = c_d.
// Throws std::invalid_argument unless n / waves is an integer L >= 4.
Eigen::MatrixXd shc_connection_matrix(int n, int waves, double gamma, double zeta);

// Euler-Maruyama integration of eq. 7 for n nodes carrying `waves` waves.
class ShcNetwork {
 public:
  // Starts at the saddle of the head-most node of each wave (see initial_state in shc.cc).
  ShcNetwork(int n, int waves, const ShcConfig& config, std::uint64_t seed);

  // One step: a += a (alpha - rho a) dt + eta_i sqrt(dt) N(0,1), then a clamped to [0, 1].
  // eta has n entries. Draws n normals whatever eta is, so the stream stays aligned.
  void step(double dt, std::span<const double> eta);

  int size() const { return n_; }
  int waves() const { return waves_; }
  std::span<const double> activation() const { return a_; }
  bool active(int i) const { return a_[static_cast<std::size_t>(i)] > threshold_; }
  double threshold() const { return threshold_; }
  const Eigen::MatrixXd& rho() const { return rho_; }

 private:
  int n_;
  int waves_;
  double alpha_;
  double threshold_;
  Eigen::MatrixXd rho_;
  std::vector<double> a_;
  std::vector<double> next_;  // scratch for step, so that step never allocates
  Rng rng_;
};

// Dwell statistics of an SHC run, recorded on line from the active flags at each step.
// Onset: a node turns active; its dwell ends when it turns inactive. The intervals are
// measured between successive onsets of consecutive nodes (i+1 then i, the travel
// direction) and of the same node (one cycle).
class ShcTimer {
 public:
  // Takes the nodes active at the start as already active: they make no onset.
  explicit ShcTimer(const ShcNetwork& net);

  // Feeds the state after the step that ended at time t. Durations ending before
  // `from_s` are not recorded (a transient), but their onsets still count as references.
  void observe(double t, const ShcNetwork& net, double from_s = 0.0);

  double mean_above_s() const { return mean(above_); }
  double mean_interval_s() const { return mean(interval_); }
  double mean_cycle_s() const { return mean(cycle_); }
  const std::vector<double>& above_s() const { return above_; }
  const std::vector<double>& intervals_s() const { return interval_; }
  const std::vector<double>& cycles_s() const { return cycle_; }

 private:
  static double mean(const std::vector<double>& v);

  int n_;
  std::vector<char> was_active_;
  std::vector<double> onset_;  // last onset time per node, NaN if none yet
  std::vector<double> above_;
  std::vector<double> interval_;
  std::vector<double> cycle_;
};

}  // namespace wormtune
