// Monte Carlo check of the mean-square radius: the growth rate of E||x_k||²
// along simulated trajectories approaches r_σ(𝒯), for a stable (r = 0.8) and an
// unstable (r = 1.1) loop, with a window that excludes 𝒯's next eigenvalue; and
// near the boundary (r = 0.97, 1.03) on three modes with a non-reversible chain,
// where a transposed chain gives a radius outside the window. Slow (label `slow`).

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "mjls/core/stability.h"

namespace mjls::core {
namespace {

// Estimates (E||x_k2||² / E||x_k1||²)^(1/(k2−k1)) from `runs` trajectories.
double MonteCarloGrowth(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A, int runs, int k1, int k2,
                        std::mt19937_64& rng) {
  const int s = chain.num_modes();
  const Eigen::Index n = A[0].rows();
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal;
  double m1 = 0.0, m2 = 0.0;
  for (int run = 0; run < runs; ++run) {
    Eigen::VectorXd x(n);
    for (Eigen::Index r = 0; r < n; ++r) x(r) = normal(rng);
    int mode = static_cast<int>(uniform(rng) * s) % s;
    for (int k = 0; k < k2; ++k) {
      if (k == k1) m1 += x.squaredNorm();
      x = A[mode] * x;
      const double draw = uniform(rng);
      double cumulative = 0.0;
      int next = s - 1;
      for (int j = 0; j < s; ++j) {
        cumulative += chain.p(mode, j);
        if (draw < cumulative) {
          next = j;
          break;
        }
      }
      mode = next;
    }
    m2 += x.squaredNorm();
  }
  return std::pow(m2 / m1, 1.0 / (k2 - k1));
}

TEST(StabilityMonteCarloTest, GrowthRateMatchesMeanSquareRadius) {
  Eigen::MatrixXd P(2, 2);
  P << 0.7, 0.3, 0.4, 0.6;
  const MarkovChain chain(P);
  Eigen::MatrixXd A1(2, 2), A2(2, 2);
  // Chosen so that 𝒯's next eigenvalue is well below r_σ (0.43 r_σ); with the
  // previous pair it was 0.98 r_σ, inside the window (issue 29).
  A1 << 0.9, 0.5, 0.0, 0.3;
  A2 << 0.2, 0.0, 0.6, 0.8;
  const double base = MeanSquareRadius(chain, {A1, A2});
  std::mt19937_64 rng(12345);
  // A stable and an unstable case: r_σ(𝒯) scales with the square of a common factor.
  for (const double target : {0.8, 1.1}) {
    const double scale = std::sqrt(target / base);
    const std::vector<Eigen::MatrixXd> A = {scale * A1, scale * A2};
    const double radius = MeanSquareRadius(chain, A);
    ASSERT_NEAR(radius, target, 1e-12);
    // The window must tell r_σ from the next eigenvalue of 𝒯, or a solver that
    // returned that one would pass.
    Eigen::VectorXd moduli = Eigen::EigenSolver<Eigen::MatrixXd>(SecondMomentOperator(chain, A), false)
                                 .eigenvalues()
                                 .cwiseAbs();
    std::sort(moduli.data(), moduli.data() + moduli.size(), std::greater<double>());
    const double second = moduli(1) < moduli(0) * (1 - 1e-9) ? moduli(1) : moduli(2);  // a pair counts once
    ASSERT_LT(second, 0.9 * radius) << "target " << target;
    const double growth = MonteCarloGrowth(chain, A, 200000, 20, 40, rng);
    EXPECT_NEAR(growth, radius, 0.02 * radius) << "target " << target;
    EXPECT_EQ(growth < 1.0, target < 1.0) << "target " << target;  // the verdict the simulation shows
  }
}

// The radius with the chain read the wrong way round: block (j, i) = p_ji (A_i ⊗ A_i).
double TransposedChainRadius(const Eigen::MatrixXd& P, const std::vector<Eigen::MatrixXd>& A) {
  const int s = static_cast<int>(A.size());
  const Eigen::Index n = A[0].rows(), n2 = n * n;
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(s * n2, s * n2);
  for (int i = 0; i < s; ++i) {
    Eigen::MatrixXd kron(n2, n2);
    for (Eigen::Index r = 0; r < n; ++r)
      for (Eigen::Index c = 0; c < n; ++c) kron.block(r * n, c * n, n, n) = A[i](r, c) * A[i];
    for (int j = 0; j < s; ++j) T.block(j * n2, i * n2, n2, n2) = P(j, i) * kron;
  }
  return T.eigenvalues().cwiseAbs().maxCoeff();
}

// Three modes, a cyclic chain (1 → 2 → 3 → 1 mostly: not reversible, so P and Pᵀ
// give different operators), scaled to r_σ = 0.97 and 1.03: the window of ±2 % decides
// both verdicts, excludes the next eigenvalue and the transposed chain's radius.
TEST(StabilityMonteCarloTest, NearTheBoundaryOnThreeModesWithANonReversibleChain) {
  Eigen::MatrixXd P(3, 3);
  P << 0.1, 0.8, 0.1, 0.1, 0.1, 0.8, 0.8, 0.1, 0.1;
  const MarkovChain chain(P);
  Eigen::MatrixXd A1(2, 2), A2(2, 2), A3(2, 2);
  A1 << 1.2, 0.4, 0.0, 0.1;
  A2 << 0.1, 0.0, 0.9, 0.5;
  A3 << 0.3, -0.6, 0.2, 0.7;
  const double base = MeanSquareRadius(chain, {A1, A2, A3});
  std::mt19937_64 rng(2029);
  for (const double target : {0.97, 1.03}) {
    const double scale = std::sqrt(target / base);
    const std::vector<Eigen::MatrixXd> A = {scale * A1, scale * A2, scale * A3};
    const double radius = MeanSquareRadius(chain, A);
    ASSERT_NEAR(radius, target, 1e-12);
    Eigen::VectorXd moduli = Eigen::EigenSolver<Eigen::MatrixXd>(SecondMomentOperator(chain, A), false)
                                 .eigenvalues()
                                 .cwiseAbs();
    std::sort(moduli.data(), moduli.data() + moduli.size(), std::greater<double>());
    const double second = moduli(1) < moduli(0) * (1 - 1e-9) ? moduli(1) : moduli(2);
    ASSERT_LT(second, 0.9 * radius) << "target " << target;
    ASSERT_GT(std::abs(TransposedChainRadius(P, A) - radius), 0.05 * radius) << "target " << target;
    const double growth = MonteCarloGrowth(chain, A, 200000, 20, 40, rng);
    EXPECT_NEAR(growth, radius, 0.02 * radius) << "target " << target;
    EXPECT_EQ(growth < 1.0, target < 1.0) << "target " << target;
  }
}

}  // namespace
}  // namespace mjls::core
