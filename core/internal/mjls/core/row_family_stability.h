#pragma once

// Verdicts for a family of closed-loop tuples that share all rows but the
// last: A_i = [Â_i; a_iᵀ] with Â_i fixed, as the loops of one SRPAR plant over
// its impedance grid (only the integrator row depends on K_v, B_v). The
// verdicts are StabilityKernel's (batch_stability.h) exactly; only the way the
// candidate X̂ is computed changes.
//
// A row (j; r, c) of 𝒯 (block j, entry r ≤ c) depends on rows r and c of the
// A_i only, so of the s·n(n+1)/2 equations of X − 𝒯X/ρ = I the s·(n−1)n/2
// with c < n − 1 are the same for the whole family. Once per family and
// shift, Gauss–Jordan elimination with complete pivoting of those rows
// expresses as many unknowns u through the others w: u = b − W w. Per loop
// only the Schur complement of the remaining s·n rows (8 × 8 at n = 4, s = 2,
// instead of the 20 × 20 LU) is formed, from vectors precomputed per family
// (those rows are linear, one of them quadratic, in the last rows), and solved.
// The per-mode verdict at n = 4 is the Jury test of each A_i's characteristic
// polynomial (jury_stability.h), the reduced one-mode system where it refuses.
//
// That elimination is not the LU's backward-stable one, so nothing is assumed
// about X̂; both verdicts are a posteriori, from the residual computed with
// the loop's own 𝒯 (see PosterioriDecision). Whatever they leave undecided,
// StabilityKernel decides (its LU at both shifts, then eigenvalues). A loop
// whose first rows differ from its family's is still decided correctly, only
// more slowly.

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/batch_stability.h"
#include "mjls/core/jury_stability.h"
#include "mjls/core/second_moment.h"

namespace mjls::core {

namespace internal {

/// The equations `rows` of an D×D system M x = e eliminated once (complete
/// pivoting), and the solve of the remaining ones per system. M = I − T/ρ is
/// read from T (column-major) on the fly.
template <int D, int F>
struct ReducedSystem {
  static constexpr int kSize = D, V = D - F;
  bool valid = false;
  int u[F], w[V];  // the unknowns expressed by the fixed rows, and the rest
  double W[F][V], b[F];

  static double M(const double* T, double inv_rho, int r, int c) {
    return (r == c ? 1.0 : 0.0) - T[c * D + r] * inv_rho;
  }

  /// Eliminates the fixed rows `fixed` of M (right-hand side e).
  void Prepare(const double* T, double rho, const int* fixed, const double* e) {
    const double inv = 1.0 / rho;
    double a[F][D + 1];
    int col[D];
    for (int r = 0; r < F; ++r) {
      for (int c = 0; c < D; ++c) a[r][c] = M(T, inv, fixed[r], c);
      a[r][D] = e[fixed[r]];
    }
    for (int c = 0; c < D; ++c) col[c] = c;
    valid = false;
    for (int k = 0; k < F; ++k) {
      int pr = k, pc = k;
      double best = 0.0;
      for (int r = k; r < F; ++r)
        for (int c = k; c < D; ++c)
          if (std::abs(a[r][col[c]]) > best) best = std::abs(a[r][col[c]]), pr = r, pc = c;
      if (!(best > 0.0) || !std::isfinite(best)) return;  // NaN or rank-deficient fixed rows
      for (int c = 0; c <= D; ++c) std::swap(a[k][c], a[pr][c]);
      std::swap(col[k], col[pc]);
      const double scale = 1.0 / a[k][col[k]];
      for (int c = 0; c <= D; ++c) a[k][c] *= scale;
      for (int r = 0; r < F; ++r) {
        const double f = a[r][col[k]];
        if (r == k || f == 0.0) continue;
        for (int c = 0; c <= D; ++c) a[r][c] -= f * a[k][c];
      }
    }
    for (int r = 0; r < F; ++r) {
      u[r] = col[r];
      b[r] = a[r][D];
      for (int j = 0; j < V; ++j) W[r][j] = a[r][col[F + j]];
    }
    for (int j = 0; j < V; ++j) w[j] = col[F + j];
    valid = true;
  }

