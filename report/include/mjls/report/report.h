#pragma once

// Shared output of `mjls analyze` and `mjls reproduce`: a robustness study as
// JSON and CSV, gains as JSON, number formatting (the figures: figures.h).

#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "mjls/core/stability.h"
#include "mjls/io/json.h"
#include "mjls/hri/interaction.h"
#include "mjls/hri/robustness.h"
#include "mjls/io/study_json.h"

namespace mjls::report {

using io::GainsJson;
using io::StudyJson;
using io::VerdictCountsJson;
/// The verdict counts of VerdictCountsJson as one line of text.
std::string DescribeVerdictCounts(const hri::RobustnessResult& result);
// The verdict rules and VerdictJson are mjls::io's (json.h).
using io::kMeanSquareRule;
using io::kPerModeRule;
using io::VerdictJson;
/// "stable", "marginal (structural z = 1), stable under <= 1", "NOT stable (unstable)[: a Jordan
/// block at z = 1]" or "undecided (radius R within W of 1: tolerance T + error bound B)".
std::string DescribeVerdict(const core::StabilityVerdict& verdict);
/// A radius with at least min_digits significant digits and enough to show its side of 1 (up to
/// 17): 1.0000030549630947 → "1.0000031" (never "1"), 0.99924 → "0.99924", 1.194 → "1.194".
std::string RadiusText(double radius, int min_digits = 4);
/// The verdict's radius as RadiusText, "undecided (R ± W)" (W = tolerance + error bound) when
/// the verdict is undecided (rounding never decides which side of 1 a printed radius is on),
/// "1 (structural z = 1; computed R)" for a structural one, "R (a Jordan block at z = 1)".
std::string RadiusText(const core::StabilityVerdict& verdict, int min_digits = 4);
/// The radius with enough digits to show its side of 1, and its error bound: "0.9999999999 +/- 2.2e-16".
std::string FormatRadius(const core::StabilityVerdict& verdict);
/// What follows r_σ(𝒯) wherever it is printed beside r_σ(A_i): "(|lambda|^2 scale; sqrt = S)", S = √r_σ(𝒯)
/// with enough digits to show its side of 1, on the |λ| scale of the per-mode radii (docs/numerics.md).
std::string SquareScaleNote(double mss_radius);

/// One row per grid point (full precision): K_v,B_v, with radii worst_per_mode_radius,worst_mss_radius,
/// per_mode_stable_fraction,mss_stable_fraction, with radii worst_mss_radius_sqrt (√ of the |λ|²-scale
/// worst_mss_radius), then the point's verdict counts per_mode_{stable,structural,unstable,undecided},
/// mss_{stable,unstable,undecided} (each criterion's four sum to the plants).
std::string StudyGridCsv(const hri::RobustnessResult& result);
/// Histogram of the per-test radii: rows lo,hi,count_per_mode,count_mss over
/// `bins` equal bins covering [min, max] of both radii (finite tests only), with an edge at
/// r = 1 printed as 1 exactly (hri::RadiusHistogramLayout): no bin holds radii on both sides of 1.
std::string RadiusHistogramCsv(const hri::RobustnessResult& result, int bins);
/// Time series of the interaction test as CSV.
std::string InteractionCsv(const hri::InteractionResult& result);

/// The apps' number formatter: core::FormatNumber(value, digits) (%.{digits}g;
/// digits = 0: the shortest exact decimal), with every NaN printed "nan".
std::string Format(double value, int digits = 6);
/// A fraction in [0, 1] as a percentage: Format(100 · fraction, digits) + " %".
std::string Percent(double fraction, int digits = 5);

}  // namespace mjls::report
