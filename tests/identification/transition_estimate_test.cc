// identification::EstimateTransition (transition_estimate.h) on label sequences
// counted by hand: n_ij is the number of samples in mode i followed one step
// later by mode j, pairs across a gap are not counted, p_ij = n_ij / Σ_j n_ij.
// A 3-mode cycle is not reversible, so counts read the wrong way round (n_ji)
// give another chain; on two modes n_12 and n_21 differ by at most one and
// would not tell.

#include "mjls/identification/transition_estimate.h"

#include <vector>

#include <gtest/gtest.h>

namespace mjls::identification {
namespace {

ExperimentLog Labels(const std::vector<int>& mode, const std::vector<double>& t) {
  ExperimentLog log;
  log.source = "labels";
  log.mode = mode;
  log.t = t;
  log.phi_l.assign(mode.size(), 0.0);
  log.F_s.assign(mode.size(), 0.0);
  return log;
}

std::vector<double> Times(std::size_t n, double dt) {
  std::vector<double> t(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = static_cast<double>(k) * dt;
  return t;
}

TEST(EstimateTransition, CountsEachStepFromItsModeToTheNext) {
  // 1 1 2 2 2 3 1 1 2 3 3 1: the steps 1→1 ×2, 1→2 ×2, 2→2 ×2, 2→3 ×2, 3→1 ×2, 3→3 ×1.
  const std::vector<int> mode = {1, 1, 2, 2, 2, 3, 1, 1, 2, 3, 3, 1};
  const TransitionEstimate e = EstimateTransition({Labels(mode, Times(mode.size(), 0.002))}, 3);
  Eigen::Matrix3d counts;
  counts << 2, 2, 0,  //
      0, 2, 2,        //
      2, 0, 1;
  EXPECT_EQ(e.counts, Eigen::MatrixXd(counts));
  EXPECT_DOUBLE_EQ(e.sample_time, 0.002);
  EXPECT_DOUBLE_EQ(e.P(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(e.P(1, 2), 0.5);
  EXPECT_DOUBLE_EQ(e.P(2, 0), 2.0 / 3.0);
  EXPECT_EQ(e.P(0, 2), 0.0);
  EXPECT_EQ(e.P(2, 1), 0.0);
  // Mean dwell T_s / (1 − p_ii): mode 3 stays with probability 1/3.
  EXPECT_DOUBLE_EQ(e.mean_dwell(2), 0.002 / (1.0 - 1.0 / 3.0));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(e.P.row(i).sum(), 1.0, 1e-15);
    for (int j = 0; j < 3; ++j) {
      EXPECT_LE(e.lower(i, j), e.P(i, j));
      EXPECT_GE(e.upper(i, j), e.P(i, j));
    }
  }
}

TEST(EstimateTransition, PairsAcrossAGapAndAcrossLogsAreNotCounted) {
  // Two logs; the first has a gap (0.006 → 0.020) between the 2 and the 3.
  const ExperimentLog a = Labels({1, 2, 2, 3, 3}, {0.0, 0.002, 0.004, 0.020, 0.022});
  const ExperimentLog b = Labels({3, 1, 1}, Times(3, 0.002));
  const TransitionEstimate e = EstimateTransition({a, b}, 3);
  Eigen::Matrix3d counts;
  counts << 1, 1, 0,  // b's 1→1, a's 1→2
      0, 1, 0,        // a's 2→2 (2→3 spans the gap)
      1, 0, 1;        // b's 3→1, a's 3→3 (a's last 3 and b's first 3 are different logs)
  EXPECT_EQ(e.counts, Eigen::MatrixXd(counts));
}

}  // namespace
}  // namespace mjls::identification