  /// x of M x = e from the other rows `rest` of M, given as those rows of T
  /// (row-major, V×D), and the eliminated ones; false if the reduced system
  /// is singular or not finite.
  bool Solve(const double* rows, double rho, const int* rest, const double* e, double* x) const {
    const double inv = 1.0 / rho;
    SmallLu<V> lu;
    double rhs[V];
    for (int q = 0; q < V; ++q) {
      double g[D], s[V];  // row rest[q] of M
      for (int c = 0; c < D; ++c) g[c] = -rows[q * D + c] * inv;
      g[rest[q]] += 1.0;
      double y = e[rest[q]];
      for (int r = 0; r < F; ++r) y -= g[u[r]] * b[r];
      rhs[q] = y;
      for (int j = 0; j < V; ++j) s[j] = g[w[j]];
      for (int r = 0; r < F; ++r) {
        const double gr = g[u[r]];
        for (int j = 0; j < V; ++j) s[j] -= gr * W[r][j];
      }
      for (int j = 0; j < V; ++j) lu.a[j * V + q] = s[j];
    }
    lu.Factor();
    lu.Solve(rhs);
    for (int j = 0; j < V; ++j) {
      if (!std::isfinite(rhs[j])) return false;
      x[w[j]] = rhs[j];
    }
    for (int r = 0; r < F; ++r) {
      double y = b[r];
      for (int j = 0; j < V; ++j) y -= W[r][j] * rhs[j];
      x[u[r]] = y;
    }
    return true;
  }
};

enum { kPosterioriStable = 0, kPosterioriUnstable = 1, kPosterioriUndecided = 2 };

/// Decides r_σ(T̃) < 1 (kPosterioriStable, kPosterioriUnstable or
/// kPosterioriUndecided), T̃ = T/ρ a positive operator on `modes` symmetric
/// N×N blocks (T D×D column-major; `identity` the packed identity tuple), from
/// any candidate X̂ (packed, D) and the residual E = I − (X̂ − T̃X̂), computed
/// here with rounding ≲ ε = γ(1 + ‖T̃‖)‖X̂‖ (StabilityKernel's bound; norms
/// n·max|entry| ≥ the largest spectral norm of a block):
/// - stable if X̂ − I/2 ≻ 0 and X̂ − T̃X̂ ≻ I/2 (a Lyapunov certificate);
/// - unstable if X̂ − I/2 ⊁ 0 while ‖X − X̂‖ ≤ (‖E‖ + ε)‖X̂‖/(1 − ‖E‖ − ε) ≤
///   0.05, a bound that holds were the loop stable: then X − X̂ = (I − T̃)⁻¹E
///   and ‖(I − T̃)⁻¹Y‖ ≤ ‖Y‖‖X‖ ((I − T̃)⁻¹ = Σ T̃ᵏ is positive, X = (I − T̃)⁻¹I),
///   and X ⪰ I would make X̂ − I/2 ⪰ 0.45 I;
/// - undecided otherwise.
template <int N, int D>
int PosterioriDecisionFrom(const double* ti, const double* tx, double rho, int modes, const double* x,
                           const double* identity);

template <int N, int D>
int PosterioriDecision(const double* T, double rho, int modes, const double* x, const double* identity) {
  // T(I) (the sum of the diagonal columns; ‖T̃‖ = ‖T̃(I)‖ for a positive
  // operator) and T X̂, column by column.
  double ti[D] = {}, tx[D] = {};
  for (int c = 0; c < D; ++c) {
    const double* column = T + c * D;
    const double xc = x[c];
    if (identity[c] != 0.0)
      for (int r = 0; r < D; ++r) ti[r] += column[r];
    for (int r = 0; r < D; ++r) tx[r] += column[r] * xc;
  }
  return PosterioriDecisionFrom<N, D>(ti, tx, rho, modes, x, identity);
}

/// PosterioriDecision from T(I) and T X̂ computed by the caller (any order of
/// evaluation of those sums: the bound ε covers it).
template <int N, int D>
int PosterioriDecisionFrom(const double* ti, const double* tx, double rho, int modes, const double* x,
                           const double* identity) {
  constexpr int kDm = N * (N + 1) / 2;
  constexpr double kGamma = 1e-13;  // as StabilityKernel::LyapunovDecision
  double t_max = 0.0, x_max = 0.0;
  for (int r = 0; r < D; ++r) {
    t_max = std::max(t_max, std::abs(ti[r]));
    x_max = std::max(x_max, std::abs(x[r]));
  }
  const double t_norm = N * t_max / rho;
  x_max *= N;
  const double rounding = kGamma * (1.0 + t_norm) * x_max;
  if (!(rounding <= 0.05)) return kPosterioriUndecided;  // also NaN
  const double inv = 1.0 / rho;
  double R[D], e_max = 0.0;
  for (int r = 0; r < D; ++r) {
    R[r] = x[r] - tx[r] * inv;
    e_max = std::max(e_max, std::abs(identity[r] - R[r]));
  }
  if (!(e_max == e_max)) return kPosterioriUndecided;
  for (int i = 0; i < modes; ++i) {
    if (!ShiftedPositiveDefinite<N>(x + i * kDm, 0.5)) {
      const double e = N * e_max + rounding;
      return e < 1.0 && e * x_max / (1.0 - e) <= 0.05 ? kPosterioriUnstable : kPosterioriUndecided;
    }
  }
  for (int i = 0; i < modes; ++i)
    if (!ShiftedPositiveDefinite<N>(R + i * kDm, 0.5)) return kPosterioriUndecided;
  return kPosterioriStable;
}

}  // namespace internal

/// Both verdicts of loops, with StabilityKernel's semantics and fallbacks;
/// fastest when consecutive loops are of one family. Fixed sizes only; not
/// thread-safe: one kernel per thread.
template <int N, int S>
class RowFamilyKernel {
 public:
  static_assert(N != Eigen::Dynamic && S != Eigen::Dynamic, "fixed sizes only");
  using Base = StabilityKernel<N, S>;
  using MatN = typename Base::MatN;
  using Verdicts = typename Base::Verdicts;
  static constexpr int kDm = N * (N + 1) / 2;  // unknowns per mode
  static constexpr int kFm = (N - 1) * N / 2;  // of which the family's fixed rows
  static constexpr int kD = S * kDm;

