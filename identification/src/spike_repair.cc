#include "spike_repair.h"

#include <algorithm>
#include <cmath>

#include "robust_statistics.h"

namespace mjls::identification::internal {

// Spike repair (a Hampel filter on the local second difference): the residual
// of each sample against the line through its neighbours,
//   d_k = x_k − [x_{k−1} + (x_{k+1} − x_{k−1}) (t_k − t_{k−1})/(t_{k+1} − t_{k−1})],
// is small for a smooth signal (≈ h² ẍ/2) and equals the spike for an isolated
// outlier (its neighbours get −spike/2). A sample whose |d_k| exceeds `threshold`
// robust σ of d (1.4826·MAD over the segment) and is the largest of its three
// neighbours is replaced by that line. End samples use a doubled threshold.
int RepairSpikes(const std::vector<double>& t, std::vector<double>* x, double threshold,
                 int half_window) {
  (void)half_window;
  const int n = static_cast<int>(x->size());
  if (threshold <= 0.0 || n < 5) return 0;
  const std::vector<double>& v = *x;
  std::vector<double> d(n, 0.0);
  for (int k = 1; k + 1 < n; ++k) {
    const double s = (t[k] - t[k - 1]) / (t[k + 1] - t[k - 1]);
    d[k] = v[k] - (v[k - 1] + s * (v[k + 1] - v[k - 1]));
  }
  std::vector<double> abs_d(d.begin() + 1, d.end() - 1);
  for (double& a : abs_d) a = std::abs(a);
  double scale = 0.0;
  for (double a : v) scale = std::max(scale, std::abs(a));
  const double sigma = std::max(kMadToSigma * Median(abs_d), 1e-12 * (1.0 + scale));
  std::vector<double> repaired = v;
  int count = 0;
  for (int k = 1; k + 1 < n; ++k) {
    const double a = std::abs(d[k]);
    if (a > threshold * sigma && a >= std::abs(d[k - 1]) && a >= std::abs(d[k + 1])) {
      repaired[k] = v[k] - d[k];
      ++count;
    }
  }
  // End samples: against the line extrapolated from the next two.
  auto extrapolate = [&](int k, int a, int b) {
    return v[a] + (v[b] - v[a]) * (t[k] - t[a]) / (t[b] - t[a]);
  };
  const double e0 = v[0] - extrapolate(0, 1, 2);
  if (std::abs(e0) > 2.0 * threshold * sigma && std::abs(e0) > 2.0 * std::abs(d[1])) {
    repaired[0] = v[0] - e0;
    ++count;
  }
  const double e1 = v[n - 1] - extrapolate(n - 1, n - 2, n - 3);
  if (std::abs(e1) > 2.0 * threshold * sigma && std::abs(e1) > 2.0 * std::abs(d[n - 2])) {
    repaired[n - 1] = v[n - 1] - e1;
    ++count;
  }
  *x = repaired;
  return count;
}

}  // namespace mjls::identification::internal
