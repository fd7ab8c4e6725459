#pragma once

// The files of an identification: the scenario it reads the robot from, the
// JSON of its result (per mode the estimates, intervals, log covariance and
// status; the chain per step with its intervals), the scenario it writes with
// the identified modes, and the decoded labels of logs without a mode column.
// What `mjls identify` and mjls.identify write, byte for byte.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "mjls/hri/srpar.h"
#include "mjls/identification/identify.h"
#include "mjls/identification/log.h"
#include "mjls/identification/session.h"
#include "mjls/identification/switching.h"
#include "mjls/identification/synthetic.h"

namespace mjls::io {

/// A scenario read as YAML only: identification needs robot.{J_plat, C_plat,
/// jacobian} and (for the default number of modes) human_modes.
struct ScenarioNode {
  YAML::Node root;
  std::string name;     ///< file name, or the embedded default's name
  std::string context;  ///< prefix of the messages about its keys ("scenario" for a Python dict; "" for a file)
};

/// The scenario used without one (built in: DefaultScenarioText).
inline constexpr char kDefaultScenarioName[] = "scenarios/srpar_paper.yaml";

/// `path` empty: the built-in scenarios/srpar_paper.yaml. Throws BadInput.
ScenarioNode LoadScenarioNode(const std::string& path);

/// robot.{J_plat, C_plat, jacobian}; the other fields stay 0. Throws BadInput naming the key.
hri::RobotParameters ReadRobot(const ScenarioNode& scenario);

/// human_modes: a non-empty list of {J_h, C_h, K_h}. Throws BadInput naming the key.
std::vector<hri::HumanParameters> ReadHumanModes(const ScenarioNode& scenario);

/// What a session needs before a log is read: the scenario, its robot and the session's
/// options with expected_modes (the length of the scenario's human_modes) and expected_source.
struct SessionSetUp {
  ScenarioNode scenario;
  hri::RobotParameters robot;
  identification::SessionOptions options;
};
/// Throws std::invalid_argument: SessionOptions::IsValid's message (naming the options), or the robot's key.
SessionSetUp SetUpSession(identification::SessionOptions options, ScenarioNode scenario);

/// A synthetic log as `mjls simulate` and mjls.simulate are asked for it: the log's options
/// and what is read from the scenario or converted once.
struct SimulationRequest {
  identification::SyntheticLogOptions log;
  /// Hz; unset: 1/sample_time of the scenario when it has one, else log.sample_rate.
  std::optional<double> sample_rate;
  /// Dwell segments instead of the chain per step: either bound given sets log.switching to
  /// kSegments (the other keeps log's value).
  std::optional<double> segment_min, segment_max;
  /// s, one for every mode or one per mode: the log's chain per step has these mean dwells and
  /// the jumps of the scenario's transition (core::PerStepChain). Empty: the scenario's
  /// simulation.mean_dwell when it has one and the switching is per step, else the
  /// transition as it is (per sample step).
  std::vector<double> mean_dwell;
  double encoder_counts = 0.0;  ///< > 0: log.encoder_resolution = 2 pi / encoder_counts
};

/// What SimulateLog needs: the scenario's robot, human modes and chain per step, and the options.
struct SimulationSetUp {
  ScenarioNode scenario;
  hri::RobotParameters robot;
  std::vector<hri::HumanParameters> human;
  Eigen::MatrixXd transition;  ///< per sample step of options.sample_rate
  identification::SyntheticLogOptions options;
};
/// Throws std::invalid_argument naming the request's fields ("mean_dwell: ...", "sample_rate:
/// ...", the log options' own as SyntheticLogOptions::IsValid names them) or the scenario's keys.
SimulationSetUp SetUpSimulation(SimulationRequest request, ScenarioNode scenario);

/// The JSON of an identification (`mjls identify --json`, mjls.identify): per
/// mode the estimates, std, ci95, covariance_model, log_covariance, segments,
/// samples, nrmse (null when not finite) and status; the warnings; the chain per
/// step ("transition": per sample, rate, 95 % intervals, counts; "dwell_time_s"
/// and its interval); decoded: "decoded_run_s", "log_likelihood", "hmm",
/// "uncertainty" (what the per-mode std and ci95 are) and, when present,
/// "model_selection" and "bootstrap".
nlohmann::json SessionJson(const identification::SessionResult& result);
/// A mode's uncertainty fields of that JSON: "std", "ci95", "covariance_model" (per parameter)
/// and "log_covariance" (3×3, of log J_h, log C_h, log K_h), added to *json.
void AddUncertaintyJson(const identification::ModeEstimate& mode, nlohmann::json* json);

/// `t,mode,probability` per sample (a leading `log` column, 1-based, when
/// there are several logs).
std::string LabelsCsv(const std::vector<identification::ExperimentLog>& logs,
                      const identification::SwitchingResult& result);

/// The per-sample chain P (step h) at the step `sample_time`: P itself when
/// the steps agree to 1e-9, else exp((P − I) · sample_time / h), i.e. the
/// continuous-time generator (P − I)/h sampled at the new step.
Eigen::MatrixXd ResampleTransition(const Eigen::MatrixXd& P, double h, double sample_time);

/// `scenario` with the identified human_modes and the chain per step, written
/// at the scenario's sample_time when it has one (ResampleTransition), as YAML
/// with a first-line comment saying what was identified. Decoded modes are
/// numbered by increasing K_h, and the scenario's per-mode keys are renumbered to
/// follow them (PermuteScenarioModes); with another number of modes they are
/// dropped and the comment lists them.
std::string ScenarioWithModes(const ScenarioNode& scenario, const identification::SessionResult& result);

}  // namespace mjls::io
