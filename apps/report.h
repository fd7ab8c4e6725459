#pragma once

// Shared output of `mjls analyze` and `mjls reproduce`: a robustness study as
// JSON and CSV, gains as JSON, number formatting (the figures: figures.h).

#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "mjls/core/stability.h"
#include "mjls/hri/interaction.h"
#include "mjls/hri/robustness.h"

namespace mjls::apps {

/// Summary of a study (fractions under both criteria, worst radii, counts);
/// with_grid adds the per-grid-point worst radii and fractions.
nlohmann::json StudyJson(const hri::RobustnessResult& result, bool with_grid);
/// One row per grid point: K_v,B_v,worst_per_mode_radius,worst_mss_radius,
/// per_mode_stable_fraction,mss_stable_fraction (full precision).
std::string StudyGridCsv(const hri::RobustnessResult& result);
/// Histogram of the per-test radii: rows lo,hi,count_per_mode,count_mss over
/// `bins` equal bins spanning [min, max] of both radii (finite tests only).
std::string RadiusHistogramCsv(const hri::RobustnessResult& result, int bins);
/// Gains as a list of rows [[K1, K2, K3, Kint], ...].
nlohmann::json GainsJson(const std::vector<Eigen::MatrixXd>& K);
/// Time series of the interaction test as CSV.
std::string InteractionCsv(const hri::InteractionResult& result);

/// The apps' number formatter: core::FormatNumber(value, digits) (%.{digits}g;
/// digits = 0: the shortest exact decimal), with every NaN printed "nan".
std::string Format(double value, int digits = 6);
/// A fraction in [0, 1] as a percentage: Format(100 · fraction, digits) + " %".
std::string Percent(double fraction, int digits = 5);

}  // namespace mjls::apps
