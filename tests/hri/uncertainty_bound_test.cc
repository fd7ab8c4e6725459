#include "mjls/hri/uncertainty_bound.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mjls/core/markov_chain.h"
#include "mjls/core/riccati.h"
#include "mjls/core/robust_regulator.h"
#include "srpar_fixtures.h"
#include "test_utils.h"

namespace mjls::hri {
namespace {

constexpr double kTight = 1e-12;
constexpr double kSampleTime = 0.002;

RobotParameters Robot() { return test::EstimatedRobot(); }
std::vector<HumanParameters> Humans() { return test::PaperHumans(); }

// The deviation [F_pert − F_nom, B_pert − B_nom] (4×5) of mode i of plant j,
// drawn here independently of the implementation (same stream convention).
std::vector<Eigen::MatrixXd> Deviations(std::uint64_t seed, int samples, int mode) {
  const auto humans = Humans();
  const SrparDiscrete nominal = BuildSrparDiscrete(Robot(), humans[mode], kSampleTime);
  std::vector<Eigen::MatrixXd> out;
  for (int j = 0; j < samples; ++j) {
    std::mt19937_64 stream = PlantStream(seed, static_cast<std::uint64_t>(j));
    HumanParameters h;
    for (int i = 0; i <= mode; ++i) h = PerturbHuman(humans[i], HumanRelativeStd{}, stream);
    const SrparDiscrete p = BuildSrparDiscrete(Robot(), h, kSampleTime);
    Eigen::MatrixXd D(4, 5);
    D << p.F - nominal.F, p.B - nominal.B;
    out.push_back(D);
  }
  return out;
}

// Structured part of D in u's structure: H H⁺ D E⁺ E.
Eigen::MatrixXd Structured(const core::ModeUncertainty& u, const Eigen::MatrixXd& D) {
  Eigen::MatrixXd E(u.E_F.rows(), 5);
  E << u.E_F, u.E_B;
  const Eigen::MatrixXd Hp = u.H.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::MatrixXd Ep = E.completeOrthogonalDecomposition().pseudoInverse();
  return u.H * (Hp * D * Ep) * E;
}

TEST(UncertaintyBound, ShapesAndCertainIntegratorRow) {
  const auto u = DeriveSrparUncertainty(Robot(), Humans(), HumanRelativeStd{}, kSampleTime);
  ASSERT_EQ(u.size(), 2u);
  for (const auto& m : u) {
    EXPECT_EQ(m.H.rows(), 4);
    EXPECT_EQ(m.H.cols(), 1);
    EXPECT_EQ(m.E_F.rows(), 1);
    EXPECT_EQ(m.E_F.cols(), 4);
    EXPECT_EQ(m.E_B.rows(), 1);
    EXPECT_EQ(m.E_B.cols(), 1);
    EXPECT_EQ(m.H(3, 0), 0.0);  // the integrator row of eq. (22) is not uncertain
    EXPECT_GT(m.H.norm(), 0.0);
    // Balanced split: ||H|| = ||E||.
    Eigen::MatrixXd E(1, 5);
    E << m.E_F, m.E_B;
    EXPECT_NEAR(m.H.norm(), E.norm(), 1e-12 * E.norm());
  }
  // Every sampled deviation has an exactly zero integrator row (the premise).
  for (const auto& D : Deviations(5, 20, 0)) EXPECT_EQ(D.row(3).norm(), 0.0);
}

TEST(UncertaintyBound, CoversEverySampledPlant) {
  UncertaintyBoundOptions options;
  options.samples = 500;
  options.seed = 11;
  const auto reports =
      DeriveSrparUncertaintyReport(Robot(), Humans(), HumanRelativeStd{}, kSampleTime, options);
  for (int i = 0; i < 2; ++i) {
    const auto& r = reports[i];
    EXPECT_EQ(r.covered, 1.0);
    const auto D = Deviations(options.seed, options.samples, i);
    double largest = 0.0;
    for (int j = 0; j < options.samples; ++j) {
      // Independent recomputation of ||Δ_j|| from the returned matrices.
      const double need = RequiredDeltaNorm(r.uncertainty, D[j]);
      EXPECT_LE(need, 1.0 + kTight) << "mode " << i << " plant " << j;
      EXPECT_NEAR(need, r.delta_norms[j], 1e-9 * std::max(1.0, need));
      largest = std::max(largest, need);
    }
    // The smallest such bound: some sampled plant sits on the boundary.
    EXPECT_NEAR(largest, 1.0, 1e-9);
  }
}

TEST(UncertaintyBound, FreshIndependentSampleAtTheStatedRate) {
  UncertaintyBoundOptions options;
  options.samples = 2000;
  options.coverage = 0.9;
  options.seed = 3;
  const auto u = DeriveSrparUncertainty(Robot(), Humans(), HumanRelativeStd{}, kSampleTime, options);
  const int fresh = 2000;
  for (int i = 0; i < 2; ++i) {
    int covered = 0;
    for (const auto& D : Deviations(/*seed=*/987654321, fresh, i))
      covered += RequiredDeltaNorm(u[i], D) <= 1.0 ? 1 : 0;
    const double rate = static_cast<double>(covered) / fresh;
    // Binomial(2000, 0.9): σ ≈ 0.0067; ±0.03 is 4.5 σ.
    EXPECT_NEAR(rate, 0.9, 0.03) << "mode " << i;
  }
}

TEST(UncertaintyBound, FullRankStructureRepresentsEveryPlantExactly) {
  UncertaintyBoundOptions options;
  options.samples = 300;
  options.rank_H = 3;
  options.rank_E = 5;
  const auto reports =
      DeriveSrparUncertaintyReport(Robot(), Humans(), HumanRelativeStd{}, kSampleTime, options);
  for (int i = 0; i < 2; ++i) {
    const auto& r = reports[i];
    EXPECT_NEAR(r.captured_energy, 1.0, 1e-9);
    EXPECT_LT(r.max_unmodelled, 1e-9);
    for (const auto& D : Deviations(options.seed, options.samples, i)) {
      EXPECT_TRUE(test::CompareMatrices(Structured(r.uncertainty, D), D, 1e-8, test::Tolerance::kRelative));
      EXPECT_LE(RequiredDeltaNorm(r.uncertainty, D), 1.0 + kTight);
    }
  }
  // Rank 1 misses part of the deviation, and says so.
  const auto rank1 = DeriveSrparUncertaintyReport(Robot(), Humans(), HumanRelativeStd{}, kSampleTime,
                                                  UncertaintyBoundOptions{300, 1.0, 1.0, 1, 1, options.seed});
  EXPECT_LT(rank1[0].captured_energy, 1.0 - 1e-6);
  EXPECT_GT(rank1[0].max_unmodelled, 1e-6);
}

TEST(UncertaintyBound, InflationScalesTheBound) {
  UncertaintyBoundOptions options;
  options.samples = 200;
  const auto base = DeriveSrparUncertaintyReport(Robot(), Humans(), HumanRelativeStd{}, kSampleTime, options);
  options.inflation = 4.0;
  const auto big = DeriveSrparUncertaintyReport(Robot(), Humans(), HumanRelativeStd{}, kSampleTime, options);
  EXPECT_NEAR(big[0].gamma, 4.0 * base[0].gamma, 1e-12 * big[0].gamma);
  EXPECT_TRUE(test::CompareMatrices(big[0].uncertainty.H, 2.0 * base[0].uncertainty.H, 1e-12,
                                    test::Tolerance::kRelative));
  for (double d : big[0].delta_norms) EXPECT_LE(d, 0.25 + kTight);
}

TEST(UncertaintyBound, DeterministicForASeed) {
  UncertaintyBoundOptions options;
  options.samples = 100;
  const auto a = DeriveSrparUncertainty(Robot(), Humans(), HumanRelativeStd{}, kSampleTime, options);
  const auto b = DeriveSrparUncertainty(Robot(), Humans(), HumanRelativeStd{}, kSampleTime, options);
  EXPECT_TRUE(test::CompareMatrices(a[1].H, b[1].H, 0.0));
  EXPECT_TRUE(test::CompareMatrices(a[1].E_F, b[1].E_F, 0.0));
  options.seed += 1;
  const auto c = DeriveSrparUncertainty(Robot(), Humans(), HumanRelativeStd{}, kSampleTime, options);
  EXPECT_NE(a[1].H(0, 0), c[1].H(0, 0));
}

TEST(UncertaintyBound, NoSpreadGivesNoUncertainty) {
  const auto u = DeriveSrparUncertainty(Robot(), Humans(), HumanRelativeStd{0.0, 0.0, 0.0}, kSampleTime,
                                        UncertaintyBoundOptions{50, 1.0, 1.0, 1, 1, 1});
  for (const auto& m : u) {
    EXPECT_EQ(m.H.norm(), 0.0);
    EXPECT_EQ(m.E_F.norm(), 0.0);
  }
}

// Large μ with one input and one uncertainty row: E_F + E_B K = 0 fixes K
// (DESIGN.md), on the derived uncertainty.
TEST(UncertaintyBound, ExactLimitForcesEfPlusEbKToZero) {
  const auto u = DeriveSrparUncertainty(Robot(), Humans(), HumanRelativeStd{}, kSampleTime,
                                        UncertaintyBoundOptions{200, 1.0, 1.0, 1, 1, 1});
  Eigen::MatrixXd T(2, 2);
  T << 0.6, 0.4, 0.4, 0.6;
  const core::MarkovChain chain(T);
  const core::JumpLinearSystem system = BuildSrparJumpSystem(Robot(), Humans(), chain, kSampleTime, u);
  Eigen::VectorXd q(4);
  q << 1.0, 250.0, 1.0, 1e7;
  const core::QuadraticWeights weights(std::vector<Eigen::MatrixXd>(2, Eigen::MatrixXd(q.asDiagonal())),
                                 std::vector<Eigen::MatrixXd>(2, Eigen::MatrixXd::Constant(1, 1, 0.5)));
  // ||E_F + E_B K|| / ||E_F|| shrinks as μ grows and vanishes in the limit.
  constexpr double kLimitTolerance = 1e-4;  // round-off of the W = 0 block solve
  double previous = std::numeric_limits<double>::infinity();
  for (double mu : {1e8, 1e11, 1e14, std::numeric_limits<double>::infinity()}) {
    core::RobustOptions options;
    options.mu = mu;
    options.recursion.max_iterations = 300;
    options.recursion.tolerance = 0.0;
    const core::RobustResult r = core::SolveRobustRecursion(system, weights, core::ScaledIdentityTerminal(system, 1e10), options);
    ASSERT_EQ(r.K.size(), 2u);
    double worst = 0.0;
    for (int i = 0; i < 2; ++i)
      worst = std::max(worst, (u[i].E_F + u[i].E_B * r.K[i]).norm() / u[i].E_F.norm());
    EXPECT_LT(worst, previous) << "mu " << mu;
    previous = worst;
    if (std::isinf(mu)) {
      EXPECT_LT(worst, kLimitTolerance);
      // Whatever Q and R are: K = −E_F / E_B (so K_int = 0: no integral action).
      for (int i = 0; i < 2; ++i)
        EXPECT_TRUE(test::CompareMatrices(r.K[i], -u[i].E_F / u[i].E_B(0, 0), kLimitTolerance,
                                          test::Tolerance::kRelative));
    }
  }
}

TEST(UncertaintyBound, RefusesBadInput) {
  const auto robot = Robot();
  const auto humans = Humans();
  auto derive = [&](UncertaintyBoundOptions o) {
    return DeriveSrparUncertainty(robot, humans, HumanRelativeStd{}, kSampleTime, o);
  };
  UncertaintyBoundOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.samples = 0;
  EXPECT_THROW(derive(o), std::invalid_argument);
  o = {};
  o.coverage = 0.0;
  EXPECT_THROW(derive(o), std::invalid_argument);
  o.coverage = 1.5;
  EXPECT_THROW(derive(o), std::invalid_argument);
  o = {};
  o.rank_H = 4;
  EXPECT_THROW(derive(o), std::invalid_argument);
  o = {};
  o.inflation = 0.5;
  EXPECT_THROW(derive(o), std::invalid_argument);
  EXPECT_THROW(DeriveSrparUncertainty(robot, humans, HumanRelativeStd{-0.1, 0.2, 0.2}, kSampleTime),
               std::invalid_argument);
  EXPECT_THROW(DeriveSrparUncertainty(robot, {}, HumanRelativeStd{}, kSampleTime), std::invalid_argument);
  EXPECT_THROW(DeriveSrparUncertainty(robot, humans, HumanRelativeStd{}, -1.0), std::invalid_argument);
  RobotParameters bad = robot;
  bad.K_s = -1.0;
  try {
    DeriveSrparUncertainty(bad, humans, HumanRelativeStd{}, kSampleTime);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robot.K_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mjls::hri
