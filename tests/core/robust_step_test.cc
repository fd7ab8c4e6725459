// The private RR-DMJLS step (core/src/robust_step.h): the block elimination,
// in fixed-size and dynamic storage, gives the gains, the closed loop, the
// next cost and the condition estimate of the dense solve of the block matrix
// of DESIGN.md, to round-off; and whole recursions agree with a recursion
// driven by the dense step.

#include "robust_step.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cross_check_problem.h"
#include "mjls/core/robust_regulator.h"
#include "test_utils.h"

namespace mjls::core::internal {
namespace {

using test::CompareMatrices;
using test::Tolerance;

// One step of the elimination against the dense LU solve in long double,
// relative to the largest entry of each matrix. The worst case is L = T⁻¹A
// with μ = 1e2 and Ψ ~ 1e10 (T = I + W_tΨ ~ 1e8 of condition ~1e3): ~4e-12.
// (The dense solve in double is no better a reference: there it is off by ~1e-8.)
constexpr double kStepTolerance = 1e-11;
// The condition estimate takes the same discrete decisions (signs, an argmax)
// on both solves, and is then the same number up to the accuracy of the
// solves of an ill-scaled M (~1e-5 relative for Ψ ~ 1e10 against μ⁻¹ = 10);
// it is reported to three digits.
constexpr double kRcondTolerance = 1e-4;
// Whole recursions of 300 steps against the dense step in double (what
// SolveRobustRecursion did before), errors of each step carried along.
constexpr double kRecursionTolerance = 1e-10;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Sizes {
  int s, n, m, q, l;
};

struct Problem {
  JumpLinearSystem system;
  QuadraticWeights weights;
};

// Open-loop unstable random modes with uncertainty of the given sizes (H = 0
// in mode 2 when `zero_H_in_second_mode`: that mode drops its rows).
Problem RandomProblem(const Sizes& z, bool zero_H_in_second_mode, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random = [&](int r, int c) { return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return u(rng); })); };
  Eigen::MatrixXd P = random(z.s, z.s).cwiseAbs() + Eigen::MatrixXd::Constant(z.s, z.s, 0.05);
  for (int i = 0; i < z.s; ++i) P.row(i) /= P.row(i).sum();
  std::vector<Eigen::MatrixXd> F, B, Q, R;
  std::vector<ModeUncertainty> unc;
  for (int i = 0; i < z.s; ++i) {
    F.push_back(1.2 * random(z.n, z.n));
    B.push_back(random(z.n, z.m));
    const Eigen::MatrixXd q = random(z.n, z.n);
    Q.push_back(q * q.transpose() + 0.1 * Eigen::MatrixXd::Identity(z.n, z.n));
    const Eigen::MatrixXd r = random(z.m, z.m);
    R.push_back(r * r.transpose() + 0.1 * Eigen::MatrixXd::Identity(z.m, z.m));
    const bool zero = zero_H_in_second_mode && i == 1;
    unc.push_back({zero ? Eigen::MatrixXd::Zero(z.n, z.q) : Eigen::MatrixXd(0.3 * random(z.n, z.q)),
                   0.3 * random(z.l, z.n), 0.3 * random(z.l, z.m)});
  }
  return {JumpLinearSystem(MarkovChain(P), F, B, unc), QuadraticWeights(Q, R)};
}

// A random symmetric positive definite Ψ with norm about `scale`.
Eigen::MatrixXd RandomPsi(int n, double scale, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
  return scale * (a * a.transpose() + 0.2 * Eigen::MatrixXd::Identity(n, n));
}

RobustOptions WithMu(double mu) {
  RobustOptions options;
  options.mu = mu;
  options.alpha = 0.5;
  return options;
}

// RobustModeStep<N, M, L> on mode i against DenseRobustModeStep<long double>.
template <int N, int M, int L>
void ExpectStepMatchesDense(const Problem& p, const RobustOptions& options, int i, const Eigen::MatrixXd& Psi,
                            const std::string& label) {
  const RobustModeBlocks blocks = MakeRobustModeBlocks(p.system, p.weights, options, i);
  Eigen::MatrixXd K_ref, L_ref, P_ref;
  const double rcond_ref = DenseRobustModeStep<long double>(blocks, Psi, &K_ref, &L_ref, &P_ref);

  const RobustModeData<N, M, L> data(blocks, p.weights.Q(i), p.weights.R(i));
  const typename RobustMatrices<N, M, L>::State Psi_sized = Psi;
  typename RobustMatrices<N, M, L>::Gain K;
  typename RobustMatrices<N, M, L>::State L_cl, P;
  const double rcond = RobustModeStep<N, M, L>(data, Psi_sized, &K, &L_cl, &P);
  EXPECT_TRUE(CompareMatrices(K, K_ref, kStepTolerance, Tolerance::kRelative)) << "K, " << label;
  EXPECT_TRUE(CompareMatrices(L_cl, L_ref, kStepTolerance, Tolerance::kRelative)) << "L, " << label;
  EXPECT_TRUE(CompareMatrices(P, P_ref, kStepTolerance, Tolerance::kRelative)) << "P, " << label;
  EXPECT_NEAR(rcond, rcond_ref, kRcondTolerance * rcond_ref) << "rcond, " << label;
}

