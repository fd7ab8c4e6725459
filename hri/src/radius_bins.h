#pragma once

// The radii histogram of a study without every radius
// (RobustnessOptions::histogram_bins): the bin of an MSS radius placed by the
// Lyapunov certificates of core::StabilityKernel at the bin edges.

#include <algorithm>
#include <vector>

#include "mjls/hri/robustness.h"

namespace mjls::hri::internal {

/// The bin edges as RadiusBin sees them: t_b (b = 1 … bins − 1, at index b − 1)
/// is the smallest double x with RadiusBin(x, layout) ≥ b (t_below = 1). RadiusBin is
/// monotone in x (every rounded operation is), so RadiusBin(x) ≥ b ⇔ x ≥ t_b.
std::vector<double> BinThresholds(const RadiusHistogram& layout);

/// The bin of the MSS radius of the loop prepared in `kernel`
/// (StabilityKernel::PrepareMeanSquareBounds), known to be in [first, last]:
/// the edges of `guess` first (the bin of a neighbouring test), then bisection.
/// −1 when an edge is within the certificates' margin of the radius (the
/// caller computes the radius): the bin returned is that of the radius
/// MeanSquareRadius would compute.
template <typename Kernel>
int MssBinByCertificates(Kernel* kernel, const std::vector<double>& thresholds, int first, int last, int guess) {
  // 1: radius ≥ t_b, 0: radius < t_b, −1: not proved either way.
  auto probe = [&](int b, bool expect_above) {
    const double t = thresholds[static_cast<std::size_t>(b - 1)];
    if (expect_above) {
      if (kernel->MeanSquareRadiusAtLeast(t)) return 1;
      return kernel->MeanSquareRadiusBelow(t) ? 0 : -1;
    }
    if (kernel->MeanSquareRadiusBelow(t)) return 0;
    return kernel->MeanSquareRadiusAtLeast(t) ? 1 : -1;
  };
  int lo = first, hi = last;
  auto narrow = [&](int b, bool expect_above) {  // false: not proved
    const int p = probe(b, expect_above);
    if (p < 0) return false;
    if (p == 1) lo = b;
    else hi = b - 1;
    return true;
  };
  guess = std::clamp(guess, lo, hi);
  if (guess > lo && !narrow(guess, true)) return -1;
  if (guess + 1 > lo && guess + 1 <= hi && !narrow(guess + 1, false)) return -1;
  while (lo < hi)
    if (!narrow((lo + hi + 1) / 2, false)) return -1;
  return lo;
}

}  // namespace mjls::hri::internal
