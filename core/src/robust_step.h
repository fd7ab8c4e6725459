#pragma once

// The one RR-DMJLS backward step of mjls (Cerri & Terra; the block system of
// DESIGN.md), solved by block elimination instead of one dense LU of the
// (4n+2m+l)-square block matrix M per mode and step. The elimination is
// written once as a template on the state, input and uncertainty-row counts
// (N, M, L): Eigen::Dynamic for any system, fixed sizes for the small systems
// of the applications (SRPAR: n = 4, m = 1, l = 0 or 1), where every factor
// lives on the stack. The dense solve of M stays here as the reference the
// tests hold the elimination to (tests/core/robust_step_test.cc).
// Private to mjls::core.
//
// Derivation. Write the unknowns of M X = rhs as X₁ … X₆ (block sizes n, m,
// n, n+l, n, m), split X₄ = [Y_t; Y_b] (n and l rows) and W = blkdiag(W_t,
// w_b I_l) with W_t = μ⁻¹I − λ⁻¹HHᵀ, w_b = λ⁻¹ (both 0 in the exact limit).
// For a general right-hand side b = [b₁; …; b₆] the six block rows read
//   (1) Ψ⁻¹X₁ + X₅ = b₁            (4t) W_t Y_t + X₅ − B X₆ = b₄t
//   (2) R⁻¹X₂ + X₆ = b₂            (4b) w_b Y_b − E_B X₆ = b₄b
//   (3) Q⁻¹X₃ = b₃                 (5)  X₁ + Y_t = b₅
//                                  (6)  X₂ − BᵀY_t − E_BᵀY_b = b₆.
// (1), (2), (3) give X₁ = Ψ(b₁ − X₅), X₂ = R(b₂ − X₆), X₃ = Q b₃; then (5)
// gives Y_t = d + ΨX₅ with d = b₅ − Ψb₁, and (4t) becomes
//   T X₅ = c + B X₆,   T = I + W_tΨ,   c = b₄t − W_t d,
// so X₅ = T⁻¹(c + B X₆) and Y_t = d + Ψ̃(c + B X₆) with Ψ̃ = ΨT⁻¹ = (Ψ⁻¹ + W_t)⁻¹.
// What is left of (6) and (4b) is the symmetric (m+l)-square system
//   G [X₆; Y_b] = [R b₂ − b₆ − Bᵀ(d + Ψ̃c); −b₄b],  G = [R + BᵀΨ̃B  E_Bᵀ; E_B  −w_b I].
// M is invertible exactly when T and G are (Ψ ≻ 0, Q ≻ 0, R ≻ 0): per step one
// n×n LU (T) and one (m+l)×(m+l) LU (G, 2×2 for the SRPAR plant), never Ψ⁻¹.
// With the right-hand side of DESIGN.md (b₃ = −I, b₄ = F̂, the rest 0):
//   K = X₆, Y_b from G [K; Y_b] = [−(Ψ̃B)ᵀF; −E_F],   A = F + BK,
//   L = X₅ = T⁻¹A,   Y_t = Ψ̃A,   P = −X₃ + F̂ᵀX₄ = Q + FᵀY_t + E_FᵀY_b,
// the estimator of DESIGN.md evaluated in another order (P in a Joseph-like
// form, see Gains). With l = 0 and μ = ∞ it is the LQR step
// K = −(R + BᵀΨB)⁻¹BᵀΨF, P = AᵀΨA + KᵀRK + Q.

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/LU>

#include "mjls/core/jump_linear_system.h"
#include "mjls/core/robust_regulator.h"
#include "recursion_driver.h"

