// The force-loop performance (hri/performance.h) against a hand-built transfer function.

#include "mjls/hri/performance.h"

#include <cmath>
#include <complex>
#include <stdexcept>

#include <gtest/gtest.h>

namespace mjls::hri {
namespace {

constexpr double kTs = 0.002;

// F_s and the integrator only, K = 0: x2' = p x2 + q x4, x4' = x4 − T x2 + T r,
// so G(z) = q T / ((z − p)(z − 1) + q T), a second-order loop with unit DC gain.
SrparDiscrete HandPlant(double p, double q) {
  SrparDiscrete plant;
  plant.F = Eigen::MatrixXd::Zero(4, 4);
  plant.F(1, 1) = p;
  plant.F(1, 3) = q;
  plant.F(3, 1) = -kTs;
  plant.F(3, 3) = 1.0;
  plant.B = Eigen::MatrixXd::Zero(4, 1);
  plant.B_r = Eigen::MatrixXd::Zero(4, 1);
  plant.B_r(3, 0) = kTs;
  return plant;
}

std::complex<double> HandResponse(double p, double q, double f) {
  const std::complex<double> z = std::polar(1.0, 2.0 * M_PI * f * kTs);
  return q * kTs / ((z - p) * (z - 1.0) + q * kTs);
}

TEST(ForceLoop, ResponseEqualsTheHandBuiltTransferFunction) {
  const double p = 0.9, q = 20.0;
  const Eigen::MatrixXd K = Eigen::MatrixXd::Zero(1, 4);
  for (double f : {0.01, 1.0, 7.5, 40.0, 249.0}) {
    const std::complex<double> g = ForceLoopResponse(HandPlant(p, q), K, f, kTs);
    EXPECT_NEAR(std::abs(g - HandResponse(p, q, f)), 0.0, 1e-12 * std::abs(HandResponse(p, q, f))) << f;
  }
}

TEST(ForceLoop, BandwidthIsWhereTheHandBuiltGainFallsBy3dB) {
  const double p = 0.9, q = 20.0;
  const ForceLoopPerformance perf = AnalyzeForceLoop(HandPlant(p, q), Eigen::MatrixXd::Zero(1, 4), kTs);
  const double dc = std::abs(HandResponse(p, q, 0.01));
  EXPECT_NEAR(perf.dc_gain, dc, 1e-12);
  EXPECT_TRUE(perf.dc_tracking);
  EXPECT_NEAR(std::abs(HandResponse(p, q, perf.f3db_hz)), dc / std::sqrt(2.0), 1e-7);
  // The first crossing: a fine independent scan finds no earlier one.
  for (double f = 0.01; f < perf.f3db_hz * (1 - 1e-6); f *= 1.001)
    ASSERT_GE(std::abs(HandResponse(p, q, f)), dc / std::sqrt(2.0)) << f;
}

TEST(ForceLoop, UnstableLoopHasNoBandwidthAndNoTracking) {
  const ForceLoopPerformance perf = AnalyzeForceLoop(HandPlant(1.2, 20.0), Eigen::MatrixXd::Zero(1, 4), kTs);
  EXPECT_GT(perf.radius, 1.0);
  EXPECT_EQ(perf.f3db_hz, 0.0);
  EXPECT_FALSE(perf.dc_tracking);
}

TEST(ForceLoop, RefusesBadOptions) {
  ForceLoopOptions o;
  o.dc_tolerance = 0.0;
  EXPECT_THROW(AnalyzeForceLoop(HandPlant(0.9, 20.0), Eigen::MatrixXd::Zero(1, 4), kTs, o), std::invalid_argument);
}

}  // namespace
}  // namespace mjls::hri
