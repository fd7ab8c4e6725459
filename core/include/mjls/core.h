#pragma once

// Umbrella header of mjls::core.
#include "mjls/core/discretization.h"
#include "mjls/core/format.h"
#include "mjls/core/jump_linear_system.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/parallel_for.h"
#include "mjls/core/riccati.h"
#include "mjls/core/robust_regulator.h"
#include "mjls/core/second_moment.h"
#include "mjls/core/stability.h"
#include "mjls/core/types.h"
