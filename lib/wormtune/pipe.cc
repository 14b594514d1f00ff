#include "wormtune/pipe.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

namespace wormtune {

namespace {
constexpr double two_pi = 2.0 * std::numbers::pi;
// Samples this fine come within 1e-5 of a raised cosine's depth of its extreme.
constexpr int kSamplesPerPiece = 512;
// Up to this many narrowings jet goes through them all rather than through their index.
constexpr std::size_t kScanned = 8;

// The indices of the narrowings a query found, in the config's order: the first few on the
// stack, for the simulator calls jet for every segment in every step.
class Found {
 public:
  void push_back(std::uint32_t i) {
    if (count_ < few_.size()) {
      few_[count_] = i;
    } else {
      if (count_ == few_.size()) many_.assign(few_.begin(), few_.end());
      many_.push_back(i);
    }
    ++count_;
  }
  std::span<std::uint32_t> sorted() {
    const std::span<std::uint32_t> all = count_ <= few_.size() ? std::span(few_.data(), count_) : std::span(many_);
    std::sort(all.begin(), all.end());
    return all;
  }

 private:
  std::array<std::uint32_t, 8> few_;
  std::vector<std::uint32_t> many_;
  std::size_t count_ = 0;
};
}  // namespace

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
    // jet's test 0 < (x - start)/length < 1 holds only where start <= x <= start + length
    // as rounded (rounding is monotonic), whatever the length's sign.
    const double a = nw.start_m, b = nw.start_m + nw.length_m;
    spans_.push_back({std::min(a, b), std::max(a, b), 0.0, static_cast<std::uint32_t>(spans_.size())});
  }
  std::sort(spans_.begin(), spans_.end(), [](const Span& p, const Span& q) { return p.lo < q.lo; });
  index_spans(0, spans_.size());
  features_ = narrower_stretches();
}

// Sets the reach of [begin, end)'s middle span and of those of its halves; returns it.
double Pipe::index_spans(std::size_t begin, std::size_t end) {
  if (begin >= end) return -std::numeric_limits<double>::infinity();
  const std::size_t mid = begin + (end - begin) / 2;
  spans_[mid].reach = std::max({spans_[mid].hi, index_spans(begin, mid), index_spans(mid + 1, end)});
  return spans_[mid].reach;
}

// Adds to `found` every narrowing of spans_[begin, end) whose span holds x. The tests are
// written so that a NaN x holds in every span: jet's sum over all of them is NaN, as it was.
template <class Out>
void Pipe::overlapping(std::size_t begin, std::size_t end, double x, Out& found) const {
  if (begin >= end) return;
  const std::size_t mid = begin + (end - begin) / 2;
  const Span& span = spans_[mid];
  if (span.reach < x) return;  // all of them end before x
  overlapping(begin, mid, x, found);
  if (span.lo > x) return;  // it and those after it begin beyond x
  if (!(span.hi < x)) found.push_back(span.index);
  overlapping(mid + 1, end, x, found);
}

// The profile's breakpoints within [lo, hi], both ends included: between two of them r(x)
// is linear (a table) or a sum of at most one period of each raised cosine.
std::vector<double> Pipe::pieces(double lo, double hi) const {
  std::vector<double> xs{lo, hi};
  for (const auto& row : table_) xs.push_back(row[0]);
  for (const Shape& sh : narrowings_) {
    xs.push_back(sh.nw.start_m);
    xs.push_back(sh.nw.start_m + sh.nw.length_m);
  }
  std::erase_if(xs, [&](double x) { return x < lo || x > hi; });
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  return xs;
}

// Samples each piece finely enough for a raised cosine (a piece holds at most one period of
// each) and places every crossing of the entrance radius by bisection, to round-off.
std::vector<std::array<double, 2>> Pipe::narrower_stretches() const {
  // Narrower by more than round-off: a narrowing and a widening that cancel make none.
  const double entrance = radius(0.0), below = entrance * (1.0 - 1e-12);
  const auto narrower = [&](double x) { return radius(x) < below; };
  const auto crossing = [&](double a, double b) {  // narrower(a) != narrower(b)
    const bool at_a = narrower(a);
    for (int i = 0; i < 200 && a < b; ++i) {
      const double m = 0.5 * (a + b);
      if (m <= a || m >= b) break;
      (narrower(m) == at_a ? a : b) = m;
    }
    return b;
  };
  std::vector<std::array<double, 2>> stretches;
  const std::vector<double> xs = pieces(0.0, length_);
  bool inside = narrower(0.0);
  double begin = 0.0, previous = 0.0;
  for (std::size_t p = 0; p + 1 < xs.size(); ++p) {
    for (int i = 1; i <= kSamplesPerPiece; ++i) {
      const double x = xs[p] + (xs[p + 1] - xs[p]) * i / kSamplesPerPiece;
      if (narrower(x) != inside) {
        // A crossing at a breakpoint (a narrowing's edge) is that breakpoint: a raised cosine
        // leaves its base radius tangentially, so r(x) stays within the 1e-12 for ~1e-6 of
        // its length inside the edge, and the bisection stops there.
        double at = crossing(previous, x);
        for (const double edge : {xs[p], xs[p + 1]})
          if (std::abs(at - edge) <= 1e-4 * (xs[p + 1] - xs[p])) at = edge;
        if (inside) stretches.push_back({begin, at});
        begin = at;
        inside = !inside;
      }
      previous = x;
    }
  }
  if (inside) stretches.push_back({begin, length_});
  return stretches;
}

// Raised cosine: r = r0 - (r0 - rmin)(1 - cos(2 pi (x - a)/L))/2 on [a, a + L] (docs/model.md 3);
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
  const auto add = [&](const Shape& sh) {
    const double u = (x - sh.nw.start_m) / sh.nw.length_m;
    if (u <= 0.0 || u >= 1.0) return;
    const double c = std::cos(two_pi * u);
    r.value -= sh.depth * (1.0 - c);
    r.d1 -= sh.depth_w * std::sin(two_pi * u);
    r.d2 -= sh.depth_w2 * c;
  };
  // A few narrowings are quicker to go through than to look up (the paper's pipe has one).
  if (narrowings_.size() <= kScanned) {
    for (const Shape& sh : narrowings_) add(sh);
    return r;
  }
  // Else only those that overlap x, in the config's order: the sum adds the same terms in
  // the same order as one over all of them, skipping only terms it would skip.
  Found found;
  overlapping(0, spans_.size(), x, found);
  for (const std::uint32_t i : found.sorted()) add(narrowings_[i]);
  return r;
}

std::array<double, 2> Pipe::narrowest() const {
  double lo = 0.0, hi = length_;
  for (const Shape& sh : narrowings_) {
    lo = std::min(lo, sh.nw.start_m);
    hi = std::max(hi, sh.nw.start_m + sh.nw.length_m);
  }
  std::array<double, 2> best{0.0, radius(0.0)};
  auto consider = [&](double x) {
    const double r = radius(x);
    if (r < best[1]) best = {x, r};
  };
  for (const Shape& sh : narrowings_) consider(sh.nw.start_m + 0.5 * sh.nw.length_m);
  const std::vector<double> xs = pieces(lo, hi);
  for (std::size_t p = 0; p + 1 < xs.size(); ++p)
    for (int i = 0; i <= kSamplesPerPiece; ++i) consider(xs[p] + (xs[p + 1] - xs[p]) * i / kSamplesPerPiece);
  return best;
}

}  // namespace wormtune
