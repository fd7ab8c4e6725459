// The verdict path must agree with the eigenvalue path on every test, including
// loops within 1e-6 of the boundary, and the fixed-size kernel must not allocate.
#define EIGEN_RUNTIME_NO_MALLOC
#include "mjls/core/batch_stability.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "random_problems.h"
namespace mjls::core {
namespace {

using Loops = std::vector<std::vector<Eigen::MatrixXd>>;

using test::RandomChain;

std::vector<Eigen::MatrixXd> RandomLoop(int n, int s, std::mt19937_64* rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::MatrixXd> A(static_cast<std::size_t>(s), Eigen::MatrixXd(n, n));
  for (auto& a : A)
    for (Eigen::Index k = 0; k < a.size(); ++k) a(k) = g(*rng);
  return A;
}

void Scale(std::vector<Eigen::MatrixXd>* A, double factor) {
  for (auto& a : *A) a *= factor;
}

// The eigenvalue path's three-valued verdicts (core::AssessMatrix on each mode, on 𝒯).
Verdict EigenPerMode(const std::vector<Eigen::MatrixXd>& A) {
  std::vector<StabilityVerdict> modes;
  for (const auto& a : A) modes.push_back(AssessMatrix(a, StabilityCriterion::kPerMode));
  return CombinePerMode(modes, kStabilityTolerance).verdict;
}
Verdict EigenMeanSquare(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A) {
  return AssessMeanSquare(chain, A).verdict;
}

// Loops scaled so that r_σ(𝒯) (or max r_σ(A_i)) sits at `target` (𝒯 scales
// with the square of A).
struct Case {
  MarkovChain chain;
  Loops loops;
};

// `shift` moves the boundary by the factor on r_σ(𝒯) (the verdict path's
// second shift, StabilityKernel::kUnstableShift: r_σ(A_i)² for per-mode).
Case Sweep(int n, int s, int count, bool per_mode, std::uint64_t seed, double shift = 1.0) {
  std::mt19937_64 rng(seed);
  Case c{RandomChain(s, &rng), {}};
  std::uniform_real_distribution<double> spread(0.5, 1.5);
  const double tol = kStabilityTolerance;
  const double boundary = per_mode ? (1.0 + tol) * std::sqrt(shift) : (1.0 - tol) * shift;
  const double offsets[] = {-1e-6, 1e-6, -1e-7, 1e-7, -1e-8, 1e-8, -1e-10, 1e-10, 0.0};
  for (int k = 0; k < count; ++k) {
    std::vector<Eigen::MatrixXd> A = RandomLoop(n, s, &rng);
    double r = 0.0;
    if (per_mode) {
      for (const auto& a : A) r = std::max(r, SpectralRadius(a));
    } else {
      r = MeanSquareRadius(c.chain, A);
    }
    // One in three near the boundary, the rest spread over [0.5, 1.5].
    const double target = k % 3 == 0 ? boundary + offsets[(k / 3) % 9] : spread(rng);
    Scale(&A, per_mode ? target / r : std::sqrt(target / r));
    c.loops.push_back(A);
  }
  return c;
}

TEST(BatchStabilityTest, VerdictPathAgreesWithEigenvalues) {
  long long tests = 0, fallbacks = 0;
  for (int n : {1, 2, 3, 4, 5, 6}) {
    for (int s : {1, 2, 3, 4}) {
      for (bool per_mode : {false, true}) {
        const Case c = Sweep(n, s, 150, per_mode, 1000 * n + 10 * s + per_mode);
        const BatchStabilityResult r = AssessBatch(c.chain, c.loops);
        for (std::size_t b = 0; b < c.loops.size(); ++b) {
          ASSERT_EQ(r.per_mode_verdict[b], EigenPerMode(c.loops[b])) << "n=" << n << " s=" << s << " b=" << b;
          ASSERT_EQ(r.mss_verdict[b], EigenMeanSquare(c.chain, c.loops[b]))
              << "n=" << n << " s=" << s << " b=" << b << " r - 1 = " << AssessMeanSquare(c.chain, c.loops[b]).radius - 1
              << " bound " << AssessMeanSquare(c.chain, c.loops[b]).radius_bound;
        }
        tests += static_cast<long long>(c.loops.size());
        fallbacks += r.fallbacks;
      }
    }
  }
  // The verdict path must decide the bulk itself: only the loops placed
  // within ~1e-6 of the boundary may fall back.
  EXPECT_LT(fallbacks, tests / 2);
  EXPECT_GT(fallbacks, 0);  // and the near-boundary ones do
}

// Unstable loops placed within 1e-6…1e-10 of the second shift, where the
// instability proof at kUnstableShift·ρ must either hold or refuse.
TEST(BatchStabilityTest, VerdictPathAgreesNearTheInstabilityProofsShift) {
  constexpr double kShift = StabilityKernel<4, 2>::kUnstableShift;
  for (int n : {2, 4, 5}) {
    for (int s : {1, 2, 3}) {
      for (bool per_mode : {false, true}) {
        const Case c = Sweep(n, s, 150, per_mode, 7000 * n + 10 * s + per_mode, kShift);
        const BatchStabilityResult r = AssessBatch(c.chain, c.loops);
        for (std::size_t b = 0; b < c.loops.size(); ++b) {
          ASSERT_EQ(r.per_mode_verdict[b], EigenPerMode(c.loops[b])) << "n=" << n << " s=" << s << " b=" << b;
          ASSERT_EQ(r.mss_verdict[b], EigenMeanSquare(c.chain, c.loops[b]))
              << "n=" << n << " s=" << s << " b=" << b;
        }
      }
    }
  }
}

// Each mode A_i = S_i blkdiag(J, R_i) S_i⁻¹ with J = [1 1; 0 1], a Jordan block
// at z = 1 (as the RR designs' loops, which have no integral action), and R_i
// of radius 0.3…1.6: I − 𝒯/ρ is nearly singular at ρ = 1 − tol (and the
// per-mode systems at (1 + tol)²), so the decision at ρ refuses; unstable
// loops are proved so at the larger shift. Verdicts equal the eigenvalue
// path's; the eigenvalues decide only loops with r_σ between ρ and the shift
// (and the per-mode verdict of loops whose only unstable modes are the blocks
// at 1, which rounding decides: r_σ(A_i) = 1 ± ~1e-8 against 1 + 1e-9).
TEST(BatchStabilityTest, UnstableLoopsBesideAJordanBlockAtOneAreProvedWithoutEigenvalues) {
  for (int n : {4, 5}) {
    for (int s : {2, 3}) {
      std::mt19937_64 rng(91 * n + s);
      const MarkovChain chain = RandomChain(s, &rng);
      std::uniform_real_distribution<double> radius(0.3, 1.6);
      Loops loops;
      for (int k = 0; k < 500; ++k) {
        std::vector<Eigen::MatrixXd> A = RandomLoop(n, s, &rng);  // S_i
        for (Eigen::MatrixXd& S : A) {
          S += 3.0 * Eigen::MatrixXd::Identity(n, n);  // well conditioned
          Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n, n);
          block(0, 0) = block(0, 1) = block(1, 1) = 1.0;
          Eigen::MatrixXd R = RandomLoop(n - 2, 1, &rng)[0];
          R *= radius(rng) / SpectralRadius(R);
          block.bottomRightCorner(n - 2, n - 2) = R;
          S = S * block * S.inverse();
        }
        loops.push_back(A);
      }
      const BatchStabilityResult r = AssessBatch(chain, loops);
      long long clear_unstable = 0;
      for (std::size_t b = 0; b < loops.size(); ++b) {
        ASSERT_EQ(r.per_mode_verdict[b], EigenPerMode(loops[b])) << "n=" << n << " s=" << s << " b=" << b;
        ASSERT_EQ(r.mss_verdict[b], EigenMeanSquare(chain, loops[b])) << "n=" << n << " s=" << s << " b=" << b;
        clear_unstable += MeanSquareRadius(chain, loops[b]) > 1.1;
      }
      // Unstable beyond the shift: proved without eigenvalues. Before the
      // second shift every one of them fell back.
      EXPECT_GT(clear_unstable, 100) << "n=" << n << " s=" << s;
      EXPECT_LT(r.fallbacks, 2 * static_cast<long long>(loops.size()) - clear_unstable) << "n=" << n << " s=" << s;
    }
  }
}

TEST(BatchStabilityTest, RadiiMatchCore) {
  std::mt19937_64 rng(7);
  const MarkovChain chain = RandomChain(2, &rng);
  Loops loops;
  for (int k = 0; k < 20; ++k) loops.push_back(RandomLoop(4, 2, &rng));
  BatchStabilityOptions o;
  o.radii = true;
  const BatchStabilityResult r = AssessBatch(chain, loops, o);
  for (std::size_t b = 0; b < loops.size(); ++b) {
    double pm = 0.0;
    for (const auto& a : loops[b]) pm = std::max(pm, SpectralRadius(a));
    EXPECT_NEAR(r.per_mode_radius[b], pm, 1e-12 * pm);
    const double ms = MeanSquareRadius(chain, loops[b]);
    EXPECT_NEAR(r.mss_radius[b], ms, 1e-12 * ms);
  }
}

// The structurally marginal case of the paper's model: an eigenvalue at
// exactly 1 is per-mode undecided unless the caller marks it structural (then
// marginal: stable, structural), and mean-square undecided (r_σ(𝒯) = 1 is
// within the band); the certificates refuse all of it, the eigenvalues decide.
TEST(BatchStabilityTest, MarginalModeIsStableOnlyWhenStructural) {
  const MarkovChain chain(Eigen::MatrixXd::Constant(2, 2, 0.5));
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, 3);
  A(0, 0) = 1.0;
  A(1, 1) = 0.5;
  A(2, 1) = 0.3;
  StabilityKernel<3, 2> kernel(chain.transition(), 3);
  const std::vector<Eigen::Matrix3d> loop = {A, A};
  const TestVerdict pm = kernel.Decide(loop).per_mode;
  const TestVerdict ms = kernel.Decide(loop).mean_square;
  EXPECT_EQ(pm.verdict, Verdict::kUndecided);
  EXPECT_TRUE(pm.by_eigenvalues);
  EXPECT_EQ(ms.verdict, Verdict::kUndecided);
  EXPECT_TRUE(ms.by_eigenvalues);
  const TestVerdict marked = kernel.Decide(loop, 0b11).per_mode;
  EXPECT_EQ(marked.verdict, Verdict::kStable);
  EXPECT_TRUE(marked.structural);
  EXPECT_EQ(kernel.fallbacks(), 6);  // three calls, both criteria
}

