#include "mjls/identification/calibration.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "identification_fixtures.h"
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

// Paper Tables 1–3 as reference/paper_results.yaml prints them (the command
// line reads that file; this library test has no YAML reader).
hri::PublishedResults PaperTables() {
  hri::PublishedResults paper;
  paper.sample_time = 0.002;
  paper.human_modes = {{0.08, 5.0, 200.0}, {0.02, 0.5, 20.0}};
  paper.transition = Chain();
  paper.Q_diag = Eigen::Vector4d(1.0, 250.0, 1.0, 10.0e6);
  paper.R = 0.5;
  paper.terminal = 1e10;
  for (const auto& row : std::vector<std::vector<std::string>>{{"-0.07", "-5.60", "-0.33", "239.8"},
                                                                {"-0.04", "-2.78", "0.18", "147.0"}}) {
    std::vector<hri::PublishedNumber> gains;
    for (const auto& text : row) gains.push_back(hri::ParsePublishedNumber(text));
    paper.lqr_gains.push_back(gains);
  }
  return paper;
}

CalibrationProblem PaperProblem(const hri::RobotParameters& initial) {
  return PaperCalibrationProblem(PaperTables(), initial);
}

// Table 3 "published" by the model itself: gains of TrueRobot at N steps, with
// a rounding far below any fitting error (so "within rounding" means recovered).
CalibrationProblem SyntheticProblem(int horizon) {
  CalibrationProblem p = PaperProblem(TrueRobot());
  const auto K = LqrGainsForRobot(p, TrueRobot(), horizon);
  for (std::size_t i = 0; i < K.size(); ++i)
    for (int c = 0; c < 4; ++c) p.published[i][c] = {K[i](0, c), 1e-7 * std::abs(K[i](0, c))};
  return p;
}

hri::RobotParameters Scaled(hri::RobotParameters r, const std::vector<RobotParameter>& which,
                             const std::vector<double>& factors) {
  for (std::size_t k = 0; k < which.size(); ++k) Set(which[k], Get(r, which[k]) * factors[k], &r);
  return r;
}

// Every table comes from the PublishedResults handed in (numbers unlike the
// paper's, so a typed-in Table 3 would show).
TEST(Calibration, PaperProblemTakesTheTablesFromTheData) {
  hri::PublishedResults data = PaperTables();
  data.sample_time = 0.001;
  data.human_modes[1].K_h = 33.0;
  data.transition << 0.7, 0.3, 0.2, 0.8;
  data.Q_diag(1) = 125.0;
  data.R = 0.25;
  data.terminal = 1e8;
  data.lqr_gains[1][2] = hri::ParsePublishedNumber("0.125");
  const CalibrationProblem p = PaperCalibrationProblem(data, TrueRobot());
  EXPECT_EQ(p.initial.K_s, TrueRobot().K_s);
  EXPECT_EQ(p.sample_time, 0.001);
  ASSERT_EQ(p.humans.size(), 2u);
  EXPECT_EQ(p.humans[1].K_h, 33.0);
  EXPECT_TRUE(test::CompareMatrices(p.transition, data.transition, 0.0));
  EXPECT_EQ(p.Q_diag(1), 125.0);
  EXPECT_EQ(p.R, 0.25);
  EXPECT_EQ(p.terminal, 1e8);
  ASSERT_EQ(p.published.size(), 2u);
  EXPECT_EQ(p.published[1][2].value, 0.125);
  EXPECT_EQ(p.published[1][2].half_unit, 0.0005);
  EXPECT_EQ(p.published[0][3].value, 239.8);
  EXPECT_EQ(p.published[0][3].half_unit, 0.05);
  EXPECT_NO_THROW(p.Validate());
}

// C_m cancels from B_a (calibration.cc): the gains cannot see it.
TEST(Calibration, MotorDampingIsNotIdentifiable) {
  const CalibrationProblem p = PaperProblem(TrueRobot());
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
    EXPECT_TRUE(test::CompareMatrices(r.K[i], hri::PublishedResults::Values(p.published)[i], 1e-6,
                                      test::Tolerance::kRelative));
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
  CalibrationProblem p = PaperProblem(TrueRobot());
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

// EvaluateRobot's summary agrees with its table: all_within_rounding is
// within_rounding == table size, true when the robot reproduces the table.
TEST(Calibration, EvaluateRobotSummarizesTheTable) {
  const CalibrationProblem synthetic = SyntheticProblem(300);
  const CalibrationResult exact = EvaluateRobot(synthetic, TrueRobot(), 300);
  ASSERT_TRUE(exact.success);
  ASSERT_EQ(exact.table.size(), 8u);
  EXPECT_EQ(exact.within_rounding, 8);
  EXPECT_TRUE(exact.all_within_rounding);
  EXPECT_EQ(exact.cost, 0.0);
  EXPECT_EQ(exact.horizon, 300);
  // Against the paper's Table 3 some entries are off.
  const CalibrationResult paper = EvaluateRobot(PaperProblem(TrueRobot()), TrueRobot(), 300);
  int within = 0;
  double cost = 0.0;
  for (const auto& g : paper.table) {
    within += g.within_rounding ? 1 : 0;
    cost += 0.5 * g.residual * g.residual;
    EXPECT_EQ(g.within_rounding, std::abs(g.ours - g.published) <= g.half_unit * (1.0 + 1e-12));
  }
  EXPECT_EQ(paper.within_rounding, within);
  EXPECT_LT(within, 8);
  EXPECT_FALSE(paper.all_within_rounding);
  EXPECT_DOUBLE_EQ(paper.cost, cost);
  EXPECT_THROW((void)EvaluateRobot(synthetic, TrueRobot(), 0), std::invalid_argument);
  hri::RobotParameters bad = TrueRobot();
  bad.K_s = -1.0;
  EXPECT_THROW((void)EvaluateRobot(synthetic, bad, 300), std::invalid_argument);
}

// The starts run on core::ParallelFor: the result does not depend on the
// number of threads.
TEST(Calibration, ThreadsDoNotChangeTheFit) {
  const int N = 200;
  CalibrationProblem p = SyntheticProblem(N);
  p.initial = Scaled(TrueRobot(), DefaultFreeParameters(), {1.25, 0.85, 1.15, 0.9, 1.2, 0.75, 1.1});
  CalibrationOptions options;
  options.horizon = N;
  options.multistarts = 3;
  options.max_iterations = 15;
  options.num_threads = 1;
  const CalibrationResult one = CalibrateRobot(p, options);
  options.num_threads = 3;
  const CalibrationResult three = CalibrateRobot(p, options);
  ASSERT_EQ(one.starts.size(), 3u);
  ASSERT_EQ(three.starts.size(), 3u);
  for (std::size_t m = 0; m < 3; ++m) {
    EXPECT_EQ(one.starts[m].cost, three.starts[m].cost) << "start " << m;
    EXPECT_EQ(one.starts[m].iterations, three.starts[m].iterations) << "start " << m;
  }
  EXPECT_EQ(one.best_start, three.best_start);
  EXPECT_EQ(one.cost, three.cost);
  for (RobotParameter q : DefaultFreeParameters()) EXPECT_EQ(Get(one.robot, q), Get(three.robot, q)) << ToString(q);
}

TEST(Calibration, RefusesBadInput) {
  CalibrationProblem p = PaperProblem(TrueRobot());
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
  bad.published[1].pop_back();
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = p;
  bad.published[0][1].half_unit = 0.0;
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
