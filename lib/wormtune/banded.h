// A square banded matrix and its LU solve with partial pivoting: the step's Newton and
// projection systems are banded, so a solve costs O(size).
//
// Written out rather than calling LAPACK's dgbsv: for bands this narrow the BLAS calls
// inside dgbsv cost more than the arithmetic, and which BLAS the machine provides (ATLAS,
// OpenBLAS, reference) would change the rounding, so results would not be bit-identical
// across machines. This is the same algorithm (dgbtf2/dgbtrs) in plain loops.
#pragma once

#include <span>
#include <vector>

namespace wormtune {

class BandedMatrix {
 public:
  BandedMatrix(int size, int lower, int upper);

  void clear();                                  // all entries to zero
  void add(int row, int col, double value) { ab_[index(row, col)] += value; }
  // Entry (row, col) before solve(); zero outside the band.
  double at(int row, int col) const {
    return (row - col > kl_ || col - row > ku_) ? 0.0 : ab_[index(row, col)];
  }
  // Solves A x = b in place (b becomes x); A is overwritten by its factors.
  // Returns false if A is singular.
  bool solve(std::span<double> b);
  int size() const { return n_; }

 private:
  // Column-major band storage with kl extra rows above for the fill-in of pivoting.
  int index(int row, int col) const { return col * ldab_ + kl_ + ku_ + row - col; }
  int n_, kl_, ku_, ldab_;
  std::vector<double> ab_;
  std::vector<int> pivots_;
};

}  // namespace wormtune
