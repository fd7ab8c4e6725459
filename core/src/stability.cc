#include "mjls/core/stability.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "mjls/core/dense_kernels.h"  // internal::BalancingScales
#include "mjls/core/format.h"
#include "mjls/core/second_moment.h"
#include "mjls/core/spectral_radius.h"

namespace mjls::core {
namespace {

void CheckModes(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A) {
  if (static_cast<int>(A.size()) != chain.num_modes())
    throw std::invalid_argument("A: expected one closed-loop matrix per mode (" +
                                std::to_string(chain.num_modes()) + "), got " +
                                std::to_string(A.size()));
  const auto n = A.empty() ? 0 : A[0].rows();
  for (std::size_t i = 0; i < A.size(); ++i) {
    if (A[i].rows() != n || A[i].cols() != n)
      throw std::invalid_argument("A of mode " + std::to_string(i + 1) +
                                  ": expected a square matrix of the size of mode 1");
  }
}

}  // namespace

// AssessMatrix of 𝒯 on symmetric tuples: its radius is MeanSquareRadius's, bit for bit.
StabilityVerdict AssessMeanSquare(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A,
                                  double tolerance) {
  CheckModes(chain, A);
  for (const auto& Ai : A)
    if (!Ai.allFinite()) return Assess(std::numeric_limits<double>::infinity(), StabilityCriterion::kMeanSquare, tolerance);
  Eigen::MatrixXd T;
  SymmetricSecondMomentOperator(chain.transition(), A, &T);
  return AssessMatrix(T, StabilityCriterion::kMeanSquare, tolerance);
}

double SpectralRadius(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return 0.0;
  if (!A.allFinite()) return std::numeric_limits<double>::infinity();
  if (A.rows() == 1) return std::abs(A(0, 0));
  // Eigenvalues only: bit for bit EigenSolver(A, false)'s max |λ| (NaN where it fails).
  return SpectralRadiusSolver<Eigen::Dynamic>().Compute(A);
}

std::vector<double> ModeSpectralRadii(const std::vector<Eigen::MatrixXd>& A) {
  std::vector<double> radii;
  radii.reserve(A.size());
  for (const auto& Ai : A) radii.push_back(SpectralRadius(Ai));
  return radii;
}

Eigen::MatrixXd SecondMomentOperator(const MarkovChain& chain,
                                     const std::vector<Eigen::MatrixXd>& A) {
  CheckModes(chain, A);
  const int s = chain.num_modes();
  const Eigen::Index n = A[0].rows();
  const Eigen::Index n2 = n * n;
  // Block (j, i) of 𝒯 is p_ij (A_i ⊗ A_i): (𝒯X)_j = Σ_i p_ij A_i X_i A_iᵀ.
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(s * n2, s * n2);
  for (int i = 0; i < s; ++i) {
    Eigen::MatrixXd kron(n2, n2);
    for (Eigen::Index r = 0; r < n; ++r)
      for (Eigen::Index c = 0; c < n; ++c) kron.block(r * n, c * n, n, n) = A[i](r, c) * A[i];
    for (int j = 0; j < s; ++j) T.block(j * n2, i * n2, n2, n2) = chain.p(i, j) * kron;
  }
  return T;
}

double MeanSquareRadius(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A) {
  CheckModes(chain, A);
  for (const auto& Ai : A)
    if (!Ai.allFinite()) return std::numeric_limits<double>::infinity();
  // 𝒯 maps symmetric tuples to symmetric tuples and is positive on the PSD
  // cone, so its spectral radius is an eigenvalue with a PSD eigenvector
  // (Krein–Rutman): restricting to the symmetric subspace loses nothing.
  Eigen::MatrixXd T;
  SymmetricSecondMomentOperator(chain.transition(), A, &T);
  return SpectralRadius(T);
}

const char* ToString(StabilityCriterion criterion) {
  return criterion == StabilityCriterion::kPerMode ? "per_mode" : "mean_square";
}

bool FromString(const std::string& name, StabilityCriterion* criterion) {
  if (name == "per_mode") {
    *criterion = StabilityCriterion::kPerMode;
    return true;
  }
  if (name == "mean_square") {
    *criterion = StabilityCriterion::kMeanSquare;
    return true;
  }
  return false;
}

const char* ToString(Verdict verdict) {
  switch (verdict) {
    case Verdict::kStable: return "stable";
    case Verdict::kUnstable: return "unstable";
    case Verdict::kUndecided: return "undecided";
  }
  return "undecided";
}

bool FromString(const std::string& name, Verdict* verdict) {
  for (Verdict v : {Verdict::kStable, Verdict::kUnstable, Verdict::kUndecided}) {
    if (name == ToString(v)) {
      *verdict = v;
      return true;
    }
  }
  return false;
}

namespace {

void CheckTolerance(double tolerance) {
  if (!(tolerance >= 0.0)) throw std::invalid_argument("tolerance: expected a number >= 0");
}

void SetVerdict(Verdict verdict, StabilityVerdict* v) {
  v->verdict = verdict;
  v->stable = verdict == Verdict::kStable;
}

// The eigenvalues of A and their first-order error bounds δ_k = κ_k·n·ε·‖A‖_F (LAPACK's
// EERRBD = ε‖A‖/RCONDE, with n for the backward error of the QR iteration and of forming A),
// κ_k = 1/|y_kᴴx_k| for unit right and left eigenvectors, for the eigenvalues with |λ_k| ≥ r/2
// (r the largest modulus); the smaller ones (δ_k = 0) are taken to move by less than r/2. The
// vectors come from inverse iteration on A − λ_k I, one per eigenvalue, so a defective
// eigenvalue elsewhere in the spectrum (κ = ∞) does not spoil the others' bounds.
struct EigenvalueBounds {
  Eigen::VectorXcd lambda;
  Eigen::VectorXd delta;
};

// 1/|yᴴx| for unit vectors from inverse iteration on A − μI, μ = λ + h: h is a few ulps
// off the real axis (the computed λ is within κε‖A‖ of an eigenvalue, so a real shift of that
// size can land on one and make A − μI singular in floating point), larger on a retry.
double InverseIterationCondition(const Eigen::MatrixXd& A, std::complex<double> mu) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXcd M = A.cast<std::complex<double>>();
  M.diagonal().array() -= mu;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(M);
  Eigen::VectorXcd x(n), y(n);
  for (Eigen::Index k = 0; k < n; ++k) x(k) = y(k) = std::complex<double>(1.0 + 0.37 * k, 0.61 - 0.23 * k);
  for (int iteration = 0; iteration < 3; ++iteration) {
    x = lu.solve(x);
    y = lu.adjoint().solve(y);
    const double nx = x.norm(), ny = y.norm();
    if (!(nx > 0.0) || !(ny > 0.0) || !std::isfinite(nx) || !std::isfinite(ny)) return std::nan("");
    x /= nx;
    y /= ny;
  }
  const double s = std::abs(y.dot(x));
  return s > 0.0 ? 1.0 / s : std::numeric_limits<double>::infinity();
}

double EigenvalueCondition(const Eigen::MatrixXd& A, std::complex<double> lambda) {
  const double h = 8.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(lambda));
  for (double scale : {1.0, 1e3, 1e6}) {
    const double kappa = InverseIterationCondition(A, lambda + std::complex<double>(0.6, 0.8) * (scale * h));
    if (!std::isnan(kappa)) return kappa;
  }
  return std::numeric_limits<double>::infinity();
}

