// Spike repair: a Hampel filter on the residual of each sample against the line
// through its neighbours,
//   d_k = x_k − [(1 − s_k) x_{k−1} + s_k x_{k+1}],  s_k = (t_k − t_{k−1})/(t_{k+1} − t_{k−1}),
// for k = 1..n−2. For a smooth signal d is small (≈ −h² ẍ/2) and varies slowly;
// an isolated spike a at sample k gives d_k = a and −(1 − s_{k+1}) a, −s_{k−1} a
// (≈ −a/2) at its neighbours. Over the window W_k = {k − w..k + w} ∩ {1..n−2},
//   m_k = median_{W_k} d,   σ_k = 1.4826 · median_{W_k} |d − m_k|,
// and the deviation δ_k = d_k − m_k. Sample k is a spike when
// |δ_k| > threshold · σ_k and |δ_k| is the largest of its neighbours' (whose
// deviations the spike causes); it is then moved so that d_k = m_k: the line
// through its neighbours plus the local median curvature.
// The end samples 0 and n−1 have no d of their own: an outlying δ_1 comes from a
// spike at 1 (then δ_2 ≈ −(1 − s_2) δ_1) or at 0 (then δ_2 ≈ 0); the nearer
// explanation decides which sample is moved (likewise at the other end).

#include "spike_repair.h"

#include <algorithm>
#include <cmath>

#include "robust_statistics.h"

namespace mjls::identification::internal {
namespace {

// Line residuals d (entries 1..n−2; the ends stay 0) and their s.
void LineResiduals(const std::vector<double>& t, const std::vector<double>& x,
                   std::vector<double>* d, std::vector<double>* s) {
  const int n = static_cast<int>(x.size());
  d->assign(n, 0.0);
  s->assign(n, 0.0);
  for (int k = 1; k + 1 < n; ++k) {
    (*s)[k] = (t[k] - t[k - 1]) / (t[k + 1] - t[k - 1]);
    (*d)[k] = x[k] - (x[k - 1] + (*s)[k] * (x[k + 1] - x[k - 1]));
  }
}

// δ_k and σ_k (entries 1..n−2) over windows of ±half_window, σ at least `floor`.
void LocalDeviations(const std::vector<double>& d, int half_window, double floor,
                     std::vector<double>* deviation, std::vector<double>* sigma) {
  const int n = static_cast<int>(d.size());
  deviation->assign(n, 0.0);
  sigma->assign(n, 0.0);
  std::vector<double> window;
  int last_lo = -1, last_hi = -1;
  double median = 0.0, scale = 0.0;
  for (int k = 1; k + 1 < n; ++k) {
    const int lo = std::max(1, k - half_window), hi = std::min(n - 2, k + half_window);
    if (lo != last_lo || hi != last_hi) {  // windows repeat once they cover the segment
      window.assign(d.begin() + lo, d.begin() + hi + 1);
      median = Median(window);
      for (double& v : window) v = std::abs(v - median);
      scale = std::max(kMadToSigma * Median(window), floor);
      last_lo = lo;
      last_hi = hi;
    }
    (*deviation)[k] = d[k] - median;
    (*sigma)[k] = scale;
  }
}

}  // namespace

int RepairSpikes(const std::vector<double>& t, std::vector<double>* x, double threshold,
                 int half_window) {
  const int n = static_cast<int>(x->size());
  if (threshold <= 0.0 || n < 5) return 0;
  const std::vector<double>& v = *x;
  std::vector<double> d, s, dev, sigma;
  LineResiduals(t, v, &d, &s);
  double magnitude = 0.0;
  for (double a : v) magnitude = std::max(magnitude, std::abs(a));
  // Beyond n the window is the whole segment (and k + half_window cannot overflow).
  LocalDeviations(d, std::min(half_window, n), 1e-12 * (1.0 + magnitude), &dev, &sigma);
  auto outlying = [&](int k) { return std::abs(dev[k]) > threshold * sigma[k]; };
  std::vector<double> repaired = v;
  int count = 0;
  for (int k = 2; k + 2 < n; ++k) {
    if (outlying(k) && std::abs(dev[k]) >= std::abs(dev[k - 1]) &&
        std::abs(dev[k]) >= std::abs(dev[k + 1])) {
      repaired[k] = v[k] - dev[k];
      ++count;
    }
  }
  // First samples: a spike at 1 predicts δ_2 = ∂d_2/∂x_1 δ_1 = −(1 − s_2) δ_1.
  if (outlying(1) && std::abs(dev[1]) >= std::abs(dev[2])) {
    if (std::abs(dev[2] + (1.0 - s[2]) * dev[1]) < std::abs(dev[2])) {
      repaired[1] = v[1] - dev[1];
    } else {  // at 0: ∂d_1/∂x_0 = −(1 − s_1)
      repaired[0] = v[0] + dev[1] / (1.0 - s[1]);
    }
    ++count;
  }
  // Last samples: a spike at n−2 predicts δ_{n−3} = −s_{n−3} δ_{n−2}.
  const int e = n - 2;
  if (outlying(e) && std::abs(dev[e]) >= std::abs(dev[e - 1])) {
    if (std::abs(dev[e - 1] + s[e - 1] * dev[e]) < std::abs(dev[e - 1])) {
      repaired[e] = v[e] - dev[e];
    } else {  // at n−1: ∂d_{n−2}/∂x_{n−1} = −s_{n−2}
      repaired[e + 1] = v[e + 1] + dev[e] / s[e];
    }
    ++count;
  }
  *x = repaired;
  return count;
}

}  // namespace mjls::identification::internal
