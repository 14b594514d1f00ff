// The pipe's profile: where it is narrower than at its entrance (the metrics' "in the
// narrowing"), and its narrowest place (the config's radius > 0 check).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "wormtune/pipe.h"
#include "wormtune/pipe_sum_tree.h"
#include "wormtune/rng.h"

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

// What validating a pipe costs: its samples (pieces()), and the terms the jets at them
// add (each sample sums the raised cosines that cover it), counted as the definition counts.
struct Cost {
  long samples = 0, terms = 0;
};
Cost sampling_cost(const PipeConfig& p) {
  Cost cost;
  for (const Pipe::Piece& piece : Pipe(p).pieces(0.0, p.length_m)) {
    for (int i = 1; i <= piece.samples; ++i) {
      const double x = piece.lo + (piece.hi - piece.lo) * i / piece.samples;
      ++cost.samples;
      for (const Narrowing& nw : p.narrowings) cost.terms += x > nw.start_m && x < nw.start_m + nw.length_m;
    }
  }
  return cost;
}

TEST(Pipe, NarrowingsPiledOnOnePlaceCostNoMoreSamplesThanOne) {
  // Apart, each narrowing is sampled 512 times (as ever: the same places, the same
  // results), the straight pipe between them once.
  PipeConfig p = straight_pipe(0.038);
  p.length_m = 3.0;
  p.narrowings = {{0.5, 0.2, 0.030}, {1.0, 0.3, 0.045}, {2.0, 0.25, 0.030}};
  std::vector<Pipe::Piece> pieces = Pipe(p).pieces(0.0, p.length_m);
  ASSERT_EQ(pieces.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(pieces[i].samples, i % 2 ? 512 : 1) << i;
    EXPECT_EQ(pieces[i].only, i % 2 ? i / 2 : -1) << i;
  }
  // 1000 piled on one place (each covers [1.1, 1.2]): their ~2000 pieces, most of them
  // shorter than a 512th of a narrowing, cost about the samples of the stretch they make
  // (0.5 m at 0.2 m / 512: 1300), each summing the ~500 that cover it. Sampled 512 times
  // per piece, it was a million samples.
  Rng rng(5, 0);
  p.length_m = 2.0;
  p.narrowings.clear();
  for (int i = 0; i < 1000; ++i)
    p.narrowings.push_back({1.0 + 0.1 * rng.uniform(), 0.2 + 0.2 * rng.uniform(), 0.038 - 1e-5 * rng.uniform()});
  const Cost piled = sampling_cost(p);
  EXPECT_LT(piled.samples, 2000);
  EXPECT_LT(piled.terms, 2000L * 1000);
  // The piled narrowings' narrowest place is still found to within 1e-5 of their depth: the
  // sum's minimum lies between their starts' last and their ends' first, where all 1000
  // cover it, and a fine scan there finds no narrower place.
  const Pipe pipe(p);
  const auto [x, r] = pipe.narrowest();
  EXPECT_GT(x, 1.1);
  EXPECT_LT(x, 1.2);
  double finest = r, depth = 0.0;
  for (const Narrowing& nw : p.narrowings) depth += 0.038 - nw.min_radius_m;
  for (int i = 0; i <= 2000; ++i) finest = std::min(finest, pipe.radius(1.1 + 0.1 * i / 2000));
  EXPECT_LE(r - finest, 1e-5 * depth);
  EXPECT_EQ(pipe.features().size(), 1u);
}

TEST(Pipe, ThePaperPipeHasItsOneNarrowing) {
  const Pipe pipe(paper_narrowing_pipe());
  EXPECT_EQ(pipe.features(), (Stretches{{0.7, 0.7 + 0.316}}));
  EXPECT_NEAR(pipe.narrowest()[1], 0.027, 1e-15);
}

// The definition of a raised-cosine pipe's jet: the sum over every narrowing in the
// config's order, as Pipe::jet computed it before its index.
Jet jet_over_every_narrowing(const PipeConfig& p, double x) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  Jet r{p.radius_m, 0.0, 0.0};
  for (const Narrowing& nw : p.narrowings) {
    const double depth = 0.5 * (p.radius_m - nw.min_radius_m), w = two_pi / nw.length_m;
    const double u = (x - nw.start_m) / nw.length_m;
    if (u <= 0.0 || u >= 1.0) continue;
    const double c = std::cos(two_pi * u);
    r.value -= depth * (1.0 - c);
    r.d1 -= depth * w * std::sin(two_pi * u);
    r.d2 -= depth * w * w * c;
  }
  return r;
}

std::array<std::uint64_t, 3> bits(const Jet& j) {
  return {std::bit_cast<std::uint64_t>(j.value), std::bit_cast<std::uint64_t>(j.d1),
          std::bit_cast<std::uint64_t>(j.d2)};
}

