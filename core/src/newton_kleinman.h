#pragma once

// The Newton–Kleinman solver of SolveCoupledRiccati, a template on the state
// and input sizes as the LQR step it uses (lqr_step.h): Eigen::Dynamic for any
// system, fixed sizes for the small ones (DispatchOnSize). Both instantiations
// run the same algorithm; tests/core/newton_kleinman_test.cc compares them.
// Private to mjls::core.

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/LU>

#include "lqr_step.h"
#include "mjls/core/batch_stability.h"
#include "mjls/core/riccati.h"
#include "mjls/core/second_moment.h"
#include "recursion_driver.h"

namespace mjls::core::internal {

// The coupled Lyapunov equations of a closed loop's cost,
//   X_i = A_iᵀ (Σ_j p_ij X_j) A_i + W_i,   i = 1..s,
// on symmetric matrices: s·n(n+1)/2 unknowns X_i(a, b), a ≤ b (the basis of
// core::SymmetricKronecker, whose matrix of X ↦ A_iᵀ X A_i is that of
// A_iᵀ), one LU, instead of the s·n² unknowns of SolveCoupledLyapunov. The
// solution of symmetric W_i is symmetric when it is unique, so both give
// the same X to round-off. Storage is allocated once, at construction.
template <int N>
class SymmetricCoupledLyapunov {
 public:
  static constexpr int kDm = N == Eigen::Dynamic ? Eigen::Dynamic : N * (N + 1) / 2;
  using MatN = Eigen::Matrix<double, N, N>;

  SymmetricCoupledLyapunov(const MarkovChain& chain, int n)
      : chain_(chain), n_(n), d_(n * (n + 1) / 2), s_(chain.num_modes()), K_(static_cast<std::size_t>(s_)) {
    for (auto& k : K_) k.resize(d_, d_);
    M_.resize(s_ * d_, s_ * d_);
    rhs_.resize(s_ * d_);
    lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(s_ * d_);
  }

  // X (s matrices, assigned) from the closed loop A and the weights W.
  void Solve(const std::vector<MatN>& A, const std::vector<MatN>& W, std::vector<MatN>* X) {
    for (int i = 0; i < s_; ++i) SymmetricKronecker(A[i].transpose(), &K_[i]);
    M_.setIdentity();
    for (int i = 0; i < s_; ++i)
      for (int j = 0; j < s_; ++j) M_.block(i * d_, j * d_, d_, d_) -= chain_.p(i, j) * K_[i];
    for (int i = 0; i < s_; ++i)
      for (int a = 0, k = 0; a < n_; ++a)
        for (int b = a; b < n_; ++b, ++k) rhs_(i * d_ + k) = W[i](a, b);
    lu_.compute(M_);
    rhs_ = lu_.solve(rhs_);
    X->resize(s_);
    for (int i = 0; i < s_; ++i) {
      (*X)[i].resize(n_, n_);
      for (int a = 0, k = 0; a < n_; ++a)
        for (int b = a; b < n_; ++b, ++k) (*X)[i](a, b) = (*X)[i](b, a) = rhs_(i * d_ + k);
    }
  }

 private:
  const MarkovChain& chain_;
  int n_, d_, s_;
  std::vector<Eigen::Matrix<double, kDm, kDm>> K_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd rhs_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

template <int N, int M>
class NewtonKleinman {
 public:
  using Step = LqrStep<N, M>;
  using StateMatrix = typename Step::StateMatrix;
  using GainMatrix = typename Step::GainMatrix;

  NewtonKleinman(const JumpLinearSystem& system, const QuadraticWeights& weights,
                 const CoupledRiccatiOptions& options)
      : system_(system),
        options_(options),
        step_(system, weights),
        lyapunov_(system.chain(), static_cast<int>(system.num_states())),
        kernel_(system.chain().transition(), static_cast<int>(system.num_states()), options.stability_tolerance),
        A_(static_cast<std::size_t>(system.num_modes())),
        W_(static_cast<std::size_t>(system.num_modes())) {}