// MeanSquareRadiusProvedBelow is a proof: never true at ρ ≤ r_σ(𝒯) (the
// eigenvalue radius, on loops from 1e-10 below to far above ρ), and it proves
// what is clearly below (ρ 1 % above the radius), for fixed and dynamic sizes.
TEST(BatchStabilityTest, ProvedBelowNeverClaimsARadiusAtOrAboveTheBound) {
  for (const auto& [n, s] : {std::pair{4, 2}, std::pair{3, 3}}) {
    const Case c = Sweep(n, s, 600, false, 17 + n);
    StabilityKernel<4, 2> fixed(c.chain.transition(), 4);
    StabilityKernel<Eigen::Dynamic, Eigen::Dynamic> dynamic(c.chain.transition(), n);
    int proved_clear = 0;
    for (const auto& loop : c.loops) {
      const double r = MeanSquareRadius(c.chain, loop);
      for (const double rho : {r * (1.0 - 1e-10), r * (1.0 - 1e-3), 0.5 * r, r * 1.01}) {
        const bool proved = n == 4 ? fixed.MeanSquareRadiusProvedBelow({loop[0], loop[1]}, rho)
                                   : dynamic.MeanSquareRadiusProvedBelow(loop, rho);
        if (rho <= r) EXPECT_FALSE(proved) << "r = " << r << ", rho = " << rho;
        if (rho > r) proved_clear += proved;
      }
    }
    EXPECT_GT(proved_clear, 500) << "n = " << n;  // of 600 loops, ρ = 1.01·r
  }
  StabilityKernel<4, 2> kernel(Eigen::MatrixXd::Constant(2, 2, 0.5), 4);
  const std::vector<Eigen::Matrix4d> zero(2, Eigen::Matrix4d::Zero());
  EXPECT_TRUE(kernel.MeanSquareRadiusProvedBelow(zero, 1e-3));
  EXPECT_FALSE(kernel.MeanSquareRadiusProvedBelow(zero, 0.0));
  EXPECT_FALSE(kernel.MeanSquareRadiusProvedBelow(zero, NAN));
  EXPECT_FALSE(kernel.MeanSquareRadiusProvedBelow({Eigen::Matrix4d::Zero(), Eigen::Matrix4d::Constant(NAN)}, 1.0));
}

