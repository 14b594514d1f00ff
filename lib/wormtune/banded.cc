#include "wormtune/banded.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace wormtune {

BandedMatrix::BandedMatrix(int size, int lower, int upper)
    : n_(size), kl_(lower), ku_(upper), ldab_(2 * lower + upper + 1),
      ab_(static_cast<std::size_t>(ldab_) * size, 0.0), pivots_(size) {}

void BandedMatrix::clear() { std::fill(ab_.begin(), ab_.end(), 0.0); }

// Column c of the band is contiguous: entry (i, c) at col(c)[i].
bool BandedMatrix::solve(std::span<double> b) {
  const int upper = kl_ + ku_;  // U's bandwidth after row interchanges
  auto col = [&](int c) { return ab_.data() + static_cast<std::ptrdiff_t>(c) * ldab_ + kl_ + ku_ - c; };
  // Factor: A = P L U, column by column.
  for (int j = 0; j < n_; ++j) {
    double* cj = col(j);
    const int last = std::min(n_ - 1, j + kl_);
    int p = j;
    for (int i = j + 1; i <= last; ++i)
      if (std::abs(cj[i]) > std::abs(cj[p])) p = i;
    pivots_[j] = p;
    const double pivot = cj[p];
    if (pivot == 0.0) return false;
    const int right = std::min(n_ - 1, j + upper);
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
  for (int j = 0; j < n_; ++j) {
    if (pivots_[j] != j) std::swap(b[j], b[pivots_[j]]);
    const double* cj = col(j);
    const int last = std::min(n_ - 1, j + kl_);
    for (int i = j + 1; i <= last; ++i) b[i] -= cj[i] * b[j];
  }
  // Back: U.
  for (int j = n_ - 1; j >= 0; --j) {
    const double* cj = col(j);
    b[j] /= cj[j];
    const int first = std::max(0, j - upper);
    for (int i = first; i < j; ++i) b[i] -= cj[i] * b[j];
  }
  return true;
}

}  // namespace wormtune
