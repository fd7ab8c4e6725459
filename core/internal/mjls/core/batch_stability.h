#pragma once

// Stability of many closed-loop tuples (A_1, …, A_s) of one Markov chain: the
// hot path of robustness studies and tuning. Two paths, with the three-valued
// verdicts of core::AssessMatrix (stable, unstable, undecided within
// tolerance + the radius's error bound of 1; docs/numerics.md):
//
// - Verdicts (stable or not) without eigenvalues. 𝒯 is a positive operator on
//   symmetric tuples, so r_σ(𝒯) < ρ iff X − 𝒯X/ρ = I has a positive-definite
//   solution, and then X ⪰ I (X = Σ_k (𝒯/ρ)^k I); if r_σ(𝒯) ≥ ρ the unique
//   solution (when there is one) is not positive definite. One LU of size
//   s·n(n+1)/2 and Choleskys of X_i − I/2 and of the residual decide (see
//   LyapunovDecision for why that is exact), and otherwise (near r_σ = ρ,
//   where the system is ill-conditioned) the kernel refuses and falls back to
//   the eigenvalue path. The per-mode criterion is the one-mode case:
//   r_σ(A_i) < 1 ∓ tol iff r_σ(A_i ⊗ A_i) < (1 ∓ tol)². All of it on the
//   loop balanced by a common diagonal similarity (exact powers of 2).
//   Certificates decide stable (r < 1 − tol proved) and unstable (r ≥ 1 + tol
//   proved); what they leave, the eigenvalues decide with their error bounds
//   (core::AssessMatrix: undecided in the band, Jordan blocks at 1, and the
//   modes the caller marks as having a structural z = 1).
// - Radii: r_σ(A_i) by a fixed-size eigen-solve, r_σ(𝒯) by the eigenvalues of
//   𝒯 on symmetric tuples (as core::MeanSquareRadius), in fixed-size storage
//   (SpectralRadiusSolver: eigenvalues only, bit for bit EigenSolver's).
//
// StabilityKernel<N, S> is fixed-size (no heap allocation per test) when N and
// S are compile-time sizes; AssessBatch dispatches any (n, s) to a fixed-size
// kernel for small sizes and to the dynamic one otherwise.

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "mjls/core/dense_kernels.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/second_moment.h"
#include "mjls/core/spectral_radius.h"
#include "mjls/core/stability.h"

namespace mjls::core {

/// The outcome of one test under one criterion.
struct TestVerdict {
  bool stable = false;  ///< verdict == Verdict::kStable
  Verdict verdict = Verdict::kUnstable;
  /// Per mode: stable (marginal) because of a structural z = 1 only (StabilityVerdict::structural).
  bool structural = false;
  /// False when the loop (or a radius) is not finite: counted unstable.
  bool finite = true;
  /// True when the eigenvalue path decided (the verdict path refused).
  bool by_eigenvalues = false;
};

/// The test verdict of a core verdict.
inline TestVerdict ToTestVerdict(const StabilityVerdict& s) {
  TestVerdict v;
  v.verdict = s.verdict;
  v.stable = s.stable;
  v.structural = s.structural;
  v.finite = std::isfinite(s.radius);
  return v;
}

/// The verdict of an already computed radius without its bound (NaN or +∞, e.g. a failed
/// eigen-solve or a non-finite loop: unstable and not finite): core::Assess(radius).
inline TestVerdict VerdictFromRadius(double radius, StabilityCriterion criterion,
                                     double tolerance = kStabilityTolerance) {
  return ToTestVerdict(Assess(radius, criterion, tolerance));
}

/// Radii farther than tolerance + kBoundScreen from 1 are judged without computing their
/// error bound (an eigen-solve with eigenvectors): the bound exceeds 1e-3 only for an
/// eigenvalue of condition ≳ 1e10 (a nearly defective one), not met on these models.
inline constexpr double kBoundScreen = 1e-3;

/// Whether mode i is marked in a structural mask (bit i; modes ≥ 64 never are).
inline bool StructuralMode(std::uint64_t mask, int i) { return i < 64 && ((mask >> i) & 1u) != 0; }

/// Per test of a fixed (n, s): verdicts and radii, reusing its workspace.
/// Not thread-safe: one kernel per thread.
template <int N, int S>
class StabilityKernel {
 public:
  static constexpr bool kFixed = N != Eigen::Dynamic && S != Eigen::Dynamic;
  static constexpr int kDm = N == Eigen::Dynamic ? Eigen::Dynamic : N * (N + 1) / 2;
  static constexpr int kD = kFixed ? S * kDm : Eigen::Dynamic;
  using MatN = Eigen::Matrix<double, N, N>;
  using MatDm = Eigen::Matrix<double, kDm, kDm>;
  using MatD = Eigen::Matrix<double, kD, kD>;

