#pragma once

// Robust location and scale, private to the library.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace mjls::identification::internal {

/// σ = kMadToSigma · MAD for normally distributed data (1/Φ⁻¹(3/4)).
constexpr double kMadToSigma = 1.482602218505602;

/// The median (the mean of the two middle values for an even count); 0 when empty.
inline double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + mid));
  }
  return m;
}

}  // namespace mjls::identification::internal
