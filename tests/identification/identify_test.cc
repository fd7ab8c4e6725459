#include "mjls/identification/identify.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "identification_fixtures.h"

#include "mjls/identification/synthetic.h"

namespace mjls::identification {
namespace {


constexpr double kExactTol = 1e-6;   // relative, noise-free log with the fit's own input model
constexpr double kCleanTol = 1e-4;   // relative, noise-free log, continuous input, cubic interpolation
constexpr double kNoisyTol = 0.03;   // relative, noisy log with outliers ("a few percent")

double RelativeError(double estimate, double truth) { return std::abs(estimate / truth - 1.0); }

void ExpectRecovered(const IdentificationResult& result, const std::vector<hri::HumanParameters>& truth,
                     double tol) {
  ASSERT_EQ(result.modes.size(), truth.size());
  for (const ModeEstimate& m : result.modes) {
    const hri::HumanParameters& t = truth[m.mode - 1];
    EXPECT_LT(RelativeError(m.estimate.J_h, t.J_h), tol) << "mode " << m.mode << " J_h " << m.estimate.J_h;
    EXPECT_LT(RelativeError(m.estimate.C_h, t.C_h), tol) << "mode " << m.mode << " C_h " << m.estimate.C_h;
    EXPECT_LT(RelativeError(m.estimate.K_h, t.K_h), tol) << "mode " << m.mode << " K_h " << m.estimate.K_h;
  }
}

SyntheticLogOptions NoisyOptions(std::uint64_t seed) {
  SyntheticLogOptions o = Segments();
  o.duration = 30.0;
  o.seed = seed;
  o.encoder_resolution = 2.0 * M_PI / 16384;  // 14-bit encoder ×4 quadrature
  o.force_noise = 1.0;
  o.outlier_rate = 0.005;
  o.outlier_magnitude = 50.0;
  o.gaps = 1;
  return o;
}

TEST(Identify, ExactRecoveryOnNoiseFreeLogWithTheFitsInputModel) {
  SyntheticLogOptions o = Segments();
  o.piecewise_linear_input = true;  // the truth sees exactly the fit's linear interpolation
  const ExperimentLog log = SimulateLog(kRobot, kHuman, Chain(), o);
  IdentificationOptions options;
  options.interpolation = InputInterpolation::kLinear;
  const IdentificationResult result = Identify({log}, kRobot, options);
  ExpectRecovered(result, kHuman, kExactTol);
  for (const auto& m : result.modes) {
    EXPECT_TRUE(m.converged) << m.message;
    EXPECT_LT(m.nrmse, 1e-6);
    EXPECT_EQ(m.replaced_force_samples, 0);
  }
}

TEST(Identify, CubicInterpolationRemovesTheSamplingBiasOnAContinuousInput) {
  SyntheticLogOptions o = Segments();  // continuous multisine up to 12 Hz, 500 Hz sampling
  const ExperimentLog log = SimulateLog(kRobot, kHuman, Chain(), o);
  const IdentificationResult cubic = Identify({log}, kRobot);
  ExpectRecovered(cubic, kHuman, kCleanTol);
  // Linear interpolation attenuates the input by ~(ωh)²/12: a bias above 1e-4 in J_h.
  IdentificationOptions linear;
  linear.interpolation = InputInterpolation::kLinear;
  const IdentificationResult lin = Identify({log}, kRobot, linear);
  EXPECT_GT(RelativeError(lin.modes[0].estimate.J_h, kHuman[0].J_h), kCleanTol);
  EXPECT_LT(RelativeError(lin.modes[0].estimate.J_h, kHuman[0].J_h), 5e-3);
}

TEST(Identify, NoisyLogWithOutliersAndGapWithinAFewPercent) {
  const ExperimentLog log = SimulateLog(kRobot, kHuman, Chain(), NoisyOptions(11));
  const IdentificationResult result = Identify({log}, kRobot);
  ExpectRecovered(result, kHuman, kNoisyTol);
  int replaced = 0;
  for (const auto& m : result.modes) {
    replaced += m.replaced_force_samples;
    EXPECT_GT(m.sigma_phi, 0.0);
    EXPECT_TRUE(std::isfinite(m.std_error[0]));
    EXPECT_LT(m.ci95[0][0], m.estimate.J_h);
    EXPECT_GT(m.ci95[0][1], m.estimate.J_h);
  }
  // 0.5% of 15000 samples are spikes; the repair finds (nearly) all of them.
  EXPECT_GT(replaced, 50);
  EXPECT_LT(replaced, 100);
}

// Pooled over four logs: on a single log the unrepaired error varies by two
// decades (0.015 to 0.15 for seeds 12-15), so one seed decides nothing.
TEST(Identify, SpikeRepairIsWhatMakesOutliersHarmless) {
  double sum_repaired = 0.0, sum_raw = 0.0;
  for (const std::uint64_t seed : {12, 13, 14, 15}) {
    SyntheticLogOptions o = NoisyOptions(seed);
    o.outlier_rate = 0.02;
    o.outlier_magnitude = 200.0;
    const ExperimentLog log = SimulateLog(kRobot, kHuman, Chain(), o);
    const IdentificationResult repaired = Identify({log}, kRobot);
    IdentificationOptions raw;
    raw.hampel_threshold = 0.0;  // no repair: spikes drive the simulation
    const IdentificationResult unrepaired = Identify({log}, kRobot, raw);
    const double err_repaired = RelativeError(repaired.modes[1].estimate.C_h, kHuman[1].C_h);
    EXPECT_LT(err_repaired, kNoisyTol) << "seed " << seed;
    sum_repaired += err_repaired;
    sum_raw += RelativeError(unrepaired.modes[1].estimate.C_h, kHuman[1].C_h);
  }
  EXPECT_GT(sum_raw, 4.0 * sum_repaired);  // measured: 11.6 times
}

TEST(Identify, RobustLossResistsEncoderGlitches) {
  // 2% of φ_l samples glitch by +0.05 rad in bursts of 5 (a one-sided encoder
  // fault, hundreds of σ): the Huber and Cauchy losses cap their pull; plain least
  // squares is dragged by them.
  ExperimentLog log = SimulateLog(kRobot, kHuman, Chain(), NoisyOptions(14));
  for (std::size_t k = 7; k + 5 < log.size(); k += 250) {
    for (std::size_t b = 0; b < 5; ++b) log.phi_l[k + b] += 0.05;
  }
  const IdentificationResult huber = Identify({log}, kRobot);
  IdentificationOptions none;
  none.loss = RobustLoss::kNone;
  const IdentificationResult plain = Identify({log}, kRobot, none);
  IdentificationOptions cauchy;
  cauchy.loss = RobustLoss::kCauchy;
  const IdentificationResult cauchy_fit = Identify({log}, kRobot, cauchy);
  ExpectRecovered(huber, kHuman, kNoisyTol);
  ExpectRecovered(cauchy_fit, kHuman, kNoisyTol);
  double worst_plain = 0.0, worst_huber = 0.0;
  for (int m = 0; m < 2; ++m) {
    const hri::HumanParameters& t = kHuman[m];
    const hri::HumanParameters& p = plain.modes[m].estimate;
    const hri::HumanParameters& h = huber.modes[m].estimate;
    worst_plain = std::max({worst_plain, RelativeError(p.J_h, t.J_h), RelativeError(p.C_h, t.C_h),
                            RelativeError(p.K_h, t.K_h)});
    worst_huber = std::max({worst_huber, RelativeError(h.J_h, t.J_h), RelativeError(h.C_h, t.C_h),
                            RelativeError(h.K_h, t.K_h)});
  }
  EXPECT_GT(worst_plain, 2.0 * worst_huber) << "huber " << worst_huber << " plain " << worst_plain;
}

TEST(Identify, UsesLoggedTauHAndOmega) {
  SyntheticLogOptions o = NoisyOptions(13);
  o.tau_h_amplitude = 2.0;
  o.log_tau_h = true;
  o.log_omega = true;
  o.omega_noise = 0.01;
  const ExperimentLog log = SimulateLog(kRobot, kHuman, Chain(), o);
  const IdentificationResult result = Identify({log}, kRobot);
  ExpectRecovered(result, kHuman, kNoisyTol);
  // The ω residual level: the simulated 0.01 rad/s sensor noise plus the force
  // noise seen through the dynamics (larger in the compliant passive mode).
  EXPECT_NEAR(result.modes[0].sigma_omega, 0.01, 0.002);
  EXPECT_GT(result.modes[1].sigma_omega, 0.01);
  EXPECT_LT(result.modes[1].sigma_omega, 0.03);
  // Ignoring the logged τ_h (an unmodelled 2 N·m torque) ruins mode 2, whose K_h is 20.
  ExperimentLog without = log;
  without.has_tau_h = false;
  without.tau_h.clear();
  const IdentificationResult wrong = Identify({without}, kRobot);
  EXPECT_GT(RelativeError(wrong.modes[1].estimate.K_h, kHuman[1].K_h), kNoisyTol);
}

TEST(Identify, SeveralLogsShareTheParametersOfAMode) {
  SyntheticLogOptions a = NoisyOptions(21), b = NoisyOptions(22);
  a.duration = b.duration = 15.0;
  const ExperimentLog la = SimulateLog(kRobot, kHuman, Chain(), a);
  const ExperimentLog lb = SimulateLog(kRobot, kHuman, Chain(), b);
  const IdentificationResult one = Identify({la}, kRobot);
  const IdentificationResult both = Identify({la, lb}, kRobot);
  ExpectRecovered(both, kHuman, kNoisyTol);
  for (int m = 0; m < 2; ++m) {
    EXPECT_GT(both.modes[m].segments, one.modes[m].segments);
    EXPECT_GT(both.modes[m].samples, one.modes[m].samples);
    // More data, smaller standard error.
    EXPECT_LT(both.modes[m].std_error[2], one.modes[m].std_error[2]);
  }
}

TEST(Identify, StandardErrorsScaleWithTheNoise) {
  // Residual check on the covariance: 4× the force noise gives ~4× the standard errors.
  SyntheticLogOptions quiet = NoisyOptions(31), loud = NoisyOptions(31);
  quiet.encoder_resolution = loud.encoder_resolution = 0.0;
  quiet.outlier_rate = loud.outlier_rate = 0.0;
  quiet.force_noise = 0.5;
  loud.force_noise = 2.0;
  const IdentificationResult q = Identify({SimulateLog(kRobot, kHuman, Chain(), quiet)}, kRobot);
  const IdentificationResult l = Identify({SimulateLog(kRobot, kHuman, Chain(), loud)}, kRobot);
  for (int m = 0; m < 2; ++m) {
    for (int j = 0; j < 3; ++j) {
      const double ratio = l.modes[m].std_error[j] / q.modes[m].std_error[j];
      EXPECT_GT(ratio, 2.5) << "mode " << m + 1 << " parameter " << j;
      EXPECT_LT(ratio, 6.0) << "mode " << m + 1 << " parameter " << j;
    }
  }
}

TEST(Identify, WarnsWhenTheDataCannotIdentifyTheParameters) {
  // F_s constant (a static load): J_h and C_h do not show in φ_l at all.
  ExperimentLog log;
  log.source = "static.csv";
  for (int k = 0; k < 2000; ++k) {
    log.t.push_back(0.002 * k);
    log.mode.push_back(1);
    log.phi_l.push_back(0.1 * (1.0 + 1e-6 * std::sin(0.37 * k)));
    log.F_s.push_back(200.0);
    log.line.push_back(k + 2);
  }
  const IdentificationResult result = Identify({log}, kRobot);
  ASSERT_FALSE(result.warnings.empty());
  bool found = false;
  for (const auto& w : result.warnings) {
    found = found || w.find("not identifiable") != std::string::npos ||
            w.find("ill-conditioned") != std::string::npos ||
            w.find("poorly identified") != std::string::npos;
  }
  EXPECT_TRUE(found) << result.warnings.front();
}

TEST(ValidateLogs, RefusesLabelsOutsideTheModesAndModesWithTooLittleData) {
  SyntheticLogOptions o = Segments();
  o.duration = 6.0;
  const ExperimentLog log = SimulateLog(kRobot, kHuman, Chain(), o);
  IdentificationOptions options;
  options.num_modes = 1;
  try {
    (void)ValidateLogs({log}, options);
    FAIL() << "label 2 accepted with s = 1";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("column 'mode': label 2 outside 1..1"), std::string::npos)
        << e.what();
  }
  options.num_modes = 3;
  try {
    (void)ValidateLogs({log}, options);
    FAIL() << "mode 3 without data accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too little data to identify mode 3"), std::string::npos)
        << e.what();
  }
  options.num_modes = 0;
  EXPECT_EQ(ValidateLogs({log}, options), 2);
  EXPECT_THROW((void)ValidateLogs({}, options), std::invalid_argument);
}