  /// As StabilityKernel's constructor (`n` is N).
  RowFamilyKernel(const Eigen::MatrixXd& transition, int n, double tolerance = kStabilityTolerance)
      : base_(transition, n, tolerance), transition_(transition), tolerance_(tolerance) {
    for (int r = 0, k = 0, f = 0, v = 0; r < N; ++r)
      for (int c = r; c < N; ++c, ++k) {
        identity_[k] = r == c ? 1.0 : 0.0;
        if (c < N - 1) fixed_m_[f++] = k; else rest_m_[v++] = k;
      }
    for (int j = 0; j < S; ++j) {
      for (int k = 0; k < kFm; ++k) fixed_[j * kFm + k] = j * kDm + fixed_m_[k];
      for (int k = 0; k < kDm - kFm; ++k) rest_[j * (kDm - kFm) + k] = j * kDm + rest_m_[k];
      for (int k = 0; k < kDm; ++k) identity_[j * kDm + k] = identity_[k];
    }
  }

  /// Both verdicts of the loop `A`. A loop whose first N − 1 rows equal the
  /// previous loop's is of its family: only its last rows of 𝒯 are formed.
  /// `structural` as StabilityKernel::Decide's; with `deflated`, the per-mode verdict of a
  /// loop with structural modes is StabilityKernel::DecidePerModeDeflated's.
  Verdicts Decide(const std::vector<MatN>& A, std::uint64_t structural = 0,
                  const std::vector<MatN>* deflated = nullptr) {
    for (const MatN& a : A)
      if (!a.allFinite()) return base_.Decide(A);  // not finite: unstable, as StabilityKernel
    if (SameFamily(A))
      UpdateLastRows(A);
    else
      StartFamily(A);
    Verdicts v;
    if (structural != 0 && deflated != nullptr) {
      ++handed_over_;
      v.per_mode = base_.DecidePerModeDeflated(A, *deflated, structural);
    } else {
      v.per_mode = PerMode(A, structural);
    }
    // Stable if r_σ < 1 − tol is proved; unstable if r_σ ≥ 1 + tol is (at 1 + tol after an
    // instability proof at 1 − tol, at kUnstableShift·(1 + tol) after an ill-conditioned one).
    int decision = MeanSquare(0, 1.0 - tolerance_);
    if (decision == kUnstable)
      decision = MeanSquare(2, 1.0 + tolerance_) == kUnstable ? kUnstable : kUndecided;
    else if (decision == kUndecided)
      decision = MeanSquare(1, Base::kUnstableShift * (1.0 + tolerance_)) == kUnstable ? kUnstable : kUndecided;
    if (decision == kUndecided) {
      ++handed_over_;
      v.mean_square = base_.DecideMeanSquare(A);
    } else {
      v.mean_square = Decided(decision);
    }
    return v;
  }

