#include "mjls/core/robust_regulator.h"

#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "cross_check_problem.h"
#include "test_utils.h"

namespace mjls::core {
namespace {

using test::CompareMatrices;
using test::Tolerance;

// The cross-check case of DESIGN.md: n = 3, m = 1, two modes, 2000 steps
// from P = 1e10·I, α = 0.5 (gains computed with an independent
// implementation of Cerri & Terra's block form, printed to 6 digits).
struct CrossCheck {
  JumpLinearSystem system;
  QuadraticWeights weights;
};
CrossCheck MakeCrossCheck() { return {test::CrossCheckSystem(), test::CrossCheckWeights()}; }

RobustOptions FiniteHorizon(double mu) {
  RobustOptions options;
  options.mu = mu;
  options.alpha = 0.5;
  options.recursion.max_iterations = 2000;
  options.recursion.tolerance = 0.0;
  return options;
}

// Published to 6 decimals: allow half a unit of the last digit.
constexpr double kSixDigits = 5e-7;

TEST(RobustRegulatorTest, ReproducesDesignCrossCheckMu1e2) {
  const CrossCheck c = MakeCrossCheck();
  const RobustResult r = SolveRobustRecursion(c.system, c.weights, ScaledIdentityTerminal(c.system, 1e10), FiniteHorizon(1e2));
  EXPECT_EQ(r.termination, Termination::kHorizonReached);
  Eigen::RowVector3d K1(-0.044473, -0.207225, -0.605121), K2(-0.381737, -0.090584, -0.574181);
  EXPECT_TRUE(CompareMatrices(r.K[0], K1, kSixDigits));
  EXPECT_TRUE(CompareMatrices(r.K[1], K2, kSixDigits));
  EXPECT_TRUE(r.warnings.empty());
}

TEST(RobustRegulatorTest, ReproducesDesignCrossCheckMu1e4) {
  const CrossCheck c = MakeCrossCheck();
  const RobustResult r = SolveRobustRecursion(c.system, c.weights, ScaledIdentityTerminal(c.system, 1e10), FiniteHorizon(1e4));
  Eigen::RowVector3d K1(-0.004111, -0.007850, -0.502801), K2(-0.026443, -0.004368, -0.500782);
  EXPECT_TRUE(CompareMatrices(r.K[0], K1, kSixDigits));
  EXPECT_TRUE(CompareMatrices(r.K[1], K2, kSixDigits));
}

// μ → ∞ (W = 0) makes the uncertainty rows hard constraints: E_F + E_B K = 0.
TEST(RobustRegulatorTest, ExactLimitAnnihilatesUncertainty) {
  const CrossCheck c = MakeCrossCheck();
  const RobustResult r = SolveRobustRecursion(c.system, c.weights, ScaledIdentityTerminal(c.system, 1e10),
                                              FiniteHorizon(std::numeric_limits<double>::infinity()));
  for (int i = 0; i < 2; ++i) {
    const ModeUncertainty& u = c.system.uncertainty(i);
    EXPECT_TRUE(CompareMatrices(u.E_F + u.E_B * r.K[i], Eigen::RowVector3d::Zero(), 1e-12));
    EXPECT_TRUE(std::isinf(r.lambda[i]));
  }
  // And finite μ approaches it: at μ = 1e4 the violation is already small.
  const RobustResult near = SolveRobustRecursion(c.system, c.weights, ScaledIdentityTerminal(c.system, 1e10), FiniteHorizon(1e4));
  const ModeUncertainty& u = c.system.uncertainty(0);
  EXPECT_LT((u.E_F + u.E_B * near.K[0]).norm(), 1e-3);
}

// With H = 0 and E = 0 and large μ the robust regulator is LQR-DMJLS.
TEST(RobustRegulatorTest, ZeroUncertaintyLargeMuEqualsLqr) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random = [&](int r, int c) { return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return u(rng); })); };
  int compared = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const int s = 2 + trial % 2, n = 2 + trial % 3, m = 1 + trial % 2;
    Eigen::MatrixXd P = random(s, s).cwiseAbs() + Eigen::MatrixXd::Constant(s, s, 0.1);
    for (int i = 0; i < s; ++i) P.row(i) /= P.row(i).sum();
    std::vector<Eigen::MatrixXd> F, B, Q, R;
    std::vector<ModeUncertainty> zero;
    for (int i = 0; i < s; ++i) {
      F.push_back(1.1 * random(n, n));
      B.push_back(random(n, m));
      Q.push_back(Eigen::MatrixXd::Identity(n, n));
      R.push_back(Eigen::MatrixXd::Identity(m, m));
      zero.push_back({Eigen::MatrixXd::Zero(n, 1), Eigen::MatrixXd::Zero(1, n), Eigen::MatrixXd::Zero(1, m)});
    }
    const JumpLinearSystem system(MarkovChain(P), F, B, zero);
    const QuadraticWeights weights(Q, R);
    RobustOptions options;
    options.mu = 1e12;
    options.recursion.max_iterations = 300;
    options.recursion.tolerance = 0.0;
    const RecursionResult lqr = SolveLqrRecursion(system, weights, ScaledIdentityTerminal(system, 1.0), options.recursion);
    // A problem that is not stabilizable has P growing without bound, and
    // eventually any finite μ⁻¹ matters against it: compare where P stays bounded.
    if (lqr.P[0].norm() > 1e6) continue;
    ++compared;
    const RobustResult robust = SolveRobustRecursion(system, weights, ScaledIdentityTerminal(system, 1.0), options);
    for (int i = 0; i < s; ++i) {
      EXPECT_TRUE(CompareMatrices(robust.K[i], lqr.K[i], 1e-9, Tolerance::kRelative)) << "trial " << trial;
      EXPECT_TRUE(CompareMatrices(robust.P[i], lqr.P[i], 1e-9, Tolerance::kRelative)) << "trial " << trial;
      // Nominal robust closed loop: L = F + BK when the constraint is tight.
      EXPECT_TRUE(CompareMatrices(robust.L[i], F[i] + B[i] * robust.K[i], 1e-8, Tolerance::kRelative));
    }
  }
  EXPECT_GE(compared, 5);
}

