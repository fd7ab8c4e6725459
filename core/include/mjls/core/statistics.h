#pragma once

// Exact binomial confidence bounds, for statements such as "with confidence
// 1 − β, the probability that a sampled system fails is at most ε" (the
// scenario approach of Calafiore & Campi with a Clopper–Pearson bound).

namespace mjls::core {

/// P(X ≤ k) for X ~ Binomial(n, p), 0 ≤ k, 0 ≤ p ≤ 1, n ≥ 1 (k ≥ n gives 1): the regularized
/// incomplete beta I_{1−p}(n − k, k + 1), by its continued fraction (modified Lentz), with
/// relative error ≈ 1e-14 for n ≲ 1e4 and ≈ 1e-8 at n = 1e7 (the log-gamma prefactor).
/// Throws std::invalid_argument for k < 0, n < 1 or p outside [0, 1].
double BinomialCdf(long long k, long long n, double p);

/// The exact (Clopper–Pearson) one-sided upper confidence bound on a failure probability
/// from `failures` = k failures in `trials` = N independent trials, at confidence
/// 1 − β = `confidence`: the ε with P(Binomial(N, ε) ≤ k) = β, i.e. ε = Beta⁻¹(1 − β; k + 1, N − k);
/// ε = 1 when k = N; for k = 0, ε = 1 − β^{1/N}. Found by bisection on BinomialCdf to a
/// relative width of 1e-15 (the bound is rounded up: P(Bin(N, ε) ≤ k) ≤ β). Throws
/// std::invalid_argument unless 0 ≤ k ≤ N, 1 ≤ N and 0 < confidence < 1.
double ClopperPearsonUpper(long long failures, long long trials, double confidence);

}  // namespace mjls::core