  /// Verdicts decided by eigenvalues (StabilityKernel's fallback) so far.
  long long fallbacks() const { return base_.fallbacks(); }
  /// Verdicts this kernel left to StabilityKernel (its LU, then eigenvalues).
  long long handed_over() const { return handed_over_; }

 private:
  enum {
    kStable = internal::kPosterioriStable,
    kUnstable = internal::kPosterioriUnstable,
    kUndecided = internal::kPosterioriUndecided
  };

  static TestVerdict Decided(int decision) {
    TestVerdict v;
    v.stable = decision == kStable;
    v.verdict = v.stable ? Verdict::kStable : Verdict::kUnstable;
    return v;
  }

  bool SameFamily(const std::vector<MatN>& A) const {
    if (!ready_) return false;
    for (int i = 0; i < S; ++i)
      if (A[i].template topRows<N - 1>() != top_[i]) return false;
    return true;
  }

  // The family's balancing (from its first loop), 𝒯 in full, and no eliminations yet.
  void StartFamily(const std::vector<MatN>& A) {
    internal::BalancingScales(A, &sum_, &scale_);
    for (int i = 0; i < S; ++i) {
      top_[i] = A[i].template topRows<N - 1>();
      balanced_[i] = scale_.asDiagonal().inverse() * A[i] * scale_.asDiagonal();
      SymmetricKronecker(balanced_[i], &K_[i]);
    }
    AssembleSecondMomentOperator(transition_, K_, &T_);
    if constexpr (N == 4)
      for (int i = 0; i < S; ++i) {
        jury_[i][0].Prepare(balanced_[i], 1.0 - tolerance_);
        jury_[i][1].Prepare(balanced_[i], 1.0 + tolerance_);
      }
    for (int i = 0; i < S; ++i)
      for (int v = 0; v < N; ++v)
        for (int c = 0; c < kDm; ++c) rows_m_[i][v * kDm + c] = K_[i](rest_m_[v], c);
    for (bool& p : prepared_) p = false;
    ready_ = true;
  }

