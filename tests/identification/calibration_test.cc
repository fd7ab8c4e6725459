#include "mjls/identification/calibration.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_utils.h"

namespace mjls::identification {
namespace {

// A plausible robot (order of magnitude of a ball-screw linear SEA platform).
hri::RobotParameters TrueRobot() {
  hri::RobotParameters r;
  r.K_s = 5.0e4;
  r.jacobian = 0.05;
  r.J_plat = 0.03;
  r.C_plat = 2.0;
  r.J_m = 4.0e-5;
  r.C_m = 1e-5;
  r.J_p = 1e-6;
  r.C_p = 2e-3;
  r.N_p = 1.0;
  r.rho = 600.0;
  return r;
}

// Table 3 "published" by the model itself: gains of TrueRobot at N steps, with
// a rounding far below any fitting error (so "within rounding" means recovered).
CalibrationProblem SyntheticProblem(int horizon) {
  CalibrationProblem p = PaperCalibrationProblem(TrueRobot());
  const auto K = LqrGainsForRobot(p, TrueRobot(), horizon);
  for (std::size_t i = 0; i < K.size(); ++i) {
    p.published[i] = K[i].row(0);
    p.half_unit[i] = 1e-7 * K[i].row(0).cwiseAbs();
  }
  return p;
}

hri::RobotParameters Scaled(hri::RobotParameters r, const std::vector<RobotParameter>& which,
                             const std::vector<double>& factors) {
  for (std::size_t k = 0; k < which.size(); ++k) Set(which[k], Get(r, which[k]) * factors[k], &r);
  return r;
}

TEST(Calibration, HalfUnitOfTheLastPrintedDigit) {
  EXPECT_DOUBLE_EQ(HalfUnitOfLastDigit("-5.60"), 0.005);
  EXPECT_DOUBLE_EQ(HalfUnitOfLastDigit("239.8"), 0.05);
  EXPECT_DOUBLE_EQ(HalfUnitOfLastDigit("147.0"), 0.05);
  EXPECT_DOUBLE_EQ(HalfUnitOfLastDigit("12"), 0.5);
  EXPECT_DOUBLE_EQ(HalfUnitOfLastDigit("1.5e3"), 50.0);
  EXPECT_THROW(HalfUnitOfLastDigit("abc"), std::invalid_argument);
  EXPECT_THROW(HalfUnitOfLastDigit("1.2x"), std::invalid_argument);
}

TEST(Calibration, PaperProblemHoldsTable3) {
  const CalibrationProblem p = PaperCalibrationProblem(TrueRobot());
  ASSERT_EQ(p.published.size(), 2u);
  EXPECT_DOUBLE_EQ(p.published[0](3), 239.8);
  EXPECT_DOUBLE_EQ(p.published[1](2), 0.18);
  EXPECT_DOUBLE_EQ(p.half_unit[0](1), 0.005);
  EXPECT_DOUBLE_EQ(p.half_unit[1](3), 0.05);
  EXPECT_NO_THROW(p.Validate());
}

// C_m cancels from B_a (calibration.cc): the gains cannot see it.
TEST(Calibration, MotorDampingIsNotIdentifiable) {
  const CalibrationProblem p = PaperCalibrationProblem(TrueRobot());
  hri::RobotParameters other = TrueRobot();
  other.C_m *= 30.0;
  const auto a = LqrGainsForRobot(p, TrueRobot(), 300);
  const auto b = LqrGainsForRobot(p, other, 300);
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(test::CompareMatrices(a[i], b[i], 1e-9, test::Tolerance::kRelative));
  // ... while C_p, which is fitted, changes them.
  other = TrueRobot();
  other.C_p *= 3.0;
  const auto c = LqrGainsForRobot(p, other, 300);
  EXPECT_FALSE(test::CompareMatrices(a[0], c[0], 1e-6, test::Tolerance::kRelative));
}

// Exact recovery of known constants from gains the model itself generated.
TEST(Calibration, RecoversKnownRobotFromSyntheticTable3) {
  const int N = 300;
  CalibrationProblem p = SyntheticProblem(N);
  const std::vector<RobotParameter> free = DefaultFreeParameters();
  p.initial = Scaled(TrueRobot(), free, {1.25, 0.85, 1.15, 0.9, 1.2, 0.75, 1.1});
  CalibrationOptions options;
  options.horizon = N;
  options.multistarts = 2;
  options.num_threads = 2;
  const CalibrationResult r = CalibrateRobot(p, options);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.horizon, N);
  EXPECT_TRUE(r.all_within_rounding) << r.message;
  EXPECT_LT(r.cost, 1e-14);
  for (RobotParameter q : free)
    EXPECT_NEAR(Get(r.robot, q), Get(TrueRobot(), q), 1e-5 * Get(TrueRobot(), q)) << ToString(q);
  // Fixed ones untouched.
  EXPECT_EQ(r.robot.C_m, p.initial.C_m);
  EXPECT_EQ(r.robot.N_p, p.initial.N_p);
  // The reported gains come from core::SolveLqrRecursion, and match.
  for (int i = 0; i < 2; ++i)
    EXPECT_TRUE(test::CompareMatrices(r.K[i], p.published[i], 1e-6, test::Tolerance::kRelative));
}

// The horizon: the φ_l gain decays like 1/N, so N is recoverable.
TEST(Calibration, RecoversTheHorizon) {
  const int N = 240;
  CalibrationProblem p = SyntheticProblem(N);
  const std::vector<RobotParameter> free = DefaultFreeParameters();  // 7 + N = 8 unknowns, 8 gains
  p.initial = Scaled(TrueRobot(), free, {1.25, 0.85, 1.15, 0.9, 1.2, 0.75, 1.1});
  CalibrationOptions options;
  options.fit_horizon = true;
  options.horizon = 300;
  options.min_horizon = 50;
  options.max_horizon = 2000;
  options.multistarts = 2;
  options.num_threads = 2;
  const CalibrationResult r = CalibrateRobot(p, options);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.horizon, N);
  EXPECT_TRUE(r.all_within_rounding) << r.message;
  for (RobotParameter q : free)
    EXPECT_NEAR(Get(r.robot, q), Get(TrueRobot(), q), 1e-5 * Get(TrueRobot(), q)) << ToString(q);
}

