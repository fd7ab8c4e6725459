// `mjls identify`: human ankle impedance per mode from logs (identification/),
// the function shared with the Python module (identify_command.h) and the command.
// `mjls simulate --log` is in simulate_command.cc.

#include "identify_command.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "cli_support.h"
#include "commands.h"
#include "identify_switching.h"
#include "file_formats.h"
#include "mjls/io/problem_file.h"
#include "processes.h"
#include "progress.h"
#include "mjls/hri/srpar.h"
#include "mjls/identification/identify.h"
#include "mjls/identification/log.h"
#include "mjls/identification/switching.h"
#include "mjls/identification/transition_estimate.h"

namespace mjls::apps {

namespace id = mjls::identification;

namespace {

std::string Format(double v, int precision = 6) {
  if (!std::isfinite(v)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", precision, v);
  return buffer;
}

std::string Table(const id::IdentificationResult& result, const std::string& robot_source,
                  const id::IdentificationOptions& options) {
  std::ostringstream os;
  os << "robot constants from " << robot_source << "; loss " << id::ToString(options.loss)
     << ", covariance " << id::ToString(options.covariance) << ", input interpolation "
     << id::ToString(options.interpolation) << "\n";
  const char* names[3] = {"J_h", "C_h", "K_h"};
  const char* units[3] = {"kg m^2", "N m s/rad", "N m/rad"};
  for (const auto& m : result.modes) {
    os << "\nmode " << m.mode << ": " << m.segments << " segment(s), " << m.samples
       << " samples, NRMSE " << Format(m.nrmse, 3) << ", sigma_phi " << Format(m.sigma_phi, 3)
       << " rad";
    if (m.sigma_omega > 0) os << ", sigma_omega " << Format(m.sigma_omega, 3) << " rad/s";
    if (m.force_noise > 0 || m.phi_white_noise > 0 || m.omega_white_noise > 0) {
      os << "; noise model: F_s " << Format(m.force_noise, 3) << " N, phi_l " << Format(m.phi_white_noise, 3) << " rad";
      if (m.sigma_omega > 0) os << ", omega_l " << Format(m.omega_white_noise, 3) << " rad/s";
      os << " (white)";
    }
    os << (m.converged ? "" : " (NOT CONVERGED)") << "\n";
    char line[256];
    std::snprintf(line, sizeof line, "  %-4s %-10s %14s %12s   %-29s %12s\n", "", "unit",
                  "estimate", "std error", "95% CI", "start (EE)");
    os << line;
    const double value[3] = {m.estimate.J_h, m.estimate.C_h, m.estimate.K_h};
    const double start[3] = {m.initial.J_h, m.initial.C_h, m.initial.K_h};
    for (int a = 0; a < 3; ++a) {
      const std::string ci = "[" + Format(m.ci95[a][0]) + ", " + Format(m.ci95[a][1]) + "]";
      std::snprintf(line, sizeof line, "  %-4s %-10s %14s %12s   %-29s %12s\n", names[a],
                    units[a], Format(value[a], 7).c_str(), Format(m.std_error[a], 3).c_str(),
                    ci.c_str(), Format(start[a], 5).c_str());
      os << line;
    }
  }
  os << "\n";
  if (result.warnings.empty()) os << "no warnings\n";
  for (const auto& w : result.warnings) os << "warning: " << w << "\n";
  return os.str();
}

// Why the result holds no usable estimate ("" when every mode has one): a
// non-finite estimate, a fit that did not converge, or a covariance that
// shows a parameter not identifiable from the data (zero or constant input,
// pure noise, values out of range).
}  // namespace

std::string IdentificationFailure(const id::IdentificationResult& result) {
  for (const auto& m : result.modes) {
    const std::string mode = "mode " + std::to_string(m.mode) + ": ";
    if (!std::isfinite(m.estimate.J_h) || !std::isfinite(m.estimate.C_h) || !std::isfinite(m.estimate.K_h))
      return mode + "the fit gave non-finite estimates";
    if (!m.converged) return mode + "the fit did not converge; no estimates (see the warnings)";
    if (!m.covariance_ok)
      return mode + "J_h, C_h, K_h are not identifiable from these data (rank-deficient covariance: is the "
                    "input F_s exciting, the log not pure noise?)";
  }
  return "";
}

id::IdentificationOptions CheckIdentifySettings(const IdentifySettings& settings) {
  id::IdentificationOptions options;
  if (!id::FromString(settings.loss, &options.loss)) {
    throw BadInput("--loss: expected huber, cauchy or none, got '" + settings.loss + "'");
  }
  if (!id::FromString(settings.covariance, &options.covariance)) {
    throw BadInput("--covariance: expected hac, filtered or white, got '" + settings.covariance + "'");
  }
  if (!id::FromString(settings.interpolation, &options.interpolation)) {
    throw BadInput("--interpolation: expected cubic or linear, got '" + settings.interpolation + "'");
  }
  options.gap_factor = settings.gap_factor;
  options.substeps = settings.substeps;
  options.num_threads = ResolveThreads(settings.threads);
  if (settings.bootstrap != 0 && (settings.bootstrap < 2 || settings.bootstrap > 10000)) {
    throw BadInput("--bootstrap: expected 0 (none) or 2..10000 replicates, got " + std::to_string(settings.bootstrap));
  }
  return options;
}

id::IdentificationOptions IdentificationOptionsFor(const IdentifySettings& settings, const ScenarioNode& scenario) {
  id::IdentificationOptions options = CheckIdentifySettings(settings);
  options.num_modes = std::max(settings.modes, 0);
  if (options.num_modes == 0 && scenario.root["human_modes"] && scenario.root["human_modes"].IsSequence()) {
    options.num_modes = static_cast<int>(scenario.root["human_modes"].size());
  }
  std::string why;
  if (!options.IsValid(&why)) throw BadInput(why);
  return options;
}

// The upper caps of --modes are checked by the options it goes to.
int ParseModes(const std::string& text) {
  if (text.empty()) return 0;
  if (text == "auto") return kAutoModes;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || v < 1 || v > std::numeric_limits<int>::max()) {
    throw BadInput("--modes: expected a positive number of modes or auto, got '" + EscapeControlCharacters(text) +
                   "'");
  }
  return static_cast<int>(v);
}

IdentifySetup SetUpIdentify(const IdentifySettings& settings, ScenarioNode scenario) {
  CheckIdentifySettings(settings);
  const hri::RobotParameters robot = ReadRobot(scenario);
  const id::IdentificationOptions options = IdentificationOptionsFor(settings, scenario);
  return {std::move(scenario), robot, options, settings};
}

namespace {

// Decides between the labeled path (every log has a mode column and it is
// used) and the unlabeled one; refuses what cannot be meant.
bool UseLabels(const IdentifySettings& settings, const IdentifyRequest& request,
               const std::vector<id::ExperimentLog>& logs) {
  const int modes = settings.modes;
  const id::ExperimentLog* with = nullptr;
  const id::ExperimentLog* without = nullptr;
  for (const auto& log : logs) (log.has_mode ? with : without) = &log;
  if (!settings.ignore_mode_column && without == nullptr) {
    if (modes == kAutoModes)
      throw BadInput("--modes auto: the logs have a mode column; add --ignore-mode-column to identify the modes from the data");
    if (settings.bootstrap > 0) throw BadInput("--bootstrap: only for logs without a mode column (or with --ignore-mode-column)");
    if (request.labels)
      throw BadInput("--labels-out: only for logs without a mode column (or with --ignore-mode-column)");
    return true;
  }
  if (!settings.ignore_mode_column && with != nullptr) {
    throw BadInput(without->source + ": no 'mode' column, but " + with->source +
                   " has one: give --ignore-mode-column to identify all logs without labels");
  }
  if (modes == 0) {
    throw BadInput((without != nullptr ? without->source + (without->rows_are_lines ? ": no 'mode' column" : ": no 'mode' variable")
                                       : std::string("--ignore-mode-column")) +
                   ": give --modes S (the number of modes) or --modes auto to identify the modes from the data");
  }
  if (modes > id::kMaxSwitchingModes) {
    throw BadInput("--modes: at most " + std::to_string(id::kMaxSwitchingModes) + " modes without a mode column, got " +
                   std::to_string(modes));
  }
  return false;
}

IdentifyOutputs IdentifyUnlabeled(const IdentifySetup& setup, const std::vector<id::ExperimentLog>& logs,
                                  const IdentifyRequest& request, ProgressReporter* progress) {
  const int modes = setup.settings.modes;
  id::SwitchingOptions switching;
  switching.num_modes = modes == kAutoModes ? 1 : modes;
  SwitchingReport report;
  id::BootstrapResult bootstrap;
  if (modes == kAutoModes) {
    progress->Phase("HMM for 1..4 modes, BIC, then J_h, C_h, K_h per mode");
    id::ModeSelection selection = id::SelectModeCount(logs, setup.robot, setup.options, switching, 4);
    report.result = std::move(selection.result);
    report.selection = selection.table;
  } else {
    progress->Phase("HMM for " + std::to_string(modes) + " modes, then J_h, C_h, K_h per mode");
    report.result = id::IdentifySwitching(logs, setup.robot, setup.options, switching);
  }
  if (!report.result.failure.empty()) throw NumericalFailure(report.result.failure);
  const int replicates = setup.settings.bootstrap;
  if (replicates > 0) {
    progress->Phase("parametric bootstrap, " + std::to_string(replicates) + " simulated logs");
    bootstrap = id::BootstrapSwitching(logs, setup.robot, setup.options, switching, report.result, replicates,
                                       setup.settings.seed);
    report.bootstrap = &bootstrap;
  }
  progress->Finish();
  UseBootstrapErrors(&report);
  for (auto& w : id::DistinguishabilityWarnings(report.result, report.bootstrap)) report.result.fit.warnings.push_back(w);
  IdentifyOutputs out;
  out.json = io::IdentificationJson(report.result.fit);
  io::AddSwitchingJson(report, &out.json);
  if (request.labels) out.labels = io::LabelsCsv(logs, report.result);
  if (request.scenario)
    out.scenario = io::ScenarioWithModes(setup.scenario, report.result.fit, report.result.transition,
                                         report.result.sample_time, /*by_K_h=*/true);
  out.text = SwitchingText(report) + "\n" + Table(report.result.fit, setup.scenario.name, setup.options);
  out.failure = IdentificationFailure(report.result.fit);
  out.sample_labels = std::move(report.result.labels);
  return out;
}

}  // namespace

IdentifyOutputs RunIdentification(const IdentifySetup& setup, const std::vector<id::ExperimentLog>& logs,
                                  const IdentifyRequest& request, ProgressReporter* progress) {
  if (!UseLabels(setup.settings, request, logs)) return IdentifyUnlabeled(setup, logs, request, progress);
  // Labels beyond the scenario's modes (and no --modes): the labels set the number of modes.
  id::IdentificationOptions options = setup.options;
  int largest = 0;
  for (const auto& log : logs) {
    for (int m : log.mode) largest = std::max(largest, m);
  }
  const bool from_labels = setup.settings.modes == 0 && largest > options.num_modes && options.num_modes > 0;
  const int scenario_modes = options.num_modes;
  if (from_labels) options.num_modes = 0;  // the largest label (one above kMaxModes is refused by file and line)
  progress->Phase("fitting J_h, C_h, K_h per mode");
  id::IdentificationResult result = id::Identify(logs, setup.robot, options);
  progress->Finish();
  if (from_labels) {
    result.warnings.push_back("the logs' labels go up to " + std::to_string(largest) + " but " + setup.scenario.name +
                              " has " + std::to_string(scenario_modes) + " human_modes: identified " +
                              std::to_string(largest) + " modes, as the labels say (--modes S sets the number)");
  }
  // The chain per step from the labels, beside the per-mode fits.
  const id::TransitionEstimate chain =
      id::EstimateTransition(logs, static_cast<int>(result.modes.size()), setup.options.gap_factor);
  IdentifyOutputs out;
  out.json = io::IdentificationJson(result);
  io::AddTransitionJson(chain, &out.json);
  if (request.scenario)
    out.scenario = io::ScenarioWithModes(setup.scenario, result, chain.P, chain.sample_time, /*by_K_h=*/false);
  out.text = Table(result, setup.scenario.name, setup.options);
  out.failure = IdentificationFailure(result);
  return out;
}

namespace {

struct IdentifyArgs {
  std::vector<std::string> logs;
  std::string scenario, json, scenario_out, mat, columns, labels_out;
  std::string modes;          ///< "", a count, or "auto" (ParseModes)
  IdentifySettings settings;  ///< settings.modes is set from `modes`
  bool quiet = false;
};

void WriteOutputs(const IdentifyArgs& args, const IdentifyOutputs& out) {
  if (!args.quiet) std::cout << out.text;
  // The JSON, MAT (and labels) record a failed fit too (exit 3); a scenario for
  // analyze and reproduce is written only from estimates, all files together.
  std::vector<std::pair<std::string, std::string>> files;
  if (!args.json.empty()) files.emplace_back(args.json, DumpJson(out.json) + "\n");
  if (!args.mat.empty()) files.emplace_back(args.mat, MatFileBytes(out.json));
  if (!args.labels_out.empty()) files.emplace_back(args.labels_out, out.labels);
  if (out.failure.empty() && !args.scenario_out.empty()) files.emplace_back(args.scenario_out, out.scenario);
  WriteFilesAtomically(files);
  if (!out.failure.empty())
    throw NumericalFailure(out.failure + (args.scenario_out.empty() ? "" : "; --scenario-out not written"));
}

void RunIdentifyCommand(const IdentifyArgs& args) {
  IdentifySettings settings = args.settings;
  CheckIdentifySettings(settings);  // the flags first, then the files
  id::LogColumnMap columns;
  try {
    columns = id::ParseLogColumnMap(args.columns);
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("--columns: ") + e.what());
  }
  RejectRepeatedInputs(args.logs, "logs");
  std::vector<std::string> inputs = args.logs;
  inputs.push_back(args.scenario);
  CheckOutputPaths({{"--json", args.json},
                    {"--mat", args.mat},
                    {"--scenario-out", args.scenario_out},
                    {"--labels-out", args.labels_out}},
                   inputs);
  settings.modes = ParseModes(args.modes);
  const IdentifySetup setup = SetUpIdentify(settings, LoadScenarioNode(args.scenario));
  ProgressReporter progress("mjls identify", args.quiet);
  progress.Phase("reading " + std::to_string(args.logs.size()) + " log(s)", static_cast<long long>(args.logs.size()),
                 "logs");
  std::vector<id::ExperimentLog> logs;
  for (const auto& path : args.logs) {
    logs.push_back(ReadLogFile(path, columns, /*mode_required=*/false));
    progress.Advance();
  }
  // Everything validated and computed before anything is written.
  WriteOutputs(args, RunIdentification(setup, logs, {!args.scenario_out.empty(), !args.labels_out.empty()}, &progress));
}

}  // namespace

