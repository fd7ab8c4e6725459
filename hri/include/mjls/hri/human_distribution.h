#pragma once

// One person's plant distribution (a scenario's `robustness.human_distribution`)
// and the sampler every study draws its humans with: per mode i,
//   log θ_i = log(J_h, C_h, K_h) ~ N(log θ̄_i, Σ_i),  Σ_i = κ² Σ̂_i + Σ_day,
// Σ̂_i the given log-space covariance, κ the inflation and
// Σ_day = diag(log(1 + r²)) for the session-to-session relative spreads r
// (the log-normal variance whose relative standard deviation is exactly r).
// θ̄_i is the median of θ_i (exp of the log mean), called `mean` in the file.
// Without it, the paper's eq. (23) (HumanRelativeStd, PerturbHuman) is the
// simple form. Equations and the choice of κ: docs/certify.md.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/hri/srpar.h"

namespace mjls::hri {

/// One mode of the distribution: the median θ̄ (every entry > 0) and Σ̂ (3×3, symmetric
/// positive semidefinite, in the order J_h, C_h, K_h, on the natural-log scale).
struct HumanLogNormal {
  HumanParameters mean;
  Eigen::Matrix3d log_covariance = Eigen::Matrix3d::Zero();
};

/// Largest log-space variance of one parameter after inflation (a log standard deviation of
/// 5: a factor e⁵ ≈ 150 either side of the median; beyond that a draw is not a person).
inline constexpr double kMaxLogVariance = 25.0;
/// Σ is symmetric when |Σ − Σᵀ|_ij ≤ kLogCovarianceSymmetry · max(1, max|Σ_ij|), and
/// positive semidefinite when every pivot of its LDLᵀ factorization (pivoted) is
/// ≥ −kLogCovarianceSemidefinite · max(1, max|Σ_ij|) (negative pivots within it count as 0).
inline constexpr double kLogCovarianceSymmetry = 1e-10;
inline constexpr double kLogCovarianceSemidefinite = 1e-12;

/// `robustness.human_distribution` with `session_relative_std` and `inflation`; empty
/// `modes`: absent (the study uses relative_std).
struct HumanDistribution {
  std::vector<HumanLogNormal> modes;  ///< one per mode, in mode order
  /// Σ_day's relative spreads r (each in [0, 10]); zero: no session spread.
  HumanRelativeStd session_relative_std{0.0, 0.0, 0.0};
  /// κ ≥ 0 (finite): Σ̂ is multiplied by κ²; 1 keeps the fit's covariance.
  double inflation = 1.0;

  bool empty() const { return modes.empty(); }
  /// Σ_i = κ² Σ̂_i + diag(log(1 + r²)), mode i from 0.
  Eigen::Matrix3d Covariance(int mode) const;
  /// Throws std::invalid_argument("robustness.human_distribution[<i+1>].<field>: ...") unless
  /// there is one entry per mode (`num_modes`), every median is > 0, every Σ̂ is symmetric
  /// positive semidefinite (tolerances above), κ and r are valid and Σ_i's diagonal ≤ kMaxLogVariance.
  void Validate(int num_modes) const;
};

/// G with G Gᵀ = Σ (Σ symmetric positive semidefinite): G = Pᵀ L D^{1/2} from Σ = Pᵀ L D Lᵀ P
/// (Eigen's pivoted LDLᵀ; a positive definite Σ gives G Gᵀ = Σ to rounding, a singular one
/// too). Throws std::invalid_argument("<where>: expected ...") when Σ is not symmetric, not
/// finite or has a pivot below −kLogCovarianceSemidefinite · max(1, max|Σ_ij|).
Eigen::Matrix3d CovarianceFactor(const Eigen::Matrix3d& Sigma, const std::string& where);

/// Draws a plant's humans, one per mode in mode order, from one stream: with a distribution,
/// per mode three standard normals z (one std::normal_distribution per mode) and
/// θ = exp(log θ̄ + G z); without one, PerturbHuman(nominal_i, relative_std) per mode (the
/// draws of the paper's study, unchanged).
class HumanSampler {
 public:
  /// Throws std::invalid_argument as HumanDistribution::Validate (for nominal.size() modes)
  /// or HumanRelativeStd::IsValid ("robustness.relative_std.<field>: ...").
  HumanSampler(std::vector<HumanParameters> nominal, const HumanRelativeStd& relative_std,
               const HumanDistribution& distribution = {});

  int num_modes() const { return static_cast<int>(nominal_.size()); }
  bool lognormal() const { return !factor_.empty(); }
  std::vector<HumanParameters> Draw(std::mt19937_64& stream) const;

 private:
  std::vector<HumanParameters> nominal_;
  HumanRelativeStd relative_std_;
  std::vector<Eigen::Vector3d> log_median_;
  std::vector<Eigen::Matrix3d> factor_;  // G per mode; empty: relative_std
};

/// The humans of plant `index` of a study seeded with `seed`: sampler.Draw(PlantStream(seed, index)).
std::vector<HumanParameters> PerturbedPlant(const HumanSampler& sampler, std::uint64_t seed,
                                            std::uint64_t index);

}  // namespace mjls::hri