TEST(Pipe, TheIndexedJetIsTheSumOverEveryNarrowingToTheBit) {
  // Random pipes of up to 40 narrowings and widenings, piled up to a dozen deep (the sums'
  // order shows in their last bits), some starting together or nested; queried at random
  // places, at every edge and one ulp either side of it, and at 0, -0, infinities and NaN.
  // narrowest() and features() only call jet, so they are what they were too.
  Rng rng(7, 1);
  int overlapped = 0;
  for (int trial = 0; trial < 100; ++trial) {
    PipeConfig p = straight_pipe(0.038);
    const int count = 1 + static_cast<int>(rng.uniform() * 40);
    for (int i = 0; i < count; ++i) {
      const double start = i > 0 && rng.uniform() < 0.1 ? p.narrowings.back().start_m : -0.2 + 2.0 * rng.uniform();
      const double length = rng.uniform() < 0.1 ? 1e-9 : 0.01 + (trial % 2 ? 1.0 : 0.2) * rng.uniform();
      p.narrowings.push_back({start, length, 0.038 + 0.004 * (rng.uniform() - 0.6)});
    }
    std::vector<double> xs = {0.0, -0.0, std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()};
    for (const Narrowing& nw : p.narrowings) {
      for (const double edge : {nw.start_m, nw.start_m + nw.length_m, nw.start_m + 0.5 * nw.length_m}) {
        xs.insert(xs.end(), {edge, std::nextafter(edge, -1.0), std::nextafter(edge, 3.0)});
      }
    }
    for (int i = 0; i < 200; ++i) xs.push_back(-0.5 + 3.0 * rng.uniform());
    const Pipe pipe(p);
    for (const double x : xs) {
      const Jet want = jet_over_every_narrowing(p, x);
      ASSERT_EQ(bits(pipe.jet(x)), bits(want)) << "trial " << trial << ", x = " << x;
      int holding = 0;
      for (const Narrowing& nw : p.narrowings) holding += x > nw.start_m && x < nw.start_m + nw.length_m;
      overlapped = std::max(overlapped, holding);
    }
  }
  EXPECT_GT(overlapped, 8) << "no place was inside more narrowings than a query holds on the stack";
}

// n long narrowings and widenings piled up (each covers [1.1, 1.2]), n short ones side by side
// inside [1.1, 1.2], where the long ones all cover them: the layout whose exact sampling
// was quadratic (1000 + 1000: 514,140 samples, each summing the ~1000 long ones).
PipeConfig nested_pipe(int n, Rng& rng) {
  PipeConfig p = straight_pipe(0.038);
  p.length_m = 2.0;
  const auto min_radius = [&] { return 0.038 - (rng.uniform() < 1.0 / 3 ? -1e-5 : 1e-5) * rng.uniform(); };
  for (int i = 0; i < n; ++i) p.narrowings.push_back({1.0 + 0.1 * rng.uniform(), 0.2 + 0.2 * rng.uniform(), min_radius()});
  for (int i = 0; i < n; ++i) p.narrowings.push_back({1.1 + 0.1 * (i + 0.25) / n, 0.05 / n, min_radius()});
  return p;
}

std::vector<PipeSumTree::Term> raised_cosines(const PipeConfig& p) {
  std::vector<PipeSumTree::Term> terms;
  for (const Narrowing& nw : p.narrowings) terms.push_back({nw.start_m, nw.length_m, 0.5 * (p.radius_m - nw.min_radius_m)});
  return terms;
}

TEST(Pipe, ShortNarrowingsInsideLongOnesCostNLogNTerms) {
  // The terms validation adds: at a sample that at most 8 narrowings cover, theirs (jet);
  // at one that more cover, the degree + 1 of the polynomial of their sum there (the pipe's
  // sample is that polynomial's, to the bit); and the raised cosines evaluated to build the
  // polynomials. Doubling n about doubles them.
  Rng rng(22, 8);
  std::array<long, 2> terms{};
  for (const int k : {0, 1}) {
    const PipeConfig p = nested_pipe(1000 << k, rng);
    const PipeSumTree tree(raised_cosines(p), 8);
    terms[k] = static_cast<long>(tree.evaluations());
    const Pipe pipe(p);
    long samples = 0;
    for (const Pipe::Piece& piece : pipe.pieces(0.0, p.length_m)) {
      for (int i = 1; i <= piece.samples; ++i, ++samples) {
        const double x = piece.lo + (piece.hi - piece.lo) * i / piece.samples;
        if (const std::optional<double> sum = tree.sum(x)) {
          ASSERT_EQ(pipe.sampled_radius(x), p.radius_m - *sum) << "the pipe's sample is not the one counted";
          terms[k] += PipeSumTree::kDegree + 1;
        } else {
          for (const Narrowing& nw : p.narrowings) terms[k] += x > nw.start_m && x < nw.start_m + nw.length_m;
        }
      }
    }
    EXPECT_GT(samples, 512L * (1000 << k)) << "the short ones are sampled 512 times each";
  }
  EXPECT_LT(terms[0], 15'000'000L) << "summed exactly it was 514 million";
  EXPECT_LT(static_cast<double>(terms[1]), 2.5 * static_cast<double>(terms[0]));
  std::cout << "terms: " << terms[0] << " for 1000 + 1000, " << terms[1] << " for 2000 + 2000\n";
}

