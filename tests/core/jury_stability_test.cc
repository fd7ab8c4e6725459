// The Jury test of a row family (internal::JuryFamily4) must give the
// eigenvalue path's per-mode verdict (r_σ(A) ≤ R, R = 1 + tol) whenever it
// decides, including members within 1e-6…1e-10 of R and members with the
// SRPAR's structural eigenvalue at exactly 1, and must decide those away from
// R. Members within rounding of R show that the margin is what keeps it right.
#include "mjls/core/jury_stability.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "mjls/core/stability.h"

namespace mjls::core {
namespace {

// A family A(α) = [Â; α aᵀ]; with `integrator`, row 0 of Â is e₀ᵀ (an
// eigenvalue at exactly 1 for every α, as the SRPAR loops' integrator state).
struct Family {
  Eigen::Matrix4d top;
  Eigen::RowVector4d last;
  Eigen::Matrix4d At(double alpha) const {
    Eigen::Matrix4d A = top;
    A.row(3) = alpha * last;
    return A;
  }
};

Family RandomFamily(bool integrator, std::mt19937_64* rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Family f;
  for (int e = 0; e < 16; ++e) f.top(e) = g(*rng);
  for (int e = 0; e < 4; ++e) f.last(e) = g(*rng);
  f.top.row(3).setZero();
  // Well inside at α = 0 (apart from the integrator), so that α crosses R.
  f.top *= 0.4 / std::max(1e-3, SpectralRadius(f.top));
  if (integrator) f.top.row(0) << 1.0, 0.0, 0.0, 0.0;
  return f;
}

// α with r_σ(A(α)) = target (bisection from the inside at α = 0), or −1.
double Place(const Family& f, double target) {
  double lo = 0.0, hi = 1.0;
  if (!(SpectralRadius(f.At(lo)) < target)) return -1.0;
  for (int k = 0; k < 60 && SpectralRadius(f.At(hi)) < target; ++k) hi *= 2.0;
  if (!(SpectralRadius(f.At(hi)) > target)) return -1.0;
  for (int k = 0; k < 200 && lo < hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    (SpectralRadius(f.At(mid)) < target ? lo : hi) = mid;
  }
  return lo;
}

struct Counts {
  int tests = 0, decided = 0, disagree = 0, far = 0, far_decided = 0;
};

// Members of `families` random families at R·(1 + offset), each decided with
// `gamma` and compared with the eigenvalue verdict.
Counts Check(int families, const std::vector<double>& offsets, double gamma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double R = 1.0 + kStabilityTolerance;
  Counts c;
  for (int k = 0; k < families; ++k) {
    const Family f = RandomFamily(k % 2 == 1, &rng);
    internal::JuryFamily4 jury;
    jury.Prepare(f.top, R);
    for (double offset : offsets) {
      const double alpha = Place(f, R * (1.0 + offset));
      if (alpha < 0.0) continue;
      const Eigen::Matrix4d A = f.At(alpha);
      const double last[4] = {A(3, 0), A(3, 1), A(3, 2), A(3, 3)};
      const int decision = jury.Decide(last, gamma);
      const bool stable = SpectralRadius(A) < R;  // the Jury test places r_σ against R itself
      ++c.tests;
      const bool far = std::abs(offset) >= 1e-3;
      c.far += far;
      if (decision == internal::kJuryUndecided) continue;
      ++c.decided;
      c.far_decided += far;
      if ((decision == internal::kJuryStable) != stable) {
        ++c.disagree;
        if (gamma > 0.0)
          ADD_FAILURE() << "family " << k << " offset " << offset << ": Jury "
                        << (decision == internal::kJuryStable ? "stable" : "unstable") << ", eigenvalues "
                        << (stable ? "stable" : "unstable") << " (r = " << SpectralRadius(A) << ")";
      }
    }
  }
  return c;
}

TEST(JuryStabilityTest, AgreesWithEigenvaluesNearAndFarFromTheRadius) {
  std::vector<double> offsets = {-1e-6, 1e-6, -1e-7, 1e-7, -1e-8, 1e-8, -1e-10, 1e-10};
  for (double o : {-0.5, -0.3, -0.1, -1e-2, -1e-3, 1e-3, 1e-2, 0.1, 0.3, 0.5}) offsets.push_back(o);
  const Counts c = Check(400, offsets, internal::JuryFamily4::kGamma, 1);
  EXPECT_GT(c.tests, 5000);
  EXPECT_EQ(c.disagree, 0);
  // Away from R it decides every member; near it, almost all (1e-10 is far above rounding).
  EXPECT_EQ(c.far_decided, c.far);
  EXPECT_GT(c.decided, c.tests * 95 / 100);
}

// Within rounding of R the verdict is rounding's: without the margin (γ = 0)
// the Jury test disagrees with the eigenvalues on some members; with it, it
// refuses them (and never disagrees).
TEST(JuryStabilityTest, TheMarginRefusesMembersWithinRoundingOfTheRadius) {
  const std::vector<double> offsets = {-2e-15, -1e-15, -4e-16, 0.0, 4e-16, 1e-15, 2e-15};
  const Counts without = Check(300, offsets, 0.0, 2);
  EXPECT_GT(without.disagree, 0);
  const Counts with = Check(300, offsets, internal::JuryFamily4::kGamma, 2);
  EXPECT_EQ(with.disagree, 0);
  EXPECT_GT(with.tests, 1500);
}

// The last row of the companion matrix of Π(z − roots_k) (rows 0..2 shift).
void CompanionLastRow(const double* roots, double* last) {
  double poly[5] = {1.0, 0.0, 0.0, 0.0, 0.0};  // coefficients of z⁰…z⁴
  for (int k = 0; k < 4; ++k) {
    for (int d = 4; d >= 1; --d) poly[d] = poly[d - 1] - roots[k] * poly[d];
    poly[0] *= -roots[k];
  }
  for (int k = 0; k < 4; ++k) last[k] = -poly[k];
}

// Limit cases: a real root beyond −R (b₄ = p(−R) < 0), beyond R (b₀ < 0), all
// roots inside, a non-finite row.
TEST(JuryStabilityTest, CompanionMatricesWithKnownRoots) {
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A(0, 1) = A(1, 2) = A(2, 3) = 1.0;
  internal::JuryFamily4 jury;
  jury.Prepare(A, 1.0 + kStabilityTolerance);
  const double outside_left[4] = {-1.5, 0.1, 0.2, 0.3}, outside_right[4] = {1.01, 0.1, -0.2, 0.3},
               inside[4] = {-0.75, 0.05, 0.1, 0.999};
  double last[4];
  CompanionLastRow(outside_left, last);
  EXPECT_EQ(jury.Decide(last), internal::kJuryUnstable);
  CompanionLastRow(outside_right, last);
  EXPECT_EQ(jury.Decide(last), internal::kJuryUnstable);
  CompanionLastRow(inside, last);
  EXPECT_EQ(jury.Decide(last), internal::kJuryStable);
  last[2] = std::nan("");
  EXPECT_EQ(jury.Decide(last), internal::kJuryUndecided);
}

}  // namespace
}  // namespace mjls::core
