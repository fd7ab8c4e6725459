#include "mjls/core/riccati.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "mjls/core/robust_regulator.h"
#include "mjls/core/stability.h"
#include "random_problems.h"
#include "test_utils.h"

namespace mjls::core {
namespace {

using test::CompareMatrices;
using test::Tolerance;

constexpr double kTight = 1e-10;

MarkovChain Chain(std::initializer_list<std::initializer_list<double>> rows) {
  Eigen::MatrixXd P(rows.size(), rows.begin()->size());
  int r = 0;
  for (const auto& row : rows) {
    int c = 0;
    for (double v : row) P(r, c++) = v;
    ++r;
  }
  return MarkovChain(P);
}

Eigen::MatrixXd Scalar(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

using RandomProblem = test::RandomControlProblem;
// Random problem with open-loop unstable modes (spectral radius up to ~1.5).
RandomProblem MakeRandomProblem(int s, int n, int m, std::mt19937_64& rng) { return test::RandomProblem(s, n, m, rng); }

// One mode: the recursion is the ordinary discrete Riccati iteration, whose
// fixed point for x⁺ = a x + b u, cost q x² + r u² solves
// b²P² + (r(1 − a²) − q b²) P − q r = 0 (positive root), K = −abP/(r + b²P).
TEST(LqrRecursionTest, OneModeMatchesScalarDare) {
  const double a = 1.3, b = 0.7, q = 2.0, r = 0.4;
  const JumpLinearSystem system(Chain({{1.0}}), {Scalar(a)}, {Scalar(b)});
  const QuadraticWeights weights({Scalar(q)}, {Scalar(r)});
  const RecursionResult result = SolveLqrRecursion(system, weights, ScaledIdentityTerminal(system, 1.0));
  ASSERT_TRUE(result.converged()) << result.message;
  const double c1 = r * (1 - a * a) - q * b * b;
  const double P = (-c1 + std::sqrt(c1 * c1 + 4 * b * b * q * r)) / (2 * b * b);
  const double K = -a * b * P / (r + b * b * P);
  EXPECT_NEAR(result.P[0](0, 0), P, kTight * P);
  EXPECT_NEAR(result.K[0](0, 0), K, kTight * std::abs(K));
  EXPECT_LT(result.residual, 1e-13);
}

// The first backward step from P(N) = 0 gives K = 0 and P = Q; from P(N) the
// gain is eq. (6) evaluated by hand for a 2-mode scalar chain.
TEST(LqrRecursionTest, FirstStepByHand) {
  const JumpLinearSystem system(Chain({{0.6, 0.4}, {0.4, 0.6}}), {Scalar(1.1), Scalar(0.5)}, {Scalar(1.0), Scalar(2.0)});
  const QuadraticWeights weights({Scalar(1.0), Scalar(3.0)}, {Scalar(0.5), Scalar(0.5)});
  RecursionOptions options;
  options.max_iterations = 1;
  options.tolerance = 0.0;
  options.keep_sequence = true;
  const RecursionResult result = SolveLqrRecursion(system, weights, {Scalar(2.0), Scalar(4.0)}, options);
  EXPECT_EQ(result.termination, Termination::kHorizonReached);
  // Ψ_1 = 0.6·2 + 0.4·4 = 2.8, K_1 = −(1·2.8·1.1)/(0.5 + 2.8) = −0.933…
  EXPECT_NEAR(result.K[0](0, 0), -2.8 * 1.1 / 3.3, 1e-15);
  // Ψ_2 = 0.4·2 + 0.6·4 = 3.2, K_2 = −(2·3.2·0.5)/(0.5 + 4·3.2)
  EXPECT_NEAR(result.K[1](0, 0), -3.2 / 13.3, 1e-15);
  // P_1 = a²Ψ − a²Ψ²b²/S + Q.
  EXPECT_NEAR(result.P[0](0, 0), 1.21 * 2.8 - 1.21 * 2.8 * 2.8 / 3.3 + 1.0, 1e-14);
  ASSERT_EQ(result.sequence.size(), 1u);
}

TEST(LqrRecursionTest, SequenceIsInForwardTimeAndEndsAtFinalGain) {
  std::mt19937_64 rng(7);
  const RandomProblem p = MakeRandomProblem(2, 3, 1, rng);
  RecursionOptions options;
  options.max_iterations = 50;
  options.tolerance = 0.0;
  options.keep_sequence = true;
  const RecursionResult result = SolveLqrRecursion(p.system, p.weights, ScaledIdentityTerminal(p.system, 1.0), options);
  ASSERT_EQ(result.sequence.size(), 50u);
  // sequence[0] is K(0), the returned gain; sequence[49] is K(N−1), the
  // first backward step, which a 1-step run reproduces.
  EXPECT_TRUE(CompareMatrices(result.sequence[0][1], result.K[1], 0.0));
  options.max_iterations = 1;
  const RecursionResult one = SolveLqrRecursion(p.system, p.weights, ScaledIdentityTerminal(p.system, 1.0), options);
  EXPECT_TRUE(CompareMatrices(result.sequence[49][0], one.K[0], 0.0));
}

// At the fixed point the coupled Riccati residual vanishes, and the Newton
// solver agrees with the converged recursion on random problems.
TEST(CoupledRiccatiTest, NewtonAgreesWithRecursionOnRandomProblems) {
  std::mt19937_64 rng(2024);
  int compared = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int s = 2 + trial % 3, n = 2 + trial % 4, m = 1 + trial % 3;
    const RandomProblem p = MakeRandomProblem(s, n, m, rng);
    const CoupledRiccatiResult newton = SolveCoupledRiccati(p.system, p.weights);
    const RecursionResult recursion = SolveLqrRecursion(p.system, p.weights, ScaledIdentityTerminal(p.system, 0.0));
    if (!newton.converged()) continue;  // not stabilizable: covered below
    ASSERT_TRUE(recursion.converged()) << recursion.message;
    ++compared;
    EXPECT_TRUE(newton.stabilizing);
    EXPECT_LT(newton.mss_radius, 1.0);
    EXPECT_LT(newton.residual, 1e-12);
    // The recursion stops on the gain change (1e-13), P lags slightly.
    EXPECT_LT(LqrRiccatiResidual(p.system, p.weights, recursion.P), 1e-11);
    for (int i = 0; i < s; ++i) {
      EXPECT_TRUE(CompareMatrices(newton.K[i], recursion.K[i], 1e-9, Tolerance::kRelative)) << "trial " << trial;
      EXPECT_TRUE(CompareMatrices(newton.P[i], recursion.P[i], 1e-9, Tolerance::kRelative)) << "trial " << trial;
    }
    EXPECT_LE(newton.iterations, 20);
  }
  EXPECT_GE(compared, 15);
}

using test::ExpectInvalid;

// Residual of X_i = A_iᵀ(Σ_j p_ij X_j)A_i + W_i computed here, independently
// of the solver's own residual.
double LyapunovResidual(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A,
                        const std::vector<Eigen::MatrixXd>& W, const std::vector<Eigen::MatrixXd>& X) {
  double worst = 0.0;
  for (int i = 0; i < chain.num_modes(); ++i) {
    Eigen::MatrixXd Psi = Eigen::MatrixXd::Zero(X[i].rows(), X[i].cols());
    for (int j = 0; j < chain.num_modes(); ++j) Psi += chain.p(i, j) * X[j];
    worst = std::max(worst, (A[i].transpose() * Psi * A[i] + W[i] - X[i]).norm() / X[i].norm());
  }
  return worst;
}

// Random mean-square stable closed loops of several sizes: the solution
// satisfies its equations, is symmetric, and is positive definite for W ≻ 0.
TEST(CoupledLyapunovTest, ResidualOnRandomStableSystems) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 12; ++trial) {
    const int s = 1 + trial % 4, n = 1 + trial % 5;
    const RandomProblem p = MakeRandomProblem(s, n, 1, rng);
    std::vector<Eigen::MatrixXd> A, W;
    for (int i = 0; i < s; ++i) {
      A.push_back(p.system.F(i));
      W.push_back(p.weights.Q(i));
    }
    // Scale into the mean-square stable region: r_σ(𝒯) = 0.9.
    const double radius = MeanSquareRadius(p.system.chain(), A);
    for (auto& Ai : A) Ai *= std::sqrt(0.9 / radius);
    ASSERT_NEAR(MeanSquareRadius(p.system.chain(), A), 0.9, 1e-9);
    const CoupledLyapunovResult r = SolveCoupledLyapunov(p.system.chain(), A, W);
    ASSERT_EQ(static_cast<int>(r.X.size()), s);
    EXPECT_LT(LyapunovResidual(p.system.chain(), A, W, r.X), 1e-12) << "trial " << trial;
    EXPECT_LT(r.residual, 1e-12) << "trial " << trial;
    EXPECT_GT(r.rcond, 1e-6) << "trial " << trial;
    for (int i = 0; i < s; ++i) {
      EXPECT_TRUE(CompareMatrices(r.X[i], r.X[i].transpose(), 0.0));
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r.X[i]).eigenvalues().minCoeff(), 0.0);
    }
  }
}

