#include "mjls/identification/transition_estimate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mjls::identification {
namespace {

constexpr double kZ95 = 1.959963984540054;  // the standard normal's 97.5 % quantile

// The Wilson score interval of a binomial proportion k / n (Wilson 1927; Agresti & Coull 1998).
void Wilson(double k, double n, double* lo, double* hi) {
  if (n <= 0) {
    *lo = 0.0;
    *hi = 1.0;
    return;
  }
  const double p = k / n, z2 = kZ95 * kZ95;
  const double center = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = kZ95 / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  *lo = std::max(0.0, center - half);
  *hi = std::min(1.0, center + half);
}

double MedianStep(const std::vector<ExperimentLog>& logs) {
  std::vector<double> steps;
  for (const auto& log : logs)
    for (std::size_t k = 1; k < log.size(); ++k) steps.push_back(log.t[k] - log.t[k - 1]);
  if (steps.empty()) throw std::invalid_argument("transition: the logs hold no pair of consecutive samples");
  auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), mid, steps.end());
  return *mid;
}

}  // namespace

TransitionEstimate EstimateTransition(const std::vector<ExperimentLog>& logs, int num_modes, double gap_factor) {
  if (num_modes < 1) throw std::invalid_argument("num_modes: expected >= 1");
  TransitionEstimate e;
  e.sample_time = MedianStep(logs);
  const Eigen::Index s = num_modes;
  e.counts = Eigen::MatrixXd::Zero(s, s);
  for (const auto& log : logs) {
    for (std::size_t k = 0; k < log.size(); ++k) {
      if (log.mode[k] < 1 || log.mode[k] > num_modes)
        throw std::invalid_argument(log.source + ": label " + std::to_string(log.mode[k]) + " outside 1.." +
                                    std::to_string(num_modes));
      if (k == 0 || log.t[k] - log.t[k - 1] > gap_factor * e.sample_time) continue;
      e.counts(log.mode[k - 1] - 1, log.mode[k] - 1) += 1.0;
    }
  }
  return TransitionFromCounts(e.counts, e.sample_time);
}

TransitionEstimate TransitionFromCounts(const Eigen::MatrixXd& counts, double sample_time) {
  TransitionEstimate e;
  e.sample_time = sample_time;
  e.counts = counts;
  const Eigen::Index s = counts.rows();
  e.P = Eigen::MatrixXd::Identity(s, s);
  e.lower = Eigen::MatrixXd::Zero(s, s);
  e.upper = Eigen::MatrixXd::Ones(s, s);
  e.mean_dwell.resize(s);
  e.mean_dwell_lower.resize(s);
  e.mean_dwell_upper.resize(s);
  const double inf = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < s; ++i) {
    const double n = e.counts.row(i).sum();
    if (n > 0) e.P.row(i) = e.counts.row(i) / n;
    for (Eigen::Index j = 0; j < s; ++j) Wilson(e.counts(i, j), n, &e.lower(i, j), &e.upper(i, j));
    // Leaving mode i: 1 − p_ii, and its interval from that of p_ii.
    const double leave = 1.0 - e.P(i, i), leave_hi = 1.0 - e.lower(i, i), leave_lo = 1.0 - e.upper(i, i);
    e.mean_dwell(i) = leave > 0 ? e.sample_time / leave : inf;
    e.mean_dwell_lower(i) = leave_hi > 0 ? e.sample_time / leave_hi : inf;
    e.mean_dwell_upper(i) = leave_lo > 0 ? e.sample_time / leave_lo : inf;
  }
  return e;
}

}  // namespace mjls::identification
