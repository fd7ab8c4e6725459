#pragma once

// The JSON of a calibration (`mjls calibrate --json`, mjls.calibrate): the fitted robot, the
// comparison with Table 3, the starts and the μ study.

#include <string>

#include <nlohmann/json.hpp>

#include "mjls/hri/mu_study.h"
#include "mjls/hri/srpar.h"
#include "mjls/identification/scenario_calibration.h"

namespace mjls::io {

/// The ten robot constants by name.
nlohmann::json RobotJson(const hri::RobotParameters& robot);

/// scenario (`source`), initial_robot, fitted, success, message, robot, free, horizon,
/// horizon_fitted, cost, max_abs_residual, within_rounding, all_within_rounding, table (per
/// gain: mode from 1, gain, published, ours, difference, half_unit, residual,
/// within_rounding), starts, notes and, with a μ study, mu_study.
nlohmann::json CalibrationJson(const identification::ScenarioCalibration& calibration, const std::string& source);

/// The calibrated scenario as `--scenario-out` writes it, headed by what was fitted.
std::string CalibratedScenarioText(const identification::ScenarioCalibration& calibration, const std::string& source);

/// The μ study: the derived uncertainty per mode and one row per μ (termination; the gains,
/// radii and distances when the recursion gave gains).
nlohmann::json MuStudyJson(const hri::MuStudyResult& study);

}  // namespace mjls::io