TEST(Identify, RefusesInvalidRobotAndOptions) {
  const ExperimentLog log = SimulateLog(kRobot, kHuman, Chain(), Segments());
  EXPECT_THROW((void)Identify({log}, LoadSideRobot(0.0, 0.5, 0.1)), std::invalid_argument);
  EXPECT_THROW((void)Identify({log}, LoadSideRobot(0.05, -1.0, 0.1)), std::invalid_argument);
  EXPECT_THROW((void)Identify({log}, LoadSideRobot(0.05, 0.5, 0.0)), std::invalid_argument);
  // The messages name the scenario key; the other robot fields are not used.
  for (const auto& [robot, key] : {std::pair{LoadSideRobot(0.0, 0.5, 0.1), "robot.J_plat"},
                                   std::pair{LoadSideRobot(0.05, -1.0, 0.1), "robot.C_plat"},
                                   std::pair{LoadSideRobot(0.05, 0.5, NAN), "robot.jacobian"}}) {
    try {
      (void)Identify({log}, robot);
      FAIL() << key << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(key, 0), 0u) << e.what();
    }
  }
  IdentificationOptions bad;
  bad.gap_factor = 1.0;
  EXPECT_THROW((void)Identify({log}, kRobot, bad), std::invalid_argument);
  std::string why;
  bad = IdentificationOptions{};
  bad.substeps = 0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("substeps"), std::string::npos);
  bad = IdentificationOptions{};
  bad.hampel_half_window = 2;  // the two neighbours a spike disturbs would outvote it
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("hampel_half_window: expected >= 3, got 2"), std::string::npos) << why;
}

