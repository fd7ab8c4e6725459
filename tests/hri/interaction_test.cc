// Tests of mjls/hri/interaction.h.

#include "mjls/hri/interaction.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "mjls/core/riccati.h"
#include "mjls/hri/robustness.h"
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

// A second simulator of the interaction test, written here: the same sampled
// controller (u = K_θ x, the impedance law of eq. 1, the integrator of eq. 22) on
// the continuous plant of eq. (20) with the φ_m feedback, integrated by classical
// RK4 with `substeps` steps per sample and the inputs held over the sample, where
// SimulateInteraction takes the exact ZOH (a matrix exponential). K_r and B_r by
// eqs. (24)-(25) from its own series.
struct Reference {
  double K_r, B_r, max_phi_error, max_torque_error;
};
Reference ReferenceRun(const std::vector<HumanParameters>& humans, const std::vector<Eigen::MatrixXd>& K,
                       const InteractionOptions& o, const InteractionResult& lib, int substeps) {
  const RobotParameters robot = Robot();
  const double Ts = 0.002, Kv = o.impedance.K_v, Bv = o.impedance.B_v, eps = o.impedance.epsilon;
  const double c = 1.0 / robot.jacobian;  // force reference
  std::vector<Eigen::Matrix3d> A;
  std::vector<Eigen::Vector3d> Bw, Bh;
  for (const HumanParameters& h : humans) {
    const SrparContinuous m = BuildSrparContinuous(robot, h);
    Eigen::Matrix3d a = m.A;
    // φ_m = ρN_p(𝒥φ_l + F_s/K_s) closed through the human's stiffness in the F̈_s row.
    const double J_l = robot.J_plat + h.J_h;
    a(0, 1) += h.K_h / J_l;
    a(0, 2) += h.K_h * robot.K_s * robot.jacobian / J_l;
    A.push_back(a);
    Bw.push_back(m.B.col(0));
    Bh.push_back(m.B_tau_h.col(0));
  }
  const SrparContinuous m0 = BuildSrparContinuous(robot, humans[0]);  // C2, D2: robot only
  Eigen::Vector3d xa = Eigen::Vector3d::Zero();
  double x_int = 0.0, s_Kv = 0, s_Bv = 0, s_ep = 0, s_ew = 0, max_phi = 0, max_tau = 0;
  const double w = 2 * M_PI * o.reference_frequency, wh = 2 * M_PI * o.human_frequency;
  const std::size_t steps = lib.time.size();
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * Ts;
    const int th = lib.mode[k];
    const double phi_d = o.reference_amplitude * std::sin(w * t);
    const double omega_d = o.reference_amplitude * w * std::cos(w * t);
    const double tau_h = o.human_amplitude[th] * std::sin(wh * t);
    Eigen::Vector4d x;
    x << xa, x_int;
    const double u = (K[th] * x)(0, 0);
    const double omega_l = (m0.C2.row(0) * xa)(0) + m0.D2(0, 0) * u, phi_l = xa(2);
    const double tau_d = Bv * (omega_d - omega_l) + Kv * (phi_d - phi_l) + Kv * eps * phi_d;
    const double tau_plat = robot.jacobian * xa(1);
    const double ep = phi_d - phi_l + eps * phi_l, ew = omega_d - omega_l;
    s_Kv += (tau_plat - Bv * ew) * (tau_plat - Bv * ew);
    s_Bv += (tau_plat - Kv * ep) * (tau_plat - Kv * ep);
    s_ep += ep * ep;
    s_ew += ew * ew;
    max_phi = std::max(max_phi, std::abs(phi_l - lib.phi_l[k]));
    max_tau = std::max(max_tau, std::abs(tau_plat - lib.tau_plat[k]));
    x_int += Ts * (c * tau_d - xa(1));
    const double h = Ts / substeps;
    auto f = [&](const Eigen::Vector3d& y) -> Eigen::Vector3d { return A[th] * y + Bw[th] * u + Bh[th] * tau_h; };
    for (int j = 0; j < substeps; ++j) {
      const Eigen::Vector3d k1 = f(xa), k2 = f(xa + 0.5 * h * k1), k3 = f(xa + 0.5 * h * k2), k4 = f(xa + h * k3);
      xa += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  return {std::sqrt(s_Kv / s_ep), std::sqrt(s_Bv / s_ew), max_phi, max_tau};
}

// SimulateInteraction against the RK4 reference, on humans it was not designed for
// (plant 4 of the paper scenario's study draws, eq. 23) and on the nominal ones.
// The reference converges at fourth order (its K_r moves by 1.5e-9 from 20 to 40
// substeps, by 1e-10 from 40 to the exact ZOH, measured): K_r and B_r within 1e-9
// relative of the 40-substep run, which is closer to SimulateInteraction than the
// 20-substep one; the series within 1e-10 rad (φ_l, amplitude 0.2) and 1e-8 N·m (τ_plat).
// (K_r ≈ 52.97, B_r ≈ 0.708 perturbed; 52.96 and 0.631 nominal: B_r, never checked
// before, is now pinned to 1e-9 like K_r, which was allowed ±15 %.)
TEST(SimulateInteraction, MatchesAnRk4ReferenceOnPerturbedHumans) {
  const std::vector<HumanParameters> perturbed = PerturbedPlant(Humans(), {0.08, 0.2, 0.2}, 20240601, 3);
  ASSERT_GT(std::abs(perturbed[0].K_h / Humans()[0].K_h - 1.0), 0.05);  // a human the design did not see
  for (const auto& humans : {perturbed, Humans()}) {
    const InteractionOptions o = Options();
    const InteractionResult lib = SimulateInteraction(Robot(), humans, Transition(), 0.002, Gains(), o);
    ASSERT_TRUE(lib.finite);
    const Reference fine = ReferenceRun(humans, Gains(), o, lib, 20), finer = ReferenceRun(humans, Gains(), o, lib, 40);
    EXPECT_NEAR(lib.K_r, finer.K_r, 1e-9 * finer.K_r);
    EXPECT_NEAR(lib.B_r, finer.B_r, 1e-9 * finer.B_r);
    EXPECT_LT(std::abs(lib.K_r - finer.K_r), std::abs(lib.K_r - fine.K_r));  // the reference converges to it
    EXPECT_LT(finer.max_phi_error, 1e-10);
    EXPECT_LT(finer.max_torque_error, 1e-8);
  }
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
