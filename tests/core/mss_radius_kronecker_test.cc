// core::MeanSquareRadius against the second-moment operator built here from its
// definition, on chains and sizes where a mistake shows: three and four modes,
// chains that are not reversible (so that P and Pᵀ give different radii: with
// one or two modes, or a symmetric P, a transposed chain goes unnoticed),
// stable and unstable loops, and loops near r = 1.
//
// Costa, Fragoso & Marques (2005), Prop. 3.6: x_{k+1} = A_θk x_k is
// mean-square stable iff r_σ(𝒯) < 1, where 𝒯 maps the second moments
// Q_j(k+1) = Σ_i p_ij A_i Q_i(k) A_iᵀ; on vec(Q): block (j, i) = p_ij (A_i ⊗ A_i).

#include "mjls/core/stability.h"

#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace mjls::core {
namespace {

// r_σ of the s·n² × s·n² operator, from its definition (dense eigenvalues).
double KroneckerRadius(const Eigen::MatrixXd& P, const std::vector<Eigen::MatrixXd>& A) {
  const Eigen::Index s = P.rows(), n = A[0].rows(), m = n * n;
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(s * m, s * m);
  for (Eigen::Index i = 0; i < s; ++i) {
    Eigen::MatrixXd kron(m, m);
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = 0; b < n; ++b) kron.block(a * n, b * n, n, n) = A[i](a, b) * A[i];
    for (Eigen::Index j = 0; j < s; ++j) T.block(j * m, i * m, m, m) = P(i, j) * kron;
  }
  return Eigen::EigenSolver<Eigen::MatrixXd>(T, false).eigenvalues().cwiseAbs().maxCoeff();
}

// A row-stochastic s × s matrix far from symmetric: a strong cycle 1 → 2 → … → s → 1.
Eigen::MatrixXd CyclicChain(int s, std::mt19937_64* g) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd P(s, s);
  for (int i = 0; i < s; ++i) {
    for (int j = 0; j < s; ++j) P(i, j) = 0.05 + 0.1 * u(*g);
    P(i, (i + 1) % s) += 2.0;
    P.row(i) /= P.row(i).sum();
  }
  return P;
}

TEST(MeanSquareRadiusKronecker, AgreesWithTheOperatorsDefinitionAndSeesATransposedChain) {
  std::mt19937_64 g(20261223);
  std::normal_distribution<double> normal(0.0, 1.0);
  int discriminating = 0, stable = 0, unstable = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int s = 3 + trial % 2, n = 2 + trial % 3;
    const Eigen::MatrixXd P = CyclicChain(s, &g);
    std::vector<Eigen::MatrixXd> A(s);
    // Mode matrices of different sizes and directions; the scale sweeps r through 1.
    const double scale = 0.5 + 0.1 * (trial % 12);
    for (auto& Ai : A) {
      Ai = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(g); });
      Ai *= scale / std::sqrt(static_cast<double>(n));
    }
    const double expected = KroneckerRadius(P, A);
    const double radius = MeanSquareRadius(MarkovChain(P), A);
    EXPECT_NEAR(radius, expected, 1e-11 * std::max(1.0, expected)) << "trial " << trial;
    (expected < 1 ? stable : unstable) += 1;
    const double transposed = KroneckerRadius(MarkovChain(P).transition().transpose().eval(), A);
    // Pᵀ is not stochastic in general; the point is only that the radius depends on which way P is read.
    if (std::abs(transposed - expected) > 1e-3 * expected) ++discriminating;
  }
  EXPECT_GE(stable, 6);
  EXPECT_GE(unstable, 6);
  EXPECT_GE(discriminating, 20);  // the cases would catch a chain read the wrong way round
}

// Near the boundary both sides agree on the verdict, which Assess takes from the radius.
TEST(MeanSquareRadiusKronecker, VerdictsNearOneFollowTheRadius) {
  Eigen::MatrixXd P(3, 3);
  P << 0.1, 0.8, 0.1, 0.05, 0.15, 0.8, 0.7, 0.1, 0.2;
  std::vector<Eigen::MatrixXd> A = {(Eigen::Matrix2d() << 0.9, 0.5, -0.2, 0.7).finished(),
                                    (Eigen::Matrix2d() << 0.3, -0.9, 0.6, 0.8).finished(),
                                    (Eigen::Matrix2d() << 1.1, 0.0, 0.4, -0.5).finished()};
  const double r0 = KroneckerRadius(P, A);
  for (const double target : {0.999, 1.001}) {
    // r_σ(𝒯) scales with the square of a common factor of the A_i.
    std::vector<Eigen::MatrixXd> scaled = A;
    for (auto& Ai : scaled) Ai *= std::sqrt(target / r0);
    const double expected = KroneckerRadius(P, scaled);
    ASSERT_NEAR(expected, target, 1e-12);
    const StabilityVerdict v = Assess(MarkovChain(P), scaled, StabilityCriterion::kMeanSquare);
    EXPECT_NEAR(v.radius, expected, 1e-12);
    EXPECT_EQ(v.stable, target < 1.0) << target;
  }
}

}  // namespace
}  // namespace mjls::core
