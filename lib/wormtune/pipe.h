// The pipe's radius profile r(x) and its slope. Immutable once built.
#pragma once

#include <array>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/segment.h"

namespace wormtune {

class Pipe {
 public:
  explicit Pipe(const PipeConfig& config);

  Jet jet(double x) const;                   // r(x) in m, dr/dx, d2r/dx2 (zero on a table's pieces)
  double radius(double x) const { return jet(x).value; }
  double slope(double x) const { return jet(x).d1; }
  double length() const { return length_; }
  // The narrowest place in [0, length]: {x, r(x)}. Exact for a table and a single
  // narrowing; where narrowings overlap, their sum's minimum to a 1e-6 relative sampling.
  std::array<double, 2> narrowest() const;
  // [start, end] of every stretch where the pipe is narrower than at its entrance (x = 0),
  // in order, overlapping ones merged: the narrowings of either kind of profile, not the
  // widenings. Empty for a pipe that is nowhere narrower.
  const std::vector<std::array<double, 2>>& features() const { return features_; }

 private:
  double base_radius_;
  double length_;
  // A narrowing with its jet's constant factors: the depth (r0 - rmin)/2, and the depth
  // times the wavenumber w = 2 pi/L and times w^2 (the same bits as in each evaluation).
  struct Shape {
    Narrowing nw;
    double depth, depth_w, depth_w2;
  };
  std::vector<Shape> narrowings_;
  std::vector<std::array<double, 2>> table_;  // piecewise-linear profile if not empty
  std::vector<std::array<double, 2>> features_;
  std::vector<std::array<double, 2>> narrower_stretches_of_narrowings() const;
  std::vector<std::array<double, 2>> narrower_stretches_of_table() const;
  static std::vector<std::array<double, 2>> merged(std::vector<std::array<double, 2>> stretches);
};

// The paper's 1.6 m test pipe: 38 mm, a raised-cosine narrowing to 27 mm on [0.7, 1.016].
PipeConfig paper_narrowing_pipe();

}  // namespace wormtune
