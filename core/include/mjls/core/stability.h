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
  kPerMode,     ///< the paper's eq. (19): max_i r_σ(A_i) against 1
  kMeanSquare,  ///< r_σ(𝒯) against 1 (Costa et al. 2005, Thm 3.9; on the |λ|² scale)
};
const char* ToString(StabilityCriterion criterion);  // "per_mode", "mean_square"
bool FromString(const std::string& name, StabilityCriterion* criterion);

/// Three values: a radius within tolerance + its error bound of 1 is undecided in double
/// precision, never decided by rounding (docs/numerics.md, "Verdicts in three values").
enum class Verdict {
  kStable,     ///< r < 1 − (tolerance + bound), or (per mode) r = 1 by a structural z = 1 only
  kUnstable,   ///< r > 1 + (tolerance + bound), or a Jordan block at z = 1
  kUndecided,  ///< |r − 1| ≤ tolerance + bound: double precision cannot tell
};
const char* ToString(Verdict verdict);  // "stable", "unstable", "undecided"
bool FromString(const std::string& name, Verdict* verdict);

/// A stability verdict that records how it was reached.
struct StabilityVerdict {
  StabilityCriterion criterion = StabilityCriterion::kMeanSquare;
  double tolerance = 1e-9;
  double radius = 0.0;  ///< the radius the criterion compares with 1
  /// |computed radius − exact radius of the given matrices| ≤ radius_bound to first order, from
  /// the eigenvalues' condition numbers (SpectralRadiusErrorBound); 0 when only a radius was given.
  double radius_bound = 0.0;
  Verdict verdict = Verdict::kUnstable;
  /// Per mode: the radius is 1 up to rounding because of a structural unit eigenvalue (one that
  /// no gain moves, PBH) and the rest of the spectrum is decided inside the unit circle: the
  /// paper's "≤ 1" holds, marginally ("marginal (structural z = 1)"); verdict is kStable.
  bool structural = false;
  /// A defective (Jordan) eigenvalue at z = 1 made the verdict kUnstable.
  bool jordan_at_one = false;
  bool stable = false;  ///< verdict == kStable
};

/// Default tolerance of every verdict: round-off never decides 1 ± 1e-15.
inline constexpr double kStabilityTolerance = 1e-9;

/// First-order error bound of the computed SpectralRadius(A) (LAPACK's dgeevx bound, Anderson
/// et al., LAPACK Users' Guide §4.8): per eigenvalue λ_k with |λ_k| ≥ r/2, δ_k = κ_k·n·ε·‖A‖_F with
/// κ_k = ‖x_k‖‖y_k‖/|y_kᴴx_k| (right, left eigenvectors, by inverse iteration); the bound is the
/// largest shift of max_k |λ_k| under |λ_k| ± δ_k. Large (≈ 1/√ε relative or +∞) for a defective
/// dominant eigenvalue, +∞ for a non-finite A. O(n³) per eigenvalue near r. Never throws.
double SpectralRadiusErrorBound(const Eigen::MatrixXd& A);

/// Whether A has a defective eigenvalue at exactly 1 up to rounding: two computed eigenvalues
/// within 10·√(nε‖A‖_F) of 1 and rank((A − I)²) < rank(A − I) < n, ranks with the threshold
/// 16·n·ε·max(1, ‖A‖_F) on the singular values.
bool HasJordanBlockAtOne(const Eigen::MatrixXd& A);

/// The verdict of one square matrix's spectral radius against 1 (criterion is recorded only):
/// radius SpectralRadius(A), its bound, kUndecided within tolerance + bound of 1 unless a Jordan
/// block at 1 (kUnstable) or, with structural_unit (A has an eigenvalue at exactly 1 that the
/// model fixes, e.g. an uncontrollable mode), the other eigenvalues decide (kStable with
/// `structural`, kUnstable, or kUndecided). Throws std::invalid_argument for tolerance < 0.
StabilityVerdict AssessMatrix(const Eigen::MatrixXd& A, StabilityCriterion criterion,
                              double tolerance = kStabilityTolerance, bool structural_unit = false);

/// The per-mode verdict of several modes' verdicts: unstable if one is, else undecided if one
/// is, else stable (structural if one is); radius the largest, its bound the largest shift.
StabilityVerdict CombinePerMode(const std::vector<StabilityVerdict>& modes, double tolerance);

StabilityVerdict Assess(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A,
                        StabilityCriterion criterion, double tolerance = kStabilityTolerance);
/// Assess(chain, A, kMeanSquare, tolerance): AssessMatrix of 𝒯 on symmetric tuples, whose radius is
/// MeanSquareRadius(chain, A) bit for bit (+∞ and kUnstable for a non-finite loop).
StabilityVerdict AssessMeanSquare(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A,
                                  double tolerance = kStabilityTolerance);
/// Verdict of A (s n×n) above (with the radii's bounds, no structural knowledge), of a radius and
/// its bound here (NaN or +∞: unstable); std::invalid_argument for a bad A, tolerance or bound < 0.
StabilityVerdict Assess(double radius, StabilityCriterion criterion,
                        double tolerance = kStabilityTolerance, double radius_bound = 0.0);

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
  /// AssessMatrix(F_i + B_i K_i, kPerMode, tolerance, structural z = 1 in mode i), one per mode.
  std::vector<StabilityVerdict> mode_verdict;
  StabilityVerdict per_mode;        ///< CombinePerMode(mode_verdict) (the paper's eq. 19)
  StabilityVerdict mean_square;     ///< AssessMatrix of 𝒯 on symmetric tuples
  /// FindUncontrollableModes(system) with its defaults (|λ| ≥ 1 − 1e-9): each
  /// stays an eigenvalue of F_i + B_i K_i for every K, so mode_radius[i] ≥ |λ|.
  std::vector<UncontrollableMode> uncontrollable;
};

/// Whether an uncontrollable mode is z = 1 (a real eigenvalue within 1e-9 of 1): it stays an
/// eigenvalue of F_i + B_i K_i for every K ("structural z = 1").
bool IsStructuralUnit(const UncontrollableMode& mode);

/// K: one m×n gain per mode (u = K_i x). Throws std::invalid_argument for gains
/// of the wrong count or size (naming the mode) or a negative tolerance.
[[nodiscard]] ClosedLoopStability AssessClosedLoop(const JumpLinearSystem& system,
                                                   const std::vector<Eigen::MatrixXd>& K,
                                                   double tolerance = kStabilityTolerance);

}  // namespace mjls::core