TEST(IdentificationEnums, RoundTripThroughStrings) {
  for (RobustLoss l : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    RobustLoss back = RobustLoss::kNone;
    ASSERT_TRUE(FromString(ToString(l), &back));
    EXPECT_EQ(back, l);
  }
  for (CovarianceModel c : {CovarianceModel::kWhite, CovarianceModel::kHac, CovarianceModel::kFiltered}) {
    CovarianceModel back = CovarianceModel::kWhite;
    ASSERT_TRUE(FromString(ToString(c), &back));
    EXPECT_EQ(back, c);
  }
  for (InputInterpolation i : {InputInterpolation::kLinear, InputInterpolation::kCubic}) {
    InputInterpolation back = InputInterpolation::kLinear;
    ASSERT_TRUE(FromString(ToString(i), &back));
    EXPECT_EQ(back, i);
  }
  RobustLoss l = RobustLoss::kHuber;
  EXPECT_FALSE(FromString("tukey", &l));
  EXPECT_EQ(l, RobustLoss::kHuber);
}

TEST(SimulateSegment, MatchesTheFitAtTheTruth) {
  // Residual check: at the true parameters and initial state, the fit's own
  // simulator reproduces a noise-free log generated with the same input model.
  SyntheticLogOptions o = Segments();
  o.piecewise_linear_input = true;
  o.initial_mode = 1;
  const ExperimentLog log = SimulateLog(kRobot, kHuman, Chain(), o);
  const Segment first = SplitSegments(log, 0, 3.0).front();  // starts at rest at t = 0
  IdentificationOptions options;
  options.interpolation = InputInterpolation::kLinear;
  std::vector<double> phi, omega;
  SimulateSegment(log, first, kRobot, kHuman[0], 0.0, 0.0, options, &phi, &omega);
  ASSERT_EQ(phi.size(), first.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < phi.size(); ++k) worst = std::max(worst, std::abs(phi[k] - log.phi_l[k]));
  EXPECT_LT(worst, 1e-8) << "worst |φ_sim − φ_log| " << worst;
}