// One mode: the ordinary discrete Lyapunov equation X = AᵀXA + W, whose
// solution is the series Σ_k (Aᵀ)ᵏ W Aᵏ (summed here until the terms vanish),
// and for a scalar x = w / (1 − a²).
TEST(CoupledLyapunovTest, OneModeIsTheDiscreteLyapunovEquation) {
  const MarkovChain one = Chain({{1.0}});
  const CoupledLyapunovResult scalar = SolveCoupledLyapunov(one, {Scalar(0.8)}, {Scalar(2.0)});
  EXPECT_NEAR(scalar.X[0](0, 0), 2.0 / (1.0 - 0.64), 1e-14 * 2.0 / 0.36);

  Eigen::MatrixXd A(3, 3), W(3, 3);
  A << 0.5, 0.2, -0.1, 0.0, -0.4, 0.3, 0.1, 0.0, 0.6;
  W << 2.0, 0.3, 0.0, 0.3, 1.0, -0.2, 0.0, -0.2, 0.5;
  Eigen::MatrixXd series = Eigen::MatrixXd::Zero(3, 3), term = W;
  for (int k = 0; k < 400 && term.norm() > 1e-300; ++k) {
    series += term;
    term = A.transpose() * term * A;
  }
  const CoupledLyapunovResult r = SolveCoupledLyapunov(one, {A}, {W});
  EXPECT_TRUE(CompareMatrices(r.X[0], series, 1e-13, Tolerance::kRelative));
  EXPECT_LT(r.residual, 1e-14);
}

