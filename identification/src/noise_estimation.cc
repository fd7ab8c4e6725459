#include "noise_estimation.h"

#include <algorithm>
#include <cmath>

#include "load_model.h"
#include "robust_statistics.h"

namespace mjls::identification::internal {

double NoiseLevel(const std::vector<double>& e) {
  if (e.empty()) return 0.0;
  const double med = Median(e);
  std::vector<double> dev(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) dev[k] = std::abs(e[k] - med);
  const double mad = kMadToSigma * Median(dev);
  double sum = 0.0;
  std::size_t count = 0;
  for (double v : e) {
    if (mad == 0.0 || std::abs(v) <= 4.0 * mad) {
      sum += v * v;
      ++count;
    }
  }
  return count > 0 ? std::sqrt(sum / count) : mad;
}

Residuals ComputeResiduals(const std::vector<SegmentData>& data, const hri::RobotParameters& robot,
                           const hri::HumanParameters& human,
                           const std::vector<std::array<double, 2>>& x0, int substeps) {
  Residuals r;
  double sum = 0.0, sum_sq = 0.0;
  const double J = robot.J_plat + human.J_h, C = robot.C_plat + human.C_h, K = human.K_h;
  for (std::size_t s = 0; s < data.size(); ++s) {
    const SegmentData& d = data[s];
    const int n = static_cast<int>(d.t.size());
    double p = x0[s][0], w = x0[s][1];
    for (int k = 0; k < n; ++k) {
      if (k > 0) Advance(J, C, K, Interval(d.t, d.u, d.slope, k - 1), substeps, &p, &w);
      r.phi.push_back(p - d.phi[k]);
      r.phi_sum_sq += (p - d.phi[k]) * (p - d.phi[k]);
      if (d.has_omega) r.omega.push_back(w - d.omega[k]);
      sum += d.phi[k];
      sum_sq += d.phi[k] * d.phi[k];
      ++r.count;
    }
  }
  if (r.count > 0) {
    const double mean = sum / r.count;
    r.phi_measured_var = std::max(0.0, sum_sq / r.count - mean * mean);
  }
  return r;
}

}  // namespace mjls::identification::internal
