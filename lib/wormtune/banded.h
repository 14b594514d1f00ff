// A square banded matrix and its LU factorisation with partial pivoting: the step's Newton
// and projection systems are banded, so a solve costs O(size).
//
// Written out rather than calling LAPACK's dgbsv: for bands this narrow the BLAS calls
// inside dgbsv cost more than the arithmetic, and which BLAS the machine provides (ATLAS,
// OpenBLAS, reference) would change the rounding, so results would not be bit-identical
// across machines. This is dgbtf2/dgbtrs in plain loops, with the band widths fixed at
// compile time so that the inner loops have a fixed length.
#pragma once

#include <span>
#include <vector>

namespace wormtune {

// KL sub- and KU superdiagonals.
//
// Unknowns can be switched off (set_active): their rows and columns are dropped, adds to
// them are ignored, and they solve to zero. Dropping keeps the order, so the band stays
// within its limits; the step uses it to leave out the forces of free segments.
template <int KL, int KU>
class BandedMatrix {
 public:
  explicit BandedMatrix(int size);

  void set_active(std::span<const char> active);  // one flag per unknown
  void clear();                                   // all entries to zero
  void add(int row, int col, double value) {
    const int r = slot_[row], c = slot_[col];
    if (r >= 0 && c >= 0) ab_[index(r, c)] += value;
  }
  // Entry (row, col) before factor(); zero outside the band or for an inactive unknown.
  double at(int row, int col) const {
    const int r = slot_[row], c = slot_[col];
    return (r < 0 || c < 0 || r - c > KL || c - r > KU) ? 0.0 : ab_[index(r, c)];
  }
  // Overwrites A with its LU factors; false if A is singular. The factors serve any number
  // of solves, until the next clear().
  bool factor();
  // Solves A x = b in place with the factors (b becomes x, zero for inactive unknowns).
  void solve(std::span<double> b);
  int size() const { return n_; }

 private:
  // Column-major band storage with KL extra rows above for the fill-in of pivoting, and KL
  // zero columns before the first and KU after the last active one, so that the row-wise
  // sweeps of substitute() read whole band widths.
  static constexpr int ldab = 2 * KL + KU + 1;
  static int index(int row, int col) { return (col + KL) * ldab + KL + KU + row - col; }
  static constexpr int pad = KL + KU;  // room on either side of a right-hand side
  // Column c of the band is contiguous: entry (i, c) at column(c)[i].
  double* column(int c) { return ab_.data() + index(0, c); }
  const double* column(int c) const { return ab_.data() + index(0, c); }
  void substitute(double* b) const;
  void substitute_interchanged(double* b) const;
  int n_;
  int m_;                      // active unknowns
  int upper_ = KU;             // U's upper bandwidth after the interchanges of factor()
  bool interchanged_ = false;  // whether factor() interchanged any rows
  std::vector<int> slot_;      // unknown -> its index among the active ones, or -1
  std::vector<int> unknown_;   // the inverse: index among the active ones -> unknown
  std::vector<double> ab_;
  std::vector<int> pivots_;
  std::vector<double> inverse_pivots_;  // 1 / U's diagonal
  std::vector<double> packed_;
};

}  // namespace wormtune