  CoupledRiccatiResult Solve() {
    CoupledRiccatiResult result;
    if (!WarmUp(&result)) {
      result.termination = Termination::kNotStabilizing;
      result.message = "no mean-square stabilizing gain found by " + std::to_string(result.warmup_iterations) +
                       " value-iteration steps: the system may not be stabilizable";
      result.mss_radius = K_.empty() ? std::numeric_limits<double>::infinity() : Radius();
      Finish(&result);
      return result;
    }
    // Newton–Kleinman: each step one coupled Lyapunov solve for the cost of
    // the current gains, then the gains of that cost.
    std::vector<StateMatrix> P_new, unused;
    for (int k = 0; k < options_.max_iterations; ++k) {
      CloseLoop();
      for (int i = 0; i < system_.num_modes(); ++i)
        W_[i] = step_.Q(i) + K_[i].transpose() * step_.R(i) * K_[i];
      lyapunov_.Solve(A_, W_, &P_new);
      result.iterations = k + 1;
      const double change = MaxRelativeChange(P_new, P_);
      std::swap(P_, P_new);
      step_(P_, &K_, &unused);  // K ← −S⁻¹BᵀΨF at the new P
      if (change < options_.tolerance) {
        result.termination = Termination::kConverged;
        break;
      }
    }
    result.mss_radius = Radius();
    result.stabilizing = result.mss_radius < 1.0 - options_.stability_tolerance;
    if (result.termination == Termination::kConverged && !result.stabilizing)
      result.termination = Termination::kNotStabilizing;
    result.message = std::string(ToString(result.termination)) + " after " + std::to_string(result.iterations) +
                     " Newton steps (" + std::to_string(result.warmup_iterations) + " warm-up steps)";
    Finish(&result);
    return result;
  }

 private:
  // Value iteration from P = Q until the gains stabilize in the mean square
  // sense (they do for a stabilizable, detectable problem). The test is the
  // eigenvalue-free verdict of StabilityKernel (the verdict of r_σ(𝒯) <
  // 1 − tol exactly): every step early on, then every 10th.
  bool WarmUp(CoupledRiccatiResult* result) {
    const int s = system_.num_modes();
    P_.clear();
    for (int i = 0; i < s; ++i) P_.push_back(step_.Q(i));
    std::vector<StateMatrix> P_new;
    for (int k = 0; k < options_.max_warmup_iterations; ++k) {
      step_(P_, &K_, &P_new);
      result->warmup_iterations = k + 1;
      std::swap(P_, P_new);
      bool finite = true;
      for (int i = 0; i < s; ++i) finite = finite && P_[i].allFinite() && K_[i].allFinite();
      if (!finite) return false;
      if (k < 50 || k % 10 == 0) {
        CloseLoop();
        if (kernel_.Decide(A_).mean_square.stable) return true;
      }
    }
    return false;
  }

  void CloseLoop() {
    for (int i = 0; i < system_.num_modes(); ++i) A_[i] = step_.F(i) + step_.B(i) * K_[i];
  }

  // r_σ(𝒯) of the current gains (eigenvalues, as core::MeanSquareRadius).
  double Radius() {
    CloseLoop();
    return kernel_.MeanSquareRadius(A_);
  }

  void Finish(CoupledRiccatiResult* result) const {
    result->K = ToDynamicMatrices(K_);
    result->P = ToDynamicMatrices(P_);
    result->residual = FixedPointResidual<GainMatrix>(step_, P_);
  }

  const JumpLinearSystem& system_;
  const CoupledRiccatiOptions& options_;
  const Step step_;
  SymmetricCoupledLyapunov<N> lyapunov_;
  StabilityKernel<N, Eigen::Dynamic> kernel_;
  std::vector<StateMatrix> A_, W_, P_;
  std::vector<GainMatrix> K_;
};

}  // namespace mjls::core::internal
