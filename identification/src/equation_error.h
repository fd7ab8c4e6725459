#pragma once

// The equation-error fit that starts the output-error fit (see equation_error.cc).

#include <array>
#include <vector>

#include "segment_data.h"

namespace mjls::identification::internal {

/// Total load-side coefficients J = J_plat + J_h, C = C_plat + C_h, K = K_h.
struct EquationErrorFit {
  double J = 0.0, C = 0.0, K = 0.0;
  bool ok = false;  ///< all finite
};

/// Linear least squares on the model integrated twice, pooled over `data`
/// (one mode's segments).
EquationErrorFit FitEquationError(const std::vector<SegmentData>& data);

/// (φ₀, ω₀) of each segment of `data` for the coefficients (J, C, K).
std::vector<std::array<double, 2>> InitialStates(const std::vector<SegmentData>& data, double J,
                                                 double C, double K);

}  // namespace mjls::identification::internal
