#include "mjls/core/stability.h"

#include <cmath>
#include <limits>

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

// The tolerance is the band's floor: within tolerance + bound of 1 a radius is
// undecided under either criterion, never decided by round-off.
TEST(StabilityTest, ToleranceIsExplicit) {
  EXPECT_EQ(Assess(1.0 + 1e-12, StabilityCriterion::kPerMode).verdict, Verdict::kUndecided);
  EXPECT_FALSE(Assess(1.0 + 1e-12, StabilityCriterion::kPerMode).stable);
  EXPECT_EQ(Assess(1.0 + 1e-6, StabilityCriterion::kPerMode).verdict, Verdict::kUnstable);
  EXPECT_EQ(Assess(1.0 - 1e-12, StabilityCriterion::kMeanSquare).verdict, Verdict::kUndecided);
  EXPECT_TRUE(Assess(1.0 - 1e-6, StabilityCriterion::kMeanSquare).stable);
  EXPECT_TRUE(Assess(1.0 - 1e-6, StabilityCriterion::kMeanSquare, 0.0).stable);
  // The band is the tolerance itself (kStabilityTolerance = 1e-9, or the one given), at both
  // edges: twice the tolerance away decides, half of it does not. (1e-12 and 1e-6 alone
  // would pass a band 100 times too wide.)
  for (const double tol : {kStabilityTolerance, 1e-6}) {
    EXPECT_EQ(Assess(1.0 - 2 * tol, StabilityCriterion::kMeanSquare, tol).verdict, Verdict::kStable) << tol;
    EXPECT_EQ(Assess(1.0 + 2 * tol, StabilityCriterion::kPerMode, tol).verdict, Verdict::kUnstable) << tol;
    EXPECT_EQ(Assess(1.0 - 0.5 * tol, StabilityCriterion::kMeanSquare, tol).verdict, Verdict::kUndecided) << tol;
    EXPECT_EQ(Assess(1.0 + 0.5 * tol, StabilityCriterion::kPerMode, tol).verdict, Verdict::kUndecided) << tol;
  }
  // The bound widens the band: 1 − 1e-6 with a bound of 2e-6 is undecided.
  EXPECT_EQ(Assess(1.0 - 1e-6, StabilityCriterion::kMeanSquare, 1e-9, 2e-6).verdict, Verdict::kUndecided);
  EXPECT_EQ(Assess(std::nan(""), StabilityCriterion::kMeanSquare).verdict, Verdict::kUnstable);
  EXPECT_THROW(Assess(0.5, StabilityCriterion::kMeanSquare, -1.0), std::invalid_argument);
  EXPECT_THROW(Assess(0.5, StabilityCriterion::kMeanSquare, 1e-9, -1.0), std::invalid_argument);
}

TEST(StabilityTest, VerdictNamesRoundTrip) {
  for (Verdict v : {Verdict::kStable, Verdict::kUnstable, Verdict::kUndecided}) {
    Verdict parsed = Verdict::kStable;
    ASSERT_TRUE(FromString(ToString(v), &parsed));
    EXPECT_EQ(parsed, v);
  }
  Verdict parsed;
  EXPECT_FALSE(FromString("marginal", &parsed));
}

// A loop whose radius is 1 ± 1e-14 is undecided at the default tolerance; at
// tolerance 0 its bound (≈ 2ε‖A‖_F for this normal matrix) decides it.
TEST(StabilityTest, RadiusWithinRoundingOfOneIsUndecided) {
  const MarkovChain one(Eigen::MatrixXd::Ones(1, 1));
  for (double r : {1.0 - 1e-14, 1.0 + 1e-14}) {
    const std::vector<Eigen::MatrixXd> A = {M2(r, 0.0, 0.0, 0.5)};
    for (StabilityCriterion c : {StabilityCriterion::kPerMode, StabilityCriterion::kMeanSquare}) {
      const StabilityVerdict v = Assess(one, A, c);
      EXPECT_EQ(v.verdict, Verdict::kUndecided) << ToString(c) << " r = 1 + " << r - 1.0;
      EXPECT_FALSE(v.stable);
      EXPECT_LT(v.radius_bound, 1e-15);
      const StabilityVerdict exact = Assess(one, A, c, 0.0);
      EXPECT_EQ(exact.verdict, r < 1.0 ? Verdict::kStable : Verdict::kUnstable) << ToString(c);
    }
  }
  // 1 − ε/2, the largest double below 1: within its own bound, undecided even at tolerance 0.
  const StabilityVerdict last = AssessMatrix(M2(1.0 - 1.1102230246251565e-16, 0.0, 0.0, 0.5),
                                             StabilityCriterion::kPerMode, 0.0);
  EXPECT_LT(last.radius, 1.0);
  EXPECT_EQ(last.verdict, Verdict::kUndecided);
}

