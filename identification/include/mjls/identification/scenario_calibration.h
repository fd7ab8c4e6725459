#pragma once

// `mjls calibrate`'s entry point: a scenario's robot constants (and N) fitted so that
// LQR-DMJLS on the scenario's design reproduces the published Table 3 gains, and optionally
// the RR-DMJLS μ study on the calibrated scenario (hri/mu_study.h). The CLI and Python call it.

#include <optional>
#include <string>
#include <vector>

#include "mjls/hri/mu_study.h"
#include "mjls/hri/published.h"
#include "mjls/hri/scenario.h"
#include "mjls/identification/calibration.h"

namespace mjls::identification {

/// CalibrationOptions as `mjls calibrate` starts from them: horizon 0 (the scenario's
/// lqr.horizon) and max_horizon 20000; the others CalibrationOptions' own.
CalibrationOptions ScenarioCalibrationDefaults();

struct ScenarioCalibrationOptions {
  /// The fit's options; horizon 0 is the scenario's lqr.horizon (clamped to
  /// min_horizon..max_horizon when the horizon is fitted).
  CalibrationOptions calibration = ScenarioCalibrationDefaults();
  /// false: the scenario's robot evaluated against Table 3 as it is (EvaluateRobot), no fit.
  bool fit = true;
  /// μ values of the RR-DMJLS study on the calibrated scenario (empty: no study); each > 0.
  std::vector<double> mu_sweep;
};

struct ScenarioCalibration {
  /// Table 3 against the scenario's design; its start is the scenario's robot, a free
  /// parameter that is 0 there started from a small positive value (`notes` says which).
  CalibrationProblem problem;
  CalibrationOptions options;  ///< as used: horizon resolved
  bool fitted = false;
  std::vector<std::string> notes;
  CalibrationResult result;
  /// The scenario with the fitted robot and horizon when result.success, else as given.
  hri::Scenario calibrated;
  std::optional<hri::MuStudyResult> mu_study;
};

/// Throws std::invalid_argument naming the option ("horizon: ...", "mu_sweep: ...", as
/// CalibrationOptions::IsValid names the others) or the scenario's field ("lqr: calibration
/// against Table 3 needs one Q_diag and one R ...", "human_modes: ... exactly 2 modes").
/// A fit without a usable start is reported in result (success false), not thrown.
ScenarioCalibration CalibrateScenario(const hri::Scenario& scenario, const hri::PublishedResults& paper,
                                      const ScenarioCalibrationOptions& options);

/// "K1", "K2", "K3", "K_int": the name of a gain entry (GainComparison::entry).
const char* GainName(int entry);

}  // namespace mjls::identification