  /// `transition` is the s×s row-stochastic matrix (validated by the caller);
  /// `n` the state dimension (ignored for fixed N).
  StabilityKernel(const Eigen::MatrixXd& transition, int n, double tolerance = kStabilityTolerance)
      : transition_(transition),
        s_(static_cast<int>(transition.rows())),
        n_(N == Eigen::Dynamic ? n : N),
        tolerance_(tolerance),
        K_(static_cast<std::size_t>(s_)),
        balanced_(static_cast<std::size_t>(s_)) {
    const int dm = n_ * (n_ + 1) / 2;
    X_.resize(n_, n_);
    sum_.resize(n_, n_);
    scale_.resize(n_);
    for (MatN& b : balanced_) b.resize(n_, n_);
    for (MatDm& k : K_) k.resize(dm, dm);
    T_.resize(s_ * dm, s_ * dm);
  }

  /// Both verdicts of one test.
  struct Verdicts {
    TestVerdict per_mode;     ///< max_i r_σ(A_i) against 1 (the paper's eq. 19)
    TestVerdict mean_square;  ///< r_σ(𝒯) against 1
  };

  /// Both verdicts of the loop `A` (s matrices), sharing the balancing and
  /// the per-mode blocks A_i ⊗ A_i of 𝒯. `structural`: bit i set when A_i has
  /// an eigenvalue at exactly 1 that the model fixes (core::AssessMatrix's
  /// structural_unit): such a mode is judged by its eigenvalues.
  /// With `deflated`, the per-mode verdict of a loop with structural modes is DecidePerModeDeflated's.
  Verdicts Decide(const std::vector<MatN>& A, std::uint64_t structural = 0,
                  const std::vector<MatN>* deflated = nullptr) {
    Verdicts v;
    if (!AllFinite(A)) {
      v.per_mode.finite = v.mean_square.finite = false;
      return v;
    }
    Balance(A);
    for (int i = 0; i < s_; ++i) SymmetricKronecker(balanced_[i], &K_[i]);
    v.mean_square = MeanSquareVerdict(A);
    v.per_mode = structural != 0 && deflated != nullptr ? DecidePerModeDeflated(A, *deflated, structural)
                                                        : PerModeVerdict(A, structural);
    return v;
  }

  /// One verdict of the loop `A` (as Decide, for one criterion).
  TestVerdict DecidePerMode(const std::vector<MatN>& A, std::uint64_t structural = 0) {
    return DecideOne(A, true, structural);
  }
  TestVerdict DecideMeanSquare(const std::vector<MatN>& A) { return DecideOne(A, false, 0); }

  /// The verdicts of already computed radii of `A` (the radii path): a radius
  /// within tolerance + kBoundScreen of 1 (or any structural mode) is judged as
  /// Decide judges it (certificates, then core::AssessMatrix with the error
  /// bound), the others by the radius alone.
  /// `deflated` (optional, with `structural`): the loops with each structural mode's unit
  /// eigenvalue deflated, A_i − v_i v_iᵀ for the unit eigenvector v_i (A_i v_i = v_i, Wielandt:
  /// the eigenvalue 1 becomes 0, the others stay), as DecidePerModeDeflated.
  TestVerdict PerModeVerdictOfRadius(const std::vector<MatN>& A, double radius, std::uint64_t structural = 0,
                                     const std::vector<MatN>* deflated = nullptr) {
    if (!NearOne(radius) && structural == 0) return VerdictFromRadius(radius, StabilityCriterion::kPerMode, tolerance_);
    if (structural != 0 && deflated != nullptr) return DecidePerModeDeflated(A, *deflated, structural);
    return DecideOne(A, true, structural);
  }

