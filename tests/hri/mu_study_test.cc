#include "mjls/hri/mu_study.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mjls/core/stability.h"
#include "mjls/hri/design.h"
#include "srpar_fixtures.h"
#include "test_utils.h"

namespace mjls::hri {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The paper's design on our robot estimate, with a shorter horizon than the
// paper's to keep the test fast.
Scenario PaperScenario() {
  Scenario sc = test::PaperScenario();
  sc.lqr.horizon = 500;
  return sc;
}

// A Table 5 stand-in: the test's properties do not depend on the paper's numbers.
std::vector<std::vector<PublishedNumber>> Table(const std::vector<Eigen::MatrixXd>& K, double half_unit) {
  std::vector<std::vector<PublishedNumber>> table;
  for (const auto& Ki : K) {
    std::vector<PublishedNumber> row;
    for (int c = 0; c < 4; ++c) row.push_back({Ki(0, c), half_unit});
    table.push_back(row);
  }
  return table;
}

std::vector<std::vector<PublishedNumber>> Zeros() { return Table({Eigen::MatrixXd::Zero(1, 4), Eigen::MatrixXd::Zero(1, 4)}, 0.005); }

// Each row is the RR design DesignControllers makes with that μ, bit for bit,
// and its radii are those of that design's closed loop.
TEST(MuStudyTest, EachRowIsTheDesignWithThatMu) {
  const std::vector<double> mus = {1e2, 1e5, kInf};
  Scenario sc = PaperScenario();
  const MuStudyResult study = RunMuStudy(sc, mus, Zeros());
  ASSERT_EQ(study.rows.size(), mus.size());
  ASSERT_EQ(study.uncertainty.size(), 2u);
  for (std::size_t k = 0; k < mus.size(); ++k) {
    sc.rr.mu = mus[k];
    const ScenarioDesign d = DesignControllers(sc);
    const MuStudyRow& row = study.rows[k];
    EXPECT_EQ(row.mu, mus[k]);
    EXPECT_EQ(row.termination, d.rr.termination);
    ASSERT_EQ(row.K.size(), 2u);
    for (int i = 0; i < 2; ++i) {
      EXPECT_TRUE(test::CompareMatrices(row.K[i], d.rr.K[i], 0.0)) << "mu " << mus[k];
      EXPECT_TRUE(test::CompareMatrices(study.uncertainty[i].uncertainty.H, d.uncertainty[i].H, 0.0));
    }
    const auto A = core::ClosedLoop(NominalSystem(sc, false), d.rr.K);
    EXPECT_EQ(row.mss_radius, core::MeanSquareRadius(core::MarkovChain(sc.transition), A));
    EXPECT_EQ(row.mode_radii, core::ModeSpectralRadii(A));
  }
}

// The exact limit μ = ∞ (W = 0) forces E_F + E_B K = 0 in every mode
// (DESIGN.md), which a finite μ does not; and RR-DMJLS without uncertainty is
// then LQR-DMJLS.
TEST(MuStudyTest, ExactLimitRejectsTheUncertainty) {
  const MuStudyResult study = RunMuStudy(PaperScenario(), {1e2, kInf}, Zeros());
  const MuStudyRow& finite = study.rows[0];
  const MuStudyRow& limit = study.rows[1];
  for (int i = 0; i < 2; ++i) {
    const auto& u = study.uncertainty[i].uncertainty;
    const double scale = u.E_F.norm() + u.E_B.norm() * limit.K[i].norm();
    EXPECT_LT(limit.uncertainty_gain[i], 1e-12 * scale) << "mode " << i + 1;
    EXPECT_GT(finite.uncertainty_gain[i], 1e-3 * scale) << "mode " << i + 1;
  }
  EXPECT_LT(limit.rr_without_uncertainty_vs_lqr, 1e-12);
  EXPECT_GT(finite.rr_without_uncertainty_vs_lqr, 0.1);
}

// Raising μ penalizes the uncertainty channel more: ||E_F + E_B K|| never
// grows along increasing μ, and the gains move continuously (a 0.1 % step in
// μ moves them by far less than a decade does).
TEST(MuStudyTest, UncertaintyGainShrinksAndGainsMoveContinuously) {
  const std::vector<double> mus = {1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, kInf};
  const MuStudyResult study = RunMuStudy(PaperScenario(), mus, Zeros());
  for (std::size_t k = 1; k < mus.size(); ++k)
    for (int i = 0; i < 2; ++i)
      EXPECT_LE(study.rows[k].uncertainty_gain[i], study.rows[k - 1].uncertainty_gain[i] * (1.0 + 1e-9))
          << "mode " << i + 1 << ", mu " << mus[k];
  const MuStudyResult near = RunMuStudy(PaperScenario(), {1e3, 1.001e3, 1e4}, Zeros());
  for (int i = 0; i < 2; ++i) {
    const double small_step = (near.rows[1].K[i] - near.rows[0].K[i]).norm();
    const double decade = (near.rows[2].K[i] - near.rows[0].K[i]).norm();
    EXPECT_LT(small_step, 0.01 * decade) << "mode " << i + 1;
  }
}

// The Table 5 distance: max |K − K_pub| / max(|K_pub|, half unit).
TEST(MuStudyTest, Table5DistanceMeasuresTheGapToThePublishedGains) {
  const Scenario sc = PaperScenario();
  const MuStudyResult own = RunMuStudy(sc, {1e4}, Zeros());
  const std::vector<Eigen::MatrixXd>& K = own.rows[0].K;
  EXPECT_EQ(RunMuStudy(sc, {1e4}, Table(K, 1e-9)).rows[0].table5_distance, 0.0);
  // Shift one published entry by δ: the distance is δ over that entry's scale.
  std::vector<std::vector<PublishedNumber>> shifted = Table(K, 1e-9);
  const double delta = 0.25 * std::abs(K[1](0, 1));
  shifted[1][1].value += delta;
  EXPECT_NEAR(RunMuStudy(sc, {1e4}, shifted).rows[0].table5_distance,
              delta / std::abs(shifted[1][1].value), 1e-12);
}

using test::ExpectInvalid;

TEST(MuStudyTest, RefusesBadInput) {
  const Scenario sc = PaperScenario();
  ExpectInvalid([&] { (void)RunMuStudy(sc, {}, Zeros()); }, "mu: expected at least one value");
  for (double mu : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()})
    ExpectInvalid([&] { (void)RunMuStudy(sc, {1e2, mu}, Zeros()); }, "mu: expected positive numbers");
  auto table = Zeros();
  table.pop_back();
  ExpectInvalid([&] { (void)RunMuStudy(sc, {1e2}, table); }, "table5: expected one row of 4 published gains per mode (2), got 1");
  table = Zeros();
  table[1].pop_back();
  ExpectInvalid([&] { (void)RunMuStudy(sc, {1e2}, table); }, "table5[2]: expected 4 gains");
  table = Zeros();
  table[0][2].half_unit = 0.0;
  ExpectInvalid([&] { (void)RunMuStudy(sc, {1e2}, table); }, "table5[1]: expected finite gains with a positive half unit");
  Scenario bad = sc;
  bad.lqr.horizon = 0;
  ExpectInvalid([&] { (void)RunMuStudy(bad, {1e2}, Zeros()); }, "lqr.horizon");
}

}  // namespace
}  // namespace mjls::hri
