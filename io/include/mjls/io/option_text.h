#pragma once

// The values of options given as text (the CLI's flags, the Python module's
// str arguments): one parser and one message per kind of value, so that both
// refuse the same text alike. `name` is the option as the caller's user writes
// it ("--grid" in the CLI, "grid" in Python); the message is "<name>: expected
// ..., got '<text>'" (std::invalid_argument).

#include <array>
#include <string>
#include <vector>

#include "mjls/core/types.h"
#include "mjls/hri/robustness.h"
#include "mjls/hri/srpar.h"
#include "mjls/hri/study.h"
#include "mjls/identification/identify.h"
#include "mjls/tuning/scenario_tuning.h"

namespace mjls::io {

/// identify's fit: "huber", "cauchy" or "none"; "hac", "filtered" or "white"; "cubic" or "linear".
identification::RobustLoss ParseLoss(const std::string& text, const std::string& name);
identification::CovarianceModel ParseCovariance(const std::string& text, const std::string& name);
identification::InputInterpolation ParseInterpolation(const std::string& text, const std::string& name);
/// identify's number of modes: "" is 0 (not given), "auto" identification::kChooseModes, else S >= 1.
int ParseModes(const std::string& text, const std::string& name);

/// calibrate's free robot parameters: a comma-separated list of K_s, jacobian, J_plat, C_plat,
/// J_m, C_m, J_p, C_p, N_p, rho ("<name>: unknown robot parameter 'X' (expected ...)").
std::vector<hri::RobotParameter> ParseRobotParameters(const std::string& text, const std::string& name);

/// tune's objective: "stable-fraction", "worst-radius", "robust-region" or "impedance-margin".
tuning::Objective ParseObjective(const std::string& text, const std::string& name);
/// tune's bound "NAME=LO:HI" of a tuned parameter: "<name> <spec>: expected NAME=LO:HI".
tuning::ParameterBound ParseParameterBound(const std::string& spec, const std::string& name);

/// "lqr" or "rr".
core::DesignMethod ParseDesignMethod(const std::string& text, const std::string& name);
/// "torque" or "force".
hri::ReferenceConversion ParseReference(const std::string& text, const std::string& name);
/// "variable" or "minimal".
hri::StudyCase ParseStudyCase(const std::string& text, const std::string& name);
/// "nK,nB": two integers >= 1 of at most 6 digits each.
std::array<int, 2> ParseGrid(const std::string& text, const std::string& name);
/// "lo:hi" with 0 <= lo <= hi, both finite.
std::array<double, 2> ParseRange(const std::string& text, const std::string& name);

}  // namespace mjls::io