  /// The per-mode verdict of a loop whose `structural` modes have a known unit eigenvector
  /// (`deflated` as above): every deflated mode certified below 1 − tol (the other eigenvalues
  /// inside, so the 1 is simple) → stable, structural; one certified ≥ 1 + tol → unstable; else
  /// the eigenvalues of A (core::AssessMatrix with structural_unit), as without `deflated`.
  TestVerdict DecidePerModeDeflated(const std::vector<MatN>& A, const std::vector<MatN>& deflated,
                                    std::uint64_t structural) {
    if (!AllFinite(A) || !AllFinite(deflated)) return DecideOne(A, true, structural);
    Balance(deflated);
    for (int i = 0; i < s_; ++i) SymmetricKronecker(balanced_[i], &K_[i]);
    const double lo = (1.0 - tolerance_) * (1.0 - tolerance_), hi = (1.0 + tolerance_) * (1.0 + tolerance_);
    bool undecided = false;
    for (int i = 0; i < s_; ++i) {
      const int decision = DecideBand(K_[i], lo, hi, /*modes=*/1, &lu_m_, &rhs_m_, &x_m_, &tx_m_);
      if (decision == kUnstable) return Decided(kUnstable);
      undecided = undecided || decision == kUndecided;
    }
    if (undecided) {
      ++fallbacks_;
      return PerModeByEigenvalues(A, structural);
    }
    TestVerdict v = Decided(kStable);
    v.structural = true;
    return v;
  }
  TestVerdict MeanSquareVerdictOfRadius(const std::vector<MatN>& A, double radius) {
    if (!NearOne(radius)) return VerdictFromRadius(radius, StabilityCriterion::kMeanSquare, tolerance_);
    return DecideOne(A, false, 0);
  }

  /// max_i r_σ(A_i); +∞ for a non-finite loop, NaN if an eigen-solve fails.
  double PerModeRadius(const std::vector<MatN>& A) {
    double worst = 0.0;
    for (int i = 0; i < s_; ++i) {
      if (!A[i].allFinite()) return std::numeric_limits<double>::infinity();
      const double r = radius_n_.Compute(A[i]);
      if (std::isnan(r)) return r;
      worst = std::max(worst, r);
    }
    return worst;
  }

  /// r_σ(𝒯) on symmetric tuples (all eigenvalues, as core::MeanSquareRadius);
  /// +∞ for a non-finite loop, NaN if the eigen-solve fails.
  double MeanSquareRadius(const std::vector<MatN>& A) {
    if (!AllFinite(A)) return std::numeric_limits<double>::infinity();
    BuildOperator(A);
    return EigenMeanSquareRadius();
  }

  /// The relative margin below a largest radius W so far under which a test
  /// must be proved (r_σ(𝒯) < W·(1 − margin)) to skip its eigen-solve when
  /// only the largest radius is wanted: it covers the eigen-solver's error
  /// (≲ 1e-5 relative even for a triple eigenvalue of 𝒯), so a skipped test's
  /// computed radius could not have exceeded W.
  static constexpr double kRadiusBoundMargin = 1e-3;