  // The rows (r, N − 1) of each K_i (SymmetricKronecker's formula): the
  // others are the family's. 𝒯 = (P ⊗ I)·diag(K_i) is used blockwise; its
  // fixed rows (T_, from the family's first loop) are all ReducedSystem reads.
  void UpdateLastRows(const std::vector<MatN>& A) {
    constexpr int c = N - 1;
    for (int i = 0; i < S; ++i) {
      MatN& B = balanced_[i];
      for (int k = 0; k < N; ++k) B(c, k) = A[i](c, k) / scale_(c) * scale_(k);
      for (int v = 0; v < N; ++v) {
        const int r = v, row = rest_m_[v];  // packed (v, N − 1), v = 0..N − 1
        for (int a = 0, column = 0; a < N; ++a)
          for (int b = a; b < N; ++b, ++column) {
            const double k = a == b ? B(r, a) * B(c, a) : B(r, a) * B(c, b) + B(r, b) * B(c, a);
            K_[i](row, column) = rows_m_[i][v * kDm + column] = k;
          }
      }
    }
  }

  using ReducedMs = internal::ReducedSystem<kD, S * kFm>;
  using ReducedPm = internal::ReducedSystem<kDm, kFm>;

  // Per mode: the Jury test of its characteristic polynomial at radii 1 ∓ tol
  // (N = 4), else (or when it cannot decide) the reduced Lyapunov system at
  // ρ = (1 ∓ tol)²; a mode marked structural, or in the band, is handed over.
  TestVerdict PerMode(const std::vector<MatN>& A, std::uint64_t structural) {
    const double lo = (1.0 - tolerance_) * (1.0 - tolerance_), hi = (1.0 + tolerance_) * (1.0 + tolerance_);
    bool undecided = false;
    for (int i = 0; i < S; ++i) {
      if (StructuralMode(structural, i)) {
        undecided = true;
        continue;
      }
      if constexpr (N == 4) {
        double last[N];
        for (int k = 0; k < N; ++k) last[k] = balanced_[i](N - 1, k);
        if (jury_[i][0].Decide(last) == internal::kJuryStable) continue;
        if (jury_[i][1].Decide(last) == internal::kJuryUnstable) return Decided(kUnstable);
      }
      const double* K = K_[i].data();
      bool* prepared = &prepared_[3 + 3 * i];
      int decision = Reduced(K, rows_m_[i], lo, 1, &pm_[i][0], prepared, fixed_m_, rest_m_);
      if (decision == kStable) continue;
      const int slot = decision == kUnstable ? 1 : 2;
      const double at = decision == kUnstable ? hi : Base::kUnstableShift * hi;
      if (Reduced(K, rows_m_[i], at, 1, &pm_[i][slot], prepared + slot, fixed_m_, rest_m_) == kUnstable)
        return Decided(kUnstable);
      undecided = true;
    }
    if (undecided) {
      ++handed_over_;
      return base_.DecidePerMode(A, structural);
    }
    return Decided(kStable);
  }

  // r_σ(T) < ρ decided from the reduced solve, or kUndecided.
  // `rows` holds the rows `rest` of T (row-major).
  template <typename Sys>
  int Reduced(const double* T, const double* rows, double rho, int modes, Sys* sys, bool* prepared,
              const int* fixed, const int* rest) {
    if (!*prepared) {
      sys->Prepare(T, rho, fixed, identity_);
      *prepared = true;
    }
    double x[Sys::kSize];
    if (!sys->valid || !sys->Solve(rows, rho, rest, identity_, x)) return kUndecided;
    return internal::PosterioriDecision<N, Sys::kSize>(T, rho, modes, x, identity_);
  }

