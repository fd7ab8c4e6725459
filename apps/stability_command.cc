// `mjls stability PROBLEM.yaml [--gains G.json] [--detector PSI.yaml] [--json OUT.json]
// [--stability-tolerance 1e-9]`: the closed loop x_{k+1} = (F_i + B_i K_i) x_k of given gains on
// any DMJLS (without gains, or for modes without B, x_{k+1} = F_i x_k), judged by both criteria,
// with the eigenvalues no gain can move (PBH); with --detector, also the loop in which the gain is
// that of a detected mode (core/mode_detection.h) and the detection error it tolerates.

#include <cmath>
#include <complex>
#include <iostream>
#include <memory>
#include <optional>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "commands.h"
#include "file_formats.h"
#include "mjls/core/mode_detection.h"
#include "mjls/core/stability.h"
#include "mjls/io/problem_file.h"
#include "mjls/io/yaml_fields.h"
#include "report.h"

namespace mjls::apps {
namespace {

struct StabilityArgs {
  std::string problem;
  std::string gains;
  std::string detector;
  std::string json;
  std::string gain_convention;
  double tolerance = core::kStabilityTolerance;
  bool quiet = false;
};

// What the command found: the gains and their closed loop.
struct StabilityCheck {
  /// "closed" (given gains), "open" (no --gains: K = 0) or "no input" (the modes give no B).
  std::string loop_kind;
  std::vector<Eigen::MatrixXd> K;
  core::ClosedLoopStability loop;
  std::optional<core::DetectorStability> detector;  ///< with --detector
};

// The --detector file: `detector: [[psi_11, ..., psi_1s], ...]` or the bare matrix (a list of rows).
Eigen::MatrixXd LoadDetector(const std::string& path) {
  const YAML::Node root = io::LoadYamlFile(path);
  return io::WithContext(path, [&] {
    if (!root.IsMap()) return io::ReadMatrix(root, "detector");
    io::RejectUnknownKeys(root, "", {"detector"});
    return io::ReadMatrix(io::Require(root, "", "detector"), "detector");
  });
}

StabilityCheck Check(const StabilityArgs& args) {
  if (!(args.tolerance >= 0.0) || !(args.tolerance < 1.0))
    throw BadInput("--stability-tolerance: expected a number in [0, 1)");
  bool without_input = false;
  const core::JumpLinearSystem system = io::LoadProblemSystem(args.problem, &without_input);
  StabilityCheck c;
  if (without_input && !args.gains.empty())
    throw BadInput("--gains: the modes of " + args.problem + " give no B: there is no input to apply gains to");
  if (args.gains.empty()) {
    // x_{k+1} = F_i x_k: the loop with K = 0.
    c.loop_kind = without_input ? "no input" : "open";
    c.K.assign(system.num_modes(), Eigen::MatrixXd::Zero(system.num_inputs(), system.num_states()));
  } else {
    c.loop_kind = "closed";
    c.K = WithFlagNames({"gains", "gain_convention"}, [&] {
      return LoadGains(args.gains, system.num_modes(), system.num_inputs(), system.num_states(),
                       GainConventionOption(args.gain_convention, "--gain-convention"));
    });
  }
  // The detector's pair chain is bounded before anything is computed (s²·n²: the plain loop's
  // s·n² passes the problem's own bound; its eigenvalues took 36 s at 2 modes of 17 states).
  const Eigen::MatrixXd Psi = args.detector.empty() ? Eigen::MatrixXd() : LoadDetector(args.detector);
  if (!args.detector.empty())
    io::WithContext(args.detector, [&] { core::CheckPairChainSize(system.num_modes(), system.num_states()); });
  c.loop = core::AssessClosedLoop(system, c.K, args.tolerance);
  if (without_input) c.loop.uncontrollable.clear();  // no input: nothing to move, nothing to list
  if (!args.detector.empty()) {
    core::DetectionToleranceOptions options;
    options.stability_tolerance = args.tolerance;
    c.detector = io::WithContext(args.detector, [&] {
      return core::AssessDetector(system.chain(), core::CrossClosedLoop(system, c.K), Psi, options);
    });
  }
  return c;
}

nlohmann::json ModeJson(const core::StabilityVerdict& v) {
  return {{"spectral_radius", v.radius},
          {"radius_bound", v.radius_bound},
          {"verdict", core::ToString(v.verdict)},
          {"stable", v.stable},
          {"marginal_structural", v.structural}};
}

// Schema: README.md, `mjls stability`.
nlohmann::json StabilityJson(const StabilityArgs& args, const StabilityCheck& c) {
  nlohmann::json out;
  out["problem"] = args.problem;
  out["gains_file"] = args.gains.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.gains);
  out["gain_convention"] = kGainConventionText;
  out["loop"] = c.loop_kind == "closed"  ? "x_{k+1} = (F_i + B_i K_i) x_k"
                : c.loop_kind == "open" ? "x_{k+1} = F_i x_k (no --gains: K_i = 0)"
                                        : "x_{k+1} = F_i x_k (the modes give no B)";
  out["stability_tolerance"] = args.tolerance;
  nlohmann::json modes = nlohmann::json::array();
  for (std::size_t i = 0; i < c.K.size(); ++i) {
    nlohmann::json mode = ModeJson(c.loop.mode_verdict[i]);
    if (c.loop_kind == "closed") mode["K"] = ToJson(c.K[i]);
    modes.push_back(mode);
  }
  out["modes"] = modes;
  out["per_mode"] = VerdictJson(c.loop.per_mode, kPerModeRule);
  out["mean_square"] = VerdictJson(c.loop.mean_square, kMeanSquareRule);
  nlohmann::json fixed = nlohmann::json::array();
  for (const auto& u : c.loop.uncontrollable)
    fixed.push_back({{"mode", u.mode + 1},
                     {"eigenvalue", {u.eigenvalue.real(), u.eigenvalue.imag()}},
                     {"magnitude", std::abs(u.eigenvalue)},
                     {"rank_margin", u.rank_margin}});
  out["uncontrollable"] = fixed;
  if (c.detector) {  // only with --detector: the JSON without it is unchanged
    out["detector"] = io::ToJson(*c.detector);
    out["detector"]["file"] = args.detector;
  }
  return out;
}

void PrintDetector(const StabilityArgs& args, const core::DetectorStability& d) {
  const std::size_t s = static_cast<std::size_t>(d.Psi.rows());
  const core::DetectionTolerance& t = d.tolerance;
  std::cout << "  detector " << args.detector
            << ": the gain is K_l of the detected mode l, psi_jl = P(l detected | j); "
            << "pair chain (i, l) on " << d.pair_modes.size() << " of " << s * s
            << " modes (psi = 0: never entered), A_(i,l) = F_i + B_i K_l, P[(i,l) -> (j,m)] = p_ij psi_jm\n";
  std::cout << "  mean-square with the detector (r_sigma(T) on the pair chain against 1 +/- (" << Format(args.tolerance)
            << " + bound)): " << DescribeVerdict(d.mean_square) << ", r_sigma(T) = " << FormatRadius(d.mean_square)
            << " " << SquareScaleNote(d.mean_square.radius) << "\n";
  std::cout << "  detection tolerance (Psi(e) = (1-e) I + e/(s-1) (11'-I), e in [0, " << Format(t.max_error_rate, 9)
            << "], undecided counts as not stable): e* = "
            << (std::isnan(t.error_rate) ? std::string("none") : Format(t.error_rate, 9)) << "; " << t.outcome.message
            << "\n";
}

void PrintSummary(const StabilityArgs& args, const StabilityCheck& c) {
  const auto count = [](std::size_t k, const std::string& what) {
    return std::to_string(k) + " " + what + (k == 1 ? "" : "s");
  };
  const bool closed = c.loop_kind == "closed";
  std::cout << "mjls stability: " << args.problem << " (" << count(c.K.size(), "mode") << ", "
            << count(c.K[0].cols(), "state") << ", "
            << (c.loop_kind == "no input" ? std::string("no input") : count(c.K[0].rows(), "input")) << "), "
            << (closed ? "gains from " + DescribeGains(args.gains) : "open loop x_{k+1} = F_i x_k (no gains)")
            << "\n";
  for (std::size_t i = 0; i < c.K.size(); ++i)
    std::cout << "  mode " << i + 1 << (closed ? ": r_sigma(F+BK) = " : ": r_sigma(F) = ")
              << FormatRadius(c.loop.mode_verdict[i]) << "  " << DescribeVerdict(c.loop.mode_verdict[i]) << "\n";
  std::cout << "  per-mode (paper eq. 19, max_i r_sigma against 1 +/- (" << Format(args.tolerance)
            << " + bound)): " << DescribeVerdict(c.loop.per_mode) << ", max radius " << FormatRadius(c.loop.per_mode)
            << "\n";
  std::cout << "  mean-square (r_sigma(T) against 1 +/- (" << Format(args.tolerance)
            << " + bound), |lambda|^2 scale): " << DescribeVerdict(c.loop.mean_square)
            << ", r_sigma(T) = " << FormatRadius(c.loop.mean_square) << " " << SquareScaleNote(c.loop.mean_square.radius)
            << "\n";
  for (const auto& u : c.loop.uncontrollable)
    std::cout << "  structural: " << core::Describe(u) << " (r_sigma(F+BK) >= |z| for every gain)\n";
  if (c.detector) PrintDetector(args, *c.detector);
}

// The JSON is written before the summary is printed, so that an unwritable
// --json path ends the command with its one error line.
void RunStability(const StabilityArgs& args) {
  CheckOutputPaths({{"--json", args.json}}, {args.problem, args.gains, args.detector});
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
                  "Problem file (the format of `mjls design`; Q, R and the design keys are not needed; B may be "
                  "absent in every mode for a plain stability question)")
      ->required();
  cmd->add_option("--gains", args->gains,
                  "Gains file: {gains: [K_1, ..., K_s]} (YAML or JSON; each K_i a row, or m rows), or the JSON "
                  "of `mjls design --json`; or paper-lqr / paper-rr: the published Tables 3 / 5 (1x4 gains, "
                  "two modes: e.g. on the problem file of `mjls export`). Without --gains: the open loop "
                  "x_{k+1} = F_i x_k (also for modes that give only F, or A with sample_time, and no B)");
  cmd->add_option("--gain-convention", args->gain_convention, kGainConventionHelp);
  cmd->add_option("--detector", args->detector,
                  "Mode detector's confusion matrix (YAML: detector: [[psi_11, ...], ...] or the bare matrix; "
                  "psi_jl = P(mode l detected | mode j), rows sum to 1): also judge the loop that applies the "
                  "detected mode's gain (pair chain, s^2 modes) and the largest symmetric error rate it tolerates");
  cmd->add_option("--json", args->json, "Write the verdicts and radii as JSON to this file (gains as u = K x)");
  cmd->add_option("--stability-tolerance", args->tolerance,
                  "each radius is stable below 1 - (tolerance + its error bound), unstable above 1 + (tolerance + "
                  "bound), undecided between (per mode: marginal at a structural z = 1)")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No summary on stdout (errors only)");
  cmd->callback([args] { RunStability(*args); });
}

}  // namespace mjls::apps