TEST(RobustRegulatorTest, RefusesBadInput) {
  const CrossCheck c = MakeCrossCheck();
  RobustOptions options = FiniteHorizon(1e2);
  options.mu = 0.0;
  EXPECT_THROW((void)SolveRobustRecursion(c.system, c.weights, ScaledIdentityTerminal(c.system, 1.0), options), std::invalid_argument);
  options = FiniteHorizon(1e2);
  options.alpha = -1.0;
  EXPECT_THROW((void)SolveRobustRecursion(c.system, c.weights, ScaledIdentityTerminal(c.system, 1.0), options), std::invalid_argument);
  // P(N) must be positive definite (Ψ⁻¹ appears in the block matrix).
  try {
    (void)SolveRobustRecursion(c.system, c.weights, ScaledIdentityTerminal(c.system, 0.0), FiniteHorizon(1e2));
    ADD_FAILURE() << "P(N) = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "terminal of mode 1: expected positive definite (the robust regulator uses Ψ⁻¹)");
  }
  std::vector<Eigen::MatrixXd> asymmetric = ScaledIdentityTerminal(c.system, 1.0);
  asymmetric[1](0, 2) = 0.5;
  EXPECT_THROW((void)SolveRobustRecursion(c.system, c.weights, asymmetric, FiniteHorizon(1e2)), std::invalid_argument);
  // Q must be positive definite (Q⁻¹).
  const QuadraticWeights psd({Eigen::MatrixXd::Zero(3, 3), Eigen::MatrixXd::Identity(3, 3)}, {c.weights.R(0), c.weights.R(1)});
  EXPECT_THROW((void)SolveRobustRecursion(c.system, psd, ScaledIdentityTerminal(c.system, 1.0), FiniteHorizon(1e2)),
               std::invalid_argument);
  // No uncertainty matrices.
  const JumpLinearSystem nominal(c.system.chain(), {c.system.F(0), c.system.F(1)}, {c.system.B(0), c.system.B(1)});
  EXPECT_THROW((void)SolveRobustRecursion(nominal, c.weights, ScaledIdentityTerminal(c.system, 1.0), FiniteHorizon(1e2)),
               std::invalid_argument);
}

TEST(RobustRegulatorTest, IllConditioningIsReportedNotThrown) {
  const CrossCheck c = MakeCrossCheck();
  RobustOptions options = FiniteHorizon(1e2);
  options.recursion.max_iterations = 5;
  options.rcond_warning = 0.5;  // anything realistic is below: must warn
  const RobustResult r = SolveRobustRecursion(c.system, c.weights, ScaledIdentityTerminal(c.system, 1e10), options);
  EXPECT_LT(r.min_rcond, 0.5);
  EXPECT_GT(r.min_rcond, 0.0);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("ill-conditioned"), std::string::npos);
}

}  // namespace
}  // namespace mjls::core
