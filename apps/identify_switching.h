#pragma once

// `mjls identify` on logs without a mode column (identification/switching.h):
// the bootstrap's place in the reported errors and the text after the table.
// The JSON fields, the labels CSV and the scenario are mjls::io's
// (io/include/mjls/io/identification_files.h).

#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "mjls/identification/log.h"
#include "mjls/identification/switching.h"
#include "mjls/io/identification_files.h"

namespace mjls::apps {

using io::SwitchingReport;

/// With a bootstrap, makes the per-mode std, ci95 and covariance the
/// bootstrap's (segmentation re-estimated) and keeps the output-error ones in
/// report->output_error; without one and with two modes or more, adds a
/// warning that the per-mode errors take the decoded segmentation as known.
void UseBootstrapErrors(SwitchingReport* report);

/// The text after the per-mode table: chain, dwell times, BIC table, bootstrap.
std::string SwitchingText(const SwitchingReport& report);

}  // namespace mjls::apps