// A noise-free one-mode log whose F_s is a gentle multisine (up to 2 Hz at
// 500 Hz, 200 N RMS): its residual against the neighbour line, d ≈ −h² F̈/2
// (≈ 0.04 N, changing by ≈ 1e-3 N per sample), is far below the spikes and
// noise used below.
ExperimentLog GentleOneModeLog() {
  SyntheticLogOptions o = Segments();
  o.duration = 10.0;
  o.f_max = 2.0;
  o.initial_mode = 1;
  return SimulateLog(kRobot, {kHuman[0]}, Eigen::MatrixXd::Ones(1, 1), o);
}

// max_k<until |φ_a − φ_b| of SimulateSegment over the whole (one-segment) logs.
double MaxPhiDifference(const ExperimentLog& a, const ExperimentLog& b,
                        const IdentificationOptions& options, std::size_t until) {
  const Segment all{0, 1, 0, a.size()};
  std::vector<double> phi_a, phi_b, omega;
  SimulateSegment(a, all, kRobot, kHuman[0], 0.0, 0.0, options, &phi_a, &omega);
  SimulateSegment(b, all, kRobot, kHuman[0], 0.0, 0.0, options, &phi_b, &omega);
  double worst = 0.0;
  for (std::size_t k = 0; k < std::min(until, phi_a.size()); ++k) {
    worst = std::max(worst, std::abs(phi_a[k] - phi_b[k]));
  }
  return worst;
}

