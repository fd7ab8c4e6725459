// `mjls analyze [--scenario FILE] [--controller lqr|rr] [--case variable|minimal]
//   [--reference torque|force] [--grid nK,nB] [--plants N] [--threads T]
//   [--json OUT] [--csv OUT] [--mat OUT] [--fractions-only] [--gains paper-lqr|paper-rr|FILE]`: one robustness
//   study of the paper's Section 6, of the scenario's design or of given gains.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "mjls/hri/study.h"
#include "mjls/io/option_text.h"
#include "mjls/io/study_json.h"

#include <chrono>
#include <optional>
#include <iostream>
#include <memory>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "commands.h"
#include "file_formats.h"
#include "processes.h"
#include "progress.h"
#include "figure_output.h"
#include "report.h"

namespace mjls::apps {
namespace {

// The flags of `mjls analyze`; the study's options are hri::ScenarioStudyOptions.
struct AnalyzeArgs {
  std::string scenario;
  std::string controller;  // empty: the scenario's controller:, else lqr
  std::string study_case = "variable";
  std::string reference;  // empty: the scenario's impedance.reference
  std::string grid;       // "nK,nB"; empty: robustness.grid
  std::optional<int> plants;
  int threads = 0;
  bool fractions_only = false;
  bool quiet = false;
  std::string json, csv, mat;
  std::string figures, figure_format = "png";  // --figures DIR (figure_output.h), --figure-format
  std::string gains;            // empty: design on the scenario
  std::string gain_convention;  // --gain-convention of the gains file
};

void PrintSummary(const std::string& controller, const std::string& study_case, hri::ReferenceConversion reference,
                  const hri::RobustnessResult& result, double seconds) {
  std::cout << "mjls analyze: " << controller << ", " << study_case << " impedance, reference "
            << ToString(reference) << "; " << result.plants << " plants x " << result.num_points()
            << " grid points = " << result.tests << " tests (" << Format(seconds, 3) << " s, " << result.threads
            << " threads)\n";
  auto worst = [&](double radius) {
    return result.radii ? ", worst radius " + Format(radius, 10) : std::string();
  };
  const hri::VerdictCounts& pm = result.per_mode_verdicts;
  const hri::VerdictCounts& ms = result.mss_verdicts;
  std::cout << "  stable (per-mode, max r(A_i) < 1 - (" << Format(result.tolerance)
            << " + bound), or marginal at a structural z = 1): " << Percent(result.per_mode_stable_fraction, 6)
            << worst(result.worst_per_mode_radius) << "\n";
  std::cout << "    " << pm.stable << " stable, " << pm.structural << " marginal (structural z = 1), " << pm.unstable
            << " unstable, " << pm.undecided << " undecided\n";
  std::cout << "  stable (mean-square, r(T) < 1 - (" << Format(result.tolerance)
            << " + bound), r(T) on the |lambda|^2 scale): " << Percent(result.mss_stable_fraction, 6)
            << worst(result.worst_mss_radius) << (result.radii ? " " + SquareScaleNote(result.worst_mss_radius) : "")
            << "\n";
  std::cout << "    " << ms.stable << " stable, " << ms.unstable << " unstable, " << ms.undecided << " undecided\n";
  std::cout << "  per-mode stable but not MSS: " << result.per_mode_only
            << " tests; MSS but not per-mode stable: " << result.mss_only << " tests\n";
  if (!result.radii)
    std::cout << "  verdict path (--fractions-only): Jury tests per mode, coupled Lyapunov solves, no radii; " << result.fallbacks
              << " verdicts near r = 1 decided by eigenvalues\n";
}

// The flags as the study's options (each refused here, naming its flag).
hri::ScenarioStudyOptions StudyOptionsOf(const AnalyzeArgs& args) {
  hri::ScenarioStudyOptions o;
  if (!args.controller.empty()) o.controller = io::ParseDesignMethod(args.controller, "--controller");
  o.study_case = io::ParseStudyCase(args.study_case, "--case");
  if (!args.reference.empty()) o.reference = io::ParseReference(args.reference, "--reference");
  if (!args.grid.empty()) o.grid = io::ParseGrid(args.grid, "--grid");
  if (args.plants && *args.plants < 1)
    throw BadInput("--plants: expected an integer >= 1, got " + std::to_string(*args.plants));
  o.plants = args.plants;
  o.threads = ResolveThreads(args.threads);
  o.fractions_only = args.fractions_only;
  o.communicator = Processes();
  return o;
}

void RunAnalyzeCommand(const AnalyzeArgs& args) {
  hri::ScenarioStudyOptions options = StudyOptionsOf(args);
  CheckOutputPaths({{"--json", args.json}, {"--csv", args.csv}, {"--mat", args.mat}}, {args.scenario});
  if (!args.figures.empty()) {
    if (args.fractions_only) throw BadInput("--figures: the figures draw radii; drop --fractions-only");
    CheckOutputDirectory("--figures", args.figures, "figures");
    CheckGnuplot("or drop --figures");
    options.keep_radii = options.study_case == hri::StudyCase::kMinimal;  // the per-plant radii of one point
  }
  const hri::Scenario sc = LoadScenario(args.scenario);
  const std::string label = args.scenario.empty() ? "scenarios/srpar_paper.yaml (embedded)" : args.scenario;
  // Given gains are checked before anything is computed.
  if (!args.gains.empty())
    options.gains = WithFlagNames({"gains", "gain_convention"}, [&] {
      return LoadGains(args.gains, sc.num_modes(), 1, 4, GainConventionOption(args.gain_convention, "--gain-convention"));
    });
  ProgressReporter progress("mjls analyze", args.quiet);
  options.progress = progress.Callback();
  options.stage = [&progress](const std::string& stage, long long plants) {
    progress.Phase(stage, plants, plants > 0 ? "plants" : "");
  };
  const hri::ScenarioStudy study =
      WithFlagNames({"grid", "plants", "threads"}, label, [&] { return hri::StudyScenario(sc, options); });
  progress.Finish();

  // Rank 0 reports (after the last collective: a failed file stops no one).
  if (!Reports()) return;
  const nlohmann::json json = io::ScenarioStudyJson(study, label, args.gains);
  // Files first: an unwritable path ends the command with its one error line.
  std::vector<std::pair<std::string, std::string>> files;
  if (!args.json.empty()) files.emplace_back(args.json, DumpJson(json));
  if (!args.csv.empty()) files.emplace_back(args.csv, StudyGridCsv(study.result));
  if (!args.mat.empty()) files.emplace_back(args.mat, MatFileBytes(json));
  WriteFilesAtomically(files);
  if (!args.figures.empty()) {
    report::FigureFormat format = report::FigureFormat::kPng;
    report::FromString(args.figure_format, &format);  // checked by the parser (IsMember)
    const std::string design = study.given ? "gains " + DescribeGains(args.gains)
                                           : std::string(study.method == core::DesignMethod::kRobust ? "RR" : "LQR") +
                                                 "-DMJLS";
    WriteFigureDirectory(args.figures, report::StudyFigures(study, design, format), format, options.threads);
  }
  if (!args.quiet)
    PrintSummary(study.given ? "gains " + DescribeGains(args.gains) : std::string(ToString(study.method)),
                 args.study_case, study.reference, study.result, study.seconds);
}

}  // namespace

void RegisterAnalyzeCommand(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "analyze",
      "Robustness study (paper Section 6) of the scenario's design or of given gains (--gains): perturbed plants x "
      "K_v x B_v grid, both stability criteria");
  cmd->add_option("--scenario", args->scenario, "Scenario file (default: embedded scenarios/srpar_paper.yaml)");
  CLI::Option* controller =
      cmd->add_option("--controller", args->controller,
                      "lqr or rr: the design to study (default: the scenario's controller: key, which mjls tune "
                      "writes; else lqr)");
  cmd->add_option("--case", args->study_case, "variable (the robustness grid) or minimal (K_v = B_v = 0)")
      ->capture_default_str();
  cmd->add_option("--reference", args->reference, "torque or force (default: the scenario's impedance.reference)");
  cmd->add_option("--grid", args->grid, "nK,nB grid points (default: robustness.grid)");
  cmd->add_option("--plants", args->plants, "perturbed plants (default: robustness.plants_per_mode)");
  cmd->add_option("--threads", args->threads, "worker threads per process (default: the hardware count; 1 per MPI process)")
      ->check(kAtLeastOne);
  cmd->add_option("--json", args->json, "write the study (summary and grid) as JSON");
  cmd->add_option("--csv", args->csv, "write the per-grid-point worst radii and fractions as CSV");
  cmd->add_option("--mat", args->mat, "write the study as MATLAB variables (the JSON's content, .mat v5)");
  cmd->add_option("--figures", args->figures,
                  "write the study's figure into this directory, replaced as a whole: data/*.csv, figures/*.gp "
                  "(cd DIR/figures && gnuplot NAME.gp) and the rendered figures (docs/figures.md)");
  cmd->add_option("--figure-format", args->figure_format, "png, svg or pdf (with --figures)")
      ->capture_default_str()
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  cmd->add_flag("--fractions-only", args->fractions_only,
                "stable fractions only, by the verdict path (per-mode Jury test, coupled Lyapunov solve + Cholesky, "
                "eigenvalues only near r = 1): the same verdicts, several times faster; no radii in the outputs");
  cmd->add_option("--gains", args->gains,
                  "study these gains instead of designing: paper-lqr (Table 3), paper-rr (Table 5), or a YAML/JSON "
                  "file {\"gains\": [[K1, K2, K3, K_int], ...]} with one row per mode (the JSON of mjls design is "
                  "accepted as is)")
      ->excludes(controller);
  cmd->add_option("--gain-convention", args->gain_convention, kGainConventionHelp);
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr, no summary on stdout (errors only)");
  cmd->callback([args] { RunAnalyzeCommand(*args); });
}

}  // namespace mjls::apps
