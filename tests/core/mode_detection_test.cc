// core/mode_detection.h: the closed loop on the pair chain (θ, θ̂) of a controller that applies the
// gain of a detected mode, against the second-moment operator on s² modes built here from its
// definition, its limiting cases (a perfect detector, a mode-independent controller), the
// detection tolerance against a closed form, and the bad input it refuses.

#include "mjls/core/mode_detection.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "test_utils.h"

namespace mjls::core {
namespace {

// r_σ of the pair loop from the definitions, with nothing of core but the inputs: pair state
// (i, l) ↦ i·s + l (all s² of them, also those never entered), P̃[(i,l) → (j,m)] = p_ij ψ_jm,
// Ã_(i,l) = F_i + B_i K_l, and 𝒯 = (P̃ᵀ ⊗ I_{n²}) · blkdiag(Ã ⊗ Ã) on vec(X) (Costa, Fragoso &
// Marques 2005, Prop. 3.6: block (b, a) = P̃_ab (Ã_a ⊗ Ã_a)).
double PairKroneckerRadius(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Psi, const std::vector<Eigen::MatrixXd>& F,
                           const std::vector<Eigen::MatrixXd>& B, const std::vector<Eigen::MatrixXd>& K) {
  const Eigen::Index s = P.rows(), n = F[0].rows(), n2 = n * n, q = s * s;
  Eigen::MatrixXd Pt(q, q);
  std::vector<Eigen::MatrixXd> A(q);
  for (Eigen::Index i = 0; i < s; ++i)
    for (Eigen::Index l = 0; l < s; ++l) {
      A[i * s + l] = F[i] + B[i] * K[l];
      for (Eigen::Index j = 0; j < s; ++j)
        for (Eigen::Index m = 0; m < s; ++m) Pt(i * s + l, j * s + m) = P(i, j) * Psi(j, m);
    }
  Eigen::MatrixXd blocks = Eigen::MatrixXd::Zero(q * n2, q * n2);
  for (Eigen::Index a = 0; a < q; ++a)
    for (Eigen::Index r = 0; r < n; ++r)
      for (Eigen::Index c = 0; c < n; ++c) blocks.block(a * n2 + r * n, a * n2 + c * n, n, n) = A[a](r, c) * A[a];
  Eigen::MatrixXd lift = Eigen::MatrixXd::Zero(q * n2, q * n2);
  for (Eigen::Index a = 0; a < q; ++a)
    for (Eigen::Index b = 0; b < q; ++b)
      lift.block(b * n2, a * n2, n2, n2) = Pt(a, b) * Eigen::MatrixXd::Identity(n2, n2);
  const Eigen::MatrixXd T = lift * blocks;
  return Eigen::EigenSolver<Eigen::MatrixXd>(T, false).eigenvalues().cwiseAbs().maxCoeff();
}

// Row-stochastic and far from symmetric: a strong pull from row i towards column (i + shift) mod s.
Eigen::MatrixXd Skewed(int s, int shift, double pull, std::mt19937_64* g) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd M(s, s);
  for (int i = 0; i < s; ++i) {
    for (int j = 0; j < s; ++j) M(i, j) = 0.05 + 0.3 * u(*g);
    M(i, (i + shift) % s) += pull;
    M.row(i) /= M.row(i).sum();
  }
  return M;
}

struct RandomLoop {
  Eigen::MatrixXd P, Psi;
  std::vector<Eigen::MatrixXd> F, B, K;
};

RandomLoop DrawLoop(int s, int n, int m, double scale, std::mt19937_64* g) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto draw = [&](Eigen::Index r, Eigen::Index c, double size) {
    return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return size * normal(*g); }));
  };
  RandomLoop L;
  L.P = Skewed(s, 1, 2.0, g);
  // The detector confuses mode j mostly with j + 1 (not a transposable pattern: ψ ≠ ψᵀ).
  L.Psi = Skewed(s, 0, 1.0, g) + Skewed(s, 1, 1.0, g);
  L.Psi = (L.Psi.array().colwise() / L.Psi.rowwise().sum().array()).matrix();
  for (int i = 0; i < s; ++i) {
    L.F.push_back(draw(n, n, scale / std::sqrt(static_cast<double>(n))));
    L.B.push_back(draw(n, m, 1.0));
    L.K.push_back(draw(m, n, 0.5 * scale / std::sqrt(static_cast<double>(n * m))));
  }
  return L;
}

StabilityVerdict Pair(const RandomLoop& L, const Eigen::MatrixXd& Psi, double tolerance = kStabilityTolerance) {
  const JumpLinearSystem system(MarkovChain(L.P), L.F, L.B);
  return AssessWithDetector(system.chain(), CrossClosedLoop(system, L.K), Psi, tolerance);
}

