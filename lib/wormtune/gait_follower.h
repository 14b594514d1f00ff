// Controller D: a closed-loop follower of a no-slip gait that `wormtune gait` computed
// (controller.gait_follower; docs/follower.md). One clock runs through the gait's period and
// every segment follows its own column of the gait at that phase:
//   * free, it tracks the gait's length with the gait's force as feedforward (corrected for
//     the spring at the mapped length) and feedback on length and rate;
//   * its anchor starts when it touches the wall (sensed normal force or contact), early or
//     late: a late segment keeps shortening to find the wall and the clock waits for it
//     (so its anterior neighbour, the anchor it takes over from, does not lift off first);
//   * its length profile is mapped between the contact length it sensed at its last
//     touch-down (on the way down: its anterior neighbours', who landed just ahead) and the
//     gait's longest length, so the stride shrinks or grows with the pipe;
//   * anchored, its normal force is regulated to what the gait's traction needs with a
//     friction margin (never below the gait's own), and slip presses it harder; an anchor
//     on a wall whose slope (from its and its neighbour's touch-downs) is steep against the
//     friction cone only keeps contact;
//   * the free lengths between two anchors are corrected to sum to the anchors' distance
//     (closure), so that no reference pulls on an anchor it cannot move.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "wormtune/controller.h"
#include "wormtune/segment.h"

namespace wormtune {

class GaitFollower : public Controller {
 public:
  enum class Mode { free = 0, anchored = 1, searching = 2 };

  explicit GaitFollower(const Config& config);
  void tick(const ControlInput& in, std::span<double> force_N) override;
  // Per tick, 2n + 1 values: the gait phase in [0, 1), each segment's mode (0 free, 1
  // anchored, 2 searching for the wall) and its reference length (m).
  std::span<const double> trace() const override { return trace_; }
  std::vector<std::string> trace_names() const override;

  Mode mode(int k) const { return mode_[static_cast<std::size_t>(k)]; }
  double phase() const { return phase_; }
  double contact_length(int k) const { return sensed_lc_[static_cast<std::size_t>(k)]; }
  double wall_slope(int k) const;  // dr/dx where segment k last touched down, as D estimates it
  // The contact length segment k is expected to land at, the body's nodes at x.
  double predicted_contact(int k, std::span<const double> x) const;

 private:
  // Where segment k is in its cycle at phase p: [lift-off, peak) rising, [peak, landing)
  // approaching, [landing, lift-off) on the wall.
  bool rising(int k, double p) const;
  bool approaching(int k, double p) const;
  double column(const std::vector<std::vector<double>>& table, int k, double p) const;  // linear in p
  double slope(int k, double p) const;  // dL/dphase of the gait's length
  double static_force(double l) const;  // the force that holds a free segment at l: S h / l
  void touch_down(int k, const ControlInput& in);
  double radius(double lc) const;  // the pipe's radius where a segment touches at length lc
  double slope_between(double x0, double lc0, double x1, double lc1) const;
  void sense(const ControlInput& in);
  void references(const ControlInput& in, double rate);
  void close_chains(std::span<const double> length);

  const GaitFollowerConfig c_;
  const ForceLimitConfig limits_;
  const SegmentLaw law_;
  const int n_;
  const double rows_;
  std::vector<double> landing_, liftoff_, peak_;  // phases per segment
  std::vector<double> lmax_, lc_;                 // the gait's longest and contact lengths

  double phase_ = 0;
  std::vector<Mode> mode_;
  std::vector<char> gave_up_;      // searched this landing in vain: free until lift-off
  std::vector<double> sensed_lc_;  // contact length sensed at the last touch-down
  std::vector<double> touch_x_, touch_t_;  // where and when
  std::vector<double> previous_x_, previous_t_, previous_lc_;  // the touch-down before
  std::vector<double> search_m_, expected_m_, waited_s_;  // a late segment's search
  std::vector<double> correction_N_;  // an anchor's force beyond its feedforward
  std::vector<double> ref_, ref_rate_, floor_;
  std::vector<double> trace_;
};

}  // namespace wormtune
