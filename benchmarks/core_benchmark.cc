// Kernels of mjls::core: one backward step and whole designs of LQR-DMJLS and
// RR-DMJLS, the Newton–Kleinman steady-state solver, and the mean-square
// radius (symmetric-subspace versus the full s·n² operator). The LQR recursion
// and the RR elimination run in fixed-size storage for m = 1 and n = 3 (the
// cross-check) or n = 4 (the SRPAR size).
//
//   ./build/release/benchmarks/core_benchmark --benchmark_repetitions=5 \
//       --benchmark_report_aggregates_only=true

#include <random>

#include <benchmark/benchmark.h>

#include "mjls/core/riccati.h"
#include "mjls/core/robust_regulator.h"
#include "mjls/core/stability.h"
#include "cross_check_problem.h"

namespace mjls::core {
namespace {

using test::CrossCheckSystem;

QuadraticWeights UnitWeights(int s, int n, int m) {
  return QuadraticWeights(std::vector<Eigen::MatrixXd>(s, Eigen::MatrixXd::Identity(n, n)),
                          std::vector<Eigen::MatrixXd>(s, 0.5 * Eigen::MatrixXd::Identity(m, m)));
}

void BM_LqrRecursion2000Steps(benchmark::State& state) {
  const JumpLinearSystem system = CrossCheckSystem();
  const QuadraticWeights weights = UnitWeights(2, 3, 1);
  RecursionOptions options;
  options.max_iterations = 2000;
  options.tolerance = 0.0;
  const auto terminal = ScaledIdentityTerminal(system, 1e10);
  for (auto _ : state) benchmark::DoNotOptimize(SolveLqrRecursion(system, weights, terminal, options));
  state.SetItemsProcessed(state.iterations() * 2000);
}
BENCHMARK(BM_LqrRecursion2000Steps)->Unit(benchmark::kMillisecond);

// Two modes, four states, one input (the fixed-size path of the recursion):
// the cross-check modes with a fourth, slightly unstable state coupled in.
JumpLinearSystem FourStateSystem(bool with_uncertainty = false) {
  const JumpLinearSystem three = CrossCheckSystem();
  std::vector<Eigen::MatrixXd> F, B;
  for (int i = 0; i < 2; ++i) {
    Eigen::MatrixXd Fi = Eigen::MatrixXd::Zero(4, 4), Bi(4, 1);
    Fi.topLeftCorner(3, 3) = three.F(i);
    Fi(3, 2) = 0.1;
    Fi(3, 3) = 1.02;
    Bi << three.B(i), 0.4;
    F.push_back(Fi);
    B.push_back(Bi);
  }
  if (!with_uncertainty) return JumpLinearSystem(three.chain(), F, B);
  // The cross-check uncertainty (H = e3, E_F = 0.05 e3ᵀ, E_B = 0.1), padded.
  const ModeUncertainty u{Eigen::Vector4d(0, 0, 1, 0), Eigen::RowVector4d(0, 0, 0.05, 0),
                          Eigen::MatrixXd::Constant(1, 1, 0.1)};
  return JumpLinearSystem(three.chain(), F, B, {u, u});
}

void BM_LqrRecursion2000StepsFourStates(benchmark::State& state) {
  const JumpLinearSystem system = FourStateSystem();
  const QuadraticWeights weights = UnitWeights(2, 4, 1);
  RecursionOptions options;
  options.max_iterations = 2000;
  options.tolerance = 0.0;
  const auto terminal = ScaledIdentityTerminal(system, 1e10);
  if (SolveLqrRecursion(system, weights, terminal, options).termination != Termination::kHorizonReached)
    state.SkipWithError("the four-state recursion did not run all 2000 steps");
  for (auto _ : state) benchmark::DoNotOptimize(SolveLqrRecursion(system, weights, terminal, options));
  state.SetItemsProcessed(state.iterations() * 2000);
}
BENCHMARK(BM_LqrRecursion2000StepsFourStates)->Unit(benchmark::kMillisecond);

// The hot loop of the calibration's cost function: gains at N and N + 1.
void BM_LqrAtHorizons2000StepsFourStates(benchmark::State& state) {
  const JumpLinearSystem system = FourStateSystem();
  const QuadraticWeights weights = UnitWeights(2, 4, 1);
  const auto terminal = ScaledIdentityTerminal(system, 1e10);
  for (auto _ : state) benchmark::DoNotOptimize(SolveLqrAtHorizons(system, weights, terminal, {1999, 2000}));
  state.SetItemsProcessed(state.iterations() * 2000);
}
BENCHMARK(BM_LqrAtHorizons2000StepsFourStates)->Unit(benchmark::kMillisecond);

void BM_RobustRecursion2000Steps(benchmark::State& state) {
  const JumpLinearSystem system = CrossCheckSystem();
  const QuadraticWeights weights = UnitWeights(2, 3, 1);
  RobustOptions options;
  options.mu = 1e2;
  options.recursion.max_iterations = 2000;
  options.recursion.tolerance = 0.0;
  const auto terminal = ScaledIdentityTerminal(system, 1e10);
  for (auto _ : state) benchmark::DoNotOptimize(SolveRobustRecursion(system, weights, terminal, options));
  state.SetItemsProcessed(state.iterations() * 2000);
}
BENCHMARK(BM_RobustRecursion2000Steps)->Unit(benchmark::kMillisecond);

// The SRPAR size (n = 4, m = 1, l = 1; fixed-size path of the elimination).
void BM_RobustRecursion2000StepsFourStates(benchmark::State& state) {
  const JumpLinearSystem system = FourStateSystem(true);
  const QuadraticWeights weights = UnitWeights(2, 4, 1);
  RobustOptions options;
  options.mu = 1e2;
  options.recursion.max_iterations = 2000;
  options.recursion.tolerance = 0.0;
  const auto terminal = ScaledIdentityTerminal(system, 1e10);
  if (SolveRobustRecursion(system, weights, terminal, options).termination != Termination::kHorizonReached)
    state.SkipWithError("the four-state robust recursion did not run all 2000 steps");
  for (auto _ : state) benchmark::DoNotOptimize(SolveRobustRecursion(system, weights, terminal, options));
  state.SetItemsProcessed(state.iterations() * 2000);
}
BENCHMARK(BM_RobustRecursion2000StepsFourStates)->Unit(benchmark::kMillisecond);

void BM_LqrToConvergence(benchmark::State& state) {
  const JumpLinearSystem system = CrossCheckSystem();
  const QuadraticWeights weights = UnitWeights(2, 3, 1);
  const auto terminal = ScaledIdentityTerminal(system, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(SolveLqrRecursion(system, weights, terminal));
}
BENCHMARK(BM_LqrToConvergence)->Unit(benchmark::kMicrosecond);

void BM_LqrToConvergenceFourStates(benchmark::State& state) {
  const JumpLinearSystem system = FourStateSystem();
  const QuadraticWeights weights = UnitWeights(2, 4, 1);
  const auto terminal = ScaledIdentityTerminal(system, 1.0);
  if (!SolveLqrRecursion(system, weights, terminal).converged())
    state.SkipWithError("the four-state recursion did not converge");
  for (auto _ : state) benchmark::DoNotOptimize(SolveLqrRecursion(system, weights, terminal));
}
BENCHMARK(BM_LqrToConvergenceFourStates)->Unit(benchmark::kMicrosecond);

void BM_NewtonKleinman(benchmark::State& state) {
  const JumpLinearSystem system = CrossCheckSystem();
  const QuadraticWeights weights = UnitWeights(2, 3, 1);
  for (auto _ : state) benchmark::DoNotOptimize(SolveCoupledRiccati(system, weights));
}
BENCHMARK(BM_NewtonKleinman)->Unit(benchmark::kMicrosecond);

// r_σ(𝒯) for s modes of size n: symmetric subspace (what MeanSquareRadius
// does) against the eigenvalues of the full s·n² operator.
std::pair<MarkovChain, std::vector<Eigen::MatrixXd>> RandomClosedLoop(int s, int n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  Eigen::MatrixXd P(s, s);
  for (int i = 0; i < s; ++i) {
    for (int j = 0; j < s; ++j) P(i, j) = u(rng);
    P.row(i) /= P.row(i).sum();
  }
  std::vector<Eigen::MatrixXd> A;
  for (int i = 0; i < s; ++i) A.push_back(Eigen::MatrixXd::Random(n, n) * 0.5);
  return {MarkovChain(P), A};
}

void BM_MeanSquareRadiusSymmetric(benchmark::State& state) {
  const auto [chain, A] = RandomClosedLoop(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(MeanSquareRadius(chain, A));
}
BENCHMARK(BM_MeanSquareRadiusSymmetric)->Args({2, 4})->Args({4, 5})->Unit(benchmark::kMicrosecond);

void BM_MeanSquareRadiusFullOperator(benchmark::State& state) {
  const auto [chain, A] = RandomClosedLoop(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(SpectralRadius(SecondMomentOperator(chain, A)));
}
BENCHMARK(BM_MeanSquareRadiusFullOperator)->Args({2, 4})->Args({4, 5})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mjls::core

BENCHMARK_MAIN();
