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
  EXPECT_NEAR(f[0][1], 0.7 + 0.2 * (0.010 / 0.020), 1e-12);  // "narrower" by > 1e-12 of r
  EXPECT_EQ(Pipe(p).narrowest(), (std::array<double, 2>{0.7, 0.030}));
  // A pipe that stays narrower to its end is in the narrowing from the crossing on.
  p.table = {{0.0, 0.040}, {0.4, 0.040}, {0.6, 0.030}};
  EXPECT_EQ(Pipe(p).features(), (Stretches{{0.4, 1.6}}));
  // A table that only widens has no narrowing.
  p.table = {{0.0, 0.038}, {0.5, 0.045}};
  EXPECT_TRUE(Pipe(p).features().empty());
}

TEST(Pipe, ANarrowingInsideAWiderWideningIsNone) {
  PipeConfig p = straight_pipe(0.038);
  // A 34 mm dip inside a 46 mm bulge stays wider than the 38 mm entrance: no narrowing.
  p.narrowings = {{0.5, 0.4, 0.046}, {0.6, 0.2, 0.034}};
  EXPECT_TRUE(Pipe(p).features().empty());
  // A narrowing and a widening of the same span cancel: a straight pipe.
  p.narrowings = {{0.5, 0.2, 0.030}, {0.5, 0.2, 0.046}};
  EXPECT_TRUE(Pipe(p).features().empty());
  // A deeper dip does come below the entrance radius, between two crossings inside it.
  p.narrowings = {{0.5, 0.4, 0.046}, {0.6, 0.2, 0.020}};
  const Stretches f = Pipe(p).features();
  ASSERT_EQ(f.size(), 1u);
  const Pipe pipe(p);
  EXPECT_GT(f[0][0], 0.6);
  EXPECT_LT(f[0][1], 0.8);
  EXPECT_NEAR(pipe.radius(f[0][0]), 0.038, 1e-13);
  EXPECT_NEAR(pipe.radius(f[0][1]), 0.038, 1e-13);
  EXPECT_NEAR(f[0][0] + f[0][1], 1.4, 1e-12);  // symmetric about the common centre
}

TEST(Pipe, NarrowingsAreCutToThePipe) {
  PipeConfig p = straight_pipe(0.038);
  // One past the far end is none; one across it ends at the pipe's end.
  p.narrowings = {{1.8, 0.3, 0.030}};
  EXPECT_TRUE(Pipe(p).features().empty());
  p.narrowings = {{1.5, 0.2, 0.030}};
  EXPECT_EQ(Pipe(p).features(), (Stretches{{1.5, 1.6}}));
  // A table dipping after its last row within the pipe, and staying there.
  p.table = {{0.0, 0.038}, {1.0, 0.038}, {3.0, 0.030}};
  EXPECT_EQ(Pipe(p).features(), (Stretches{{1.0, 1.6}}));
  // A table that starts inside the pipe is constant before its first row.
  p.table = {{0.5, 0.038}, {0.7, 0.030}, {0.9, 0.038}};
  EXPECT_EQ(Pipe(p).features(), (Stretches{{0.5, 0.9}}));
}

TEST(Pipe, TheNarrowestPlaceIsSoughtBeyondThePipeEndToo) {
  // Overlapping narrowings past the far end still close the pipe for a run that does not
  // stop there (sim.stop_at_pipe_end false).
  PipeConfig p = straight_pipe(0.038);
  p.narrowings = {{1.5, 0.5, 0.005}, {1.5, 0.5, 0.005}};
  const auto [x, r] = Pipe(p).narrowest();
  EXPECT_NEAR(x, 1.75, 1e-12);
  EXPECT_NEAR(r, 0.038 - 2 * 0.033, 1e-15);
}

TEST(Pipe, ThePaperPipeHasItsOneNarrowing) {
  const Pipe pipe(paper_narrowing_pipe());
  EXPECT_EQ(pipe.features(), (Stretches{{0.7, 0.7 + 0.316}}));
  EXPECT_NEAR(pipe.narrowest()[1], 0.027, 1e-15);
}

}  // namespace
}  // namespace wormtune
