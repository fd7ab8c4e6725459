// The radii histogram of a study (hri::RadiusHistogram): its bins, and the
// histogram of kept per-test radii.

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mjls/hri/robustness.h"
#include "radius_bins.h"

namespace mjls::hri {

int RadiusBin(double x, double lo, double hi, int bins) {
  return std::max(0, std::min(bins - 1, static_cast<int>((x - lo) / (hi - lo) * bins)));
}

RadiusHistogram RadiusHistogramOf(const RobustnessResult& r, int bins) {
  if (bins < 1) throw std::invalid_argument("bins: expected an integer >= 1, got " + std::to_string(bins));
  if (r.histogram.bins == bins) return r.histogram;
  if (r.per_mode_radius.size() != static_cast<std::size_t>(r.tests) || r.mss_radius.size() != r.per_mode_radius.size())
    throw std::invalid_argument("RadiusHistogramOf: the study kept neither its radii nor a histogram of " +
                                std::to_string(bins) + " bins (RobustnessOptions::keep_radii, histogram_bins)");
  RadiusHistogram h;
  h.bins = bins;
  h.lo = std::numeric_limits<double>::infinity();
  h.hi = -h.lo;
  for (const auto* v : {&r.per_mode_radius, &r.mss_radius})
    for (double x : *v)
      if (std::isfinite(x)) {
        h.lo = std::min(h.lo, x);
        h.hi = std::max(h.hi, x);
      }
  if (!(h.lo <= h.hi)) return h;
  if (h.hi == h.lo) h.hi = h.lo + 1e-12;
  h.per_mode.assign(static_cast<std::size_t>(bins), 0);
  h.mss.assign(static_cast<std::size_t>(bins), 0);
  for (double x : r.per_mode_radius)
    if (std::isfinite(x)) ++h.per_mode[RadiusBin(x, h.lo, h.hi, bins)];
  for (double x : r.mss_radius)
    if (std::isfinite(x)) ++h.mss[RadiusBin(x, h.lo, h.hi, bins)];
  return h;
}

namespace internal {

std::vector<double> BinThresholds(double lo, double hi, int bins) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> t;
  for (int b = 1; b < bins; ++b) {
    double x = lo + (hi - lo) * b / bins;
    while (RadiusBin(x, lo, hi, bins) < b) x = std::nextafter(x, kInf);
    while (RadiusBin(std::nextafter(x, -kInf), lo, hi, bins) >= b) x = std::nextafter(x, -kInf);
    t.push_back(x);
  }
  return t;
}

}  // namespace internal
}  // namespace mjls::hri