// r_σ(𝒯) = 1 makes the linear system singular: reported, not thrown.
TEST(CoupledLyapunovTest, SingularEquationsAreReportedNotThrown) {
  const CoupledLyapunovResult r = SolveCoupledLyapunov(Chain({{1.0}}), {Scalar(1.0)}, {Scalar(1.0)});
  EXPECT_LT(r.rcond, 1e-12);
  EXPECT_FALSE(r.residual < 1e-6) << r.residual;
}

TEST(CoupledLyapunovTest, RefusesBadInput) {
  const MarkovChain two = Chain({{0.6, 0.4}, {0.4, 0.6}});
  const Eigen::MatrixXd I2 = 0.5 * Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd W2 = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_NO_THROW((void)SolveCoupledLyapunov(two, {I2, I2}, {W2, W2}));
  ExpectInvalid([&] { (void)SolveCoupledLyapunov(two, {I2}, {W2, W2}); }, "A: expected one matrix per mode (2), got 1");
  ExpectInvalid([&] { (void)SolveCoupledLyapunov(two, {I2, I2}, {W2}); }, "W: expected one matrix per mode (2), got 1");
  ExpectInvalid([&] { (void)SolveCoupledLyapunov(two, {Eigen::MatrixXd::Ones(2, 3), I2}, {W2, W2}); },
                "A of mode 1: expected a non-empty square matrix, got 2x3");
  ExpectInvalid([&] { (void)SolveCoupledLyapunov(two, {I2, Eigen::MatrixXd::Identity(3, 3)}, {W2, W2}); },
                "A of mode 2: expected 2x2, got 3x3");
  Eigen::MatrixXd nan = I2;
  nan(1, 0) = std::numeric_limits<double>::quiet_NaN();
  ExpectInvalid([&] { (void)SolveCoupledLyapunov(two, {I2, nan}, {W2, W2}); }, "A of mode 2: expected finite entries");
  ExpectInvalid([&] { (void)SolveCoupledLyapunov(two, {I2, I2}, {W2, Eigen::MatrixXd::Identity(3, 3)}); },
                "W of mode 2: expected 2x2, got 3x3");
  ExpectInvalid([&] { (void)SolveCoupledLyapunov(two, {I2, I2}, {nan, W2}); }, "W of mode 1: expected finite entries");
  Eigen::MatrixXd asym = W2;
  asym(0, 1) = 0.3;
  ExpectInvalid([&] { (void)SolveCoupledLyapunov(two, {I2, I2}, {W2, asym}); }, "W of mode 2: expected a symmetric matrix");
}