namespace mjls::core::internal {

// ---------------------------------------------------------------------------
// The block matrix as DESIGN.md writes it (dynamic sizes).

// The per-mode constants of M: F̂, B̂, Î, W and the inverses of the weights do
// not change along the recursion; only Ψ⁻¹ does.
struct RobustModeBlocks {
  Eigen::MatrixXd F_hat, B_hat, I_hat, W, Q_inv, R_inv;
  double lambda = 0.0;
};

inline RobustModeBlocks MakeRobustModeBlocks(const JumpLinearSystem& system, const QuadraticWeights& weights,
                                             const RobustOptions& options, int i) {
  const Eigen::Index n = system.num_states();
  const ModeUncertainty& u = system.uncertainty(i);
  const double mu = options.mu;
  RobustModeBlocks b;
  b.Q_inv = weights.Q(i).llt().solve(Eigen::MatrixXd::Identity(n, n));
  b.R_inv = weights.R(i).llt().solve(Eigen::MatrixXd::Identity(system.num_inputs(), system.num_inputs()));
  // λ_i = (1 + α)||μ HᵀH||₂. Where H = 0 the penalty λ‖E_F x + E_B u‖² is
  // absent: drop the uncertainty rows (λ⁻¹ would be infinite).
  const double hth = (u.H.transpose() * u.H).operatorNorm();
  const bool has_rows = hth > 0.0;
  const Eigen::Index l = has_rows ? u.E_F.rows() : 0;
  b.lambda = !has_rows ? 0.0 : (std::isinf(mu) ? std::numeric_limits<double>::infinity()
                                               : (1.0 + options.alpha) * mu * hth);
  b.F_hat.resize(n + l, n);
  b.B_hat.resize(n + l, system.num_inputs());
  b.I_hat = Eigen::MatrixXd::Zero(n + l, n);
  b.I_hat.topRows(n).setIdentity();
  b.F_hat.topRows(n) = system.F(i);
  b.B_hat.topRows(n) = system.B(i);
  if (has_rows) {
    b.F_hat.bottomRows(l) = u.E_F;
    b.B_hat.bottomRows(l) = u.E_B;
  }
  // W = blkdiag(μ⁻¹I − λ⁻¹HHᵀ, λ⁻¹I_l); the exact limit μ → ∞ gives W = 0.
  b.W = Eigen::MatrixXd::Zero(n + l, n + l);
  if (!std::isinf(mu)) {
    b.W.topLeftCorner(n, n) = Eigen::MatrixXd::Identity(n, n) / mu;
    if (has_rows) {
      b.W.topLeftCorner(n, n) -= u.H * u.H.transpose() / b.lambda;
      b.W.bottomRightCorner(l, l) = Eigen::MatrixXd::Identity(l, l) / b.lambda;
    }
  }
  return b;
}

// Number of uncertainty rows the block matrix of mode i keeps (0 where H_i = 0).
inline Eigen::Index RobustRows(const RobustModeBlocks& b) { return b.F_hat.rows() - b.F_hat.cols(); }

//   M = [Ψ⁻¹ 0 0 0 I 0; 0 R⁻¹ 0 0 0 I; 0 0 Q⁻¹ 0 0 0;
//        0 0 0 W Î −B̂; I 0 0 Îᵀ 0 0; 0 I 0 −B̂ᵀ 0 0]
// with block sizes n, m, n, n+l, n, m.
inline Eigen::MatrixXd AssembleBlockMatrix(const RobustModeBlocks& b, const Eigen::MatrixXd& Psi_inv) {
  const Eigen::Index n = b.F_hat.cols(), m = b.B_hat.cols(), nl = b.F_hat.rows();
  const Eigen::Index o2 = n, o3 = n + m, o4 = 2 * n + m, o5 = o4 + nl, o6 = o5 + n;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(o6 + m, o6 + m);
  M.block(0, 0, n, n) = Psi_inv;
  M.block(0, o5, n, n).setIdentity();
  M.block(o2, o2, m, m) = b.R_inv;
  M.block(o2, o6, m, m).setIdentity();
  M.block(o3, o3, n, n) = b.Q_inv;
  M.block(o4, o4, nl, nl) = b.W;
  M.block(o4, o5, nl, n) = b.I_hat;
  M.block(o4, o6, nl, m) = -b.B_hat;
  M.block(o5, 0, n, n).setIdentity();
  M.block(o5, o4, n, nl) = b.I_hat.transpose();
  M.block(o6, o2, m, m).setIdentity();
  M.block(o6, o4, m, nl) = -b.B_hat.transpose();
  return M;
}

// The reference: M X = rhs, rhs = [0; 0; −I; F̂; 0; 0], by one dense LU in
// `Scalar` arithmetic (double, or long double for an extended-precision
// reference), then L = X₅, K = X₆, P = −X₃ + F̂ᵀX₄ (symmetrized). Returns the
// LU estimate of the reciprocal condition number of M. This is how
// SolveRobustRecursion solved the step before the elimination; now only the
// tests call it.
template <typename Scalar = double>
double DenseRobustModeStep(const RobustModeBlocks& b, const Eigen::MatrixXd& Psi, Eigen::MatrixXd* K,
                           Eigen::MatrixXd* L, Eigen::MatrixXd* P) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  const Eigen::Index n = b.F_hat.cols(), m = b.B_hat.cols(), nl = b.F_hat.rows();
  const Eigen::Index o3 = n + m, o4 = 2 * n + m, o5 = o4 + nl, o6 = o5 + n;
  Matrix M = AssembleBlockMatrix(b, Eigen::MatrixXd::Zero(n, n)).cast<Scalar>();
  M.topLeftCorner(n, n) = Eigen::LLT<Matrix>(Psi.cast<Scalar>()).solve(Matrix::Identity(n, n));
  const Matrix F_hat = b.F_hat.cast<Scalar>();
  Matrix rhs = Matrix::Zero(M.rows(), n);
  rhs.block(o3, 0, n, n) = -Matrix::Identity(n, n);
  rhs.block(o4, 0, nl, n) = F_hat;
  const Eigen::PartialPivLU<Matrix> lu(M);
  const Matrix X = lu.solve(rhs);
  *L = X.block(o5, 0, n, n).template cast<double>();
  *K = X.block(o6, 0, m, n).template cast<double>();
  const Matrix next = -X.block(o3, 0, n, n) + F_hat.transpose() * X.block(o4, 0, nl, n);
  *P = (Scalar(0.5) * (next + next.transpose())).template cast<double>();
  return static_cast<double>(lu.rcond());
}