TEST(SpikeRepair, AnIsolatedSpikeIsRepairedAnywhereInASegment) {
  // Residual check: a repaired log simulates like the log without the spike
  // (to within the local trend of d over the window: ≤ 0.4 % of the spike's
  // effect at the ends, where the window is one-sided). At the ends (samples
  // 0, 1, n−2, n−1) the filter must tell a spike at the end sample from one at
  // its neighbour.
  constexpr double kLeftOver = 1e-2;  // of the unrepaired spike's effect on φ
  const ExperimentLog clean = GentleOneModeLog();
  const std::size_t n = clean.size();
  IdentificationOptions repair, none;
  none.hampel_threshold = 0.0;
  for (std::size_t at : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{700}, n - 3,
                         n - 2, n - 1}) {
    ExperimentLog spiked = clean;
    spiked.F_s[at] += 5.0;
    const double unrepaired = MaxPhiDifference(spiked, clean, none, n);
    ASSERT_GT(unrepaired, 0.0);
    EXPECT_LT(MaxPhiDifference(spiked, clean, repair, n), kLeftOver * unrepaired)
        << "spike at " << at;
  }
}

TEST(SpikeRepair, TheHalfWindowSetsWhereTheNoiseLevelIsMeasured) {
  // F_s noise of 0.01 N on the first 1500 samples, 1 N on the remaining 3500,
  // and a 0.5 N spike at sample 700: 40 local σ of d, but only ~0.8 σ of d
  // measured over the whole segment (which the loud part dominates).
  const ExperimentLog clean = GentleOneModeLog();
  ExperimentLog noisy = clean;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t k = 0; k < noisy.size(); ++k) noisy.F_s[k] += (k < 1500 ? 0.01 : 1.0) * normal(rng);
  ExperimentLog spiked = noisy;
  spiked.F_s[700] += 0.5;
  IdentificationOptions local, global, none;
  global.hampel_half_window = static_cast<int>(noisy.size());
  none.hampel_threshold = 0.0;
  // Up to sample 1400 φ depends only on the quiet part.
  const double unrepaired = MaxPhiDifference(spiked, noisy, none, 1400);
  ASSERT_GT(unrepaired, 0.0);
  // ±25 samples (the default): the spike stands out against the local noise
  // and is repaired (to within the noise of the sample it replaces).
  EXPECT_LT(MaxPhiDifference(spiked, noisy, local, 1400), 0.1 * unrepaired);
  // The whole segment as the window: the loud part hides it.
  EXPECT_GT(MaxPhiDifference(spiked, noisy, global, 1400), 0.5 * unrepaired);
}