// Closed form: for A = [a c; 0 d] the eigenvalue a has condition number
// κ = √(1 + (c/(a − d))²) (its eigenvectors (1, 0) and (1, −c/(a − d))ᵀ-left), so the
// bound is κ·n·ε·‖A‖_F with n = 2; and a = 1 − 1e-10 is stable at tolerance 0
// while that bound is below 1e-10 (c = 0, 3) and undecided above (c = 1e3: 9e-10; 1e7: 0.9).
TEST(StabilityTest, ErrorBoundIsTheEigenvalueConditionClosedForm) {
  const double a = 1.0 - 1e-10, d = 0.5;
  for (double c : {0.0, 3.0, 1e3, 1e7}) {
    const Eigen::MatrixXd A = M2(a, c, 0.0, d);
    const double kappa = std::sqrt(1.0 + (c / (a - d)) * (c / (a - d)));
    const double expected = kappa * 2.0 * std::numeric_limits<double>::epsilon() * A.norm();
    // κ from the computed V⁻¹: relative error ≈ ε·cond(V) ≈ ε·2κ.
    // The bound is a difference of radii near 1: quantized to an ulp of 1 (2.2e-16).
    EXPECT_NEAR(SpectralRadiusErrorBound(A), expected, 1e-6 * expected + 2.3e-16) << "c = " << c;
    const StabilityVerdict v = AssessMatrix(A, StabilityCriterion::kPerMode, 0.0);
    EXPECT_NEAR(v.radius, a, 4e-16);  // triangular: the diagonal, up to the solver's scaling
    EXPECT_EQ(v.verdict, expected < 1e-10 ? Verdict::kStable : Verdict::kUndecided) << "c = " << c;
  }
  EXPECT_EQ(SpectralRadiusErrorBound(Eigen::MatrixXd()), 0.0);
  EXPECT_TRUE(std::isinf(SpectralRadiusErrorBound(M2(1.0, std::nan(""), 0.0, 1.0))));
}

// x_{k+1} = J x_k with a Jordan block at 1 grows like k: unstable, not "≤ 1",
// under both criteria; a semisimple double 1 (the identity) is undecided, and
// a nearly double pair 1, 1 − 1e-8 (the degenerate RR design's) is no Jordan block.
TEST(StabilityTest, JordanBlockAtOneIsUnstable) {
  const MarkovChain one(Eigen::MatrixXd::Ones(1, 1));
  const Eigen::MatrixXd J = M2(1.0, 1.0, 0.0, 1.0);
  EXPECT_TRUE(HasJordanBlockAtOne(J));
  for (StabilityCriterion c : {StabilityCriterion::kPerMode, StabilityCriterion::kMeanSquare}) {
    const StabilityVerdict v = Assess(one, {J}, c);
    EXPECT_EQ(v.verdict, Verdict::kUnstable) << ToString(c);
    EXPECT_TRUE(v.jordan_at_one) << ToString(c);
  }
  EXPECT_FALSE(HasJordanBlockAtOne(Eigen::MatrixXd::Identity(2, 2)));
  EXPECT_EQ(Assess(one, {Eigen::MatrixXd::Identity(2, 2)}, StabilityCriterion::kPerMode).verdict,
            Verdict::kUndecided);
  EXPECT_FALSE(HasJordanBlockAtOne(M2(1.0, 1.0, 0.0, 1.0 - 1e-8)));
  EXPECT_FALSE(HasJordanBlockAtOne(M2(0.5, 1.0, 0.0, 0.3)));
  // DAREX #12's loop: nilpotent, ‖A‖ = 1e6, A − I nearly singular in norm; no eigenvalue near 1.
  EXPECT_FALSE(HasJordanBlockAtOne(M2(0.0, 1e6, 0.0, 0.0)));
  EXPECT_NE(Assess(one, {M2(0.0, 1e6, 0.0, 0.0)}, StabilityCriterion::kMeanSquare).verdict, Verdict::kUnstable);
  // A Jordan block on a structural z = 1 (nothing moves either 1) is unstable too.
  const JumpLinearSystem frozen(one, {J}, {Eigen::MatrixXd::Zero(2, 1)});
  const ClosedLoopStability loop = AssessClosedLoop(frozen, {Eigen::MatrixXd::Zero(1, 2)});
  EXPECT_EQ(loop.per_mode.verdict, Verdict::kUnstable);
  EXPECT_TRUE(loop.per_mode.jordan_at_one);
  EXPECT_FALSE(loop.per_mode.structural);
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
  // The paper's "≤ 1" holds, by structure only: marginal (structural z = 1).
  EXPECT_TRUE(m.per_mode.stable);
  EXPECT_EQ(m.per_mode.verdict, Verdict::kStable);
  EXPECT_TRUE(m.per_mode.structural);
  ASSERT_EQ(m.mode_verdict.size(), 1u);
  EXPECT_TRUE(m.mode_verdict[0].structural);
  // Mean square: r_σ(𝒯) = 1 up to rounding and no structure to decide it.
  EXPECT_FALSE(m.mean_square.stable);
  EXPECT_EQ(m.mean_square.verdict, Verdict::kUndecided);
  EXPECT_NEAR(m.mean_square.radius, 1.0, 1e-12);
  // The same matrix without the plant's structure: undecided, not stable.
  const StabilityVerdict bare = Assess(one, {marginal.F(0) + marginal.B(0) * K}, StabilityCriterion::kPerMode);
  EXPECT_EQ(bare.verdict, Verdict::kUndecided);
  EXPECT_FALSE(bare.structural);
  // The other eigenvalue outside the circle: unstable despite the structural 1.
  Eigen::MatrixXd L(1, 2);
  L << 1.0, 0.0;  // x₁: 0.5 + 1 = 1.5
  const ClosedLoopStability u = AssessClosedLoop(marginal, {L});
  EXPECT_EQ(u.per_mode.verdict, Verdict::kUnstable);
  EXPECT_FALSE(u.per_mode.structural);

  EXPECT_THROW(static_cast<void>(AssessClosedLoop(marginal, {K, K})), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(AssessClosedLoop(marginal, {K.transpose()})), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(AssessClosedLoop(marginal, {K}, -1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace mjls::core
