// The sum of many overlapping raised cosines, approximated for validating a pipe: on every
// piece between two of their edges that more than a few of them cover, one Chebyshev
// polynomial of their sum, so that a sample costs kDegree + 1 terms instead of one a
// raised cosine covering it (many short narrowings inside many long ones made validation
// quadratic). Pipe::jet, which the simulator calls, stays the exact sum.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace wormtune {

class PipeSumTree {
 public:
  // depth (1 - cos(2 pi (x - start)/length)) for x strictly between start and start + length,
  // else 0: a narrowing's term (negative depth: a widening's), as Pipe::jet computes it.
  struct Term {
    double start, length, depth;
  };
  // Interpolating a raised cosine over at most its one period at degree m errs by at most
  // pi^(m+1) / (2^m (m+1)!) of its depth: 5.1e-16 at 20, below the round-off of the sum.
  static constexpr int kDegree = 20;

  // Tabulates the pieces that more than `fewest` terms cover, if any: each term is added
  // into the O(log n) nodes of a segment tree over the pieces that its support covers
  // wholly (each node's sum tabulated at its Chebyshev points), and every node's polynomial
  // is handed down to its children's, so each piece's is the sum of all the terms over it.
  PipeSumTree(const std::vector<Term>& terms, int fewest);
  PipeSumTree() = default;  // of no terms: sum() has none

  // The sum of the terms at x, to within 1e-12 of the sum of their |depth| for terms long
  // beside the doubles' spacing at x (docs/guarantees.md), if more than `fewest` cover the
  // piece of x; else none (sum them).
  std::optional<double> sum(double x) const;

  // The raised cosines evaluated to build it: at most (kDegree + 1) x 2 log2(pieces) a term.
  std::size_t evaluations() const { return evaluations_; }

 private:
  static constexpr int kPoints = kDegree + 1;
  std::vector<double> edges_;          // the terms' edges, sorted, distinct: piece j is [edges_[j], edges_[j+1]]
  std::vector<int> piece_offset_;      // a piece's polynomial's coefficients in coefficients_, or -1 (few cover it)
  std::vector<double> coefficients_;   // kPoints a tabulated piece, Chebyshev coefficients on its interval
  std::size_t evaluations_ = 0;
};

}  // namespace wormtune
