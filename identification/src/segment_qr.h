#pragma once

// The θ block of (J̃ᵀJ̃)⁻¹ and the rank test, from a QR of the output-error
// Jacobian one segment at a time (its columns: θ, shared, and (φ₀, ω₀) of
// each segment, so J̃ is block-angular and the segments factor apart).

#include <vector>

#include <Eigen/Dense>

#include "diagnostics.h"
#include "segment_data.h"

namespace mjls::identification::internal {

/// The θ block of (J̃ᵀJ̃)⁻¹ into *block (rows and columns of `jacobian` as in
/// SparseJacobian; omega_rows when ω was fitted). False, *block unspecified,
/// when J̃ is rank deficient: a column of J̃ within
///   tol = 20 (m + n) ε max_j ‖J̃ e_j‖   (SuiteSparseQR's default, m × n = J̃'s size)
/// of the span of the other columns (or of the columns before it in the
/// factorization). Memory: a few rows of J̃ at a time and 10 numbers per segment.
bool ThetaInverseNormal(const std::vector<SegmentData>& data, const SparseJacobian& jacobian,
                        bool omega_rows, Eigen::Matrix3d* block);

}  // namespace mjls::identification::internal
