// RowFamilyKernel must give the eigenvalue path's verdicts on families of loops
// that share all rows but the last, including members within 1e-6…1e-10 of the
// boundary at ρ and at the instability proof's second shift, and must decide
// most members itself (without StabilityKernel).
#define EIGEN_RUNTIME_NO_MALLOC
#include "mjls/core/row_family_stability.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "random_problems.h"
namespace mjls::core {
namespace {

using test::RandomChain;

// A family: A_i(α) = [Â_i; α a_iᵀ].
struct Family {
  std::vector<Eigen::MatrixXd> top, last;
  std::vector<Eigen::MatrixXd> At(double alpha) const {
    std::vector<Eigen::MatrixXd> A(top.size());
    for (std::size_t i = 0; i < top.size(); ++i) {
      A[i] = top[i];
      A[i].bottomRows(1) = alpha * last[i];
    }
    return A;
  }
};

double Radius(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A, bool per_mode) {
  if (!per_mode) return MeanSquareRadius(chain, A);
  double r = 0.0;
  for (const auto& a : A) r = std::max(r, SpectralRadius(a));
  return r;
}

// α with radius(α) = target (Illinois regula falsi on a bracket from α = 0),
// or a negative number when the family does not cross the target.
double Place(const MarkovChain& chain, const Family& f, bool per_mode, double target) {
  double lo = 0.0, hi = 1.0;
  double f_lo = Radius(chain, f.At(lo), per_mode) - target, f_hi = Radius(chain, f.At(hi), per_mode) - target;
  if (!(f_lo < 0.0)) return -1.0;
  for (int k = 0; k < 60 && f_hi < 0.0; ++k) f_hi = Radius(chain, f.At(hi *= 2.0), per_mode) - target;
  if (!(f_hi > 0.0)) return -1.0;
  int side = 0;
  for (int k = 0; k < 200; ++k) {
    const double mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(mid > lo && mid < hi)) break;
    const double f_mid = Radius(chain, f.At(mid), per_mode) - target;
    if (std::abs(f_mid) <= 1e-15 * target) return mid;
    if (f_mid < 0.0) {
      lo = mid, f_lo = f_mid;
      if (side == -1) f_hi /= 2.0;
      side = -1;
    } else {
      hi = mid, f_hi = f_mid;
      if (side == 1) f_lo /= 2.0;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

struct Counts {
  long long tests = 0, near = 0, handed_over = 0;
};

// `families` families of `N` states and `S` modes; per family, members placed
// at the boundary (per-mode 1 + tol or mean-square 1 − tol, times `shift` on
// r_σ(𝒯) resp. r_σ(A_i)²) plus offsets of 1e-6…1e-10, and spread over
// [0.5, 1.5] times it. Each member's verdicts must equal the eigenvalue path's.
template <int N, int S>
Counts CheckFamilies(int families, bool per_mode, double shift, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> spread(0.5, 1.5);
  const MarkovChain chain = RandomChain(S, &rng);
  const double tol = kStabilityTolerance;
  const double boundary = per_mode ? (1.0 + tol) * std::sqrt(shift) : (1.0 - tol) * shift;
  const double offsets[] = {-1e-6, 1e-6, -1e-7, 1e-7, -1e-8, 1e-8, -1e-10, 1e-10, 0.0};
  RowFamilyKernel<N, S> kernel(chain.transition(), N);
  Counts counts;
  for (int k = 0; k < families; ++k) {
    Family f;
    for (int i = 0; i < S; ++i) {
      Eigen::MatrixXd top(N, N), last(1, N);
      for (Eigen::Index e = 0; e < top.size(); ++e) top(e) = g(rng);
      for (Eigen::Index e = 0; e < last.size(); ++e) last(e) = g(rng);
      // Well inside at α = 0 (its radius is that of the top-left block), so that α crosses the boundary.
      top.bottomRows(1).setZero();
      top *= 0.4 * boundary / std::max(1e-3, SpectralRadius(top));
      f.top.push_back(top);
      f.last.push_back(last);
    }
    std::vector<double> targets(std::begin(offsets), std::end(offsets));
    for (double& t : targets) t = boundary + t;
    for (int m = 0; m < 9; ++m) targets.push_back(boundary * spread(rng));
    std::shuffle(targets.begin(), targets.end(), rng);
    const long long before = kernel.handed_over();
    for (double target : targets) {
      const double alpha = Place(chain, f, per_mode, target);
      if (alpha < 0.0) continue;
      const std::vector<Eigen::MatrixXd> A = f.At(alpha);
      std::vector<Eigen::Matrix<double, N, N>> fixed(A.begin(), A.end());
      // No allocation per test, except in the undecided band's eigenvalue fallback (core::AssessMatrix).
      const bool near = std::abs(target - boundary) <= 1.1e-6;
      Eigen::internal::set_is_malloc_allowed(near);
      const auto v = kernel.Decide(fixed);
      Eigen::internal::set_is_malloc_allowed(true);
      std::vector<StabilityVerdict> modes;
      for (const auto& a : A) modes.push_back(AssessMatrix(a, StabilityCriterion::kPerMode));
      const Verdict pm = CombinePerMode(modes, kStabilityTolerance).verdict;
      const Verdict ms = AssessMeanSquare(chain, A).verdict;
      EXPECT_EQ(v.per_mode.verdict, pm) << "N=" << N << " S=" << S << " family " << k << " target " << target;
      EXPECT_EQ(v.mean_square.verdict, ms) << "N=" << N << " S=" << S << " family " << k << " target " << target;
      ++counts.tests;
      counts.near += std::abs(target - boundary) <= 1.1e-6;
    }
    counts.handed_over += kernel.handed_over() - before;
  }
  return counts;
}

template <int N, int S>
void CheckBothCriteria(std::uint64_t seed) {
  for (bool per_mode : {false, true}) {
    for (double shift : {1.0, StabilityKernel<N, S>::kUnstableShift}) {
      const Counts c = CheckFamilies<N, S>(30, per_mode, shift, seed + 2 * per_mode + (shift > 1.0));
      EXPECT_GT(c.tests, 400) << "N=" << N << " S=" << S;
      // The family kernel decides the members away from the boundary itself:
      // at most the near ones (and a few more) reach StabilityKernel, per
      // criterion, so at most 2 per near member.
      EXPECT_LT(c.handed_over, 2 * c.near + c.tests / 10) << "N=" << N << " S=" << S << " per_mode=" << per_mode;
    }
  }
}

TEST(RowFamilyKernelTest, AgreesWithEigenvaluesOnFamiliesN4S2) { CheckBothCriteria<4, 2>(1); }
TEST(RowFamilyKernelTest, AgreesWithEigenvaluesOnFamiliesN3S2) { CheckBothCriteria<3, 2>(11); }
TEST(RowFamilyKernelTest, AgreesWithEigenvaluesOnFamiliesN4S3) { CheckBothCriteria<4, 3>(21); }

// Loops that are not one family (every row random): still the eigenvalue
// path's verdicts (each starts a family of its own).
TEST(RowFamilyKernelTest, LoopsOutsideTheFamilyKeepTheirVerdicts) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> spread(0.5, 1.5);
  const MarkovChain chain = RandomChain(2, &rng);
  RowFamilyKernel<4, 2> kernel(chain.transition(), 4);
  for (int k = 0; k < 600; ++k) {
    std::vector<Eigen::MatrixXd> A(2, Eigen::MatrixXd(4, 4));
    for (auto& a : A)
      for (Eigen::Index e = 0; e < a.size(); ++e) a(e) = g(rng);
    const bool per_mode = k % 2 == 0;
    const double scale = spread(rng) / Radius(chain, A, per_mode);
    for (auto& a : A) a *= per_mode ? scale : std::sqrt(scale);
    const std::vector<Eigen::Matrix4d> fixed(A.begin(), A.end());
    const auto v = kernel.Decide(fixed);
    ASSERT_EQ(v.per_mode.stable, Assess(Radius(chain, A, true), StabilityCriterion::kPerMode).stable) << k;
    ASSERT_EQ(v.mean_square.stable, Assess(Radius(chain, A, false), StabilityCriterion::kMeanSquare).stable) << k;
  }
}

// The a posteriori instability proof must not take a bad solution of a stable
// loop for instability: X̂ = X − c v vᵀ (v the eigenvector of X's smallest
// eigenvalue in one block) fails X̂ − I/2 ≻ 0, and its residual must make the
// forward error bound refuse; the exact solution of an unstable loop proves it.
TEST(RowFamilyKernelTest, ABadCandidateOfAStableLoopIsNotProvedUnstable) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  const MarkovChain chain = RandomChain(2, &rng);
  constexpr int kD = 20;
  double identity[kD];
  for (int i = 0, k = 0; i < 2; ++i)
    for (int r = 0; r < 4; ++r)
      for (int c = r; c < 4; ++c, ++k) identity[k] = r == c ? 1.0 : 0.0;
  const Eigen::Map<const Eigen::Matrix<double, kD, 1>> e(identity);
  int stable = 0, unstable = 0;
  for (int k = 0; k < 200; ++k) {
    std::vector<Eigen::MatrixXd> A(2, Eigen::MatrixXd(4, 4));
    for (auto& a : A)
      for (Eigen::Index i = 0; i < a.size(); ++i) a(i) = g(rng);
    const double target = k % 2 == 0 ? 0.9 : 1.1;  // r_σ(𝒯)
    const double scale = std::sqrt(target / MeanSquareRadius(chain, A));
    for (auto& a : A) a *= scale;
    Eigen::Matrix<double, kD, kD> T;
    SymmetricSecondMomentOperator(chain.transition(), A, &T);
    const double rho = 1.0 - kStabilityTolerance;
    Eigen::Matrix<double, kD, 1> x = (Eigen::Matrix<double, kD, kD>::Identity() - T / rho).partialPivLu().solve(e);
    const int exact = internal::PosterioriDecision<4, kD>(T.data(), rho, 2, x.data(), identity);
    EXPECT_EQ(exact, target < 1.0 ? internal::kPosterioriStable : internal::kPosterioriUnstable) << k;
    if (target > 1.0) {
      ++unstable;
      continue;
    }
    Eigen::Matrix4d X0;  // the first block, unpacked
    for (int r = 0, i = 0; r < 4; ++r)
      for (int c = r; c < 4; ++c, ++i) X0(r, c) = X0(c, r) = x(i);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(X0);
    const Eigen::Vector4d v = eig.eigenvectors().col(0);
    const double c = eig.eigenvalues()(0) - 0.4;  // X̂'s smallest eigenvalue 0.4 < 1/2
    for (int r = 0, i = 0; r < 4; ++r)
      for (int cc = r; cc < 4; ++cc, ++i) x(i) -= c * v(r) * v(cc);
    const int bad = internal::PosterioriDecision<4, kD>(T.data(), rho, 2, x.data(), identity);
    EXPECT_EQ(bad, internal::kPosterioriUndecided) << k;
    ++stable;
  }
  EXPECT_EQ(stable, 100);
  EXPECT_EQ(unstable, 100);
}

TEST(RowFamilyKernelTest, NonFiniteLoopIsUnstable) {
  const MarkovChain chain(Eigen::MatrixXd::Constant(2, 2, 0.5));
  RowFamilyKernel<4, 2> kernel(chain.transition(), 4);
  std::vector<Eigen::Matrix4d> A = {0.5 * Eigen::Matrix4d::Identity(), 0.5 * Eigen::Matrix4d::Identity()};
  EXPECT_TRUE(kernel.Decide(A).mean_square.stable);
  A[1](3, 0) = NAN;
  const auto v = kernel.Decide(A);
  EXPECT_FALSE(v.per_mode.stable);
  EXPECT_FALSE(v.mean_square.stable);
  EXPECT_FALSE(v.mean_square.finite);
}

}  // namespace
}  // namespace mjls::core