// ---------------------------------------------------------------------------
// The block elimination, templated on (N, M, L).

constexpr int SizeSum(int a, int b) { return a == Eigen::Dynamic || b == Eigen::Dynamic ? Eigen::Dynamic : a + b; }

template <int N, int M, int L>
struct RobustMatrices {
  using State = Eigen::Matrix<double, N, N>;    // F, Q, W_t, Ψ, Ψ̃, T⁻¹, P, L (n×n)
  using Input = Eigen::Matrix<double, N, M>;    // B (n×m)
  using Weight = Eigen::Matrix<double, M, M>;   // R (m×m)
  using Gain = Eigen::Matrix<double, M, N>;     // K (m×n)
  using RowsF = Eigen::Matrix<double, L, N>;    // E_F (l×n)
  using RowsB = Eigen::Matrix<double, L, M>;    // E_B (l×m)
  static constexpr int kReduced = SizeSum(M, L);  // G is (m+l)×(m+l)
  using Reduced = Eigen::Matrix<double, kReduced, kReduced>;
  static constexpr int kSize = SizeSum(SizeSum(SizeSum(N, N), SizeSum(N, N)), SizeSum(SizeSum(M, M), L));
  using BlockVector = Eigen::Matrix<double, kSize, 1>;  // a column of M (4n+2m+l)
};

