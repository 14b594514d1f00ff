// Contact states of a segment against the wall (docs/model.md section 2, the paper's Table 2).
#pragma once

#include <cstdint>

namespace wormtune {

enum class ContactState : std::int8_t {
  free = 0,            // gap > 0, no force
  stick = 1,           // on the wall, contact point at rest, |T| <= mu_s N
  impact = 2,          // a free segment that reached the wall this step and sticks
  slide_backward = 3,  // contact point moves -x, friction pushes +x
  slide_forward = 4,   // contact point moves +x, friction pushes -x
};

inline bool on_wall(ContactState s) { return s != ContactState::free; }
inline bool sticking(ContactState s) { return s == ContactState::stick || s == ContactState::impact; }

}  // namespace wormtune
