#pragma once

// The per-mode verdict r_σ(A) < R or r_σ(A) > R of a family of 4×4 matrices
// A = [Â; ℓᵀ] that share their first three rows Â (the loops of one SRPAR plant
// over its impedance grid), from the characteristic polynomial, without
// eigenvalues. Expanding det(zI − A) along its last row,
//   p(z) = z·C₃₃(z) − Σ_k ℓ_k C₃ₖ(z),
// with the cofactors C₃ₖ of rows 0..2 of zI − A (fixed for the family), so the
// coefficients of p are affine in ℓ. The bilinear map z = R(1 + w)/(1 − w)
// takes |z| < R to Re w < 0: q(w) = (1 − w)⁴ p(R(1 + w)/(1 − w)) = Σ b_m w^m,
// again affine in ℓ (b₀ = p(R), b₄ = p(−R)), precomputed once per family.
// With b₄ > 0 (Liénard–Chipart, the Jury test in Hurwitz form):
// - every root of p has |z| < R iff b₀…b₃ > 0 and Δ₃ = b₃b₂b₁ − b₄b₁² − b₃²b₀ > 0;
// - some root has |z| > R if some b_m < 0 (a product of factors of roots in
//   Re w ≤ 0 has coefficients ≥ 0) or Δ₃ < 0 (Orlando: Δ₃ = b₄³ Π_{i<j}(w_i + w_j),
//   ≥ 0 when every Re w_i ≤ 0);
// and b₄ = p(−R) < 0 means a real root below −R. Each inequality is used only
// when it holds for every polynomial within the rigorous rounding bound of the
// computed b (γ times the same sums in absolute values: precomputation and
// evaluation together take fewer than 40 roundings, so 40u ≈ 4.4e-15 < γ),
// and of Δ₃ (the perturbation of each product by the bounds of its factors,
// plus its own rounding); otherwise the caller decides.

#include <cmath>

#include <Eigen/Dense>

namespace mjls::core::internal {

enum { kJuryStable = 0, kJuryUnstable = 1, kJuryUndecided = 2 };

class JuryFamily4 {
 public:
  /// The relative rounding bound of b (see above).
  static constexpr double kGamma = 1e-14;

  /// Precomputes b = β + Gℓ from the first three rows of `A` and the radius R > 0.
  void Prepare(const Eigen::Matrix4d& A, double R) {
    // Linear entries of rows 0..2 of zI − A: {constant, z coefficient}, and in absolute values.
    double cofactor[4][4], cofactor_abs[4][4];  // C₃ₖ(z), coefficients of z⁰…z³
    for (int k = 0; k < 4; ++k) {
      int cols[3];
      for (int c = 0, j = 0; c < 4; ++c)
        if (c != k) cols[j++] = c;
      double det[4] = {}, det_abs[4] = {};
      // Sarrus over the 3×3 minor (rows 0..2, columns ≠ k).
      static constexpr int kPerm[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}, {0, 2, 1}, {1, 0, 2}};
      for (int s = 0; s < 6; ++s) {
        double prod[4] = {1.0, 0.0, 0.0, 0.0}, prod_abs[4] = {1.0, 0.0, 0.0, 0.0};
        for (int r = 0; r < 3; ++r) {
          const int c = cols[kPerm[s][r]];
          const double e0 = -A(r, c), e1 = r == c ? 1.0 : 0.0;
          MultiplyLinear(prod, e0, e1);
          MultiplyLinear(prod_abs, std::abs(e0), e1);
        }
        const double sign = s < 3 ? 1.0 : -1.0;
        for (int d = 0; d < 4; ++d) det[d] += sign * prod[d], det_abs[d] += prod_abs[d];
      }
      const double sign = (3 + k) % 2 == 0 ? 1.0 : -1.0;
      for (int d = 0; d < 4; ++d) cofactor[k][d] = sign * det[d], cofactor_abs[k][d] = det_abs[d];
    }
    // p = z·C₃₃ − Σ_k ℓ_k C₃ₖ: coefficients c⁰ (z⁰…z⁴) and, per k, −C₃ₖ.
    double c0[5] = {0.0}, c0_abs[5] = {0.0};
    for (int d = 0; d < 4; ++d) c0[d + 1] = cofactor[3][d], c0_abs[d + 1] = cofactor_abs[3][d];
    // b_m = Σ_j T_mj R^j c_j, T_mj the w^m coefficient of (1 + w)^j (1 − w)^(4 − j).
    static constexpr double kT[5][5] = {
        {1, 1, 1, 1, 1}, {-4, -2, 0, 2, 4}, {6, 0, -2, 0, 6}, {-4, 2, 0, -2, 4}, {1, -1, 1, -1, 1}};
    double power[5] = {1.0, R, R * R, R * R * R, R * R * R * R};
    for (int m = 0; m < 5; ++m) {
      beta_[m] = beta_abs_[m] = 0.0;
      for (int j = 0; j < 5; ++j) {
        beta_[m] += kT[m][j] * power[j] * c0[j];
        beta_abs_[m] += std::abs(kT[m][j]) * power[j] * c0_abs[j];
      }
      for (int k = 0; k < 4; ++k) {
        G_[m][k] = G_abs_[m][k] = 0.0;
        for (int j = 0; j < 4; ++j) {
          G_[m][k] -= kT[m][j] * power[j] * cofactor[k][j];
          G_abs_[m][k] += std::abs(kT[m][j]) * power[j] * cofactor_abs[k][j];
        }
      }
    }
  }