// Random problems of one size, each mode, several Ψ scales (1e10 is the
// paper's P(N)) and μ from small to the exact limit, on the (N, M, L) path and
// on the dynamic path.
template <int N, int M, int L>
void ExpectSizeMatchesDense(const Sizes& z, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 6; ++trial) {
    const Problem p = RandomProblem(z, false, rng);
    for (const double mu : {1e-1, 1e2, 1e6, 1e12, kInf}) {
      // μ = ∞ makes E_F + E_B K = 0 a hard constraint: solvable for l ≤ m.
      if (std::isinf(mu) && z.l > z.m) continue;
      for (const double scale : {1e-2, 1.0, 1e10}) {
        const Eigen::MatrixXd Psi = RandomPsi(z.n, scale, rng);
        for (int i = 0; i < z.s; ++i) {
          const std::string label = "n = " + std::to_string(z.n) + ", m = " + std::to_string(z.m) +
                                    ", l = " + std::to_string(z.l) + ", trial " + std::to_string(trial) +
                                    ", mu = " + std::to_string(mu) + ", |Psi| ~ " + std::to_string(scale) +
                                    ", mode " + std::to_string(i);
          ExpectStepMatchesDense<N, M, L>(p, WithMu(mu), i, Psi, label + " (sized)");
          ExpectStepMatchesDense<Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>(p, WithMu(mu), i, Psi,
                                                                                 label + " (dynamic)");
        }
      }
    }
  }
}

TEST(RobustStepTest, FixedSizeStepMatchesDenseSolve) {
  ExpectSizeMatchesDense<3, 1, 1>({2, 3, 1, 1, 1}, 1);
  ExpectSizeMatchesDense<4, 1, 1>({2, 4, 1, 2, 1}, 2);
  ExpectSizeMatchesDense<4, 1, 1>({3, 4, 1, 1, 1}, 3);
}

TEST(RobustStepTest, DynamicStepMatchesDenseSolve) {
  constexpr int kD = Eigen::Dynamic;
  ExpectSizeMatchesDense<kD, kD, kD>({2, 2, 1, 1, 1}, 4);
  ExpectSizeMatchesDense<kD, kD, kD>({2, 5, 1, 2, 2}, 5);
  ExpectSizeMatchesDense<kD, kD, kD>({2, 4, 2, 1, 1}, 6);
  ExpectSizeMatchesDense<kD, kD, kD>({3, 6, 3, 3, 2}, 7);
  ExpectSizeMatchesDense<kD, kD, kD>({2, 3, 2, 2, 3}, 8);
}

// H = 0 drops the uncertainty rows (l = 0): the fixed-size (N, 1, 0) path.
TEST(RobustStepTest, NoUncertaintyRowsMatchesDenseSolve) {
  std::mt19937_64 rng(9);
  for (const int n : {3, 4}) {
    Problem p = RandomProblem({2, n, 1, 1, 1}, true, rng);
    for (const double mu : {1e2, 1e12, kInf}) {
      const Eigen::MatrixXd Psi = RandomPsi(n, 1.0, rng);
      ASSERT_EQ(RobustRows(MakeRobustModeBlocks(p.system, p.weights, WithMu(mu), 1)), 0);
      const std::string label = "H = 0, n = " + std::to_string(n) + ", mu = " + std::to_string(mu);
      if (n == 3) ExpectStepMatchesDense<3, 1, 0>(p, WithMu(mu), 1, Psi, label);
      if (n == 4) ExpectStepMatchesDense<4, 1, 0>(p, WithMu(mu), 1, Psi, label);
      ExpectStepMatchesDense<Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>(p, WithMu(mu), 1, Psi, label);
    }
  }
}

