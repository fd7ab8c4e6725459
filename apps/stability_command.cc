// `mjls stability PROBLEM.yaml --gains G.json [--json OUT.json] [--stability-tolerance 1e-9]`:
// the closed loop x_{k+1} = (F_i + B_i K_i) x_k of given gains on any DMJLS,
// judged by both criteria, with the eigenvalues no gain can move (PBH).

#include <complex>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "commands.h"
#include "gains_file.h"
#include "mjls/core/stability.h"
#include "problem_file.h"
#include "report.h"

namespace mjls::apps {
namespace {

struct StabilityArgs {
  std::string problem;
  std::string gains;
  std::string json;
  std::string gain_convention;
  double tolerance = core::kStabilityTolerance;
  bool quiet = false;
};

// What the command found: the gains and their closed loop.
struct StabilityCheck {
  std::vector<Eigen::MatrixXd> K;
  core::ClosedLoopStability loop;
  std::vector<bool> mode_stable;  ///< r_σ(F_i + B_i K_i) ≤ 1 + tolerance
};

StabilityCheck Check(const StabilityArgs& args) {
  if (!(args.tolerance >= 0.0) || !(args.tolerance < 1.0))
    throw BadInput("--stability-tolerance: expected a number in [0, 1)");
  const core::JumpLinearSystem system = LoadProblemSystem(args.problem);
  StabilityCheck c;
  c.K = LoadGains(args.gains, system.num_modes(), system.num_inputs(), system.num_states(),
                  GainConventionFlag(args.gain_convention));
  c.loop = core::AssessClosedLoop(system, c.K, args.tolerance);
  for (double r : c.loop.mode_radius)
    c.mode_stable.push_back(core::Assess(r, core::StabilityCriterion::kPerMode, args.tolerance).stable);
  return c;
}

nlohmann::json VerdictJson(const core::StabilityVerdict& v, const std::string& rule) {
  return {{"radius", v.radius}, {"stable", v.stable}, {"rule", rule}};
}

// Schema: README.md, `mjls stability`.
nlohmann::json StabilityJson(const StabilityArgs& args, const StabilityCheck& c) {
  nlohmann::json out;
  out["problem"] = args.problem;
  out["gains_file"] = args.gains;
  out["gain_convention"] = kGainConventionText;
  out["stability_tolerance"] = args.tolerance;
  nlohmann::json modes = nlohmann::json::array();
  for (std::size_t i = 0; i < c.K.size(); ++i)
    modes.push_back({{"K", ToJson(c.K[i])}, {"spectral_radius", c.loop.mode_radius[i]}, {"stable", c.mode_stable[i]}});
  out["modes"] = modes;
  out["per_mode"] = VerdictJson(c.loop.per_mode, "max_i r_sigma(F_i + B_i K_i) <= 1 + tolerance (paper eq. 19)");
  out["mean_square"] = VerdictJson(c.loop.mean_square, "r_sigma(T) < 1 - tolerance (Costa et al. 2005)");
  nlohmann::json fixed = nlohmann::json::array();
  for (const auto& u : c.loop.uncontrollable)
    fixed.push_back({{"mode", u.mode + 1},
                     {"eigenvalue", {u.eigenvalue.real(), u.eigenvalue.imag()}},
                     {"magnitude", std::abs(u.eigenvalue)},
                     {"rank_margin", u.rank_margin}});
  out["uncontrollable"] = fixed;
  return out;
}

std::string Verdict(bool stable) { return stable ? "stable" : "NOT stable"; }

void PrintSummary(const StabilityArgs& args, const StabilityCheck& c) {
  const auto count = [](std::size_t k, const std::string& what) {
    return std::to_string(k) + " " + what + (k == 1 ? "" : "s");
  };
  std::cout << "mjls stability: " << args.problem << " (" << count(c.K.size(), "mode") << ", "
            << count(c.K[0].cols(), "state") << ", " << count(c.K[0].rows(), "input") << "), gains from "
            << DescribeGains(args.gains) << "\n";
  for (std::size_t i = 0; i < c.K.size(); ++i)
    std::cout << "  mode " << i + 1 << ": r_sigma(F+BK) = " << Format(c.loop.mode_radius[i], 10) << "  "
              << Verdict(c.mode_stable[i]) << "\n";
  std::cout << "  per-mode (paper eq. 19, max_i r_sigma <= 1 + " << Format(args.tolerance)
            << "): " << Verdict(c.loop.per_mode.stable) << ", max radius " << Format(c.loop.per_mode.radius, 10)
            << "\n";
  std::cout << "  mean-square (r_sigma(T) < 1 - " << Format(args.tolerance)
            << "): " << Verdict(c.loop.mean_square.stable) << ", r_sigma(T) = " << Format(c.loop.mean_square.radius, 10)
            << "\n";
  for (const auto& u : c.loop.uncontrollable)
    std::cout << "  structural: " << DescribeUncontrollable(u) << " (r_sigma(F+BK) >= |z| for every gain)\n";
}

// The JSON is written before the summary is printed, so that an unwritable
// --json path ends the command with its one error line.
void RunStability(const StabilityArgs& args) {
  CheckOutputPaths({{"--json", args.json}}, {args.problem, args.gains});
  const StabilityCheck c = Check(args);
  if (!args.json.empty()) WriteFileAtomically(args.json, DumpJson(StabilityJson(args, c)));
  if (!args.quiet) PrintSummary(args, c);
}

}  // namespace

void RegisterStabilityCommand(CLI::App& app) {
  auto args = std::make_shared<StabilityArgs>();
  CLI::App* cmd = app.add_subcommand(
      "stability",
      "Stability of given gains u = K_i x on any DMJLS (a problem file): per-mode and mean-square verdicts and "
      "radii, and the eigenvalues no gain can move (PBH). Exits 0 whatever the verdict");
  cmd->add_option("problem", args->problem,
                  "Problem file (the format of `mjls design`; Q, R and the design keys are not needed)")
      ->required();
  cmd->add_option("--gains", args->gains,
                  "Gains file: {gains: [K_1, ..., K_s]} (YAML or JSON; each K_i a row, or m rows), or the JSON "
                  "of `mjls design --json`; or paper-lqr / paper-rr: the published Tables 3 / 5 (1x4 gains, "
                  "two modes: e.g. on the problem file of `mjls export`)")
      ->required();
  cmd->add_option("--gain-convention", args->gain_convention, kGainConventionHelp);
  cmd->add_option("--json", args->json, "Write the verdicts and radii as JSON to this file (gains as u = K x)");
  cmd->add_option("--stability-tolerance", args->tolerance,
                  "per-mode stable iff r_sigma(A_i) <= 1 + tolerance; mean-square stable iff r_sigma(T) < 1 - tolerance")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No summary on stdout (errors only)");
  cmd->callback([args] { RunStability(*args); });
}

}  // namespace mjls::apps