// SolveLqrAtHorizons runs the step of SolveLqrRecursion: the same gains, bit
// for bit, at every horizon, both for a fixed-size system (n = 4, m = 1) and
// a dynamic one (n = 5, m = 2).
TEST(LqrAtHorizonsTest, EqualsTheRecursionAtEveryHorizon) {
  std::mt19937_64 rng(11);
  for (const auto& [n, m] : std::vector<std::pair<int, int>>{{4, 1}, {5, 2}, {3, 1}}) {
    const RandomProblem p = MakeRandomProblem(2, n, m, rng);
    const auto terminal = ScaledIdentityTerminal(p.system, 1e10);
    const std::vector<int> horizons = {1, 2, 37, 200};
    const HorizonGains gains = SolveLqrAtHorizons(p.system, p.weights, terminal, horizons);
    ASSERT_EQ(gains.termination, Termination::kHorizonReached) << gains.message;
    ASSERT_EQ(gains.K.size(), horizons.size());
    for (std::size_t h = 0; h < horizons.size(); ++h) {
      RecursionOptions options;
      options.max_iterations = horizons[h];
      options.tolerance = 0.0;
      const RecursionResult r = SolveLqrRecursion(p.system, p.weights, terminal, options);
      for (int i = 0; i < 2; ++i)
        EXPECT_TRUE(CompareMatrices(gains.K[h][i], r.K[i], 0.0)) << "n " << n << ", N " << horizons[h];
    }
  }
}

TEST(LqrAtHorizonsTest, DivergenceIsReportedNotThrown) {
  const JumpLinearSystem system(Chain({{1.0}}), {Scalar(3.0)}, {Scalar(0.0)});
  const QuadraticWeights weights({Scalar(1.0)}, {Scalar(1.0)});
  // P grows by 9× per step: beyond the largest double after ~320 steps.
  const HorizonGains ok = SolveLqrAtHorizons(system, weights, ScaledIdentityTerminal(system, 1.0), {100});
  EXPECT_EQ(ok.termination, Termination::kHorizonReached);
  const HorizonGains bad = SolveLqrAtHorizons(system, weights, ScaledIdentityTerminal(system, 1.0), {100, 400});
  EXPECT_EQ(bad.termination, Termination::kDiverged);
  EXPECT_FALSE(bad.message.empty());
}

TEST(LqrAtHorizonsTest, RefusesBadInput) {
  const JumpLinearSystem system(Chain({{1.0}}), {Scalar(1.0)}, {Scalar(1.0)});
  const QuadraticWeights weights({Scalar(1.0)}, {Scalar(1.0)});
  const auto terminal = ScaledIdentityTerminal(system, 1.0);
  for (const std::vector<int>& horizons : std::vector<std::vector<int>>{{}, {0}, {5, 3}, {4, 4}})
    ExpectInvalid([&] { (void)SolveLqrAtHorizons(system, weights, terminal, horizons); },
                  "horizons: expected a strictly increasing list");
  ExpectInvalid([&] { (void)SolveLqrAtHorizons(system, weights, {Scalar(-1.0)}, {3}); },
                "terminal of mode 1: expected positive semidefinite");
}

