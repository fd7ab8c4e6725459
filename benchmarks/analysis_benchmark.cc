// Kernels of the robustness study (hri/robustness.h): the mean-square radius
// (generic core::MeanSquareRadius vs the allocation-free workspace), the
// per-mode radius, and whole studies per test for 1 and 2 threads.
// Quote medians and ratios from one run (docs/STYLE.md).

#include <benchmark/benchmark.h>

#include "mjls/core/riccati.h"
#include "mjls/hri/robustness.h"
#include "mjls/hri/srpar.h"
#include "mjls/core/stability.h"
#include "srpar_fixtures.h"

namespace {

using namespace mjls::core;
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

// One study; items = tests, so the report shows time per test.
void BM_RobustnessStudy(benchmark::State& state) {
  RobustnessProblem problem{Robot(), S().humans, S().P, 0.002, S().K};
  RobustnessOptions o;
  o.plants = 40;
  o.grid_K = 11;
  o.grid_B = 11;
  o.threads = static_cast<int>(state.range(0));
  o.keep_radii = false;
  long long tests = 0;
  for (auto _ : state) {
    const RobustnessResult r = RunRobustnessStudy(problem, o);
    benchmark::DoNotOptimize(r.per_mode_stable_fraction);
    tests += r.tests;
  }
  state.SetItemsProcessed(tests);
}
BENCHMARK(BM_RobustnessStudy)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
