#include "wormtune/pipe_sum_tree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace wormtune {

namespace {
constexpr int kPoints = PipeSumTree::kDegree + 1;
using Values = std::array<double, kPoints>;

// Chebyshev points of the first kind, cos(pi (k + 1/2)/n) on [-1, 1], and the transform from
// a polynomial's values there to its coefficients: c_j = (2 - [j = 0])/n sum_k f_k T_j(t_k).
struct Chebyshev {
  Values points;
  std::array<Values, kPoints> transform;
  Chebyshev() {
    for (int k = 0; k < kPoints; ++k) points[k] = std::cos(std::numbers::pi * (k + 0.5) / kPoints);
    for (int j = 0; j < kPoints; ++j)
      for (int k = 0; k < kPoints; ++k)
        transform[j][k] = (j == 0 ? 1.0 : 2.0) / kPoints * std::cos(std::numbers::pi * j * (k + 0.5) / kPoints);
  }
};
const Chebyshev& chebyshev() {
  static const Chebyshev c;
  return c;
}

Values coefficients_of(const Values& values) {
  Values c{};
  for (int j = 0; j < kPoints; ++j)
    for (int k = 0; k < kPoints; ++k) c[j] += chebyshev().transform[j][k] * values[k];
  return c;
}

// sum_j c_j T_j(t) by Clenshaw's recurrence.
double clenshaw(const double* c, double t) {
  double b1 = 0.0, b2 = 0.0;
  for (int j = kPoints - 1; j >= 1; --j) {
    const double b0 = 2.0 * t * b1 - b2 + c[j];
    b2 = b1;
    b1 = b0;
  }
  return t * b1 - b2 + c[0];
}

// An interval [lo, hi] as its middle and half its width, and x's place t in [-1, 1] on it.
// Places are differences from the middle, which lose no more than round-off of the width:
// x itself is known only to an ulp of x, which for a piece of 1e-9 m would be 1e-7 of it.
struct Interval {
  double mid, half;
  Interval(double lo, double hi) : mid(0.5 * (lo + hi)), half(0.5 * (hi - lo)) {}
  double place(double x) const { return (x - mid) / half; }
  // The place of `inner`'s k-th Chebyshev point on this interval.
  double place(const Interval& inner, int k) const {
    return ((inner.mid - mid) + inner.half * chebyshev().points[k]) / half;
  }
};

// The segment tree while it is built: node 1 holds pieces [0, pieces), node i's children are
// 2i and 2i + 1; a node's values are the sum at its points of the terms placed in it.
struct Build {
  const std::vector<double>& edges;
  std::vector<int> offset;      // a node's values in `values`, or -1 (no term placed in it)
  std::vector<double> values;
  std::size_t evaluations = 0;

  // Adds the term to the nodes under `node` (pieces [b, e)) that its pieces [lo, hi) cover
  // wholly, and no deeper.
  void place_term(int node, int b, int e, int lo, int hi, const PipeSumTree::Term& term) {
    if (hi <= b || e <= lo) return;
    if (lo <= b && e <= hi) {
      if (offset[node] < 0) {
        offset[node] = static_cast<int>(values.size());
        values.resize(values.size() + kPoints, 0.0);
      }
      // The term's u = (x - start)/length at the node's points, measured from its middle.
      const Interval at(edges[b], edges[e]);
      for (int k = 0; k < kPoints; ++k) {
        const double u = ((at.mid - term.start) + at.half * chebyshev().points[k]) / term.length;
        values[offset[node] + k] += term.depth * (1.0 - std::cos(2.0 * std::numbers::pi * u));
      }
      evaluations += kPoints;
      return;
    }
    const int mid = b + (e - b) / 2;
    place_term(2 * node, b, mid, lo, hi, term);
    place_term(2 * node + 1, mid, e, lo, hi, term);
  }
};
}  // namespace

