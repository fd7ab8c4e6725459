// The private backward-recursion driver (core/src/recursion_driver.h) decides
// divergence and convergence from sums of squares where the answer is certain
// and computes the exact measures (norms on dynamic views) only where they
// decide or are reported. These tests hold it to the driver it replaced, which
// takes every norm and finite check at every step: the same bits in every
// field, on random problems, at the tolerance and horizon limits, and on
// divergence (norm bound or non-finite) with the last change not yet computed.

#include "recursion_driver.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lqr_step.h"
#include "mjls/core/riccati.h"
#include "random_problems.h"
#include "test_utils.h"

namespace mjls::core::internal {
namespace {

// The exact-check driver: every norm and finite check at every step (the
// driver before the sum-of-squares checks, a89ca95, with the stopping rule of
// issue 23: the change of P decides, the change of K is only reported).
template <typename KMatrix, typename PMatrix, typename Step>
void ReferenceRecursion(const Step& step, std::vector<PMatrix> P, const RecursionOptions& options,
                        RecursionResult* result) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<KMatrix> K_prev, K;
  std::vector<PMatrix> P_new;
  result->termination = Termination::kMaxIterations;
  result->sequence.clear();
  result->cost_change = inf;
  result->gain_change = inf;
  for (int k = 0; k < options.max_iterations; ++k) {
    step(P, &K, &P_new);
    result->iterations = k + 1;
    bool finite = true;
    double largest = 0.0;
    for (std::size_t i = 0; i < P_new.size(); ++i) {
      finite = finite && P_new[i].allFinite() && K[i].allFinite();
      largest = std::max(largest, DynamicView(P_new[i]).norm());
    }
    if (!finite || largest > options.divergence_bound) {
      result->termination = Termination::kDiverged;
      result->message = !finite ? "non-finite cost matrix or gain at backward step " + std::to_string(k + 1)
                                : "cost matrix norm exceeded the divergence bound at backward step " +
                                      std::to_string(k + 1);
      if (finite) {
        result->cost_change = MaxRelativeChange(P, P_new, options.cost_floor);
        result->gain_change = K_prev.empty() ? 0.0 : MaxRelativeChange(K, K_prev);
        std::swap(P, P_new);
        std::swap(K_prev, K);
      } else {
        result->cost_change = result->gain_change = inf;
      }
      break;
    }
    if (options.keep_sequence) result->sequence.push_back(ToDynamicMatrices(K));
    result->cost_change = MaxRelativeChange(P, P_new, options.cost_floor);
    result->gain_change = K_prev.empty() ? 0.0 : MaxRelativeChange(K, K_prev);
    std::swap(P, P_new);
    std::swap(K_prev, K);
    if (options.tolerance > 0.0 && result->cost_change < options.tolerance) {
      result->termination = Termination::kConverged;
      break;
    }
  }
  if (result->termination == Termination::kMaxIterations && options.tolerance == 0.0) {
    result->termination = Termination::kHorizonReached;
    result->message = "finite-horizon design: all " + std::to_string(options.max_iterations) +
                      " steps taken (tolerance 0)";
  } else if (result->termination == Termination::kMaxIterations) {
    result->message = "cost did not converge within " + std::to_string(options.max_iterations) +
                      " steps (last relative change of P " + FormatNumber(result->cost_change, 3) + ")";
  } else if (result->termination == Termination::kConverged) {
    result->message = "cost converged after " + std::to_string(result->iterations) + " steps";
  }
  result->K = ToDynamicMatrices(K_prev);
  result->P = ToDynamicMatrices(P);
  result->residual = result->K.empty() ? inf : FixedPointResidual<KMatrix>(step, P, options.cost_floor);
  std::reverse(result->sequence.begin(), result->sequence.end());
}

using test::SameBits;

bool SameBits(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].rows() != b[i].rows() || a[i].cols() != b[i].cols() ||
        std::memcmp(a[i].data(), b[i].data(), sizeof(double) * a[i].size()) != 0)
      return false;
  return true;
}

// Both drivers on the step LqrStep<N, M> of `p`; every field the same bits.
template <int N, int M>
void ExpectSameAsReference(const test::RandomControlProblem& p, double terminal_scale, const RecursionOptions& options,
                           const std::string& label) {
  using Step = LqrStep<N, M>;
  const Step step(p.system, p.weights);
  const auto terminal = ToSizedMatrices<typename Step::StateMatrix>(ScaledIdentityTerminal(p.system, terminal_scale));
  RecursionResult fast, reference;
  RunBackwardRecursion<typename Step::GainMatrix>(step, terminal, options, &fast);
  ReferenceRecursion<typename Step::GainMatrix>(step, terminal, options, &reference);
  EXPECT_EQ(fast.termination, reference.termination) << label;
  EXPECT_EQ(fast.iterations, reference.iterations) << label;
  EXPECT_EQ(fast.message, reference.message) << label;
  EXPECT_TRUE(SameBits(fast.gain_change, reference.gain_change))
      << label << ": gain change " << fast.gain_change << " vs " << reference.gain_change;
  EXPECT_TRUE(SameBits(fast.cost_change, reference.cost_change))
      << label << ": cost change " << fast.cost_change << " vs " << reference.cost_change;
  EXPECT_TRUE(SameBits(fast.residual, reference.residual)) << label;
  EXPECT_TRUE(SameBits(fast.K, reference.K)) << label << ": K";
  EXPECT_TRUE(SameBits(fast.P, reference.P)) << label << ": P";
  ASSERT_EQ(fast.sequence.size(), reference.sequence.size()) << label;
  for (std::size_t k = 0; k < fast.sequence.size(); ++k)
    EXPECT_TRUE(SameBits(fast.sequence[k], reference.sequence[k])) << label << ": sequence " << k;
}

