#pragma once

// Identification from logs without a mode column: the mode of every sample,
// the chain's transition matrix and the per-mode (J_h, C_h, K_h) together.
//
// A hidden Markov model over the samples of each gap-free stretch whose
// emission is the load model's one-step prediction density
//   a_k = β₁ u_k + β₂ v_k + β₃ φ_k + e_k,  β = (1/J, −C/J, −K/J),
// a_k, v_k the central second and first differences of φ_l at sample k,
// e_k Gaussian with a small outlier component; Baum–Welch EM (Rabiner 1989)
// with a weighted least-squares M-step (a Markov-switching regression,
// Hamilton 1989) from several initialisations (k-means of windowed fits), the
// best likelihood kept, a mode emptied during EM re-seeded by splitting the
// worst-fitting one; Viterbi labels; then the output-error fit of Identify()
// on the decoded segments. Modes are numbered by increasing K_h.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/hri/srpar.h"
#include "mjls/identification/identify.h"
#include "mjls/identification/log.h"
#include "mjls/identification/transition_estimate.h"

namespace mjls::identification {

/// The largest number of modes --modes auto compares and the cap on S.
inline constexpr int kMaxSwitchingModes = 8;

struct SwitchingOptions {
  int num_modes = 2;               ///< S, 1..kMaxSwitchingModes
  int restarts = 6;                ///< initialisations (k-means seeds), ≥ 1
  int max_em_iterations = 200;     ///< ≥ 1
  double tolerance = 1e-7;         ///< stop when the log-likelihood gains < tolerance × samples
  double window_seconds = 0.1;     ///< windows of the initial equation-error fits, > 0
  double outlier_probability = 0.01;  ///< weight of the wide emission component, in [0, 0.5)
  double outlier_scale = 20.0;     ///< its standard deviation in units of σ_m, > 1
  std::uint64_t seed = 1;          ///< k-means seeds
  /// A mode whose posterior holds fewer samples during EM is re-seeded by
  /// splitting the worst-fitting mode (internal::RunEm), ≥ 0.
  double min_occupancy = 200.0;
  int max_reseeds = 4;             ///< re-seeds per EM run, ≥ 0
  bool IsValid(std::string* why) const;
};

/// The decoded mode of every sample of one log.
struct SampleLabels {
  std::vector<int> mode;             ///< 1-based, in K_h order
  std::vector<double> probability;   ///< posterior probability of that mode
};

struct SwitchingResult {
  /// Non-empty when the logs do not support S modes (a decoded mode holds too
  /// little data for the output-error fit): the reason; `fit` is then empty.
  std::string failure;
  IdentificationResult fit;          ///< output-error fit per decoded mode, K_h increasing
  Eigen::MatrixXd transition;        ///< per-sample s × s, rows in the modes' order (chain.P)
  /// The chain from the HMM's expected one-step transition counts: 95 % Wilson
  /// intervals and the mean dwell T_s/(1 − p_ii) per mode with its interval
  /// (unbiased by visits too short to decode, unlike dwell_time_s).
  TransitionEstimate chain;
  double sample_time = 0.0;          ///< s, median time step of the logs
  std::vector<double> dwell_time_s;  ///< mean length of the decoded runs per mode
  /// Decoded runs shorter than options.min_segment_samples, which the
  /// output-error refit leaves out (their samples still count in the HMM,
  /// the labels, the chain and the dwell times), and their samples.
  int short_runs = 0;
  int short_run_samples = 0;
  int reseeds = 0;                   ///< emptied modes re-seeded during EM (best start)
  double log_likelihood = 0.0;       ///< of the HMM at the EM optimum (density of φ_l in rad)
  int parameters = 0;                ///< free HMM parameters (BIC)
  int samples = 0;                   ///< samples the HMM scored
  int em_iterations = 0;             ///< of the best initialisation
  double ambiguous_fraction = 0.0;   ///< samples whose chosen mode has posterior < 0.9
  std::vector<SampleLabels> labels;  ///< one per log
};

/// Throws std::invalid_argument for invalid options, an invalid load side or
/// no data. When a decoded mode holds too little data for the output-error fit
/// (the logs support fewer than S modes), result.failure says so. Mode labels
/// in the logs, if any, are ignored.
[[nodiscard]] SwitchingResult IdentifySwitching(const std::vector<ExperimentLog>& logs,
                                                const hri::RobotParameters& robot,
                                                const IdentificationOptions& options,
                                                const SwitchingOptions& switching);

/// One row of the BIC comparison: BIC = −2 log L + parameters · ln(samples).
struct ModeCount {
  int modes = 0;
  double log_likelihood = 0.0;
  int parameters = 0;
  double bic = 0.0;
  /// False when the decoded modes do not hold enough data for the output-error
  /// fit (`reason` says which mode and how much); such a row is not chosen.
  bool fitted = true;
  std::string reason;
};

struct ModeSelection {
  std::vector<ModeCount> table;  ///< S = 1..max_modes
  int best = 0;                  ///< S of the smallest BIC among the fitted rows; 0 when none
  SwitchingResult result;        ///< the full fit at S = best (result.failure when none fits)
};

/// Fits the HMM for S = 1..max_modes (switching.num_modes ignored), picks the
/// smallest BIC among the S whose decoded modes can be fitted, then the
/// output-error fit at that S. When no S can, result.failure lists why.
[[nodiscard]] ModeSelection SelectModeCount(const std::vector<ExperimentLog>& logs,
                                            const hri::RobotParameters& robot,
                                            const IdentificationOptions& options,
                                            const SwitchingOptions& switching, int max_modes = 4);

/// Parametric bootstrap: `replicates` logs simulated from the fitted model
/// along the decoded mode path with the logged input (the bootstrap is
/// conditional on both, as a fixed-design residual bootstrap is on its
/// regressors), the fitted dynamics, plus the fit's φ_l output residuals,
/// standardised by their mode's σ_phi, resampled in circular blocks of 1 s
/// (which keeps their colour) and scaled by the σ_phi of the mode they land
/// in; each re-identified from scratch (HMM and segmentation included); a
/// replicate that loses a mode counts as failed. Per mode the standard
/// deviations and covariance of (J_h, C_h, K_h) over the replicates, and 95 %
/// intervals estimate · exp(±1.96 s_log), s_log the SD of the replicates' log θ.
struct BootstrapResult {
  int replicates = 0;  ///< that gave a fit
  int failed = 0;      ///< that did not (a mode lost)
  std::vector<std::array<double, 3>> std_error;
  std::vector<std::array<std::array<double, 2>, 3>> ci95;
  std::vector<std::array<std::array<double, 3>, 3>> covariance;  ///< of (J_h, C_h, K_h) per mode
  /// Of (log J_h, log C_h, log K_h) per mode.
  std::vector<std::array<std::array<double, 3>, 3>> log_covariance;
  std::vector<double> label_accuracy;  ///< per replicate, fraction of samples decoded right
};

[[nodiscard]] BootstrapResult BootstrapSwitching(const std::vector<ExperimentLog>& logs,
                                                 const hri::RobotParameters& robot,
                                                 const IdentificationOptions& options,
                                                 const SwitchingOptions& switching,
                                                 const SwitchingResult& fit, int replicates,
                                                 std::uint64_t seed);

/// Puts the bootstrap's standard deviations, 95 % intervals and covariances
/// (over the replicates; covariance_model "bootstrap") in place of the output-error ones of fit->fit, which
/// take the decoded segmentation as known. Throws std::invalid_argument when
/// the mode counts differ.
void UseBootstrapUncertainty(const BootstrapResult& bootstrap, SwitchingResult* fit);

/// Pairs of modes that the data do not tell apart: every parameter's 95 %
/// interval overlaps (bootstrap intervals when `bootstrap` is not null, else
/// the output-error ones), or more than 5 % of the samples have a posterior
/// below 0.9, or bootstrap replicates lost a mode. One message per finding,
/// empty when the modes are distinct.
std::vector<std::string> DistinguishabilityWarnings(const SwitchingResult& fit,
                                                    const BootstrapResult* bootstrap);

}  // namespace mjls::identification