  /// The mean-square verdict, and r_σ(𝒯) exactly as MeanSquareRadius gives
  /// it unless the verdict path proves r_σ(𝒯) < floor (then *radius = −∞):
  /// the worst radius over many tests, the worst so far as the floor, with
  /// the eigen-solves of the tests that cannot raise it skipped. The maximum
  /// is the same bits (a test is skipped only when a Lyapunov certificate at
  /// ρ = floor·(1 − kRadiusBoundMargin) places it below a radius already
  /// computed) and the verdict is MeanSquareVerdict's, from the radius when computed.
  TestVerdict MeanSquareVerdictAbove(const std::vector<MatN>& A, double floor, double* radius) {
    if (!AllFinite(A)) {
      *radius = std::numeric_limits<double>::infinity();
      return VerdictFromRadius(*radius, StabilityCriterion::kMeanSquare, tolerance_);
    }
    Balance(A);
    for (int i = 0; i < s_; ++i) SymmetricKronecker(balanced_[i], &K_[i]);
    AssembleSecondMomentOperator(transition_, K_.data(), &T_);
    const double rho = 1.0 - tolerance_;
    const int decision = DecideBand(T_, rho, 1.0 + tolerance_, s_, &lu_, &rhs_, &x_, &tx_);
    const double bound = floor * (1.0 - kRadiusBoundMargin);
    const bool below =
        decision != kUndecided &&
        ((decision == kStable && bound >= rho) ||
         (bound > 0.0 && std::isfinite(bound) && LyapunovDecision(T_, bound, s_, &lu_, &rhs_, &x_, &tx_) == kStable));
    if (below) {
      *radius = -std::numeric_limits<double>::infinity();
      return Decided(decision);
    }
    *radius = MeanSquareRadius(A);
    return MeanSquareVerdictOfRadius(A, *radius);
  }

  /// Whether r_σ(𝒯) < rho is proved (rho > 0) by the Lyapunov certificate of
  /// the verdict path, without eigenvalues; false means "not proved" (near
  /// r_σ = rho, above it, or a non-finite loop). For bounding a largest radius.
  bool MeanSquareRadiusProvedBelow(const std::vector<MatN>& A, double rho) {
    if (!(rho > 0.0) || !std::isfinite(rho) || !AllFinite(A)) return false;
    Balance(A);
    for (int i = 0; i < s_; ++i) SymmetricKronecker(balanced_[i], &K_[i]);
    AssembleSecondMomentOperator(transition_, K_.data(), &T_);
    return LyapunovDecision(T_, rho, s_, &lu_, &rhs_, &x_, &tx_) == kStable;
  }

  /// Places r_σ(𝒯) against thresholds without its eigenvalues (binning radii):
  /// PrepareMeanSquareBounds builds 𝒯 of the balanced loop `A` once (false for
  /// a non-finite loop: nothing is prepared); then, for that loop,
  /// MeanSquareRadiusBelow(c) proves that the radius MeanSquareRadius would
  /// compute is < c (a Lyapunov certificate at c·(1 − kRadiusBoundMargin)) and
  /// MeanSquareRadiusAtLeast(c) that it is ≥ c (an instability proof at
  /// c·(1 + kRadiusBoundMargin)); false means "not proved" (within the margin
  /// of c, ill-conditioned, or the other side). c > 0 finite, else false.
  bool PrepareMeanSquareBounds(const std::vector<MatN>& A) {
    if (!AllFinite(A)) return false;
    Balance(A);
    for (int i = 0; i < s_; ++i) SymmetricKronecker(balanced_[i], &K_[i]);
    AssembleSecondMomentOperator(transition_, K_.data(), &T_);
    return true;
  }
  bool MeanSquareRadiusBelow(double c) {
    const double rho = c * (1.0 - kRadiusBoundMargin);
    return rho > 0.0 && std::isfinite(rho) && LyapunovDecision(T_, rho, s_, &lu_, &rhs_, &x_, &tx_) == kStable;
  }
  bool MeanSquareRadiusAtLeast(double c) {
    const double rho = c * (1.0 + kRadiusBoundMargin);
    return rho > 0.0 && std::isfinite(rho) && LyapunovDecision(T_, rho, s_, &lu_, &rhs_, &x_, &tx_) == kUnstable;
  }

  /// The second shift of the verdict path: a loop left undecided at ρ is
  /// proved unstable when r_σ ≥ kUnstableShift·ρ can be shown (see
  /// DecideBand).
  static constexpr double kUnstableShift = 1.0625;

  /// Verdicts the verdict path refused (decided by eigenvalues) so far.
  long long fallbacks() const { return fallbacks_; }

