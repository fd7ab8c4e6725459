// The parametric bootstrap of the unlabeled identification (switching.h,
// BootstrapSwitching): its spread against the spread of the estimates over
// independent logs of the same model, which is what it must estimate.

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "identification_fixtures.h"
#include "mjls/identification/switching.h"
#include "mjls/identification/synthetic.h"

namespace mjls::identification {
namespace {

constexpr int kLogs = 12;        // independent logs: their SD has ≈ 21 % relative error
constexpr int kReplicates = 16;  // bootstrap replicates: ≈ 18 %
// Per mode, the geometric mean over J_h, C_h, K_h of bootstrap SD / SD over
// the logs must be within this factor of 1 (≈ 2.5 times the combined relative
// error of log SD). A version that kept the decoded path but still resampled
// σ-standardised residuals across modes gave 12x for the stiff mode here.
constexpr double kSpreadFactor = 2.0;
constexpr double kSeconds = 10.0;

// The acceptance noise: 2 N force noise, random first mode.
SyntheticLogOptions Noisier(std::uint64_t seed) {
  SyntheticLogOptions o = Noisy(seed, kSeconds);
  o.force_noise = 2.0;
  o.initial_mode = 0;
  return o;
}

std::array<double, 3> Parameters(const ModeEstimate& m) { return {m.estimate.J_h, m.estimate.C_h, m.estimate.K_h}; }

TEST(BootstrapSwitching, SpreadMatchesTheSpreadOverIndependentLogs) {
  SwitchingOptions sw;
  sw.num_modes = 2;
  std::vector<ExperimentLog> first;
  SwitchingResult first_fit;
  // Sums over the logs of the estimates and their squares, per mode and parameter.
  double sum[2][3] = {}, sum_sq[2][3] = {};
  for (int i = 0; i < kLogs; ++i) {
    const std::vector<ExperimentLog> log = {SimulateLog(kRobot, kHuman, AlwaysSwitch(2), Noisier(401 + i))};
    SwitchingResult fit = IdentifySwitching(log, kRobot, {}, sw);
    ASSERT_TRUE(fit.failure.empty()) << fit.failure;
    for (int m = 0; m < 2; ++m) {
      const std::array<double, 3> p = Parameters(fit.fit.modes[m]);
      for (int a = 0; a < 3; ++a) {
        sum[m][a] += p[a];
        sum_sq[m][a] += p[a] * p[a];
      }
    }
    if (i == 0) {
      first = log;
      first_fit = std::move(fit);
    }
  }
  const BootstrapResult b = BootstrapSwitching(first, kRobot, {}, sw, first_fit, kReplicates, 7);
  ASSERT_EQ(b.replicates + b.failed, kReplicates);
  ASSERT_GE(b.replicates, kReplicates - 1);
  for (int m = 0; m < 2; ++m) {
    double log_ratio = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double mean = sum[m][a] / kLogs;
      const double sd = std::sqrt((sum_sq[m][a] - kLogs * mean * mean) / (kLogs - 1));
      log_ratio += std::log(b.std_error[m][a] / sd) / 3.0;
      EXPECT_NEAR(b.covariance[m][a][a], b.std_error[m][a] * b.std_error[m][a], 1e-12 * b.covariance[m][a][a]);
      EXPECT_LE(b.ci95[m][a][0], b.ci95[m][a][1]);
    }
    EXPECT_LT(std::abs(log_ratio), std::log(kSpreadFactor))
        << "mode " << m + 1 << ": bootstrap SD / SD over " << kLogs << " logs = " << std::exp(log_ratio);
  }
  // The bootstrap's errors replace the output-error ones.
  SwitchingResult with = first_fit;
  UseBootstrapUncertainty(b, &with);
  for (int m = 0; m < 2; ++m) {
    EXPECT_EQ(with.fit.modes[m].std_error, b.std_error[m]);
    EXPECT_EQ(with.fit.modes[m].ci95, b.ci95[m]);
    EXPECT_EQ(with.fit.modes[m].estimate.K_h, first_fit.fit.modes[m].estimate.K_h);
  }
  BootstrapResult one_mode = b;
  one_mode.std_error.resize(1);
  EXPECT_THROW(UseBootstrapUncertainty(one_mode, &with), std::invalid_argument);
}

}  // namespace
}  // namespace mjls::identification
