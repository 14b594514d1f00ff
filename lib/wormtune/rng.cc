#include "wormtune/rng.h"

#include <cmath>

namespace wormtune {

Rng::Rng(std::uint64_t seed, std::uint64_t stream) : gen_(seed, stream) {}

double Rng::uniform() {
  // High word first, so the order of the two draws is fixed by the code, not the compiler.
  const std::uint64_t hi = next_u32();
  const std::uint64_t lo = next_u32();
  const std::uint64_t bits53 = ((hi << 32) | lo) >> 11;
  return static_cast<double>(bits53) * 0x1.0p-53;
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {  // a point uniform in the unit disc, origin excluded (accepted with p = pi/4)
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * factor;
  has_spare_ = true;
  return u * factor;
}

}  // namespace wormtune
