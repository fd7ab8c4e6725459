// Slow statistical checks (CTest label `slow`): confidence-interval coverage
// over repeated seeded noisy logs, and accuracy on held-out logs simulated with
// parameters no other test uses (the acceptance criteria).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "identification_fixtures.h"

#include "mjls/identification/identify.h"
#include "mjls/identification/synthetic.h"

namespace mjls::identification {
namespace {

struct Coverage {
  int inside = 0, total = 0;
  double worst = 0.0;  // largest relative error
};

void Score(const IdentificationResult& r, const std::vector<hri::HumanParameters>& truth, Coverage* c,
           const char* label = nullptr) {
  for (const ModeEstimate& m : r.modes) {
    const hri::HumanParameters& t = truth[m.mode - 1];
    const double tv[3] = {t.J_h, t.C_h, t.K_h};
    const double ev[3] = {m.estimate.J_h, m.estimate.C_h, m.estimate.K_h};
    const char* names[3] = {"J_h", "C_h", "K_h"};
    for (int a = 0; a < 3; ++a) {
      const bool in = m.ci95[a][0] <= tv[a] && tv[a] <= m.ci95[a][1];
      c->inside += in;
      ++c->total;
      c->worst = std::max(c->worst, std::abs(ev[a] / tv[a] - 1.0));
      if (label != nullptr) {
        std::printf("%-10s mode %d %s: true %-8g estimate %-10.6g error %+7.3f%%  95%% CI [%.6g, %.6g] %s\n",
                    label, m.mode, names[a], tv[a], ev[a], 100.0 * (ev[a] / tv[a] - 1.0),
                    m.ci95[a][0], m.ci95[a][1], in ? "contains truth" : "MISSES truth");
      }
    }
  }
}

TEST(IdentificationCoverage, NinetyFivePercentIntervalsContainTheTruthAboutNinetyFivePercentOfTheTime) {
  const hri::RobotParameters& robot = kRobot;
  const std::vector<hri::HumanParameters>& human = kHuman;
  const Eigen::MatrixXd P = Chain();
  constexpr int kSeeds = 40;
  Coverage filtered, hac, white;
  std::vector<double> force_noise;
  for (int s = 0; s < kSeeds; ++s) {
    SyntheticLogOptions o = Segments();
    o.duration = 20.0;
    o.seed = 1000 + s;
    o.initial_mode = 0;
    o.encoder_resolution = 2.0 * M_PI / 16384;
    o.force_noise = 1.0;
    o.outlier_rate = 0.005;
    const ExperimentLog log = SimulateLog(robot, human, P, o);
    IdentificationOptions f, h, w;
    f.covariance = CovarianceModel::kFiltered;
    h.covariance = CovarianceModel::kHac;
    w.covariance = CovarianceModel::kWhite;
    const IdentificationResult r = Identify({log}, robot, f);
    Score(r, human, &filtered);
    for (const ModeEstimate& m : r.modes) force_noise.push_back(m.force_noise);
    Score(Identify({log}, robot, h), human, &hac);
    Score(Identify({log}, robot, w), human, &white);
  }
  auto rate = [](const Coverage& c) { return static_cast<double>(c.inside) / c.total; };
  std::nth_element(force_noise.begin(), force_noise.begin() + force_noise.size() / 2, force_noise.end());
  const double median_noise = force_noise[force_noise.size() / 2];
  std::printf("coverage over %d intervals: filtered %.3f, HAC %.3f, white %.3f; worst error %.3f%%; "
              "median F_s noise of the noise model %.3f N (truth 1 N)\n",
              filtered.total, rate(filtered), rate(hac), rate(white), 100.0 * filtered.worst, median_noise);
  // Binomial spread at n = 240 is ±1.4 % (the six parameters of a log are not independent: more).
  EXPECT_GT(rate(filtered), 0.925);
  EXPECT_LT(rate(filtered), 0.99);
  // The noise model's level is the simulated one (the free initial states' share accounted for).
  EXPECT_NEAR(median_noise, 1.0, 0.04);
  // Newey–West intervals are narrower; white-noise ones ignore the colouring: far too narrow.
  EXPECT_LT(rate(hac), rate(filtered));
  EXPECT_LT(rate(white), rate(filtered) - 0.2);
}

TEST(IdentificationHeldOut, AcceptanceLogsWithOtherParameters) {
  // Parameters used nowhere else: a lighter platform and a three-mode person.
  const hri::RobotParameters robot = LoadSideRobot(0.035, 0.3, 0.08);
  const std::vector<hri::HumanParameters> human = {
      {0.06, 3.5, 150.0}, {0.03, 1.2, 45.0}, {0.012, 0.3, 12.0}};
  Eigen::MatrixXd P(3, 3);
  P << 0.5, 0.3, 0.2, 0.3, 0.4, 0.3, 0.25, 0.25, 0.5;
  SyntheticLogOptions base = Segments();
  base.duration = 45.0;
  base.sample_rate = 500.0;
  base.segment_min = 1.0;
  base.segment_max = 3.0;
  base.initial_mode = 0;
  base.encoder_resolution = 2.0 * M_PI / 16384;  // 14-bit ×4 quadrature encoder
  base.force_noise = 1.0;                        // N
  base.outlier_rate = 0.005;                     // 0.5% force spikes
  base.outlier_magnitude = 40.0;
  SyntheticLogOptions gap = base, tau = base, clean = base;
  gap.seed = 777;
  gap.gaps = 1;
  gap.gap_duration = 0.3;
  tau.seed = 778;
  tau.tau_h_amplitude = 1.5;
  tau.log_tau_h = true;
  clean.seed = 779;
  clean.encoder_resolution = clean.force_noise = clean.outlier_rate = 0.0;

  Coverage noisy, c;
  const IdentificationResult r_gap = Identify({SimulateLog(robot, human, P, gap)}, robot);
  Score(r_gap, human, &noisy, "gap log");
  const IdentificationResult r_tau = Identify({SimulateLog(robot, human, P, tau)}, robot);
  Score(r_tau, human, &noisy, "tau_h log");
  const IdentificationResult r_both =
      Identify({SimulateLog(robot, human, P, gap), SimulateLog(robot, human, P, tau)}, robot);
  Score(r_both, human, &noisy, "both logs");
  const IdentificationResult r_clean = Identify({SimulateLog(robot, human, P, clean)}, robot);
  Score(r_clean, human, &c, "clean log");
  std::printf("noisy: worst error %.3f%%, %d/%d intervals contain the truth; clean: worst %.4f%%\n",
              100.0 * noisy.worst, noisy.inside, noisy.total, 100.0 * c.worst);
  EXPECT_LT(noisy.worst, 0.03);
  EXPECT_LT(c.worst, 0.005);
  EXPECT_GE(noisy.inside, static_cast<int>(0.75 * noisy.total));
}

}  // namespace
}  // namespace mjls::identification
