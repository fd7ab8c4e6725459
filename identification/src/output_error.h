#pragma once

// The output-error fit of one mode (Ceres, kept out of this header).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "diagnostics.h"
#include "mjls/hri/srpar.h"
#include "mjls/identification/identify.h"
#include "segment_data.h"

namespace mjls::identification::internal {

/// Whitening of the output residuals: e_φ/σ_φ and, when use_omega, e_ω/σ_ω.
struct Weights {
  double inv_sigma_phi = 1.0;
  double inv_sigma_omega = 1.0;
  bool use_omega = false;
};

/// The outcome of one Solve.
struct SolveSummary {
  bool converged = false;
  std::string message;  ///< Ceres' termination message
  int iterations = 0;
  int num_residuals = 0;
  int num_effective_parameters = 0;
  double final_cost = 0.0;  ///< ½ Σ ẽ²
};

/// Parameters θ = (log J_h, log C_h, log K_h), shared by the mode's segments,
/// and (φ₀, ω₀) per segment; see output_error.cc for the residuals. `data`
/// must outlive the problem.
class OutputErrorProblem {
 public:
  OutputErrorProblem(const std::vector<SegmentData>& data, const hri::RobotParameters& robot,
                     const IdentificationOptions& options, const std::array<double, kNumParams>& theta,
                     std::vector<std::array<double, 2>> x0);
  ~OutputErrorProblem();
  OutputErrorProblem(const OutputErrorProblem&) = delete;
  OutputErrorProblem& operator=(const OutputErrorProblem&) = delete;

  /// Solves from the current parameters with these weights, with
  /// options.loss when `robust`, else least squares; the parameters move to
  /// the solution.
  SolveSummary Solve(const Weights& weights, bool robust);

  const std::array<double, kNumParams>& theta() const;
  const std::vector<std::array<double, 2>>& x0() const;

  /// Whitened residuals and their Jacobian at the current parameters, as in
  /// the last Solve. False when they cannot be evaluated there (a residual
  /// block failed: non-finite values, e.g. F_s of 1e300); the outputs are
  /// then unspecified.
  [[nodiscard]] bool Evaluate(std::vector<double>* residuals, SparseJacobian* jacobian);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mjls::identification::internal
