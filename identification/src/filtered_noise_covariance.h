#pragma once

// The covariance of the log-parameters θ under the output-error noise model
// "white input noise filtered by the fitted dynamics, plus white sensor noise
// on each output channel (φ_l, and ω_l when it is fitted)".

#include <vector>

#include <Eigen/Dense>

#include "diagnostics.h"
#include "segment_data.h"

namespace mjls::identification::internal {

/// The noise levels of the model, in the units of the whitened φ residuals.
struct FilteredNoiseLevels {
  double input_var = 0.0;   ///< a = σ_w²/σ_φ²: white noise on u = 𝒥 F_s − τ_h (N·m, per sample)
  double output_var = 0.0;  ///< b_φ = σ_e²/σ_φ²: white noise on φ_l (quantisation, encoder)
  double omega_var = 0.0;   ///< b_ω = σ_ε²/σ_ω²: white noise on ω_l, in whitened ω units (0 without ω rows)
};

/// The sandwich Σ = B⁻¹ (a Vᵀ V + Σ_c b_c J̃_cᵀ J̃_c) B⁻¹ restricted to θ (see
/// filtered_noise_covariance.cc), from the whitened residuals and their
/// Jacobian at the solution (rows and columns as in SparseJacobian: per
/// segment its φ rows, then its ω rows when omega_rows and the segment has
/// ω), B = J̃ᵀJ̃, and the fitted totals J, C, K. omega_scale = σ_φ/σ_ω, the
/// ratio of the whitening weights of ω and φ rows (unused without ω rows).
/// *levels receives (a, b_φ, b_ω).
Eigen::Matrix3d FilteredNoiseCovariance(const std::vector<SegmentData>& data,
                                        const std::vector<double>& residuals,
                                        const SparseJacobian& jacobian, const Eigen::MatrixXd& normal,
                                        double J, double C, double K, int substeps, bool omega_rows,
                                        double omega_scale, FilteredNoiseLevels* levels);

}  // namespace mjls::identification::internal
