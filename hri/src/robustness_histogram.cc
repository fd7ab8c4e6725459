// The radii histogram of a study (hri::RadiusHistogram): its bins, and the
// histogram of kept per-test radii.

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mjls/hri/robustness.h"
#include "radius_bins.h"

namespace mjls::hri {

RadiusHistogram RadiusHistogramLayout(double min_radius, double max_radius, int bins) {
  RadiusHistogram h;
  h.bins = bins;
  const double low = std::min(min_radius, 1.0), high = std::max(max_radius, 1.0);
  double span = high - low;
  if (!(span > 0.0)) span = 1e-12;
  // With span / (bins − 1): ⌈a/w⌉ + ⌈b/w⌉ < a/w + b/w + 2 = bins + 1 for a + b = span, so the
  // bins under 1 and those over it fit in `bins`.
  h.width = span / std::max(1, bins - 1);
  h.below = bins < 2 ? (low < 1.0 ? 1 : 0)
                     : std::min(bins, static_cast<int>(std::ceil((1.0 - low) / h.width)));
  h.lo = 1.0 - h.below * h.width;
  h.hi = 1.0 + (bins - h.below) * h.width;
  return h;
}

int RadiusBin(double x, const RadiusHistogram& layout) {
  // Clamp before the conversion: a radius far outside the bins does not overflow int.
  const double b = layout.below + std::floor((x - 1.0) / layout.width);
  return static_cast<int>(std::max(0.0, std::min(static_cast<double>(layout.bins - 1), b)));
}

RadiusHistogram RadiusHistogramOf(const RobustnessResult& r, int bins) {
  if (bins < 1) throw std::invalid_argument("bins: expected an integer >= 1, got " + std::to_string(bins));
  if (r.histogram.bins == bins) return r.histogram;
  if (r.per_mode_radius.size() != static_cast<std::size_t>(r.tests) || r.mss_radius.size() != r.per_mode_radius.size())
    throw std::invalid_argument("RadiusHistogramOf: the study kept neither its radii nor a histogram of " +
                                std::to_string(bins) + " bins (RobustnessOptions::keep_radii, histogram_bins)");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto* v : {&r.per_mode_radius, &r.mss_radius})
    for (double x : *v)
      if (std::isfinite(x)) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
  if (!(lo <= hi)) {
    RadiusHistogram none;
    none.bins = bins;
    return none;
  }
  RadiusHistogram h = RadiusHistogramLayout(lo, hi, bins);
  h.per_mode.assign(static_cast<std::size_t>(bins), 0);
  h.mss.assign(static_cast<std::size_t>(bins), 0);
  for (double x : r.per_mode_radius)
    if (std::isfinite(x)) ++h.per_mode[RadiusBin(x, h)];
  for (double x : r.mss_radius)
    if (std::isfinite(x)) ++h.mss[RadiusBin(x, h)];
  return h;
}

namespace internal {

std::vector<double> BinThresholds(const RadiusHistogram& layout) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> t;
  for (int b = 1; b < layout.bins; ++b) {
    double x = 1.0 + (b - layout.below) * layout.width;
    while (RadiusBin(x, layout) < b) x = std::nextafter(x, kInf);
    while (RadiusBin(std::nextafter(x, -kInf), layout) >= b) x = std::nextafter(x, -kInf);
    t.push_back(x);
  }
  return t;
}

}  // namespace internal
}  // namespace mjls::hri
