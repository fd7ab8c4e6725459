#include "mjls/core/stability.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_utils.h"

namespace mjls::core {
namespace {

MarkovChain Uniform(int s) { return MarkovChain(Eigen::MatrixXd::Constant(s, s, 1.0 / s)); }

Eigen::MatrixXd M2(double a, double b, double c, double d) {
  Eigen::MatrixXd M(2, 2);
  M << a, b, c, d;
  return M;
}

// Scalar modes with an i.i.d. chain: E[x²] evolves by Σ_i π_i a_i², so
// r_σ(𝒯) = Σ_i p_i a_i² exactly.
TEST(StabilityTest, ScalarIidClosedForm) {
  Eigen::MatrixXd P(2, 2);
  P << 0.2, 0.8, 0.2, 0.8;
  const std::vector<Eigen::MatrixXd> A = {Eigen::MatrixXd::Constant(1, 1, 1.5), Eigen::MatrixXd::Constant(1, 1, 0.1)};
  EXPECT_NEAR(MeanSquareRadius(MarkovChain(P), A), 0.2 * 2.25 + 0.8 * 0.01, 1e-14);
}

// Every mode unstable alone, yet the jump system is mean-square stable
// (the chain leaves the unstable mode quickly): per-mode says unstable.
TEST(StabilityTest, UnstableModeButMeanSquareStable) {
  Eigen::MatrixXd P(2, 2);
  P << 0.2, 0.8, 0.2, 0.8;
  const std::vector<Eigen::MatrixXd> A = {Eigen::MatrixXd::Constant(1, 1, 1.5), Eigen::MatrixXd::Constant(1, 1, 0.1)};
  const StabilityVerdict per_mode = Assess(MarkovChain(P), A, StabilityCriterion::kPerMode);
  const StabilityVerdict mss = Assess(MarkovChain(P), A, StabilityCriterion::kMeanSquare);
  EXPECT_FALSE(per_mode.stable);
  EXPECT_DOUBLE_EQ(per_mode.radius, 1.5);
  EXPECT_TRUE(mss.stable);
  EXPECT_EQ(mss.criterion, StabilityCriterion::kMeanSquare);
  EXPECT_EQ(mss.tolerance, kStabilityTolerance);
}

// Both modes stable (eigenvalues 0 and 0.5) but switching pumps energy from
// one state to the other (Costa, Fragoso & Marques 2005, Example 3.x style):
// mean-square unstable.
TEST(StabilityTest, StableModesButMeanSquareUnstable) {
  const std::vector<Eigen::MatrixXd> A = {M2(0.0, 2.0, 0.0, 0.5), M2(0.5, 0.0, 2.0, 0.0)};
  const StabilityVerdict per_mode = Assess(Uniform(2), A, StabilityCriterion::kPerMode);
  const StabilityVerdict mss = Assess(Uniform(2), A, StabilityCriterion::kMeanSquare);
  EXPECT_TRUE(per_mode.stable);
  EXPECT_NEAR(per_mode.radius, 0.5, 1e-14);
  EXPECT_FALSE(mss.stable);
  EXPECT_GT(mss.radius, 1.0);
}

// The symmetric-subspace radius equals the spectral radius of the full s·n²
// operator of Costa et al.
TEST(StabilityTest, SymmetricSubspaceMatchesFullOperator) {
  Eigen::MatrixXd P(3, 3);
  P << 0.5, 0.3, 0.2, 0.1, 0.8, 0.1, 0.3, 0.3, 0.4;
  const MarkovChain chain(P);
  std::srand(5);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Eigen::MatrixXd> A;
    for (int i = 0; i < 3; ++i) A.push_back(0.8 * Eigen::MatrixXd::Random(3, 3));
    const double full = SpectralRadius(SecondMomentOperator(chain, A));
    EXPECT_NEAR(MeanSquareRadius(chain, A), full, 1e-12 * full);
  }
}

// One mode: r_σ(𝒯) = r_σ(A ⊗ A) = r_σ(A)².
TEST(StabilityTest, OneModeIsSquaredSpectralRadius) {
  const std::vector<Eigen::MatrixXd> A = {M2(0.9, 0.5, -0.3, 0.7)};
  const MarkovChain one(Eigen::MatrixXd::Ones(1, 1));
  const double r = SpectralRadius(A[0]);
  EXPECT_NEAR(MeanSquareRadius(one, A), r * r, 1e-14);
}

// The tolerance decides marginal cases explicitly, never round-off.
TEST(StabilityTest, ToleranceIsExplicit) {
  EXPECT_TRUE(Assess(1.0 + 1e-12, StabilityCriterion::kPerMode).stable);
  EXPECT_FALSE(Assess(1.0 + 1e-6, StabilityCriterion::kPerMode).stable);
  EXPECT_FALSE(Assess(1.0 - 1e-12, StabilityCriterion::kMeanSquare).stable);
  EXPECT_TRUE(Assess(1.0 - 1e-6, StabilityCriterion::kMeanSquare).stable);
  EXPECT_TRUE(Assess(1.0 - 1e-6, StabilityCriterion::kMeanSquare, 0.0).stable);
  EXPECT_THROW(Assess(0.5, StabilityCriterion::kMeanSquare, -1.0), std::invalid_argument);
}

TEST(StabilityTest, CriterionNamesRoundTrip) {
  for (StabilityCriterion c : {StabilityCriterion::kPerMode, StabilityCriterion::kMeanSquare}) {
    StabilityCriterion parsed = StabilityCriterion::kPerMode;
    ASSERT_TRUE(FromString(ToString(c), &parsed));
    EXPECT_EQ(parsed, c);
  }
  StabilityCriterion unchanged = StabilityCriterion::kMeanSquare;
  EXPECT_FALSE(FromString("spectral", &unchanged));
}

// PBH on the simplest marginal case: x₂ at z = 1 is reached by no input.
TEST(StabilityTest, DetectsUncontrollableMarginalMode) {
  const MarkovChain one(Eigen::MatrixXd::Ones(1, 1));
  const Eigen::MatrixXd F = M2(0.5, 0.0, 0.3, 1.0);  // x₂ integrates x₁ but not u
  const JumpLinearSystem system(one, {F}, {Eigen::MatrixXd(Eigen::Vector2d(0.0, 1.0))});
  // The left eigenvector of z = 1 is w = (0.6, 1) and wᵀB = 1 ≠ 0: controllable.
  EXPECT_TRUE(FindUncontrollableModes(system).empty());
  const Eigen::MatrixXd G = M2(0.5, 0.0, 0.0, 1.0);  // decoupled x₂ at z = 1
  const JumpLinearSystem marginal(one, {G}, {Eigen::MatrixXd(Eigen::Vector2d(1.0, 0.0))});
  const auto found = FindUncontrollableModes(marginal);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].mode, 0);
  EXPECT_NEAR(found[0].eigenvalue.real(), 1.0, 1e-12);
  EXPECT_LT(found[0].rank_margin, 1e-12);
  // Stable uncontrollable eigenvalues are ignored by default, found on request.
  const JumpLinearSystem stable(one, {M2(0.5, 0.0, 0.0, 0.4)}, {Eigen::MatrixXd(Eigen::Vector2d(1.0, 0.0))});
  EXPECT_TRUE(FindUncontrollableModes(stable).empty());
  EXPECT_EQ(FindUncontrollableModes(stable, 0.0).size(), 1u);
}

