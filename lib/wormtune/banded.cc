#include "wormtune/banded.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace wormtune {

BandedMatrix::BandedMatrix(int size, int lower, int upper)
    : n_(size), kl_(lower), ku_(upper), ldab_(2 * lower + upper + 1), m_(size), slot_(size),
      ab_(static_cast<std::size_t>(ldab_) * size, 0.0), pivots_(size), packed_(size) {
  for (int i = 0; i < n_; ++i) slot_[i] = i;
}

void BandedMatrix::set_active(std::span<const char> active) {
  m_ = 0;
  for (int i = 0; i < n_; ++i) slot_[i] = active[i] ? m_++ : -1;
}

void BandedMatrix::clear() { std::fill(ab_.begin(), ab_.begin() + static_cast<std::ptrdiff_t>(ldab_) * m_, 0.0); }

bool BandedMatrix::solve(std::span<double> b) {
  for (int i = 0; i < n_; ++i)
    if (slot_[i] >= 0) packed_[slot_[i]] = b[i];
  if (!factor_and_solve(std::span<double>(packed_.data(), m_))) return false;
  for (int i = 0; i < n_; ++i) b[i] = slot_[i] >= 0 ? packed_[slot_[i]] : 0.0;
  return true;
}

// Column c of the band is contiguous: entry (i, c) at col(c)[i].
bool BandedMatrix::factor_and_solve(std::span<double> b) {
  const int n = m_;  // the active system
  const int upper = kl_ + ku_;  // U's bandwidth after row interchanges
  auto col = [&](int c) { return ab_.data() + static_cast<std::ptrdiff_t>(c) * ldab_ + kl_ + ku_ - c; };
  // Factor: A = P L U, column by column.
  for (int j = 0; j < n; ++j) {
    double* cj = col(j);
    const int last = std::min(n - 1, j + kl_);
    int p = j;
    for (int i = j + 1; i <= last; ++i)
      if (std::abs(cj[i]) > std::abs(cj[p])) p = i;
    pivots_[j] = p;
    const double pivot = cj[p];
    if (pivot == 0.0) return false;
    const int right = std::min(n - 1, j + upper);
    if (p != j)
      for (int c = j; c <= right; ++c) std::swap(col(c)[j], col(c)[p]);
    const double inv = 1.0 / pivot;
    for (int i = j + 1; i <= last; ++i) cj[i] *= inv;
    for (int c = j + 1; c <= right; ++c) {
      double* cc = col(c);
      const double u = cc[j];
      if (u == 0.0) continue;
      for (int i = j + 1; i <= last; ++i) cc[i] -= cj[i] * u;
    }
  }
  // Forward: apply the interchanges and L.
  for (int j = 0; j < n; ++j) {
    if (pivots_[j] != j) std::swap(b[j], b[pivots_[j]]);
    const double* cj = col(j);
    const int last = std::min(n - 1, j + kl_);
    for (int i = j + 1; i <= last; ++i) b[i] -= cj[i] * b[j];
  }
  // Back: U.
  for (int j = n - 1; j >= 0; --j) {
    const double* cj = col(j);
    b[j] /= cj[j];
    const int first = std::max(0, j - upper);
    for (int i = first; i < j; ++i) b[i] -= cj[i] * b[j];
  }
  return true;
}

}  // namespace wormtune
