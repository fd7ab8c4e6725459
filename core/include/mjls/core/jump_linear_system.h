#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/markov_chain.h"

namespace mjls::core {

/// Norm-bounded uncertainty of one mode: [δF δB] = H Δ [E_F E_B], ||Δ|| ≤ 1
/// (paper eq. 8). Sizes: H n×q, E_F l×n, E_B l×m.
struct ModeUncertainty {
  Eigen::MatrixXd H;
  Eigen::MatrixXd E_F;
  Eigen::MatrixXd E_B;
};

/// x_{k+1} = F_θ x_k + B_θ u_k with θ_k a Markov chain (paper eq. 2), with
/// optional uncertainty per mode (eq. 7). Immutable once constructed.
class JumpLinearSystem {
 public:
  /// F: s matrices n×n, B: s matrices n×m, uncertainty: empty or s entries.
  /// All entries finite. Throws std::invalid_argument naming the field
  /// ("F", "B", "H", "E_F", "E_B"), the mode (1-based, as users count) and the
  /// expected shape.
  JumpLinearSystem(MarkovChain chain, std::vector<Eigen::MatrixXd> F,
                   std::vector<Eigen::MatrixXd> B,
                   std::vector<ModeUncertainty> uncertainty = {});

  int num_modes() const { return chain_.num_modes(); }
  int num_states() const { return static_cast<int>(F_[0].rows()); }
  int num_inputs() const { return static_cast<int>(B_[0].cols()); }
  const MarkovChain& chain() const { return chain_; }
  const Eigen::MatrixXd& F(int i) const { return F_[i]; }
  const Eigen::MatrixXd& B(int i) const { return B_[i]; }
  bool has_uncertainty() const { return !uncertainty_.empty(); }
  /// Throws std::invalid_argument unless has_uncertainty(); i in 0..s−1.
  const ModeUncertainty& uncertainty(int i) const;

 private:
  MarkovChain chain_;
  std::vector<Eigen::MatrixXd> F_;
  std::vector<Eigen::MatrixXd> B_;
  std::vector<ModeUncertainty> uncertainty_;
};

/// Quadratic weights of the cost (paper eq. 3), one set per mode: Q_i n×n, R_i m×m, and, for the
/// generality of SciPy's solve_discrete_are and MATLAB's dlqr/idare, an optional cross term S_i
/// (n×m, MATLAB's N) and a discount β ∈ (0, 1]: the cost Σ_k β^k (x_kᵀQ_θx_k + 2x_kᵀS_θu_k + u_kᵀR_θu_k),
/// equivalent to the undiscounted cost of (√β F_i, √β B_i). The paper's weights (the two-argument
/// constructor) have S = 0, β = 1, Q_i positive semidefinite and R_i positive definite; the general
/// ones (General) only need Q_i, R_i symmetric: the solvers refuse R_i + B_iᵀΨ_iB_i that is not
/// positive definite where it occurs. Symmetric means |M − Mᵀ|_ij ≤ 1e-10·max(1, max|M_ij|),
/// semidefinite λ_min ≥ −1e-12·max(1, max|M_ij|): the same checks as every terminal cost.
class QuadraticWeights {
 public:
  /// The paper's weights. Throws std::invalid_argument naming "Q" or "R", the mode (1-based) and
  /// the violated property (shape, symmetry, definiteness, finiteness).
  QuadraticWeights(std::vector<Eigen::MatrixXd> Q, std::vector<Eigen::MatrixXd> R);

  /// General weights: Q_i, R_i symmetric of any inertia, S empty (zero) or one n×m matrix per mode,
  /// discount in (0, 1]. Throws std::invalid_argument naming "Q", "R", "S" or "discount" (and the
  /// mode, 1-based) for a bad shape, non-finite entries, asymmetry or a discount out of range.
  [[nodiscard]] static QuadraticWeights General(std::vector<Eigen::MatrixXd> Q, std::vector<Eigen::MatrixXd> R,
                                                std::vector<Eigen::MatrixXd> S = {}, double discount = 1.0);

  int num_modes() const { return static_cast<int>(Q_.size()); }
  const Eigen::MatrixXd& Q(int i) const { return Q_[i]; }
  const Eigen::MatrixXd& R(int i) const { return R_[i]; }
  /// S_i (n×m); an empty matrix when has_cross_term() is false (S = 0).
  const Eigen::MatrixXd& S(int i) const;
  bool has_cross_term() const { return !S_.empty(); }
  double discount() const { return discount_; }
  /// S = 0, β = 1, every Q_i positive semidefinite and R_i positive definite (the paper's cost).
  bool is_standard() const { return standard_; }

  /// Throws std::invalid_argument unless the weights have the system's number
  /// of modes, states and inputs (S: n×m).
  void CheckCompatible(const JumpLinearSystem& system) const;
  /// Throws std::invalid_argument unless every Q_i is positive definite
  /// (required by the robust regulator, whose block matrix holds Q_i⁻¹).
  void CheckQPositiveDefinite() const;
  /// Throws std::invalid_argument naming the first general feature ("S", "discount", "Q" not
  /// semidefinite, "R" not definite, with the mode) unless is_standard(); `who` says which solver.
  void CheckStandard(const std::string& who) const;

 private:
  QuadraticWeights() = default;

  std::vector<Eigen::MatrixXd> Q_;
  std::vector<Eigen::MatrixXd> R_;
  std::vector<Eigen::MatrixXd> S_;  // empty: S = 0
  double discount_ = 1.0;
  bool standard_ = true;
};

/// Closed-loop matrices A_i = F_i + B_i K_i for u = K_i x (K: one m×n gain per mode); std::invalid_argument naming "K" and the mode for a wrong count or shape.
std::vector<Eigen::MatrixXd> ClosedLoop(const JumpLinearSystem& system,
                                        const std::vector<Eigen::MatrixXd>& K);

}  // namespace mjls::core