// An unstable mode that no input reaches: the recursion's gains converge but
// P explodes, and the steady-state solver finds no stabilizing gain.
TEST(LqrRecursionTest, NotStabilizableIsReportedNotThrown) {
  Eigen::MatrixXd F(2, 2), B(2, 1);
  F << 2.0, 0.0, 0.0, 0.5;
  B << 0.0, 1.0;
  const JumpLinearSystem system(Chain({{0.5, 0.5}, {0.5, 0.5}}), {F, F}, {B, B});
  const QuadraticWeights weights({Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(2, 2)},
                                 {Scalar(1.0), Scalar(1.0)});
  const CoupledRiccatiResult newton = SolveCoupledRiccati(system, weights);
  EXPECT_EQ(newton.termination, Termination::kNotStabilizing);
  EXPECT_FALSE(newton.stabilizing);
  const RecursionResult recursion = SolveLqrRecursion(system, weights, ScaledIdentityTerminal(system, 1.0));
  // P_11 grows by 4× per step: the divergence bound 1e150 is hit after ~250 steps,
  // unless the gains converge first; either way P is not a fixed point.
  EXPECT_TRUE(recursion.termination == Termination::kDiverged ||
              MeanSquareRadius(system.chain(), ClosedLoop(system, recursion.K)) > 1.0);
  EXPECT_GT(recursion.residual, 0.1);
}

// Zero-gain plateaus (issue 23): from P(N) = I the gains of these delay chains
// are exactly 0 for the first backward steps, because the input reaches the
// costed state only after a delay. The old stopping rule (relative change of K,
// 0/0 → 0) reported "converged" after 2 steps with K = 0 and a wrong P.
// (a) x1⁺ = 1.05 x1 + x2, x2⁺ = x3, x3⁺ = u, Q = e1e1ᵀ: open-loop unstable,
//     controllable and detectable, so the fixed point has K ≠ 0 (K = 0 leaves
//     the eigenvalue 1.05); K(1) = K(2) = 0 exactly.
// (b) the 4-state shift x_i⁺ = x_{i+1}, x_4⁺ = u, Q = I, R = 1 (a small DAREX #15):
//     K = 0 is optimal, but P = diag(1, 2, 3, 4) takes 4 steps (P(2) = diag(1, 2, 3, 3)).
TEST(LqrRecursionTest, ZeroGainPlateauIsNotConvergence) {
  Eigen::MatrixXd F3(3, 3), B3 = Eigen::MatrixXd::Zero(3, 1), Q3 = Eigen::MatrixXd::Zero(3, 3);
  F3 << 1.05, 1, 0, 0, 0, 1, 0, 0, 0;
  B3(2, 0) = 1.0;
  Q3(0, 0) = 1.0;
  const JumpLinearSystem delay(Chain({{1.0}}), {F3}, {B3});
  const QuadraticWeights delay_weights({Q3}, {Scalar(1.0)});
  const RecursionResult a = SolveLqrRecursion(delay, delay_weights, ScaledIdentityTerminal(delay, 1.0));
  ASSERT_TRUE(a.converged()) << a.message;
  EXPECT_GT(a.iterations, 3);
  EXPECT_LT(a.residual, 1e-12);
  EXPECT_GT(a.K[0].norm(), 0.1);
  EXPECT_LT(SpectralRadius(F3 + B3 * a.K[0]), 1.0);
  EXPECT_LT(LqrRiccatiResidual(delay, delay_weights, a.P), 1e-12);

  Eigen::MatrixXd F4 = Eigen::MatrixXd::Zero(4, 4), B4 = Eigen::MatrixXd::Zero(4, 1);
  for (int r = 0; r < 3; ++r) F4(r, r + 1) = 1.0;
  B4(3, 0) = 1.0;
  const JumpLinearSystem shift(Chain({{1.0}}), {F4}, {B4});
  const QuadraticWeights shift_weights({Eigen::MatrixXd::Identity(4, 4)}, {Scalar(1.0)});
  const RecursionResult b = SolveLqrRecursion(shift, shift_weights, ScaledIdentityTerminal(shift, 1.0));
  ASSERT_TRUE(b.converged()) << b.message;
  EXPECT_TRUE(CompareMatrices(b.P[0], Eigen::Vector4d(1, 2, 3, 4).asDiagonal().toDenseMatrix(), 1e-14));
  EXPECT_EQ(b.residual, 0.0);
  EXPECT_EQ(b.K[0].norm(), 0.0);
}