 private:
  enum { kStable = 0, kUnstable = 1, kUndecided = 2 };
  TestVerdict DecideOne(const std::vector<MatN>& A, bool per_mode, std::uint64_t structural) {
    if (!AllFinite(A)) {
      TestVerdict v;
      v.finite = false;
      return v;
    }
    Balance(A);
    for (int i = 0; i < s_; ++i) SymmetricKronecker(balanced_[i], &K_[i]);
    return per_mode ? PerModeVerdict(A, structural) : MeanSquareVerdict(A);
  }
  bool NearOne(double radius) const { return std::abs(radius - 1.0) <= tolerance_ + kBoundScreen; }
  static TestVerdict Decided(int decision) {
    TestVerdict v;
    v.stable = decision == kStable;
    v.verdict = v.stable ? Verdict::kStable : Verdict::kUnstable;
    return v;
  }
  // Every mode by core::AssessMatrix (A_i's own eigenvalues and bounds), combined.
  TestVerdict PerModeByEigenvalues(const std::vector<MatN>& A, std::uint64_t structural) {
    std::vector<StabilityVerdict> modes;
    modes.reserve(static_cast<std::size_t>(s_));
    for (int i = 0; i < s_; ++i)
      modes.push_back(AssessMatrix(Eigen::MatrixXd(A[i]), StabilityCriterion::kPerMode, tolerance_,
                                   StructuralMode(structural, i)));
    TestVerdict v = ToTestVerdict(CombinePerMode(modes, tolerance_));
    v.by_eigenvalues = true;
    return v;
  }
  static bool AllFinite(const std::vector<MatN>& A) {
    for (const MatN& a : A)
      if (!a.allFinite()) return false;
    return true;
  }

  // Decides r_σ(T) < rho for a positive operator T on `modes` symmetric
  // n×n blocks (T square of size modes·n(n+1)/2), or refuses. With T̃ = T/ρ
  // and X̂ the LU solution of X − T̃X = I:
  // - stable if X̂ − I/2 ≻ 0 and R = X̂ − T̃X̂ ≻ I/2: a Lyapunov certificate
  //   (X ≻ 0 and X − T̃X ≻ 0 imply r_σ(T̃) < 1) that holds however X̂ was
  //   computed, up to the rounding of R and of the Choleskys, ≲ γ (1 + ‖T̃‖) ‖X̂‖
  //   (so it also decides loops close to the boundary, e.g. the SRPAR's
  //   structurally marginal mode at r = 1 against 1 + tol);
  // - unstable if X̂ − I/2 ⊁ 0 while the LU's forward error is provably
  //   below 1/2 *were the loop stable*: then ‖(I − T̃)⁻¹‖ = ‖X‖ (a positive
  //   inverse), so the error is ≲ γ (1 + ‖T̃‖) ‖X̂‖², and a stable loop
  //   (X ⪰ I) would have passed the first test;
  // - undecided otherwise (near r_σ = ρ, where the system is ill-conditioned).
  template <typename MatT, typename Lu, typename Vec>
  int LyapunovDecision(const MatT& T, double rho, int modes, Lu* lu, Vec* rhs, Vec* x, Vec* tx) {
    // LU backward error d·u·growth with room for the norm conversions.
    constexpr double kGamma = 1e-13;
    const Eigen::Index size = T.rows();
    const int dm = n_ * (n_ + 1) / 2;
    rhs->setZero(size);
    for (int i = 0; i < modes; ++i)
      for (int a = 0, k = 0; a < n_; ++a)
        for (int b = a; b < n_; ++b, ++k) (*rhs)(i * dm + k) = a == b ? 1.0 : 0.0;
    if constexpr (kFixed) {
      lu->FactorShiftedIdentity(T.data(), rho);
      *x = *rhs;
      lu->Solve(x->data());
    } else {
      lu->compute(MatT::Identity(size, size) - T / rho);
      x->noalias() = lu->solve(*rhs);
    }
    tx->noalias() = T * *rhs;  // T(I): ‖T̃‖ = ‖T̃(I)‖ for a positive operator
    const double t_norm = n_ * tx->cwiseAbs().maxCoeff() / rho;
    const double x_max = n_ * x->cwiseAbs().maxCoeff();
    // The rounding of R and of the Choleskys, relative to the margin 1/2.
    const double rounding = kGamma * (1.0 + t_norm) * x_max;
    if (!(rounding <= 0.05)) return kUndecided;  // also NaN
    for (int i = 0; i < modes; ++i)
      if (!HalfShiftedPositiveDefinite(*x, i * dm))
        return rounding * x_max <= 0.05 ? kUnstable : kUndecided;  // the forward error bound
    tx->noalias() = T * *x;
    *tx = *x - *tx / rho;  // R = X̂ − T̃X̂, ≈ I
    for (int i = 0; i < modes; ++i)
      if (!HalfShiftedPositiveDefinite(*tx, i * dm)) return kUndecided;
    return kStable;
  }

