#pragma once

// Norm-bounded uncertainty [δF δB] = H Δ [E_F E_B], ||Δ||₂ ≤ 1, of the SRPAR
// model derived from the human-parameter spread of paper eq. (23).
//
// This construction is ours, not the paper's: the paper's Table 4 (its H, E_F,
// E_B and μ) is not available. Method (details in uncertainty_bound.cc):
//   1. draw `samples` perturbed humans per mode (PlantStream(seed, j),
//      then PerturbHuman once per mode in mode order — the same draws a
//      robustness study with the same seed makes) and form the deviations
//      D_j = [F_pert − F_nom, B_pert − B_nom] of the discrete, augmented model;
//   2. take the dominant directions by SVD: U (the top `rank_H` left singular
//      vectors of [D_1 … D_S]) and V (the top `rank_E` right singular vectors
//      of [D_1; …; D_S]);
//   3. project, C_j = Uᵀ D_j V, and scale to the `coverage` quantile γ of
//      ||C_j||₂: H = √γ U, [E_F E_B] = √γ Vᵀ, so D_j ≈ H (C_j/γ) [E_F E_B] with
//      ||C_j/γ||₂ ≤ 1 for that fraction of the plants.
// Only the first three rows can be uncertain (the integrator row of eq. 22 does
// not depend on the human), so H has a zero last row. The default rank 1 / 1
// gives one uncertainty row (l = 1); then, as μ → ∞, RR-DMJLS forces
// E_F + E_B K = 0 whatever Q and R are, so μ is a design choice.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/jump_linear_system.h"
#include "mjls/hri/human_distribution.h"
#include "mjls/hri/srpar.h"

namespace mjls::hri {

struct UncertaintyBoundOptions {
  /// Perturbed plants drawn per mode, 1..kMaxSamples.
  int samples = 2000;
  static constexpr int kMaxSamples = 1000000;
  /// Fraction of the sampled plants whose projected deviation must satisfy
  /// ||Δ|| ≤ 1, in (0, 1]; 1 covers every sample (the smallest such bound).
  double coverage = 1.0;
  /// Multiplies γ after the quantile (≥ 1): head-room for plants not sampled.
  double inflation = 1.0;
  /// Columns of H (q), 1 ≤ q ≤ 3.
  int rank_H = 1;
  /// Rows of [E_F E_B] (l), 1 ≤ l ≤ 5 (n + m).
  int rank_E = 1;
  /// Seed of the plant streams (PlantStream).
  std::uint64_t seed = 20230;

  bool IsValid(std::string* why) const;
};

/// Diagnostics of one mode's bound.
struct ModeUncertaintyReport {
  core::ModeUncertainty uncertainty;
  double gamma = 0.0;  ///< the scale: H = √γ U, E = √γ Vᵀ
  /// ||Uᵀ D_j V||₂ / γ per sample: the ||Δ_j|| each sampled plant needs.
  std::vector<double> delta_norms;
  /// Fraction of samples with ||Δ_j|| ≤ 1 (≥ coverage by construction).
  double covered = 0.0;
  /// Σ_j ||U Uᵀ D_j V Vᵀ||_F² / Σ_j ||D_j||_F²: the share of the deviation the
  /// structure captures (1 when rank_H = 3 and rank_E spans every row space).
  double captured_energy = 0.0;
  /// max_j ||D_j − U Uᵀ D_j V Vᵀ||₂ / max_j ||D_j||₂: what the structure misses.
  double max_unmodelled = 0.0;
};

/// DeriveSrparUncertainty with the diagnostics. Throws std::invalid_argument for
/// invalid options, robot or humans (naming the field).
std::vector<ModeUncertaintyReport> DeriveSrparUncertaintyReport(
    const RobotParameters& robot, const std::vector<HumanParameters>& nominal,
    const HumanRelativeStd& relative_std, double sample_time,
    const UncertaintyBoundOptions& options = {});

/// The same, with the perturbed humans drawn by `sampler` (PlantStream(seed, j), one
/// sampler.Draw per sample j: a person's distribution, or relative_std as above).
std::vector<ModeUncertaintyReport> DeriveSrparUncertaintyReport(
    const RobotParameters& robot, const std::vector<HumanParameters>& nominal, const HumanSampler& sampler,
    double sample_time, const UncertaintyBoundOptions& options = {});

/// H_i (4×q), E_F,i (l×4), E_B,i (l×1) per mode from the spread of eq. (23), by the method above; T_s [s] > 0.
/// Per mode `samples` 5×5 matrix exponentials and two SVDs of the stacked deviations. std::invalid_argument for bad input.
std::vector<core::ModeUncertainty> DeriveSrparUncertainty(const RobotParameters& robot,
                                                    const std::vector<HumanParameters>& nominal,
                                                    const HumanRelativeStd& relative_std,
                                                    double sample_time,
                                                    const UncertaintyBoundOptions& options = {});

/// ||Δ||₂ needed to represent the deviation D (n×(n+m)) in `u`'s structure:
/// ||H⁺ D E⁺||₂ with E = [E_F E_B] (pseudo-inverses); D is not required to lie in
/// the structure (what it misses is ignored).
double RequiredDeltaNorm(const core::ModeUncertainty& u, const Eigen::MatrixXd& D);

}  // namespace mjls::hri