// A recursion driven by the dense step, as SolveRobustRecursion did before
// the elimination.
RobustResult DenseRecursion(const Problem& p, const std::vector<Eigen::MatrixXd>& terminal,
                            const RobustOptions& options) {
  const int s = p.system.num_modes();
  std::vector<RobustModeBlocks> blocks;
  for (int i = 0; i < s; ++i) blocks.push_back(MakeRobustModeBlocks(p.system, p.weights, options, i));
  std::vector<Eigen::MatrixXd> L_latest(s), L_previous(s);
  RobustResult result;
  const BackwardStep step = [&](const std::vector<Eigen::MatrixXd>& P_next, std::vector<Eigen::MatrixXd>* K,
                                std::vector<Eigen::MatrixXd>* P) {
    K->resize(s);
    P->resize(s);
    std::swap(L_previous, L_latest);
    for (int i = 0; i < s; ++i) {
      const double rcond =
          DenseRobustModeStep(blocks[i], CoupledCost(p.system.chain(), P_next, i), &(*K)[i], &L_latest[i], &(*P)[i]);
      result.min_rcond = std::min(result.min_rcond, rcond);
    }
  };
  RunBackwardRecursion(step, terminal, options.recursion, &result);
  result.L = L_previous;
  return result;
}

void ExpectRecursionMatchesDense(const Problem& p, const RobustOptions& options, const std::string& label) {
  const auto terminal = ScaledIdentityTerminal(p.system, 1e10);
  const RobustResult ref = DenseRecursion(p, terminal, options);
  const RobustResult r = SolveRobustRecursion(p.system, p.weights, terminal, options);
  ASSERT_EQ(r.termination, ref.termination) << label;
  ASSERT_EQ(r.iterations, ref.iterations) << label;
  for (int i = 0; i < p.system.num_modes(); ++i) {
    EXPECT_TRUE(CompareMatrices(r.K[i], ref.K[i], kRecursionTolerance, Tolerance::kRelative)) << "K, " << label;
    EXPECT_TRUE(CompareMatrices(r.L[i], ref.L[i], kRecursionTolerance, Tolerance::kRelative)) << "L, " << label;
    EXPECT_TRUE(CompareMatrices(r.P[i], ref.P[i], kRecursionTolerance, Tolerance::kRelative)) << "P, " << label;
  }
  EXPECT_NEAR(r.min_rcond, ref.min_rcond, kRcondTolerance * ref.min_rcond) << label;
}

RobustOptions Horizon(double mu, int steps) {
  RobustOptions options = WithMu(mu);
  options.recursion.max_iterations = steps;
  options.recursion.tolerance = 0.0;
  return options;
}

// The cross-check case of DESIGN.md (fixed size 3, 1, 1) from P(N) = 1e10 I.
TEST(RobustStepTest, CrossCheckRecursionMatchesDense) {
  const Problem p{test::CrossCheckSystem(), test::CrossCheckWeights()};
  for (const double mu : {1e2, 1e4, 1e12, kInf})
    ExpectRecursionMatchesDense(p, Horizon(mu, 300), "cross-check, mu = " + std::to_string(mu));
}

// Random stabilizable problems on both paths; mode 2 without rows makes the
// modes differ in l, which only the dynamic path takes.
TEST(RobustStepTest, RandomRecursionsMatchDense) {
  std::mt19937_64 rng(21);
  const std::vector<std::pair<Sizes, bool>> cases = {
      {{2, 3, 1, 1, 1}, false}, {{2, 4, 1, 1, 1}, false}, {{2, 4, 1, 1, 1}, true},
      {{2, 2, 1, 1, 1}, false}, {{3, 5, 2, 2, 2}, false}, {{2, 4, 1, 2, 1}, true}};
  int compared = 0;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    for (int trial = 0; trial < 4; ++trial) {
      const Problem p = RandomProblem(cases[c].first, cases[c].second, rng);
      const RobustOptions options = Horizon(1e3, 300);
      // Where P grows without bound the two solves part at round-off relative
      // to a growing P: compare where the recursion settles.
      const RobustResult r = SolveRobustRecursion(p.system, p.weights, ScaledIdentityTerminal(p.system, 1e10), options);
      if (r.P[0].norm() > 1e6) continue;
      ++compared;
      ExpectRecursionMatchesDense(p, options, "case " + std::to_string(c) + ", trial " + std::to_string(trial));
    }
  }
  EXPECT_GE(compared, 12);
}

// Every fixed-size path the regulator takes is one of those checked above.
TEST(RobustStepTest, DispatchesOnlyTheCheckedSizes) {
  auto fixed = [](auto N, auto M, auto L) {
    return decltype(N)::value != Eigen::Dynamic && decltype(M)::value != Eigen::Dynamic &&
           decltype(L)::value != Eigen::Dynamic;
  };
  for (int n = 1; n <= 6; ++n)
    for (int m = 1; m <= 2; ++m)
      for (int l = -1; l <= 2; ++l)
        EXPECT_EQ(DispatchRobustOnSize(n, m, l, fixed), m == 1 && (n == 3 || n == 4) && (l == 0 || l == 1))
            << n << "x" << m << ", l = " << l;
}

}  // namespace
}  // namespace mjls::core::internal
