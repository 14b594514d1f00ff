// The pipe's profile: where it is narrower than at its entrance (the metrics' "in the
// narrowing"), and its narrowest place (the config's radius > 0 check).
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "wormtune/pipe.h"

namespace wormtune {
namespace {

using Stretches = std::vector<std::array<double, 2>>;

PipeConfig straight_pipe(double radius) {
  PipeConfig p;
  p.length_m = 1.6;
  p.radius_m = radius;
  return p;
}

TEST(Pipe, NarrowingsAreNarrowerStretchesWideningsAreNot) {
  PipeConfig p = straight_pipe(0.038);
  p.narrowings = {{1.0, 0.2, 0.030}, {0.2, 0.2, 0.045}, {0.5, 0.2, 0.030}};
  EXPECT_EQ(Pipe(p).features(), (Stretches{{0.5, 0.7}, {1.0, 1.2}}));
  EXPECT_TRUE(Pipe(straight_pipe(0.038)).features().empty());
}

TEST(Pipe, OverlappingNarrowingsMergeAndTheirDepthsAdd) {
  PipeConfig p = straight_pipe(0.038);
  p.narrowings = {{0.5, 0.2, 0.030}, {0.6, 0.2, 0.030}};
  EXPECT_EQ(Pipe(p).features(), (Stretches{{0.5, 0.8}}));
  // Two identical narrowings: twice the depth at the common centre.
  p.narrowings = {{0.5, 0.2, 0.030}, {0.5, 0.2, 0.030}};
  const auto [x, r] = Pipe(p).narrowest();
  EXPECT_DOUBLE_EQ(x, 0.6);
  EXPECT_NEAR(r, 0.038 - 2 * 0.008, 1e-15);
  // A single narrowing's narrowest place is its centre, at its extreme radius.
  p.narrowings = {{0.7, 0.316, 0.027}};
  EXPECT_NEAR(Pipe(p).narrowest()[0], 0.858, 1e-15);
  EXPECT_NEAR(Pipe(p).narrowest()[1], 0.027, 1e-15);
}

TEST(Pipe, ATableIsNarrowerWhereItCrossesBelowItsEntranceRadius) {
  PipeConfig p = straight_pipe(0.038);
  // 40 mm at the entrance, down to 30 mm and up to 50 mm: below 40 mm from x = 0.5 to
  // where the rising piece crosses 40 mm, halfway up it.
  p.table = {{0.0, 0.040}, {0.5, 0.040}, {0.7, 0.030}, {0.9, 0.050}, {1.6, 0.050}};
  const Stretches f = Pipe(p).features();
  ASSERT_EQ(f.size(), 1u);
  EXPECT_DOUBLE_EQ(f[0][0], 0.5);
  EXPECT_NEAR(f[0][1], 0.7 + 0.2 * (0.010 / 0.020), 1e-15);
  EXPECT_EQ(Pipe(p).narrowest(), (std::array<double, 2>{0.7, 0.030}));
  // A pipe that stays narrower to its end is in the narrowing from the crossing on.
  p.table = {{0.0, 0.040}, {0.4, 0.040}, {0.6, 0.030}};
  EXPECT_EQ(Pipe(p).features(), (Stretches{{0.4, 1.6}}));
  // A table that only widens has no narrowing.
  p.table = {{0.0, 0.038}, {0.5, 0.045}};
  EXPECT_TRUE(Pipe(p).features().empty());
}

TEST(Pipe, ThePaperPipeHasItsOneNarrowing) {
  const Pipe pipe(paper_narrowing_pipe());
  EXPECT_EQ(pipe.features(), (Stretches{{0.7, 0.7 + 0.316}}));
  EXPECT_NEAR(pipe.narrowest()[1], 0.027, 1e-15);
}

}  // namespace
}  // namespace wormtune
