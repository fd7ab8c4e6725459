// Tests of mjls/hri/interaction.h.

#include "mjls/hri/interaction.h"

#include <cmath>

#include <gtest/gtest.h>

#include "mjls/core/riccati.h"
#include "srpar_fixtures.h"
#include "test_utils.h"

namespace mjls::hri {
namespace {

RobotParameters Robot() { return test::EstimatedRobot(); }
std::vector<HumanParameters> Humans() { return test::PaperHumans(); }
Eigen::MatrixXd Transition() { return test::PaperTransition(); }
std::vector<Eigen::MatrixXd> Gains() {
  const core::JumpLinearSystem sys = BuildSrparJumpSystem(Robot(), Humans(), core::MarkovChain(Transition()), 0.002);
  const Eigen::MatrixXd Q = Eigen::Vector4d(1.0, 250.0, 1.0, 1e7).asDiagonal();
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 0.5);
  core::RecursionOptions o;
  o.tolerance = 0.0;
  o.max_iterations = 2500;
  return core::SolveLqrRecursion(sys, core::QuadraticWeights({Q, Q}, {R, R}), core::ScaledIdentityTerminal(sys, 1e10), o).K;
}

TEST(Rms, Eq24) {
  EXPECT_DOUBLE_EQ(Rms({3.0, -4.0}), std::sqrt(12.5));
  EXPECT_EQ(Rms({}), 0.0);
}

TEST(MarkovModeSequence, FollowsTheChainPerStep) {
  Eigen::MatrixXd flip(2, 2);
  flip << 0.0, 1.0, 1.0, 0.0;
  const std::vector<int> f = MarkovModeSequence(flip, 1, 20, 3);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(f[k], (1 + k) % 2) << k;
  const std::vector<int> stay = MarkovModeSequence(Eigen::MatrixXd::Identity(2, 2), 0, 50, 3);
  for (int m : stay) EXPECT_EQ(m, 0);
  // Per-sample chain: empirical transition frequencies close to P (20000 steps).
  const std::vector<int> s = MarkovModeSequence(Transition(), 0, 20001, 11);
  double from0 = 0, stay0 = 0;
  for (std::size_t k = 0; k + 1 < s.size(); ++k)
    if (s[k] == 0) {
      ++from0;
      stay0 += s[k + 1] == 0;
    }
  EXPECT_NEAR(stay0 / from0, 0.6, 0.02);
  EXPECT_EQ(MarkovModeSequence(Transition(), 0, 100, 11), MarkovModeSequence(Transition(), 0, 100, 11));
  EXPECT_THROW(MarkovModeSequence(Transition(), 2, 10, 1), std::invalid_argument);
}

InteractionOptions Options() {
  InteractionOptions o;
  o.duration = 4.0;
  o.mean_dwell = {0.5, 0.5};
  return o;
}

// With the physically consistent force reference the platform torque tracks
// the impedance law, so eq. (25) returns about the commanded stiffness.
TEST(SimulateInteraction, ForceReferenceTracksTheImpedanceLaw) {
  const InteractionResult r = SimulateInteraction(Robot(), Humans(), Transition(), 0.002, Gains(), Options());
  ASSERT_TRUE(r.finite);
  ASSERT_EQ(r.time.size(), 2000u);
  EXPECT_LT(r.torque_tracking_rms, 0.25 * Rms(r.tau_d));
  EXPECT_NEAR(r.K_r, 50.0, 0.15 * 50.0);
  // The mode sequence has the mean dwell of 0.5 s (250 samples), not the
  // 2.5 samples of the transition per step: 8 ± a few switches in 4 s.
  int switches = 0;
  for (std::size_t k = 1; k < r.mode.size(); ++k) switches += r.mode[k] != r.mode[k - 1];
  EXPECT_GE(switches, 2);
  EXPECT_LE(switches, 20);
  double occupancy = 0.0;
  for (double o : r.mode_occupancy) occupancy += o;
  EXPECT_NEAR(occupancy, 1.0, 1e-12);
}

// Read literally, eq. (15) commands F_d = τ_d: the platform torque is 𝒥τ_d,
// and the measured stiffness falls far below K_v.
TEST(SimulateInteraction, TorqueReferenceScalesThePlatformTorque) {
  InteractionOptions o = Options();
  o.impedance.reference = ReferenceConversion::kTorque;
  const InteractionResult r = SimulateInteraction(Robot(), Humans(), Transition(), 0.002, Gains(), o);
  ASSERT_TRUE(r.finite);
  EXPECT_LT(r.K_r, 0.5 * 50.0);
}

// Zero reference, zero human torque, zero state: nothing moves.
TEST(SimulateInteraction, RestStaysAtRest) {
  InteractionOptions o = Options();
  o.reference_amplitude = 0.0;
  o.human_amplitude = {0.0, 0.0};
  const InteractionResult r = SimulateInteraction(Robot(), Humans(), Transition(), 0.002, Gains(), o);
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    ASSERT_EQ(r.tau_plat[k], 0.0);
    ASSERT_EQ(r.phi_l[k], 0.0);
  }
}

// An unstable loop is reported (finite = false, series cut), not thrown.
TEST(SimulateInteraction, DivergenceIsReported) {
  std::vector<Eigen::MatrixXd> K = Gains();
  for (auto& Ki : K) Ki *= -3.0;
  const InteractionResult r = SimulateInteraction(Robot(), Humans(), Transition(), 0.002, K, Options());
  EXPECT_FALSE(r.finite);
  EXPECT_LT(r.time.size(), 2000u);
  EXPECT_EQ(r.mode.size(), r.time.size());
  EXPECT_TRUE(std::isnan(r.K_r));
  EXPECT_TRUE(std::isnan(r.B_r));
}

TEST(SimulateInteraction, RejectsInvalidOptions) {
  InteractionOptions o = Options();
  o.duration = 0.0;
  EXPECT_THROW((void)SimulateInteraction(Robot(), Humans(), Transition(), 0.002, Gains(), o), std::invalid_argument);
  o = Options();
  o.human_amplitude = {1.0};
  EXPECT_THROW((void)SimulateInteraction(Robot(), Humans(), Transition(), 0.002, Gains(), o), std::invalid_argument);
  o = Options();
  o.initial_mode = 2;
  EXPECT_THROW((void)SimulateInteraction(Robot(), Humans(), Transition(), 0.002, Gains(), o), std::invalid_argument);
}

}  // namespace
}  // namespace mjls::hri
