#pragma once

// The style every figure of `mjls reproduce` shares (figures.h): terminal and
// fonts, colour-blind-safe colours, gnuplot quoting, and the one colour scale of
// spectral radii, shared by every heatmap of a report.

#include <string>
#include <vector>

#include "mjls/report/figures.h"

namespace mjls::report {

// Colour-blind-safe colours: Okabe & Ito (2008) for lines and points.
inline constexpr const char* kBlue = "#0072b2";
inline constexpr const char* kVermillion = "#d55e00";
inline constexpr const char* kGreen = "#009e73";
inline constexpr const char* kBlack = "#000000";
/// Cells a radius cannot decide (|r − 1| within the marginal band): drawn over the data.
inline constexpr const char* kMaskGrey = "#9e9e9e";
/// viridis (sequential) for fractions.
inline constexpr const char* kSequential =
    "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')\n";

/// A gnuplot double-quoted string: backslash, quote and newline escaped.
std::string Quote(const std::string& text);

/// The opening lines of every script: terminal (width × height px; pdf at 185 px per inch),
/// output beside the script, UTF-8 text, CSV input and the helpers max, min, finite.
std::string Preamble(const std::string& name, FigureFormat format, int width, int height);

/// A y (or x) range [lo, hi] (gnuplot variables lo, hi) that includes 1 and is at least 0.002
/// wide, so that nearly equal radii do not give an axis of repeated tick labels.
std::string RangeAroundOne(const std::string& axis);

/// The r = 1 reference: a dashed black key entry (the line itself is an arrow drawn in front).
inline constexpr const char* kOneKey = "NaN with lines dt 2 lw 2 lc 'black' title 'r = 1'";

/// The colour scale of radii on the |λ| scale (per-mode max_i r_σ(A_i), mean-square √r_σ(𝒯)),
/// one for every heatmap of a report: diverging (ColorBrewer RdBu: blue below 1, white at 1,
/// red above), on the signed log s(r) = sgn(r − 1)·log10(1 + |r − 1|/delta), which compresses
/// the range far from 1 and stretches it near 1 (r = 1.015 and r = 0.98 get distinct colours at
/// any range), symmetric about 1 up to `limit` = the largest |s| over the report's radii.
/// Radii with |r − 1| ≤ band are masked (grey): a structural or undecided radius has no colour.
struct RadiusColourScale {
  double delta = 1e-3;
  double limit = 1.0;  ///< > 0
  double band = 1e-6;
};

/// s(r) as the scripts compute it (the test of a scale's limit).
double SignedLogRadius(double r, double delta);
/// The scale for these radii (finite ones; |λ| scale): limit = max |s(r)|, at least s(1 ± 10·delta).
RadiusColourScale RadiusScaleFor(const std::vector<double>& radii, double band);

/// The gnuplot lines of `scale`: the variables rdelta, rlimit, rband, the functions rs(r) and
/// masked(r), the palette, cbrange [−rlimit : rlimit] and colour-bar tics labelled in r. Every
/// heatmap of a report starts its radius panels with the same text.
std::string RadiusScaleGnuplot(const RadiusColourScale& scale);

}  // namespace mjls::report