TEST(ModeDetection, PairRadiusIsTheKroneckerOperatorOnSSquaredModes) {
  std::mt19937_64 g(20261224);
  int stable = 0, unstable = 0, sees_chain_transposed = 0, sees_psi_transposed = 0, sees_true_gain = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int s = 2 + trial % 2, n = 2 + (trial / 2) % 2, m = 1 + trial % 3 / 2;
    const RandomLoop L = DrawLoop(s, n, m, 0.4 + 0.05 * trial, &g);
    Eigen::MatrixXd Psi = L.Psi;
    if (trial % 5 == 4) {  // a detector that never mistakes mode 1 for mode 2: a pair state never entered
      Psi(0, 0) += Psi(0, 1);
      Psi(0, 1) = 0.0;
    }
    const double expected = PairKroneckerRadius(L.P, Psi, L.F, L.B, L.K);
    const StabilityVerdict v = Pair(L, Psi);
    EXPECT_NEAR(v.radius, expected, 1e-11 * std::max(1.0, expected)) << "trial " << trial;
    EXPECT_EQ(v.stable, expected < 1.0 - 1e-6) << "trial " << trial << ": r = " << expected;
    (expected < 1.0 ? stable : unstable) += 1;
    // The cases tell apart a chain read as p_ji (with three modes: on two, Pᵀ gives the same
    // radius here), a detector read as ψ_mj, and the gain of the true mode instead of the detected.
    const double by_chain_t = PairKroneckerRadius(L.P.transpose(), Psi, L.F, L.B, L.K);
    const double by_psi_t = PairKroneckerRadius(L.P, Psi.transpose(), L.F, L.B, L.K);
    const double by_true = PairKroneckerRadius(L.P, Eigen::MatrixXd::Identity(s, s), L.F, L.B, L.K);
    sees_chain_transposed += s == 3 && std::abs(by_chain_t - expected) > 1e-3 * expected;
    sees_psi_transposed += std::abs(by_psi_t - expected) > 1e-3 * expected;
    sees_true_gain += std::abs(by_true - expected) > 1e-3 * expected;
  }
  EXPECT_GE(stable, 5);
  EXPECT_GE(unstable, 5);
  EXPECT_GE(sees_chain_transposed, 13);  // of 15 three-mode trials
  EXPECT_GE(sees_psi_transposed, 25);
  EXPECT_GE(sees_true_gain, 25);
}

// Ψ = I: the pair states (i, l ≠ i) are never entered and (i, i) is the plain loop, bit for bit.
TEST(ModeDetection, PerfectDetectorGivesThePlainVerdictExactly) {
  std::mt19937_64 g(7);
  for (int trial = 0; trial < 8; ++trial) {
    const int s = 2 + trial % 2;
    const RandomLoop L = DrawLoop(s, 3, 1, 0.6 + 0.1 * trial, &g);
    const JumpLinearSystem system(MarkovChain(L.P), L.F, L.B);
    const StabilityVerdict plain = AssessClosedLoop(system, L.K).mean_square;
    const StabilityVerdict pair = Pair(L, Eigen::MatrixXd::Identity(s, s));
    EXPECT_TRUE(test::SameBits(pair.radius, plain.radius)) << pair.radius << " vs " << plain.radius;
    EXPECT_TRUE(test::SameBits(pair.radius_bound, plain.radius_bound));
    EXPECT_EQ(pair.verdict, plain.verdict);
    const PairLoop loop = BuildPairLoop(system.chain(), CrossClosedLoop(system, L.K), Eigen::MatrixXd::Identity(s, s));
    ASSERT_EQ(loop.modes.size(), static_cast<std::size_t>(s));
    for (int i = 0; i < s; ++i) EXPECT_EQ(loop.modes[i], std::make_pair(i, i));
  }
}

