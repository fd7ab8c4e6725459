#pragma once

// The interaction test of the paper's Section 6.1: the SRPAR with the human in
// a Markov-switching mode, the impedance law (eq. 1) around an RR-DMJLS (or
// LQR-DMJLS) force loop, and the RMS stiffness and damping of eqs. (24)-(25).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/hri/srpar.h"

namespace mjls::hri {

/// What the paper leaves open (reference, human torque, duration), with our
/// defaults; the scenario's `simulation:` section sets them.
struct InteractionOptions {
  double duration = 10.0;  ///< [s], > 0
  /// Mean dwell per mode [s] (one entry per mode, each ≥ T_s): the run's mode
  /// sequence is the chain per step with these dwells and the transition's
  /// jumps (core::PerStepChain), a readable time scale. Empty: the transition
  /// per sample step as given (the model's own chain).
  std::vector<double> mean_dwell;
  int initial_mode = 0;  ///< 0-based
  std::uint64_t seed = 7;
  /// φ_d = amplitude·sin(2π·frequency·t), ω_d = dφ_d/dt [rad, Hz].
  double reference_amplitude = 0.2;
  double reference_frequency = 0.5;
  /// τ_h = human_amplitude[θ]·sin(2π·human_frequency·t) [N·m], one per mode.
  std::vector<double> human_amplitude = {2.0, 0.0};
  double human_frequency = 0.3;
  /// Feed back the φ_m disturbance of eq. (20) through the spring relation
  /// φ_m = ρN_p(𝒥φ_l + F_s/K_s) (the physical plant); false drops it, as the
  /// design model does.
  bool phi_m_feedback = true;
  ImpedanceParameters impedance{50.0, 1.0, 0.03, ReferenceConversion::kForce};

  bool IsValid(std::string* why) const;
};

/// Time series (one entry per sample k = 0..steps−1, t = k·T_s) and metrics.
struct InteractionResult {
  std::vector<double> time;
  std::vector<int> mode;          ///< 0-based θ_k
  std::vector<double> tau_plat;   ///< platform torque 𝒥 F_s [N·m]
  std::vector<double> tau_d;      ///< impedance-law torque reference [N·m]
  std::vector<double> tau_h;      ///< human torque [N·m]
  std::vector<double> phi_l, phi_d;      ///< [rad]
  std::vector<double> omega_l, omega_d;  ///< [rad/s]
  std::vector<double> u;          ///< motor velocity ω_m [rad/s]
  /// Eqs. (24)-(25): K_r = RMS{τ_Kv}/RMS{e_φ}, B_r = RMS{τ_Bv}/RMS{e_ω},
  /// τ_Kv = τ_plat − B_v e_ω, τ_Bv = τ_plat − K_v e_φ, e_φ = φ_d − φ_l + ε φ_l, e_ω = ω_d − ω_l.
  /// NaN when the run diverged (finite = false).
  double K_r = 0.0;
  double B_r = 0.0;
  /// RMS of τ_plat − τ_d (torque tracking error).
  double torque_tracking_rms = 0.0;
  /// Fraction of samples spent in each mode.
  std::vector<double> mode_occupancy;
  /// false if the state blew up (non-finite or |x| > 1e12; the series stop
  /// there). Reported, not thrown.
  bool finite = true;
};

/// The chain per step the interaction run draws its modes from: `transition`
/// itself, or with options.mean_dwell the chain of core::PerStepChain (its
/// jumps, those dwells). Throws std::invalid_argument naming
/// simulation.mean_dwell and the mode when that chain does not exist.
Eigen::MatrixXd InteractionChain(const Eigen::MatrixXd& transition, const InteractionOptions& options,
                                 double sample_time);

/// The mode sequence of a chain per sample step: θ_0 = initial_mode (0-based),
/// one transition per step, uniform draws (53-bit) from std::mt19937_64(seed).
std::vector<int> MarkovModeSequence(const Eigen::MatrixXd& transition, int initial_mode, int steps,
                                    std::uint64_t seed);

/// Simulates the plant x_a = [Ḟ_s, F_s, φ_l] (ZOH of eq. 20 per mode, inputs ω_m and τ_h), the integrator x_int
/// of eq. (22), u = K_θ [x_a; x_int], and r = c·τ_d (c = 1 torque, 1/𝒥 force). K: one 1×4 gain per mode (u = K
/// x); sample_time T_s [s] > 0. Cost and memory: O(duration / T_s) samples. Throws std::invalid_argument for
/// invalid options, robot, humans or sizes; a run that blows up is reported (finite = false), not thrown.
[[nodiscard]] InteractionResult SimulateInteraction(const RobotParameters& robot,
                                                    const std::vector<HumanParameters>& humans,
                                                    const Eigen::MatrixXd& transition,
                                                    double sample_time,
                                                    const std::vector<Eigen::MatrixXd>& K,
                                                    const InteractionOptions& options);

/// RMS{·} of eq. (24).
double Rms(const std::vector<double>& values);

}  // namespace mjls::hri
