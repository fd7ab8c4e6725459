#pragma once

// Umbrella header of mjls::hri.
#include "mjls/hri/design.h"
#include "mjls/hri/diagnosis.h"
#include "mjls/hri/interaction.h"
#include "mjls/hri/mu_study.h"
#include "mjls/hri/performance.h"
#include "mjls/hri/published.h"
#include "mjls/hri/robustness.h"
#include "mjls/hri/scenario.h"
#include "mjls/hri/srpar.h"
#include "mjls/hri/uncertainty_bound.h"
