#pragma once

// Umbrella header of mjls::tuning.
#include "mjls/tuning/evaluator.h"
#include "mjls/tuning/problem.h"
#include "mjls/tuning/tune.h"