void RegisterIdentifyCommand(CLI::App& app) {
  auto args = std::make_shared<IdentifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "identify", "Identify the human ankle J_h, C_h, K_h per mode from CSV or MATLAB .mat logs");
  cmd->add_option("logs", args->logs,
                  "logs: CSV (columns t, mode, phi_l, F_s [, omega_l, tau_h]; ',' ';' or tab) or .mat "
                  "(v5/v7.3, vectors with those names); without mode: give --modes")
      ->required();
  cmd->add_option("--columns", args->columns,
                  "names in the logs, e.g. t=time,phi_l=ankle_angle (CSV headers or MAT variables; "
                  "unlisted columns keep their names)");
  cmd->add_option("--scenario", args->scenario,
                  "scenario with robot: {J_plat, C_plat, jacobian} (default: the built-in " +
                      std::string(kDefaultScenarioName) + ")");
  cmd->add_option("--json", args->json, "write the estimates as JSON");
  cmd->add_option("--mat", args->mat, "write the estimates as MATLAB variables (the JSON's content, .mat v5)");
  cmd->add_option("--scenario-out", args->scenario_out,
                  "write the scenario with human_modes replaced by the estimates (and, without mode "
                  "column, transition by the estimated chain at the scenario's sample_time)");
  cmd->add_option("--modes", args->modes,
                  "number of modes s (default: length of the scenario's human_modes, else the "
                  "largest label). Logs without a mode column need it: S, or auto (S = 1..4 by BIC); "
                  "the modes are then decoded from the data (HMM) and numbered by increasing K_h");
  cmd->add_flag("--ignore-mode-column", args->settings.ignore_mode_column,
                "decode the modes from the data even when the logs have a mode column");
  cmd->add_option("--labels-out", args->labels_out,
                  "without mode column: write the decoded mode of every sample (t,mode,probability)");
  cmd->add_option("--bootstrap", args->settings.bootstrap,
                  "without mode column: the per-mode std and 95% CI from N logs simulated along the decoded modes "
                  "and re-identified from scratch (segmentation included; e.g. 200; 0: none, the output-error fit's)")
      ->capture_default_str();
  cmd->add_option("--seed", args->settings.seed, "random seed of --bootstrap")->capture_default_str();
  cmd->add_option("--loss", args->settings.loss, "robust loss: huber, cauchy or none")->capture_default_str();
  cmd->add_option("--covariance", args->settings.covariance,
                  "standard errors: filtered (white F_s noise through the fitted dynamics into phi_l and omega_l, "
                  "plus white noise on each; calibrated), hac (Newey-West; short by ~15 %) or white (far too short); "
                  "coverage measured in docs/identification.md")
      ->capture_default_str();
  cmd->add_option("--interpolation", args->settings.interpolation,
                  "input interpolation between samples: cubic or linear")->capture_default_str();
  cmd->add_option("--gap-factor", args->settings.gap_factor,
                  "a time step above this many median steps splits a segment")->capture_default_str();
  cmd->add_option("--substeps", args->settings.substeps, "RK4 sub-steps per sample interval")->capture_default_str();
  cmd->add_option("--threads", args->settings.threads, "threads for Ceres (default: the hardware count)")->check(kAtLeastOne);
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr, no table on stdout (errors only)");
  cmd->callback([args] { RunIdentifyCommand(*args); });
}

}  // namespace mjls::apps
