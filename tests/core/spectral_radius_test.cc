// SpectralRadiusSolver (mjls/core/spectral_radius.h) must give the same bits
// as Eigen's EigenSolver(A, false).eigenvalues().cwiseAbs().maxCoeff(): the
// radii path's results (histograms, worst radii, per-test radii) then do not
// move at all. The SRPAR operators are checked in tests/hri/robustness_test.
#define EIGEN_RUNTIME_NO_MALLOC
#include "mjls/core/spectral_radius.h"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "mjls/core/stability.h"
#include "test_utils.h"

namespace mjls::core {
namespace {

template <int N>
double EigenRadius(const Eigen::Matrix<double, N, N>& A) {
  Eigen::EigenSolver<Eigen::Matrix<double, N, N>> eig(A, false);
  if (eig.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return eig.eigenvalues().cwiseAbs().maxCoeff();
}

using test::SameBits;

// Families where the QR iteration takes different routes: dense Gaussian,
// nonnegative (a Perron root, as 𝒯), a Jordan block at 1 (defective: its
// computed eigenvalues are 1 ± ε^(1/n), so any change of arithmetic shows),
// clustered triple eigenvalues, sparse (exact zeros on the subdiagonal), and
// graded (entries from 1e−n/2 to 1e+n/2, many deflations by the relative test).
template <int N>
Eigen::Matrix<double, N, N> RandomMatrix(int n, int family, std::mt19937_64* rng) {
  using Mat = Eigen::Matrix<double, N, N>;
  std::normal_distribution<double> g(0.0, 1.0);
  Mat A(n, n);
  for (Eigen::Index k = 0; k < A.size(); ++k) A(k) = g(*rng);
  Mat S = A;
  for (Eigen::Index k = 0; k < S.size(); ++k) S(k) = g(*rng);
  Mat J = Mat::Zero(n, n);
  switch (family) {
    case 1:
      return A.cwiseAbs();
    case 2:
      for (int i = 0; i < n; ++i) {
        J(i, i) = 1.0;
        if (i + 1 < n) J(i, i + 1) = 1.0;
      }
      return S * J * S.inverse();
    case 3:
      for (int i = 0; i < n; ++i) J(i, i) = 0.5 * (i % 3);
      return S * J * S.inverse();
    case 4:
      for (Eigen::Index k = 0; k < A.size(); ++k)
        if ((*rng)() % 3 != 0) A(k) = 0.0;
      return A;
    case 5:
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) A(i, j) *= std::pow(10.0, 0.5 * (i - j));
      return A;
    default:
      return A;
  }
}

constexpr int kFamilies = 6;

template <int N>
void ExpectEigenSolversBits(int n, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  SpectralRadiusSolver<N> solver;
  int compared = 0;
  for (int k = 0; k < count; ++k) {
    const Eigen::Matrix<double, N, N> A = RandomMatrix<N>(n, k % kFamilies, &rng);
    const double expected = EigenRadius<N>(A);
    const double r = solver.Compute(A);
    ASSERT_TRUE(SameBits(r, expected) || (std::isnan(r) && std::isnan(expected)))
        << "n = " << n << ", family " << k % kFamilies << ", matrix " << k << ": " << r << " vs EigenSolver's "
        << expected << "\n" << A;
    ++compared;
  }
  EXPECT_EQ(compared, count);
}

TEST(SpectralRadiusSolverTest, SameBitsAsEigenSolverForFixedSizes) {
  ExpectEigenSolversBits<20>(20, 3000, 1);  // the SRPAR operator's size (s = 2, n = 4)
  ExpectEigenSolversBits<10>(10, 3000, 2);
  ExpectEigenSolversBits<4>(4, 6000, 3);    // the SRPAR per-mode loops
  ExpectEigenSolversBits<3>(3, 3000, 4);
  ExpectEigenSolversBits<2>(2, 1000, 5);
  ExpectEigenSolversBits<1>(1, 100, 6);
}

TEST(SpectralRadiusSolverTest, SameBitsAsEigenSolverForDynamicSizes) {
  for (int n : {1, 2, 3, 5, 8, 13, 20, 30, 42}) ExpectEigenSolversBits<Eigen::Dynamic>(n, n <= 20 ? 600 : 120, 10 + n);
}

// Limit cases: zero, a scaled identity, a nilpotent shift, a rotation (one
// complex pair), a 2×2 block with a huge off-diagonal ratio, and a matrix
// with entries near the underflow threshold.
TEST(SpectralRadiusSolverTest, KnownRadii) {
  SpectralRadiusSolver<Eigen::Dynamic> solver;
  EXPECT_EQ(solver.Compute(Eigen::MatrixXd::Zero(5, 5)), 0.0);
  EXPECT_EQ(solver.Compute(0.75 * Eigen::MatrixXd::Identity(6, 6)), 0.75);
  Eigen::MatrixXd shift = Eigen::MatrixXd::Zero(7, 7);
  for (int i = 0; i + 1 < 7; ++i) shift(i, i + 1) = 1.0;
  EXPECT_EQ(solver.Compute(shift), 0.0);
  Eigen::MatrixXd rotation(2, 2);
  rotation << std::cos(0.3), -std::sin(0.3), std::sin(0.3), std::cos(0.3);
  EXPECT_NEAR(solver.Compute(2.0 * rotation), 2.0, 1e-15);
  Eigen::MatrixXd skewed(2, 2);
  skewed << 0.0, 1e8, -1e-8, 0.0;  // eigenvalues ±i
  EXPECT_NEAR(solver.Compute(skewed), 1.0, 1e-15);
  const Eigen::MatrixXd tiny = 1e-300 * shift + 1e-300 * Eigen::MatrixXd::Identity(7, 7);
  EXPECT_TRUE(SameBits(solver.Compute(tiny), EigenRadius<Eigen::Dynamic>(tiny)));
  EXPECT_EQ(SpectralRadius(0.5 * Eigen::MatrixXd::Identity(3, 3)), 0.5);
}

// The fixed-size solver is the radii path's inner loop: no heap allocation.
TEST(SpectralRadiusSolverTest, FixedSizeDoesNotAllocate) {
  std::mt19937_64 rng(5);
  SpectralRadiusSolver<20> solver;
  double sink = 0.0;
  for (int k = 0; k < 60; ++k) {
    const Eigen::Matrix<double, 20, 20> A = RandomMatrix<20>(20, k % kFamilies, &rng);
    Eigen::internal::set_is_malloc_allowed(false);
    sink += solver.Compute(A);
    Eigen::internal::set_is_malloc_allowed(true);
  }
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace mjls::core
