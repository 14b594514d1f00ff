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
  features_ = table_.empty() ? narrower_stretches_of_narrowings() : narrower_stretches_of_table();
}

// A raised-cosine narrowing is below the base radius on its whole open interval.
std::vector<std::array<double, 2>> Pipe::narrower_stretches_of_narrowings() const {
  std::vector<std::array<double, 2>> stretches;
  for (const Shape& sh : narrowings_)
    if (sh.depth > 0.0) stretches.push_back({sh.nw.start_m, sh.nw.start_m + sh.nw.length_m});
  return merged(std::move(stretches));
}

// Each linear piece (and the constant one beyond the last row) is below the entrance radius
// on an interval ending where it crosses that radius.
std::vector<std::array<double, 2>> Pipe::narrower_stretches_of_table() const {
  const double entrance = radius(0.0);
  std::vector<std::array<double, 2>> stretches;
  for (std::size_t i = 0; i + 1 < table_.size(); ++i) {
    const auto [x0, r0] = table_[i];
    const auto [x1, r1] = table_[i + 1];
    if (r0 >= entrance && r1 >= entrance) continue;
    const auto crossing = [&] { return x0 + (entrance - r0) / (r1 - r0) * (x1 - x0); };
    stretches.push_back({r0 < entrance ? x0 : crossing(), r1 < entrance ? x1 : crossing()});
  }
  if (table_.back()[1] < entrance) stretches.push_back({table_.back()[0], std::max(length_, table_.back()[0])});
  return merged(std::move(stretches));
}

std::vector<std::array<double, 2>> Pipe::merged(std::vector<std::array<double, 2>> stretches) {
  std::sort(stretches.begin(), stretches.end());
  std::vector<std::array<double, 2>> out;
  for (const auto& st : stretches) {
    if (!out.empty() && st[0] <= out.back()[1])
      out.back()[1] = std::max(out.back()[1], st[1]);
    else
      out.push_back(st);
  }
  return out;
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

std::array<double, 2> Pipe::narrowest() const {
  std::array<double, 2> best{0.0, radius(0.0)};
  auto consider = [&](double x) {
    if (x < 0.0 || x > length_) return;
    const double r = radius(x);
    if (r < best[1]) best = {x, r};
  };
  consider(length_);
  if (!table_.empty()) {
    for (const auto& row : table_) consider(row[0]);
    return best;
  }
  constexpr int samples = 4096;  // a raised cosine sampled this finely is within 1e-6 of its depth
  for (const Shape& sh : narrowings_) {
    consider(sh.nw.start_m + 0.5 * sh.nw.length_m);
    for (int i = 1; i < samples; ++i) consider(sh.nw.start_m + sh.nw.length_m * i / samples);
  }
  return best;
}

}  // namespace wormtune