// No fixed point at all (x⁺ = x + 0·u, q = 1: P(k) = P(N) + k): the gains are
// 0 at every step, P grows without bound, and that is not convergence.
TEST(LqrRecursionTest, GrowingCostWithZeroGainsIsNotConvergence) {
  const JumpLinearSystem system(Chain({{1.0}}), {Scalar(1.0)}, {Scalar(0.0)});
  const QuadraticWeights weights({Scalar(1.0)}, {Scalar(1.0)});
  RecursionOptions options;
  options.max_iterations = 1000;
  const RecursionResult result = SolveLqrRecursion(system, weights, ScaledIdentityTerminal(system, 1.0), options);
  EXPECT_EQ(result.termination, Termination::kMaxIterations) << result.message;
  EXPECT_EQ(result.iterations, 1000);
  EXPECT_NEAR(result.P[0](0, 0), 1001.0, 1e-9);
  EXPECT_NEAR(result.residual, 1.0 / 1001.0, 1e-15);
}

// The general weights (issue 23). Helpers: the weights of a problem with S and β attached.
std::vector<Eigen::MatrixXd> Modes(const RandomProblem& p, bool q) {
  std::vector<Eigen::MatrixXd> out;
  for (int i = 0; i < p.system.num_modes(); ++i) out.push_back(q ? p.weights.Q(i) : p.weights.R(i));
  return out;
}

// A discount β is the undiscounted cost of (√β F, √β B) (SciPy and MATLAB have no β; the
// standard reduction): the same bits on the recursion (fixed sizes and dynamic), the same P
// and K from Newton–Kleinman, whose mss_radius is that of the undiscounted loop F + BK.
TEST(GeneralWeightsTest, DiscountIsTheScaledSystem) {
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 2 + trial % 3, m = 1 + trial / 3;  // (2..4, 1) fixed sizes, then dynamic
    const RandomProblem p = test::RandomProblem(2, n, m, rng, {0.8, false, 0.5});  // stabilizable
    const double beta = 0.81, root = std::sqrt(beta);
    std::vector<Eigen::MatrixXd> F, B;
    for (int i = 0; i < 2; ++i) {
      F.push_back(root * p.system.F(i));
      B.push_back(root * p.system.B(i));
    }
    const JumpLinearSystem scaled(p.system.chain(), F, B);
    const QuadraticWeights discounted = QuadraticWeights::General(Modes(p, true), Modes(p, false), {}, beta);
    const auto terminal = ScaledIdentityTerminal(p.system, 1e10);
    const RecursionResult a = SolveLqrRecursion(p.system, discounted, terminal);
    const RecursionResult b = SolveLqrRecursion(scaled, p.weights, terminal);
    EXPECT_EQ(a.iterations, b.iterations);
    for (int i = 0; i < 2; ++i) {
      EXPECT_TRUE(CompareMatrices(a.P[i], b.P[i], 0.0)) << "trial " << trial;
      EXPECT_TRUE(CompareMatrices(a.K[i], b.K[i], 0.0)) << "trial " << trial;
    }
    const CoupledRiccatiResult na = SolveCoupledRiccati(p.system, discounted);
    const CoupledRiccatiResult nb = SolveCoupledRiccati(scaled, p.weights);
    ASSERT_TRUE(nb.converged()) << nb.message;
    for (int i = 0; i < 2; ++i) EXPECT_TRUE(CompareMatrices(na.P[i], nb.P[i], 0.0)) << "trial " << trial;
    EXPECT_NEAR(na.mss_radius, MeanSquareRadius(p.system.chain(), ClosedLoop(p.system, na.K)), 1e-14);
    EXPECT_NEAR(nb.mss_radius, MeanSquareRadius(p.system.chain(), ClosedLoop(scaled, nb.K)), 1e-14);
  }
}

