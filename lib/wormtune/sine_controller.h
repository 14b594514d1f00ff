// Controller A: the clipped sine of eq. 6,
//   F_i(t) = min(Fclip, A sin(2 pi (f t + w i/n)) + b),
// with the amplitude (and optionally the offset) ramped up linearly over ramp_s. The phase
// grows with i, so the wave runs toward the tail and the body moves forward; negative w
// reverses it.
#pragma once

#include "wormtune/controller.h"

namespace wormtune {

class SineController : public Controller {
 public:
  SineController(const SineConfig& config, int segments) : c_(config), n_(segments) {}
  void tick(const ControlInput& in, std::span<double> force_N) override;

 private:
  SineConfig c_;
  int n_;
};

}  // namespace wormtune
