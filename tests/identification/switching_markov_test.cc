// Unlabeled identification on logs whose mode sequence is a genuine per-step
// Markov chain (geometric dwell times, many short visits; issue 28), two and
// three modes, two robots, force noise and outliers: SelectModeCount finds
// the number of modes, the parameters within 5 %, at least 95 % of the
// samples' labels and each mode's mean dwell within 30 % of the logs' own.
// Label `slow` (about a minute per case).

#include <algorithm>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "identification_fixtures.h"
#include "mjls/core/markov_chain.h"
#include "mjls/identification/switching.h"
#include "mjls/identification/synthetic.h"

namespace mjls::identification {
namespace {

constexpr double kParameterTolerance = 0.05;
constexpr double kLabelAccuracy = 0.95;
constexpr double kDwellTolerance = 0.30;

struct MarkovCase {
  std::string name;
  hri::RobotParameters robot;
  std::vector<hri::HumanParameters> human;
  std::vector<double> mean_dwell;  ///< s per mode
  std::vector<std::uint64_t> seeds;  ///< one 60 s log each
};

// The case's name in test listings (instead of its bytes).
void PrintTo(const MarkovCase& c, std::ostream* os) { *os << c.name; }

// The sample log a run like `mjls simulate --mean-dwell D --encoder-counts 16384
// --force-noise 1 --outlier-rate 0.005 --outlier-magnitude 40 --initial-mode 0` writes.
ExperimentLog MarkovLog(const MarkovCase& c, std::uint64_t seed) {
  const int s = static_cast<int>(c.human.size());
  Eigen::MatrixXd jumps = Eigen::MatrixXd::Constant(s, s, 1.0 / (s - 1));
  jumps.diagonal().setZero();
  const Eigen::VectorXd dwell = Eigen::Map<const Eigen::VectorXd>(c.mean_dwell.data(), s);
  SyntheticLogOptions o;  // ModeSwitching::kPerStep
  o.duration = 60.0;
  o.seed = seed;
  o.initial_mode = 0;
  o.encoder_resolution = 2.0 * M_PI / 16384;
  o.force_noise = 1.0;
  o.outlier_rate = 0.005;
  o.outlier_magnitude = 40.0;
  return SimulateLog(c.robot, c.human, core::PerStepChain(jumps, dwell, 1.0 / o.sample_rate), o);
}

// Mean length of the true runs of each mode over the logs (s), the dwell the
// logs hold (its spread around the chain's own is ~15 % with ~40 visits).
std::vector<double> TrueDwell(const std::vector<ExperimentLog>& logs, int s) {
  std::vector<double> samples(s, 0.0), runs(s, 0.0);
  for (const auto& log : logs) {
    for (std::size_t k = 0; k < log.size(); ++k) {
      samples[log.mode[k] - 1] += 1.0;
      if (k == 0 || log.mode[k] != log.mode[k - 1]) runs[log.mode[k] - 1] += 1.0;
    }
  }
  const double h = logs[0].t[1] - logs[0].t[0];
  std::vector<double> dwell(s);
  for (int m = 0; m < s; ++m) dwell[m] = samples[m] / runs[m] * h;
  return dwell;
}

class MarkovSwitching : public ::testing::TestWithParam<MarkovCase> {};

TEST_P(MarkovSwitching, ModesAutoFindsModesParametersLabelsAndDwell) {
  const MarkovCase& c = GetParam();
  const int s = static_cast<int>(c.human.size());
  std::vector<ExperimentLog> logs;
  for (std::uint64_t seed : c.seeds) logs.push_back(MarkovLog(c, seed));
  const ModeSelection sel = SelectModeCount(logs, c.robot, {}, {}, 4);
  for (const auto& row : sel.table) {
    std::printf("%s: S = %d, BIC %.8g%s%s\n", c.name.c_str(), row.modes, row.bic, row.fitted ? "" : ", not fitted: ",
                row.reason.c_str());
  }
  ASSERT_EQ(sel.best, s) << sel.result.failure;
  const SwitchingResult& r = sel.result;
  ASSERT_EQ(r.fit.modes.size(), static_cast<std::size_t>(s));
  // Truth in K_h order: decoded mode n is the n-th smallest K_h.
  std::vector<int> by_k(s);
  for (int m = 0; m < s; ++m) by_k[m] = m;
  std::sort(by_k.begin(), by_k.end(), [&](int a, int b) { return c.human[a].K_h < c.human[b].K_h; });
  std::vector<int> true_to_decoded(s);
  for (int n = 0; n < s; ++n) true_to_decoded[by_k[n]] = n + 1;
  const std::vector<double> dwell = TrueDwell(logs, s);
  for (int n = 0; n < s; ++n) {
    const hri::HumanParameters& truth = c.human[by_k[n]];
    const hri::HumanParameters& est = r.fit.modes[n].estimate;
    EXPECT_NEAR(est.J_h, truth.J_h, kParameterTolerance * truth.J_h) << c.name << " mode " << n + 1;
    EXPECT_NEAR(est.C_h, truth.C_h, kParameterTolerance * truth.C_h) << c.name << " mode " << n + 1;
    EXPECT_NEAR(est.K_h, truth.K_h, kParameterTolerance * truth.K_h) << c.name << " mode " << n + 1;
    const double d = dwell[by_k[n]];
    EXPECT_NEAR(r.chain.mean_dwell(n), d, kDwellTolerance * d) << c.name << " mode " << n + 1;
    std::printf("%s: mode %d: K_h %.4g (truth %.4g), mean dwell %.3f s [%.3f, %.3f], decoded runs %.3f s, "
                "logs %.3f s\n",
                c.name.c_str(), n + 1, est.K_h, truth.K_h, r.chain.mean_dwell(n), r.chain.mean_dwell_lower(n),
                r.chain.mean_dwell_upper(n), r.dwell_time_s[n], d);
  }
  long right = 0, total = 0;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    for (std::size_t k = 0; k < logs[i].size(); ++k) {
      right += r.labels[i].mode[k] == true_to_decoded[logs[i].mode[k] - 1];
      ++total;
    }
  }
  const double accuracy = static_cast<double>(right) / total;
  std::printf("%s: %.2f %% of the labels right, %d short runs (%d samples) left out of the refit, %d re-seeds\n",
              c.name.c_str(), 100.0 * accuracy, r.short_runs, r.short_run_samples, r.reseeds);
  EXPECT_GE(accuracy, kLabelAccuracy) << c.name;
}

const hri::RobotParameters kSecondRobot = LoadSideRobot(0.08, 0.8, 0.12);

INSTANTIATE_TEST_SUITE_P(
    PerStepChains, MarkovSwitching,
    ::testing::Values(
        // Before issue 28 `--modes auto` stopped at S = 3 (smallest BIC, a decoded mode without data).
        MarkovCase{"TwoModesDefaultRobot", kRobot, kHuman, {0.9, 0.9}, {33, 34}},
        MarkovCase{"ThreeModesSecondRobot",
                   kSecondRobot,
                   {{0.015, 0.4, 15.0}, {0.04, 1.5, 60.0}, {0.07, 4.0, 190.0}},
                   {0.9, 1.2, 2.0},
                   {31, 32}},
        MarkovCase{"TwoModesSecondRobot", kSecondRobot, {{0.05, 2.5, 120.0}, {0.015, 0.6, 25.0}}, {1.6, 0.9}, {41, 42}},
        MarkovCase{"ThreeModesDefaultRobot",
                   kRobot,
                   {{0.06, 3.5, 150.0}, {0.03, 1.2, 45.0}, {0.012, 0.3, 12.0}},
                   {1.0, 1.5, 0.9},
                   {51, 52}}),
    [](const ::testing::TestParamInfo<MarkovCase>& info) { return info.param.name; });

}  // namespace
}  // namespace mjls::identification
