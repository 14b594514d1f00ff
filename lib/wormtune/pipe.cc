#include "wormtune/pipe.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wormtune {

namespace {
constexpr double two_pi = 2.0 * std::numbers::pi;
}

PipeConfig paper_narrowing_pipe() {
  PipeConfig p;
  p.preset = "paper_narrowing";
  p.length_m = 1.6;
  p.radius_m = 0.038;
  p.narrowings = {Narrowing{0.7, 0.316, 0.027}};
  return p;
}

Pipe::Pipe(const PipeConfig& config)
    : base_radius_(config.radius_m),
      length_(config.length_m),
      table_(config.table) {
  for (const Narrowing& nw : config.narrowings) {
    const double depth = 0.5 * (base_radius_ - nw.min_radius_m), w = two_pi / nw.length_m;
    narrowings_.push_back({nw, depth, depth * w, depth * w * w});
  }
  if (table_.empty()) {
    for (const Shape& sh : narrowings_) features_.push_back({sh.nw.start_m, sh.nw.start_m + sh.nw.length_m});
  }
}

// Raised cosine: r = r0 - (r0 - rmin)(1 - cos(2 pi (x - a)/L))/2 on [a, a + L] (MODEL.md 3);
// a table is linear between its rows and constant beyond its ends.
Jet Pipe::jet(double x) const {
  if (!table_.empty()) {
    if (x <= table_.front()[0]) return {table_.front()[1], 0.0, 0.0};
    if (x >= table_.back()[0]) return {table_.back()[1], 0.0, 0.0};
    auto hi = std::upper_bound(table_.begin(), table_.end(), x,
                               [](double v, const std::array<double, 2>& row) { return v < row[0]; });
    auto lo = hi - 1;
    const double slope = ((*hi)[1] - (*lo)[1]) / ((*hi)[0] - (*lo)[0]);
    return {(*lo)[1] + slope * (x - (*lo)[0]), slope, 0.0};
  }
  Jet r{base_radius_, 0.0, 0.0};
  for (const Shape& sh : narrowings_) {
    const double u = (x - sh.nw.start_m) / sh.nw.length_m;
    if (u <= 0.0 || u >= 1.0) continue;
    const double c = std::cos(two_pi * u);
    r.value -= sh.depth * (1.0 - c);
    r.d1 -= sh.depth_w * std::sin(two_pi * u);
    r.d2 -= sh.depth_w2 * c;
  }
  return r;
}

double Pipe::min_radius() const {
  if (!table_.empty()) {
    double r = table_.front()[1];
    for (const auto& row : table_) r = std::min(r, row[1]);
    return r;
  }
  double r = base_radius_;
  for (const Shape& sh : narrowings_) r = std::min(r, sh.nw.min_radius_m);
  return r;
}

}  // namespace wormtune
