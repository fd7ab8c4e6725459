#pragma once

#include <string>

#include <Eigen/Dense>

namespace mjls::core {

/// A validated, time-homogeneous Markov chain on modes 0..s-1.
/// The transition matrix P = [p_ij] is square, with entries in [0, 1] and rows
/// summing to 1 within 1e-12 (relative). p_ij = Pr(θ_{k+1} = j | θ_k = i).
class MarkovChain {
 public:
  /// Throws std::invalid_argument naming "transition", the offending row or
  /// entry and the expected property.
  explicit MarkovChain(Eigen::MatrixXd transition);

  int num_modes() const { return static_cast<int>(transition_.rows()); }
  const Eigen::MatrixXd& transition() const { return transition_; }
  double p(int i, int j) const { return transition_(i, j); }

  /// A stationary distribution π (πᵀ P = πᵀ, Σπ = 1, π ≥ 0), from the
  /// eigenvector of Pᵀ for the eigenvalue closest to 1. For a reducible chain
  /// this is one of several stationary distributions. O(s³).
  Eigen::VectorXd StationaryDistribution() const;

 private:
  Eigen::MatrixXd transition_;
};

/// The one conversion from a readable time scale to the chain per sample step
/// (`transition` means the chain per step everywhere in mjls): the chain whose
/// mean dwell in mode i is mean_dwell[i] seconds, p_ii = 1 − T_s / d_i, and
/// whose jumps follow the embedded jump chain of `jumps` (row i's off-diagonal
/// entries, renormalized; their diagonal is ignored), p_ij = (T_s / d_i) ·
/// jumps_ij / Σ_{k≠i} jumps_ik. One mode gives [1]. Needs `jumps` row-stochastic
/// (as MarkovChain) with some off-diagonal mass in every row when s > 1,
/// mean_dwell of s finite entries ≥ sample_time > 0; throws
/// std::invalid_argument naming `where` ("simulation.mean_dwell") and the mode (1-based).
Eigen::MatrixXd PerStepChain(const Eigen::MatrixXd& jumps, const Eigen::VectorXd& mean_dwell, double sample_time,
                             const std::string& where = "mean_dwell");

/// Mean dwell time per mode of a chain per step of `sample_time`: T_s / (1 − p_ii),
/// +∞ for a mode that never leaves. The inverse of PerStepChain's dwell.
Eigen::VectorXd MeanDwell(const MarkovChain& chain, double sample_time);

}  // namespace mjls::core