TEST(BatchStabilityTest, NonFiniteLoopIsUnstable) {
  const MarkovChain chain(Eigen::MatrixXd::Constant(2, 2, 0.5));
  Loops loops = {{Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Constant(2, 2, NAN)},
                 {Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 2)}};
  const BatchStabilityResult r = AssessBatch(chain, loops);
  EXPECT_EQ(r.per_mode_stable[0], 0);
  EXPECT_EQ(r.mss_stable[0], 0);
  EXPECT_EQ(r.per_mode_stable[1], 1);
  EXPECT_EQ(r.mss_stable[1], 1);
  EXPECT_EQ(r.non_finite, 1);
}

TEST(BatchStabilityTest, BitIdenticalForAnyThreadCount) {
  const Case c = Sweep(4, 2, 300, false, 3);
  BatchStabilityOptions o;
  o.radii = true;
  const BatchStabilityResult one = AssessBatch(c.chain, c.loops, o);
  o.threads = 3;
  const BatchStabilityResult three = AssessBatch(c.chain, c.loops, o);
  EXPECT_EQ(one.mss_radius, three.mss_radius);
  EXPECT_EQ(one.per_mode_stable, three.per_mode_stable);
}

TEST(BatchStabilityTest, RejectsInconsistentSizes) {
  const MarkovChain chain(Eigen::MatrixXd::Constant(2, 2, 0.5));
  EXPECT_THROW(AssessBatch(chain, {{Eigen::MatrixXd::Zero(2, 2)}}), std::invalid_argument);
  EXPECT_THROW(AssessBatch(chain, {{Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(3, 3)}}),
               std::invalid_argument);
}