  // The Schur complement of the mean-square system at one shift, as fixed
  // vectors per family: with Φ(g) = (g_w − g_uᵀW, −g_u·b) (ReducedSystem's
  // elimination of the fixed rows, applied to a row g of M = I − 𝒯/ρ, with
  // the right-hand side last), row (j; v, N − 1) of the reduced system is
  // Φ(e) + (0, 1_v=N−1) − Σ_i p_ij Φ(K_i row)/ρ, and K_i's row (v, N − 1) is
  // linear in the last row ℓ_i of the balanced A_i for v < N − 1
  // (Σ_k ℓ_ik L_vk) and quadratic for v = N − 1 (Σ_{a≤b} ℓ_ia ℓ_ib c_ab e_ab).
  static constexpr int kV = S * N;  // the reduced system's size
  struct SchurRows {
    double identity[kV][kV + 1];            // Φ(e_rest[q]) plus the right-hand side
    double linear[S][N - 1][N][kV + 1];     // Φ(L_vk in block i)
    double quadratic[S][kDm][kV + 1];       // Φ(c_ab e_ab in block i)
  };

  // Φ(g) (see SchurRows) for the elimination `sys`.
  static void Phi(const ReducedMs& sys, const double* g, double* out) {
    constexpr int F = S * kFm;
    for (int j = 0; j < kV; ++j) out[j] = g[sys.w[j]];
    out[kV] = 0.0;
    for (int r = 0; r < F; ++r) {
      const double gr = g[sys.u[r]];
      if (gr == 0.0) continue;
      for (int j = 0; j < kV; ++j) out[j] -= gr * sys.W[r][j];
      out[kV] -= gr * sys.b[r];
    }
  }

  void PrepareSchurRows(const ReducedMs& sys, SchurRows* out) const {
    constexpr int c = N - 1;
    double g[kD];
    for (int q = 0; q < kV; ++q) {
      std::fill(g, g + kD, 0.0);
      g[rest_[q]] = 1.0;
      Phi(sys, g, out->identity[q]);
      out->identity[q][kV] += identity_[rest_[q]];
    }
    for (int i = 0; i < S; ++i) {
      const MatN& B = balanced_[i];  // rows 0..N − 2 are the family's
      for (int v = 0; v < c; ++v)
        for (int k = 0; k < N; ++k) {
          std::fill(g, g + kD, 0.0);
          for (int a = 0, column = 0; a < N; ++a)
            for (int b = a; b < N; ++b, ++column)
              g[i * kDm + column] = a == b ? (k == a ? B(v, a) : 0.0)
                                           : (k == b ? B(v, a) : 0.0) + (k == a ? B(v, b) : 0.0);
          Phi(sys, g, out->linear[i][v][k]);
        }
      for (int a = 0, column = 0; a < N; ++a)
        for (int b = a; b < N; ++b, ++column) {
          std::fill(g, g + kD, 0.0);
          g[i * kDm + column] = a == b ? 1.0 : 2.0;
          Phi(sys, g, out->quadratic[i][column]);
        }
    }
  }

  // The candidate X̂ of the mean-square system at shift `rho` from the
  // Schur rows; false if the reduced system is singular or not finite.
  bool SolveSchur(const ReducedMs& sys, const SchurRows& rows, double rho, double* x) const {
    constexpr int c = N - 1, F = S * kFm;
    const double inv = 1.0 / rho;
    double q_rows[S][N][kV + 1];  // Φ(K_i row (v, N − 1))
    for (int i = 0; i < S; ++i) {
      double last[N];
      for (int k = 0; k < N; ++k) last[k] = balanced_[i](c, k);
      for (int v = 0; v < c; ++v) {
        double* out = q_rows[i][v];
        for (int j = 0; j <= kV; ++j) out[j] = 0.0;
        for (int k = 0; k < N; ++k)
          for (int j = 0; j <= kV; ++j) out[j] += last[k] * rows.linear[i][v][k][j];
      }
      double* out = q_rows[i][c];
      for (int j = 0; j <= kV; ++j) out[j] = 0.0;
      for (int a = 0, column = 0; a < N; ++a)
        for (int b = a; b < N; ++b, ++column) {
          const double m = last[a] * last[b];
          for (int j = 0; j <= kV; ++j) out[j] += m * rows.quadratic[i][column][j];
        }
    }
    internal::SmallLu<kV> lu;
    double rhs[kV];
    for (int jb = 0; jb < S; ++jb)
      for (int v = 0; v < N; ++v) {
        const int q = jb * N + v;
        double row[kV + 1];
        for (int j = 0; j <= kV; ++j) row[j] = rows.identity[q][j];
        for (int i = 0; i < S; ++i) {
          const double f = transition_(i, jb) * inv;
          for (int j = 0; j <= kV; ++j) row[j] -= f * q_rows[i][v][j];
        }
        for (int j = 0; j < kV; ++j) lu.a[j * kV + q] = row[j];
        rhs[q] = row[kV];
      }
    lu.Factor();
    lu.Solve(rhs);
    for (int j = 0; j < kV; ++j) {
      if (!std::isfinite(rhs[j])) return false;
      x[sys.w[j]] = rhs[j];
    }
    for (int r = 0; r < F; ++r) {
      double y = sys.b[r];
      for (int j = 0; j < kV; ++j) y -= sys.W[r][j] * rhs[j];
      x[sys.u[r]] = y;
    }
    return true;
  }