  // Whether the symmetric block at `offset` of v, minus I/2, is positive definite.
  template <typename Vec>
  bool HalfShiftedPositiveDefinite(const Vec& v, int offset) {
    if constexpr (kFixed) {
      return internal::ShiftedPositiveDefinite<N>(v.data() + offset, 0.5);
    } else {
      Unpack(v, offset, &X_);
      X_.diagonal().array() -= 0.5;
      llt_.compute(X_);
      return llt_.info() == Eigen::Success;
    }
  }

  template <typename Vec>
  void Unpack(const Vec& v, int offset, MatN* M) const {
    for (int a = 0, k = 0; a < n_; ++a)
      for (int b = a; b < n_; ++b, ++k) (*M)(a, b) = (*M)(b, a) = v(offset + k);
  }

  // An instability proof for a loop the decision at ρ left open: the same
  // forward-error argument at ρ₂ = kUnstableShift·ρ (were r_σ(T) < ρ₂, the
  // solution of X − TX/ρ₂ = I would be ⪰ I and X̂ − I/2 ≻ 0) proves
  // r_σ(T) ≥ ρ₂ > ρ. It decides unstable loops with an eigenvalue of T at or
  // near ρ besides the dominant one (e.g. the RR designs' double eigenvalue at
  // z = 1 next to an unstable mode), where I − T/ρ is nearly singular but
  // I − T/ρ₂ is not. Anything else stays undecided.
  // Three values from certificates: kStable if r_σ(T) < lo is proved,
  // kUnstable if r_σ(T) ≥ hi is proved (at hi, or at kUnstableShift·hi when
  // the system at lo is ill-conditioned), kUndecided otherwise (the band
  // [lo, hi), or conditioning): the eigenvalues decide those.
  template <typename MatT, typename Lu, typename Vec>
  int DecideBand(const MatT& T, double lo, double hi, int modes, Lu* lu, Vec* rhs, Vec* x, Vec* tx) {
    const int decision = LyapunovDecision(T, lo, modes, lu, rhs, x, tx);
    if (decision == kStable) return kStable;
    const double at = decision == kUnstable ? hi : kUnstableShift * hi;
    return LyapunovDecision(T, at, modes, lu, rhs, x, tx) == kUnstable ? kUnstable : kUndecided;
  }

  // The per-mode verdict from the blocks K_ of the balanced loop: unstable as
  // soon as one mode is proved unstable (max_i r_σ(A_i) ≥ 1 + tol whatever the
  // other modes), stable when every mode is proved stable (r_σ(A_i) < 1 − tol),
  // else (a mode in the band, or marked structural) the eigenvalues.
  TestVerdict PerModeVerdict(const std::vector<MatN>& A, std::uint64_t structural) {
    const double lo = (1.0 - tolerance_) * (1.0 - tolerance_), hi = (1.0 + tolerance_) * (1.0 + tolerance_);
    bool undecided = false;
    for (int i = 0; i < s_; ++i) {
      if (StructuralMode(structural, i)) {
        undecided = true;
        continue;
      }
      const int decision = DecideBand(K_[i], lo, hi, /*modes=*/1, &lu_m_, &rhs_m_, &x_m_, &tx_m_);
      if (decision == kUnstable) return Decided(kUnstable);
      undecided = undecided || decision == kUndecided;
    }
    if (!undecided) return Decided(kStable);
    ++fallbacks_;
    return PerModeByEigenvalues(A, structural);
  }

