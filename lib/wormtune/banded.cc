#include "wormtune/banded.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace wormtune {

template <int KL, int KU>
BandedMatrix<KL, KU>::BandedMatrix(int size)
    : n_(size),
      m_(size),
      slot_(size),
      unknown_(size),
      ab_(static_cast<std::size_t>(ldab) * (size + KL + KU), 0.0),
      pivots_(size),
      inverse_pivots_(size),
      packed_(size + 2 * pad, 0.0) {
  for (int i = 0; i < n_; ++i) slot_[i] = unknown_[i] = i;
}

template <int KL, int KU>
void BandedMatrix<KL, KU>::set_active(std::span<const char> active) {
  m_ = 0;
  for (int i = 0; i < n_; ++i) {
    slot_[i] = active[i] ? m_ : -1;
    if (active[i]) unknown_[m_++] = i;
  }
}

template <int KL, int KU>
void BandedMatrix<KL, KU>::clear() {
  // Columns 0 to m + KU - 1; the KL before the first are never written.
  std::fill(ab_.begin() + ldab * KL, ab_.begin() + static_cast<std::ptrdiff_t>(ldab) * (m_ + KL + KU), 0.0);
}

template <int KL, int KU>
void BandedMatrix<KL, KU>::solve(std::span<double> b) {
  double* x = packed_.data() + pad;
  for (int r = 0; r < m_; ++r) x[r] = b[unknown_[r]];
  substitute(x);
  std::fill(b.begin(), b.begin() + n_, 0.0);
  for (int r = 0; r < m_; ++r) b[unknown_[r]] = x[r];
}

// A = P L U, column by column. As in dgbtf2, `reach` is the last column that row
// interchanges have filled in so far: without interchanges U keeps A's upper bandwidth and
// the update touches half the columns. The pivot stays on the diagonal unless an entry below
// it is more than a hundred times larger (threshold partial pivoting): the step's matrices
// rarely need interchanges (none in the paper case), so only the largest size is sought
// first, and where it is only if the diagonal fails the test.
// The pivot search and the elimination run over all KL rows below the pivot even in the
// last columns: the storage holds them, and they are zero there (clear()), so they stay zero.
template <int KL, int KU>
bool BandedMatrix<KL, KU>::factor() {
  constexpr double threshold = 0.01;
  const int n = m_;
  int reach = 0;
  upper_ = KU;
  interchanged_ = false;
  for (int j = 0; j < n; ++j) {
    double* cj = column(j);
    double biggest = 0.0;
    for (int i = j + 1; i <= j + KL; ++i) biggest = std::max(biggest, std::abs(cj[i]));
    int p = j;
    if (biggest > 0.0 && !(std::abs(cj[j]) >= threshold * biggest))  // rare: the first entry that large
      while (std::abs(cj[++p]) != biggest) {
      }
    pivots_[j] = p;
    if (cj[p] == 0.0) return false;
    reach = std::max(reach, std::min(n - 1, p + KU));
    upper_ = std::max(upper_, reach - j);
    if (p != j) {
      interchanged_ = true;
      for (int c = j; c <= reach; ++c) std::swap(column(c)[j], column(c)[p]);
    }
    const double inv = inverse_pivots_[j] = 1.0 / cj[j];
    double l[KL];
    for (int i = 0; i < KL; ++i) l[i] = cj[j + 1 + i] *= inv;
    for (int c = j + 1; c <= reach; ++c) {
      double* cc = column(c) + j + 1;
      const double u = cc[-1];
      if (u == 0.0) continue;  // half of them: the band is sparse inside
      for (int i = 0; i < KL; ++i) cc[i] -= l[i] * u;
    }
  }
  return true;
}

// Without interchanges, both sweeps go row by row: row i's entries in the columns k to
// either side are d[-+k (ldab - 1)] from its diagonal entry d, and the last values solved
// stay in registers (w[k - 1] is the one k rows back), so that from one row to the next the
// chain is a multiply and subtract, not also a store and reload as in the column sweeps of
// substitute_interchanged(). Each row subtracts its terms in the column sweeps' order, which
// gives the same bits. The zero columns around the band stand in for the missing rows.
template <int KL, int KU>
void BandedMatrix<KL, KU>::substitute(double* b) const {
  if (interchanged_) return substitute_interchanged(b);
  const int n = m_;
  constexpr int stride = ldab - 1;
  double w[std::max(KL, KU)] = {};
  auto shift_in = [&](double value, int width) {
    for (int k = width - 1; k >= 1; --k) w[k] = w[k - 1];
    w[0] = value;
  };
  for (int i = 0; i < n; ++i) {
    const double* d = column(i) + i;
    double s = b[i];
    for (int k = KL; k >= 1; --k) s -= d[-k * stride] * w[k - 1];
    b[i] = s;
    shift_in(s, KL);
  }
  std::fill(std::begin(w), std::end(w), 0.0);
  for (int i = n - 1; i >= 0; --i) {
    const double* d = column(i) + i;
    double s = b[i];
    for (int k = KU; k >= 1; --k) s -= d[k * stride] * w[k - 1];
    b[i] = s * inverse_pivots_[i];
    shift_in(b[i], KU);
  }
}

// With interchanges, as dgbtrs: column by column. b has `pad` entries of room on either
// side, so that both sweeps run over whole band widths (fixed-length loops, which the
// compiler unrolls): the factors' storage beyond the matrix is zero, so the room only ever
// gets zeros added.
template <int KL, int KU>
void BandedMatrix<KL, KU>::substitute_interchanged(double* b) const {
  const int n = m_;
  // Forward: the interchanges and L.
  for (int j = 0; j < n; ++j) {
    if (pivots_[j] != j) std::swap(b[j], b[pivots_[j]]);
    const double* cj = column(j);
    for (int i = j + 1; i <= j + KL; ++i) b[i] -= cj[i] * b[j];
  }
  // Back: U, whose bandwidth interchanges may have grown up to KL + KU.
  for (int j = n - 1; j >= 0; --j) {
    const double* cj = column(j);
    b[j] *= inverse_pivots_[j];
    for (int i = j - upper_; i < j; ++i) b[i] -= cj[i] * b[j];
  }
}

// The stepper's band (stepper.cc: 6 below and above).
template class BandedMatrix<6, 6>;

}  // namespace wormtune
