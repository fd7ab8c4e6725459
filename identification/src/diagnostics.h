#pragma once

// Conditioning and parameter uncertainty of one mode's output-error fit.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/identification/identify.h"

namespace mjls::identification::internal {

/// The log-parameters θ = (log J_h, log C_h, log K_h).
constexpr int kNumParams = 3;
extern const char* const kParamNames[kNumParams];  // "J_h", "C_h", "K_h"

/// Below this reciprocal condition number of the column-scaled Jacobian the
/// covariance is treated as rank deficient and not computed.
constexpr double kRankDeficientRcond = 1e-7;

/// The Jacobian J̃ of the whitened residuals in compressed row form (the layout
/// of ceres::CRSMatrix). Rows of segment s: φ_0..φ_{n−1}, then ω_0..ω_{n−1}
/// when ω is fitted; columns: θ, then (φ₀, ω₀) of each segment in order.
struct SparseJacobian {
  int num_rows = 0, num_cols = 0;
  std::vector<int> rows;  ///< num_rows + 1 offsets into cols/values
  std::vector<int> cols;
  std::vector<double> values;
};

/// B = J̃ᵀJ̃ (num_cols × num_cols).
Eigen::MatrixXd NormalMatrix(const SparseJacobian& jacobian);

/// √(λ_min/λ_max) of D B D, D = diag(B)^(−1/2): the reciprocal condition
/// number of the column-scaled Jacobian; 0 when B is zero.
double ScaledReciprocalCondition(const Eigen::MatrixXd& normal);

/// Fills est->covariance, std_error and ci95 from the covariance of θ (delta
/// method; intervals symmetric in log θ) and warns for each parameter whose
/// relative standard error exceeds poorly_identified_rel_std.
void ReportUncertainty(const Eigen::Matrix3d& cov_log, double poorly_identified_rel_std,
                       const std::string& tag, ModeEstimate* est,
                       std::vector<std::string>* warnings);

/// Warns for each log-parameter at (or near) its lower bound of −30.
void WarnAtLowerBound(const std::array<double, kNumParams>& theta, const std::string& tag,
                      std::vector<std::string>* warnings);

}  // namespace mjls::identification::internal
