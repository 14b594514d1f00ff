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

//
// Unknowns can be switched off (set_active): their rows and columns are dropped, adds to
// them are ignored, and they solve to zero. Dropping keeps the order, so the band stays
// within its limits; the step uses it to leave out the forces of free segments.
class BandedMatrix {
 public:
  BandedMatrix(int size, int lower, int upper);

  void set_active(std::span<const char> active);  // one flag per unknown
  void clear();                                   // all entries to zero
  void add(int row, int col, double value) {
    const int r = slot_[row], c = slot_[col];
    if (r >= 0 && c >= 0) ab_[index(r, c)] += value;
  }
  // Entry (row, col) before solve(); zero outside the band or for an inactive unknown.
  double at(int row, int col) const {
    const int r = slot_[row], c = slot_[col];
    return (r < 0 || c < 0 || r - c > kl_ || c - r > ku_) ? 0.0 : ab_[index(r, c)];
  }
  // Solves A x = b in place (b becomes x, zero for inactive unknowns); A is overwritten by
  // its factors. Returns false if A is singular.
  bool solve(std::span<double> b);
  int size() const { return n_; }

 private:
  // Column-major band storage with kl extra rows above for the fill-in of pivoting.
  int index(int row, int col) const { return col * ldab_ + kl_ + ku_ + row - col; }
  bool factor_and_solve(std::span<double> b);
  int n_, kl_, ku_, ldab_;
  int m_;                      // active unknowns
  std::vector<int> slot_;      // unknown -> its index among the active ones, or -1
  std::vector<double> ab_;
  std::vector<int> pivots_;
  std::vector<double> packed_;
};

}  // namespace wormtune