// The per-mode constants in (N, M, L) storage, sliced from RobustModeBlocks so
// that λ and W are defined in one place.
template <int N, int M, int L>
struct RobustModeData {
  using T = RobustMatrices<N, M, L>;
  typename T::State F, Q, W_t;
  typename T::Input B;
  typename T::Weight R;
  typename T::RowsF E_F;
  typename T::RowsB E_B;
  double w_b = 0.0;  // λ⁻¹ (0 in the exact limit)
  // Column sums of |M| with the Ψ⁻¹ block left out: ||M||₁ per step needs only
  // the column sums of |Ψ⁻¹| on top of the first n of them.
  Eigen::Matrix<double, 1, T::kSize> column_sums;

  RobustModeData(const RobustModeBlocks& b, const Eigen::MatrixXd& Q_i, const Eigen::MatrixXd& R_i) {
    const Eigen::Index n = b.F_hat.cols(), l = RobustRows(b);
    F = b.F_hat.topRows(n);
    B = b.B_hat.topRows(n);
    E_F = b.F_hat.bottomRows(l);
    E_B = b.B_hat.bottomRows(l);
    W_t = b.W.topLeftCorner(n, n);
    w_b = l > 0 ? b.W(n, n) : 0.0;
    Q = Q_i;
    R = R_i;
    column_sums = AssembleBlockMatrix(b, Eigen::MatrixXd::Zero(n, n)).cwiseAbs().colwise().sum();
  }
};

// The factors of M for one Ψ (T⁻¹, Ψ̃ and the inverse of the reduced
// system), the gains they give, and M⁻¹b for any b, which the condition
// estimate needs.
template <int N, int M, int L>
class RobustBlockSolver {
 public:
  using T = RobustMatrices<N, M, L>;

  RobustBlockSolver(const RobustModeData<N, M, L>& d, const typename T::State& Psi) : d_(d), Psi_(Psi) {
    const Eigen::Index n = Psi.rows();
    const typename T::State Tm = T::State::Identity(n, n) + d.W_t * Psi;
    T_inv_ = Tm.inverse();
    // Ψ̃ = (Ψ⁻¹ + W_t)⁻¹ is symmetric; ΨT⁻¹ is it up to round-off.
    const typename T::State Psi_T = Psi * T_inv_;
    Psi_tilde_ = 0.5 * (Psi_T + Psi_T.transpose());
    Psi_tilde_B_ = Psi_tilde_ * d.B;
    T_inv_B_ = T_inv_ * d.B;
    const typename T::Weight S = d.R + d.B.transpose() * Psi_tilde_B_;
    if (PenaltyForm()) {
      penalty_inv_ = (S + d.E_B.transpose() * d.E_B / d.w_b).inverse();
    } else {
      const Eigen::Index m = d.B.cols(), l = d.E_B.rows();
      typename T::Reduced G(m + l, m + l);
      G.template topLeftCorner<M, M>(m, m) = S;
      if constexpr (L != 0) {
        G.template topRightCorner<M, L>(m, l) = d.E_B.transpose();
        G.template bottomLeftCorner<L, M>(l, m) = d.E_B;
        G.template bottomRightCorner<L, L>(l, l) = -d.w_b * Eigen::Matrix<double, L, L>::Identity(l, l);
      }
      G_inv_ = G.inverse();
    }
  }

