#include "wormtune/sine_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wormtune {

void SineController::tick(const ControlInput& in, std::span<double> force_N) {
  const double ramp = c_.ramp_s > 0 ? std::min(1.0, in.t / c_.ramp_s) : 1.0;
  const double amplitude = ramp * c_.amplitude_N;
  const double offset = c_.ramp_offset ? ramp * c_.offset_N : c_.offset_N;
  for (int k = 0; k < n_; ++k) {
    const int i = k + 1;  // the paper's 1-based segment index
    const double phase = 2.0 * std::numbers::pi * (c_.frequency_Hz * in.t + c_.waves * i / n_);
    force_N[k] = std::min(c_.clip_N, amplitude * std::sin(phase) + offset);
  }
}

}  // namespace wormtune
