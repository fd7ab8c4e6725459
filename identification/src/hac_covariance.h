#pragma once

// The Newey–West (HAC) covariance of the log-parameters θ.

#include <vector>

#include <Eigen/Dense>

#include "diagnostics.h"
#include "segment_data.h"

namespace mjls::identification::internal {

/// B⁻¹ by eigendecomposition, dropping eigenvalues below 1e-14 λ_max (the bread of both sandwiches).
Eigen::MatrixXd PseudoInverseNormal(const Eigen::MatrixXd& normal);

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