  // K = X₆, L = X₅ and P = −X₃ + F̂ᵀX₄ for the right-hand side of DESIGN.md,
  // P in the Joseph-like form (symmetrized against round-off)
  //   P = Q + AᵀΨ̃A + KᵀRK + (E_F + E_BK)ᵀY_b,
  // equal to Q + FᵀΨ̃A + E_FᵀY_b because the difference is Kᵀ times the first
  // row of the reduced system, S K + E_BᵀY_b + BᵀΨ̃F = 0. As in the LQR step
  // (lqr_step.h) this avoids the cancellation in FᵀΨ̃F − FᵀΨ̃B(…) when Ψ is
  // large; with l = 0 and μ = ∞ it is the LQR step.
  void Gains(typename T::Gain* K, typename T::State* L_cl, typename T::State* P) const {
    typename T::RowsF Y_b;
    SolveReduced<N>(-Psi_tilde_B_.transpose() * d_.F, d_.E_F, K, &Y_b);
    const typename T::State A = d_.F + d_.B * (*K);
    *L_cl = T_inv_ * A;
    typename T::State next = A.transpose() * Psi_tilde_ * A + K->transpose() * d_.R * (*K) + d_.Q;
    if constexpr (L != 0) next.noalias() += (d_.E_F + d_.E_B * (*K)).transpose() * Y_b;
    *P = 0.5 * (next + next.transpose());
  }

  // x = M⁻¹b by the elimination of the header comment.
  typename T::BlockVector Solve(const typename T::BlockVector& b) const {
    using Vec = Eigen::Matrix<double, N, 1>;
    using VecM = Eigen::Matrix<double, M, 1>;
    using VecL = Eigen::Matrix<double, L, 1>;
    const Eigen::Index n = d_.F.cols(), m = d_.B.cols(), l = d_.E_B.rows();
    const Eigen::Index o2 = n, o3 = n + m, o4 = 2 * n + m, o5 = o4 + n + l, o6 = o5 + n;
    const Vec b1 = b.template segment<N>(0, n);
    const VecM b2 = b.template segment<M>(o2, m);
    const Vec d = b.template segment<N>(o5, n) - Psi_ * b1;
    const Vec c = b.template segment<N>(o4, n) - d_.W_t * d;
    const Vec h = Psi_tilde_ * c;
    const VecM r = d_.R * b2 - b.template segment<M>(o6, m) - d_.B.transpose() * (d + h);
    VecM x6;
    VecL y_b;
    SolveReduced<1>(r, b.template segment<L>(o4 + n, l), &x6, &y_b);
    const Vec x5 = T_inv_ * c + T_inv_B_ * x6;
    typename T::BlockVector x(b.size());
    x.template segment<N>(0, n) = Psi_ * (b1 - x5);
    x.template segment<M>(o2, m) = d_.R * (b2 - x6);
    x.template segment<N>(o3, n) = d_.Q * b.template segment<N>(o3, n);
    x.template segment<N>(o4, n) = d + h + Psi_tilde_B_ * x6;
    if constexpr (L != 0) x.template segment<L>(o4 + n, l) = y_b;
    x.template segment<N>(o5, n) = x5;
    x.template segment<M>(o6, m) = x6;
    return x;
  }

  // The estimate PartialPivLU::rcond() gives for M, 1/(||M||₁ · est ||M⁻¹||₁),
  // by the same estimator on the solves above, so that the reported condition
  // keeps its meaning (and value, up to round-off).
  double ReciprocalCondition() const {
    const Eigen::Index n = Psi_.rows();
    const typename T::State Psi_inv = Psi_.llt().solve(T::State::Identity(n, n));
    Eigen::Matrix<double, 1, T::kSize> sums = d_.column_sums;
    sums.head(n) += Psi_inv.cwiseAbs().colwise().sum();
    const double norm = sums.maxCoeff();
    const double inverse_norm = InverseNormEstimate();
    return norm == 0.0 || inverse_norm == 0.0 ? 0.0 : (1.0 / inverse_norm) / norm;
  }

