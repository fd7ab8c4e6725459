#pragma once

// Synthetic experiment logs for tests and for planning experiments: the load
// side model driven by a multisine spring force, with a Markov mode sequence,
// sensor noise, encoder quantization, force outliers and gaps.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/hri/srpar.h"
#include "mjls/identification/log.h"

namespace mjls::identification {

/// Caps checked by SyntheticLogOptions::IsValid before anything is allocated:
/// samples simulated, (duration + gaps × gap_duration) × sample_rate (10 M
/// samples is 5.5 h at 500 Hz, about 0.6 GB of CSV), and gaps.
inline constexpr double kMaxSyntheticSamples = 1e7;
inline constexpr int kMaxSyntheticGaps = 10000;

/// How the mode sequence of a synthetic log is drawn from `transition`, the
/// chain per sample step (as everywhere in mjls).
enum class ModeSwitching {
  /// One step of the chain per sample interval: geometric dwell times with mean
  /// T_s / (1 − p_ii), the model every analysis of mjls assumes.
  kPerStep,
  /// Dwell segments of uniform length in [segment_min, segment_max] s, each
  /// ended by a jump drawn from the chain's embedded jump chain (row i's
  /// off-diagonal entries, renormalized; a mode with none stays): the chain's
  /// jump probabilities on a chosen, readable time scale (a semi-Markov chain).
  kSegments,
};

struct SyntheticLogOptions {
  double duration = 20.0;        ///< s of logged time (gaps excluded), > 0
  double sample_rate = 500.0;    ///< Hz, > 0
  std::uint64_t seed = 1;
  ModeSwitching switching = ModeSwitching::kPerStep;
  double segment_min = 1.0;      ///< s, with kSegments: mode dwell time drawn uniformly in [min, max]
  double segment_max = 3.0;
  int initial_mode = 1;          ///< 1-based; 0 draws it uniformly
  double excitation_phi = 0.1;   ///< target RMS of K_h φ_l / K_h: F_s RMS = excitation_phi K_h / 𝒥
  double f_min = 0.2;            ///< Hz, multisine band
  double f_max = 12.0;
  int num_sines = 12;
  double phi_noise = 0.0;        ///< rad, white noise std on φ_l
  double encoder_resolution = 0.0;  ///< rad per count; 0: no quantization
  double force_noise = 0.0;      ///< N, white noise std on F_s
  double outlier_rate = 0.0;     ///< fraction of F_s samples replaced by a spike
  double outlier_magnitude = 50.0;  ///< N, spikes of ±[0.5, 1] × this added to F_s
  int gaps = 0;                  ///< number of gaps (samples dropped, dynamics continue)
  double gap_duration = 0.3;     ///< s
  bool log_omega = false;
  double omega_noise = 0.0;      ///< rad/s
  double tau_h_amplitude = 0.0;  ///< N·m, RMS of the human's voluntary torque multisine
  bool log_tau_h = false;
  int simulation_substeps = 16;  ///< RK4 sub-steps per sample interval (truth)
  /// Drive the true dynamics with the linear interpolation of the sampled true
  /// inputs instead of the continuous multisine. A fit with
  /// InputInterpolation::kLinear then sees exactly this input and matches a
  /// noise-free log (up to RK4 error); with the continuous input an
  /// interpolating fit has a small bias, as on a real rig.
  bool piecewise_linear_input = false;
  bool IsValid(std::string* why) const;
};

/// Simulates a log. Only the load side of `robot` (J_plat > 0, C_plat ≥ 0, jacobian ≠ 0)
/// is used; `human` holds one entry per mode (J_h > 0, C_h ≥ 0, K_h > 0); `transition` is
/// the s×s row-stochastic chain per sample step (see ModeSwitching for how it is used). Mode labels in the log are 1-based. Cost: O(samples ·
/// simulation_substeps). Throws std::invalid_argument naming the field for invalid inputs.
[[nodiscard]] ExperimentLog SimulateLog(const hri::RobotParameters& robot,
                                        const std::vector<hri::HumanParameters>& human,
                                        const Eigen::MatrixXd& transition,
                                        const SyntheticLogOptions& options);

}  // namespace mjls::identification
