#include "mjls/core/stability.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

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

StabilityVerdict Assess(double radius, StabilityCriterion criterion, double tolerance) {
  if (!(tolerance >= 0.0)) throw std::invalid_argument("tolerance: expected a number >= 0");
  StabilityVerdict verdict;
  verdict.criterion = criterion;
  verdict.tolerance = tolerance;
  verdict.radius = radius;
  // The paper's per-mode test is "≤ 1" (its model has a structural eigenvalue
  // at exactly 1); mean-square stability needs a strict margin below 1.
  verdict.stable = criterion == StabilityCriterion::kPerMode ? radius <= 1.0 + tolerance
                                                             : radius < 1.0 - tolerance;
  return verdict;
}

StabilityVerdict Assess(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& A,
                        StabilityCriterion criterion, double tolerance) {
  double radius = 0.0;
  if (criterion == StabilityCriterion::kPerMode) {
    CheckModes(chain, A);
    for (double r : ModeSpectralRadii(A)) radius = std::max(radius, r);
  } else {
    radius = MeanSquareRadius(chain, A);
  }
  return Assess(radius, criterion, tolerance);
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

ClosedLoopStability AssessClosedLoop(const JumpLinearSystem& system, const std::vector<Eigen::MatrixXd>& K,
                                     double tolerance) {
  const std::vector<Eigen::MatrixXd> A = ClosedLoop(system, K);
  ClosedLoopStability result;
  result.mode_radius = ModeSpectralRadii(A);
  double worst = 0.0;
  // A NaN radius (a failed eigensolver) must not pass as stable; std::max(x, NaN)
  // would drop it, std::max(NaN, x) keeps it.
  for (double r : result.mode_radius) worst = std::isnan(r) ? r : std::max(worst, r);
  result.per_mode = Assess(worst, StabilityCriterion::kPerMode, tolerance);
  result.mean_square = Assess(MeanSquareRadius(system.chain(), A), StabilityCriterion::kMeanSquare, tolerance);
  result.uncontrollable = FindUncontrollableModes(system);
  return result;
}

}  // namespace mjls::core
