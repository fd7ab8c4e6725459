#include "mjls/identification/scenario_calibration.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mjls::identification {
namespace {

// Starting value of a free parameter whose scenario value is 0 (a log-parameter needs a
// positive start): small, physically plausible magnitudes.
double ZeroStart(RobotParameter p) {
  switch (p) {
    case RobotParameter::kC_plat: return 0.1;
    case RobotParameter::kC_m: return 1e-5;
    case RobotParameter::kC_p: return 1e-4;
    case RobotParameter::kJ_m: return 1e-5;
    case RobotParameter::kJ_p: return 1e-6;
    default: return 1.0;
  }
}

std::string Sci(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// The published gains are Table 3; the design comes from the scenario (paper Tables 1-2 by default).
CalibrationProblem ProblemFromScenario(const hri::Scenario& sc, const hri::PublishedResults& paper) {
  CalibrationProblem p = PaperCalibrationProblem(paper, sc.robot);
  p.humans = sc.human_modes;
  p.transition = sc.transition;
  p.sample_time = sc.sample_time;
  // Table 3 was designed with one Q and R for both modes.
  if (sc.lqr.Q_diag.size() != 1 || sc.lqr.R.size() != 1)
    throw std::invalid_argument(
        "lqr: calibration against Table 3 needs one Q_diag and one R for every mode, as Table 2 has");
  p.Q_diag = sc.lqr.Q_diag[0];
  p.R = sc.lqr.R[0];
  p.terminal = sc.lqr.terminal;
  if (p.humans.size() != p.published.size())
    throw std::invalid_argument("human_modes: calibration against Table 3 needs exactly " +
                                std::to_string(p.published.size()) + " modes, got " +
                                std::to_string(p.humans.size()));
  return p;
}

}  // namespace

CalibrationOptions ScenarioCalibrationDefaults() {
  CalibrationOptions o;
  o.horizon = 0;
  o.max_horizon = 20000;
  return o;
}

const char* GainName(int entry) {
  static const char* const kNames[4] = {"K1", "K2", "K3", "K_int"};
  return entry >= 0 && entry < 4 ? kNames[entry] : "?";
}

ScenarioCalibration CalibrateScenario(const hri::Scenario& scenario, const hri::PublishedResults& paper,
                                      const ScenarioCalibrationOptions& options) {
  ScenarioCalibration out;
  CalibrationOptions& o = out.options;
  o = options.calibration;
  if (o.horizon < 0)
    throw std::invalid_argument("horizon: expected a number of steps >= 1 (0: the scenario's lqr.horizon), got " +
                                std::to_string(o.horizon));
  if (o.horizon == 0) o.horizon = scenario.lqr.horizon;
  if (o.fit_horizon) o.horizon = std::clamp(o.horizon, o.min_horizon, o.max_horizon);
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  for (double mu : options.mu_sweep)
    if (!(mu > 0)) throw std::invalid_argument("mu_sweep: expected positive values (or inf), got " + Sci(mu));
  out.problem = ProblemFromScenario(scenario, paper);
  out.fitted = options.fit;
  if (!options.fit) {
    out.result = EvaluateRobot(out.problem, out.problem.initial, o.horizon);
    out.result.message = "no fit (--no-fit): the scenario's robot evaluated as is";
  } else {
    for (RobotParameter p : o.free) {
      if (hri::Get(out.problem.initial, p) != 0.0) continue;
      hri::Set(p, ZeroStart(p), &out.problem.initial);
      out.notes.push_back(std::string("robot.") + hri::ToString(p) + " is 0 in the scenario; fitted from " +
                          Sci(ZeroStart(p)) + " (a log-parameter needs a positive start)");
    }
    out.result = CalibrateRobot(out.problem, o);
  }
  out.calibrated = scenario;
  if (out.result.success) {
    out.calibrated.robot = out.result.robot;
    out.calibrated.lqr.horizon = out.result.horizon;
  }
  if (!options.mu_sweep.empty()) out.mu_study = hri::RunMuStudy(out.calibrated, options.mu_sweep, paper.rr_gains);
  return out;
}

}  // namespace mjls::identification
