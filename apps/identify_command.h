#pragma once

// `mjls identify` as a function: what the command and the Python module
// (mjls.identify) both call, so that both give the same JSON, scenario and
// labels, on logs with a mode column (the per-mode fit) and without one (HMM).

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "mjls/hri/srpar.h"
#include "mjls/identification/identify.h"
#include "mjls/identification/log.h"
#include "mjls/identification/switching.h"

namespace mjls::apps {

class ProgressReporter;

/// A scenario read as YAML only: identify needs robot.{J_plat, C_plat,
/// jacobian} and (for the default number of modes) human_modes.
struct ScenarioNode {
  YAML::Node root;
  std::string name;     ///< file name, or the embedded default's name
  std::string context;  ///< prefix of the messages about its keys ("scenario" for a Python dict; "" for a file)
};

/// The scenario used without --scenario (built into the binary).
inline constexpr char kDefaultScenarioName[] = "scenarios/srpar_paper.yaml";

/// `path` empty: the built-in scenarios/srpar_paper.yaml. Throws BadInput.
ScenarioNode LoadScenarioNode(const std::string& path);

/// robot.{J_plat, C_plat, jacobian}; the other fields stay 0. Throws BadInput naming the key.
hri::RobotParameters ReadRobot(const ScenarioNode& scenario);

/// human_modes: a non-empty list of {J_h, C_h, K_h}. Throws BadInput naming the key.
std::vector<hri::HumanParameters> ReadHumanModes(const ScenarioNode& scenario);

/// --modes auto: S = 1..4 compared by BIC.
constexpr int kAutoModes = -1;
/// --modes as given: "" is 0 (not given), "auto" kAutoModes, else S >= 1. Throws BadInput naming --modes.
int ParseModes(const std::string& text);

/// The options of `mjls identify` that are not files.
struct IdentifySettings {
  /// 0: length of the scenario's human_modes (the largest label when that is larger, with a
  /// warning), else the largest label; kAutoModes; else S.
  /// Logs without a mode column need S or kAutoModes.
  int modes = 0;
  bool ignore_mode_column = false;  ///< decode the modes from the data even when the logs have labels
  int bootstrap = 0;                ///< without labels: replicates of the parametric bootstrap (0: none)
  std::uint64_t seed = 1;           ///< of the bootstrap
  std::string loss = "huber", covariance = "filtered", interpolation = "cubic";
  double gap_factor = 3.0;
  int substeps = 2, threads = 0;
};

/// The flags alone (--loss, --covariance, --interpolation, --threads, --bootstrap); throws BadInput naming the flag.
identification::IdentificationOptions CheckIdentifySettings(const IdentifySettings& settings);
/// CheckIdentifySettings, with the number of modes and the checks of
/// IdentificationOptions::IsValid (BadInput).
identification::IdentificationOptions IdentificationOptionsFor(const IdentifySettings& settings,
                                                               const ScenarioNode& scenario);

/// The JSON of `mjls identify --json`: per mode the estimates, std, ci95,
/// segments, samples and nrmse (null when not finite), and the warnings.
nlohmann::json IdentificationJson(const identification::IdentificationResult& result);
/// A mode's uncertainty fields of that JSON: "std", "ci95", "covariance_model" (per parameter)
/// and "log_covariance" (3×3, of log J_h, log C_h, log K_h), added to *json.
void AddUncertaintyJson(const identification::ModeEstimate& mode, nlohmann::json* json);

/// Why the result holds no usable estimate ("" when every mode has one); the command then exits 3.
std::string IdentificationFailure(const identification::IdentificationResult& result);

/// Everything checked before a log is read (BadInput otherwise): the scenario,
/// its robot and the fit's options.
struct IdentifySetup {
  ScenarioNode scenario;
  hri::RobotParameters robot;
  identification::IdentificationOptions options;
  IdentifySettings settings;
};
IdentifySetup SetUpIdentify(const IdentifySettings& settings, ScenarioNode scenario);

/// The optional outputs a caller writes (--scenario-out, --labels-out).
struct IdentifyRequest {
  bool scenario = false;
  bool labels = false;  ///< only valid without labels (BadInput on the labeled path)
};

/// What `mjls identify` writes.
struct IdentifyOutputs {
  nlohmann::json json;   ///< --json, --mat
  std::string scenario;  ///< --scenario-out (YAML; "" unless requested)
  std::string labels;    ///< --labels-out (CSV; "" unless requested)
  /// Without labels: the decoded mode of every sample, one entry per log (empty on the labeled path).
  std::vector<identification::SampleLabels> sample_labels;
  std::string text;     ///< the table on stdout
  std::string failure;  ///< "" when every mode has usable estimates (else the command exits 3)
};

/// The per-mode fit when every log has a mode column (and !ignore_mode_column),
/// else the HMM of identification/switching.h. Throws BadInput for logs and
/// settings that do not go together (e.g. some logs labeled, some not), and
/// NumericalFailure when the logs do not support the modes asked for; a failed
/// fit is reported in `failure`, with the JSON.
IdentifyOutputs RunIdentification(const IdentifySetup& setup, const std::vector<identification::ExperimentLog>& logs,
                                  const IdentifyRequest& request, ProgressReporter* progress);

}  // namespace mjls::apps