// A cross term S (MATLAB dlqr's N; cost xᵀQx + 2xᵀSu + uᵀRu) is the standard problem
// of F̃ = F − BR⁻¹Sᵀ, Q̃ = Q − SR⁻¹Sᵀ under u = v − R⁻¹Sᵀx: K = K̃ − R⁻¹Sᵀ (u = K x), same P.
// S small enough that Q̃ stays positive definite.
TEST(GeneralWeightsTest, CrossTermIsTheShiftedProblem) {
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 2 + trial % 3, m = 1 + trial / 3;
    const RandomProblem p = test::RandomProblem(2, n, m, rng, {0.8, false, 0.5});
    std::vector<Eigen::MatrixXd> S, F, Q, shift;
    for (int i = 0; i < 2; ++i) {
      S.push_back(Eigen::MatrixXd::NullaryExpr(n, m, [&] { return u(rng); }));
      const Eigen::MatrixXd RinvSt = p.weights.R(i).llt().solve(S[i].transpose());
      F.push_back(p.system.F(i) - p.system.B(i) * RinvSt);
      Eigen::MatrixXd q = p.weights.Q(i) - S[i] * RinvSt;
      Q.push_back(0.5 * (q + q.transpose()));
      shift.push_back(RinvSt);
    }
    const QuadraticWeights cross = QuadraticWeights::General(Modes(p, true), Modes(p, false), S);
    const JumpLinearSystem shifted(p.system.chain(), F,
                                   {p.system.B(0), p.system.B(1)});
    const QuadraticWeights plain(Q, Modes(p, false));
    const CoupledRiccatiResult a = SolveCoupledRiccati(p.system, cross);
    const CoupledRiccatiResult b = SolveCoupledRiccati(shifted, plain);
    ASSERT_TRUE(a.converged()) << a.message;
    ASSERT_TRUE(b.converged()) << b.message;
    EXPECT_LE(a.relative_residual, 1e-13);
    const RecursionResult r = SolveLqrRecursion(p.system, cross, ScaledIdentityTerminal(p.system, 1e10));
    ASSERT_TRUE(r.converged()) << r.message;
    for (int i = 0; i < 2; ++i) {
      EXPECT_TRUE(CompareMatrices(a.P[i], b.P[i], kTight, Tolerance::kRelative)) << "trial " << trial;
      EXPECT_TRUE(CompareMatrices(a.K[i], b.K[i] - shift[i], kTight, Tolerance::kRelative)) << "trial " << trial;
      EXPECT_TRUE(CompareMatrices(r.P[i], a.P[i], kTight, Tolerance::kRelative)) << "trial " << trial;
      EXPECT_TRUE(CompareMatrices(r.K[i], a.K[i], kTight, Tolerance::kRelative)) << "trial " << trial;
    }
    EXPECT_LE(LqrRiccatiResidual(p.system, cross, a.P), 1e-12);
  }
}

// R singular where R + BᵀΨB is singular too (mode 2 has R = 0 and no input): refused there, naming
// the mode, by the recursion (kDiverged) and by Newton–Kleinman (no gain); the robust regulator
// refuses general weights outright.
TEST(GeneralWeightsTest, SingularGainWeightIsReportedNamingTheMode) {
  const JumpLinearSystem system(Chain({{0.5, 0.5}, {0.5, 0.5}}), {Scalar(0.5), Scalar(0.5)},
                                {Scalar(1.0), Scalar(0.0)});
  const QuadraticWeights weights = QuadraticWeights::General({Scalar(1.0), Scalar(1.0)}, {Scalar(1.0), Scalar(0.0)});
  const RecursionResult r = SolveLqrRecursion(system, weights, ScaledIdentityTerminal(system, 1.0));
  EXPECT_EQ(r.termination, Termination::kDiverged);
  EXPECT_NE(r.message.find("R + BᵀΨB of mode 2 is not positive definite"), std::string::npos) << r.message;
  const CoupledRiccatiResult n = SolveCoupledRiccati(system, weights);
  EXPECT_EQ(n.termination, Termination::kNotStabilizing);
  EXPECT_NE(n.message.find("R + BᵀΨB was not positive definite"), std::string::npos) << n.message;
  // R = 0 in mode 2 with an input is fine (R + BᵀΨB > 0), as SciPy's DAREX #3.
  const JumpLinearSystem reached(system.chain(), {Scalar(0.5), Scalar(1.5)}, {Scalar(1.0), Scalar(1.0)});
  const CoupledRiccatiResult ok = SolveCoupledRiccati(reached, weights);
  EXPECT_TRUE(ok.converged()) << ok.message;
  EXPECT_LE(ok.relative_residual, 1e-14);
  ModeUncertainty none{Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1)};
  const JumpLinearSystem uncertain(system.chain(), {Scalar(0.5), Scalar(1.5)}, {Scalar(1.0), Scalar(1.0)},
                                   {none, none});
  const QuadraticWeights cross = QuadraticWeights::General({Scalar(1.0), Scalar(1.0)}, {Scalar(1.0), Scalar(1.0)},
                                                           {Scalar(0.1), Scalar(0.1)});
  ExpectInvalid([&] { (void)SolveRobustRecursion(uncertain, cross, ScaledIdentityTerminal(uncertain, 1.0)); },
                "S: the robust regulator supports no cross term");
}