// On the balanced D⁻¹AD (exact powers of 2, internal::BalancingScales; LAPACK's dgeevx balances
// too): the bounds of physical models with states of very different scales are otherwise the
// unbalanced norm's, orders of magnitude too wide. The eigenvalues are the balanced matrix's:
// RadiusBound around the radius of A itself then also covers the difference of the two solves.
bool ComputeEigenvalueBounds(const Eigen::MatrixXd& A_in, EigenvalueBounds* out) {
  const Eigen::Index n = A_in.rows();
  Eigen::MatrixXd sum;
  Eigen::VectorXd scale;
  internal::BalancingScales(std::vector<Eigen::MatrixXd>{A_in}, &sum, &scale);
  const Eigen::MatrixXd A = scale.asDiagonal().inverse() * A_in * scale.asDiagonal();
  Eigen::EigenSolver<Eigen::MatrixXd> eig(A, false);
  if (eig.info() != Eigen::Success) return false;
  out->lambda = eig.eigenvalues();
  if (!out->lambda.allFinite()) return false;
  const double r = out->lambda.cwiseAbs().maxCoeff();
  const double backward = static_cast<double>(n) * std::numeric_limits<double>::epsilon() * A.norm();
  out->delta.setZero(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    if (std::abs(out->lambda(k)) < 0.5 * r) continue;
    const double kappa = n == 1 ? 1.0 : EigenvalueCondition(A, out->lambda(k));
    out->delta(k) = std::isfinite(kappa) ? kappa * backward : std::numeric_limits<double>::infinity();
  }
  return true;
}

