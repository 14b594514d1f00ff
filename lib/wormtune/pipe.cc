#include "wormtune/pipe.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <queue>
#include <span>

namespace wormtune {

namespace {
constexpr double two_pi = 2.0 * std::numbers::pi;
// Samples this fine come within 1e-5 of a raised cosine's depth of its extreme (and of
// a sum's, spaced by its shortest raised cosine's length / 512: h^2 r''/8 < 1e-5 depth).
constexpr int kSamplesPerPiece = 512;
// Up to this many narrowings jet goes through them all rather than through their index.
constexpr std::size_t kScanned = 8;
// Where up to this many narrowings cover x, validation sums them exactly (jet); where more
// do, it takes their sum from PipeSumTree's polynomials.
constexpr int kSummedExactly = 8;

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
  std::vector<PipeSumTree::Term> terms;
  for (const Narrowing& nw : config.narrowings) {
    const double depth = 0.5 * (base_radius_ - nw.min_radius_m), w = two_pi / nw.length_m;
    narrowings_.push_back({nw, depth, depth * w, depth * w * w});
    terms.push_back({nw.start_m, nw.length_m, depth});
    // jet's test 0 < (x - start)/length < 1 holds only where start <= x <= start + length
    // as rounded (rounding is monotonic), whatever the length's sign.
    const double a = nw.start_m, b = nw.start_m + nw.length_m;
    spans_.push_back({std::min(a, b), std::max(a, b), 0.0, static_cast<std::uint32_t>(spans_.size())});
  }
  std::sort(spans_.begin(), spans_.end(), [](const Span& p, const Span& q) { return p.lo < q.lo; });
  index_spans(0, spans_.size());
  if (table_.empty()) sums_ = PipeSumTree(terms, kSummedExactly);  // a table's jet has no narrowings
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

std::vector<Pipe::Piece> Pipe::pieces(double lo, double hi) const {
  std::vector<double> xs{lo, hi};
  for (const auto& row : table_) xs.push_back(row[0]);
  for (const Span& span : spans_) {
    xs.push_back(span.lo);
    xs.push_back(span.hi);
  }
  std::erase_if(xs, [&](double x) { return x < lo || x > hi; });
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  // No breakpoint lies inside a piece, so the narrowings that cover it are those begun by
  // its start and not ended before its end: a sweep over the spans sorted by start keeps
  // them in a heap by length, dropping the ended ones once they come to its top, and counts
  // them by the ends passed.
  struct Active {
    double length, end;
    std::uint32_t index;
    bool operator>(const Active& o) const { return length > o.length; }
  };
  std::priority_queue<Active, std::vector<Active>, std::greater<>> covering;
  std::vector<double> ends;
  for (const Span& span : spans_) ends.push_back(span.hi);
  std::sort(ends.begin(), ends.end());
  std::size_t next = 0;
  // A piece is sampled at most its shortest covering raised cosine's length / 512 apart;
  // one shorter than that is sampled together with its neighbours, once at the end of the
  // group, which stays within each member's spacing: piled narrowings' many short pieces
  // cost no more samples than the stretch they make.
  std::vector<Piece> out;
  double group_spacing = 0.0;  // > 0 while out.back() is such a group
  for (std::size_t p = 0; p + 1 < xs.size(); ++p) {
    const double a = xs[p], b = xs[p + 1];
    for (; next < spans_.size() && spans_[next].lo <= a; ++next)
      covering.push({spans_[next].hi - spans_[next].lo, spans_[next].hi, spans_[next].index});
    const auto ended = std::lower_bound(ends.begin(), ends.end(), b) - ends.begin();
    while (!covering.empty() && covering.top().end < b) covering.pop();
    if (!table_.empty() || covering.empty()) {  // a table's linear piece, or the base radius
      out.push_back({a, b, table_.empty() ? 1 : kSamplesPerPiece, -1});
      group_spacing = 0.0;
      continue;
    }
    const double spacing = covering.top().length / kSamplesPerPiece;
    if (b - a >= spacing) {
      out.push_back({a, b, static_cast<int>(std::min(std::ceil((b - a) / spacing), double{kSamplesPerPiece})),
                     next - ended == 1 ? static_cast<int>(covering.top().index) : -1});
      group_spacing = 0.0;
    } else if (group_spacing > 0.0 && b - out.back().lo <= std::min(group_spacing, spacing)) {
      out.back().hi = b;
      group_spacing = std::min(group_spacing, spacing);
    } else {
      out.push_back({a, b, 1, -1});
      group_spacing = spacing;
    }
  }
  return out;
}

// Samples each piece (pieces()) and places every crossing of the entrance radius by
// bisection, to round-off.
std::vector<std::array<double, 2>> Pipe::narrower_stretches() const {
  // Narrower by more than round-off: a narrowing and a widening that cancel make none.
  const double entrance = radius(0.0), below = entrance * (1.0 - 1e-12);
  const auto narrower = [&](double x) { return sampled_radius(x) < below; };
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
  bool inside = narrower(0.0);
  double begin = 0.0, previous = 0.0;
  for (const Piece& piece : pieces(0.0, length_)) {
    for (int i = 1; i <= piece.samples; ++i) {
      const double x = piece.lo + (piece.hi - piece.lo) * i / piece.samples;
      if (narrower(x) != inside) {
        // A crossing at a breakpoint (a narrowing's edge) is that breakpoint: a raised cosine
        // leaves its base radius tangentially, so r(x) stays within the 1e-12 for ~1e-6 of
        // its length inside the edge, and the bisection stops there.
        double at = crossing(previous, x);
        for (const double edge : {piece.lo, piece.hi})
          if (std::abs(at - edge) <= 1e-4 * (piece.hi - piece.lo)) at = edge;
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

double Pipe::sampled_radius(double x) const {
  if (const std::optional<double> sum = sums_.sum(x)) return base_radius_ - *sum;
  return radius(x);
}

std::array<double, 2> Pipe::narrowest() const {
  double lo = 0.0, hi = length_;
  for (const Shape& sh : narrowings_) {
    lo = std::min(lo, sh.nw.start_m);
    hi = std::max(hi, sh.nw.start_m + sh.nw.length_m);
  }
  std::array<double, 2> best{0.0, sampled_radius(0.0)};
  auto consider = [&](double x) {
    const double r = sampled_radius(x);
    if (r < best[1]) best = {x, r};
  };
  // A narrowing's centre, where it alone covers it, is its narrowest place exactly.
  const std::vector<Piece> sampled = pieces(lo, hi);
  std::vector<bool> alone(narrowings_.size(), false);
  for (const Piece& piece : sampled) {
    if (piece.only < 0) continue;
    const Narrowing& nw = narrowings_[piece.only].nw;
    const double centre = nw.start_m + 0.5 * nw.length_m;
    if (centre >= piece.lo && centre <= piece.hi) alone[piece.only] = true;
  }
  for (std::size_t i = 0; i < narrowings_.size(); ++i)
    if (alone[i]) consider(narrowings_[i].nw.start_m + 0.5 * narrowings_[i].nw.length_m);
  for (const Piece& piece : sampled)
    for (int i = 0; i <= piece.samples; ++i) consider(piece.lo + (piece.hi - piece.lo) * i / piece.samples);
  return {best[0], radius(best[0])};
}

}  // namespace wormtune
