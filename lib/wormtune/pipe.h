// The pipe's radius profile r(x) and its slope. Immutable once built.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/pipe_sum_tree.h"
#include "wormtune/segment.h"

namespace wormtune {

class Pipe {
 public:
  explicit Pipe(const PipeConfig& config);

  Jet jet(double x) const;                   // r(x) in m, dr/dx, d2r/dx2 (zero on a table's pieces)
  double radius(double x) const { return jet(x).value; }
  double slope(double x) const { return jet(x).d1; }
  double length() const { return length_; }
  // The narrowest place of the profile, over [0, length] and any narrowing beyond it:
  // {x, r(x)}, r(x) = radius(x). Exact for a table and a single narrowing; where narrowings
  // overlap, their sum's minimum to within 1e-5 of their depth (sampled by sampled_radius).
  std::array<double, 2> narrowest() const;
  // [start, end] of every stretch of [0, length] where the pipe is narrower than at its
  // entrance r(0), in order: the narrowings of either kind of profile, not the widenings
  // (a narrowing inside a wider widening is none). Empty for a pipe nowhere narrower.
  // Where more than 8 narrowings overlap, the ends are those of sampled_radius.
  const std::vector<std::array<double, 2>>& features() const { return features_; }
  // r(x) as narrowest() and features() sample it: radius(x) on a piece that at most 8
  // narrowings cover (every shipped pipe: none overlap); where more do, their sum from a
  // polynomial (PipeSumTree), off radius(x) by at most 1e-12 of the sum of their |depth|
  // (for narrowings long beside the doubles' spacing at x: docs/guarantees.md).
  double sampled_radius(double x) const;
  // The pieces narrowest() and features() sample over [lo, hi], in order, each `samples`
  // times evenly (its end included): between two breakpoints r(x) is linear (a table's
  // piece, sampled 512 times) or a sum of at most one period of each raised cosine covering
  // it, sampled at most the shortest one's length / 512 apart (a piece of none, at the base
  // radius, once); pieces shorter than that are grouped into one, sampled once. So their
  // number does not grow with how many narrowings overlap one place.
  struct Piece {
    double lo, hi;
    int samples;
    int only;  // the narrowing (its index in the config) that alone covers the piece, or -1
  };
  std::vector<Piece> pieces(double lo, double hi) const;

 private:
  double base_radius_;
  double length_;
  // A narrowing with its jet's constant factors: the depth (r0 - rmin)/2, and the depth
  // times the wavenumber w = 2 pi/L and times w^2 (the same bits as in each evaluation).
  struct Shape {
    Narrowing nw;
    double depth, depth_w, depth_w2;
  };
  std::vector<Shape> narrowings_;  // in the config's order: jet adds their terms in it
  PipeSumTree sums_;               // their sum where more than 8 overlap, for validation
  // The narrowings as an implicit interval tree: sorted by where they begin, the middle
  // element of every subrange holding the furthest end in it, so that jet visits only the
  // narrowings that may overlap x (O(log n) each) instead of all of them.
  struct Span {
    double lo, hi, reach;  // the narrowing's [lo, hi]; reach: the largest hi of its subrange
    std::uint32_t index;   // into narrowings_
  };
  std::vector<Span> spans_;
  double index_spans(std::size_t begin, std::size_t end);
  template <class Out>
  void overlapping(std::size_t begin, std::size_t end, double x, Out& found) const;
  std::vector<std::array<double, 2>> table_;  // piecewise-linear profile if not empty
  std::vector<std::array<double, 2>> features_;
  std::vector<std::array<double, 2>> narrower_stretches() const;
};

// The paper's 1.6 m test pipe: 38 mm, a raised-cosine narrowing to 27 mm on [0.7, 1.016].
PipeConfig paper_narrowing_pipe();

}  // namespace wormtune
