#pragma once

// `mjls analyze` as a function: what the command and the Python module
// (mjls.analyze) both call, so that both give the same JSON.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "mjls/core/progress.h"
#include "mjls/hri/robustness.h"
#include "mjls/hri/scenario.h"

namespace mjls::apps {

/// The options of `mjls analyze` that are not files (--controller, --case,
/// --reference, --grid, --plants, --threads, --fractions-only, --quiet).
struct AnalyzeSettings {
  std::string controller;  ///< "lqr" or "rr"; empty: the scenario's `controller:`, else lqr
  std::string study_case = "variable";
  std::string reference;      ///< empty: the scenario's impedance.reference
  std::string grid;           ///< "nK,nB"; empty: robustness.grid
  std::optional<int> plants;  ///< unset: robustness.plants_per_mode
  int threads = 0;            ///< 0: the hardware count
  bool fractions_only = false;
  bool keep_radii = false;  ///< per-test radii in the result (mjls.analyze(radii=True)); never in the JSON
  bool quiet = false;  ///< no progress on stderr
  /// Called with 1 as each plant of the study is done, from its threads; it
  /// may throw to abandon the study (mjls.analyze on Ctrl-C). Empty: none.
  core::ProgressCallback on_plant;
};

/// Throws BadInput naming the flag for a value no scenario can make valid.
void CheckAnalyzeSettings(const AnalyzeSettings& settings);

/// A finished study and the JSON of `mjls analyze --json`.
struct AnalyzeReport {
  nlohmann::json json;
  hri::RobustnessResult result;
  std::string controller;  ///< "lqr", "rr" or "gains <source>", for the summary
  hri::ReferenceConversion reference = hri::ReferenceConversion::kTorque;
  double seconds = 0.0;
};

/// The study of `scenario` (named `scenario_label` in the JSON): of `given`
/// gains from `gains_source` (LoadGains), or, when `given` is empty, of the
/// scenario's design by settings.controller (NumericalFailure if it diverges).
AnalyzeReport RunAnalyze(const AnalyzeSettings& settings, hri::Scenario scenario, const std::string& scenario_label,
                         const std::vector<Eigen::MatrixXd>& given, const std::string& gains_source);

}  // namespace mjls::apps
