// The paper's clipped sine (eq. 6) on 0-based segment k, with the amplitude ramp of
// SineConfig, written out independently of SineController: tests compare the controller
// with it, and drive mirrored patterns with the same values bit for bit.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wormtune/config.h"

namespace wormtune {

inline double paper_sine(const SineConfig& c, int n, double t, int k) {
  const double ramp = c.ramp_s > 0.0 ? std::min(1.0, t / c.ramp_s) : 1.0;
  const double offset = c.ramp_offset ? ramp * c.offset_N : c.offset_N;
  const double phase = 2.0 * std::numbers::pi * (c.frequency_Hz * t + c.waves * (k + 1) / n);
  return std::min(c.clip_N, ramp * c.amplitude_N * std::sin(phase) + offset);
}

}  // namespace wormtune