 private:
  // A lower bound on ||M⁻¹||₁ by Hager's ascent with Higham's extra vector
  // (Higham 1988, Algorithms 4.1 and 5.1), step for step as Eigen's
  // rcond_invmatrix_L1_norm_estimate (Eigen 3.4, ConditionEstimator.h) runs
  // it on an LU; M = Mᵀ, so the adjoint solves are solves with M.
  double InverseNormEstimate() const {
    using Vector = typename T::BlockVector;
    const Eigen::Index size = d_.column_sums.size();
    Vector v = Solve(Vector::Constant(size, 1.0 / static_cast<double>(size)));
    double lower_bound = v.template lpNorm<1>();
    double old_lower_bound = lower_bound;
    Vector sign = Vector::Zero(size), old_sign = Vector::Zero(size);
    Eigen::Index index = -1, old_index = -1;
    for (int k = 0; k < 4; ++k) {
      sign = (v.array() < 0.0).select(-Vector::Ones(size), Vector::Ones(size));
      if (k > 0 && sign == old_sign) break;  // stagnated
      Solve(sign).cwiseAbs().maxCoeff(&index);
      if (index == old_index) break;  // stagnated
      v = Solve(Vector::Unit(size, index));  // column `index` of M⁻¹
      lower_bound = v.template lpNorm<1>();
      if (lower_bound <= old_lower_bound) break;  // no ascent
      old_sign = sign;
      old_index = index;
      old_lower_bound = lower_bound;
    }
    // Higham's guard against cancellation: v_i = (−1)^i (1 + i/(size − 1)).
    for (Eigen::Index i = 0; i < size; ++i)
      v[i] = (i % 2 == 0 ? 1.0 : -1.0) * (1.0 + static_cast<double>(i) / static_cast<double>(size - 1));
    const double alternate = 2.0 * Solve(v).template lpNorm<1>() / (3.0 * static_cast<double>(size));
    return std::max(lower_bound, alternate);
  }

  // With more uncertainty rows than inputs and w_b > 0, G is nearly singular
  // for large λ (−w_b on the left null space of E_B), so that form loses
  // digits the dense LU keeps; eliminating Y_b = λ(b₄b + E_B X₆) from (4b)
  // instead leaves the m×m system (S + λE_BᵀE_B) X₆ = r − λE_Bᵀb₄b, which
  // is well conditioned exactly then (E_B of full column rank). For l ≤ m
  // (and in the exact limit w_b = 0) G is the well-conditioned one.
  bool PenaltyForm() const {
    if constexpr (L == Eigen::Dynamic || M == Eigen::Dynamic || L > M)
      return d_.E_B.rows() > d_.B.cols() && d_.w_b > 0.0;
    return false;
  }

  // X₆ and Y_b from (4b) and (6) with C right-hand sides:
  //   G [X₆; Y_b] = [r; −b₄b], or the penalty form above.
  template <int C>
  void SolveReduced(const Eigen::Matrix<double, M, C>& r, const Eigen::Matrix<double, L, C>& b4b,
                    Eigen::Matrix<double, M, C>* x6, Eigen::Matrix<double, L, C>* y_b) const {
    if (PenaltyForm()) {
      const double lambda = 1.0 / d_.w_b;
      *x6 = penalty_inv_ * (r - lambda * d_.E_B.transpose() * b4b);
      *y_b = lambda * (b4b + d_.E_B * (*x6));
      return;
    }
    const Eigen::Index m = d_.B.cols(), l = d_.E_B.rows();
    Eigen::Matrix<double, T::kReduced, C> rhs(m + l, r.cols());
    rhs.template topRows<M>(m) = r;
    if constexpr (L != 0) rhs.template bottomRows<L>(l) = -b4b;
    const Eigen::Matrix<double, T::kReduced, C> z = G_inv_ * rhs;
    *x6 = z.template topRows<M>(m);
    if constexpr (L != 0) *y_b = z.template bottomRows<L>(l);
  }

  const RobustModeData<N, M, L>& d_;
  const typename T::State& Psi_;
  typename T::State T_inv_, Psi_tilde_;
  typename T::Input Psi_tilde_B_, T_inv_B_;
  typename T::Reduced G_inv_;      // G⁻¹, (m+l)×(m+l)
  typename T::Weight penalty_inv_;  // (S + λE_BᵀE_B)⁻¹, the penalty form only
};

