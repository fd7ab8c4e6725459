#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/jump_linear_system.h"
#include "mjls/core/markov_chain.h"

namespace mjls::core {

/// max |eig(A)| of a square A, O(n³): 0 if empty, +∞ if not finite, NaN if the eigen-solve fails. Never throws.
double SpectralRadius(const Eigen::MatrixXd& A);

/// SpectralRadius(A_i) for each mode.
std::vector<double> ModeSpectralRadii(const std::vector<Eigen::MatrixXd>& A);

/// The second-moment operator (Costa, Fragoso & Marques 2005, ch. 3), (s·n²)² doubles:
///   𝒯 = (Pᵀ ⊗ I_{n²}) · blkdiag(A_1 ⊗ A_1, …, A_s ⊗ A_s),
/// acting on [vec(X_1); …; vec(X_s)], X_i = E[x xᵀ 1{θ=i}]. Throws std::invalid_argument unless A is s n×n matrices.
Eigen::MatrixXd SecondMomentOperator(const MarkovChain& chain,
                                     const std::vector<Eigen::MatrixXd>& A);

/// r_σ(𝒯): the closed loop x_{k+1} = A_θ x_k is mean-square stable iff < 1. Computed on the invariant subspace of
/// symmetric X_i (size s·n(n+1)/2), which holds the spectral radius (𝒯 is positive on the PSD cone): one eigen-solve,
/// O(s³n⁶) (s = 2, n = 4: 20×20). +∞ for a non-finite loop. Throws std::invalid_argument as SecondMomentOperator.
double MeanSquareRadius(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A);

enum class StabilityCriterion {
  kPerMode,     ///< the paper's eq. (19): max_i r_σ(A_i) ≤ 1 + tolerance
  kMeanSquare,  ///< r_σ(𝒯) < 1 − tolerance (Costa et al. 2005, Thm 3.9)
};
const char* ToString(StabilityCriterion criterion);  // "per_mode", "mean_square"
bool FromString(const std::string& name, StabilityCriterion* criterion);

/// A stability verdict that records how it was reached.
struct StabilityVerdict {
  StabilityCriterion criterion = StabilityCriterion::kMeanSquare;
  double tolerance = 1e-9;
  double radius = 0.0;  ///< the radius the criterion compares with 1
  bool stable = false;
};

/// Default tolerance of every verdict: round-off never decides 1 ± 1e-15.
inline constexpr double kStabilityTolerance = 1e-9;

StabilityVerdict Assess(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A,
                        StabilityCriterion criterion, double tolerance = kStabilityTolerance);
/// Verdict of A (s n×n) above, of a radius here (NaN: unstable); std::invalid_argument for a bad A or tolerance < 0.
StabilityVerdict Assess(double radius, StabilityCriterion criterion,
                        double tolerance = kStabilityTolerance);

/// An eigenvalue of F_i that no input can move (PBH: rank[λI − F_i, B_i] < n).
struct UncontrollableMode {
  int mode = 0;  ///< 0-based
  std::complex<double> eigenvalue;
  /// Smallest singular value of [λI − F_i, B_i] relative to its largest.
  double rank_margin = 0.0;
};

/// "mode 2: eigenvalue 1 (|z| = 1) is uncontrollable (PBH); no gain can move it" (modes from 1;
/// a complex eigenvalue as re±imi).
std::string Describe(const UncontrollableMode& mode);

/// PBH test on every eigenvalue with |λ| ≥ min_magnitude (default 1 − 1e-9: marginal and unstable
/// ones). rank_tolerance is relative to the largest singular value. Cost per mode: an eigen-solve
/// of F_i and one SVD of the n×(n+m) PBH matrix per eigenvalue tested, O(n³(n+m)) at most.
std::vector<UncontrollableMode> FindUncontrollableModes(const JumpLinearSystem& system,
                                                        double min_magnitude = 1.0 - 1e-9,
                                                        double rank_tolerance = 1e-9);

/// The closed loop x_{k+1} = (F_i + B_i K_i) x_k of given gains under both
/// criteria, with the eigenvalues of (F_i, B_i) that no gain can move.
struct ClosedLoopStability {
  std::vector<double> mode_radius;  ///< r_σ(F_i + B_i K_i), one per mode
  StabilityVerdict per_mode;        ///< max_i mode_radius[i] ≤ 1 + tolerance (the paper's eq. 19)
  StabilityVerdict mean_square;     ///< r_σ(𝒯) < 1 − tolerance
  /// FindUncontrollableModes(system) with its defaults (|λ| ≥ 1 − 1e-9): each
  /// stays an eigenvalue of F_i + B_i K_i for every K, so mode_radius[i] ≥ |λ|.
  std::vector<UncontrollableMode> uncontrollable;
};

/// K: one m×n gain per mode (u = K_i x). Throws std::invalid_argument for gains
/// of the wrong count or size (naming the mode) or a negative tolerance.
[[nodiscard]] ClosedLoopStability AssessClosedLoop(const JumpLinearSystem& system,
                                                   const std::vector<Eigen::MatrixXd>& K,
                                                   double tolerance = kStabilityTolerance);

}  // namespace mjls::core
