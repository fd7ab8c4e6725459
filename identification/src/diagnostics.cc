#include "diagnostics.h"

#include <algorithm>
#include <cmath>

#include "mjls/core/format.h"

namespace mjls::identification::internal {
namespace {

constexpr double kZ95 = 1.959963984540054;  // two-sided 95% normal quantile

}  // namespace

const char* const kParamNames[kNumParams] = {"J_h", "C_h", "K_h"};

Eigen::MatrixXd NormalMatrix(const SparseJacobian& jacobian) {
  const int p = jacobian.num_cols;
  Eigen::MatrixXd JtJ = Eigen::MatrixXd::Zero(p, p);
  for (int row = 0; row < jacobian.num_rows; ++row) {
    for (int a = jacobian.rows[row]; a < jacobian.rows[row + 1]; ++a) {
      for (int b = jacobian.rows[row]; b < jacobian.rows[row + 1]; ++b) {
        JtJ(jacobian.cols[a], jacobian.cols[b]) += jacobian.values[a] * jacobian.values[b];
      }
    }
  }
  return JtJ;
}

double ScaledReciprocalCondition(const Eigen::MatrixXd& normal) {
  const Eigen::VectorXd d = normal.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled = d.asDiagonal() * normal * d.asDiagonal();
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(scaled).eigenvalues();
  return ev.maxCoeff() > 0 ? std::sqrt(std::max(0.0, ev.minCoeff()) / ev.maxCoeff()) : 0.0;
}

void ReportUncertainty(const Eigen::Matrix3d& cov_log, double poorly_identified_rel_std,
                       const std::string& tag, ModeEstimate* est,
                       std::vector<std::string>* warnings) {
  const double value[kNumParams] = {est->estimate.J_h, est->estimate.C_h, est->estimate.K_h};
  for (int a = 0; a < kNumParams; ++a) {
    for (int b = 0; b < kNumParams; ++b) {
      est->covariance[a][b] = 0.5 * (cov_log(a, b) + cov_log(b, a)) * value[a] * value[b];
      est->log_covariance[a][b] = 0.5 * (cov_log(a, b) + cov_log(b, a));  // exactly symmetric
    }
    const double s_log = std::sqrt(std::max(0.0, cov_log(a, a)));
    est->std_error[a] = value[a] * s_log;
    // The interval is symmetric for log θ, so it stays positive.
    est->ci95[a] = {value[a] * std::exp(-kZ95 * s_log), value[a] * std::exp(kZ95 * s_log)};
    if (s_log > poorly_identified_rel_std) {
      warnings->push_back(tag + kParamNames[a] + " is poorly identified (relative standard error " +
                          core::FormatNumber(s_log, 4) + "): the data hardly constrain it");
    }
  }
}

void WarnAtLowerBound(const std::array<double, kNumParams>& theta, const std::string& tag,
                      std::vector<std::string>* warnings) {
  for (int j = 0; j < kNumParams; ++j) {
    if (theta[j] <= -29.0) {
      warnings->push_back(tag + kParamNames[j] + " went to zero: not identifiable from these data");
    }
  }
}

}  // namespace mjls::identification::internal