  // The mean-square verdict from the blocks K_ of the balanced loop.
  TestVerdict MeanSquareVerdict(const std::vector<MatN>& A) {
    AssembleSecondMomentOperator(transition_, K_.data(), &T_);
    const int decision = DecideBand(T_, 1.0 - tolerance_, 1.0 + tolerance_, s_, &lu_, &rhs_, &x_, &tx_);
    if (decision != kUndecided) return Decided(decision);
    ++fallbacks_;
    BuildOperator(A);  // the eigenvalue path exactly as core::MeanSquareRadius
    TestVerdict v = ToTestVerdict(AssessMatrix(Eigen::MatrixXd(T_), StabilityCriterion::kMeanSquare, tolerance_));
    v.by_eigenvalues = true;
    return v;
  }

  // balanced_[i] = D⁻¹ A_i D (internal::BalancingScales).
  void Balance(const std::vector<MatN>& A) {
    internal::BalancingScales(A, &sum_, &scale_);
    for (int i = 0; i < s_; ++i)
      balanced_[i] = scale_.asDiagonal().inverse() * A[i] * scale_.asDiagonal();
  }

  void BuildOperator(const std::vector<MatN>& A) {
    for (int i = 0; i < s_; ++i) SymmetricKronecker(A[i], &K_[i]);
    AssembleSecondMomentOperator(transition_, K_.data(), &T_);
  }

  // r_σ(T_) from all eigenvalues of T_ (as core::MeanSquareRadius).
  double EigenMeanSquareRadius() { return radius_d_.Compute(T_); }


  using VecD = Eigen::Matrix<double, kD, 1>;
  using VecDm = Eigen::Matrix<double, kDm, 1>;

  Eigen::MatrixXd transition_;
  int s_, n_;
  double tolerance_;
  std::vector<MatDm> K_;
  std::vector<MatN> balanced_;
  MatN sum_;
  Eigen::Matrix<double, N, 1> scale_;
  MatD T_;
  MatN X_;
  // Fixed sizes: the unrolled LU (internal::SmallLu); dynamic: Eigen's blocked one.
  using LuD = std::conditional_t<kFixed, internal::SmallLu<kD>, Eigen::PartialPivLU<MatD>>;
  using LuDm = std::conditional_t<kFixed, internal::SmallLu<kDm>, Eigen::PartialPivLU<MatDm>>;
  LuD lu_;
  LuDm lu_m_;
  VecD rhs_, x_, tx_;
  VecDm rhs_m_, x_m_, tx_m_;
  Eigen::LLT<MatN> llt_;
  // Eigenvalues only, bit for bit EigenSolver's (spectral_radius.h).
  SpectralRadiusSolver<N> radius_n_;
  SpectralRadiusSolver<kD> radius_d_;
  long long fallbacks_ = 0;
};

/// What AssessBatch computes.
struct BatchStabilityOptions {
  double tolerance = kStabilityTolerance;  ///< verdict tolerance (as core::Assess), in [0, 1)
  /// Radii (eigenvalues) as well as verdicts; verdicts then come from the radii.
  bool radii = false;
  int threads = 1;  ///< worker threads, ≥ 1
};

/// Per tuple b: verdicts, and radii when asked (+∞ for a non-finite loop).
struct BatchStabilityResult {
  std::vector<char> per_mode_stable, mss_stable;  ///< verdict == kStable
  std::vector<Verdict> per_mode_verdict, mss_verdict;
  std::vector<double> per_mode_radius, mss_radius;  ///< empty unless options.radii
  long long fallbacks = 0;  ///< verdicts decided by eigenvalues (verdict path only)
  long long non_finite = 0;
};

/// Stability of closed-loop tuples loops[b] = (A_1, …, A_s), all of one size n, for the chain. Fixed-size kernels
/// for s = 2 and n ≤ 4, dynamic otherwise; threads over tuples, bit-identical for any thread count. Per tuple: an LU
/// and s + 1 Choleskys of size s·n(n+1)/2, or (radii, near-boundary fallback) an eigen-solve of it: O(s³n⁶). Throws
/// std::invalid_argument for inconsistent sizes, a tolerance outside [0, 1) or threads < 1.
BatchStabilityResult AssessBatch(const MarkovChain& chain,
                                 const std::vector<std::vector<Eigen::MatrixXd>>& loops,
                                 const BatchStabilityOptions& options = {});

}  // namespace mjls::core
