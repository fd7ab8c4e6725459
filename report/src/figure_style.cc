#include "mjls/report/figure_style.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mjls/report/report.h"

namespace mjls::report {

std::string Quote(const std::string& text) {
  std::string q = "\"";
  for (char c : text)
    q += c == '\n' ? std::string("\\n") : c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

std::string Preamble(const std::string& name, FigureFormat format, int width, int height) {
  std::ostringstream g;
  g << "# " << name << "." << ToString(format) << " — run from this folder: gnuplot " << name
    << ".gp (reads ../data/*.csv)\n";
  switch (format) {
    case FigureFormat::kPng:
      g << "set terminal pngcairo size " << width << "," << height << " enhanced font 'DejaVu Sans,10'\n";
      break;
    case FigureFormat::kSvg:
      g << "set terminal svg size " << width << "," << height
        << " dynamic enhanced font 'DejaVu Sans,10' background rgb 'white'\n";
      break;
    case FigureFormat::kPdf:  // the same layout at 185 px per inch: 1200 px = 6.5 in, a paper's text width
      g << "set terminal pdfcairo size " << Format(width / 185.0, 3) << "in," << Format(height / 185.0, 3)
        << "in enhanced font 'DejaVu Sans,7'\n";
      break;
  }
  g << "set output " << Quote(name + "." + ToString(format)) << "\n"
    << "set encoding utf8\nset datafile separator ','\n"
    << "max(a, b) = a > b ? a : b\nmin(a, b) = a < b ? a : b\n"
    << "finite(x) = abs(x) < 1e300 ? x : NaN  # inf and nan are not plotted\n";
  return g.str();
}

std::string RangeAroundOne(const std::string& axis) {
  return "lo = min(lo, 1); hi = max(hi, 1)\n"
         "if (hi - lo < 0.002) { mid = (hi + lo) / 2; lo = mid - 0.001; hi = mid + 0.001 }\n"
         "pad = 0.05 * (hi - lo)\n"
         "set " + axis + "range [lo - pad : hi + pad]\n";
}

double SignedLogRadius(double r, double delta) {
  const double d = r - 1.0;
  return (d < 0.0 ? -1.0 : 1.0) * std::log10(1.0 + std::abs(d) / delta);
}

RadiusColourScale RadiusScaleFor(const std::vector<double>& radii, double band) {
  RadiusColourScale scale;
  scale.band = band;
  scale.limit = SignedLogRadius(1.0 + 10.0 * scale.delta, scale.delta);
  for (double r : radii)
    if (std::isfinite(r)) scale.limit = std::max(scale.limit, std::abs(SignedLogRadius(r, scale.delta)));
  return scale;
}

std::string RadiusScaleGnuplot(const RadiusColourScale& scale) {
  std::ostringstream g;
  // Full precision: the scripts of one report carry the same numbers, byte for byte.
  g << "# The report's one radius colour scale (every heatmap of this report has these lines):\n"
    << "# signed log of |r − 1|, centred on r = 1 (white), symmetric, blue below 1 and red above.\n"
    << "rdelta = " << Format(scale.delta, 17) << "; rlimit = " << Format(scale.limit, 17)
    << "; rband = " << Format(scale.band, 17) << "\n"
    << "rs(r) = (r < 1 ? -1 : 1) * log10(1 + abs(r - 1) / rdelta)\n"
    << "masked(r) = abs(r - 1) <= rband ? 1 : NaN  # marginal or undecided: no colour\n"
    << "set palette defined (-1 '#2166ac', -0.5 '#67a9cf', 0 '#f7f7f7', 0.5 '#ef8a62', 1 '#b2182b')\n"
    << "set cbrange [-rlimit : rlimit]\n";
  // Tics labelled in r where they fit the range.
  const double candidates[] = {0.0, 0.5, 0.9, 0.99, 1.0, 1.01, 1.1, 1.5, 2.0, 3.0, 5.0, 10.0, 100.0};
  g << "set cbtics (";
  bool first = true;
  for (double r : candidates) {
    const double s = SignedLogRadius(r, scale.delta);
    if (std::abs(s) > scale.limit * (1 + 1e-12)) continue;
    g << (first ? "" : ", ") << Quote(Format(r)) << " " << (r == 1.0 ? "0" : Format(s, 17));
    first = false;
  }
  g << ")\n";
  return g.str();
}

}  // namespace mjls::report