TEST(Pipe, ValidationSumsUpTo8NarrowingsExactlyAndMoreWithin1e12OfTheirDepths) {
  // Random pipes of narrowings and widenings, long ones piled up to 40 deep with short ones
  // (1e-6 to 0.05 m) inside them. Where at most 8 cover x, validation's radius is jet's to
  // the bit (as before: every pipe of fewer overlaps validates as it did); where more do,
  // within 1e-12 of their depths. narrowest() is exact at its place, the narrowest of the
  // samples to within twice that; features() has the stretches the exact samples have.
  Rng rng(22, 9);
  long approximated = 0, searched_approximations = 0;
  for (int trial = 0; trial < 30; ++trial) {
    PipeConfig p = straight_pipe(0.038);
    const auto min_radius = [&] { return 0.038 - (rng.uniform() < 1.0 / 3 ? -1e-3 : 1e-3) * rng.uniform(); };
    const int piled = 1 + static_cast<int>(rng.uniform() * 40), inside = static_cast<int>(rng.uniform() * 20);
    for (int i = 0; i < piled; ++i) p.narrowings.push_back({0.5 + 0.3 * rng.uniform(), 0.3 + 0.5 * rng.uniform(), min_radius()});
    for (int i = 0; i < inside; ++i)
      p.narrowings.push_back({0.8 + 0.2 * rng.uniform(), std::pow(10.0, -6.0 + 4.7 * rng.uniform()), min_radius()});
    const Pipe pipe(p);
    double depths = 0.0;
    std::vector<double> edges, xs;
    for (const Narrowing& nw : p.narrowings) {
      depths += std::abs(0.5 * (0.038 - nw.min_radius_m));
      edges.insert(edges.end(), {nw.start_m, nw.start_m + nw.length_m});
    }
    for (const double edge : edges) xs.insert(xs.end(), {edge, std::nextafter(edge, -1.0), std::nextafter(edge, 3.0)});
    for (int i = 0; i < 1000; ++i) xs.push_back(-0.1 + 1.8 * rng.uniform());
    for (const double x : xs) {
      int covering = 0;
      for (const Narrowing& nw : p.narrowings) covering += x > nw.start_m && x < nw.start_m + nw.length_m;
      const double sampled = pipe.sampled_radius(x), exact = jet_over_every_narrowing(p, x).value;
      if (covering <= 8 && std::find(edges.begin(), edges.end(), x) == edges.end()) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(sampled), std::bit_cast<std::uint64_t>(exact)) << trial << ", x = " << x;
      }
      ASSERT_LE(std::abs(sampled - exact), 1e-12 * depths) << trial << ", x = " << x;
      approximated += sampled != exact;
    }
    // The narrowest of the samples narrowest() takes (and of the centres of the narrowings
    // that alone cover theirs), and the stretches the samples show, exactly.
    double lo = 0.0, hi = p.length_m, least = jet_over_every_narrowing(p, 0.0).value;
    double least_sampled = pipe.sampled_radius(0.0);
    for (const Narrowing& nw : p.narrowings) {
      lo = std::min(lo, nw.start_m);
      hi = std::max(hi, nw.start_m + nw.length_m);
    }
    for (const Pipe::Piece& piece : pipe.pieces(lo, hi)) {
      std::vector<double> at;
      for (int i = 0; i <= piece.samples; ++i) at.push_back(piece.lo + (piece.hi - piece.lo) * i / piece.samples);
      if (piece.only >= 0) at.push_back(p.narrowings[piece.only].start_m + 0.5 * p.narrowings[piece.only].length_m);
      for (const double x : at) {
        least = std::min(least, jet_over_every_narrowing(p, x).value);
        least_sampled = std::min(least_sampled, pipe.sampled_radius(x));
      }
    }
    const auto [x, r] = pipe.narrowest();
    // Its place is the least of validation's samples (sampled_radius).
    EXPECT_EQ(pipe.sampled_radius(x), least_sampled) << trial;
    searched_approximations += least_sampled != least;
    EXPECT_EQ(r, jet_over_every_narrowing(p, x).value) << trial;
    EXPECT_GE(r, least) << trial;
    EXPECT_LE(r, least + 2e-12 * depths) << trial;
    const double below = 0.038 * (1.0 - 1e-12);
    bool inside_before = jet_over_every_narrowing(p, 0.0).value < below;
    std::size_t stretches = inside_before;
    for (const Pipe::Piece& piece : pipe.pieces(0.0, p.length_m)) {
      for (int i = 1; i <= piece.samples; ++i) {
        const bool now = jet_over_every_narrowing(p, piece.lo + (piece.hi - piece.lo) * i / piece.samples).value < below;
        stretches += now && !inside_before;
        inside_before = now;
      }
    }
    EXPECT_EQ(pipe.features().size(), stretches) << trial;
  }
  EXPECT_GT(approximated, 1000) << "validation hardly took the polynomials";
  EXPECT_GT(searched_approximations, 0) << "no trial's least sample is an approximation";
}

}  // namespace
}  // namespace wormtune
