#pragma once

// JSON encoders of the libraries' types: what `mjls ... --json` writes and what
// the Python module returns, from one function per type.

#include <string>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "mjls/core/design.h"

namespace mjls::io {

/// The sign of every gain mjls reads, prints or writes (the paper's), as outputs name it.
inline constexpr char kGainConventionText[] = "u = K x";

/// Matrices as lists of rows, vectors as lists.
nlohmann::json ToJson(const Eigen::MatrixXd& M);
nlohmann::json ToJson(const Eigen::VectorXd& v);

/// A design: method, solver, the outcome (termination, iterations, message, warnings; `converged`
/// is DesignResult::succeeded), the residuals, per mode K (u = K x), P, r_σ(F_i + B_iK_i) and its
/// verdict, the mean-square radius with its error bound and three-valued verdict, and what the solver adds (cost_change; Newton–Kleinman's
/// relative_residual, lyapunov_rcond, warm_start, warmup_iterations; RR's mu, alpha, lambda,
/// min_rcond, L). The schema of `mjls design --json` (docs/cli.md).
nlohmann::json ToJson(const core::DesignResult& result);

/// Serializes with two-space indentation and a final newline, non-finite numbers as null
/// (JSON has no inf/NaN).
std::string DumpJson(const nlohmann::json& j);

}  // namespace mjls::io
