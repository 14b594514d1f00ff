// Controller A against eq. 6 written out: F_i(t) = min(Fclip, A sin(2 pi (f t + w i/n)) + b)
// with the ramp (none, and an unramped offset too), forward and backward waves, whole and
// fractional wave counts. Same
// arithmetic, so the same bits; a wrong lag, sign or index is off by O(10 N).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/controller.h"
#include "wormtune/sine_controller.h"

#include "paper_sine.h"

namespace wormtune {
namespace {

TEST(SineController, IsEquationSixForwardAndBackward) {
  struct Case {
    double waves, ramp_s;
    bool ramp_offset;
  };
  for (const Case& variant : {Case{2.0, 2.0, true}, Case{-2.0, 2.0, true}, Case{1.0, 2.0, true},
                              Case{3.0, 2.0, true}, Case{1.5, 2.0, true}, Case{2.0, 0.0, true},
                              Case{2.0, 3.0, false}}) {
    SineConfig c;
    c.waves = variant.waves;
    c.ramp_s = variant.ramp_s;
    c.ramp_offset = variant.ramp_offset;
    const double waves = variant.waves;
    const int n = 12;
    SineController controller(c, n);
    std::vector<double> force(n);
    double worst = 0.0;
    int clipped = 0;
    for (int tick = 0; tick <= 14000; tick += 7) {
      ControlInput in;
      in.t = tick * 1e-3;
      controller.tick(in, force);
      for (int k = 0; k < n; ++k) {
        worst = std::max(worst, std::abs(force[k] - paper_sine(c, n, in.t, k)));
        clipped += force[k] == c.clip_N;
      }
    }
    std::printf("[ measured ] waves %g, ramp %g s (offset ramped %d): worst difference from eq. 6 %.2e N\n", waves,
                variant.ramp_s, variant.ramp_offset, worst);
    EXPECT_EQ(worst, 0.0) << "waves " << waves;
    EXPECT_GT(clipped, 0);  // the clip is exercised
  }
}

}  // namespace
}  // namespace wormtune