TEST(LqrRecursionTest, DivergenceDetected) {
  // With a tiny divergence bound the growing P trips it.
  const JumpLinearSystem system(Chain({{1.0}}), {Scalar(3.0)}, {Scalar(0.0)});
  const QuadraticWeights weights({Scalar(1.0)}, {Scalar(1.0)});
  RecursionOptions options;
  options.divergence_bound = 1e6;
  options.tolerance = 0.0;
  options.max_iterations = 1000;
  const RecursionResult result = SolveLqrRecursion(system, weights, ScaledIdentityTerminal(system, 1.0), options);
  EXPECT_EQ(result.termination, Termination::kDiverged);
  EXPECT_LT(result.iterations, 10);
}

TEST(LqrRecursionTest, RefusesBadInput) {
  const JumpLinearSystem system(Chain({{1.0}}), {Scalar(1.0)}, {Scalar(1.0)});
  const QuadraticWeights weights({Scalar(1.0)}, {Scalar(1.0)});
  RecursionOptions options;
  options.max_iterations = 0;
  EXPECT_THROW((void)SolveLqrRecursion(system, weights, {Scalar(1.0)}, options), std::invalid_argument);
  ExpectInvalid([&] { (void)SolveLqrRecursion(system, weights, {Scalar(-1.0)}); },
                "terminal of mode 1: expected positive semidefinite");
  const JumpLinearSystem two(Chain({{0.5, 0.5}, {0.5, 0.5}}), {Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(2, 2)},
                             {Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(2, 1)});
  const QuadraticWeights two_weights({Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(2, 2)},
                                     {Scalar(1.0), Scalar(1.0)});
  Eigen::MatrixXd asym = Eigen::MatrixXd::Identity(2, 2);
  asym(1, 0) = 0.5;
  ExpectInvalid([&] { (void)SolveLqrRecursion(two, two_weights, {Eigen::MatrixXd::Identity(2, 2), asym}); },
                "terminal of mode 2: expected a symmetric matrix");
  EXPECT_THROW((void)SolveLqrRecursion(system, weights, {Scalar(1.0), Scalar(1.0)}), std::invalid_argument);
  const QuadraticWeights wrong({Eigen::MatrixXd::Identity(2, 2)}, {Scalar(1.0)});
  EXPECT_THROW((void)SolveLqrRecursion(system, wrong, {Scalar(1.0)}), std::invalid_argument);
}

}  // namespace
}  // namespace mjls::core

namespace mjls::core {
namespace {

// IsValid(nullptr) answers without writing the reason anywhere, and names core's own fields.
TEST(Options, IsValidIsNullSafeAndNamesItsOwnFields) {
  RecursionOptions r;
  r.max_iterations = 0;
  EXPECT_FALSE(r.IsValid(nullptr));
  std::string why;
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_EQ(why.rfind("max_iterations:", 0), 0u) << why;
  CoupledRiccatiOptions c;
  c.tolerance = 0.0;
  EXPECT_FALSE(c.IsValid(nullptr));
  RobustOptions o;
  o.mu = -1.0;
  EXPECT_FALSE(o.IsValid(nullptr));
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("mu:", 0), 0u) << why;
}

}  // namespace
}  // namespace mjls::core