TEST(Calibration, TableFlagsRounding) {
  CalibrationProblem p = PaperCalibrationProblem(TrueRobot());
  std::vector<Eigen::MatrixXd> K(2, Eigen::MatrixXd(1, 4));
  K[0] << -0.074, -5.606, -0.33, 239.86;
  K[1] << -0.04, -2.78, 0.18, 147.0;
  const auto t = CompareGains(p, K);
  ASSERT_EQ(t.size(), 8u);
  EXPECT_TRUE(t[0].within_rounding);   // |−0.074 + 0.07| = 0.004 ≤ 0.005
  EXPECT_FALSE(t[1].within_rounding);  // 0.006 > 0.005
  EXPECT_FALSE(t[3].within_rounding);  // 0.06 > 0.05
  EXPECT_NEAR(t[3].residual, 0.06 / 239.8, 1e-12);
  EXPECT_NEAR(t[0].residual, -0.004 / 0.07, 1e-12);
}

TEST(Calibration, RefusesBadInput) {
  CalibrationProblem p = PaperCalibrationProblem(TrueRobot());
  CalibrationOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.free = {};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW((void)CalibrateRobot(p, o), std::invalid_argument);
  o = {};
  o.free = {RobotParameter::kK_s, RobotParameter::kK_s};
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.bound_factor = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.fit_horizon = true;
  o.horizon = 10;  // below min_horizon
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.multistarts = 0;
  EXPECT_FALSE(o.IsValid(&why));
  // A fitted parameter needs a positive start (log scale).
  CalibrationProblem zero = p;
  zero.initial.C_p = 0.0;
  EXPECT_THROW((void)CalibrateRobot(zero, CalibrationOptions{}), std::invalid_argument);
  // Inconsistent problem.
  CalibrationProblem bad = p;
  bad.published.pop_back();
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = p;
  bad.Q_diag.resize(3);
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = p;
  bad.transition(0, 0) = 0.9;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

TEST(Calibration, ParameterNamesRoundTrip) {
  for (RobotParameter q : hri::AllRobotParameters()) {
    RobotParameter back;
    ASSERT_TRUE(FromString(ToString(q), &back));
    EXPECT_EQ(back, q);
  }
  RobotParameter unused;
  EXPECT_FALSE(FromString("K_h", &unused));
}

}  // namespace
}  // namespace mjls::identification