// The filtered-noise covariance (filtered_noise_covariance.cc) separates white
// F_s noise, seen through the dynamics, from white φ_l noise: on a log with only
// F_s noise it recovers that level and almost no white part; on one with only
// φ_l noise it recovers that level and a small spurious F_s part (the lag-1
// moment's sampling error), which only widens the intervals.
TEST(FilteredNoiseCovariance, RecoversTheNoiseLevelsOfEachKind) {
  // Two logs: one mode of one log is within ±25 % (measured over seeds 31-36:
  // 1.82 to 2.40), the mean of the four within ±10 % (2.11).
  double sum_force_noise = 0.0;
  for (const std::uint64_t seed : {31, 32}) {
    SyntheticLogOptions force = Noisy(seed, 30.0);
    force.force_noise = 2.0;
    force.encoder_resolution = 0.0;
    force.outlier_rate = 0.0;
    SyntheticLogOptions sensor = force;
    sensor.force_noise = 0.0;
    sensor.phi_noise = 2e-4;
    IdentificationOptions filtered, white;
    filtered.covariance = CovarianceModel::kFiltered;
    white.covariance = CovarianceModel::kWhite;
    const ExperimentLog sensor_log = SimulateLog(kRobot, kHuman, Chain(), sensor);
    const IdentificationResult by_force = Identify({SimulateLog(kRobot, kHuman, Chain(), force)}, kRobot, filtered);
    const IdentificationResult by_sensor = Identify({sensor_log}, kRobot, filtered);
    const IdentificationResult by_sensor_white = Identify({sensor_log}, kRobot, white);
    ASSERT_EQ(by_force.modes.size(), 2u);
    for (int m = 0; m < 2; ++m) {
      const ModeEstimate& f = by_force.modes[m];
      const ModeEstimate& s = by_sensor.modes[m];
      EXPECT_NEAR(f.force_noise, 2.0, 0.5) << "mode " << m + 1 << ", seed " << seed;
      sum_force_noise += f.force_noise;
      EXPECT_LT(f.phi_white_noise, 0.1 * f.sigma_phi) << "mode " << m + 1;
      EXPECT_NEAR(s.phi_white_noise, 2e-4, 1e-5) << "mode " << m + 1;
      EXPECT_LT(s.force_noise, 0.15 * 2.0) << "mode " << m + 1;
      for (int a = 0; a < 3; ++a) {
        EXPECT_GT(s.std_error[a], 0.95 * by_sensor_white.modes[m].std_error[a]) << "mode " << m + 1 << ", " << a;
      }
    }
  }
  EXPECT_NEAR(sum_force_noise / 4.0, 2.0, 0.2);
}

// With ω_l logged (issue 27) the model has both channels: F_s noise through the φ and ω responses
// plus white noise on each. On a log with 2 N F_s noise, 0.02 rad/s ω_l noise and a 16384-count
// encoder it recovers each level, and it is the model the intervals say they used. (Before, ω rows
// fell back to the HAC sandwich: no levels, covariance_model "hac".)
TEST(FilteredNoiseCovariance, WithOmegaLoggedRecoversTheNoiseLevelsOfEachChannel) {
  SyntheticLogOptions o = Noisy(41, 30.0);
  o.force_noise = 2.0;
  o.outlier_rate = 0.0;
  o.log_omega = true;
  o.omega_noise = 0.02;
  const IdentificationResult r = Identify({SimulateLog(kRobot, kHuman, Chain(), o)}, kRobot);
  ASSERT_EQ(r.modes.size(), 2u);
  const double quantisation = 2.0 * M_PI / 16384 / std::sqrt(12.0);
  for (const ModeEstimate& m : r.modes) {
    EXPECT_EQ(m.covariance_model, "filtered") << "mode " << m.mode;
    EXPECT_NEAR(m.force_noise, 2.0, 0.5) << "mode " << m.mode;
    EXPECT_NEAR(m.omega_white_noise, 0.02, 0.002) << "mode " << m.mode;
    EXPECT_NEAR(m.phi_white_noise, quantisation, 0.3 * quantisation) << "mode " << m.mode;
    const double value[3] = {m.estimate.J_h, m.estimate.C_h, m.estimate.K_h};
    for (int a = 0; a < 3; ++a) {
      const double s_log = m.std_error[a] / value[a];
      EXPECT_NEAR(m.log_covariance[a][a], s_log * s_log, 1e-9 * s_log * s_log) << "mode " << m.mode;
    }
  }
}

}  // namespace
}  // namespace mjls::identification
