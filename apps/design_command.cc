// `mjls design PROBLEM.yaml --method lqr|rr [--json OUT.json] [--steady-state]`

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "commands.h"
#include "mjls/core/riccati.h"
#include "mjls/core/robust_regulator.h"
#include "mjls/core/stability.h"
#include "mjls/core/types.h"
#include "problem_file.h"

namespace mjls::apps {
namespace {

struct DesignArgs {
  std::string problem;
  std::string method = "lqr";
  std::string json;
  bool steady_state = false;
  double stability_tolerance = core::kStabilityTolerance;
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

std::string FormatRow(const Eigen::MatrixXd& M, Eigen::Index r) {
  std::ostringstream os;
  os << std::setprecision(6);
  os << "[";
  for (Eigen::Index c = 0; c < M.cols(); ++c) os << (c ? ", " : "") << M(r, c);
  os << "]";
  return os.str();
}

std::string Describe(std::complex<double> z) {
  std::ostringstream os;
  os << std::setprecision(12) << z.real();
  if (z.imag() != 0.0) os << (z.imag() > 0 ? "+" : "-") << std::abs(z.imag()) << "i";
  return os.str();
}

void RunDesign(const DesignArgs& args) {
  core::DesignMethod method;
  if (!FromString(args.method, &method))
    throw BadInput("--method: expected lqr or rr, got '" + args.method + "'");
  if (args.steady_state && method != core::DesignMethod::kLqr)
    throw BadInput("--steady-state: available with --method lqr only");
  if (!(args.stability_tolerance >= 0.0) || !(args.stability_tolerance < 1.0))
    throw BadInput("--stability-tolerance: expected a number in [0, 1)");
  const DesignProblem problem = LoadDesignProblem(args.problem);
  const core::JumpLinearSystem& system = problem.system;

  DesignOutcome outcome;
  if (method == core::DesignMethod::kLqr && args.steady_state) {
    core::CoupledRiccatiOptions options;
    options.stability_tolerance = args.stability_tolerance;
    const core::CoupledRiccatiResult r = core::SolveCoupledRiccati(system, problem.weights, options);
    outcome = {r.termination, r.iterations, r.K, r.P, r.residual, 0.0, r.message, {}, {}};
    outcome.extra["solver"] = "newton_kleinman";
    outcome.extra["warmup_iterations"] = r.warmup_iterations;
  } else if (method == core::DesignMethod::kLqr) {
    const core::RecursionResult r =
        core::SolveLqrRecursion(system, problem.weights, problem.terminal, problem.recursion);
    outcome = {r.termination, r.iterations, r.K, r.P, r.residual, r.gain_change, r.message, {}, {}};
    outcome.extra["solver"] = "backward_recursion";
  } else {
    if (!problem.robust)
      throw BadInput(args.problem + ": robust: missing section (mu, alpha) required by --method rr");
    if (!system.has_uncertainty())
      throw BadInput(args.problem + ": modes: H, E_F and E_B are required by --method rr");
    const core::RobustResult r =
        core::SolveRobustRecursion(system, problem.weights, problem.terminal, *problem.robust);
    outcome = {r.termination, r.iterations, r.K, r.P, r.residual, r.gain_change, r.message,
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
  }

  // Stability of the closed loop under the gains, and structural warnings.
  std::vector<double> radii;
  double mss_radius = std::numeric_limits<double>::infinity();
  if (!outcome.K.empty()) {
    const auto A = core::ClosedLoop(system, outcome.K);
    radii = core::ModeSpectralRadii(A);
    mss_radius = core::MeanSquareRadius(system.chain(), A);
  }
  const core::StabilityVerdict mss =
      core::Assess(mss_radius, core::StabilityCriterion::kMeanSquare, args.stability_tolerance);
  for (const auto& u : core::FindUncontrollableModes(system)) {
    outcome.warnings.push_back("mode " + std::to_string(u.mode + 1) + ": eigenvalue " +
                               Describe(u.eigenvalue) + " (|z| = " +
                               std::to_string(std::abs(u.eigenvalue)) +
                               ") is uncontrollable (PBH); no gain can move it");
  }
  const bool finished = outcome.termination == core::Termination::kConverged ||
                        outcome.termination == core::Termination::kHorizonReached;
  if (finished && !mss.stable) {
    outcome.termination = core::Termination::kNotStabilizing;
    std::ostringstream os;
    os << "the gains do not stabilize the closed loop in the mean square sense (r_sigma(T) = "
       << std::setprecision(12) << mss_radius << ", required < 1 - " << args.stability_tolerance
       << ")";
    outcome.message = os.str();
  }
  const bool success = finished && mss.stable;

  nlohmann::json out;
  out["method"] = ToString(method);
  out["converged"] = success;
  out["iterations"] = outcome.iterations;
  out["termination"] = ToString(outcome.termination);
  out["message"] = outcome.message;
  out["residual"] = outcome.residual;
  out["gain_change"] = outcome.gain_change;
  nlohmann::json modes = nlohmann::json::array();
  for (std::size_t i = 0; i < outcome.K.size(); ++i) {
    modes.push_back({{"K", ToJson(outcome.K[i])},
                     {"P", ToJson(outcome.P[i])},
                     {"spectral_radius", radii[i]}});
  }
  out["modes"] = modes;
  out["mss_spectral_radius"] = mss_radius;
  out["mss_stable"] = mss.stable;
  out["stability_tolerance"] = args.stability_tolerance;
  out["warnings"] = outcome.warnings;
  out.update(outcome.extra);

  // Human-readable summary.
  std::cout << "mjls design: " << args.problem << " (method " << ToString(method) << ", "
            << outcome.extra["solver"].get<std::string>() << ")\n";
  std::cout << "  termination: " << ToString(outcome.termination) << " after "
            << outcome.iterations << " iterations; " << outcome.message << "\n";
  std::cout << std::setprecision(6) << "  fixed-point residual: " << outcome.residual << "\n";
  for (std::size_t i = 0; i < outcome.K.size(); ++i) {
    std::cout << "  mode " << i + 1 << ": K = ";
    for (Eigen::Index r = 0; r < outcome.K[i].rows(); ++r)
      std::cout << (r ? "; " : "") << FormatRow(outcome.K[i], r);
    std::cout << "   r_sigma(F+BK) = " << radii[i] << "\n";
  }
  std::cout << std::setprecision(10) << "  mean-square radius r_sigma(T) = " << mss_radius
            << (mss.stable ? "  (mean-square stable)" : "  (NOT mean-square stable)") << "\n";
  for (const auto& w : outcome.warnings) std::cout << "  warning: " << w << "\n";

  if (!args.json.empty()) WriteFileAtomically(args.json, DumpJson(out));
  if (!success) throw NumericalFailure(outcome.message);
}

}  // namespace

void RegisterDesignCommand(CLI::App& app) {
  auto args = std::make_shared<DesignArgs>();
  CLI::App* cmd = app.add_subcommand("design", "Design LQR-DMJLS or RR-DMJLS gains for a problem file");
  cmd->add_option("problem", args->problem, "Problem file (YAML)")->required();
  cmd->add_option("--method", args->method, "lqr (paper eqs. 4-6) or rr (Cerri-Terra robust regulator)")
      ->capture_default_str();
  cmd->add_option("--json", args->json, "Write the result as JSON to this file");
  cmd->add_flag("--steady-state", args->steady_state,
                "lqr: solve the coupled algebraic Riccati equations by Newton-Kleinman instead of "
                "the finite backward recursion");
  cmd->add_option("--stability-tolerance", args->stability_tolerance,
                  "mean-square stable iff r_sigma(T) < 1 - tolerance")
      ->capture_default_str();
  cmd->callback([args] { RunDesign(*args); });
}

}  // namespace mjls::apps
