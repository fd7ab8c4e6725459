#pragma once

// The Newton–Kleinman solver of SolveCoupledRiccati, a template on the state
// and input sizes as the LQR step it uses (lqr_step.h): Eigen::Dynamic for any
// system, fixed sizes for the small ones (DispatchOnSize). Both instantiations
// run the same algorithm; tests/core/newton_kleinman_test.cc compares them.
// Private to mjls::core.

#include <algorithm>
#include <complex>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "lqr_step.h"
#include "mjls/core/batch_stability.h"
#include "mjls/core/format.h"
#include "mjls/core/riccati.h"
#include "mjls/core/second_moment.h"
#include "mjls/core/stability.h"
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
    rcond_ = -1.0;
    rhs_ = lu_.solve(rhs_);
    X->resize(s_);
    for (int i = 0; i < s_; ++i) {
      (*X)[i].resize(n_, n_);
      for (int a = 0, k = 0; a < n_; ++a)
        for (int b = a; b < n_; ++b, ++k) (*X)[i](a, b) = (*X)[i](b, a) = rhs_(i * d_ + k);
    }
  }

  // Reciprocal condition estimate of the last Solve's matrix (computed on first request).
  double rcond() {
    if (rcond_ < 0.0) rcond_ = lu_.rcond();
    return rcond_;
  }

 private:
  const MarkovChain& chain_;
  double rcond_ = 0.0;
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
        discounted_(weights.discount() != 1.0),
        indefinite_(HasIndefiniteWeights(weights)),
        A_(static_cast<std::size_t>(system.num_modes())),
        W_(static_cast<std::size_t>(system.num_modes())) {}

  CoupledRiccatiResult Solve() {
    CoupledRiccatiResult result;
    if (!WarmUp(&result)) {
      result.termination = Termination::kNotStabilizing;
      result.message = NotStabilizableMessage(result.warmup_iterations);
      result.mss_radius = K_.empty() ? std::numeric_limits<double>::infinity() : Radius();
      Finish(&result);
      return result;
    }
    // Newton–Kleinman: each step one coupled Lyapunov solve for the cost of
    // the current gains, then the gains of that cost. It stops on the change
    // of P (the tolerance), or when the Riccati residual relative to its terms
    // is at rounding level and the change no longer shrinks (then no further
    // step can improve P in double precision).
    std::vector<StateMatrix> P_new, unused;
    double previous_change = std::numeric_limits<double>::infinity();
    for (int k = 0; k < options_.max_iterations; ++k) {
      CloseLoop();
      for (int i = 0; i < system_.num_modes(); ++i) W_[i] = step_.StageCost(i, K_[i]);
      lyapunov_.Solve(A_, W_, &P_new);
      result.iterations = k + 1;
      const double change = MaxRelativeChange(P_new, P_);
      std::swap(P_, P_new);
      step_(P_, &K_, &unused);  // K ← −(R + BᵀΨB)⁻¹(BᵀΨF + Sᵀ) at the new P
      if (change < options_.tolerance) {
        result.termination = Termination::kConverged;
        break;
      }
      if (change > 0.1 * previous_change && RelativeRiccatiResidual(step_, P_) <= options_.residual_tolerance) {
        result.termination = Termination::kConverged;
        break;
      }
      previous_change = change;
    }
    if (result.termination == Termination::kMaxIterations &&
        RelativeRiccatiResidual(step_, P_) <= options_.residual_tolerance)
      result.termination = Termination::kConverged;
    result.lyapunov_rcond = lyapunov_.rcond();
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
  // A mean-square stabilizing first gain by value iteration: from P = Q (the
  // paper's weights converge from there for a stabilizable, detectable
  // problem), else from P = c·I with c large. From P = Q the gains can stay 0
  // for good (Q = 0 on an unstable mode the cost does not see); from above the
  // stabilizing solution (P(N) ⪰ P⁺) value iteration converges to it whenever
  // it exists.
  bool WarmUp(CoupledRiccatiResult* result) {
    const int s = system_.num_modes();
    P_.clear();
    for (int i = 0; i < s; ++i) P_.push_back(step_.Q(i));
    if (Iterate(result)) {
      result->warm_start = "Q";
      return true;
    }
    double scale = 1.0;
    for (int i = 0; i < s; ++i)
      scale = std::max({scale, DynamicView(step_.Q(i)).norm(), DynamicView(step_.R(i)).norm()});
    const int n = static_cast<int>(system_.num_states());
    P_.assign(s, StateMatrix(1e8 * scale * StateMatrix::Identity(n, n)));
    if (Iterate(result)) {
      result->warm_start = "scaled_identity";
      return true;
    }
    return false;
  }

  // Value iteration from P_ until the gains stabilize in the mean square
  // sense, at most max_warmup_iterations steps (counted into
  // warmup_iterations); false on a non-finite iterate or a fixed point that
  // does not stabilize. The test is the eigenvalue-free verdict of
  // StabilityKernel (the verdict of r_σ(𝒯) < 1 − tol exactly): every step
  // early on, then every 10th.
  bool Iterate(CoupledRiccatiResult* result) {
    const int s = system_.num_modes();
    std::vector<StateMatrix> P_new;
    for (int k = 0; k < options_.max_warmup_iterations; ++k) {
      step_(P_, &K_, &P_new);
      result->warmup_iterations += 1;
      bool finite = true, fixed = true;
      for (int i = 0; i < s; ++i) {
        finite = finite && P_new[i].allFinite() && K_[i].allFinite();
        fixed = fixed && P_new[i] == P_[i];
      }
      std::swap(P_, P_new);
      if (!finite) {
        non_finite_ = true;
        return false;
      }
      if (k < 50 || k % 10 == 0) {
        CloseLoop();
        // A start for Newton's iteration (which reports its own verdict): decided stable, or
        // undecided (a first-order bound that says nothing, e.g. DAREX #12's nilpotent loop of
        // norm 1e12) with its computed radius below 1 − tolerance, the two-valued rule.
        const TestVerdict ms = kernel_.Decide(A_).mean_square;
        if (ms.stable || (ms.verdict == Verdict::kUndecided &&
                          kernel_.MeanSquareRadius(A_) < 1.0 - options_.stability_tolerance))
          return true;
        if (fixed) return false;  // P stays where it is: its gains will never stabilize
      }
    }
    return false;
  }

  static bool HasIndefiniteWeights(const QuadraticWeights& weights) {
    for (int i = 0; i < weights.num_modes(); ++i) {
      if (Eigen::LLT<Eigen::MatrixXd>(weights.R(i)).info() != Eigen::Success) return true;
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(weights.Q(i), Eigen::EigenvaluesOnly);
      if (eig.eigenvalues().minCoeff() < -1e-12 * std::max(1.0, weights.Q(i).cwiseAbs().maxCoeff())) return true;
    }
    return false;
  }

  // Why no stabilizing gain was found, with the PBH diagnosis of the system.
  std::string NotStabilizableMessage(int steps) const {
    std::string message = "no mean-square stabilizing gain found by " + std::to_string(steps) +
                          " value-iteration steps (from P = Q, then from P = c·I): ";
    if (non_finite_ && indefinite_)
      message += "R + BᵀΨB was not positive definite on value iteration (singular or indefinite R, or an "
                 "indefinite Q where the cost is unbounded); ";
    const std::vector<UncontrollableMode> modes = FindUncontrollableModes(system_);
    if (modes.empty())
      return message + "PBH finds no uncontrollable eigenvalue with |λ| ≥ 1 in any mode, so the jumps may make "
                       "the system not mean-square stabilizable (or raise max_warmup_iterations)";
    message += "not stabilizable: ";
    for (std::size_t k = 0; k < modes.size(); ++k) {
      const std::complex<double> l = modes[k].eigenvalue;
      std::string value = FormatNumber(l.real(), 6);
      if (l.imag() != 0.0) value += (l.imag() > 0 ? "+" : "-") + FormatNumber(std::abs(l.imag()), 6) + "i";
      message += (k == 0 ? "" : ", ") + std::string("eigenvalue ") + value + " of F in mode " +
                 std::to_string(modes[k].mode + 1);
    }
    return message + " (|λ| ≥ 1) cannot be moved by any input (PBH)";
  }

  void CloseLoop() {
    for (int i = 0; i < system_.num_modes(); ++i) A_[i] = step_.F(i) + step_.B(i) * K_[i];
  }

  // r_σ(𝒯) of the current gains on the undiscounted loop F_i + B_iK_i
  // (eigenvalues, as core::MeanSquareRadius).
  double Radius() {
    if (discounted_) {
      for (int i = 0; i < system_.num_modes(); ++i)
        A_[i] = StateMatrix(system_.F(i)) + typename Step::InputMatrix(system_.B(i)) * K_[i];
    } else {
      CloseLoop();
    }
    return kernel_.MeanSquareRadius(A_);
  }

  void Finish(CoupledRiccatiResult* result) const {
    result->K = ToDynamicMatrices(K_);
    result->P = ToDynamicMatrices(P_);
    result->residual = FixedPointResidual<GainMatrix>(step_, P_);
    result->relative_residual = RelativeRiccatiResidual(step_, P_);
  }

  const JumpLinearSystem& system_;
  const CoupledRiccatiOptions& options_;
  const Step step_;
  SymmetricCoupledLyapunov<N> lyapunov_;
  StabilityKernel<N, Eigen::Dynamic> kernel_;
  bool discounted_;
  bool indefinite_;  // some R_i not positive definite or Q_i not positive semidefinite
  bool non_finite_ = false;  // a warm-up step was not finite
  std::vector<StateMatrix> A_, W_, P_;
  std::vector<GainMatrix> K_;
};

}  // namespace mjls::core::internal
