// Tests of mjls/hri/diagnosis.h on real designs of the paper's problem and on
// hand-made gains and radii at the thresholds.

#include "mjls/hri/diagnosis.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "mjls/hri/design.h"
#include "srpar_fixtures.h"

namespace mjls::hri {
namespace {

// Radii of a closed loop at the structural z = 1 mode are 1 to round-off.
constexpr double kRoundOff = 1e-9;

using test::PaperScenario;

// RR-DMJLS with an uncertainty of size zero: the limit in which it is LQR-DMJLS.
Scenario WithoutUncertainty(Scenario sc) {
  sc.rr.derived = false;
  core::ModeUncertainty none{Eigen::MatrixXd::Zero(4, 1), Eigen::MatrixXd::Zero(1, 4), Eigen::MatrixXd::Zero(1, 1)};
  none.H(0, 0) = 1.0;
  sc.rr.matrices.assign(sc.human_modes.size(), none);
  sc.Validate();
  return sc;
}

// Today's derived uncertainty spares the φ_l and x_int columns, so at μ = 1e12
// the RR gains lose K3 and K_int (DESIGN.md) and fail on the nominal plant.
TEST(DiagnoseDesign, DerivedUncertaintyRemovesTheIntegralAction) {
  const Scenario sc = PaperScenario();
  const ScenarioDesign design = DesignControllers(sc);
  const NominalAnalysis nominal = AnalyzeNominal(sc, design);
  const DesignDiagnosis d = DiagnoseDesign(design, nominal, sc.robustness.tolerance);
  EXPECT_TRUE(d.rr_without_integral_action) << "K_int ratio " << d.integral_ratio;
  EXPECT_LT(d.integral_ratio, DiagnosisOptions{}.integral_ratio);
  EXPECT_TRUE(d.uncertainty_spares_phi_l_and_x_int);
  EXPECT_TRUE(d.rr_unstable_on_nominal);
  // What the verdicts rest on, read off the gains and radii directly.
  for (std::size_t i = 0; i < design.rr.K.size(); ++i) {
    EXPECT_LT(std::abs(design.rr.K[i](0, 3)), 1e-3 * std::abs(design.lqr.K[i](0, 3))) << "mode " << i + 1;
    EXPECT_LT(std::abs(design.rr.K[i](0, 2)), 1e-3 * std::abs(design.lqr.K[i](0, 2))) << "mode " << i + 1;
  }
  ASSERT_EQ(nominal.rr.mode_radius.size(), 2u);
  EXPECT_GT(std::max(nominal.rr.mode_radius[0], nominal.rr.mode_radius[1]), 1.0 + sc.robustness.tolerance);
}

// With zero uncertainty the RR gains keep LQR's integral action, and the
// nominal loop sits on the structural z = 1 mode without exceeding it.
TEST(DiagnoseDesign, ZeroUncertaintyKeepsTheIntegralAction) {
  const Scenario sc = WithoutUncertainty(PaperScenario());
  const ScenarioDesign design = DesignControllers(sc);
  const NominalAnalysis nominal = AnalyzeNominal(sc, design);
  const DesignDiagnosis d = DiagnoseDesign(design, nominal, sc.robustness.tolerance);
  EXPECT_FALSE(d.rr_without_integral_action);
  EXPECT_GT(d.integral_ratio, 0.5);
  EXPECT_FALSE(d.rr_unstable_on_nominal);
  for (const NominalClosedLoop* loop : {&nominal.lqr, &nominal.rr})
    for (double r : loop->mode_radius) EXPECT_NEAR(r, 1.0, kRoundOff);
  // Both modes carry the uncontrollable z = 1 of φ_l and the integrator.
  ASSERT_EQ(nominal.uncontrollable.size(), 2u);
  for (const auto& u : nominal.uncontrollable) EXPECT_NEAR(std::abs(u.eigenvalue), 1.0, kRoundOff);
}

// The LQR design alone: nothing to say about RR, no verdict raised.
TEST(DiagnoseDesign, WithoutRrGainsNoVerdict) {
  const Scenario sc = PaperScenario();
  const ScenarioDesign design = DesignControllers(sc, /*with_rr=*/false);
  const NominalAnalysis nominal = AnalyzeNominal(sc, design);
  EXPECT_TRUE(nominal.rr.mode_radius.empty());
  EXPECT_EQ(nominal.lqr.mode_radius.size(), 2u);
  const DesignDiagnosis d = DiagnoseDesign(design, nominal, sc.robustness.tolerance);
  EXPECT_TRUE(std::isnan(d.integral_ratio));
  EXPECT_FALSE(d.rr_without_integral_action);
  EXPECT_FALSE(d.uncertainty_spares_phi_l_and_x_int);
  EXPECT_FALSE(d.rr_unstable_on_nominal);
}

ScenarioDesign HandGains(double rr_int_mode1, double rr_int_mode2) {
  ScenarioDesign d;
  d.lqr.K = {Eigen::RowVector4d(-0.07, -5.6, -0.33, 239.8), Eigen::RowVector4d(-0.04, -2.78, 0.18, 147.0)};
  d.rr.K = {Eigen::RowVector4d(-0.01, -8.36, 0.0, rr_int_mode1), Eigen::RowVector4d(-0.03, -3.35, 0.0, rr_int_mode2)};
  return d;
}

// The threshold is strict, relative to LQR's K_int, and must hold in every mode.
TEST(DiagnoseDesign, IntegralThresholdIsRelativeAndPerMode) {
  const NominalAnalysis none;
  const double r = DiagnosisOptions{}.integral_ratio;
  EXPECT_TRUE(DiagnoseDesign(HandGains(0.99 * r * 239.8, -0.99 * r * 147.0), none, 0.0).rr_without_integral_action);
  EXPECT_FALSE(DiagnoseDesign(HandGains(1.01 * r * 239.8, 0.0), none, 0.0).rr_without_integral_action);
  EXPECT_FALSE(DiagnoseDesign(HandGains(0.0, 80.98), none, 0.0).rr_without_integral_action);
  EXPECT_NEAR(DiagnoseDesign(HandGains(0.0, 80.98), none, 0.0).integral_ratio, 80.98 / 147.0, 1e-15);
  DiagnosisOptions loose;
  loose.integral_ratio = 0.6;
  EXPECT_TRUE(DiagnoseDesign(HandGains(0.0, 80.98), none, 0.0, loose).rr_without_integral_action);
}

TEST(DiagnoseDesign, ZeroColumnsAreJudgedRelativeToEF) {
  ScenarioDesign d = HandGains(0.0, 0.0);
  Eigen::MatrixXd E_F(1, 4);
  E_F << 1e6, 2e6, 1e-7, 0.0;  // 1e-7 is round-off next to ‖E_F‖ ≈ 2.2e6
  d.uncertainty.assign(2, {Eigen::MatrixXd::Identity(4, 1), E_F, Eigen::MatrixXd::Ones(1, 1)});
  EXPECT_TRUE(DiagnoseDesign(d, {}, 0.0).uncertainty_spares_phi_l_and_x_int);
  for (int column : {2, 3}) {  // φ_l or x_int in mode 2: no longer zero
    ScenarioDesign e = d;
    e.uncertainty[1].E_F(0, column) = 1e-3;
    EXPECT_FALSE(DiagnoseDesign(e, {}, 0.0).uncertainty_spares_phi_l_and_x_int) << "column " << column;
  }
}

TEST(DiagnoseDesign, RefusesBadInput) {
  const NominalAnalysis none;
  DiagnosisOptions bad;
  bad.integral_ratio = -1.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("integral_ratio"), std::string::npos) << why;
  EXPECT_THROW((void)DiagnoseDesign(HandGains(0, 0), none, 0.0, bad), std::invalid_argument);
  bad = {};
  bad.marginal_band = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(bad.IsValid(nullptr));
  EXPECT_THROW((void)DiagnoseDesign(HandGains(0, 0), none, -1.0), std::invalid_argument);
  ScenarioDesign one_mode = HandGains(0, 0);
  one_mode.rr.K.pop_back();
  EXPECT_THROW((void)DiagnoseDesign(one_mode, none, 0.0), std::invalid_argument);
  ScenarioDesign short_gain = HandGains(0, 0);
  short_gain.rr.K[0] = Eigen::RowVector3d(1, 2, 3);
  EXPECT_THROW((void)DiagnoseDesign(short_gain, none, 0.0), std::invalid_argument);
}

// [1 − tol, 1 + band], both ends included.
TEST(CountMarginalMeanSquare, CountsTheClosedBandAroundOne) {
  RobustnessResult r;
  r.tolerance = 1e-9;
  r.mss_radius = {0.5, 1.0 - 2e-9, 1.0 - 1e-9, 1.0, 1.0 + 1e-6, 1.0 + 2e-6, std::numeric_limits<double>::infinity()};
  EXPECT_EQ(CountMarginalMeanSquare(r), 3);
  DiagnosisOptions wide;
  wide.marginal_band = 1e-5;
  EXPECT_EQ(CountMarginalMeanSquare(r, wide), 4);
  r.mss_radius.clear();  // a study run without keep_radii
  EXPECT_EQ(CountMarginalMeanSquare(r), 0);
}

// point = iK · grid_B + iB: the average runs down the K_v index.
TEST(PerModeStableFractionByB_v, AveragesOverK_vAtEachB_v) {
  RobustnessResult r;
  r.grid_K = 2;
  r.grid_B = 3;
  for (double f : {1.0, 0.5, 0.0, 0.5, 0.25, 0.0}) r.grid.push_back({0.0, 0.0, 0.0, 0.0, f, 0.0});
  const std::vector<double> by_B = PerModeStableFractionByB_v(r);
  ASSERT_EQ(by_B.size(), 3u);
  EXPECT_DOUBLE_EQ(by_B[0], 0.75);
  EXPECT_DOUBLE_EQ(by_B[1], 0.375);
  EXPECT_DOUBLE_EQ(by_B[2], 0.0);
  r.grid.pop_back();
  EXPECT_THROW((void)PerModeStableFractionByB_v(r), std::invalid_argument);
}

// A study of 4 plants whose per-plant fractions are `f` (the study fraction is their mean).
RobustnessResult PlantsWithFractions(const std::vector<double>& f) {
  RobustnessResult r;
  r.plant_per_mode_stable_fraction = f;
  r.plant_mss_stable_fraction = f;
  double mean = 0.0;
  for (double x : f) mean += x / static_cast<double>(f.size());
  r.per_mode_stable_fraction = r.mss_stable_fraction = mean;
  return r;
}

// f = {0.4, 0.5, 0.6, 0.5}: mean 0.5, sample variance 0.02/3, SE = sqrt(0.02/12).
TEST(StableFractionStandardError, IsThatOfTheMeanOfThePlantFractions) {
  const RobustnessResult r = PlantsWithFractions({0.4, 0.5, 0.6, 0.5});
  EXPECT_NEAR(StableFractionStandardError(r, core::StabilityCriterion::kPerMode), std::sqrt(0.02 / 12.0), 1e-15);
  EXPECT_TRUE(std::isnan(StableFractionStandardError(PlantsWithFractions({0.5}), core::StabilityCriterion::kMeanSquare)));
}

// Agreement = the published rounding plus 3 standard errors of the difference of
// the two samples: SE = sqrt(Var (1/4 + 1/1000)).
TEST(CompareFraction, RoundingPlusThreeStandardErrorsOfTheDifference) {
  const RobustnessResult r = PlantsWithFractions({0.4, 0.5, 0.6, 0.5});
  const double se = std::sqrt(0.02 / 3.0 * (0.25 + 0.001));
  const PublishedNumber near{0.5 + 3.0 * se, 0.00005};
  const FractionComparison c = CompareFraction(r, core::StabilityCriterion::kPerMode, near, 1000);
  EXPECT_NEAR(c.standard_error, se, 1e-15);
  EXPECT_NEAR(c.difference, -3.0 * se, 1e-15);
  EXPECT_TRUE(c.agrees);
  EXPECT_FALSE(CompareFraction(r, core::StabilityCriterion::kPerMode, {0.5 + 3.0 * se + 0.0002, 0.00005}, 1000).agrees);
  // Every plant stable everywhere: no sampling spread, only the rounding of "100 %" (1.00).
  const RobustnessResult all = PlantsWithFractions({1.0, 1.0, 1.0, 1.0});
  EXPECT_TRUE(CompareFraction(all, core::StabilityCriterion::kMeanSquare, {1.0, 0.005}, 1000).agrees);
  EXPECT_THROW((void)CompareFraction(r, core::StabilityCriterion::kPerMode, near, 0), std::invalid_argument);
}

// Today's RR gains make the interaction run blow up; LQR's do not.
TEST(DiagnoseInteraction, ReportsWhenTheRunDiverged) {
  const Scenario sc = PaperScenario();
  const ScenarioDesign design = DesignControllers(sc);
  InteractionOptions options = sc.simulation.options;
  options.duration = 3.0;
  const InteractionResult rr =
      SimulateInteraction(sc.robot, sc.human_modes, sc.transition, sc.sample_time, design.rr.K, options);
  const InteractionDiagnosis d = DiagnoseInteraction(rr, sc.sample_time);
  EXPECT_TRUE(d.diverged);
  EXPECT_GT(d.diverged_after, 0.0);
  EXPECT_LT(d.diverged_after, options.duration);
  EXPECT_DOUBLE_EQ(d.diverged_after, rr.time.size() * sc.sample_time);
  const InteractionResult lqr =
      SimulateInteraction(sc.robot, sc.human_modes, sc.transition, sc.sample_time, design.lqr.K, options);
  EXPECT_FALSE(DiagnoseInteraction(lqr, sc.sample_time).diverged);
  EXPECT_EQ(DiagnoseInteraction(lqr, sc.sample_time).diverged_after, 0.0);
  EXPECT_THROW((void)DiagnoseInteraction(lqr, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace mjls::hri
