#pragma once

// Umbrella header of mjls::identification.
#include "mjls/identification/calibration.h"
#include "mjls/identification/identify.h"
#include "mjls/identification/log.h"
#include "mjls/identification/synthetic.h"