// The fixed-size kernel (n = 4, s = 2) allocates nothing per test, on either
// path (Eigen aborts on a heap allocation while malloc is disallowed), outside
// the undecided band (whose fallback, core::AssessMatrix, allocates): the
// loops Sweep places near the boundary (every third) are left out.
TEST(BatchStabilityTest, FixedSizeKernelDoesNotAllocate) {
  const Case c = Sweep(4, 2, 30, false, 11);
  StabilityKernel<4, 2> kernel(c.chain.transition(), 4);
  std::vector<Eigen::Matrix4d> A(2);
  double sink = 0.0;
  for (std::size_t k = 1; k < c.loops.size(); ++k) {
    if (k % 3 == 0) continue;
    const auto& loop = c.loops[k];
    A[0] = loop[0];
    A[1] = loop[1];
    Eigen::internal::set_is_malloc_allowed(false);
    const StabilityKernel<4, 2>::Verdicts v = kernel.Decide(A);
    sink += v.per_mode.stable + v.mean_square.stable;
    sink += kernel.PerModeRadius(A) + kernel.MeanSquareRadius(A);
    Eigen::internal::set_is_malloc_allowed(true);
  }
  EXPECT_TRUE(std::isfinite(sink));
}

// Three values on the verdict and the radii path alike: radius 1 ± 1e-14 in
// mode 1 is undecided per mode (the certificates at 1 ∓ tol refuse it, the
// eigenvalues place it in the band); marked structural it is marginal
// (stable, structural) since mode 1's other eigenvalue is 0.3; a Jordan block
// at 1 is unstable under both criteria.
TEST(BatchStabilityTest, ThreeValuedVerdictsOnBothPaths) {
  const MarkovChain chain(Eigen::MatrixXd::Constant(2, 2, 0.5));
  StabilityKernel<2, 2> kernel(chain.transition(), 2);
  const auto diag = [](double a, double b) { return Eigen::Vector2d(a, b).asDiagonal().toDenseMatrix(); };
  for (double r : {1.0 - 1e-14, 1.0, 1.0 + 1e-14}) {
    const std::vector<Eigen::Matrix2d> A = {diag(r, 0.3), diag(0.2, 0.1)};
    const StabilityKernel<2, 2>::Verdicts v = kernel.Decide(A);
    EXPECT_EQ(v.per_mode.verdict, Verdict::kUndecided) << r - 1.0;
    EXPECT_FALSE(v.per_mode.stable);
    EXPECT_EQ(v.mean_square.verdict, Verdict::kStable);  // E x₁² ≈ (r² + 0.04)/2
    const TestVerdict radii = kernel.PerModeVerdictOfRadius(A, kernel.PerModeRadius(A));
    EXPECT_EQ(radii.verdict, Verdict::kUndecided) << r - 1.0;
    const StabilityKernel<2, 2>::Verdicts s = kernel.Decide(A, /*structural=*/0b01);
    EXPECT_EQ(s.per_mode.verdict, Verdict::kStable) << r - 1.0;
    EXPECT_TRUE(s.per_mode.structural);
    EXPECT_TRUE(kernel.PerModeVerdictOfRadius(A, kernel.PerModeRadius(A), 0b01).structural);
    // Marking the wrong mode decides nothing.
    EXPECT_EQ(kernel.Decide(A, 0b10).per_mode.verdict, Verdict::kUndecided);
  }
  Eigen::Matrix2d J;
  J << 1.0, 1.0, 0.0, 1.0;
  const std::vector<Eigen::Matrix2d> jordan = {J, J};
  const StabilityKernel<2, 2>::Verdicts v = kernel.Decide(jordan, 0b11);
  EXPECT_EQ(v.per_mode.verdict, Verdict::kUnstable);
  EXPECT_EQ(v.mean_square.verdict, Verdict::kUnstable);
  EXPECT_EQ(kernel.MeanSquareVerdictOfRadius(jordan, kernel.MeanSquareRadius(jordan)).verdict, Verdict::kUnstable);
  // Far from 1 nothing changes: 0.5 stable, 2 unstable, by certificates.
  const std::vector<Eigen::Matrix2d> far = {diag(0.5, 0.1), diag(2.0, 0.1)};
  EXPECT_EQ(kernel.Decide(far).per_mode.verdict, Verdict::kUnstable);
  EXPECT_FALSE(kernel.Decide(far).per_mode.by_eigenvalues);
}

}  // namespace
}  // namespace mjls::core
