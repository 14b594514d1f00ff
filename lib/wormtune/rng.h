// A seeded, portable random stream: the same numbers with any compiler and standard
// library. The integers come from pcg32 (O'Neill's PCG, a fully specified algorithm);
// uniform and normal variates are made here, never by <random>'s distributions, whose
// algorithms the standard leaves to the library.
#pragma once

#include <cstdint>
#include <pcg_random.hpp>

namespace wormtune {

// One stream per purpose, so that adding draws for one purpose never shifts another's.
namespace rng_stream {
inline constexpr std::uint64_t shc_noise = 1;      // SHC network noise, eq. 7
inline constexpr std::uint64_t scenario_draw = 2;  // a tuning scenario's random: block (optim/tune/distribution.h)
inline constexpr std::uint64_t population_start = 3;  // a pagmo search's first generation (optim/tune/pagmo_adapter.h)
}  // namespace rng_stream

class Rng {
 public:
  // pcg32 with its stream selection: (seed, stream) pairs give independent sequences.
  Rng(std::uint64_t seed, std::uint64_t stream);

  std::uint32_t next_u32() { return gen_(); }
  // Uniform on [0, 1) with 53 random bits (every double k 2^-53).
  double uniform();
  // Standard normal, Marsaglia's polar method (pairs; the second one is kept).
  double normal();

 private:
  pcg32 gen_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace wormtune