// One step for one mode: K, L, P from Ψ; returns the reciprocal condition
// estimate of M.
template <int N, int M, int L>
double RobustModeStep(const RobustModeData<N, M, L>& d, const typename RobustMatrices<N, M, L>::State& Psi,
                      typename RobustMatrices<N, M, L>::Gain* K, typename RobustMatrices<N, M, L>::State* L_cl,
                      typename RobustMatrices<N, M, L>::State* P) {
  const RobustBlockSolver<N, M, L> solver(d, Psi);
  solver.Gains(K, L_cl, P);
  return solver.ReciprocalCondition();
}

// What the step records besides K and P: L of the latest call and of the one
// before (the driver's last call is the residual evaluation, so the returned
// gains go with the L before it), and the smallest condition estimate of
// every call.
template <int N>
struct RobustTrace {
  std::vector<Eigen::Matrix<double, N, N>> L_latest, L_previous;
  double min_rcond = 1.0;
};

// The step over every mode, for RunBackwardRecursion. `system` and `trace`
// must outlive the step.
template <int N, int M, int L>
class RobustStep {
 public:
  using StateMatrix = typename RobustMatrices<N, M, L>::State;
  using GainMatrix = typename RobustMatrices<N, M, L>::Gain;

  RobustStep(const JumpLinearSystem& system, const QuadraticWeights& weights,
             const std::vector<RobustModeBlocks>& blocks, RobustTrace<N>* trace)
      : chain_(system.chain()), trace_(trace) {
    for (int i = 0; i < system.num_modes(); ++i) data_.emplace_back(blocks[i], weights.Q(i), weights.R(i));
    trace_->L_latest.resize(data_.size());
    trace_->L_previous.resize(data_.size());
  }

  void operator()(const std::vector<StateMatrix>& P_next, std::vector<GainMatrix>* K,
                  std::vector<StateMatrix>* P) const {
    const int s = chain_.num_modes();
    K->resize(s);
    P->resize(s);
    std::swap(trace_->L_previous, trace_->L_latest);
    for (int i = 0; i < s; ++i) {
      const StateMatrix Psi = CoupledCost(chain_, P_next, i);
      const double rcond = RobustModeStep<N, M, L>(data_[i], Psi, &(*K)[i], &trace_->L_latest[i], &(*P)[i]);
      trace_->min_rcond = std::min(trace_->min_rcond, rcond);
    }
  }

 private:
  const MarkovChain& chain_;
  std::vector<RobustModeData<N, M, L>> data_;
  RobustTrace<N>* trace_;
};

// Calls fn(SizeConstant<N>{}, SizeConstant<M>{}, SizeConstant<L>{}) with the
// fixed sizes of a system with n states, m inputs and l uncertainty rows in
// every mode when they have an instantiation (one input, three or four states,
// l = 0 or 1: the cross-check problem and the SRPAR plant with and without
// uncertainty), else with Eigen::Dynamic. l = −1 says the modes differ in l.
template <typename Fn>
decltype(auto) DispatchRobustOnSize(Eigen::Index n, Eigen::Index m, Eigen::Index l, Fn&& fn) {
  using D = SizeConstant<Eigen::Dynamic>;
  if (m == 1 && (l == 0 || l == 1) && (n == 3 || n == 4)) {
    if (n == 3 && l == 0) return fn(SizeConstant<3>{}, SizeConstant<1>{}, SizeConstant<0>{});
    if (n == 3) return fn(SizeConstant<3>{}, SizeConstant<1>{}, SizeConstant<1>{});
    if (l == 0) return fn(SizeConstant<4>{}, SizeConstant<1>{}, SizeConstant<0>{});
    return fn(SizeConstant<4>{}, SizeConstant<1>{}, SizeConstant<1>{});
  }
  return fn(D{}, D{}, D{});
}

}  // namespace mjls::core::internal
