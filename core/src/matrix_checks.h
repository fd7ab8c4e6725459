#pragma once

// The one set of input checks on matrices in mjls::core (shape, finiteness,
// symmetry, definiteness), shared by the system, the weights, the recursions'
// terminal costs and the coupled Lyapunov solve, so that every message reads
// the same: "<field> of mode <i>: expected ...". Private to mjls::core.

#include <cstddef>
#include <string>

#include <Eigen/Dense>

namespace mjls::core::internal {

/// M is symmetric when every |M − Mᵀ|_ij ≤ kSymmetryTolerance · max(1, max_ij |M_ij|).
inline constexpr double kSymmetryTolerance = 1e-10;
/// M is positive semidefinite when λ_min(½(M + Mᵀ)) ≥ −kSemidefiniteTolerance · max(1, max_ij |M_ij|).
inline constexpr double kSemidefiniteTolerance = 1e-12;

/// "3x2".
std::string Shape(Eigen::Index rows, Eigen::Index cols);
/// "<field> of mode <mode + 1>" (`mode` 0-based; users count from 1).
std::string OfMode(const std::string& field, int mode);

/// Throws "<field>: expected one matrix per mode (<modes>), got <count>".
void CheckCount(std::size_t count, int modes, const std::string& field);
/// Throws "<what>: expected <rows>x<cols>, got <r>x<c>" or "<what>: expected finite entries".
void CheckShapeAndFinite(const Eigen::MatrixXd& M, const std::string& what, Eigen::Index rows,
                         Eigen::Index cols);
/// Throws "<what>: expected a symmetric matrix".
void CheckSymmetric(const Eigen::MatrixXd& M, const std::string& what);

enum class Definiteness { kSemidefinite, kDefinite };
/// Throws "<what>: expected positive semidefinite" or "<what>: expected positive
/// definite" (followed by " (<note>)" when `note` is not empty). Checks ½(M + Mᵀ);
/// call CheckSymmetric first where symmetry is required.
void CheckDefinite(const Eigen::MatrixXd& M, const std::string& what, Definiteness definiteness,
                   const std::string& note = "");

/// CheckShapeAndFinite (n×n), CheckSymmetric and CheckDefinite in that order.
void CheckSymmetricMatrix(const Eigen::MatrixXd& M, const std::string& what, Eigen::Index n,
                          Definiteness definiteness, const std::string& note = "");

}  // namespace mjls::core::internal
