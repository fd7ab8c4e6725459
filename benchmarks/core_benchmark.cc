// Kernels of mjls::core: one backward step and whole designs of LQR-DMJLS and
// RR-DMJLS, the Newton–Kleinman steady-state solver, and the mean-square
// radius (symmetric-subspace versus the full s·n² operator).
//
//   ./build/release/benchmarks/core_benchmark --benchmark_repetitions=5 \
//       --benchmark_report_aggregates_only=true

#include <random>

#include <benchmark/benchmark.h>

#include "mjls/core/riccati.h"
#include "mjls/core/robust_regulator.h"
#include "mjls/core/stability.h"

namespace mjls::core {
namespace {

// The DESIGN.md cross-check problem (n = 3, m = 1, two modes).
JumpLinearSystem CrossCheckSystem() {
  Eigen::MatrixXd P(2, 2);
  P << 0.6, 0.4, 0.4, 0.6;
  Eigen::MatrixXd F1(3, 3), F2(3, 3), B1(3, 1), B2(3, 1);
  F1 << 0.9, 0.1, 0, 0, 0.8, 0.2, 0.1, 0, 1.01;
  F2 << 1.02, 0, 0.1, 0.1, 0.7, 0, 0, 0.2, 0.95;
  B1 << 0, 0.5, 1;
  B2 << 0.3, 0, 1;
  ModeUncertainty u{Eigen::Vector3d(0, 0, 1), Eigen::RowVector3d(0, 0, 0.05), Eigen::MatrixXd::Constant(1, 1, 0.1)};
  return JumpLinearSystem(MarkovChain(P), {F1, F2}, {B1, B2}, {u, u});
}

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

void BM_LqrToConvergence(benchmark::State& state) {
  const JumpLinearSystem system = CrossCheckSystem();
  const QuadraticWeights weights = UnitWeights(2, 3, 1);
  const auto terminal = ScaledIdentityTerminal(system, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(SolveLqrRecursion(system, weights, terminal));
}
BENCHMARK(BM_LqrToConvergence)->Unit(benchmark::kMicrosecond);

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
