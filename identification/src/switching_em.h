#pragma once

// The Markov-switching regression behind IdentifySwitching (switching.h):
// per-sample regressors, emissions, the weighted least-squares M-step and
// Baum–Welch EM from several initialisations. No Ceres here.

#include <vector>

#include <Eigen/Dense>

#include "mjls/identification/switching.h"

namespace mjls::identification::internal {

/// One gap-free stretch [begin, end) of log `log_index`, with the regression
/// at its interior samples begin+1 .. end−2 (row r is sample begin+1+r):
/// a = β₁ u + β₂ v + β₃ φ + e, x = (u, v, φ). ∂e/∂φ_{k+1} = d_a − β₂ d_v.
struct SwitchingSequence {
  int log_index = 0;
  std::size_t begin = 0, end = 0;
  Eigen::MatrixXd x;   ///< rows (u_k, v_k, φ_k)
  Eigen::VectorXd a;   ///< second difference of φ_l
  Eigen::VectorXd d_a, d_v;  ///< ∂a/∂φ_{k+1}, ∂v/∂φ_{k+1}
  Eigen::Index rows() const { return a.size(); }
};

/// Splits every log at its time gaps (options.gap_factor), repairs F_s spikes
/// and forms u = 𝒥 F_s − τ_h as the output-error fit does. Stretches shorter
/// than 3 samples have no rows.
std::vector<SwitchingSequence> MakeSequences(const std::vector<ExperimentLog>& logs,
                                             const hri::RobotParameters& robot,
                                             const IdentificationOptions& options);

struct HmmModel {
  Eigen::MatrixXd beta;        ///< s × 3
  Eigen::VectorXd sigma;       ///< s, emission standard deviation (rad/s²), one value in every mode
  Eigen::MatrixXd transition;  ///< s × s per sample
  int modes() const { return static_cast<int>(beta.rows()); }
  /// K = −β₃/β₁ of mode m (the ordering key).
  double Stiffness(int m) const { return -beta(m, 2) / beta(m, 0); }
};

struct HmmFit {
  HmmModel model;
  double log_likelihood = 0.0;
  int iterations = 0;
  std::vector<Eigen::MatrixXd> posterior;  ///< per sequence, rows × s
  int samples = 0;                         ///< rows scored
  /// Σ_k P(mode i at k, mode j at k+1 | data) at the last E-step (s × s), the
  /// expected one-step transition counts behind `model.transition`.
  Eigen::MatrixXd counts;
  int reseeds = 0;  ///< emptied modes re-seeded by splitting another (RunEm)
};

/// log p(a_k | mode m) + log|∂e/∂φ_{k+1}|: the density of φ_{k+1} given the
/// past, Gaussian with an outlier component. rows × s.
Eigen::MatrixXd LogEmission(const SwitchingSequence& seq, const HmmModel& model,
                            const SwitchingOptions& options);

/// Baum–Welch EM from `start`. A mode whose posterior occupancy falls below
/// options.min_occupancy samples is re-seeded: the mode with the largest
/// weighted residual sum of squares is split in two by 2-means of window fits
/// over its samples, and EM goes on. The split is kept only when it raises
/// the log-likelihood by more than the BIC penalty of one more mode
/// (½ (HmmParameters(s) − HmmParameters(s − 1)) ln n); else the fit from
/// before the split is returned (the data hold fewer than s modes).
HmmFit RunEm(const std::vector<SwitchingSequence>& sequences, HmmModel start,
             const SwitchingOptions& options);

/// EM from switching.restarts initialisations, the best log-likelihood kept.
HmmFit FitHmm(const std::vector<SwitchingSequence>& sequences, const SwitchingOptions& options,
              int modes);

/// Free parameters of the HMM with s modes: β per mode, a shared σ, s(s − 1) transitions.
inline int HmmParameters(int s) { return 3 * s + 1 + s * (s - 1); }

}  // namespace mjls::identification::internal
