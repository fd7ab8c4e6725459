#pragma once

// One entry point for a gain design (the Ceres/Drake shape): a problem and its
// options in; the gains, their outcome and the closed-loop check out. What
// `mjls design` and `mjls.design` call, so both give the same result.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/jump_linear_system.h"
#include "mjls/core/riccati.h"
#include "mjls/core/robust_regulator.h"
#include "mjls/core/stability.h"
#include "mjls/core/types.h"

namespace mjls::core {

/// A design problem: the system, its weights and terminal P_i(N), the
/// recursions' options and, for RR-DMJLS, its options (μ, α).
struct DesignProblem {
  JumpLinearSystem system;
  QuadraticWeights weights;
  std::vector<Eigen::MatrixXd> terminal;
  RecursionOptions recursion;
  std::optional<RobustOptions> robust;  ///< required by DesignMethod::kRobust
};

/// The algorithm that produced the gains.
enum class DesignSolver {
  kBackwardRecursion,  ///< LQR-DMJLS (paper eqs. 4–6) or RR-DMJLS, from P_i(N)
  kNewtonKleinman,     ///< LQR-DMJLS steady state: the coupled algebraic Riccati equations
};
const char* ToString(DesignSolver solver);  // "backward_recursion", "newton_kleinman"

struct DesignOptions {
  DesignMethod method = DesignMethod::kLqr;
  /// LQR only: solve the coupled algebraic Riccati equations (Newton–Kleinman)
  /// instead of the finite backward recursion.
  bool steady_state = false;
  /// The closed loop is mean-square stable iff r_σ(𝒯) < 1 − stability_tolerance, in [0, 1).
  double stability_tolerance = kStabilityTolerance;

  /// False with a reason naming the field ("steady_state: available with method lqr only").
  bool IsValid(std::string* why) const;
};

/// What Newton–Kleinman adds (CoupledRiccatiResult).
struct SteadyStateDetails {
  int warmup_iterations = 0;
  double relative_residual = 0.0;
  double lyapunov_rcond = 0.0;
  std::string warm_start;
};

/// What RR-DMJLS adds (RobustResult and its options).
struct RobustDetails {
  double mu = 0.0;  ///< +∞: the exact limit
  double alpha = 0.0;
  std::vector<double> lambda;
  double min_rcond = 1.0;
  std::vector<Eigen::MatrixXd> L;
};

struct DesignResult {
  DesignMethod method = DesignMethod::kLqr;
  DesignSolver solver = DesignSolver::kBackwardRecursion;
  /// The solver's outcome, then the closed-loop check's: a finished design whose gains do not
  /// stabilize the nominal system in the mean square becomes kNotStabilizing. Warnings: the
  /// solver's, then every eigenvalue of F_i no gain can move (PBH, Describe).
  Outcome outcome;
  std::vector<Eigen::MatrixXd> K;  ///< u = K_i x (the paper's sign), m×n per mode
  std::vector<Eigen::MatrixXd> P;  ///< n×n per mode
  double residual = 0.0;     ///< the solver's relative fixed-point residual
  double gain_change = 0.0;  ///< recursions: the last step's relative change of K (information)
  std::optional<double> cost_change;  ///< recursion (LQR): the stopping measure
  std::optional<SteadyStateDetails> steady_state;
  std::optional<RobustDetails> robust;
  /// AssessClosedLoop on the nominal system (empty radii, mean_square.radius = +∞ when there are no gains).
  ClosedLoopStability closed_loop;
  double stability_tolerance = kStabilityTolerance;

  /// The solver finished (converged or ran its horizon) and the gains stabilize in the mean square.
  bool succeeded() const;
};

/// Designs the gains. Throws std::invalid_argument for invalid options or a problem without
/// what the method needs (rr: `robust` and the system's H, E_F, E_B; messages name them),
/// and as the solvers do for inconsistent sizes. Numerical failure is in the outcome.
/// Cost: the solver's (riccati.h, robust_regulator.h) plus one AssessClosedLoop.
[[nodiscard]] DesignResult Design(const DesignProblem& problem, const DesignOptions& options = {});

}  // namespace mjls::core
