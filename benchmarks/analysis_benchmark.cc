// Kernels of the robustness study (hri/robustness.h): the mean-square radius
// (generic core::MeanSquareRadius vs the allocation-free workspace), the
// per-mode radius, and whole studies per test for 1 and 2 threads.
// Quote medians and ratios from one run (docs/STYLE.md).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "mjls/core/batch_stability.h"
#include "mjls/core/riccati.h"
#include "mjls/hri/robustness.h"
#include "mjls/hri/srpar.h"
#include "mjls/core/stability.h"
#include "srpar_fixtures.h"

namespace {

using namespace mjls::core;

// Min and max over repetitions, beside Google Benchmark's mean/median/stddev.
double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
double Max(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }
using namespace mjls::hri;

RobotParameters Robot() { return mjls::test::EstimatedRobot(); }

struct Setup {
  Eigen::MatrixXd P = mjls::test::PaperTransition();
  std::vector<HumanParameters> humans = mjls::test::PaperHumans();
  std::vector<Eigen::MatrixXd> K, A;
  Setup() {
    const JumpLinearSystem sys = BuildSrparJumpSystem(Robot(), humans, MarkovChain(P), 0.002);
    const Eigen::MatrixXd Q = Eigen::Vector4d(1.0, 250.0, 1.0, 1e7).asDiagonal();
    const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 0.5);
    RecursionOptions o;
    o.tolerance = 0.0;
    o.max_iterations = 2500;
    K = SolveLqrRecursion(sys, QuadraticWeights({Q, Q}, {R, R}), ScaledIdentityTerminal(sys, 1e10), o).K;
    for (int i = 0; i < 2; ++i)
      A.push_back(ImpedanceClosedLoop(BuildSrparDiscrete(Robot(), humans[i], 0.002), K[i],
                                      {50.0, 10.0, 0.03, ReferenceConversion::kForce}, 0.1));
  }
};

const Setup& S() {
  static const Setup s;
  return s;
}

void BM_MeanSquareRadius(benchmark::State& state) {
  const MarkovChain chain(S().P);
  for (auto _ : state) benchmark::DoNotOptimize(MeanSquareRadius(chain, S().A));
}
BENCHMARK(BM_MeanSquareRadius);


void BM_PerModeRadius(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(std::max(SpectralRadius(S().A[0]), SpectralRadius(S().A[1])));
}
BENCHMARK(BM_PerModeRadius);

// The fixed-size kernel (n = 4, s = 2) on one loop: both verdicts, and both radii.
void BM_KernelVerdicts(benchmark::State& state) {
  StabilityKernel<4, 2> kernel(S().P, 4);
  const std::vector<Eigen::Matrix4d> A = {S().A[0], S().A[1]};
  for (auto _ : state) {
    benchmark::DoNotOptimize(kernel.Decide(A).mean_square.stable);
  }
}
BENCHMARK(BM_KernelVerdicts);

void BM_KernelRadii(benchmark::State& state) {
  StabilityKernel<4, 2> kernel(S().P, 4);
  const std::vector<Eigen::Matrix4d> A = {S().A[0], S().A[1]};
  for (auto _ : state) {
    benchmark::DoNotOptimize(kernel.PerModeRadius(A));
    benchmark::DoNotOptimize(kernel.MeanSquareRadius(A));
  }
}
BENCHMARK(BM_KernelRadii);

// One study; items = tests, so the report shows time per test.
// Args: threads, verdicts only (0/1), plants, grid points per axis (grid × grid).
void BM_RobustnessStudy(benchmark::State& state) {
  RobustnessProblem problem{Robot(), S().humans, S().P, 0.002, S().K};
  RobustnessOptions o;
  o.plants = static_cast<int>(state.range(2));
  o.grid_K = o.grid_B = static_cast<int>(state.range(3));
  o.threads = static_cast<int>(state.range(0));
  o.verdicts_only = state.range(1) != 0;
  o.keep_radii = false;
  long long tests = 0;
  for (auto _ : state) {
    const RobustnessResult r = RunRobustnessStudy(problem, o);
    benchmark::DoNotOptimize(r.per_mode_stable_fraction);
    tests += r.tests;
  }
  state.SetItemsProcessed(tests);
}
BENCHMARK(BM_RobustnessStudy)
    ->ArgNames({"threads", "verdicts", "plants", "grid"})
    ->Args({1, 0, 40, 11})
    ->Args({2, 0, 40, 11})
    ->Args({1, 1, 40, 11})
    ->Args({2, 1, 40, 11})
    ->Args({1, 1, 400, 11})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// The radii path keeping every test's radii (reproduce's histograms): every
