// Controller A against eq. 6 written out: F_i(t) = min(Fclip, A sin(2 pi (f t + w i/n)) + b)
// with the ramp, forward and backward waves, whole and fractional wave counts. Same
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
  for (double waves : {2.0, -2.0, 1.0, 3.0, 1.5}) {
    SineConfig c;
    c.waves = waves;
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
    std::printf("[ measured ] waves %g: worst difference from eq. 6 %.2e N\n", waves, worst);
    EXPECT_EQ(worst, 0.0) << "waves " << waves;
    EXPECT_GT(clipped, 0);  // the clip is exercised
  }
}

}  // namespace
}  // namespace wormtune
