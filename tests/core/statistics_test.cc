#include "mjls/core/statistics.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace mjls::core {
namespace {

constexpr double kRelative = 1e-12;       // small N: the continued fraction is exact to rounding
constexpr double kRelativeLarge = 1e-7;   // N = 1e6..1e7: the log-gamma prefactor's rounding

// P(X ≤ k) by direct summation in long double (an independent method: products of the
// binomial terms, no gamma functions, no continued fraction); fine for N ≤ a few hundred.
double DirectCdf(long long k, long long n, double p) {
  long double term = std::pow(1.0L - p, static_cast<long double>(n)), sum = term;
  for (long long j = 1; j <= k; ++j) {
    term *= static_cast<long double>(n - j + 1) / j * (p / (1.0L - p));
    sum += term;
  }
  return static_cast<double>(sum);
}

TEST(BinomialCdf, EqualsDirectSummation) {
  for (long long n : {1, 2, 10, 57, 300})
    for (long long k = 0; k < n; k += 1 + n / 9)
      for (double p : {1e-6, 0.01, 0.2, 0.5, 0.77, 0.999})
        EXPECT_NEAR(BinomialCdf(k, n, p), DirectCdf(k, n, p), 1e-13) << "k = " << k << ", n = " << n << ", p = " << p;
  EXPECT_EQ(BinomialCdf(5, 5, 0.3), 1.0);
  EXPECT_EQ(BinomialCdf(0, 5, 0.0), 1.0);
  EXPECT_EQ(BinomialCdf(2, 5, 1.0), 0.0);
}

TEST(ClopperPearsonUpper, ClosedFormWithoutFailures) {
  // k = 0: (1 − ε)^N = β, ε = 1 − β^{1/N}.
  for (long long n : {1LL, 10LL, 1000LL, 123457LL, 10000000LL})
    for (double confidence : {0.9, 0.95, 0.99, 0.999}) {
      const double exact = -std::expm1(std::log(1.0 - confidence) / static_cast<double>(n));
      EXPECT_NEAR(ClopperPearsonUpper(0, n, confidence), exact, (n > 100000 ? kRelativeLarge : kRelative) * exact)
          << "N = " << n << ", confidence " << confidence;
    }
}

TEST(ClopperPearsonUpper, PublishedAndHighPrecisionValues) {
  // qbeta(conf, k + 1, N − k), i.e. R's binom.test(k, N, alternative = "less",
  // conf.level = conf)$conf.int[2]; the values computed with mpmath 1.3.0 at 60 digits
  // (exact binomial sums, 200 bisection steps). (1, 10, 0.95) → 0.3942 is also the
  // textbook example of the exact one-sided interval.
  struct Case {
    long long k, n;
    double confidence, bound;
  };
  const Case cases[] = {
      {0, 10, 0.95, 0.25886555089305228},       {1, 10, 0.95, 0.39416330243650478},
      {3, 100, 0.99, 0.096971045265344468},     {10, 1000, 0.99, 0.020042605900878931},
      {7, 50, 0.9, 0.22419222369365137},        {49, 50, 0.99, 0.99979901348342662},
      {0, 10000000, 0.99, 4.605169125608632e-7}, {5, 10000000, 0.99, 1.3108478338272481e-6},
      {1000, 1000000, 0.99, 0.0010760286702328622},
  };
  for (const Case& c : cases) {
    const double tolerance = (c.n >= 1000000 ? kRelativeLarge : 1e-10) * c.bound;
    EXPECT_NEAR(ClopperPearsonUpper(c.k, c.n, c.confidence), c.bound, tolerance)
        << "k = " << c.k << ", N = " << c.n << ", confidence " << c.confidence;
  }
}

TEST(ClopperPearsonUpper, ResidualAndRoundedUp) {
  // Plugged back: P(Bin(N, ε) ≤ k) = β, and ε is on the safe side (≤ β, just).
  for (long long n : {20, 200})
    for (long long k = 0; k < n; k += 7) {
      const double eps = ClopperPearsonUpper(k, n, 0.99);
      const double cdf = DirectCdf(k, n, eps);
      EXPECT_LE(cdf, 0.01 * (1 + 1e-12)) << "k = " << k << ", N = " << n;
      EXPECT_NEAR(cdf, 0.01, 1e-11) << "k = " << k << ", N = " << n;
      EXPECT_GT(eps, static_cast<double>(k) / n);  // above the point estimate
    }
}

TEST(ClopperPearsonUpper, AllFailedAndBadInput) {
  EXPECT_EQ(ClopperPearsonUpper(10, 10, 0.99), 1.0);
  EXPECT_THROW((void)ClopperPearsonUpper(-1, 10, 0.99), std::invalid_argument);
  EXPECT_THROW((void)ClopperPearsonUpper(11, 10, 0.99), std::invalid_argument);
  EXPECT_THROW((void)ClopperPearsonUpper(0, 0, 0.99), std::invalid_argument);
  EXPECT_THROW((void)ClopperPearsonUpper(0, 10, 1.0), std::invalid_argument);
  EXPECT_THROW((void)ClopperPearsonUpper(0, 10, 0.0), std::invalid_argument);
  EXPECT_THROW((void)ClopperPearsonUpper(0, 10, std::nan("")), std::invalid_argument);
  EXPECT_THROW((void)BinomialCdf(0, 10, 1.5), std::invalid_argument);
}

}  // namespace
}  // namespace mjls::core
