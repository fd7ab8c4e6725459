// core::Design, the one entry point of a gain design: it must hand back exactly
// what the solver it picks computes, check the closed loop on the nominal
// system, and turn a finished but destabilizing design into kNotStabilizing.

#include "mjls/core/design.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "cross_check_problem.h"
#include "test_utils.h"

namespace mjls::core {
namespace {

DesignProblem CrossCheckProblem() {
  DesignProblem problem{test::CrossCheckSystem(), test::CrossCheckWeights(), {}, {}, std::nullopt};
  problem.terminal = ScaledIdentityTerminal(problem.system, 1.0);
  return problem;
}

TEST(DesignTest, LqrIsTheRecursionsResultWithItsClosedLoop) {
  const DesignProblem problem = CrossCheckProblem();
  const DesignResult d = Design(problem);
  const RecursionResult r = SolveLqrRecursion(problem.system, problem.weights, problem.terminal, problem.recursion);
  ASSERT_EQ(d.K.size(), 2u);
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(test::SameBits(d.K[i], r.K[i])) << "mode " << i + 1;
  EXPECT_EQ(d.outcome.termination, Termination::kConverged);
  EXPECT_EQ(d.outcome.iterations, r.iterations);
  EXPECT_EQ(d.solver, DesignSolver::kBackwardRecursion);
  ASSERT_TRUE(d.cost_change.has_value());
  EXPECT_EQ(*d.cost_change, r.cost_change);
  EXPECT_FALSE(d.steady_state.has_value());
  EXPECT_FALSE(d.robust.has_value());
  const ClosedLoopStability loop = AssessClosedLoop(problem.system, r.K);
  EXPECT_EQ(d.closed_loop.mean_square.radius, loop.mean_square.radius);
  EXPECT_LT(d.closed_loop.mean_square.radius, 1.0);
  EXPECT_TRUE(d.succeeded());
}

TEST(DesignTest, SteadyStateIsNewtonKleinmansWithItsDetails) {
  const DesignProblem problem = CrossCheckProblem();
  DesignOptions options;
  options.steady_state = true;
  const DesignResult d = Design(problem, options);
  const CoupledRiccatiResult r = SolveCoupledRiccati(problem.system, problem.weights);
  EXPECT_EQ(d.solver, DesignSolver::kNewtonKleinman);
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(test::SameBits(d.K[i], r.K[i])) << "mode " << i + 1;
  ASSERT_TRUE(d.steady_state.has_value());
  EXPECT_EQ(d.steady_state->relative_residual, r.relative_residual);
  EXPECT_EQ(d.steady_state->warm_start, r.warm_start);
  EXPECT_FALSE(d.cost_change.has_value());
  EXPECT_TRUE(d.succeeded());
}

TEST(DesignTest, RobustNeedsItsOptionsAndTheUncertainty) {
  DesignProblem problem = CrossCheckProblem();
  DesignOptions options;
  options.method = DesignMethod::kRobust;
  try {
    (void)Design(problem, options);
    FAIL() << "no robust options accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("robust: ", 0), 0u) << e.what();
  }
  problem.robust = RobustOptions{};
  problem.robust->mu = 1e2;
  const DesignResult d = Design(problem, options);
  const RobustResult r = SolveRobustRecursion(problem.system, problem.weights, problem.terminal, *problem.robust);
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(test::SameBits(d.K[i], r.K[i])) << "mode " << i + 1;
  ASSERT_TRUE(d.robust.has_value());
  EXPECT_EQ(d.robust->mu, 1e2);
  EXPECT_EQ(d.robust->lambda, r.lambda);

  const JumpLinearSystem& s = problem.system;
  problem.system = JumpLinearSystem(s.chain(), {s.F(0), s.F(1)}, {s.B(0), s.B(1)});
  EXPECT_THROW((void)Design(problem, options), std::invalid_argument);
}

TEST(DesignTest, OptionsAreCheckedByName) {
  DesignOptions options;
  options.method = DesignMethod::kRobust;
  options.steady_state = true;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_EQ(why.rfind("steady_state: ", 0), 0u) << why;
  options = DesignOptions{};
  options.stability_tolerance = 1.0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_EQ(why.rfind("stability_tolerance: ", 0), 0u) << why;
  EXPECT_THROW((void)Design(CrossCheckProblem(), options), std::invalid_argument);
}

// One backward step from P(N) = 0 gives K = 0: the horizon is reached, but the open loop
// (r(F_2) > 1 in both modes' mix) is not mean-square stable, so the design has not succeeded.
TEST(DesignTest, AFinishedDesignThatDoesNotStabilizeIsNotStabilizing) {
  DesignProblem problem = CrossCheckProblem();
  problem.terminal = ScaledIdentityTerminal(problem.system, 0.0);
  problem.weights = QuadraticWeights({Eigen::MatrixXd::Zero(3, 3), Eigen::MatrixXd::Zero(3, 3)},
                                     {Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Identity(1, 1)});
  problem.recursion.max_iterations = 1;
  problem.recursion.tolerance = 0.0;
  const DesignResult d = Design(problem);
  EXPECT_TRUE(d.K[0].isZero() && d.K[1].isZero());
  EXPECT_GE(d.closed_loop.mean_square.radius, 1.0);
  EXPECT_EQ(d.outcome.termination, Termination::kNotStabilizing);
  EXPECT_NE(d.outcome.message.find("r_sigma(T) = "), std::string::npos) << d.outcome.message;
  EXPECT_FALSE(d.succeeded());
}

// A unit eigenvalue no input reaches (F = diag(1, 0.5), B = e2) is named in the warnings.
TEST(DesignTest, WarnsOfEigenvaluesNoGainCanMove) {
  Eigen::MatrixXd F(2, 2), B(2, 1);
  F << 1.0, 0.0, 0.0, 0.5;
  B << 0.0, 1.0;
  const Eigen::MatrixXd one = Eigen::MatrixXd::Identity(1, 1);
  DesignProblem problem{JumpLinearSystem(MarkovChain(Eigen::MatrixXd::Identity(1, 1)), {F}, {B}),
                        QuadraticWeights({Eigen::MatrixXd::Identity(2, 2)}, {one}), {}, {}, std::nullopt};
  problem.terminal = ScaledIdentityTerminal(problem.system, 1.0);
  const DesignResult d = Design(problem);
  ASSERT_EQ(d.outcome.warnings.size(), 1u);
  EXPECT_EQ(d.outcome.warnings[0], "mode 1: eigenvalue 1 (|z| = 1) is uncontrollable (PBH); no gain can move it");
  EXPECT_FALSE(d.succeeded());
}

TEST(OutcomeTest, BriefReportSaysHowItEnded) {
  const Outcome outcome{Termination::kConverged, 12, "relative change 1e-14", {}};
  EXPECT_EQ(outcome.BriefReport(), "converged after 12 iterations: relative change 1e-14");
  EXPECT_EQ((Outcome{Termination::kDiverged, 3, "", {}}).BriefReport(), "diverged after 3 iterations");
}

}  // namespace
}  // namespace mjls::core