// The SRPAR structure: eigenvalue 1 twice with independent eigenvectors (φ_l
// and the force integrator) and one input; no single input can move both.
TEST(StabilityTest, DetectsRepeatedMarginalEigenvalueWithOneInput) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(4, 4);
  F << 0.5, 0.1, 0.0, 0.0,
       0.2, 0.7, 0.0, 0.0,
      -0.3, 0.0, 1.0, 0.0,
       0.0, -0.1, 0.0, 1.0;
  const Eigen::MatrixXd B = Eigen::Vector4d(1.0, 0.0, 0.5, 0.0);
  const MarkovChain one(Eigen::MatrixXd::Ones(1, 1));
  const auto found = FindUncontrollableModes(JumpLinearSystem(one, {F}, {B}));
  ASSERT_EQ(found.size(), 1u);  // reported once, not per copy
  EXPECT_NEAR(std::abs(found[0].eigenvalue), 1.0, 1e-12);
  // With two inputs both marginal directions are reachable.
  Eigen::MatrixXd B2(4, 2);
  B2 << 1.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 1.0;
  EXPECT_TRUE(FindUncontrollableModes(JumpLinearSystem(one, {F}, {B2})).empty());
}

// Scalar modes, u = k_i x: A_i = f_i + b_i k_i = 1.5 and 0.1 (the closed loop
// of UnstableModeButMeanSquareStable), so r = 1.5 and r_σ(𝒯) = 0.2·2.25 + 0.8·0.01
// exactly; a 2-state mode adds a decoupled z = 1 that no gain moves.
TEST(StabilityTest, AssessClosedLoopGivesBothCriteriaAndTheFixedModes) {
  Eigen::MatrixXd P(2, 2);
  P << 0.2, 0.8, 0.2, 0.8;
  const auto scalar = [](double v) { return Eigen::MatrixXd::Constant(1, 1, v); };
  const JumpLinearSystem system(MarkovChain(P), {scalar(2.0), scalar(0.5)}, {scalar(1.0), scalar(2.0)});
  const ClosedLoopStability s = AssessClosedLoop(system, {scalar(-0.5), scalar(-0.2)});
  ASSERT_EQ(s.mode_radius.size(), 2u);
  EXPECT_DOUBLE_EQ(s.mode_radius[0], 1.5);
  EXPECT_NEAR(s.mode_radius[1], 0.1, 1e-15);
  EXPECT_EQ(s.per_mode.criterion, StabilityCriterion::kPerMode);
  EXPECT_DOUBLE_EQ(s.per_mode.radius, 1.5);
  EXPECT_FALSE(s.per_mode.stable);
  EXPECT_NEAR(s.mean_square.radius, 0.2 * 2.25 + 0.8 * 0.01, 1e-14);
  EXPECT_TRUE(s.mean_square.stable);
  EXPECT_TRUE(s.uncontrollable.empty());

  const MarkovChain one(Eigen::MatrixXd::Ones(1, 1));
  const JumpLinearSystem marginal(one, {M2(0.5, 0.0, 0.0, 1.0)}, {Eigen::MatrixXd(Eigen::Vector2d(1.0, 0.0))});
  Eigen::MatrixXd K(1, 2);
  K << -0.5, 7.0;  // any gain: the z = 1 of x₂ stays
  const ClosedLoopStability m = AssessClosedLoop(marginal, {K}, 1e-9);
  ASSERT_EQ(m.uncontrollable.size(), 1u);
  EXPECT_NEAR(m.mode_radius[0], 1.0, 1e-12);
  EXPECT_TRUE(m.per_mode.stable);       // ≤ 1 + tol: the paper's test passes
  EXPECT_FALSE(m.mean_square.stable);   // < 1 − tol: not mean-square stable
  EXPECT_NEAR(m.mean_square.radius, 1.0, 1e-12);

  EXPECT_THROW(static_cast<void>(AssessClosedLoop(marginal, {K, K})), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(AssessClosedLoop(marginal, {K.transpose()})), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(AssessClosedLoop(marginal, {K}, -1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace mjls::core
