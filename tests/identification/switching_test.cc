// Identification from unlabeled logs (switching.h): the HMM recursions against
// brute force, and the whole fit on simulated logs with known switching.

#include "mjls/identification/switching.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hmm.h"
#include "switching_em.h"
#include "identification_fixtures.h"
#include "mjls/identification/synthetic.h"

namespace mjls::identification {
namespace {

// Every path of a 3-mode chain over 5 samples (243), enumerated.
TEST(Hmm, ForwardBackwardAndViterbiMatchEnumeration) {
  constexpr int kS = 3, kN = 5;
  Eigen::MatrixXd le(kN, kS);
  le << -1.0, -1.3, -0.7, -0.5, -0.9, -1.1, -1.4, -0.9, -0.6, -1.5, -1.4, -0.3, -1.2, -0.8, -2.0;
  le.array() -= 700.0;  // far below exp underflow: the recursion must shift
  Eigen::MatrixXd P(kS, kS);
  P << 0.1, 0.8, 0.1, 0.05, 0.15, 0.8, 0.7, 0.2, 0.1;
  Eigen::VectorXd pi(kS);
  pi << 0.5, 0.3, 0.2;
  double total = 0.0, best = -1.0;
  std::vector<int> best_path;
  Eigen::MatrixXd marginal = Eigen::MatrixXd::Zero(kN, kS);
  Eigen::MatrixXd pairs = Eigen::MatrixXd::Zero(kS, kS);
  for (int code = 0; code < 243; ++code) {
    std::vector<int> mode(kN);
    for (int k = 0, c = code; k < kN; ++k, c /= kS) mode[k] = c % kS;
    double p = pi(mode[0]) * std::exp(le(0, mode[0]) + 700.0);
    for (int k = 1; k < kN; ++k) p *= P(mode[k - 1], mode[k]) * std::exp(le(k, mode[k]) + 700.0);
    total += p;
    for (int k = 0; k < kN; ++k) marginal(k, mode[k]) += p;
    for (int k = 0; k + 1 < kN; ++k) pairs(mode[k], mode[k + 1]) += p;
    if (p > best) {
      best = p;
      best_path = mode;
    }
  }
  const internal::ForwardBackward fb = internal::RunForwardBackward(le, P, pi);
  EXPECT_NEAR(fb.log_likelihood, std::log(total) - kN * 700.0, 1e-9);
  EXPECT_LT((fb.posterior - marginal / total).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((fb.transitions - pairs / total).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(internal::Viterbi(le, P, pi), best_path);
}

TEST(Hmm, StationaryDistributionIsInvariant) {
  Eigen::MatrixXd P(3, 3);
  P << 0.9, 0.05, 0.05, 0.2, 0.7, 0.1, 0.0, 0.3, 0.7;
  const Eigen::VectorXd pi = internal::StationaryDistribution(P);
  EXPECT_LT((pi.transpose() * P - pi.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(pi.sum(), 1.0, 1e-12);
}

// Fraction of samples whose decoded mode is the true one after mapping the
// true modes to K_h order.
double LabelAccuracy(const ExperimentLog& log, const SampleLabels& labels,
                     const std::vector<int>& true_to_k_order) {
  long right = 0;
  for (std::size_t k = 0; k < log.size(); ++k) right += labels.mode[k] == true_to_k_order[log.mode[k] - 1];
  return static_cast<double>(right) / log.size();
}

void ExpectParameters(const ModeEstimate& m, const hri::HumanParameters& truth, double tolerance) {
  EXPECT_NEAR(m.estimate.J_h, truth.J_h, tolerance * truth.J_h) << "mode " << m.mode;
  EXPECT_NEAR(m.estimate.C_h, truth.C_h, tolerance * truth.C_h) << "mode " << m.mode;
  EXPECT_NEAR(m.estimate.K_h, truth.K_h, tolerance * truth.K_h) << "mode " << m.mode;
}

TEST(IdentifySwitching, TwoModesWithGapAndTauRecoverParametersLabelsAndChain) {
  SyntheticLogOptions o = Noisy(11, 30.0);
  o.gaps = 1;
  o.tau_h_amplitude = 1.0;
  o.log_tau_h = true;
  o.initial_mode = 1;  // the stiff mode first: decoded as mode 2
  const ExperimentLog log = SimulateLog(kRobot, kHuman, AlwaysSwitch(2), o);
  SwitchingOptions sw;
  sw.num_modes = 2;
  const SwitchingResult r = IdentifySwitching({log}, kRobot, {}, sw);
  ASSERT_EQ(r.fit.modes.size(), 2u);
  ExpectParameters(r.fit.modes[0], kHuman[1], 0.03);
  ExpectParameters(r.fit.modes[1], kHuman[0], 0.03);
  EXPECT_GE(LabelAccuracy(log, r.labels[0], {2, 1}), 0.98);
  // Mean dwell 1.9 s: about 0.002 / 1.9 switches per sample; decoded dwell alike.
  for (int m = 0; m < 2; ++m) {
    EXPECT_NEAR(r.transition(m, 1 - m), 0.002 / 1.9, 0.6 * 0.002 / 1.9) << r.transition;
    EXPECT_NEAR(r.transition.row(m).sum(), 1.0, 1e-12);
    EXPECT_GT(r.dwell_time_s[m], 1.0);
    EXPECT_LT(r.dwell_time_s[m], 3.0);
  }
  EXPECT_NEAR(r.sample_time, 0.002, 1e-12);
  EXPECT_LT(r.ambiguous_fraction, 0.02);
  EXPECT_TRUE(DistinguishabilityWarnings(r, nullptr).empty());
}

TEST(IdentifySwitching, ThreeModesRecovered) {
  const std::vector<hri::HumanParameters> human = {{0.06, 3.5, 150.0}, {0.03, 1.2, 45.0}, {0.012, 0.3, 12.0}};
  SyntheticLogOptions o = Noisy(12, 40.0);
  o.initial_mode = 2;
  const ExperimentLog log = SimulateLog(kRobot, human, AlwaysSwitch(3), o);
  SwitchingOptions sw;
  sw.num_modes = 3;
  const SwitchingResult r = IdentifySwitching({log}, kRobot, {}, sw);
  ASSERT_EQ(r.fit.modes.size(), 3u);
  for (int m = 0; m < 3; ++m) ExpectParameters(r.fit.modes[m], human[2 - m], 0.03);
  EXPECT_GE(LabelAccuracy(log, r.labels[0], {3, 2, 1}), 0.97);
}

TEST(SelectModeCount, BicPicksTwoForATwoModeLog) {
  const ExperimentLog log = SimulateLog(kRobot, kHuman, AlwaysSwitch(2), Noisy(13, 20.0));
  const ModeSelection sel = SelectModeCount({log}, kRobot, {}, {}, 3);
  ASSERT_EQ(sel.table.size(), 3u);
  EXPECT_EQ(sel.best, 2);
  EXPECT_LT(sel.table[1].bic, sel.table[0].bic);
  EXPECT_LT(sel.table[1].bic, sel.table[2].bic);
  EXPECT_EQ(sel.result.fit.modes.size(), 2u);
}

// A candidate whose decoded modes hold too little data is reported and
// skipped, not fatal: with 6000 samples needed per mode, the two modes of a
// 10000-sample log (the smallest BIC) cannot both be fitted, one mode can.
TEST(SelectModeCount, CandidatesThatCannotBeFittedAreReportedAndSkipped) {
  const ExperimentLog log = SimulateLog(kRobot, kHuman, AlwaysSwitch(2), Noisy(13, 20.0));
  IdentificationOptions options;
  options.min_mode_samples = 6000;
  const ModeSelection sel = SelectModeCount({log}, kRobot, options, {}, 3);
  ASSERT_EQ(sel.table.size(), 3u);
  EXPECT_LT(sel.table[1].bic, sel.table[0].bic);
  EXPECT_TRUE(sel.table[0].fitted);
  for (int s = 2; s <= 3; ++s) {
    EXPECT_FALSE(sel.table[s - 1].fitted);
    EXPECT_NE(sel.table[s - 1].reason.find("need 6000"), std::string::npos) << sel.table[s - 1].reason;
  }
  EXPECT_EQ(sel.best, 1);
  EXPECT_TRUE(sel.result.failure.empty()) << sel.result.failure;
  ASSERT_EQ(sel.result.fit.modes.size(), 1u);
  // Fewer samples in all than one mode needs: bad input, before any fit.
  options.min_mode_samples = 20000;
  try {
    (void)SelectModeCount({log}, kRobot, options, {}, 2);
    ADD_FAILURE() << "20000 samples per mode from a 10000-sample log were not refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("samples; 1 mode(s) need at least 20000 (20000 per mode)"),
              std::string::npos) << e.what();
  }
  // Nothing fits (every run shorter than a segment must be): the failure lists every candidate.
  options.min_mode_samples = 6000;
  options.min_segment_samples = 10001;
  const ModeSelection none = SelectModeCount({log}, kRobot, options, {}, 2);
  EXPECT_EQ(none.best, 0);
  EXPECT_NE(none.result.failure.find("no number of modes from 1 to 2 could be fitted (1: decoded mode 1"),
            std::string::npos) << none.result.failure;
  EXPECT_NE(none.result.failure.find("; 2: decoded mode"), std::string::npos) << none.result.failure;
}

TEST(SelectModeCount, SingleModeLogSaysSo) {
  const std::vector<hri::HumanParameters> one = {{0.04, 2.0, 80.0}};
  const ExperimentLog log = SimulateLog(kRobot, one, Eigen::MatrixXd::Ones(1, 1), Noisy(14, 20.0));
  const ModeSelection sel = SelectModeCount({log}, kRobot, {}, {}, 3);
  EXPECT_EQ(sel.best, 1);
  ASSERT_EQ(sel.result.fit.modes.size(), 1u);
  ExpectParameters(sel.result.fit.modes[0], one[0], 0.03);
}

// EM puts (almost) every sample in one mode: the decoded second mode is
// refused by name, with the way out.
TEST(IdentifySwitching, ForcedTwoModesOnASingleModeLogSaysSo) {
  const std::vector<hri::HumanParameters> one = {{0.04, 2.0, 80.0}};
  const ExperimentLog log = SimulateLog(kRobot, one, Eigen::MatrixXd::Ones(1, 1), Noisy(15, 20.0));
  SwitchingOptions sw;
  sw.num_modes = 2;
  const SwitchingResult r = IdentifySwitching({log}, kRobot, {}, sw);
  EXPECT_NE(r.failure.find("the logs do not support 2 modes"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("--modes auto"), std::string::npos) << r.failure;
  EXPECT_TRUE(r.fit.modes.empty());
}

// EM started with mode 2 far from every sample (K/J a hundred times too
// large): after the first E-step it holds no sample. Without re-seeding it
// stays empty and every sample lands in mode 1; re-seeded by splitting mode 1
// (2-means of its window fits), EM finds both modes.
TEST(RunEm, AnEmptiedModeIsReseededBySplittingTheLargest) {
  const ExperimentLog log = SimulateLog(kRobot, kHuman, AlwaysSwitch(2), Noisy(16, 20.0));
  const std::vector<internal::SwitchingSequence> seqs = internal::MakeSequences({log}, kRobot, {});
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (const auto& seq : seqs) {
    AtA += seq.x.transpose() * seq.x;
    Atb += seq.x.transpose() * seq.a;
  }
  const Eigen::Vector3d pooled = AtA.ldlt().solve(Atb);
  double ss = 0.0, rows = 0.0;
  for (const auto& seq : seqs) {
    ss += (seq.a - seq.x * pooled).squaredNorm();
    rows += static_cast<double>(seq.rows());
  }
  internal::HmmModel start;
  start.beta.resize(2, 3);
  start.beta.row(0) = pooled.transpose();
  start.beta.row(1) = pooled.transpose();
  start.beta(1, 2) *= 100.0;
  start.sigma = Eigen::VectorXd::Constant(2, std::sqrt(ss / rows));
  start.transition.resize(2, 2);
  start.transition << 0.999, 0.001, 0.001, 0.999;
  const internal::HmmFit fit = internal::RunEm(seqs, start, SwitchingOptions{});
  Eigen::Vector2d occupancy = Eigen::Vector2d::Zero();
  for (const auto& p : fit.posterior) occupancy += p.colwise().sum().transpose();
  occupancy /= fit.samples;
  EXPECT_GT(occupancy.minCoeff(), 0.3) << occupancy.transpose();
  EXPECT_GE(fit.reseeds, 1);
  const double k_low = std::min(fit.model.Stiffness(0), fit.model.Stiffness(1));
  const double k_high = std::max(fit.model.Stiffness(0), fit.model.Stiffness(1));
  EXPECT_NEAR(k_low, kHuman[1].K_h, 0.1 * kHuman[1].K_h);
  EXPECT_NEAR(k_high, kHuman[0].K_h, 0.1 * kHuman[0].K_h);
}

// A person and robot no other test uses, on noisy 30 s logs: a single-mode
// log is called single-mode, and modes 10 % apart in K_h only are flagged.
const hri::RobotParameters kOtherRobot = LoadSideRobot(0.03, 0.25, 0.07);
const hri::HumanParameters kOtherPerson = {0.025, 1.1, 60.0};

TEST(SelectModeCount, SingleModeLogOfAnotherPersonSaysSo) {
  SyntheticLogOptions o = Noisy(77, 30.0);
  o.force_noise = 2.0;
  const ExperimentLog log = SimulateLog(kOtherRobot, {kOtherPerson}, Eigen::MatrixXd::Ones(1, 1), o);
  const ModeSelection sel = SelectModeCount({log}, kOtherRobot, {}, {}, 3);
  EXPECT_EQ(sel.best, 1);
  ASSERT_EQ(sel.result.fit.modes.size(), 1u);
  ExpectParameters(sel.result.fit.modes[0], kOtherPerson, 0.01);
  SwitchingOptions sw;
  sw.num_modes = 2;
  EXPECT_NE(IdentifySwitching({log}, kOtherRobot, {}, sw).failure.find("the logs do not support 2 modes"),
            std::string::npos);
}

TEST(DistinguishabilityWarnings, ModesTenPercentApartInStiffnessAreFlagged) {
  SyntheticLogOptions o = Noisy(77, 30.0);
  o.force_noise = 2.0;
  o.initial_mode = 0;
  hri::HumanParameters stiffer = kOtherPerson;
  stiffer.K_h *= 1.1;
  const ExperimentLog log = SimulateLog(kOtherRobot, {kOtherPerson, stiffer}, AlwaysSwitch(2), o);
  SwitchingOptions sw;
  sw.num_modes = 2;
  const SwitchingResult r = IdentifySwitching({log}, kOtherRobot, {}, sw);
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  EXPECT_GT(r.ambiguous_fraction, 0.2);
  const std::vector<std::string> w = DistinguishabilityWarnings(r, nullptr);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("have a posterior below 0.9 for their decoded mode"), std::string::npos) << w[0];
}

// Two modes whose intervals overlap in every parameter, or many ambiguous
// samples, are named; distinct modes are not.
TEST(DistinguishabilityWarnings, OverlappingIntervalsAndAmbiguousPosteriors) {
  SwitchingResult r;
  r.fit.modes.resize(2);
  for (int m = 0; m < 2; ++m) {
    for (int a = 0; a < 3; ++a) r.fit.modes[m].ci95[a] = {1.0 + m, 1.5 + m};  // disjoint
  }
  EXPECT_TRUE(DistinguishabilityWarnings(r, nullptr).empty());
  for (int a = 0; a < 3; ++a) r.fit.modes[1].ci95[a] = {1.4, 2.0};  // overlap in all three
  std::vector<std::string> w = DistinguishabilityWarnings(r, nullptr);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("modes 1 and 2 are not distinguishable"), std::string::npos) << w[0];
  r.fit.modes[1].ci95[2] = {1.6, 2.0};  // K_h apart: distinguishable
  EXPECT_TRUE(DistinguishabilityWarnings(r, nullptr).empty());
  // Bootstrap intervals, when given, decide instead.
  BootstrapResult b;
  b.replicates = 10;
  b.ci95.assign(2, {{{1.0, 2.0}, {1.0, 2.0}, {1.0, 2.0}}});
  EXPECT_EQ(DistinguishabilityWarnings(r, &b).size(), 1u);
  // Replicates that lost a mode are named; with fewer than two kept, the fit's intervals decide.
  b.failed = 3;
  w = DistinguishabilityWarnings(r, &b);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[1].find("3 of 13 bootstrap replicates lost a mode"), std::string::npos) << w[1];
  b.replicates = 1;
  w = DistinguishabilityWarnings(r, &b);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("3 of 4 bootstrap replicates lost a mode"), std::string::npos) << w[0];
  r.ambiguous_fraction = 0.2;
  w = DistinguishabilityWarnings(r, nullptr);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("20 % of the samples have a posterior below 0.9"), std::string::npos) << w[0];
}

}  // namespace
}  // namespace mjls::identification
