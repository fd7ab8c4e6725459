#pragma once

// Umbrella header of mjls::identification: the human ankle impedance
// (J_h [kg·m²], C_h [N·m·s/rad], K_h [N·m/rad]) per mode from logs, synthetic
// logs, a session of logs identified in one call (session.h), and the
// calibration of the robot constants against published gains.
// Ceres is private: no Ceres header is included from here.
//
// Conventions: SI units (s, rad, N, m, N·m); mode labels in logs, in
// SyntheticLogOptions::initial_mode and in results are 1-based (as users
// count); bad input (a log, the robot's load side, options) throws
// std::invalid_argument naming the file, line, column or field; a fit that
// does not converge is reported in the result.
#include "mjls/identification/calibration.h"
#include "mjls/identification/scenario_calibration.h"
#include "mjls/identification/identify.h"
#include "mjls/identification/log.h"
#include "mjls/identification/session.h"
#include "mjls/identification/switching.h"
#include "mjls/identification/synthetic.h"
#include "mjls/identification/transition_estimate.h"