// One gain for every mode: A_(i,l) = A_i whatever l, so the detector cannot matter. The nonzero
// spectrum of 𝒯 on s² modes is that of 𝒯 on s (its eigenvectors are X_(j,m) = ψ_jm Z_j).
TEST(ModeDetection, ModeIndependentControllerIgnoresTheDetector) {
  std::mt19937_64 g(11);
  for (int trial = 0; trial < 12; ++trial) {
    const int s = 2 + trial % 2;
    RandomLoop L = DrawLoop(s, 2 + trial % 3, 1, 0.5 + 0.1 * trial, &g);
    for (auto& Kl : L.K) Kl = L.K[0];
    const JumpLinearSystem system(MarkovChain(L.P), L.F, L.B);
    const StabilityVerdict plain = AssessClosedLoop(system, L.K).mean_square;
    for (const Eigen::MatrixXd& Psi :
         {L.Psi, SymmetricDetector(s, MaxSymmetricErrorRate(s)), SymmetricDetector(s, 0.3), Skewed(s, 1, 5.0, &g)}) {
      const StabilityVerdict pair = Pair(L, Psi);
      EXPECT_NEAR(pair.radius, plain.radius, 1e-12 * std::max(1.0, plain.radius)) << "trial " << trial;
    }
    const DetectionTolerance t = FindDetectionTolerance(system.chain(), CrossClosedLoop(system, L.K));
    if (plain.stable) {
      EXPECT_EQ(t.error_rate, MaxSymmetricErrorRate(s));
      EXPECT_TRUE(std::isnan(t.first_not_stable));
      EXPECT_EQ(t.outcome.termination, Termination::kConverged);
    } else {
      EXPECT_TRUE(std::isnan(t.error_rate));
      EXPECT_EQ(t.outcome.termination, Termination::kNotStabilizing);
    }
  }
}

TEST(ModeDetection, SymmetricDetector) {
  EXPECT_TRUE(test::CompareMatrices(SymmetricDetector(3, 0.3),
                                    (Eigen::Matrix3d() << 0.7, 0.15, 0.15, 0.15, 0.7, 0.15, 0.15, 0.15, 0.7).finished(),
                                    1e-15));
  EXPECT_TRUE(test::CompareMatrices(SymmetricDetector(2, 0.5), Eigen::MatrixXd::Constant(2, 2, 0.5), 0.0));
  EXPECT_EQ(MaxSymmetricErrorRate(3), 2.0 / 3.0);
  EXPECT_TRUE(test::CompareMatrices(SymmetricDetector(1, 0.0), Eigen::MatrixXd::Ones(1, 1), 0.0));
  test::ExpectInvalid([] { (void)SymmetricDetector(2, 0.6); },
                      "error rate: expected a number in [0, (s-1)/s] = [0, 0.5]");
  test::ExpectInvalid([] { (void)SymmetricDetector(3, -0.1); }, "got -0.1");
}

// Scalar modes and an i.i.d. chain (every row of P is π): the pair state is i.i.d. with law
// π_j ψ_jm, so x_{k+1}² has mean E[a²] x_k² and r_σ(𝒯(e)) = Σ_jm π_j ψ_jm(e) a_jm², affine in e:
// r(e) = c0 + e (c1 − c0), c0 = Σ_j π_j a_jj², c1 = Σ_j π_j a_j,other² (s = 2). With
// a = f + b k: f = (f_1, 0.6), b = (1, 1), k = (−0.8, 0.1), so a_21 = −0.2, a_22 = 0.7; π = (0.3, 0.7).
// f_1 = 1.6: a_11 = 0.8, a_12 = 1.7, c0 = 0.535, c1 = 0.895: stable for every e ∈ [0, 0.5].
// f_1 = 2: a_11 = 1.2, a_12 = 2.1, c0 = 0.775, c1 = 1.351 ⇒ e* = (1 − c0)/(c1 − c0) = 0.225/0.576 ≈ 0.39.
// f_1 = 2.4: a_11 = 1.6, c0 = 1.111: not stable even with a perfect detector.
TEST(ModeDetection, DetectionToleranceMatchesTheClosedFormOfAnIidChain) {
  const Eigen::MatrixXd P = (Eigen::Matrix2d() << 0.3, 0.7, 0.3, 0.7).finished();
  const auto loop = [&](double f1) {
    const JumpLinearSystem system(MarkovChain(P),
                                  {Eigen::MatrixXd::Constant(1, 1, f1), Eigen::MatrixXd::Constant(1, 1, 0.6)},
                                  {Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1)});
    return CrossClosedLoop(system, {Eigen::MatrixXd::Constant(1, 1, -0.8), Eigen::MatrixXd::Constant(1, 1, 0.1)});
  };
  const MarkovChain chain(P);
  const double c0 = 0.3 * 1.2 * 1.2 + 0.7 * 0.49, c1 = 0.3 * 2.1 * 2.1 + 0.7 * 0.04;
  DetectionToleranceOptions options;
  const DetectionTolerance t = FindDetectionTolerance(chain, loop(2.0), options);
  // Not stable from r ≥ 1 − (tolerance + bound): the crossing sits that far below e*.
  const double exact = (1.0 - c0) / (c1 - c0);
  ASSERT_EQ(t.outcome.termination, Termination::kConverged) << t.outcome.BriefReport();
  EXPECT_LE(t.first_not_stable - t.error_rate, options.resolution);
  EXPECT_LT(t.error_rate, exact);
  EXPECT_GT(t.first_not_stable, exact - 1e-8);
  EXPECT_NEAR(t.at_error_rate.radius, c0 + t.error_rate * (c1 - c0), 1e-13);
  EXPECT_TRUE(t.at_error_rate.stable);
  EXPECT_FALSE(t.at_first_not_stable.stable);
  EXPECT_LT(t.outcome.iterations, 60);
  const DetectorStability at_half = AssessDetector(chain, loop(2.0), SymmetricDetector(2, 0.5));
  EXPECT_NEAR(at_half.mean_square.radius, 0.5 * (c0 + c1), 1e-13);
  EXPECT_EQ(at_half.mean_square.verdict, Verdict::kUnstable);
  // Stable at every e: the tolerance is the whole range.
  const DetectionTolerance all = FindDetectionTolerance(chain, loop(1.6), options);
  EXPECT_EQ(all.error_rate, 0.5);
  EXPECT_TRUE(std::isnan(all.first_not_stable));
  EXPECT_EQ(all.outcome.iterations, options.scan_points + 1);
  // Not stable even with perfect detection.
  const DetectionTolerance none = FindDetectionTolerance(chain, loop(2.4), options);
  EXPECT_TRUE(std::isnan(none.error_rate));
  EXPECT_EQ(none.first_not_stable, 0.0);
  EXPECT_EQ(none.outcome.termination, Termination::kNotStabilizing);
  // One mode: nothing to misdetect, one verdict (the plain one).
  const DetectionTolerance one =
      FindDetectionTolerance(MarkovChain(Eigen::MatrixXd::Ones(1, 1)), {Eigen::MatrixXd::Constant(1, 1, 0.5)});
  EXPECT_EQ(one.error_rate, 0.0);
  EXPECT_TRUE(std::isnan(one.first_not_stable));
  EXPECT_EQ(one.outcome.iterations, 1);
  EXPECT_NEAR(one.at_error_rate.radius, 0.25, 1e-15);
}