// test's r_σ(𝒯) is an eigen-solve; without kept radii (above) only the tests
// that may raise a grid point's worst radius are.
void BM_RobustnessStudyKeptRadii(benchmark::State& state) {
  RobustnessProblem problem{Robot(), S().humans, S().P, 0.002, S().K};
  RobustnessOptions o;
  o.plants = 40;
  o.grid_K = o.grid_B = 11;
  o.threads = static_cast<int>(state.range(0));
  o.keep_radii = true;
  long long tests = 0;
  for (auto _ : state) {
    const RobustnessResult r = RunRobustnessStudy(problem, o);
    benchmark::DoNotOptimize(r.mss_radius.data());
    tests += r.tests;
  }
  state.SetItemsProcessed(tests);
}
BENCHMARK(BM_RobustnessStudyKeptRadii)->ArgNames({"threads"})->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The scaling table (README "Scaling"): verdict path vs plants and grid points.
BENCHMARK(BM_RobustnessStudy)
    ->Name("BM_StudyScaling")
    ->ArgNames({"threads", "verdicts", "plants", "grid"})
    ->ArgsProduct({{1}, {1}, {10, 100, 1000}, {11}})
    ->ArgsProduct({{1}, {1}, {100}, {3, 31}})
    ->ArgsProduct({{2}, {1}, {100, 1000}, {11}})
    ->ComputeStatistics("min", Min)
    ->ComputeStatistics("max", Max)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The generic batch (core::AssessBatch) on random loops of n states and s
// modes scaled to r_σ(𝒯) ∈ [0.5, 1.5]: time per test vs n and s, both paths.
// Args: n, s, radii (0/1). Fewer loops for the large sizes (one verdict on
// s·n(n+1)/2 = 420 unknowns takes milliseconds).
void BM_AssessBatch(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), s = static_cast<int>(state.range(1));
  const int count = n * n * s > 400 ? 8 : 64;
  std::mt19937_64 rng(static_cast<std::uint64_t>(100 * n + s));
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> spread(0.5, 1.5);
  const MarkovChain chain(Eigen::MatrixXd::Constant(s, s, 1.0 / s));
  std::vector<std::vector<Eigen::MatrixXd>> loops(count, std::vector<Eigen::MatrixXd>(s, Eigen::MatrixXd(n, n)));
  for (auto& loop : loops) {
    for (auto& a : loop)
      for (Eigen::Index k = 0; k < a.size(); ++k) a(k) = g(rng);
    const double factor = std::sqrt(spread(rng) / MeanSquareRadius(chain, loop));
    for (auto& a : loop) a *= factor;
  }
  BatchStabilityOptions o;
  o.radii = state.range(2) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(AssessBatch(chain, loops, o).fallbacks);
  state.SetItemsProcessed(static_cast<long long>(state.iterations()) * count);
}
BENCHMARK(BM_AssessBatch)
    ->ArgNames({"n", "s", "radii"})
    ->ArgsProduct({{4}, {2, 4, 8}, {0, 1}})
    ->ArgsProduct({{8, 12, 20}, {2}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);
// The scaling table: the verdict path over n = 4…20 (s = 2) and s = 2…8 (n = 4, 8).
BENCHMARK(BM_AssessBatch)
    ->Name("BM_BatchScaling")
    ->ArgNames({"n", "s", "radii"})
    ->ArgsProduct({{4, 8, 12, 16, 20}, {2}, {0}})
    ->ArgsProduct({{4, 8}, {4, 6, 8}, {0}})
    ->ComputeStatistics("min", Min)
    ->ComputeStatistics("max", Max)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
