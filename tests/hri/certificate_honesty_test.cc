// The certificate's bound is honest (slow, Monte Carlo): on a region reaching into
// instability (about a third of the plants fail), the failure rate measured on M = 1e5 fresh
// plants (another seed, so another stream) stays below one certificate's bound, and over
// R = 200 small certificates at confidence 0.9 the bound falls below the measured rate no
// more often than Binomial(200, 0.1) allows (its 0.999 quantile). A bound that is too small,
// e.g. the point estimate k/N, fails the second check about half of the time.

#include <algorithm>

#include <gtest/gtest.h>

#include "mjls/core/statistics.h"
#include "certificate_fixtures.h"

namespace mjls::hri {
namespace {

constexpr int kFreshPlants = 100000;
constexpr int kCertificates = 200;
constexpr int kSmallPlants = 50;

TEST(CertificateHonesty, MeasuredFailureRateWithinTheBound) {
  const RobustnessProblem problem = test::Problem();
  CertifyOptions fresh = test::RegionReachingInstability(kFreshPlants, 987654321);
  fresh.study.threads = 2;
  const CertifyResult reference = Certify(problem, fresh);
  const double rate = static_cast<double>(reference.failures) / kFreshPlants;
  // Neither 0 nor 1: the region discriminates.
  ASSERT_GT(rate, 0.05);
  ASSERT_LT(rate, 0.95);

  CertifyOptions one = test::RegionReachingInstability(1000, 7);
  one.study.threads = 2;
  const CertifyResult certificate = Certify(problem, one);
  EXPECT_LE(rate, certificate.violation_bound)
      << certificate.failures << " of 1000 failed; measured rate " << rate << " on " << kFreshPlants;

  // Coverage: the bound at confidence 0.9 is below the true rate with probability ≤ 0.1.
  int below = 0;
  for (int r = 0; r < kCertificates; ++r) {
    CertifyOptions small = test::RegionReachingInstability(kSmallPlants, 1000 + static_cast<std::uint64_t>(r));
    small.confidence = 0.9;
    small.study.threads = 2;
    below += Certify(problem, small).violation_bound < rate;
  }
  int allowed = 0;
  while (core::BinomialCdf(allowed, kCertificates, 0.1) < 0.999) ++allowed;
  EXPECT_LE(below, allowed) << "bounds below the measured rate " << rate << ": " << below << " of " << kCertificates;
  std::printf("measured rate %.5f (%lld of %d); bound of 1000 plants %.5f (%lld failures); "
              "%d of %d bounds at 0.9 below the rate (allowed %d)\n",
              rate, reference.failures, kFreshPlants, certificate.violation_bound, certificate.failures, below,
              kCertificates, allowed);
}

}  // namespace
}  // namespace mjls::hri
