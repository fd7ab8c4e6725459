// `mjls design PROBLEM.yaml --method lqr|rr [--json OUT.json] [--mat OUT.mat] [--steady-state]`

#include "design_command.h"

#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "commands.h"
#include "gains_file.h"
#include "mat_file.h"
#include "mjls/core/riccati.h"
#include "mjls/core/robust_regulator.h"
#include "mjls/core/stability.h"
#include "mjls/core/types.h"
#include "problem_file.h"
#include "report.h"

namespace mjls::apps {
namespace {

struct DesignArgs {
  std::string problem;
  DesignSettings settings;
  std::string json, mat;
  bool quiet = false;
};

// What every method hands to the report.
struct DesignOutcome {
  core::Termination termination = core::Termination::kMaxIterations;
  int iterations = 0;
  std::vector<Eigen::MatrixXd> K, P;
  double residual = 0.0;
  double gain_change = 0.0;
  std::string message;
  std::vector<std::string> warnings;
  nlohmann::json extra = nlohmann::json::object();
};

bool Finished(const DesignOutcome& outcome) {
  return outcome.termination == core::Termination::kConverged ||
         outcome.termination == core::Termination::kHorizonReached;
}

// The closed loop of the gains on the nominal system.
struct ClosedLoopCheck {
  std::vector<double> radii;  ///< r_σ(F_i + B_i K_i)
  double mss_radius = std::numeric_limits<double>::infinity();
  bool mss_stable = false;
};

bool Succeeded(const DesignOutcome& outcome, const ClosedLoopCheck& check) {
  return Finished(outcome) && check.mss_stable;
}

std::string FormatRow(const Eigen::MatrixXd& M, Eigen::Index r) {
  std::string row = "[";
  for (Eigen::Index c = 0; c < M.cols(); ++c) row += (c ? ", " : "") + Format(M(r, c));
  return row + "]";
}

DesignOutcome SolveSteadyState(const DesignProblem& problem, double stability_tolerance) {
  core::CoupledRiccatiOptions options;
  options.stability_tolerance = stability_tolerance;
  const core::CoupledRiccatiResult r = core::SolveCoupledRiccati(problem.system, problem.weights, options);
  DesignOutcome outcome{r.termination, r.iterations, r.K, r.P, r.residual, 0.0, r.message, {}, {}};
  outcome.extra["solver"] = "newton_kleinman";
  outcome.extra["warmup_iterations"] = r.warmup_iterations;
  // What double precision can resolve: the residual relative to the equation's terms, and the
  // conditioning of the last Newton step's Lyapunov solve (docs/numerics.md).
  outcome.extra["relative_residual"] = r.relative_residual;
  outcome.extra["lyapunov_rcond"] = r.lyapunov_rcond;
  outcome.extra["warm_start"] = r.warm_start;
  return outcome;
}

DesignOutcome SolveLqr(const DesignProblem& problem) {
  const core::RecursionResult r =
      core::SolveLqrRecursion(problem.system, problem.weights, problem.terminal, problem.recursion);
  DesignOutcome outcome{r.termination, r.iterations, r.K, r.P, r.residual, r.gain_change, r.message, {}, {}};
  outcome.extra["solver"] = "backward_recursion";
  outcome.extra["cost_change"] = r.cost_change;  // the stopping measure (gain_change is for information)
  return outcome;
}

DesignOutcome SolveRobust(const DesignProblem& problem, const std::string& path) {
  if (!problem.robust) throw BadInput(path + ": robust: missing section (mu, alpha) required by --method rr");
  if (!problem.system.has_uncertainty())
    throw BadInput(path + ": modes: H, E_F and E_B are required by --method rr");
  const core::RobustResult r =
      core::SolveRobustRecursion(problem.system, problem.weights, problem.terminal, *problem.robust);
  DesignOutcome outcome{r.termination, r.iterations, r.K, r.P, r.residual, r.gain_change, r.message,
                        r.warnings, {}};
  outcome.extra["solver"] = "backward_recursion";
  outcome.extra["mu"] = problem.robust->mu;  // .inf is written as null
  outcome.extra["mu_is_infinite"] = std::isinf(problem.robust->mu);
  outcome.extra["alpha"] = problem.robust->alpha;
  outcome.extra["lambda"] = r.lambda;
  outcome.extra["min_rcond"] = r.min_rcond;
  nlohmann::json L = nlohmann::json::array();
  for (const auto& Li : r.L) L.push_back(ToJson(Li));
  outcome.extra["L"] = L;
  return outcome;
}

// Stability of the closed loop under the gains and the structural (PBH)
// warnings; a finished design that does not stabilize becomes kNotStabilizing.
ClosedLoopCheck CheckClosedLoop(const core::JumpLinearSystem& system, double tolerance, DesignOutcome* outcome) {
  ClosedLoopCheck check;
  std::vector<core::UncontrollableMode> uncontrollable;
  if (!outcome->K.empty()) {
    const core::ClosedLoopStability loop = core::AssessClosedLoop(system, outcome->K, tolerance);
    check.radii = loop.mode_radius;
    check.mss_radius = loop.mean_square.radius;
    check.mss_stable = loop.mean_square.stable;
    uncontrollable = loop.uncontrollable;
  } else {
    uncontrollable = core::FindUncontrollableModes(system);
  }
  for (const auto& u : uncontrollable) outcome->warnings.push_back(DescribeUncontrollable(u));
  if (Finished(*outcome) && !check.mss_stable) {
    outcome->termination = core::Termination::kNotStabilizing;
    outcome->message = "the gains do not stabilize the closed loop in the mean square sense (r_sigma(T) = " +
                       Format(check.mss_radius, 12) + ", required < 1 - " + Format(tolerance) + ")";
  }
  return check;
}

nlohmann::json DesignJson(core::DesignMethod method, const DesignOutcome& outcome, const ClosedLoopCheck& check,
                          double tolerance) {
  nlohmann::json out;
  out["method"] = ToString(method);
  out["converged"] = Succeeded(outcome, check);
  out["iterations"] = outcome.iterations;
  out["termination"] = ToString(outcome.termination);
  out["message"] = outcome.message;
  out["residual"] = outcome.residual;
  out["gain_change"] = outcome.gain_change;
  nlohmann::json modes = nlohmann::json::array();
  for (std::size_t i = 0; i < outcome.K.size(); ++i)
    modes.push_back({{"K", ToJson(outcome.K[i])}, {"P", ToJson(outcome.P[i])}, {"spectral_radius", check.radii[i]}});
  out["modes"] = modes;
  out["gain_convention"] = kGainConventionText;
  out["mss_spectral_radius"] = check.mss_radius;
  out["mss_stable"] = check.mss_stable;
  out["stability_tolerance"] = tolerance;
  out["warnings"] = outcome.warnings;
  out.update(outcome.extra);
  return out;
}

std::string Summary(const std::string& source, core::DesignMethod method, const DesignOutcome& outcome,
                    const ClosedLoopCheck& check) {
  std::ostringstream out;
  out << "mjls design: " << source << " (method " << ToString(method) << ", "
      << outcome.extra["solver"].get<std::string>() << ")\n";
  out << "  termination: " << ToString(outcome.termination) << " after " << outcome.iterations
      << " iterations; " << outcome.message << "\n";
  out << "  fixed-point residual: " << Format(outcome.residual);
  if (outcome.extra.contains("relative_residual"))
    out << "; relative to the equation's terms " << Format(outcome.extra["relative_residual"].get<double>())
        << ", Lyapunov rcond " << Format(outcome.extra["lyapunov_rcond"].get<double>());
  out << "\n";
  out << "  gains with u = K x (the paper's sign; MATLAB's dlqr and python-control give -K):\n";
  for (std::size_t i = 0; i < outcome.K.size(); ++i) {
    out << "  mode " << i + 1 << ": K = ";
    for (Eigen::Index r = 0; r < outcome.K[i].rows(); ++r) out << (r ? "; " : "") << FormatRow(outcome.K[i], r);
    out << "   r_sigma(F+BK) = " << Format(check.radii[i]) << "\n";
  }
  out << "  mean-square radius r_sigma(T) = " << Format(check.mss_radius, 10)
      << (check.mss_stable ? "  (mean-square stable)" : "  (NOT mean-square stable)") << "\n";
  for (const auto& w : outcome.warnings) out << "  warning: " << w << "\n";
  return out.str();
}

// The files are written before the summary is printed, so that an unwritable
// --json or --mat path ends the command with its one error line.
void RunDesignCommand(const DesignArgs& args) {
  CheckDesignSettings(args.settings);
  CheckOutputPaths({{"--json", args.json}, {"--mat", args.mat}}, {args.problem});
  const DesignReport report = RunDesign(LoadDesignProblem(args.problem), args.problem, args.settings);
  std::vector<std::pair<std::string, std::string>> files;
  if (!args.json.empty()) files.emplace_back(args.json, DumpJson(report.json));
  if (!args.mat.empty()) files.emplace_back(args.mat, MatFileBytes(report.json));
  WriteFilesAtomically(files);
  if (!args.quiet) std::cout << report.summary;
  if (!report.failure.empty()) throw NumericalFailure(report.failure);
}

}  // namespace

core::DesignMethod CheckDesignSettings(const DesignSettings& settings) {
  core::DesignMethod method;
  if (!FromString(settings.method, &method))
    throw BadInput("--method: expected lqr or rr, got '" + settings.method + "'");
  if (settings.steady_state && method != core::DesignMethod::kLqr)
    throw BadInput("--steady-state: available with --method lqr only");
  if (!(settings.stability_tolerance >= 0.0) || !(settings.stability_tolerance < 1.0))
    throw BadInput("--stability-tolerance: expected a number in [0, 1)");
  return method;
}

DesignReport RunDesign(const DesignProblem& problem, const std::string& source, const DesignSettings& settings) {
  const core::DesignMethod method = CheckDesignSettings(settings);
  const double tolerance = settings.stability_tolerance;
  DesignOutcome outcome = method == core::DesignMethod::kRobust ? SolveRobust(problem, source)
                          : settings.steady_state               ? SolveSteadyState(problem, tolerance)
                                                                : SolveLqr(problem);
  const ClosedLoopCheck check = CheckClosedLoop(problem.system, tolerance, &outcome);
  DesignReport report;
  report.json = DesignJson(method, outcome, check, tolerance);
  report.summary = Summary(source, method, outcome, check);
  if (!Succeeded(outcome, check)) report.failure = outcome.message;
  return report;
}

void RegisterDesignCommand(CLI::App& app) {
  auto args = std::make_shared<DesignArgs>();
  CLI::App* cmd = app.add_subcommand("design", "Design LQR-DMJLS or RR-DMJLS gains for a problem file");
  cmd->add_option("problem", args->problem, "Problem file (YAML)")->required();
  cmd->add_option("--method", args->settings.method, "lqr (paper eqs. 4-6) or rr (Cerri-Terra robust regulator)")
      ->capture_default_str();
  cmd->add_option("--json", args->json, "Write the result as JSON to this file");
  cmd->add_option("--mat", args->mat, "Write the result as MATLAB variables (the JSON's content, .mat v5)");
  cmd->add_flag("--steady-state", args->settings.steady_state,
                "lqr: solve the coupled algebraic Riccati equations by Newton-Kleinman instead of "
                "the finite backward recursion");
  cmd->add_option("--stability-tolerance", args->settings.stability_tolerance,
                  "mean-square stable iff r_sigma(T) < 1 - tolerance")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No summary on stdout (errors only)");
  cmd->callback([args] { RunDesignCommand(*args); });
}

}  // namespace mjls::apps
