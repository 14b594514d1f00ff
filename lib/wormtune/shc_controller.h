// Controllers B and C (docs/model.md section 4): an SHC network (eqs. 7-9) times the gait, and
// each segment's actuator force follows one of two modes. A segment whose SHC node is
// active anchors (eqs. 10-13): it presses against the wall, harder while it slips, and
// regulates its normal force when it does not. Every other segment progresses (eqs.
// 14-15): it integrates its neighbours' activities, retracting just behind an anchor (it
// anchors next) and extending just ahead of one (it has handed over). C adds contact
// feedback to the SHC noise (eq. 16), so that a segment pressing on the wall ends the
// current dwell early and takes over as anchor.
#pragma once

#include <span>
#include <vector>

#include "wormtune/controller.h"
#include "wormtune/segment.h"
#include "wormtune/shc.h"

namespace wormtune {

// Eqs. 10-15: the actuator forces from the SHC activations, one control tick at a time.
// Kept apart from the network so that its mode logic can be driven by any activations.
class AnchorProgressLaw {
 public:
  // Reads the anchor, limits and progress parameters and shc.threshold (a node is active
  // above it); l0 and K give the segment law that J of eq. 15 needs.
  AnchorProgressLaw(const ControllerConfig& config, int segments, double l0, double K);

  // One tick: `a` holds the activations after this tick's SHC step, `fbar` the rate of
  // eq. 14 (1/s). Every force starts at 0 N and every segment in progress mode.
  void update(std::span<const double> a, double fbar, const ControlInput& in);

  std::span<const double> force() const { return F_; }
  bool anchoring(int k) const { return anchoring_[static_cast<std::size_t>(k)] != 0; }
  // The onset decrement G of segment k (0-based from the tail), eq. 11.
  double onset_decrement(int k) const { return G_[static_cast<std::size_t>(k)]; }

 private:
  double anchor_rate(int k, const ControlInput& in) const;                                  // eq. 12
  double progress_rate(int k, std::span<const double> a, std::span<const double> l) const;  // eq. 14
  double jacobian_ratio(int posterior, int anterior, std::span<const double> l) const;     // eq. 15
  enum class Change { integrated, jump };  // eqs. 12 and 14, or the G jumps of eqs. 11 and 13
  double limited(double from, double to, Change change) const;
  int wrap(int k) const { return (k % n_ + n_) % n_; }

  // Parameters, fixed at construction.
  const AnchorConfig anchor_;
  const ForceLimitConfig limits_;
  const ProgressConfig progress_;
  const double threshold_;
  const SegmentLaw segment_;
  const int n_;
  const std::vector<double> G_;

  // State.
  std::vector<double> F_;          // force held since the last tick
  std::vector<double> F_onset_;    // eq. 13's "F at onset" of the current anchor
  std::vector<char> anchoring_;    // mode: 1 anchor, 0 progress
};

// The fbar of eq. 14, measured on line from the onsets of the SHC nodes. "dwell": the
// inverse of the mean interval between the onset of a node's predecessor (its anterior
// neighbour) and its own, i.e. how long the wave dwelt at each node; "cycle": the inverse
// of the mean interval between two onsets of the same node. Each node keeps its latest
// interval (a prior until it has one), and the mean is over the nodes, so fbar follows a
// change of the gait within a cycle.
class ProgressRate {
 public:
  ProgressRate(const ProgressConfig& config, int nodes, int waves);
  void onset(int node, double t);
  double fbar() const;

 private:
  const bool per_cycle_;
  const double scale_;
  const int n_;
  std::vector<double> last_onset_;  // NaN until the node's first onset
  std::vector<double> interval_;    // latest measured interval per node, or the prior
};

enum class NoiseFeedback {
  none,          // B: eta = eps
  normal_force,  // C: eta = eps + kappa N^p, eq. 16
};

class ShcController : public Controller {
 public:
  // The network has one node per segment and carries controller.shc.waves waves.
  ShcController(const Config& config, NoiseFeedback feedback);
  void tick(const ControlInput& in, std::span<double> force_N) override;
  // Per tick, 3n values: the activations a_1..a_n (after the tick's SHC step), the modes
  // (1 anchor, 0 progress) and the noise magnitudes eta_1..eta_n used in that step.
  std::span<const double> trace() const override { return trace_; }
  std::vector<std::string> trace_names() const override;  // a1.., anchor1.., eta1..

  const ShcNetwork& network() const { return network_; }
  const AnchorProgressLaw& law() const { return law_; }
  std::span<const double> noise() const { return eta_; }

 private:
  void update_noise(std::span<const double> mean_normal_N);  // eq. 16
  void record_trace();

  const NoiseFeedback feedback_;
  const FeedbackConfig gains_;
  const double eps_;
  const int n_;

  ShcNetwork network_;
  ProgressRate rate_;
  AnchorProgressLaw law_;
  std::vector<double> eta_;
  std::vector<double> trace_;
};

}  // namespace wormtune
