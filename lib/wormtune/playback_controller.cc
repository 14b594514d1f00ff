#include "wormtune/playback_controller.h"

#include <cmath>
#include <stdexcept>

namespace wormtune {

PlaybackController::PlaybackController(double period_s, std::vector<std::vector<double>> rows)
    : period_(period_s), rows_(std::move(rows)) {
  if (!(period_s > 0) || rows_.empty()) throw std::invalid_argument("playback: needs a positive period and a row");
}

void PlaybackController::tick(const ControlInput& in, std::span<double> force_N) {
  const double rows = static_cast<double>(rows_.size());
  const double s = std::fmod(in.t / period_, 1.0) * rows;
  const std::size_t r = static_cast<std::size_t>(std::floor(s)) % rows_.size();
  const std::size_t next = (r + 1) % rows_.size();
  const double u = s - std::floor(s);
  for (std::size_t i = 0; i < force_N.size(); ++i) force_N[i] = (1.0 - u) * rows_[r][i] + u * rows_[next][i];
}

}  // namespace wormtune
