#include "mjls/identification/synthetic.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "identification_fixtures.h"

namespace mjls::identification {
namespace {


TEST(SimulateLog, IsDeterministicForASeedAndDiffersAcrossSeeds) {
  SyntheticLogOptions o = Segments();
  o.force_noise = 1.0;
  const ExperimentLog a = SimulateLog(kRobot, kHuman, Chain(), o);
  const ExperimentLog b = SimulateLog(kRobot, kHuman, Chain(), o);
  EXPECT_EQ(a.phi_l, b.phi_l);
  EXPECT_EQ(a.F_s, b.F_s);
  o.seed = 2;
  const ExperimentLog c = SimulateLog(kRobot, kHuman, Chain(), o);
  EXPECT_NE(a.F_s, c.F_s);
}

TEST(SimulateLog, SamplesGapsAndSegmentsAsRequested) {
  SyntheticLogOptions o = Segments();
  o.duration = 10.0;
  o.sample_rate = 500.0;
  o.gaps = 1;
  o.gap_duration = 0.3;
  o.segment_min = 1.0;
  o.segment_max = 3.0;
  const ExperimentLog log = SimulateLog(kRobot, kHuman, Chain(), o);
  ASSERT_EQ(log.size(), 5000u);
  int gaps = 0;
  for (std::size_t k = 1; k < log.size(); ++k) {
    const double dt = log.t[k] - log.t[k - 1];
    if (dt > 0.01) {
      ++gaps;
      EXPECT_NEAR(dt, 0.302, 1e-9);
    } else {
      EXPECT_NEAR(dt, 0.002, 1e-9);
    }
  }
  EXPECT_EQ(gaps, 1);
  // Dwell times between switches are within [1, 3] s (the gap may lengthen one).
  double last_switch = 0.0;
  for (std::size_t k = 1; k < log.size(); ++k) {
    if (log.mode[k] == log.mode[k - 1]) continue;
    EXPECT_GE(log.t[k] - last_switch, 1.0 - 1e-9);
    last_switch = log.t[k];
  }
  EXPECT_GT(last_switch, 0.0);
}

TEST(SimulateLog, ModeSequenceIsTheChainPerSampleStep) {
  // `transition` is the chain per sample step (the default, kPerStep): the
  // transition frequencies between consecutive samples estimate P row by row
  // (4 binomial σ; the stationary distribution is (1/6, 5/6) of 40000 samples).
  Eigen::MatrixXd P(2, 2);
  P << 0.95, 0.05, 0.01, 0.99;
  SyntheticLogOptions o;
  o.duration = 2000.0;
  o.sample_rate = 20.0;
  o.f_max = 5.0;
  o.num_sines = 2;
  o.simulation_substeps = 1;
  o.initial_mode = 1;
  const ExperimentLog log = SimulateLog(kRobot, kHuman, P, o);
  int count[2][2] = {{0, 0}, {0, 0}};
  for (std::size_t k = 0; k + 1 < log.size(); ++k) ++count[log.mode[k] - 1][log.mode[k + 1] - 1];
  for (int i = 0; i < 2; ++i) {
    const int n = count[i][0] + count[i][1];
    ASSERT_GT(n, 5000) << "row " << i + 1;
    for (int j = 0; j < 2; ++j) {
      const double p = P(i, j), sigma = std::sqrt(p * (1.0 - p) / n);
      EXPECT_NEAR(static_cast<double>(count[i][j]) / n, p, 4.0 * sigma) << "P(" << i + 1 << ", " << j + 1 << ")";
    }
  }
}

TEST(SimulateLog, SegmentsJumpByTheEmbeddedJumpChain) {
  // Fixed 1 s segments; each ends with a jump of the embedded jump chain of the
  // per-step P: row 3 goes to 1 or 2 in the ratio 1 : 3 whatever p_33 is, and
  // two modes always alternate. Counted at the segments' midpoints.
  Eigen::MatrixXd P(3, 3);
  P << 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0025, 0.0075, 0.99;
  SyntheticLogOptions o = Segments();
  o.duration = 3000.0;
  o.sample_rate = 20.0;
  o.f_max = 5.0;
  o.num_sines = 2;
  o.simulation_substeps = 1;
  o.segment_min = o.segment_max = 1.0;
  o.initial_mode = 1;
  const std::vector<hri::HumanParameters> three = {kHuman[0], kHuman[1], kHuman[0]};
  const ExperimentLog log = SimulateLog(kRobot, three, P, o);
  int count[3][3] = {};
  for (std::size_t k = 10; k + 20 < log.size(); k += 20) ++count[log.mode[k] - 1][log.mode[k + 20] - 1];
  EXPECT_EQ(count[0][0] + count[1][1] + count[2][2], 0);  // a segment never ends in its own mode
  const int n = count[2][0] + count[2][1];
  ASSERT_GT(n, 700);
  EXPECT_NEAR(static_cast<double>(count[2][0]) / n, 0.25, 4.0 * std::sqrt(0.25 * 0.75 / n));
}

TEST(SimulateLog, QuantizesNoisesAndSpikesTheSensors) {
  SyntheticLogOptions clean = Segments();
  clean.duration = 10.0;
  SyntheticLogOptions o = clean;
  o.encoder_resolution = 1e-3;
  o.force_noise = 2.0;
  o.outlier_rate = 0.01;
  o.outlier_magnitude = 100.0;
  const ExperimentLog a = SimulateLog(kRobot, kHuman, Chain(), clean);
  const ExperimentLog b = SimulateLog(kRobot, kHuman, Chain(), o);
  ASSERT_EQ(a.size(), b.size());
  int spikes = 0;
  double sum_sq = 0.0;
  int normal = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double counts = b.phi_l[k] / 1e-3;
    EXPECT_NEAR(counts, std::round(counts), 1e-6);
    EXPECT_LE(std::abs(b.phi_l[k] - a.phi_l[k]), 0.5e-3 + 1e-12);
    const double df = b.F_s[k] - a.F_s[k];
    if (std::abs(df) > 40.0) {
      ++spikes;
    } else {
      sum_sq += df * df;
      ++normal;
    }
  }
  EXPECT_NEAR(std::sqrt(sum_sq / normal), 2.0, 0.1);
  EXPECT_GT(spikes, 25);  // expected 50
  EXPECT_LT(spikes, 80);
}

TEST(SimulateLog, LogsOptionalColumnsOnRequest) {
  SyntheticLogOptions o = Segments();
  o.duration = 2.0;
  o.log_omega = true;
  o.log_tau_h = true;
  o.tau_h_amplitude = 1.0;
  const ExperimentLog log = SimulateLog(kRobot, kHuman, Chain(), o);
  ASSERT_EQ(log.omega_l.size(), log.size());
  ASSERT_EQ(log.tau_h.size(), log.size());
  double rms = 0.0;
  for (double v : log.tau_h) rms += v * v;
  EXPECT_NEAR(std::sqrt(rms / log.size()), 1.0, 0.5);
  // ω_l is the derivative of φ_l (noise-free here): the 5-point stencil agrees.
  const double h = 1.0 / o.sample_rate;
  for (std::size_t k = 2; k + 2 < log.size(); k += 97) {
    const double d = (-log.phi_l[k + 2] + 8 * log.phi_l[k + 1] - 8 * log.phi_l[k - 1] +
                      log.phi_l[k - 2]) / (12 * h);
    EXPECT_NEAR(d, log.omega_l[k], 1e-4 * (1.0 + std::abs(log.omega_l[k])));
  }
}

TEST(SimulateLog, RefusesInvalidInput) {
  SyntheticLogOptions o = Segments();
  Eigen::MatrixXd bad = Chain();
  bad(0, 0) = 0.7;  // row sums to 1.1
  EXPECT_THROW((void)SimulateLog(kRobot, kHuman, bad, o), std::invalid_argument);
  EXPECT_THROW((void)SimulateLog(kRobot, kHuman, Eigen::MatrixXd::Identity(3, 3), o),
               std::invalid_argument);
  EXPECT_THROW((void)SimulateLog(kRobot, {}, Chain(), o), std::invalid_argument);
  EXPECT_THROW((void)SimulateLog(kRobot, {{0.0, 1.0, 1.0}, {1, 1, 1}}, Chain(), o),
               std::invalid_argument);
  SyntheticLogOptions neg = o;
  neg.force_noise = -1.0;
  EXPECT_THROW((void)SimulateLog(kRobot, kHuman, Chain(), neg), std::invalid_argument);
  SyntheticLogOptions nyquist = o;
  nyquist.f_max = 300.0;
  std::string why;
  EXPECT_FALSE(nyquist.IsValid(&why));
  EXPECT_NE(why.find("Nyquist"), std::string::npos);
  SyntheticLogOptions mode = o;
  mode.initial_mode = 3;
  EXPECT_THROW((void)SimulateLog(kRobot, kHuman, Chain(), mode), std::invalid_argument);
}

}  // namespace
}  // namespace mjls::identification
