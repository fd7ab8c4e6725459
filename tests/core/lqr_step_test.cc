// The private LQR-DMJLS step (core/src/lqr_step.h): its fixed-size
// instantiations give the same bits as the dynamic one, which is what lets
// SolveLqrRecursion dispatch small systems to them without changing a result.

#include "lqr_step.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "mjls/core/riccati.h"
#include "random_problems.h"
#include "test_utils.h"

namespace mjls::core::internal {
namespace {

using Problem = test::RandomControlProblem;

// Open-loop unstable random modes, Q ⪰ 0 with a zero direction, R ≻ 0.
Problem RandomProblem(int s, int n, int m, std::mt19937_64& rng) {
  return test::RandomProblem(s, n, m, rng, {1.3, true, 0.1});
}

// `steps` steps of LqrStep<N, M> from 1e10·I (the paper's terminal cost), as dynamic matrices.
template <int N, int M>
std::pair<std::vector<Eigen::MatrixXd>, std::vector<Eigen::MatrixXd>> Run(const Problem& p, int steps) {
  using Step = LqrStep<N, M>;
  const Step step(p.system, p.weights);
  auto P = ToSizedMatrices<typename Step::StateMatrix>(ScaledIdentityTerminal(p.system, 1e10));
  std::vector<typename Step::StateMatrix> P_new;
  std::vector<typename Step::GainMatrix> K;
  for (int k = 0; k < steps; ++k) {
    step(P, &K, &P_new);
    std::swap(P, P_new);
  }
  return {ToDynamicMatrices(K), ToDynamicMatrices(P)};
}

// `tolerance` relative to the largest entry; 0 asks for the same bits.
template <int N, int M>
void ExpectSameResults(std::uint64_t seed, double tolerance) {
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 12; ++trial) {
    const Problem p = RandomProblem(1 + trial % 3, N, M, rng);
    const auto fixed = Run<N, M>(p, 300);
    const auto dynamic = Run<Eigen::Dynamic, Eigen::Dynamic>(p, 300);
    for (int i = 0; i < p.system.num_modes(); ++i) {
      ASSERT_TRUE(fixed.first[i].allFinite());
      EXPECT_TRUE(test::CompareMatrices(fixed.first[i], dynamic.first[i], tolerance, test::Tolerance::kRelative))
          << "K, n = " << N << ", trial " << trial;
      EXPECT_TRUE(test::CompareMatrices(fixed.second[i], dynamic.second[i], tolerance, test::Tolerance::kRelative))
          << "P, n = " << N << ", trial " << trial;
    }
  }
}

TEST(LqrStepTest, FixedSizeGivesTheBitsOfDynamicSize) {
  ExpectSameResults<2, 1>(1, 0.0);
  ExpectSameResults<4, 1>(3, 0.0);
}

// Three states sum inner products in another order (lqr_step.h): round-off
// only, after 300 steps from 1e10·I.
TEST(LqrStepTest, ThreeStatesGiveDynamicSizeToRoundOff) { ExpectSameResults<3, 1>(5, 1e-12); }

// Every dispatched size is one of those checked above.
TEST(LqrStepTest, DispatchesOnlyTheCheckedSizes) {
  auto fixed = [](auto N, auto M) { return decltype(N)::value != Eigen::Dynamic && decltype(M)::value != Eigen::Dynamic; };
  for (int n = 1; n <= 6; ++n)
    for (int m = 1; m <= 2; ++m)
      EXPECT_EQ(DispatchOnSize(n, m, fixed), m == 1 && n >= 2 && n <= 4) << n << "x" << m;
}

// The first step by hand: Ψ = P(N) = I (one mode), then K = −S⁻¹BᵀF and the Joseph form.
TEST(LqrStepTest, OneStepByHand) {
  Eigen::Matrix2d F, Q, Psi = Eigen::Matrix2d::Identity();
  Eigen::Vector2d B(1.0, 2.0);
  F << 1.0, 0.5, 0.0, 2.0;
  Q << 1.0, 0.0, 0.0, 3.0;
  Eigen::Matrix<double, 1, 1> R;
  R << 0.5;
  Eigen::RowVector2d K;
  Eigen::Matrix2d P;
  LqrModeStep<2, 1>(F, B, Q, R, Psi, &K, &P);
  // S = 0.5 + 1 + 4 = 5.5, BᵀF = [1, 4.5].
  EXPECT_NEAR(K(0), -1.0 / 5.5, 1e-15);
  EXPECT_NEAR(K(1), -4.5 / 5.5, 1e-15);
  const Eigen::Matrix2d A = F + B * K;
  EXPECT_TRUE(test::CompareMatrices(P, A.transpose() * A + 0.5 * K.transpose() * K + Q, 1e-14));
}

}  // namespace
}  // namespace mjls::core::internal
