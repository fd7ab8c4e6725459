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

#include <cmath>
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
// the paper). P is symmetrized against round-off.
template <int N, int M>
void LqrModeStep(const typename LqrMatrices<N, M>::State& F, const typename LqrMatrices<N, M>::Input& B,
                 const typename LqrMatrices<N, M>::State& Q, const typename LqrMatrices<N, M>::Weight& R,
                 const typename LqrMatrices<N, M>::State& Psi, typename LqrMatrices<N, M>::Gain* K,
                 typename LqrMatrices<N, M>::State* P) {
  using T = LqrMatrices<N, M>;
  const typename T::Input PsiB = Psi * B;
  const typename T::Weight S = R + B.transpose() * PsiB;
  if constexpr (M == 1) {
    // One input: Eigen's Cholesky solve of the 1×1 S, spelled out (it scales
    // by a = 1/√S twice: the L and the Lᵀ solve), without the machinery of
    // a general triangular solve. Same bits as the dynamic path (tested).
    const double a = 1.0 / std::sqrt(S(0, 0));
    typename T::Gain x = PsiB.transpose() * F;
    x *= a;
    x *= a;
    *K = -x;
  } else {
    *K = -S.llt().solve(PsiB.transpose() * F);
  }
  const typename T::State A = F + B * (*K);
  typename T::State next = A.transpose() * Psi * A + K->transpose() * R * (*K) + Q;
  *P = 0.5 * (next + next.transpose());
}

// The step over every mode, with the system and weights copied into (N, M)
// storage once. `system` must outlive the step (the chain is referenced).
template <int N, int M>
class LqrStep {
 public:
  using StateMatrix = typename LqrMatrices<N, M>::State;
  using GainMatrix = typename LqrMatrices<N, M>::Gain;

  LqrStep(const JumpLinearSystem& system, const QuadraticWeights& weights) : chain_(system.chain()) {
    for (int i = 0; i < system.num_modes(); ++i) {
      F_.emplace_back(system.F(i));
      B_.emplace_back(system.B(i));
      Q_.emplace_back(weights.Q(i));
      R_.emplace_back(weights.R(i));
    }
  }

  const StateMatrix& F(int i) const { return F_[i]; }
  const typename LqrMatrices<N, M>::Input& B(int i) const { return B_[i]; }
  const StateMatrix& Q(int i) const { return Q_[i]; }
  const typename LqrMatrices<N, M>::Weight& R(int i) const { return R_[i]; }
  const MarkovChain& chain() const { return chain_; }

  // From P(k+1) per mode, K(k) and P(k) per mode.
  void operator()(const std::vector<StateMatrix>& P_next, std::vector<GainMatrix>* K,
                  std::vector<StateMatrix>* P) const {
    const int s = chain_.num_modes();
    K->resize(s);
    P->resize(s);
    for (int i = 0; i < s; ++i) {
      const StateMatrix Psi = CoupledCost(chain_, P_next, i);
      LqrModeStep<N, M>(F_[i], B_[i], Q_[i], R_[i], Psi, &(*K)[i], &(*P)[i]);
    }
  }

 private:
  const MarkovChain& chain_;
  std::vector<StateMatrix> F_, Q_;
  std::vector<typename LqrMatrices<N, M>::Input> B_;
  std::vector<typename LqrMatrices<N, M>::Weight> R_;
};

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
