#pragma once

// The covariance of the log-parameters θ under the output-error noise model
// "white input noise filtered by the fitted dynamics, plus white sensor noise".

#include <vector>

#include <Eigen/Dense>

#include "diagnostics.h"
#include "segment_data.h"

namespace mjls::identification::internal {

/// The two noise levels of the model, in the units of the whitened φ residuals.
struct FilteredNoiseLevels {
  double input_var = 0.0;   ///< a = σ_w²/σ_φ²: white noise on u = 𝒥 F_s − τ_h (N·m, per sample)
  double output_var = 0.0;  ///< b = σ_e²/σ_φ²: white noise on φ_l (quantisation, encoder)
};

/// The sandwich Σ = B⁻¹ (a Vᵀ V + b B) B⁻¹ restricted to θ (see
/// filtered_noise_covariance.cc), from the whitened φ residuals and their
/// Jacobian at the solution (rows and columns as in SparseJacobian, no ω rows),
/// B = J̃ᵀJ̃, and the fitted totals J, C, K; *levels receives (a, b).
Eigen::Matrix3d FilteredNoiseCovariance(const std::vector<SegmentData>& data,
                                        const std::vector<double>& residuals,
                                        const SparseJacobian& jacobian, const Eigen::MatrixXd& normal,
                                        double J, double C, double K, int substeps,
                                        FilteredNoiseLevels* levels);

}  // namespace mjls::identification::internal
