// The private Newton–Kleinman solver (core/src/newton_kleinman.h): its
// symmetric-subspace Lyapunov solve against the public s·n² one, and its
// fixed-size instantiations against the dynamic one, on random problems and on
// a plant with an uncontrollable mode at z = 1 (the SRPAR model's structure).

#include "newton_kleinman.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mjls/core/riccati.h"
#include "mjls/core/stability.h"
#include "random_problems.h"
#include "test_utils.h"

namespace mjls::core::internal {
namespace {

using test::CompareMatrices;
using test::Tolerance;

constexpr double kRoundOff = 1e-11;  // relative to the largest entry

using Problem = test::RandomControlProblem;
using test::RandomProblem;

template <int N, int M>
CoupledRiccatiResult Solve(const Problem& p, const CoupledRiccatiOptions& options = {}) {
  return NewtonKleinman<N, M>(p.system, p.weights, options).Solve();
}

void ExpectSameResult(const CoupledRiccatiResult& fixed, const CoupledRiccatiResult& dynamic,
                      const std::string& where) {
  EXPECT_EQ(fixed.termination, dynamic.termination) << where;
  EXPECT_EQ(fixed.warmup_iterations, dynamic.warmup_iterations) << where;
  EXPECT_EQ(fixed.iterations, dynamic.iterations) << where;
  ASSERT_EQ(fixed.K.size(), dynamic.K.size()) << where;
  for (std::size_t i = 0; i < fixed.K.size(); ++i) {
    if (!fixed.P[i].allFinite() || !fixed.K[i].allFinite()) {  // a diverged warm-up: on both paths
      EXPECT_FALSE(dynamic.P[i].allFinite() && dynamic.K[i].allFinite()) << where;
      continue;
    }
    EXPECT_TRUE(CompareMatrices(fixed.K[i], dynamic.K[i], kRoundOff, Tolerance::kRelative)) << where << ", K " << i;
    EXPECT_TRUE(CompareMatrices(fixed.P[i], dynamic.P[i], kRoundOff, Tolerance::kRelative)) << where << ", P " << i;
  }
  if (std::isfinite(fixed.mss_radius)) EXPECT_NEAR(fixed.mss_radius, dynamic.mss_radius, kRoundOff) << where;
}

// The symmetric-subspace solve gives the s·n² Kronecker solve's X on random
// mean-square stable loops (r_σ(𝒯) = 0.9), fixed-size and dynamic.
template <int N>
void ExpectLyapunovMatchesKronecker(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 10; ++trial) {
    const int s = 1 + trial % 4;
    const Problem p = RandomProblem(s, n, 1, rng);
    std::vector<Eigen::MatrixXd> A, W;
    std::vector<Eigen::Matrix<double, N, N>> A_sized, W_sized, X;
    std::vector<Eigen::MatrixXd> F;
    for (int i = 0; i < s; ++i) F.push_back(p.system.F(i));
    const double radius = MeanSquareRadius(p.system.chain(), F);
    for (int i = 0; i < s; ++i) {
      A.push_back(p.system.F(i) * std::sqrt(0.9 / radius));
      W.push_back(p.weights.Q(i));
      A_sized.emplace_back(A.back());
      W_sized.emplace_back(W.back());
    }
    const CoupledLyapunovResult kronecker = SolveCoupledLyapunov(p.system.chain(), A, W);
    SymmetricCoupledLyapunov<N> lyapunov(p.system.chain(), n);
    lyapunov.Solve(A_sized, W_sized, &X);
    for (int i = 0; i < s; ++i)
      EXPECT_TRUE(CompareMatrices(Eigen::MatrixXd(X[i]), kronecker.X[i], kRoundOff, Tolerance::kRelative))
          << "n = " << n << ", trial " << trial << ", mode " << i;
  }
}

TEST(NewtonKleinmanTest, SymmetricLyapunovSolveMatchesTheKroneckerSolve) {
  ExpectLyapunovMatchesKronecker<3>(3, 1);
  ExpectLyapunovMatchesKronecker<4>(4, 2);
  for (int n : {1, 2, 5}) ExpectLyapunovMatchesKronecker<Eigen::Dynamic>(n, 3 + n);
}

template <int N>
void ExpectFixedMatchesDynamic(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  int converged = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Problem p = RandomProblem(1 + trial % 3, N, 1, rng);
    const CoupledRiccatiResult fixed = Solve<N, 1>(p);
    const CoupledRiccatiResult dynamic = Solve<Eigen::Dynamic, Eigen::Dynamic>(p);
    ExpectSameResult(fixed, dynamic, "n = " + std::to_string(N) + ", trial " + std::to_string(trial));
    converged += fixed.converged();
    if (fixed.converged()) EXPECT_LT(fixed.residual, 1e-12);
  }
  EXPECT_GE(converged, 5) << "n = " << N;  // the others are not stabilizable (both paths say so)
}

