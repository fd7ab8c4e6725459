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
#include "file_formats.h"
#include "mjls/core/design.h"
#include "mjls/io/problem_file.h"
#include "report.h"

namespace mjls::apps {
namespace {

struct DesignArgs {
  std::string problem;
  DesignSettings settings;
  std::string json, mat;
  bool quiet = false;
};

std::string FormatRow(const Eigen::MatrixXd& M, Eigen::Index r) {
  std::string row = "[";
  for (Eigen::Index c = 0; c < M.cols(); ++c) row += (c ? ", " : "") + Format(M(r, c));
  return row + "]";
}

std::string Summary(const std::string& source, const core::DesignResult& result) {
  const core::Outcome& outcome = result.outcome;
  const core::ClosedLoopStability& loop = result.closed_loop;
  std::ostringstream out;
  out << "mjls design: " << source << " (method " << ToString(result.method) << ", " << ToString(result.solver)
      << ")\n";
  out << "  termination: " << ToString(outcome.termination) << " after " << outcome.iterations
      << " iterations; " << outcome.message << "\n";
  out << "  fixed-point residual: " << Format(result.residual);
  if (const auto& nk = result.steady_state)
    out << "; relative to the equation's terms " << Format(nk->relative_residual) << ", Lyapunov rcond "
        << Format(nk->lyapunov_rcond);
  out << "\n";
  out << "  gains with u = K x (the paper's sign; MATLAB's dlqr and python-control give -K):\n";
  for (std::size_t i = 0; i < result.K.size(); ++i) {
    out << "  mode " << i + 1 << ": K = ";
    for (Eigen::Index r = 0; r < result.K[i].rows(); ++r) out << (r ? "; " : "") << FormatRow(result.K[i], r);
    out << "   r_sigma(F+BK) = " << Format(loop.mode_radius[i]) << "\n";
  }
  const core::StabilityVerdict& ms = loop.mean_square;
  out << "  mean-square radius r_sigma(T) = " << FormatRadius(ms) << " " << SquareScaleNote(ms.radius) << "  ("
      << (ms.verdict == core::Verdict::kUndecided ? DescribeVerdict(ms)
          : ms.stable                              ? "mean-square stable"
                                                   : "NOT mean-square stable")
      << ")\n";
  for (const auto& w : outcome.warnings) out << "  warning: " << w << "\n";
  return out.str();
}

// The files are written before the summary is printed, so that an unwritable
// --json or --mat path ends the command with its one error line.
void RunDesignCommand(const DesignArgs& args) {
  CheckDesignSettings(args.settings);
  CheckOutputPaths({{"--json", args.json}, {"--mat", args.mat}}, {args.problem});
  const DesignReport report = RunDesign(io::LoadDesignProblem(args.problem), args.problem, args.settings);
  std::vector<std::pair<std::string, std::string>> files;
  if (!args.json.empty()) files.emplace_back(args.json, DumpJson(report.json));
  if (!args.mat.empty()) files.emplace_back(args.mat, MatFileBytes(report.json));
  WriteFilesAtomically(files);
  if (!args.quiet) std::cout << report.summary;
  if (!report.failure.empty()) throw NumericalFailure(report.failure);
}

}  // namespace

core::DesignOptions CheckDesignSettings(const DesignSettings& settings) {
  core::DesignOptions options;
  if (!FromString(settings.method, &options.method))
    throw BadInput("--method: expected lqr or rr, got '" + EscapeControlCharacters(settings.method) + "'");
  options.steady_state = settings.steady_state;
  options.stability_tolerance = settings.stability_tolerance;
  std::string why;
  if (!options.IsValid(&why))
    throw BadInput(FlagNames(why, {"steady_state", "stability_tolerance"}));
  return options;
}

DesignReport RunDesign(const core::DesignProblem& problem, const std::string& source, const DesignSettings& settings) {
  const core::DesignOptions options = CheckDesignSettings(settings);
  const core::DesignResult result = WithContext(source, [&] { return core::Design(problem, options); });
  DesignReport report;
  report.json = io::ToJson(result);
  report.summary = Summary(source, result);
  if (!result.succeeded()) report.failure = result.outcome.message;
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
