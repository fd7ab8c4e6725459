#pragma once

// Imperfect mode knowledge: the controller applies the gain of a detected mode θ̂ instead of the
// true θ. With a memoryless detector, P(θ̂_k = l | θ_k = j) = ψ_jl, the pair (θ_k, θ̂_k) is a Markov
// chain on s² states and x_{k+1} = A_(θ,θ̂) x_k is an MJLS on it (DESIGN.md, "Imperfect mode
// knowledge"; issue 24, item 5).

#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "mjls/core/jump_linear_system.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/stability.h"
#include "mjls/core/types.h"

namespace mjls::core {

/// Rows of a confusion matrix sum to 1 within this (absolute); each row is then divided by its sum,
/// so that the pair chain is row-stochastic to rounding (a detector estimated from counts and
/// written with 10 digits is accepted).
inline constexpr double kDetectorRowSumTolerance = 1e-9;

/// The detector's confusion matrix Ψ checked against s modes: s×s, finite entries in [0, 1], rows
/// summing to 1 within kDetectorRowSumTolerance. Returns Ψ with every row divided by its sum.
/// Throws std::invalid_argument with 1-based rows and entries, e.g.
/// "detector: row 2 sums to 0.9, expected 1 (row-stochastic, within 1e-09)".
[[nodiscard]] Eigen::MatrixXd CheckDetector(const Eigen::MatrixXd& Psi, int num_modes);

/// The largest symmetric misclassification rate, (s − 1)/s: Ψ((s − 1)/s) has every entry 1/s, a
/// detection that says nothing about θ. 0 for s = 1.
double MaxSymmetricErrorRate(int num_modes);

/// Ψ(e) = (1 − e) I + e/(s − 1) (11ᵀ − I): the true mode is detected with probability 1 − e, every
/// other mode with e/(s − 1). s = 1 gives [1]. Throws std::invalid_argument unless s ≥ 1 and
/// e ∈ [0, MaxSymmetricErrorRate(s)].
[[nodiscard]] Eigen::MatrixXd SymmetricDetector(int num_modes, double error_rate);

/// The cross closed loops of u = K_l x on mode i: A_(i,l) = F_i + B_i K_l, s² matrices n×n in the
/// order (i, l) = (1, 1), (1, 2), …, (1, s), (2, 1), … (index i·s + l, 0-based). K: one m×n gain
/// per mode; throws std::invalid_argument as ClosedLoop.
[[nodiscard]] std::vector<Eigen::MatrixXd> CrossClosedLoop(const JumpLinearSystem& system,
                                                           const std::vector<Eigen::MatrixXd>& K);

/// The closed loop on the pair chain (θ, θ̂), with the pair states that are never entered removed.
struct PairLoop {
  /// The pair states kept, (i, l) 0-based, in the order of CrossClosedLoop: those with ψ_il > 0.
  /// A state with ψ_il = 0 is entered from nowhere (every transition into it is p_ji ψ_il = 0), so
  /// its second moment is 0 after one step and the operator's nonzero spectrum is that of the kept
  /// states (block triangular). Ψ = I keeps (i, i) only: the plain loop, bit for bit.
  std::vector<std::pair<int, int>> modes;
  /// P[(i,l) → (j,m)] = p_ij ψ_jm on the kept states (row-stochastic: the dropped columns are 0).
  Eigen::MatrixXd transition;
  /// A_(i,l) of the kept states.
  std::vector<Eigen::MatrixXd> A;
};

/// The pair loop of a chain on s modes, the s² cross closed loops A_(i,l) (CrossClosedLoop's order)
/// and a confusion matrix. Throws std::invalid_argument for a wrong count or shape of `cross`
/// ("A_(i,l)", 1-based) and as CheckDetector for Ψ.
[[nodiscard]] PairLoop BuildPairLoop(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& cross,
                                     const Eigen::MatrixXd& Psi);

/// The mean-square verdict of the pair loop: AssessMeanSquare on its kept states (𝒯 on s² modes,
/// the |λ|² scale). Throws as BuildPairLoop and for tolerance < 0.
[[nodiscard]] StabilityVerdict AssessWithDetector(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& cross,
                                                  const Eigen::MatrixXd& Psi, double tolerance = kStabilityTolerance);

/// Options of FindDetectionTolerance.
struct DetectionToleranceOptions {
  int scan_points = 32;                              ///< e = k·e_max/scan_points, k = 0..scan_points, from e = 0 up
  double resolution = 1e-6;                          ///< the bisection stops when the bracket is this narrow (in e)
  double stability_tolerance = kStabilityTolerance;  ///< of every verdict
  /// scan_points in [1, 10⁶], resolution in (0, 1), stability_tolerance in [0, 1).
  bool IsValid(std::string* why) const;
};

/// How much symmetric detection error a controller tolerates.
struct DetectionTolerance {
  /// e*: the largest e found with a stable verdict such that every scanned e below it is stable
  /// too; NaN when the loop is not stable at e = 0 (perfect detection).
  double error_rate = 0.0;
  /// The e at which the verdict was first not stable (unstable or undecided), within `resolution`
  /// above error_rate; NaN when every scanned e up to max_error_rate is stable.
  double first_not_stable = 0.0;
  double max_error_rate = 0.0;  ///< MaxSymmetricErrorRate(s), the top of the scan
  double resolution = 0.0;
  int scan_points = 0;
  StabilityVerdict at_error_rate;        ///< the verdict at error_rate (at e = 0 if none)
  StabilityVerdict at_first_not_stable;  ///< the verdict at first_not_stable (if any)
  /// kConverged (a bracket within resolution, or stable on the whole scan) or kNotStabilizing (not
  /// stable at e = 0); iterations = verdicts evaluated; the message says which.
  Outcome outcome;
};

/// The detection tolerance of the cross closed loops on `chain` under Ψ(e) (SymmetricDetector):
/// the first crossing from e = 0 of the verdict "stable" (undecided counts as not stable). The
/// stable set in e need not be an interval (nothing makes r_σ(𝒯(e)) monotone or convex in e),
/// so this is a scan of scan_points + 1 equally spaced e from 0 to (s − 1)/s, then a bisection of
/// the first bracket [stable, not stable] to `resolution`: an unstable window narrower than the
/// scan step below e* can be missed, and stable e beyond the first crossing are not reported.
/// One mode: the single verdict at e = 0. Cost: 1 + scan_points + log2(step/resolution) verdicts on
/// s² modes at most. Throws
/// std::invalid_argument as BuildPairLoop and for invalid options (the message of IsValid).
[[nodiscard]] DetectionTolerance FindDetectionTolerance(const MarkovChain& chain,
                                                        const std::vector<Eigen::MatrixXd>& cross,
                                                        const DetectionToleranceOptions& options = {});

/// Throws std::invalid_argument("detector: 4 pair modes (i, l) of 17 states give a second-moment
/// operator of size s*n^2 = 1156, more than the limit of mjls, 1024 ...") when the pair chain of
/// s² modes of n states is above core::CheckSecondMomentSize's bound; every function here that
/// forms the pair chain checks it first.
void CheckPairChainSize(int modes, int states);

/// The stability of a controller under a given detector, and its detection tolerance.
struct DetectorStability {
  Eigen::MatrixXd Psi;                          ///< the confusion matrix used (rows divided by their sums)
  std::vector<std::pair<int, int>> pair_modes;  ///< PairLoop::modes (0-based)
  StabilityVerdict mean_square;                 ///< AssessWithDetector at Psi
  DetectionTolerance tolerance;                 ///< FindDetectionTolerance
};

/// The entry point of `mjls stability --detector` and `mjls.stability(detector=...)`.
[[nodiscard]] DetectorStability AssessDetector(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& cross,
                                               const Eigen::MatrixXd& Psi,
                                               const DetectionToleranceOptions& options = {});

}  // namespace mjls::core