// The largest shift of max_k |λ_k| (over k ≠ skip) under |λ_k| ± δ_k, around `radius`;
// *upper and *lower (if given) the bracket max_k(|λ_k| ± δ_k).
double RadiusBound(const EigenvalueBounds& e, double radius, Eigen::Index skip = -1, double* upper = nullptr,
                   double* lower = nullptr) {
  double hi = 0.0, lo = 0.0;
  for (Eigen::Index k = 0; k < e.lambda.size(); ++k) {
    if (k == skip) continue;
    const double m = std::abs(e.lambda(k));
    hi = std::max(hi, m + e.delta(k));
    lo = std::max(lo, m - e.delta(k));
  }
  if (upper != nullptr) *upper = hi;
  if (lower != nullptr) *lower = lo;
  return std::max({hi - radius, radius - lo, 0.0});
}

// Rank of M: singular values above `threshold`.
Eigen::Index NumericalRank(const Eigen::MatrixXd& M, double threshold) {
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues();
  return (sigma.array() > threshold).count();
}

}  // namespace

double SpectralRadiusErrorBound(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return 0.0;
  if (!A.allFinite()) return std::numeric_limits<double>::infinity();
  EigenvalueBounds e;
  if (!ComputeEigenvalueBounds(A, &e)) return std::numeric_limits<double>::infinity();
  return RadiusBound(e, SpectralRadius(A));
}

bool HasJordanBlockAtOne(const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  if (n == 0 || A.cols() != n || !A.allFinite()) return false;
  const double eps = std::numeric_limits<double>::epsilon();
  // A Jordan block of size m at 1 shows as m computed eigenvalues within (ε‖A‖)^(1/m) of 1: at
  // least two within 10·√(nε‖A‖_F) first (the rank test alone reads a large, well-separated A
  // with A − I nearly singular in norm, e.g. a nilpotent one of norm 1e12, as defective).
  const double cluster = 10.0 * std::sqrt(n * eps * std::max(1.0, A.norm()));
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(A, false);
  if (eig.info() != Eigen::Success) return false;
  if (((eig.eigenvalues().array() - 1.0).abs() <= cluster).count() < 2) return false;
  const Eigen::MatrixXd M = A - Eigen::MatrixXd::Identity(n, n);
  const double threshold = 16.0 * n * eps * std::max(1.0, A.norm());
  const Eigen::Index rank = NumericalRank(M, threshold);
  if (rank == n) return false;  // 1 is not an eigenvalue
  // x_k grows like k iff a Jordan chain (A − I)²u = 0 ≠ (A − I)u exists: rank drops again.
  return NumericalRank(M * M, threshold * std::max(1.0, M.norm())) < rank;
}

