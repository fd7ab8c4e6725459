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
/// The study's tests by three-valued verdict: {per_mode: {stable, marginal_structural, unstable,
/// undecided}, mean_square: {stable, unstable, undecided}}.
nlohmann::json VerdictCountsJson(const hri::RobustnessResult& result);
/// The same counts as one line of text.
std::string DescribeVerdictCounts(const hri::RobustnessResult& result);
/// The verdict rules, as printed in JSON (`criteria`, `rule`).
inline constexpr const char* kPerModeRule =
    "max_i r_sigma(A_i): stable < 1 - (tolerance + bound) or marginal at a structural z = 1, unstable > 1 + "
    "(tolerance + bound) or a Jordan block at 1, else undecided (paper eq. 19)";
inline constexpr const char* kMeanSquareRule =
    "r_sigma(T) (|lambda|^2 scale): stable < 1 - (tolerance + bound), unstable > 1 + (tolerance + bound) or a "
    "Jordan block at 1, else undecided (Costa et al. 2005)";
/// A verdict as JSON: radius, radius_bound, verdict ("stable", "unstable", "undecided"), stable,
/// marginal_structural, jordan_block_at_one, rule.
nlohmann::json VerdictJson(const core::StabilityVerdict& verdict, const std::string& rule);
/// "stable", "marginal (structural z = 1), stable under <= 1", "NOT stable (unstable)[: a Jordan
/// block at z = 1]" or "undecided (radius R within W of 1: tolerance T + error bound B)".
std::string DescribeVerdict(const core::StabilityVerdict& verdict);
/// The radius with enough digits to show its side of 1, and its error bound: "0.9999999999 +/- 2.2e-16".
std::string FormatRadius(const core::StabilityVerdict& verdict);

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
