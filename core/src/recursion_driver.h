#pragma once

// The backward-recursion loop shared by LQR-DMJLS and RR-DMJLS: early stop on
// the relative gain change, divergence detection, optional gain sequence and
// the final fixed-point residual. Templates on the matrix types so that the
// fixed-size LQR step (lqr_step.h) runs without converting every step; the
// norms are taken on dynamic views, so both give the same bits. Private to
// mjls::core.

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/markov_chain.h"
#include "mjls/core/riccati.h"

namespace mjls::core::internal {

/// A size as a type, for the fixed-size dispatch of the steps (lqr_step.h, robust_step.h).
template <int N>
using SizeConstant = std::integral_constant<int, N>;

/// One backward step: from P(k+1) (per mode) compute K(k) and P(k).
using BackwardStep = std::function<void(const std::vector<Eigen::MatrixXd>& P_next,
                                        std::vector<Eigen::MatrixXd>* K,
                                        std::vector<Eigen::MatrixXd>* P)>;

/// Ψ_i = Σ_j p_ij P_j (paper eq. 4).
template <typename Matrix>
Matrix CoupledCost(const MarkovChain& chain, const std::vector<Matrix>& P, int i) {
  Matrix Psi = chain.p(i, 0) * P[0];
  for (int j = 1; j < chain.num_modes(); ++j) Psi += chain.p(i, j) * P[j];
  return Psi;
}

/// Exact copies at the boundary of fixed-size code.
template <typename Matrix>
std::vector<Matrix> ToSizedMatrices(const std::vector<Eigen::MatrixXd>& in) {
  std::vector<Matrix> out;
  out.reserve(in.size());
  for (const auto& M : in) out.emplace_back(M);
  return out;
}

template <typename Matrix>
std::vector<Eigen::MatrixXd> ToDynamicMatrices(const std::vector<Matrix>& in) {
  std::vector<Eigen::MatrixXd> out;
  out.reserve(in.size());
  for (const auto& M : in) out.emplace_back(M);
  return out;
}

template <typename Matrix>
Eigen::Map<const Eigen::MatrixXd> DynamicView(const Matrix& M) {
  return Eigen::Map<const Eigen::MatrixXd>(M.data(), M.rows(), M.cols());
}

/// max_i ||A_i − B_i||_F / max(||B_i||_F, tiny).
template <typename Matrix>
double MaxRelativeChange(const std::vector<Matrix>& A, const std::vector<Matrix>& B) {
  double change = 0.0;
  for (std::size_t i = 0; i < A.size(); ++i) {
    const auto a = DynamicView(A[i]);
    const auto b = DynamicView(B[i]);
    change = std::max(change, (a - b).norm() / std::max(b.norm(), 1e-300));
  }
  return change;
}

/// Relative residual of P as a fixed point of `step`.
template <typename KMatrix, typename PMatrix, typename Step>
double FixedPointResidual(const Step& step, const std::vector<PMatrix>& P) {
  std::vector<KMatrix> K_next;
  std::vector<PMatrix> P_next;
  step(P, &K_next, &P_next);
  return MaxRelativeChange(P_next, P);
}

inline double FixedPointResidual(const BackwardStep& step, const std::vector<Eigen::MatrixXd>& P) {
  return FixedPointResidual<Eigen::MatrixXd>(step, P);
}

/// Runs the recursion from `terminal` and fills the RecursionResult part of
/// *result. `step` is called as step(P_next, &K, &P) with std::vector<PMatrix>
/// and std::vector<KMatrix>, and assigns every K[i] and P[i].
template <typename KMatrix, typename PMatrix, typename Step>
void RunBackwardRecursion(const Step& step, std::vector<PMatrix> P, const RecursionOptions& options,
                          RecursionResult* result) {
  std::vector<KMatrix> K_prev, K;
  std::vector<PMatrix> P_new;
  result->termination = Termination::kMaxIterations;
  result->sequence.clear();
  for (int k = 0; k < options.max_iterations; ++k) {
    step(P, &K, &P_new);
    result->iterations = k + 1;
    bool finite = true;
    double largest = 0.0;
    for (std::size_t i = 0; i < P_new.size(); ++i) {
      finite = finite && P_new[i].allFinite() && K[i].allFinite();
      largest = std::max(largest, DynamicView(P_new[i]).norm());
    }
    if (!finite || largest > options.divergence_bound) {
      result->termination = Termination::kDiverged;
      result->message = !finite ? "non-finite cost matrix or gain at backward step " +
                                      std::to_string(k + 1)
                                : "cost matrix norm exceeded the divergence bound at backward step " +
                                      std::to_string(k + 1);
      // Keep the last finite iterate for diagnosis.
      if (finite) {
        std::swap(P, P_new);
        std::swap(K_prev, K);
      }
      break;
    }
    if (options.keep_sequence) result->sequence.push_back(ToDynamicMatrices(K));
    if (!K_prev.empty()) {
      result->gain_change = MaxRelativeChange(K, K_prev);
      if (options.tolerance > 0.0 && result->gain_change < options.tolerance) {
        result->termination = Termination::kConverged;
        std::swap(P, P_new);
        std::swap(K_prev, K);
        break;
      }
    }
    // K and P_new are overwritten by the next step.
    std::swap(P, P_new);
    std::swap(K_prev, K);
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
  result->K = ToDynamicMatrices(K_prev);
  result->P = ToDynamicMatrices(P);
  result->residual = result->K.empty() ? std::numeric_limits<double>::infinity()
                                       : FixedPointResidual<KMatrix>(step, P);
  // The sequence was collected backward in time (k = N−1 first).
  std::reverse(result->sequence.begin(), result->sequence.end());
}

inline void RunBackwardRecursion(const BackwardStep& step, const std::vector<Eigen::MatrixXd>& terminal,
                                 const RecursionOptions& options, RecursionResult* result) {
  RunBackwardRecursion<Eigen::MatrixXd>(step, terminal, options, result);
}

}  // namespace mjls::core::internal