TEST(ModeDetection, RefusesABadDetector) {
  const MarkovChain chain((Eigen::Matrix2d() << 0.9, 0.1, 0.2, 0.8).finished());
  const std::vector<Eigen::MatrixXd> cross(4, Eigen::MatrixXd::Constant(1, 1, 0.5));
  const auto refuse = [&](const Eigen::MatrixXd& Psi, const std::string& text) {
    test::ExpectInvalid([&] { (void)AssessWithDetector(chain, cross, Psi); }, text);
  };
  refuse((Eigen::Matrix2d() << 0.9, 0.1, 0.2, 0.7).finished(), "detector: row 2 sums to 0.9, expected 1");
  refuse((Eigen::Matrix2d() << 1.2, -0.2, 0.2, 0.8).finished(),
         "detector: entry (1, 1) = 1.2, expected a probability in [0, 1]");
  refuse((Eigen::Matrix2d() << 0.5, 0.5, -0.1, 1.1).finished(), "detector: entry (2, 1) = -0.1");
  refuse((Eigen::Matrix2d() << 0.5, 0.5, std::nan(""), 0.5).finished(), "detector: entry (2, 1) = nan");
  refuse(Eigen::MatrixXd::Constant(2, 3, 1.0 / 3), "detector: expected 2x2 (one row and column per mode), got 2x3");
  refuse(Eigen::MatrixXd::Identity(3, 3), "detector: expected 2x2");
  // Within 1e-9 a row is accepted and divided by its sum.
  const Eigen::MatrixXd near = (Eigen::Matrix2d() << 0.9, 0.1 + 4e-10, 0.2, 0.8).finished();
  EXPECT_NEAR(CheckDetector(near, 2).row(0).sum(), 1.0, 1e-15);
  test::ExpectInvalid(
      [&] {
        (void)AssessWithDetector(chain, {cross[0], cross[1], cross[2]}, Eigen::Matrix2d::Identity());
      },
      "expected s^2 = 4 matrices A_(i,l)");
  test::ExpectInvalid(
      [&] {
        (void)AssessWithDetector(chain, {cross[0], cross[1], Eigen::MatrixXd::Zero(2, 2), cross[3]},
                                 Eigen::Matrix2d::Identity());
      },
      "A_(2,1): expected 1x1");
  DetectionToleranceOptions bad;
  bad.resolution = 0.0;
  test::ExpectInvalid([&] { (void)FindDetectionTolerance(chain, cross, bad); },
                      "resolution: expected a number in (0, 1)");
  bad = {};
  bad.scan_points = 0;
  test::ExpectInvalid([&] { (void)FindDetectionTolerance(chain, cross, bad); }, "scan_points");
}

}  // namespace
}  // namespace mjls::core
