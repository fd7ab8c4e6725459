#pragma once

// The one LQR-DMJLS backward step of mjls (paper eqs. 4–6 in Joseph form),
// written once as a template on the state and input sizes: Eigen::Dynamic for
// any system, fixed sizes for the small systems of the applications (the
// SRPAR plant is n = 4, m = 1), where the matrices live on the stack and the
// products unroll. SolveLqrRecursion, SolveLqrAtHorizons, the Newton solver's
// gain update and the fixed-point residual all take this step. The fixed-size
// and dynamic instantiations evaluate the same expressions in the same order,
// and give the same bits for two and four states, the same up to round-off for
// three (tests/core/lqr_step_test.cc). Private to mjls::core.

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include "mjls/core/jump_linear_system.h"
#include "recursion_driver.h"

namespace mjls::core::internal {

template <int N, int M>
struct LqrMatrices {
  using State = Eigen::Matrix<double, N, N>;   // F, Q, Ψ, P (n×n)
  using Input = Eigen::Matrix<double, N, M>;   // B (n×m)
  using Weight = Eigen::Matrix<double, M, M>;  // R (m×m)
  using Gain = Eigen::Matrix<double, M, N>;    // K (m×n)
};

// One step for one mode from Ψ_i = Σ_j p_ij P_j(k+1):
//   S = R + BᵀΨB,  K = −S⁻¹BᵀΨF,
//   P = (F + BK)ᵀΨ(F + BK) + KᵀRK + Q,
// the Joseph form, algebraically equal to eq. (5) at the optimal K and free of
// the cancellation in FᵀΨF − FᵀΨB S⁻¹ BᵀΨF when Ψ is large (P(N) = 10¹⁰ I in
// the paper). P is symmetrized against round-off. With a cross term C (the
// weights' S, n×m; nullptr for none) the cost xᵀQx + 2xᵀCu + uᵀRu gives
//   K = −S⁻¹(BᵀΨF + Cᵀ),  P = (F + BK)ᵀΨ(F + BK) + KᵀRK + CK + KᵀCᵀ + Q,
// the Joseph form of any K's cost, the Riccati step at this K. Without C the
// arithmetic is that of the paper's weights, bit for bit. An S that is not
// positive definite gives a non-finite K (the recursions report it).
template <int N, int M>
void LqrModeStep(const typename LqrMatrices<N, M>::State& F, const typename LqrMatrices<N, M>::Input& B,
                 const typename LqrMatrices<N, M>::State& Q, const typename LqrMatrices<N, M>::Weight& R,
                 const typename LqrMatrices<N, M>::State& Psi, typename LqrMatrices<N, M>::Gain* K,
                 typename LqrMatrices<N, M>::State* P, const typename LqrMatrices<N, M>::Input* C = nullptr) {
  using T = LqrMatrices<N, M>;
  const typename T::Input PsiB = Psi * B;
  const typename T::Weight S = R + B.transpose() * PsiB;
  typename T::Gain G = PsiB.transpose() * F;
  if (C != nullptr) G += C->transpose();
  if constexpr (M == 1) {
    // One input: Eigen's Cholesky solve of the 1×1 S, spelled out (it scales
    // by a = 1/√S twice: the L and the Lᵀ solve), without the machinery of
    // a general triangular solve. Same bits as the dynamic path (tested).
    // S ≤ 0 gives a = NaN or +∞.
    const double a = S(0, 0) > 0.0 ? 1.0 / std::sqrt(S(0, 0)) : std::numeric_limits<double>::quiet_NaN();
    G *= a;
    G *= a;
    *K = -G;
  } else {
    const Eigen::LLT<typename T::Weight> llt(S);
    *K = -llt.solve(G);
    if (llt.info() != Eigen::Success) K->setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  const typename T::State A = F + B * (*K);
  typename T::State next = A.transpose() * Psi * A + K->transpose() * R * (*K) + Q;
  if (C != nullptr) {
    const typename T::State CK = (*C) * (*K);
    next += CK + CK.transpose();
  }
  *P = 0.5 * (next + next.transpose());
}

// The step over every mode, with the system and weights copied into (N, M)
// storage once; a discount β is folded into F and B (√β F_i, √β B_i: the cost
// Σ β^k(…) of (F, B) is the undiscounted cost of the scaled pair), so F(i) and
// B(i) are the scaled matrices. `system` must outlive the step (the chain is
// referenced).
template <int N, int M>
class LqrStep {
 public:
  using StateMatrix = typename LqrMatrices<N, M>::State;
  using GainMatrix = typename LqrMatrices<N, M>::Gain;
  using InputMatrix = typename LqrMatrices<N, M>::Input;

  LqrStep(const JumpLinearSystem& system, const QuadraticWeights& weights) : chain_(system.chain()) {
    const double root = std::sqrt(weights.discount());  // exactly 1 for β = 1
    for (int i = 0; i < system.num_modes(); ++i) {
      F_.emplace_back(system.F(i));
      B_.emplace_back(system.B(i));
      if (root != 1.0) {
        F_.back() *= root;
        B_.back() *= root;
      }
      Q_.emplace_back(weights.Q(i));
      R_.emplace_back(weights.R(i));
      if (weights.has_cross_term()) C_.emplace_back(weights.S(i));
    }
  }

  const StateMatrix& F(int i) const { return F_[i]; }
  const InputMatrix& B(int i) const { return B_[i]; }
  const StateMatrix& Q(int i) const { return Q_[i]; }
  const typename LqrMatrices<N, M>::Weight& R(int i) const { return R_[i]; }
  /// The cross term of mode i, nullptr when S = 0.
  const InputMatrix* C(int i) const { return C_.empty() ? nullptr : &C_[i]; }
  const MarkovChain& chain() const { return chain_; }

  // The stage cost of gain K in mode i: Q + KᵀRK (+ CK + KᵀCᵀ).
  StateMatrix StageCost(int i, const GainMatrix& K) const {
    StateMatrix W = Q_[i] + K.transpose() * R_[i] * K;
    if (!C_.empty()) {
      const StateMatrix CK = C_[i] * K;
      W += CK + CK.transpose();
    }
    return W;
  }

  // From P(k+1) per mode, K(k) and P(k) per mode.
  void operator()(const std::vector<StateMatrix>& P_next, std::vector<GainMatrix>* K,
                  std::vector<StateMatrix>* P) const {
    const int s = chain_.num_modes();
    K->resize(s);
    P->resize(s);
    for (int i = 0; i < s; ++i) {
      const StateMatrix Psi = CoupledCost(chain_, P_next, i);
      LqrModeStep<N, M>(F_[i], B_[i], Q_[i], R_[i], Psi, &(*K)[i], &(*P)[i], C(i));
    }
  }

 private:
  const MarkovChain& chain_;
  std::vector<StateMatrix> F_, Q_;
  std::vector<InputMatrix> B_, C_;
  std::vector<typename LqrMatrices<N, M>::Weight> R_;
};

// The Riccati residual of P relative to the size of its terms (CoupledRiccatiResult::relative_residual):
// max_i ||𝓡_i(P) − P_i||_F / (||Q_i||_F + ||FᵀΨ_iF||_F + ||GᵀS⁻¹G||_F), F, B the step's (scaled) matrices,
// G = BᵀΨ_iF + Cᵀ, GᵀS⁻¹G = −GᵀK. +∞ when not finite.
template <int N, int M>
double RelativeRiccatiResidual(const LqrStep<N, M>& step, const std::vector<typename LqrStep<N, M>::StateMatrix>& P) {
  using T = LqrMatrices<N, M>;
  double worst = 0.0;
  for (int i = 0; i < step.chain().num_modes(); ++i) {
    const typename T::State Psi = CoupledCost(step.chain(), P, i);
    typename T::Gain K;
    typename T::State next;
    LqrModeStep<N, M>(step.F(i), step.B(i), step.Q(i), step.R(i), Psi, &K, &next, step.C(i));
    typename T::Gain G = (Psi * step.B(i)).transpose() * step.F(i);
    if (step.C(i) != nullptr) G += step.C(i)->transpose();
    const double scale = DynamicView(step.Q(i)).norm() +
                         DynamicView(typename T::State(step.F(i).transpose() * Psi * step.F(i))).norm() +
                         DynamicView(typename T::State(G.transpose() * K)).norm();
    const double r = DynamicView(typename T::State(next - P[i])).norm() / std::max(scale, 1e-300);
    if (!std::isfinite(r)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, r);
  }
  return worst;
}

// Calls fn(SizeConstant<N>{}, SizeConstant<M>{}) with the fixed sizes of an
// (n, m) system that has a fixed-size instantiation, else with Eigen::Dynamic:
// one input and two, three or four states. For two and four states the
// fixed-size products round exactly as the dynamic ones (lqr_step_test checks
// the bits on random problems). Three states round differently: with SSE
// packets of two doubles, Eigen sums a fixed-size inner product of length 3 in
// another order than a dynamic one, so the results differ in the last bits
// (tested to round-off); it is instantiated anyway because the dynamic path
// allocates every temporary and costs four times as much per step.
template <typename Fn>
decltype(auto) DispatchOnSize(Eigen::Index n, Eigen::Index m, Fn&& fn) {
  if (m == 1) {
    switch (n) {
      case 2: return fn(SizeConstant<2>{}, SizeConstant<1>{});
      case 3: return fn(SizeConstant<3>{}, SizeConstant<1>{});
      case 4: return fn(SizeConstant<4>{}, SizeConstant<1>{});
      default: break;
    }
  }
  return fn(SizeConstant<Eigen::Dynamic>{}, SizeConstant<Eigen::Dynamic>{});
}

}  // namespace mjls::core::internal
