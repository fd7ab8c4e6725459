#pragma once

// The Newey–West (HAC) covariance of the log-parameters θ.

#include <vector>

#include <Eigen/Dense>

#include "diagnostics.h"
#include "segment_data.h"

namespace mjls::identification::internal {

/// B⁻¹ by eigendecomposition, dropping eigenvalues below 1e-14 λ_max (the bread of both sandwiches).
Eigen::MatrixXd PseudoInverseNormal(const Eigen::MatrixXd& normal);

/// The columns one segment's rows touch, as both sandwiches number them
/// locally: θ, then the segment's own (φ₀, ω₀).
constexpr int kSegmentColumns = kNumParams + 2;
using SegmentBlock = Eigen::Matrix<double, kSegmentColumns, kSegmentColumns>;

/// The local column of Jacobian column `c` for segment `s`, or −1 outside them.
inline int SegmentColumn(int c, int s) {
  const int local = c < kNumParams ? c : c - (kNumParams + 2 * s) + kNumParams;
  return local >= 0 && local < kSegmentColumns ? local : -1;
}

/// M += `block` (segment `s`'s local columns) at its columns of the whole Jacobian.
inline void AddSegmentBlock(const SegmentBlock& block, int s, Eigen::MatrixXd* M) {
  static_assert(kNumParams == 3, "the local columns below list θ's three");
  const int x0 = kNumParams + 2 * s;
  const int idx[kSegmentColumns] = {0, 1, 2, x0, x0 + 1};
  for (int a = 0; a < kSegmentColumns; ++a) {
    for (int b = 0; b < kSegmentColumns; ++b) (*M)(idx[a], idx[b]) += block(a, b);
  }
}

/// The sandwich Σ = B⁻¹ M B⁻¹ (see hac_covariance.cc) restricted to θ, from the
/// whitened residuals and their Jacobian at the solution (rows and columns as
/// in SparseJacobian; omega_rows when ω was fitted) and B = J̃ᵀJ̃. *bandwidth
/// receives the number of lags L used, chosen from the residual
/// autocorrelation up to max_lag_seconds.
Eigen::Matrix3d HacCovariance(const std::vector<SegmentData>& data,
                              const std::vector<double>& residuals,
                              const SparseJacobian& jacobian, const Eigen::MatrixXd& normal,
                              bool omega_rows, double max_lag_seconds, int* bandwidth);

}  // namespace mjls::identification::internal
