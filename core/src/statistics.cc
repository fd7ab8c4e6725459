#include "mjls/core/statistics.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mjls::core {
namespace {

// The continued fraction of I_x(a, b) (Numerical Recipes' betacf, modified Lentz):
// I_x(a, b) = x^a (1 − x)^b / (a B(a, b)) · 1/(1 + d₁/(1 + d₂/(1 + …))), converging fast
// for x < (a + 1)/(a + b + 2); O(√max(a, b)) terms for large a, b.
double BetaContinuedFraction(double a, double b, double x) {
  constexpr int kMaxTerms = 1000000;
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-16;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxTerms; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kEps) return h;
  }
  return h;  // not reached for a, b ≤ 1e7 (about 1e4 terms)
}

// I_x(a, b), a, b > 0, 0 ≤ x ≤ 1.
double RegularizedBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

}  // namespace

double BinomialCdf(long long k, long long n, double p) {
  if (k < 0 || n < 1 || !(p >= 0.0 && p <= 1.0))
    throw std::invalid_argument("BinomialCdf: expected k >= 0, n >= 1 and p in [0, 1], got k = " +
                                std::to_string(k) + ", n = " + std::to_string(n) + ", p = " + std::to_string(p));
  if (k >= n) return 1.0;
  // P(X ≤ k) = I_{1−p}(n − k, k + 1).
  return RegularizedBeta(static_cast<double>(n - k), static_cast<double>(k + 1), 1.0 - p);
}

double ClopperPearsonUpper(long long failures, long long trials, double confidence) {
  if (trials < 1) throw std::invalid_argument("plants: expected an integer >= 1, got " + std::to_string(trials));
  if (failures < 0 || failures > trials)
    throw std::invalid_argument("failures: expected 0.." + std::to_string(trials) + ", got " +
                                std::to_string(failures));
  if (!(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("confidence: expected a number in (0, 1), got " + std::to_string(confidence));
  if (failures == trials) return 1.0;
  const double beta = 1.0 - confidence;
  // The CDF decreases in p from 1 (p = 0) to 0 (p = 1): keep CDF(lo) > β ≥ CDF(hi).
  double lo = 0.0, hi = 1.0;
  for (int step = 0; step < 2000 && hi - lo > 1e-15 * hi; ++step) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (BinomialCdf(failures, trials, mid) > beta)
      lo = mid;
    else
      hi = mid;
  }
  return hi;
}

}  // namespace mjls::core
