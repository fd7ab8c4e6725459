#pragma once

// The chain per sample step estimated from labeled logs: what `identify`
// reports and writes as `transition` for logs with a mode column (the
// unlabeled path has the HMM's estimate, switching.h).

#include <vector>

#include <Eigen/Dense>

#include "mjls/identification/log.h"

namespace mjls::identification {

/// Counts of one-step transitions between consecutive labeled samples, and the
/// chain per step they estimate, with 95 % intervals.
struct TransitionEstimate {
  /// The median time step of the logs [s]: the step the chain is per.
  double sample_time = 0.0;
  /// n_ij: samples in mode i followed, one step later, by mode j. Pairs across
  /// a gap (a step above gap_factor × the median) are not counted.
  Eigen::MatrixXd counts;
  /// p̂_ij = n_ij / Σ_j n_ij (maximum likelihood); a mode never left holds 1 on its diagonal,
  /// a mode never seen is the identity row (and its interval is [0, 1]).
  Eigen::MatrixXd P;
  /// 95 % Wilson score interval of each p_ij (binomial in the row's count).
  Eigen::MatrixXd lower, upper;
  /// Mean dwell T_s / (1 − p̂_ii) [s] per mode, +∞ when the mode was never
  /// left, with the interval from the Wilson interval of 1 − p_ii.
  Eigen::VectorXd mean_dwell, mean_dwell_lower, mean_dwell_upper;
};

/// Estimates the chain per step from logs whose labels are 1..num_modes (as
/// validated by the readers). Throws std::invalid_argument for num_modes < 1,
/// a label outside 1..num_modes, or no pair of consecutive samples.
/// Cost O(samples).
[[nodiscard]] TransitionEstimate EstimateTransition(const std::vector<ExperimentLog>& logs, int num_modes,
                                                    double gap_factor = 1.5);

/// The chain per step from (possibly expected, fractional) transition counts
/// n_ij over steps of `sample_time` s: the estimate, intervals and mean dwell
/// of EstimateTransition. The HMM path passes Σ_k P(i at k, j at k+1 | data).
[[nodiscard]] TransitionEstimate TransitionFromCounts(const Eigen::MatrixXd& counts, double sample_time);

}  // namespace mjls::identification
