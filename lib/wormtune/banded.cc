#include "wormtune/banded.h"

#include <algorithm>

extern "C" void dgbsv_(const int* n, const int* kl, const int* ku, const int* nrhs, double* ab,
                       const int* ldab, int* ipiv, double* b, const int* ldb, int* info);

namespace wormtune {

BandedMatrix::BandedMatrix(int size, int lower, int upper)
    : n_(size), kl_(lower), ku_(upper), ldab_(2 * lower + upper + 1),
      ab_(static_cast<std::size_t>(ldab_) * size, 0.0), pivots_(size) {}

void BandedMatrix::clear() { std::fill(ab_.begin(), ab_.end(), 0.0); }

bool BandedMatrix::solve(std::span<double> b) {
  const int nrhs = 1;
  int info = 0;
  dgbsv_(&n_, &kl_, &ku_, &nrhs, ab_.data(), &ldab_, pivots_.data(), b.data(), &n_, &info);
  return info == 0;
}

}  // namespace wormtune