  /// kJuryStable (r_σ(A) < R), kJuryUnstable (r_σ(A) > R) or kJuryUndecided
  /// for A = [Â; ℓᵀ], `last` = ℓ (4 entries). `gamma` is kGamma but in tests.
  int Decide(const double* last, double gamma = kGamma) const {
    double b[5], e[5];
    for (int m = 0; m < 5; ++m) {
      double v = beta_[m], a = beta_abs_[m];
      for (int k = 0; k < 4; ++k) v += G_[m][k] * last[k], a += G_abs_[m][k] * std::abs(last[k]);
      b[m] = v;
      e[m] = gamma * a;
    }
    if (!(std::isfinite(b[4]) && std::isfinite(e[4]))) return kJuryUndecided;
    if (b[4] < -e[4]) return kJuryUnstable;  // p(−R) < 0: a real root below −R
    if (!(b[4] > e[4])) return kJuryUndecided;
    bool positive = true, negative = false;
    for (int m = 0; m < 4; ++m) {
      if (!(std::isfinite(b[m]) && std::isfinite(e[m]))) return kJuryUndecided;
      positive = positive && b[m] > e[m];
      negative = negative || b[m] < -e[m];
    }
    if (negative) return kJuryUnstable;
    const double d3 = b[3] * b[2] * b[1] - b[4] * b[1] * b[1] - b[3] * b[3] * b[0];
    const double bound = Delta3Bound(b, e, gamma);
    if (!std::isfinite(d3) || !std::isfinite(bound)) return kJuryUndecided;
    if (d3 < -bound) return kJuryUnstable;
    return positive && d3 > bound ? kJuryStable : kJuryUndecided;
  }

 private:
  // prod ← prod·(e0 + e1 z) (degree ≤ 3).
  static void MultiplyLinear(double* prod, double e0, double e1) {
    for (int d = 3; d >= 1; --d) prod[d] = prod[d] * e0 + prod[d - 1] * e1;
    prod[0] *= e0;
  }

  // |Δ₃(b̃) − fl(Δ₃(b))| over |b̃ − b| ≤ e: for each product, (X + e_x)(Y + e_y)(Z + e_z) − XYZ =
  // e_x(Y + e_y)(Z + e_z) + X e_y(Z + e_z) + X Y e_z (X = |x| etc.), plus the rounding of
  // evaluating Δ₃ (γ of the sum of its terms' magnitudes), times 1.01 for the rounding of this sum.
  static double Delta3Bound(const double* b, const double* e, double gamma) {
    double X[5], U[5];
    for (int m = 0; m < 5; ++m) X[m] = std::abs(b[m]), U[m] = X[m] + e[m];
    auto product = [&](int x, int y, int z) {
      return e[x] * U[y] * U[z] + X[x] * e[y] * U[z] + X[x] * X[y] * e[z];
    };
    const double perturbation = product(3, 2, 1) + product(4, 1, 1) + product(3, 3, 0);
    const double terms = U[3] * U[2] * U[1] + U[4] * U[1] * U[1] + U[3] * U[3] * U[0];
    return 1.01 * (perturbation + gamma * terms);
  }

  double beta_[5], beta_abs_[5], G_[5][4], G_abs_[5][4];
};

}  // namespace mjls::core::internal
