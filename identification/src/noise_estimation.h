#pragma once

// Noise levels of the output residuals, used to whiten them between the
// output-error rounds.

#include <array>
#include <cstddef>
#include <vector>

#include "mjls/hri/srpar.h"
#include "segment_data.h"

namespace mjls::identification::internal {

/// Robust noise level of residuals e: σ from the MAD, then the RMS of the
/// residuals within 4σ. 0 when e is empty.
double NoiseLevel(const std::vector<double>& e);

/// Output residuals of one mode's segments at given parameters.
struct Residuals {
  std::vector<double> phi, omega;  ///< φ_sim − φ_k, ω_sim − ω_k (ω only where logged)
  double phi_sum_sq = 0.0;         ///< Σ (φ_sim − φ_k)²
  double phi_measured_var = 0.0;   ///< variance of the measured φ
  std::size_t count = 0;           ///< samples
};

/// Simulates each segment from its x0 (φ₀, ω₀) with `substeps` RK4 steps per
/// sample interval, as the output-error fit does.
Residuals ComputeResiduals(const std::vector<SegmentData>& data, const hri::RobotParameters& robot,
                           const hri::HumanParameters& human,
                           const std::vector<std::array<double, 2>>& x0, int substeps);

}  // namespace mjls::identification::internal