StabilityVerdict AssessMatrix(const Eigen::MatrixXd& A, StabilityCriterion criterion, double tolerance,
                              bool structural_unit) {
  CheckTolerance(tolerance);
  StabilityVerdict v;
  v.criterion = criterion;
  v.tolerance = tolerance;
  if (A.size() == 0) {
    SetVerdict(Verdict::kStable, &v);
    return v;
  }
  EigenvalueBounds e;
  if (!A.allFinite() || !ComputeEigenvalueBounds(A, &e)) {
    v.radius = SpectralRadius(A);  // +∞ if not finite, NaN if the eigen-solve fails
    v.radius_bound = std::numeric_limits<double>::infinity();
    SetVerdict(Verdict::kUnstable, &v);
    return v;
  }
  v.radius = SpectralRadius(A);
  v.radius_bound = RadiusBound(e, v.radius);
  const double band = tolerance + v.radius_bound;
  if (v.radius < 1.0 - band) {
    SetVerdict(Verdict::kStable, &v);
    return v;
  }
  if (v.radius > 1.0 + band) {
    SetVerdict(Verdict::kUnstable, &v);
    return v;
  }
  // Within the band: only structure decides. With a structural z = 1 (the computed eigenvalue
  // nearest 1), the others: all inside → marginal (and the 1 is simple, so no Jordan block).
  if (structural_unit) {
    Eigen::Index unit = 0;
    for (Eigen::Index k = 1; k < e.lambda.size(); ++k)
      if (std::abs(e.lambda(k) - 1.0) < std::abs(e.lambda(unit) - 1.0)) unit = k;
    if (std::abs(e.lambda(unit) - 1.0) <= band) {  // else not that structure: judged without it
      double upper = 0.0, lower = 0.0;
      RadiusBound(e, v.radius, unit, &upper, &lower);
      if (upper < 1.0 - tolerance) {
        v.structural = true;
        SetVerdict(Verdict::kStable, &v);
        return v;
      }
      if (lower > 1.0 + tolerance) {
        SetVerdict(Verdict::kUnstable, &v);
        return v;
      }
    }
  }
  if (HasJordanBlockAtOne(A)) {
    v.jordan_at_one = true;
    SetVerdict(Verdict::kUnstable, &v);
    return v;
  }
  SetVerdict(Verdict::kUndecided, &v);
  return v;
}

StabilityVerdict CombinePerMode(const std::vector<StabilityVerdict>& modes, double tolerance) {
  CheckTolerance(tolerance);
  StabilityVerdict v;
  v.criterion = StabilityCriterion::kPerMode;
  v.tolerance = tolerance;
  double upper = 0.0, lower = 0.0;
  bool unstable = false, undecided = false, structural = false, jordan = false;
  for (const StabilityVerdict& m : modes) {
    // NaN (a failed eigen-solve) must not pass: std::max(x, NaN) would drop it.
    v.radius = std::isnan(m.radius) || std::isnan(v.radius) ? std::numeric_limits<double>::quiet_NaN()
                                                            : std::max(v.radius, m.radius);
    upper = std::max(upper, m.radius + m.radius_bound);
    lower = std::max(lower, m.radius - m.radius_bound);
    unstable = unstable || m.verdict == Verdict::kUnstable;
    undecided = undecided || m.verdict == Verdict::kUndecided;
    structural = structural || m.structural;
    jordan = jordan || m.jordan_at_one;
  }
  v.radius_bound = std::isfinite(v.radius) ? std::max({upper - v.radius, v.radius - lower, 0.0})
                                           : std::numeric_limits<double>::infinity();
  if (unstable) {
    v.jordan_at_one = jordan;
    SetVerdict(Verdict::kUnstable, &v);
  } else if (undecided) {
    SetVerdict(Verdict::kUndecided, &v);
  } else {
    v.structural = structural;
    SetVerdict(Verdict::kStable, &v);
  }
  return v;
}

StabilityVerdict Assess(double radius, StabilityCriterion criterion, double tolerance, double radius_bound) {
  CheckTolerance(tolerance);
  if (!(radius_bound >= 0.0)) throw std::invalid_argument("radius_bound: expected a number >= 0");
  StabilityVerdict verdict;
  verdict.criterion = criterion;
  verdict.tolerance = tolerance;
  verdict.radius = radius;
  verdict.radius_bound = radius_bound;
  const double band = tolerance + radius_bound;
  // NaN and +∞ (a failed eigen-solve, a non-finite loop) are unstable.
  SetVerdict(radius < 1.0 - band ? Verdict::kStable
             : radius > 1.0 + band || !std::isfinite(radius) ? Verdict::kUnstable
                                                             : Verdict::kUndecided,
             &verdict);
  return verdict;
}

