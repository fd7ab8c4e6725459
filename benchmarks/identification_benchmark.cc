// Time of a fit (equation-error start + Ceres output-error rounds + covariance)
// against the log length, on a noisy two-mode 500 Hz log of the paper's human
// modes (encoder quantization, 1 N force noise, 0.5% spikes, one 0.3 s gap).
// Also the log reader and the simulator, for scale.

#include <sstream>
#include <vector>

#include <benchmark/benchmark.h>

#include "mjls/hri/srpar.h"
#include "mjls/identification/identify.h"
#include "mjls/identification/log.h"
#include "mjls/identification/switching.h"
#include "mjls/identification/synthetic.h"

namespace {

using namespace mjls::identification;

// The load side of scenarios/identification_example.yaml (all identification uses).
mjls::hri::RobotParameters LoadSide() {
  mjls::hri::RobotParameters robot;
  robot.J_plat = 0.05;
  robot.C_plat = 0.5;
  robot.jacobian = 0.1;
  return robot;
}

const mjls::hri::RobotParameters kRobot = LoadSide();
const std::vector<mjls::hri::HumanParameters> kHuman = {{0.08, 5.0, 200.0}, {0.02, 0.5, 20.0}};

ExperimentLog MakeLog(double seconds) {
  Eigen::MatrixXd P(2, 2);
  P << 0.6, 0.4, 0.4, 0.6;
  SyntheticLogOptions o;
  o.switching = ModeSwitching::kSegments;  // the dwell segments the numbers were measured with
  o.duration = seconds;
  o.seed = 42;
  o.encoder_resolution = 2.0 * M_PI / 16384;
  o.force_noise = 1.0;
  o.outlier_rate = 0.005;
  o.gaps = 1;
  return SimulateLog(kRobot, kHuman, P, o);
}

// Argument: logged seconds at 500 Hz.
void BM_IdentifyFit(benchmark::State& state) {
  const ExperimentLog log = MakeLog(static_cast<double>(state.range(0)));
  for (auto _ : state) {
    IdentificationResult r = Identify({log}, kRobot);
    benchmark::DoNotOptimize(r);
  }
  state.counters["samples"] = static_cast<double>(log.size());
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(log.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_IdentifyFit)->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Arg(160)->Unit(benchmark::kMillisecond);

void BM_IdentifyFitWhiteCovariance(benchmark::State& state) {
  const ExperimentLog log = MakeLog(static_cast<double>(state.range(0)));
  IdentificationOptions options;
  options.covariance = CovarianceModel::kWhite;
  for (auto _ : state) {
    IdentificationResult r = Identify({log}, kRobot, options);
    benchmark::DoNotOptimize(r);
  }
  state.counters["samples"] = static_cast<double>(log.size());
}
BENCHMARK(BM_IdentifyFitWhiteCovariance)->Arg(20)->Arg(80)->Unit(benchmark::kMillisecond);

// Without the mode column: HMM/EM for two modes (6 initialisations), Viterbi,
// then the output-error fit of the decoded segments. Argument: seconds at 500 Hz.
void BM_IdentifySwitching(benchmark::State& state) {
  Eigen::MatrixXd P(2, 2);
  P << 0.0, 1.0, 1.0, 0.0;
  SyntheticLogOptions o;
  o.switching = ModeSwitching::kSegments;  // the dwell segments the numbers were measured with
  o.duration = static_cast<double>(state.range(0));
  o.seed = 43;
  o.segment_min = 0.8;
  o.segment_max = 3.0;
  o.encoder_resolution = 2.0 * M_PI / 16384;
  o.force_noise = 2.0;
  o.outlier_rate = 0.005;
  const ExperimentLog log = SimulateLog(kRobot, kHuman, P, o);
  IdentificationOptions options;
  options.num_threads = 1;
  SwitchingOptions switching;
  switching.num_modes = 2;
  for (auto _ : state) {
    SwitchingResult r = IdentifySwitching({log}, kRobot, options, switching);
    benchmark::DoNotOptimize(r);
  }
  state.counters["samples"] = static_cast<double>(log.size());
}
BENCHMARK(BM_IdentifySwitching)->Arg(30)->Arg(60)->Unit(benchmark::kMillisecond);

void BM_ParseLogCsv(benchmark::State& state) {
  const std::string text = FormatLogCsv(MakeLog(static_cast<double>(state.range(0))));
  for (auto _ : state) {
    std::istringstream in(text);
    ExperimentLog log = ParseLogCsv(in, "bench.csv");
    benchmark::DoNotOptimize(log);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_ParseLogCsv)->Arg(20)->Arg(80)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