  // r_σ(𝒯) < ρ decided from the Schur rows of shift `k` (0: 1 − tol, 1: the
  // unstable shift, 2: 1 + tol), or kUndecided.
  int MeanSquare(int k, double rho) {
    if (!prepared_[k]) {
      ms_[k].Prepare(T_.data(), rho, fixed_, identity_);
      if (ms_[k].valid) PrepareSchurRows(ms_[k], &schur_[k]);
      prepared_[k] = true;
    }
    double x[kD];
    if (!ms_[k].valid || !SolveSchur(ms_[k], schur_[k], rho, x)) return kUndecided;
    // 𝒯(I) and 𝒯X̂ blockwise, (𝒯Y)_j = Σ_i p_ij K_i y_i (the last rows of T_ are its first loop's).
    double ti[kD] = {}, tx[kD] = {};
    for (int i = 0; i < S; ++i) {
      double ki[kDm] = {}, kx[kDm] = {};
      const double* K = K_[i].data();
      for (int c = 0; c < kDm; ++c) {
        const double* column = K + c * kDm;
        const double xc = x[i * kDm + c];
        if (identity_[c] != 0.0)
          for (int r = 0; r < kDm; ++r) ki[r] += column[r];
        for (int r = 0; r < kDm; ++r) kx[r] += column[r] * xc;
      }
      for (int j = 0; j < S; ++j) {
        const double p = transition_(i, j);
        for (int r = 0; r < kDm; ++r) ti[j * kDm + r] += p * ki[r], tx[j * kDm + r] += p * kx[r];
      }
    }
    return internal::PosterioriDecisionFrom<N, kD>(ti, tx, rho, S, x, identity_);
  }

  Base base_;
  Eigen::MatrixXd transition_;
  double tolerance_;
  bool ready_ = false;  // a family has started
  Eigen::Matrix<double, N - 1, N> top_[S];  // its first rows (unbalanced)
  bool prepared_[3 + 3 * S] = {};  // mean square at its three shifts, then per mode and shift
  MatN sum_, balanced_[S];
  Eigen::Matrix<double, N, 1> scale_;
  Eigen::Matrix<double, kDm, kDm> K_[S];
  Eigen::Matrix<double, kD, kD> T_;
  double rows_m_[S][N * kDm];  // the rows (r, N − 1) of each K_i, row-major
  ReducedMs ms_[3];
  SchurRows schur_[3];
  ReducedPm pm_[S][3];
  internal::JuryFamily4 jury_[S][2];  // per mode at 1 − tol and 1 + tol, N = 4 only
  int fixed_m_[kFm], rest_m_[kDm - kFm], fixed_[S * kFm], rest_[S * (kDm - kFm)];
  double identity_[kD];
  long long handed_over_ = 0;
};

}  // namespace mjls::core
