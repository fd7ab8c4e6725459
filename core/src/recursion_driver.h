#pragma once

// The backward-recursion loop shared by LQR-DMJLS and RR-DMJLS: early stop on
// the relative gain change, divergence detection, optional gain sequence and
// the final fixed-point residual. Private to mjls::core.

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/riccati.h"

namespace mjls::core::internal {

/// One backward step: from P(k+1) (per mode) compute K(k) and P(k).
using BackwardStep = std::function<void(const std::vector<Eigen::MatrixXd>& P_next,
                                        std::vector<Eigen::MatrixXd>* K,
                                        std::vector<Eigen::MatrixXd>* P)>;

/// Ψ_i = Σ_j p_ij P_j (paper eq. 4).
inline Eigen::MatrixXd CoupledCost(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& P,
                                   int i) {
  Eigen::MatrixXd Psi = chain.p(i, 0) * P[0];
  for (int j = 1; j < chain.num_modes(); ++j) Psi += chain.p(i, j) * P[j];
  return Psi;
}

/// max_i ||A_i − B_i||_F / max(||B_i||_F, tiny).
inline double MaxRelativeChange(const std::vector<Eigen::MatrixXd>& A,
                                const std::vector<Eigen::MatrixXd>& B) {
  double change = 0.0;
  for (std::size_t i = 0; i < A.size(); ++i)
    change = std::max(change, (A[i] - B[i]).norm() / std::max(B[i].norm(), 1e-300));
  return change;
}

/// Relative residual of P as a fixed point of `step`.
inline double FixedPointResidual(const BackwardStep& step, const std::vector<Eigen::MatrixXd>& P) {
  std::vector<Eigen::MatrixXd> K_next, P_next;
  step(P, &K_next, &P_next);
  return MaxRelativeChange(P_next, P);
}

/// Runs the recursion from `terminal` and fills the RecursionResult part of *result.
inline void RunBackwardRecursion(const BackwardStep& step,
                                 const std::vector<Eigen::MatrixXd>& terminal,
                                 const RecursionOptions& options, RecursionResult* result) {
  std::vector<Eigen::MatrixXd> P = terminal;
  std::vector<Eigen::MatrixXd> K_prev, K, P_new;
  result->termination = Termination::kMaxIterations;
  result->sequence.clear();
  for (int k = 0; k < options.max_iterations; ++k) {
    step(P, &K, &P_new);
    result->iterations = k + 1;
    bool finite = true;
    double largest = 0.0;
    for (std::size_t i = 0; i < P_new.size(); ++i) {
      finite = finite && P_new[i].allFinite() && K[i].allFinite();
      largest = std::max(largest, P_new[i].norm());
    }
    if (!finite || largest > options.divergence_bound) {
      result->termination = Termination::kDiverged;
      result->message = !finite ? "non-finite cost matrix or gain at backward step " +
                                      std::to_string(k + 1)
                                : "cost matrix norm exceeded the divergence bound at backward step " +
                                      std::to_string(k + 1);
      // Keep the last finite iterate for diagnosis.
      if (finite) {
        P = std::move(P_new);
        K_prev = K;
      }
      break;
    }
    if (options.keep_sequence) result->sequence.push_back(K);
    if (!K_prev.empty()) {
      result->gain_change = MaxRelativeChange(K, K_prev);
      if (options.tolerance > 0.0 && result->gain_change < options.tolerance) {
        result->termination = Termination::kConverged;
        P = std::move(P_new);
        K_prev = std::move(K);
        break;
      }
    }
    P = std::move(P_new);
    K_prev = K;
  }
  if (result->termination == Termination::kMaxIterations && options.tolerance == 0.0) {
    result->termination = Termination::kHorizonReached;
    result->message = "finite-horizon design: all " + std::to_string(options.max_iterations) +
                      " steps taken (tolerance 0)";
  } else if (result->termination == Termination::kMaxIterations) {
    result->message = "gains did not converge within " + std::to_string(options.max_iterations) +
                      " steps (last relative change " + std::to_string(result->gain_change) + ")";
  } else if (result->termination == Termination::kConverged) {
    result->message = "gains converged after " + std::to_string(result->iterations) + " steps";
  }
  result->K = std::move(K_prev);
  result->P = P;
  result->residual = result->K.empty() ? std::numeric_limits<double>::infinity()
                                       : FixedPointResidual(step, P);
  // The sequence was collected backward in time (k = N−1 first).
  std::reverse(result->sequence.begin(), result->sequence.end());
}

}  // namespace mjls::core::internal
