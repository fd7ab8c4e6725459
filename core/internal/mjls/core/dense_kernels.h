#pragma once

// The fixed-size dense kernels of the batched verdicts (batch_stability.h,
// row_family_stability.h): an unrolled LU, a Cholesky test of a shifted packed
// symmetric matrix, and the power-of-2 balancing shared by a loop's modes.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace mjls::core {

namespace internal {

// Fixed-size dense kernels of the verdict path (D, N compile-time sizes). For
// these sizes Eigen's PartialPivLU takes its blocked path (D > 16: packing and
// GEMM calls on 20×20) and its LLT a generic loop; these are the same
// algorithms (right-looking LU with partial pivoting, Cholesky), unrolled by
// the compiler, so the same error bounds hold.

/// LU with partial pivoting of a D×D matrix, column-major, in place.
template <int D>
struct SmallLu {
  double a[D * D];
  int pivot[D];

  /// Factors I − T/ρ (T column-major, D×D).
  void FactorShiftedIdentity(const double* T, double rho) {
    const double inv = 1.0 / rho;
    for (int k = 0; k < D * D; ++k) a[k] = -T[k] * inv;
    for (int k = 0; k < D; ++k) a[k * D + k] += 1.0;
    Factor();
  }

  /// Factors the matrix already stored in `a`.
  void Factor() {
    for (int k = 0; k < D; ++k) {
      const int p = PivotRow(a + k * D, k);
      pivot[k] = p;
      if (p != k)
        for (int j = 0; j < D; ++j) std::swap(a[j * D + k], a[j * D + p]);
      const double scale = 1.0 / a[k * D + k];  // ±inf for a singular matrix: caught by the caller's finite check
      for (int i = k + 1; i < D; ++i) a[k * D + i] *= scale;
      for (int j = k + 1; j < D; ++j) {
        const double f = a[j * D + k];
        for (int i = k + 1; i < D; ++i) a[j * D + i] -= a[k * D + i] * f;
      }
    }
  }

  // The first row i ≥ k of the column with the largest |column[i]| (as
  // Eigen's): the maximum by independent partial maxima (a serial
  // compare-and-select chain costs more than the whole update), then its index.
  static int PivotRow(const double* column, int k) {
    double m[4] = {0.0, 0.0, 0.0, 0.0};
    int i = k;
    for (; i + 4 <= D; i += 4)
      for (int l = 0; l < 4; ++l) m[l] = std::max(m[l], std::abs(column[i + l]));
    for (; i < D; ++i) m[0] = std::max(m[0], std::abs(column[i]));
    const double best = std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
    for (i = k; i < D; ++i)
      if (std::abs(column[i]) == best) return i;
    return k;  // a NaN column: any row; the caller's finite check refuses the solution
  }

  /// x ← (LU)⁻¹ x.
  void Solve(double* x) const {
    for (int k = 0; k < D; ++k) std::swap(x[k], x[pivot[k]]);
    for (int k = 0; k < D; ++k)
      for (int i = k + 1; i < D; ++i) x[i] -= a[k * D + i] * x[k];
    for (int k = D - 1; k >= 0; --k) {
      x[k] /= a[k * D + k];
      for (int i = 0; i < k; ++i) x[i] -= a[k * D + i] * x[k];
    }
  }
};

/// Whether S − shift·I ≻ 0 for the symmetric N×N matrix S stored packed
/// (rows of the upper triangle, as SymmetricKronecker's basis): Cholesky.
template <int N>
bool ShiftedPositiveDefinite(const double* packed, double shift) {
  double L[N][N];
  for (int r = 0, k = 0; r < N; ++r)
    for (int c = r; c < N; ++c, ++k) L[c][r] = packed[k] - (r == c ? shift : 0.0);
  for (int j = 0; j < N; ++j) {
    double d = L[j][j];
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    if (!(d > 0.0)) return false;
    L[j][j] = std::sqrt(d);
    const double inv = 1.0 / L[j][j];
    for (int i = j + 1; i < N; ++i) {
      double v = L[i][j];
      for (int k = 0; k < j; ++k) v -= L[i][k] * L[j][k];
      L[i][j] = v * inv;
    }
  }
  return true;
}

/// The diagonal similarity D (exact powers of 2, *scale) that balances Σ|A_i|
/// (Parlett & Reinsch, LAPACK's dgebal; *sum is workspace). Radii and
/// verdicts are invariant under it; physical states of very different scales
/// (N, N/s, rad) otherwise make I − 𝒯/ρ look ill-conditioned far from the boundary.
template <typename MatN, typename VecN>
void BalancingScales(const std::vector<MatN>& A, MatN* sum, VecN* scale) {
  const Eigen::Index n = A[0].rows();
  *sum = A[0].cwiseAbs();
  for (std::size_t i = 1; i < A.size(); ++i) *sum += A[i].cwiseAbs();
  scale->setOnes(n);
  for (int sweep = 0, changed = 1; changed && sweep < 20; ++sweep) {
    changed = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
      const double c = sum->col(k).sum() - (*sum)(k, k), r = sum->row(k).sum() - (*sum)(k, k);
      if (!(c > 0.0) || !(r > 0.0)) continue;
      double f = 1.0, cc = c, rr = r;
      while (cc < rr / 2.0) { cc *= 2.0; rr /= 2.0; f *= 2.0; }
      while (cc >= rr * 2.0) { cc /= 2.0; rr *= 2.0; f /= 2.0; }
      if (cc + rr >= 0.95 * (c + r)) continue;
      changed = 1;
      (*scale)(k) *= f;
      sum->col(k) *= f;
      sum->row(k) /= f;
    }
  }
}

}  // namespace internal

}  // namespace mjls::core
