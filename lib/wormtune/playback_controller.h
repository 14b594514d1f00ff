// A controller that plays back a periodic table of actuator forces, open loop: row r holds
// the n forces at t = r period / rows, linearly interpolated in between and repeated every
// period. It replays optimised gaits (wormtune gait) in the full contact model.
#pragma once

#include <vector>

#include "wormtune/controller.h"

namespace wormtune {

class PlaybackController : public Controller {
 public:
  // `rows` has one vector of n forces per sample; at least one row.
  PlaybackController(double period_s, std::vector<std::vector<double>> rows);
  void tick(const ControlInput& in, std::span<double> force_N) override;

 private:
  double period_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace wormtune
