// Coverage of identify's intervals on logs of an independent simulator
// (independent_log_simulator.h: fine-step RK4 on continuous inputs, not the
// library's generator or integrator) with the noise structures of real logs
// (issue 27): a 16384-count encoder plus angle noise, ω_l logged with noise,
// 2 N force noise with 0.5 % outliers of ±40 N (repaired by the Hampel filter),
// a 0.3 s gap and a logged voluntary torque. CTest label `slow`.
//
// Per interval the standardized error z = (log θ̂ − log θ)/s_log and whether
// the 95 % interval holds θ; per mode the joint region
// (log θ̂ − log θ)ᵀ Σ⁻¹ (log θ̂ − log θ) ≤ χ²₃(0.95) = 7.8147.
//
// The table of docs/identification.md ("Where the shortfall came from"), one
// noise structure at a time, is printed by the disabled test:
//   build/release/tests/identification/identification_independent_coverage_test \
//     --gtest_also_run_disabled_tests --gtest_filter='*NoiseStructures*'

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "independent_log_simulator.h"
#include "mjls/identification/identify.h"
#include "mjls/identification/switching.h"

namespace mjls::identification {
namespace {

using testing::IndependentLogSpec;
using testing::SimulateIndependentLog;

constexpr double kChi2Dof3At95 = 7.814727903251178;
constexpr double kZ95 = 1.959963984540054;

struct Study {
  int inside = 0, total = 0;              // 95 % intervals holding the truth
  int joint_inside = 0, joint_total = 0;  // per-mode 3-parameter regions
  double sum_z2 = 0.0, max_abs_z = 0.0;
  int failed = 0;                         // modes without a covariance
  double Coverage() const { return total > 0 ? static_cast<double>(inside) / total : 0.0; }
  double JointCoverage() const { return joint_total > 0 ? static_cast<double>(joint_inside) / joint_total : 0.0; }
  double RmsZ() const { return total > 0 ? std::sqrt(sum_z2 / total) : 0.0; }
  void Add(const Study& o) {
    inside += o.inside;
    total += o.total;
    joint_inside += o.joint_inside;
    joint_total += o.joint_total;
    sum_z2 += o.sum_z2;
    max_abs_z = std::max(max_abs_z, o.max_abs_z);
    failed += o.failed;
  }
};

Study Score(const IdentificationResult& r, const std::vector<hri::HumanParameters>& truth) {
  Study st;
  for (const ModeEstimate& m : r.modes) {
    if (!m.covariance_ok) {
      ++st.failed;
      continue;
    }
    const hri::HumanParameters& t = truth[m.mode - 1];
    const double tv[3] = {t.J_h, t.C_h, t.K_h};
    const double ev[3] = {m.estimate.J_h, m.estimate.C_h, m.estimate.K_h};
    Eigen::Vector3d d;
    Eigen::Matrix3d S;
    for (int a = 0; a < 3; ++a) {
      d(a) = std::log(ev[a] / tv[a]);
      for (int b = 0; b < 3; ++b) S(a, b) = m.log_covariance[a][b];
      const double z = d(a) / std::sqrt(S(a, a));
      st.sum_z2 += z * z;
      st.max_abs_z = std::max(st.max_abs_z, std::abs(z));
      st.inside += m.ci95[a][0] <= tv[a] && tv[a] <= m.ci95[a][1];
      ++st.total;
    }
    const double q = d.dot(S.ldlt().solve(d));
    st.joint_inside += q <= kChi2Dof3At95;
    ++st.joint_total;
  }
  return st;
}

// Identifies `logs` independent logs (seeds first_seed, …) of `spec` once per
// covariance model, logs spread over the machine's threads; `unlabeled`: the
// mode column is dropped and the modes decoded (IdentifySwitching, 2 modes,
// numbered by increasing K_h, as the truth is then sorted).
std::vector<Study> RunStudy(IndependentLogSpec spec, const std::vector<CovarianceModel>& models, int logs,
                            std::uint64_t first_seed, bool unlabeled = false) {
  std::vector<Study> out(models.size());
  std::mutex mutex;
  int next = 0;
  auto worker = [&]() {
    for (;;) {
      int i;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (next >= logs) return;
        i = next++;
      }
      IndependentLogSpec s = spec;
      s.seed = first_seed + i;
      testing::IndependentLog log = SimulateIndependentLog(s);
      hri::RobotParameters robot;
      robot.J_plat = s.J_plat;
      robot.C_plat = s.C_plat;
      robot.jacobian = s.jacobian;
      if (unlabeled) {
        std::fill(log.log.mode.begin(), log.log.mode.end(), 1);
        log.log.has_mode = false;
        std::sort(log.truth.begin(), log.truth.end(),
                  [](const hri::HumanParameters& a, const hri::HumanParameters& b) { return a.K_h < b.K_h; });
      }
      for (std::size_t c = 0; c < models.size(); ++c) {
        IdentificationOptions o;
        o.covariance = models[c];
        SwitchingOptions sw;
        sw.num_modes = static_cast<int>(s.modes.size());
        const Study st = unlabeled ? Score(IdentifySwitching({log.log}, robot, o, sw).fit, log.truth)
                                   : Score(Identify({log.log}, robot, o), log.truth);
        std::lock_guard<std::mutex> lock(mutex);
        out[c].Add(st);
      }
    }
  };
  const int threads = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return out;
}

// Every structure of the issue at once.
IndependentLogSpec IssueLogs() {
  IndependentLogSpec s;
  s.encoder_counts = 16384;
  s.phi_noise = 5e-5;
  s.log_omega = true;
  s.omega_noise = 0.02;
  s.force_noise = 2.0;
  s.outlier_rate = 0.005;
  s.outlier_magnitude = 40.0;
  s.gap_duration = 0.3;
  s.tau_amplitude = 1.5;
  return s;
}

void Print(const std::string& name, CovarianceModel model, const Study& st) {
  std::printf("| %s | %s | %d/%d = %.1f %% | %.2f | %.2f | %d/%d = %.1f %% |\n", name.c_str(), ToString(model),
              st.inside, st.total, 100.0 * st.Coverage(), st.RmsZ(), st.max_abs_z, st.joint_inside,
              st.joint_total, 100.0 * st.JointCoverage());
  std::fflush(stdout);
}

// The calibrated default on ≥ 40 logs with every structure: 95 % ± 3 % of the intervals and
// 95 % ± 5 % of the joint (per-mode, 3-parameter) regions hold the truth, RMS z in 0.9–1.15.
void ExpectCalibrated(bool unlabeled) {
  constexpr int kLogs = 60;
  const IdentificationOptions defaults;
  const std::vector<Study> st = RunStudy(IssueLogs(), {defaults.covariance}, kLogs, 2700, unlabeled);
  std::printf("| log | covariance | 95 %% intervals holding the truth | RMS z | max |z| | joint regions |\n");
  Print(unlabeled ? "every structure, unlabeled" : "every structure", defaults.covariance, st[0]);
  EXPECT_EQ(st[0].failed, 0);
  EXPECT_EQ(st[0].total, kLogs * 6);
  EXPECT_NEAR(st[0].Coverage(), 0.95, 0.03);
  EXPECT_GE(st[0].RmsZ(), 0.9);
  EXPECT_LE(st[0].RmsZ(), 1.15);
  EXPECT_NEAR(st[0].JointCoverage(), 0.95, 0.05);
}

TEST(IndependentCoverage, DefaultIntervalsCoverNinetyFivePercentOnLogsWithEveryNoiseStructure) {
  ExpectCalibrated(false);
}

// The same on unlabeled logs: modes decoded by the HMM, intervals of the
// output-error refit on the decoded segments (segmentation taken as known).
TEST(IndependentCoverage, DefaultIntervalsCoverNinetyFivePercentOnUnlabeledLogs) { ExpectCalibrated(true); }

// One structure at a time (the diagnosis of issue 27); prints a Markdown table.
TEST(IndependentCoverage, DISABLED_NoiseStructuresOneAtATime) {
  constexpr int kLogs = 40;
  IndependentLogSpec base;  // 2 N force noise and 1.1e-4 rad white φ noise (the encoder's level)
  base.force_noise = 2.0;
  base.phi_noise = 2.0 * M_PI / 16384 / std::sqrt(12.0);
  std::vector<std::pair<std::string, IndependentLogSpec>> cases;
  cases.push_back({"force noise 2 N + white φ noise", base});
  {
    IndependentLogSpec s = base;
    s.phi_noise = 5e-5;
    s.encoder_counts = 16384;
    cases.push_back({"+ encoder quantisation (instead of white φ noise)", s});
  }
  {
    IndependentLogSpec s = base;
    s.log_omega = true;
    s.omega_noise = 0.02;
    cases.push_back({"+ ω_l logged, 0.02 rad/s noise", s});
  }
  {
    IndependentLogSpec s = base;
    s.log_omega = true;
    s.omega_noise = 0.002;
    cases.push_back({"+ ω_l logged, 0.002 rad/s noise", s});
  }
  {
    IndependentLogSpec s = base;
    s.outlier_rate = 0.005;
    cases.push_back({"+ 0.5 % F_s outliers of ±40 N", s});
  }
  {
    IndependentLogSpec s = base;
    s.gap_duration = 0.3;
    cases.push_back({"+ 0.3 s gap", s});
  }
  {
    IndependentLogSpec s = base;
    s.tau_amplitude = 1.5;
    cases.push_back({"+ voluntary torque 1.5 N·m (logged)", s});
  }
  {
    IndependentLogSpec s = base;  // the case where a lag-1 moment misreads white noise as filtered
    s.force_noise = 0.2;
    s.phi_noise = 3e-4;
    cases.push_back({"φ noise dominates: 0.2 N, 3e-4 rad white φ noise", s});
  }
  cases.push_back({"every structure", IssueLogs()});
  const std::vector<CovarianceModel> models = {CovarianceModel::kFiltered, CovarianceModel::kHac,
                                               CovarianceModel::kWhite};
  std::printf("| log (%d × 20 s) | covariance | 95 %% intervals holding the truth | RMS z | max |z| | joint regions |\n",
              kLogs);
  std::printf("|---|---|---|---|---|---|\n");
  for (const auto& [name, spec] : cases) {
    const std::vector<Study> st = RunStudy(spec, models, kLogs, 5000);
    for (std::size_t c = 0; c < models.size(); ++c) Print(name, models[c], st[c]);
  }
}

}  // namespace
}  // namespace mjls::identification
