// Tests of mjls/hri/human_distribution.h: the covariance factor, the sampler's statistics
// (log mean and log covariance of its draws against the given ones), the validation of a
// distribution, and that without one the draws are exactly eq. (23)'s.

#include "mjls/hri/human_distribution.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "srpar_fixtures.h"
#include "test_utils.h"

namespace mjls::hri {
namespace {

// A strongly correlated Σ (log standard deviations 0.1, 0.3, 0.2; correlations 0.8, −0.6,
// −0.5): the factor G with G Gᵀ = Σ is far from Gᵀ G, so a transposed factor is caught.
Eigen::Matrix3d Correlated() {
  const Eigen::Vector3d s(0.1, 0.3, 0.2);
  Eigen::Matrix3d corr;
  corr << 1.0, 0.8, -0.6, 0.8, 1.0, -0.5, -0.6, -0.5, 1.0;
  return s.asDiagonal() * corr * s.asDiagonal();
}

HumanDistribution OneMode(const Eigen::Matrix3d& Sigma) {
  HumanDistribution d;
  d.modes.push_back({HumanParameters{0.08, 5.0, 200.0}, Sigma});
  return d;
}

std::string ErrorOf(const HumanDistribution& d, int modes) {
  try {
    d.Validate(modes);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(CovarianceFactor, ReproducesDefiniteAndSemidefiniteMatrices) {
  Eigen::Matrix3d rank2 = Eigen::Matrix3d::Zero();
  rank2.topLeftCorner<2, 2>() << 0.04, 0.02, 0.02, 0.01;  // rank 1 in the corner
  rank2(2, 2) = 0.09;
  for (const Eigen::Matrix3d& S : {Correlated(), rank2, Eigen::Matrix3d::Zero().eval()}) {
    const Eigen::Matrix3d G = CovarianceFactor(S, "S");
    EXPECT_TRUE(test::CompareMatrices(G * G.transpose(), S, 1e-15));
  }
  // The factor is not symmetric for a correlated Σ: its transpose does not reproduce Σ.
  const Eigen::Matrix3d G = CovarianceFactor(Correlated(), "S");
  EXPECT_GT((G.transpose() * G - Correlated()).cwiseAbs().maxCoeff(), 0.01);
}

TEST(CovarianceFactor, RefusesAsymmetricIndefiniteAndNonFinite) {
  Eigen::Matrix3d asym = Correlated();
  asym(0, 1) += 1e-3;
  EXPECT_THROW((void)CovarianceFactor(asym, "S"), std::invalid_argument);
  Eigen::Matrix3d indefinite = Eigen::Vector3d(0.01, -0.001, 0.02).asDiagonal();
  EXPECT_THROW((void)CovarianceFactor(indefinite, "S"), std::invalid_argument);
  Eigen::Matrix3d corr_too_high = Correlated();
  corr_too_high(0, 1) = corr_too_high(1, 0) = 1.2 * 0.1 * 0.3;  // correlation 1.2
  EXPECT_THROW((void)CovarianceFactor(corr_too_high, "S"), std::invalid_argument);
  Eigen::Matrix3d nan = Correlated();
  nan(2, 2) = std::nan("");
  EXPECT_THROW((void)CovarianceFactor(nan, "S"), std::invalid_argument);
  // Within the stated tolerance: a pivot of −1e-14 counts as 0.
  Eigen::Matrix3d tiny = Eigen::Vector3d(0.01, -1e-14, 0.02).asDiagonal();
  EXPECT_NO_THROW((void)CovarianceFactor(tiny, "S"));
}

TEST(HumanSampler, LogMeanAndLogCovarianceOfTheDraws) {
  // M draws: each sample mean of log θ is within 4 standard errors √(Σ_kk/M) of log θ̄,
  // each sample covariance entry within 4 standard errors √((Σ_jj Σ_kk + Σ_jk²)/M) of Σ_jk
  // (normal theory). Fails with a transposed factor (off by up to 0.04 against an error of
  // 0.001) or without the exp (the draws' logs would be the logs of log θ).
  constexpr int kDraws = 40000;
  constexpr double kSigmas = 4.0;
  HumanDistribution d = OneMode(Correlated());
  d.inflation = 1.3;
  d.session_relative_std = {0.05, 0.0, 0.1};
  const Eigen::Matrix3d Sigma = d.Covariance(0);
  const HumanSampler sampler({d.modes[0].mean}, HumanRelativeStd{}, d);
  ASSERT_TRUE(sampler.lognormal());
  const Eigen::Vector3d mu(std::log(0.08), std::log(5.0), std::log(200.0));
  std::vector<Eigen::Vector3d> x(kDraws);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int j = 0; j < kDraws; ++j) {
    const HumanParameters h = PerturbedPlant(sampler, 77, static_cast<std::uint64_t>(j))[0];
    x[j] << std::log(h.J_h), std::log(h.C_h), std::log(h.K_h);
    mean += x[j] / kDraws;
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& v : x) cov += (v - mean) * (v - mean).transpose() / (kDraws - 1);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(mean(j), mu(j), kSigmas * std::sqrt(Sigma(j, j) / kDraws)) << "log mean " << j;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(cov(j, k), Sigma(j, k),
                  kSigmas * std::sqrt((Sigma(j, j) * Sigma(k, k) + Sigma(j, k) * Sigma(j, k)) / kDraws))
          << "log covariance (" << j << ", " << k << ")";
  }
}

TEST(HumanDistribution, CovarianceAddsInflationAndSessionSpread) {
  HumanDistribution d = OneMode(Correlated());
  d.inflation = 2.0;
  d.session_relative_std = {0.1, 0.2, 0.0};
  Eigen::Matrix3d expected = 4.0 * Correlated();
  expected(0, 0) += std::log(1.01);
  expected(1, 1) += std::log(1.04);
  EXPECT_TRUE(test::CompareMatrices(d.Covariance(0), expected, 1e-15));
}

TEST(HumanSampler, WithoutADistributionTheDrawsAreEquation23s) {
  const std::vector<HumanParameters> nominal = test::PaperHumans();
  const HumanSampler sampler(nominal, HumanRelativeStd{});
  EXPECT_FALSE(sampler.lognormal());
  for (std::uint64_t p = 0; p < 50; ++p) {
    std::mt19937_64 stream = PlantStream(9, p);
    const std::vector<HumanParameters> got = PerturbedPlant(sampler, 9, p);
    for (std::size_t i = 0; i < nominal.size(); ++i) {
      const HumanParameters h = PerturbHuman(nominal[i], HumanRelativeStd{}, stream);
      EXPECT_TRUE(test::SameBits(got[i].J_h, h.J_h) && test::SameBits(got[i].C_h, h.C_h) &&
                  test::SameBits(got[i].K_h, h.K_h));
    }
  }
}

TEST(HumanDistribution, ValidationNamesTheFieldAndTheMode) {
  HumanDistribution d = OneMode(Correlated());
  EXPECT_EQ(ErrorOf(d, 1), "(accepted)");
  EXPECT_NE(ErrorOf(d, 2).find("expected one entry per mode (2 modes"), std::string::npos) << ErrorOf(d, 2);
  d.modes.push_back(d.modes[0]);
  d.modes[1].mean.C_h = 0.0;
  EXPECT_NE(ErrorOf(d, 2).find("robustness.human_distribution[2].mean.C_h: expected a positive number"),
            std::string::npos)
      << ErrorOf(d, 2);
  d.modes[1].mean.C_h = 0.5;
  d.modes[1].log_covariance(0, 2) = 0.5;
  EXPECT_NE(ErrorOf(d, 2).find("robustness.human_distribution[2].log_covariance: expected a symmetric"),
            std::string::npos)
      << ErrorOf(d, 2);
  d.modes[1].log_covariance = -Correlated();
  EXPECT_NE(ErrorOf(d, 2).find("[2].log_covariance: expected a positive semidefinite"), std::string::npos)
      << ErrorOf(d, 2);
  d.modes[1].log_covariance = Correlated();
  d.inflation = -1.0;
  EXPECT_NE(ErrorOf(d, 2).find("robustness.inflation: expected a finite number >= 0"), std::string::npos);
  d.inflation = 100.0;  // κ² Σ̂ beyond a log variance of 25
  EXPECT_NE(ErrorOf(d, 2).find("[1].log_covariance: expected a log variance of J_h"), std::string::npos)
      << ErrorOf(d, 2);
  d.inflation = 1.0;
  d.session_relative_std.K_h = -0.1;
  EXPECT_NE(ErrorOf(d, 2).find("robustness.session_relative_std.K_h"), std::string::npos) << ErrorOf(d, 2);
}

}  // namespace
}  // namespace mjls::hri
