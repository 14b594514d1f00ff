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
      ab_(static_cast<std::size_t>(ldab) * size, 0.0),
      pivots_(size),
      inverse_pivots_(size),
      packed_(size + 2 * pad, 0.0) {
  for (int i = 0; i < n_; ++i) slot_[i] = i;
}

template <int KL, int KU>
void BandedMatrix<KL, KU>::set_active(std::span<const char> active) {
  m_ = 0;
  for (int i = 0; i < n_; ++i) slot_[i] = active[i] ? m_++ : -1;
}

template <int KL, int KU>
void BandedMatrix<KL, KU>::clear() {
  std::fill(ab_.begin(), ab_.begin() + static_cast<std::ptrdiff_t>(ldab) * m_, 0.0);
}

template <int KL, int KU>
void BandedMatrix<KL, KU>::solve(std::span<double> b) {
  double* x = packed_.data() + pad;
  for (int i = 0; i < n_; ++i)
    if (slot_[i] >= 0) x[slot_[i]] = b[i];
  substitute(x);
  for (int i = 0; i < n_; ++i) b[i] = slot_[i] >= 0 ? x[slot_[i]] : 0.0;
}

// A = P L U, column by column; column c of the band is contiguous: entry (i, c) at
// col(c)[i]. As in dgbtf2, `reach` is the last column that row interchanges have filled
// in so far: without interchanges U keeps A's upper bandwidth and the update touches half
// the columns. The pivot stays on the diagonal unless an entry below it is more than a hundred
// times larger (threshold partial pivoting): the step's matrices rarely need interchanges.
// The elimination runs over all KL rows below the pivot even in the last columns: the
// storage holds them, and they are zero there (clear()), so they stay zero.
template <int KL, int KU>
bool BandedMatrix<KL, KU>::factor() {
  constexpr double threshold = 0.01;
  const int n = m_;
  auto col = [&](int c) { return ab_.data() + static_cast<std::ptrdiff_t>(c) * ldab + KL + KU - c; };
  int reach = 0;
  upper_ = KU;
  interchanged_ = false;
  for (int j = 0; j < n; ++j) {
    double* cj = col(j);
    const int last = std::min(n - 1, j + KL);
    int p = j;
    double biggest = 0.0;
    for (int i = j + 1; i <= last; ++i)
      if (std::abs(cj[i]) > biggest) biggest = std::abs(cj[i]), p = i;
    if (std::abs(cj[j]) >= threshold * biggest) p = j;
    pivots_[j] = p;
    if (cj[p] == 0.0) return false;
    reach = std::max(reach, std::min(n - 1, p + KU));
    upper_ = std::max(upper_, reach - j);
    if (p != j) {
      interchanged_ = true;
      for (int c = j; c <= reach; ++c) std::swap(col(c)[j], col(c)[p]);
    }
    const double inv = inverse_pivots_[j] = 1.0 / cj[j];
    double l[KL];
    for (int i = 0; i < KL; ++i) l[i] = cj[j + 1 + i] *= inv;
    for (int c = j + 1; c <= reach; ++c) {
      double* cc = col(c) + j + 1;
      const double u = cc[-1];
      if (u == 0.0) continue;  // half of them: the band is sparse inside
      for (int i = 0; i < KL; ++i) cc[i] -= l[i] * u;
    }
  }
  return true;
}

// b has `pad` entries of room on either side, so that both sweeps run over whole band
// widths (fixed-length loops, which the compiler unrolls): the factors' storage beyond the
// matrix is zero, so the room only ever gets zeros added.
template <int KL, int KU>
void BandedMatrix<KL, KU>::substitute(double* b) const {
  const int n = m_;
  auto col = [&](int c) { return ab_.data() + static_cast<std::ptrdiff_t>(c) * ldab + KL + KU - c; };
  // Forward: the interchanges and L.
  for (int j = 0; j < n; ++j) {
    if (pivots_[j] != j) std::swap(b[j], b[pivots_[j]]);
    const double* cj = col(j);
    for (int i = j + 1; i <= j + KL; ++i) b[i] -= cj[i] * b[j];
  }
  // Back: U, whose bandwidth interchanges may have grown up to KL + KU.
  for (int j = n - 1; j >= 0; --j) {
    const double* cj = col(j);
    b[j] *= inverse_pivots_[j];
    if (interchanged_)
      for (int i = j - upper_; i < j; ++i) b[i] -= cj[i] * b[j];
    else
      for (int i = j - KU; i < j; ++i) b[i] -= cj[i] * b[j];
  }
}

// The stepper's band (stepper.cc: 6 below and above).
template class BandedMatrix<6, 6>;

}  // namespace wormtune
