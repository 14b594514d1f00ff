// The playback controller: a periodic force table, linearly interpolated.
#include <gtest/gtest.h>

#include <vector>

#include "wormtune/playback_controller.h"

namespace wormtune {
namespace {

std::vector<double> forces_at(PlaybackController& c, double t) {
  std::vector<double> f(2);
  ControlInput in;
  in.t = t;
  c.tick(in, f);
  return f;
}

TEST(PlaybackController, InterpolatesAndRepeatsEveryPeriod) {
  // Two rows over a 1 s period: t = 0 -> {0, 10}, t = 0.5 -> {4, -10}, back to row 0 at 1 s.
  PlaybackController c(1.0, {{0.0, 10.0}, {4.0, -10.0}});
  EXPECT_DOUBLE_EQ(forces_at(c, 0.0)[0], 0.0);
  EXPECT_DOUBLE_EQ(forces_at(c, 0.25)[0], 2.0);
  EXPECT_DOUBLE_EQ(forces_at(c, 0.25)[1], 0.0);
  EXPECT_DOUBLE_EQ(forces_at(c, 0.75)[0], 2.0);   // from row 1 back toward row 0
  EXPECT_DOUBLE_EQ(forces_at(c, 2.25)[0], 2.0);   // periodic
  EXPECT_THROW(PlaybackController(0.0, {{1.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace wormtune
