#include "mjls/io/calibration_json.h"

#include "mjls/io/json.h"
#include "mjls/io/scenario_file.h"

namespace mjls::io {

namespace id = mjls::identification;

nlohmann::json RobotJson(const hri::RobotParameters& robot) {
  nlohmann::json j;
  for (id::RobotParameter p : hri::AllRobotParameters()) j[hri::ToString(p)] = hri::Get(robot, p);
  return j;
}

namespace {

nlohmann::json TableJson(const std::vector<id::GainComparison>& table) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& g : table)
    out.push_back({{"mode", g.mode + 1},
                   {"gain", id::GainName(g.entry)},
                   {"published", g.published},
                   {"ours", g.ours},
                   {"difference", g.ours - g.published},
                   {"half_unit", g.half_unit},
                   {"residual", g.residual},
                   {"within_rounding", g.within_rounding}});
  return out;
}

}  // namespace

nlohmann::json CalibrationJson(const id::ScenarioCalibration& calibration, const std::string& source) {
  const id::CalibrationResult& result = calibration.result;
  nlohmann::json j;
  j["scenario"] = source;
  j["initial_robot"] = RobotJson(calibration.problem.initial);
  j["fitted"] = calibration.fitted;
  j["success"] = result.success;
  j["message"] = result.message;
  j["robot"] = RobotJson(result.robot);
  nlohmann::json free = nlohmann::json::array();
  if (calibration.fitted)
    for (auto p : calibration.options.free) free.push_back(hri::ToString(p));
  j["free"] = free;
  j["horizon"] = result.horizon;
  j["horizon_fitted"] = calibration.options.fit_horizon && calibration.fitted;
  j["cost"] = result.cost;
  j["max_abs_residual"] = result.max_abs_residual;
  j["within_rounding"] = result.within_rounding;
  j["all_within_rounding"] = result.all_within_rounding;
  j["table"] = TableJson(result.table);
  nlohmann::json starts = nlohmann::json::array();
  for (const auto& s : result.starts)
    starts.push_back({{"cost", s.cost}, {"iterations", s.iterations}, {"usable", s.usable},
                      {"horizon", s.start_horizon}, {"message", s.message}, {"start", RobotJson(s.start)}});
  j["starts"] = starts;
  j["notes"] = calibration.notes;
  if (calibration.mu_study) j["mu_study"] = MuStudyJson(*calibration.mu_study);
  return j;
}

std::string CalibratedScenarioText(const id::ScenarioCalibration& calibration, const std::string& source) {
  return "# Written by `mjls calibrate` from " + source +
         ": robot values fitted so that LQR-DMJLS reproduces the paper's Table 3 gains\n"
         "# (not Jutinico et al. 2017, Table I).\n" +
         EmitScenario(calibration.calibrated);
}

nlohmann::json MuStudyJson(const hri::MuStudyResult& study) {
  nlohmann::json unc = nlohmann::json::array();
  for (const auto& r : study.uncertainty)
    unc.push_back({{"H", ToJson(r.uncertainty.H)},
                   {"E_F", ToJson(r.uncertainty.E_F)},
                   {"E_B", ToJson(r.uncertainty.E_B)},
                   {"gamma", r.gamma},
                   {"covered", r.covered},
                   {"captured_energy", r.captured_energy},
                   {"max_unmodelled", r.max_unmodelled}});
  nlohmann::json rows = nlohmann::json::array();
  for (const hri::MuStudyRow& row : study.rows) {
    nlohmann::json j;
    j["mu"] = row.mu;
    j["termination"] = core::ToString(row.termination);
    if (!row.K.empty()) {
      nlohmann::json K = nlohmann::json::array();
      for (const auto& Ki : row.K) K.push_back(ToJson(Ki));
      j["K"] = K;
      j["mode_radii"] = row.mode_radii;
      j["mss_radius"] = row.mss_radius;
      j["table5_distance"] = row.table5_distance;
      j["rr_without_uncertainty_vs_lqr"] = row.rr_without_uncertainty_vs_lqr;
      j["min_rcond"] = row.min_rcond;
    }
    rows.push_back(j);
  }
  return {{"uncertainty", unc}, {"rows", rows}};
}

}  // namespace mjls::io