PipeSumTree::PipeSumTree(const std::vector<Term>& terms, int fewest) {
  // A term's support [lo, hi]; a pipe with a term that is not finite is left to the exact sum.
  std::vector<std::array<double, 2>> supports;
  for (const Term& t : terms) {
    const double a = t.start, b = t.start + t.length;
    if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(t.depth)) return;
    supports.push_back({std::min(a, b), std::max(a, b)});
  }
  for (const auto& [lo, hi] : supports) edges_.insert(edges_.end(), {lo, hi});
  std::sort(edges_.begin(), edges_.end());
  edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
  const int pieces = static_cast<int>(edges_.size()) - 1;
  if (pieces < 1) return;
  // Each term's pieces, and how many terms cover each piece.
  const auto index = [&](double x) {
    return static_cast<int>(std::lower_bound(edges_.begin(), edges_.end(), x) - edges_.begin());
  };
  std::vector<std::array<int, 2>> spans;
  std::vector<int> covering(pieces + 1, 0);
  for (const auto& [lo, hi] : supports) {
    spans.push_back({index(lo), index(hi)});
    ++covering[spans.back()[0]];
    --covering[spans.back()[1]];
  }
  std::vector<int> tabulated_before(pieces + 1, 0);  // how many of the pieces before j are tabulated
  for (int j = 0; j < pieces; ++j) {
    if (j > 0) covering[j] += covering[j - 1];
    // (A piece too short to halve, between two subnormal edges, is summed exactly.)
    const bool tabulated = covering[j] > fewest && 0.5 * (edges_[j + 1] - edges_[j]) > 0.0;
    tabulated_before[j + 1] = tabulated_before[j] + tabulated;
  }
  if (tabulated_before[pieces] == 0) {
    edges_.clear();  // sum() finds no piece: every sample is summed exactly
    return;
  }
  Build build{edges_, std::vector<int>(4 * static_cast<std::size_t>(pieces), -1), {}, 0};
  for (std::size_t i = 0; i < terms.size(); ++i) build.place_term(1, 0, pieces, spans[i][0], spans[i][1], terms[i]);
  evaluations_ = build.evaluations;
  // Hands each node's sum (its terms' and its ancestors', `above` at its points) down to its
  // children, evaluating its polynomial at theirs, into the tabulated pieces under it.
  piece_offset_.assign(pieces, -1);
  const auto hand_down = [&](auto& self, int node, int b, int e, Values above) -> void {
    if (tabulated_before[e] == tabulated_before[b]) return;
    if (build.offset[node] >= 0)
      for (int k = 0; k < kPoints; ++k) above[k] += build.values[build.offset[node] + k];
    const Values c = coefficients_of(above);
    if (e - b == 1) {
      piece_offset_[b] = static_cast<int>(coefficients_.size());
      coefficients_.insert(coefficients_.end(), c.begin(), c.end());
      return;
    }
    const int mid = b + (e - b) / 2;
    const Interval at(edges_[b], edges_[e]);
    for (const auto& [cb, ce, child] : {std::array{b, mid, 2 * node}, std::array{mid, e, 2 * node + 1}}) {
      Values below;
      for (int k = 0; k < kPoints; ++k) below[k] = clenshaw(c.data(), at.place(Interval(edges_[cb], edges_[ce]), k));
      self(self, child, cb, ce, below);
    }
  };
  hand_down(hand_down, 1, 0, pieces, Values{});
}

std::optional<double> PipeSumTree::sum(double x) const {
  // The piece [edges_[j], edges_[j+1]) holding x (a NaN x: none).
  const auto j = std::upper_bound(edges_.begin(), edges_.end(), x) - edges_.begin() - 1;
  if (j < 0 || j + 1 >= static_cast<std::ptrdiff_t>(edges_.size()) || piece_offset_[j] < 0) return std::nullopt;
  return clenshaw(&coefficients_[piece_offset_[j]], Interval(edges_[j], edges_[j + 1]).place(x));
}

}  // namespace wormtune
