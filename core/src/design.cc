#include "mjls/core/design.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "mjls/core/format.h"

namespace mjls::core {
namespace {

bool Finished(Termination termination) {
  return termination == Termination::kConverged || termination == Termination::kHorizonReached;
}

DesignResult FromRecursion(const RecursionResult& r, DesignMethod method) {
  DesignResult result;
  result.method = method;
  result.solver = DesignSolver::kBackwardRecursion;
  result.outcome = Outcome{r.termination, r.iterations, r.message, {}};
  result.K = r.K;
  result.P = r.P;
  result.residual = r.residual;
  result.gain_change = r.gain_change;
  return result;
}

DesignResult SolveSteadyState(const DesignProblem& problem, double stability_tolerance) {
  CoupledRiccatiOptions options;
  options.stability_tolerance = stability_tolerance;
  const CoupledRiccatiResult r = SolveCoupledRiccati(problem.system, problem.weights, options);
  DesignResult result;
  result.solver = DesignSolver::kNewtonKleinman;
  result.outcome = Outcome{r.termination, r.iterations, r.message, {}};
  result.K = r.K;
  result.P = r.P;
  result.residual = r.residual;
  result.steady_state = SteadyStateDetails{r.warmup_iterations, r.relative_residual, r.lyapunov_rcond, r.warm_start};
  return result;
}

DesignResult SolveLqr(const DesignProblem& problem) {
  const RecursionResult r = SolveLqrRecursion(problem.system, problem.weights, problem.terminal, problem.recursion);
  DesignResult result = FromRecursion(r, DesignMethod::kLqr);
  result.cost_change = r.cost_change;
  return result;
}

DesignResult SolveRobust(const DesignProblem& problem) {
  if (!problem.robust) throw std::invalid_argument("robust: missing section (mu, alpha) required by method rr");
  if (!problem.system.has_uncertainty())
    throw std::invalid_argument("modes: H, E_F and E_B are required by method rr");
  const RobustResult r =
      SolveRobustRecursion(problem.system, problem.weights, problem.terminal, *problem.robust);
  DesignResult result = FromRecursion(r, DesignMethod::kRobust);
  result.outcome.warnings = r.warnings;
  result.robust = RobustDetails{problem.robust->mu, problem.robust->alpha, r.lambda, r.min_rcond, r.L};
  return result;
}

// The closed loop of the gains on the nominal system and the structural (PBH) warnings;
// a finished design that does not stabilize becomes kNotStabilizing.
void CheckClosedLoop(const JumpLinearSystem& system, double tolerance, DesignResult* result) {
  std::vector<UncontrollableMode> uncontrollable;
  if (!result->K.empty()) {
    result->closed_loop = AssessClosedLoop(system, result->K, tolerance);
    uncontrollable = result->closed_loop.uncontrollable;
  } else {
    result->closed_loop.mean_square = Assess(std::numeric_limits<double>::infinity(),
                                             StabilityCriterion::kMeanSquare, tolerance);
    result->closed_loop.uncontrollable = uncontrollable = FindUncontrollableModes(system);
  }
  Outcome& outcome = result->outcome;
  for (const auto& u : uncontrollable) outcome.warnings.push_back(Describe(u));
  if (Finished(outcome.termination) && !result->closed_loop.mean_square.stable) {
    outcome.termination = Termination::kNotStabilizing;
    const StabilityVerdict& ms = result->closed_loop.mean_square;
    outcome.message =
        ms.verdict == Verdict::kUndecided
            ? "double precision cannot decide whether the gains stabilize the closed loop in the mean square sense "
              "(r_sigma(T) = " + FormatNumber(ms.radius, 17) + ", within tolerance " + FormatNumber(tolerance, 6) +
                  " + error bound " + FormatNumber(ms.radius_bound, 3) + " of 1)"
            : "the gains do not stabilize the closed loop in the mean square sense (r_sigma(T) = " +
                  FormatNumber(ms.radius, 12) + ", required < 1 - " + FormatNumber(tolerance + ms.radius_bound, 6) +
                  ")";
  }
}

}  // namespace

const char* ToString(DesignSolver solver) {
  return solver == DesignSolver::kNewtonKleinman ? "newton_kleinman" : "backward_recursion";
}

bool DesignOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (steady_state && method != DesignMethod::kLqr) return fail("steady_state: available with method lqr only");
  if (!(stability_tolerance >= 0.0) || !(stability_tolerance < 1.0))
    return fail("stability_tolerance: expected a number in [0, 1)");
  return true;
}

bool DesignResult::succeeded() const { return Finished(outcome.termination) && closed_loop.mean_square.stable; }

DesignResult Design(const DesignProblem& problem, const DesignOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  DesignResult result = options.method == DesignMethod::kRobust ? SolveRobust(problem)
                        : options.steady_state                   ? SolveSteadyState(problem, options.stability_tolerance)
                                                                 : SolveLqr(problem);
  result.method = options.method;
  result.stability_tolerance = options.stability_tolerance;
  CheckClosedLoop(problem.system, options.stability_tolerance, &result);
  return result;
}

}  // namespace mjls::core
