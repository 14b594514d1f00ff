// The segment laws at many lengths at once: SIMD through glibc's vector math library
// (libmvec) where the CPU has AVX2 and FMA, else one by one.
#pragma once

#include <span>

#include "wormtune/segment.h"

namespace wormtune {

// Whether jets_at() takes the vector path on this CPU.
bool vector_laws_available();

// out[i] = law.jets(l[i]) to within a few ulps (libmvec's bound is 4), the same for a
// length whatever its place in the span. `vector` false takes the scalar laws even where
// the vector path is available (tests compare the two).
void jets_at(const SegmentLaw& law, std::span<const double> l, std::span<SegmentLaw::Jets> out,
             bool vector = vector_laws_available());

}  // namespace wormtune