TEST(NewtonKleinmanTest, FixedSizesMatchDynamicSizeOnRandomProblems) {
  ExpectFixedMatchesDynamic<2>(11);
  ExpectFixedMatchesDynamic<3>(12);
  ExpectFixedMatchesDynamic<4>(13);
}

// The SRPAR model's structure: φ_l (state 3) at z = 1 with no input and no
// coupling to the rest, so no gain moves it and r_σ(𝒯) ≥ 1 for every gain.
// Both sizes report "not stabilizing" after the same warm-up, with the same gains.
TEST(NewtonKleinmanTest, MarginalModeAtOneIsNotStabilizableOnEitherPath) {
  const MarkovChain chain(Eigen::Matrix2d((Eigen::Matrix2d() << 0.6, 0.4, 0.4, 0.6).finished()));
  std::vector<Eigen::MatrixXd> F(2, Eigen::MatrixXd::Zero(4, 4)), B(2, Eigen::MatrixXd::Zero(4, 1));
  for (int i = 0; i < 2; ++i) {
    F[i] << 0.9 - 0.2 * i, -0.3, 0.0, 0.0,  //
        0.002, 1.0, 0.0, 0.0,               //
        0.0, 0.0, 1.0, 0.0,                 //
        0.0, -0.002, 0.0, 1.0;
    B[i] << 0.5 + i, 0.0, 0.0, 0.0;
  }
  const Eigen::MatrixXd Q = Eigen::Vector4d(1.0, 250.0, 1.0, 10.0).asDiagonal();
  const Problem p{JumpLinearSystem(chain, F, B), QuadraticWeights({Q, Q}, {Eigen::MatrixXd::Constant(1, 1, 0.5),
                                                                           Eigen::MatrixXd::Constant(1, 1, 0.5)})};
  CoupledRiccatiOptions options;
  options.max_warmup_iterations = 200;
  const CoupledRiccatiResult fixed = Solve<4, 1>(p, options);
  const CoupledRiccatiResult dynamic = Solve<Eigen::Dynamic, Eigen::Dynamic>(p, options);
  EXPECT_EQ(fixed.termination, Termination::kNotStabilizing);
  // 200 steps from P = Q, then 200 from P = c·I (the fall-back start); PBH names z = 1 in both modes.
  EXPECT_EQ(fixed.warmup_iterations, 400);
  EXPECT_NE(fixed.message.find("not stabilizable: eigenvalue 1 of F in mode 1, eigenvalue 1 of F in mode 2"),
            std::string::npos) << fixed.message;
  EXPECT_EQ(fixed.warm_start, "");
  EXPECT_FALSE(fixed.stabilizing);
  EXPECT_NEAR(fixed.mss_radius, 1.0, 1e-9);
  ExpectSameResult(fixed, dynamic, "marginal");
}

}  // namespace
}  // namespace mjls::core::internal