template <int N, int M>
void ExpectSameAsReferenceOnRandomProblems(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const int n = N == Eigen::Dynamic ? 5 : N, m = M == Eigen::Dynamic ? 2 : M;
  for (int trial = 0; trial < 6; ++trial) {
    const test::RandomControlProblem p =
        test::RandomProblem(1 + trial % 3, n, m, rng, {1.3, trial % 2 == 0, 0.1});
    for (double scale : {1.0, 1e10}) {
      const std::string where = "n = " + std::to_string(n) + ", trial " + std::to_string(trial) +
                                ", P(N) = " + std::to_string(scale) + " I";
      RecursionOptions options;  // tolerance 1e-13: converges
      ExpectSameAsReference<N, M>(p, scale, options, where + ", default");
      options.tolerance = 1e-6;
      options.keep_sequence = true;
      ExpectSameAsReference<N, M>(p, scale, options, where + ", tolerance 1e-6, sequence");
      options.keep_sequence = false;
      options.cost_floor = 1e3;  // an active floor (||P_i|| of order 1 from P(N) = I)
      ExpectSameAsReference<N, M>(p, scale, options, where + ", tolerance 1e-6, floor 1e3");
      options.cost_floor = 1e-300;
      options.tolerance = 1e-300;  // below the sums of squares' range: exact changes only
      options.max_iterations = 3000;
      ExpectSameAsReference<N, M>(p, scale, options, where + ", tolerance 1e-300");
      options.tolerance = 0.0;  // a finite horizon: the change of the last step is reported
      options.max_iterations = 57;
      ExpectSameAsReference<N, M>(p, scale, options, where + ", horizon 57");
      options.tolerance = 1e-13;  // stopped before convergence
      for (int steps : {1, 2, 3, 25}) {
        options.max_iterations = steps;
        ExpectSameAsReference<N, M>(p, scale, options, where + ", " + std::to_string(steps) + " steps");
      }
    }
  }
}

TEST(RecursionDriverTest, SameBitsAsTheExactChecksOnRandomProblems) {
  ExpectSameAsReferenceOnRandomProblems<2, 1>(11);
  ExpectSameAsReferenceOnRandomProblems<3, 1>(12);
  ExpectSameAsReferenceOnRandomProblems<4, 1>(13);
  ExpectSameAsReferenceOnRandomProblems<Eigen::Dynamic, Eigen::Dynamic>(14);
}

// An unstable mode that no input reaches, driving a controllable one: P grows
// 4× a step while the gains still change, so divergence comes with the last
// change decided without its exact value (proved above the tolerance, or a
// finite horizon), which is then reported as before.
TEST(RecursionDriverTest, SameBitsOnDivergence) {
  Eigen::MatrixXd F(2, 2), B(2, 1);
  F << 2.0, 0.0, 1.0, 0.5;
  B << 0.0, 1.0;
  const MarkovChain chain(Eigen::MatrixXd::Constant(2, 2, 0.5));
  const test::RandomControlProblem p{JumpLinearSystem(chain, {F, 1.1 * F}, {B, B}),
                                     QuadraticWeights(std::vector<Eigen::MatrixXd>(2, Eigen::MatrixXd::Identity(2, 2)),
                                                      std::vector<Eigen::MatrixXd>(2, Eigen::MatrixXd::Identity(1, 1)))};
  const double inf = std::numeric_limits<double>::infinity();
  for (double tolerance : {1e-13, 0.0}) {
    for (double bound : {10.0, 1e3, 1e6, 1e150, inf}) {
      for (int steps : {2, 3, 4, 5000}) {
        RecursionOptions options;
        options.tolerance = tolerance;
        options.divergence_bound = bound;
        options.max_iterations = steps;
        const std::string where = "tolerance " + std::to_string(tolerance) + ", bound " + std::to_string(bound) +
                                  ", " + std::to_string(steps) + " steps";
        ExpectSameAsReference<2, 1>(p, 1.0, options, where);
        ExpectSameAsReference<Eigen::Dynamic, Eigen::Dynamic>(p, 1.0, options, where + ", dynamic");
      }
    }
  }
  // The cases above do reach both kinds of divergence.
  RecursionOptions options;
  options.tolerance = 0.0;
  options.max_iterations = 5000;
  options.divergence_bound = inf;
  const RecursionResult overflow = SolveLqrRecursion(p.system, p.weights, ScaledIdentityTerminal(p.system, 1.0), options);
  EXPECT_EQ(overflow.message.rfind("non-finite", 0), 0u) << overflow.message;
  options.divergence_bound = 1e6;
  const RecursionResult bounded = SolveLqrRecursion(p.system, p.weights, ScaledIdentityTerminal(p.system, 1.0), options);
  EXPECT_EQ(bounded.message.rfind("cost matrix norm exceeded", 0), 0u) << bounded.message;
  EXPECT_GT(bounded.gain_change, 0.0);
}

}  // namespace
}  // namespace mjls::core::internal