StabilityVerdict Assess(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A,
                        StabilityCriterion criterion, double tolerance) {
  CheckTolerance(tolerance);
  CheckModes(chain, A);
  if (criterion == StabilityCriterion::kPerMode) {
    std::vector<StabilityVerdict> modes;
    for (const auto& Ai : A) modes.push_back(AssessMatrix(Ai, criterion, tolerance));
    return CombinePerMode(modes, tolerance);
  }
  return AssessMeanSquare(chain, A, tolerance);
}

std::string Describe(const UncontrollableMode& u) {
  const std::complex<double> z = u.eigenvalue;
  std::string text = FormatNumber(z.real(), 12);
  if (z.imag() != 0.0) text += (z.imag() > 0 ? "+" : "-") + FormatNumber(std::abs(z.imag()), 12) + "i";
  return "mode " + std::to_string(u.mode + 1) + ": eigenvalue " + text + " (|z| = " + FormatNumber(std::abs(z), 6) +
         ") is uncontrollable (PBH); no gain can move it";
}

std::vector<UncontrollableMode> FindUncontrollableModes(const JumpLinearSystem& system,
                                                        double min_magnitude,
                                                        double rank_tolerance) {
  std::vector<UncontrollableMode> found;
  const Eigen::Index n = system.num_states();
  const Eigen::Index m = system.num_inputs();
  for (int i = 0; i < system.num_modes(); ++i) {
    Eigen::EigenSolver<Eigen::MatrixXd> eig(system.F(i), false);
    const Eigen::VectorXcd lambdas = eig.eigenvalues();
    std::vector<std::complex<double>> tested;
    for (Eigen::Index k = 0; k < lambdas.size(); ++k) {
      const std::complex<double> lambda = lambdas(k);
      if (std::abs(lambda) < min_magnitude) continue;
      bool repeated = false;
      for (const auto& t : tested) repeated = repeated || std::abs(t - lambda) <= 1e-9 * (1 + std::abs(t));
      if (repeated) continue;
      tested.push_back(lambda);
      // PBH: λ is uncontrollable iff rank [λI − F_i, B_i] < n.
      Eigen::MatrixXcd pbh(n, n + m);
      pbh.leftCols(n) = lambda * Eigen::MatrixXcd::Identity(n, n) - system.F(i).cast<std::complex<double>>();
      pbh.rightCols(m) = system.B(i).cast<std::complex<double>>();
      Eigen::JacobiSVD<Eigen::MatrixXcd> svd(pbh);
      const Eigen::VectorXd sigma = svd.singularValues();
      const double margin = sigma(sigma.size() - 1) / std::max(sigma(0), 1e-300);
      if (margin < rank_tolerance) found.push_back({i, lambda, margin});
    }
  }
  return found;
}

bool IsStructuralUnit(const UncontrollableMode& mode) {
  return std::abs(mode.eigenvalue.imag()) <= 1e-9 && std::abs(mode.eigenvalue.real() - 1.0) <= 1e-9;
}

ClosedLoopStability AssessClosedLoop(const JumpLinearSystem& system, const std::vector<Eigen::MatrixXd>& K,
                                     double tolerance) {
  CheckTolerance(tolerance);
  const std::vector<Eigen::MatrixXd> A = ClosedLoop(system, K);
  ClosedLoopStability result;
  result.uncontrollable = FindUncontrollableModes(system);
  for (int i = 0; i < system.num_modes(); ++i) {
    bool structural = false;
    for (const UncontrollableMode& u : result.uncontrollable) structural = structural || (u.mode == i && IsStructuralUnit(u));
    result.mode_verdict.push_back(AssessMatrix(A[i], StabilityCriterion::kPerMode, tolerance, structural));
    result.mode_radius.push_back(result.mode_verdict.back().radius);
  }
  result.per_mode = CombinePerMode(result.mode_verdict, tolerance);
  result.mean_square = AssessMeanSquare(system.chain(), A, tolerance);
  return result;
}

}  // namespace mjls::core
