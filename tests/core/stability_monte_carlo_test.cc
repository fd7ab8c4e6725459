// Monte Carlo check of the mean-square radius: the growth rate of E||x_k||²
// along simulated trajectories approaches r_σ(𝒯). Slow (label `slow`).

#include <cmath>
#include <random>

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
  A1 << 0.9, 0.4, -0.2, 0.6;
  A2 << 0.3, -0.8, 0.7, 0.95;
  std::mt19937_64 rng(12345);
  // Scale the pair to a stable and an unstable case.
  for (double scale : {0.9, 1.15}) {
    const std::vector<Eigen::MatrixXd> A = {scale * A1, scale * A2};
    const double radius = MeanSquareRadius(chain, A);
    const double growth = MonteCarloGrowth(chain, A, 200000, 20, 40, rng);
    EXPECT_NEAR(growth, radius, 0.02 * radius) << "scale " << scale;
  }
}

}  // namespace
}  // namespace mjls::core
