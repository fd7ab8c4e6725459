#include "mjls/hri/uncertainty_bound.h"

// Derived RR-DMJLS uncertainty (ours; the paper's Table 4 is unavailable).
//
// For mode i with nominal discrete plant (F, B) and S perturbed plants
// (F_j, B_j), D_j = [F_j − F, B_j − B] ∈ ℝ^{n×(n+m)} (n = 4, m = 1). The
// integrator row of eq. (22) is [C_a T_s, 1] for every human, so row 4 of D_j
// is exactly zero and only the first three rows are modelled.
//
// Structure. Let G_L = Σ_j D_j D_jᵀ and G_R = Σ_j D_jᵀ D_j; their top
// eigenvectors are the top left/right singular vectors of the horizontally
// and vertically stacked deviations. U ∈ ℝ^{3×q} and V ∈ ℝ^{(n+m)×l} keep the
// q resp. l dominant ones. Every D_j is then approximated in the structure as
//   D_j ≈ U C_j Vᵀ,  C_j = Uᵀ D_j V  (the orthogonal projection),
// and with γ the coverage-quantile of ||C_j||₂ (times `inflation`),
//   H = √γ U,  [E_F E_B] = √γ Vᵀ,  Δ_j = C_j / γ,
// so U C_j Vᵀ = H Δ_j [E_F E_B] with ||Δ_j||₂ ≤ 1 for the covered plants. γ is
// the smallest scale with that property for the chosen U, V (the "smallest
// structured bound" covering the sample); the split of γ between H and E is
// balanced (||H||₂ = ||E||₂ = √γ). Only the product μ H Hᵀ enters λ, so
// another split is a different μ.
//
// The SVD is not scale-invariant: the states are in N/s, N, rad, N·s and the
// input in rad/s, and the direction follows the largest entries. What the
// structure misses is reported (captured_energy, max_unmodelled).

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "checks.h"

namespace mjls::hri {
namespace {

constexpr int kUncertainRows = 3;  // Ḟ_s, F_s, φ_l

// Top-k eigenvectors (largest eigenvalues first) of a symmetric PSD matrix.
Eigen::MatrixXd TopEigenvectors(const Eigen::MatrixXd& G, int k) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G);
  const Eigen::Index n = G.rows();
  Eigen::MatrixXd out(n, k);
  for (int c = 0; c < k; ++c) out.col(c) = eig.eigenvectors().col(n - 1 - c);
  // Fix the sign for reproducibility: the largest-magnitude entry positive.
  for (int c = 0; c < k; ++c) {
    Eigen::Index r = 0;
    out.col(c).cwiseAbs().maxCoeff(&r);
    if (out(r, c) < 0.0) out.col(c) *= -1.0;
  }
  return out;
}

double SpectralNorm(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return 0.0;
  if (M.size() == 1) return std::abs(M(0, 0));
  return Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues()(0);
}

}  // namespace

bool UncertaintyBoundOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (samples < 1 || samples > kMaxSamples)
    return fail("samples: expected 1.." + std::to_string(kMaxSamples) + ", got " + std::to_string(samples));
  if (!(coverage > 0.0) || !(coverage <= 1.0))
    return fail("coverage: expected a number in (0, 1], got " + std::to_string(coverage));
  if (!(inflation >= 1.0) || !std::isfinite(inflation))
    return fail("inflation: expected a finite number >= 1, got " + std::to_string(inflation));
  if (rank_H < 1 || rank_H > kUncertainRows)
    return fail("rank_H: expected 1..3, got " + std::to_string(rank_H));
  if (rank_E < 1 || rank_E > 5) return fail("rank_E: expected 1..5, got " + std::to_string(rank_E));
  return true;
}

namespace {

// The options, the robot and the nominal humans, checked as both overloads need them.
void CheckDerivationInputs(const RobotParameters& robot, const std::vector<HumanParameters>& nominal,
                           const UncertaintyBoundOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  robot.Validate();
  if (nominal.empty()) throw std::invalid_argument("human_modes: expected at least one mode");
  for (std::size_t i = 0; i < nominal.size(); ++i)
    nominal[i].Validate(internal::ItemKey("human_modes", static_cast<int>(i)));
}

}  // namespace

std::vector<ModeUncertaintyReport> DeriveSrparUncertaintyReport(
    const RobotParameters& robot, const std::vector<HumanParameters>& nominal,
    const HumanRelativeStd& relative_std, double sample_time,
    const UncertaintyBoundOptions& options) {
  // The checks in the order of the sampler overload, relative_std last (its messages unchanged).
  CheckDerivationInputs(robot, nominal, options);
  std::string why;
  if (!relative_std.IsValid(&why)) throw std::invalid_argument("robustness.relative_std." + why);
  return DeriveSrparUncertaintyReport(robot, nominal, HumanSampler(nominal, relative_std), sample_time, options);
}

std::vector<ModeUncertaintyReport> DeriveSrparUncertaintyReport(
    const RobotParameters& robot, const std::vector<HumanParameters>& nominal, const HumanSampler& sampler,
    double sample_time, const UncertaintyBoundOptions& options) {
  CheckDerivationInputs(robot, nominal, options);
  if (sampler.num_modes() != static_cast<int>(nominal.size()))
    throw std::invalid_argument("robustness.human_distribution: expected one entry per mode (" +
                                std::to_string(nominal.size()) + " modes), got " +
                                std::to_string(sampler.num_modes()));
  if (!(sample_time > 0.0) || !std::isfinite(sample_time))
    throw std::invalid_argument("sample_time: expected a positive finite number");

  const int s = static_cast<int>(nominal.size());
  const int S = options.samples;
  std::vector<SrparDiscrete> nominal_plants;
  for (const auto& h : nominal) nominal_plants.push_back(BuildSrparDiscrete(robot, h, sample_time));
  const Eigen::Index n = nominal_plants[0].F.rows();
  const Eigen::Index m = nominal_plants[0].B.cols();

  // Deviations, plant by plant (both modes of plant j from stream j).
  std::vector<std::vector<Eigen::MatrixXd>> D(s, std::vector<Eigen::MatrixXd>(S));
  for (int j = 0; j < S; ++j) {
    const std::vector<HumanParameters> humans = PerturbedPlant(sampler, options.seed, static_cast<std::uint64_t>(j));
    for (int i = 0; i < s; ++i) {
      const SrparDiscrete p = BuildSrparDiscrete(robot, humans[i], sample_time);
      Eigen::MatrixXd Dj(n, n + m);
      Dj << p.F - nominal_plants[i].F, p.B - nominal_plants[i].B;
      D[i][j] = Dj.topRows(kUncertainRows);
    }
  }

  std::vector<ModeUncertaintyReport> reports(s);
  const int q = options.rank_H;
  const int l = options.rank_E;
  for (int i = 0; i < s; ++i) {
    Eigen::MatrixXd G_L = Eigen::MatrixXd::Zero(kUncertainRows, kUncertainRows);
    Eigen::MatrixXd G_R = Eigen::MatrixXd::Zero(n + m, n + m);
    double total_energy = 0.0, largest = 0.0;
    for (const auto& Dj : D[i]) {
      G_L += Dj * Dj.transpose();
      G_R += Dj.transpose() * Dj;
      total_energy += Dj.squaredNorm();
      largest = std::max(largest, SpectralNorm(Dj));
    }
    const Eigen::MatrixXd U = TopEigenvectors(G_L, q);  // 3×q
    const Eigen::MatrixXd V = TopEigenvectors(G_R, l);  // (n+m)×l

    std::vector<double> norms(S);
    double captured = 0.0, unmodelled = 0.0;
    for (int j = 0; j < S; ++j) {
      const Eigen::MatrixXd C = U.transpose() * D[i][j] * V;
      norms[j] = SpectralNorm(C);
      const Eigen::MatrixXd structured = U * C * V.transpose();
      captured += structured.squaredNorm();
      unmodelled = std::max(unmodelled, SpectralNorm(D[i][j] - structured));
    }
    std::vector<double> sorted = norms;
    std::sort(sorted.begin(), sorted.end());
    const int index = std::clamp(static_cast<int>(std::ceil(options.coverage * S)) - 1, 0, S - 1);
    const double gamma = sorted[index] * options.inflation;

    ModeUncertaintyReport& r = reports[i];
    r.gamma = gamma;
    const double root = std::sqrt(gamma);
    r.uncertainty.H = Eigen::MatrixXd::Zero(n, q);
    r.uncertainty.H.topRows(kUncertainRows) = root * U;
    const Eigen::MatrixXd E = root * V.transpose();  // l×(n+m)
    r.uncertainty.E_F = E.leftCols(n);
    r.uncertainty.E_B = E.rightCols(m);
    r.delta_norms.resize(S);
    int covered = 0;
    for (int j = 0; j < S; ++j) {
      r.delta_norms[j] = gamma > 0.0 ? norms[j] / gamma : 0.0;
      covered += r.delta_norms[j] <= 1.0 ? 1 : 0;
    }
    r.covered = static_cast<double>(covered) / S;
    r.captured_energy = total_energy > 0.0 ? captured / total_energy : 1.0;
    r.max_unmodelled = largest > 0.0 ? unmodelled / largest : 0.0;
  }
  return reports;
}

std::vector<core::ModeUncertainty> DeriveSrparUncertainty(const RobotParameters& robot,
                                                    const std::vector<HumanParameters>& nominal,
                                                    const HumanRelativeStd& relative_std,
                                                    double sample_time,
                                                    const UncertaintyBoundOptions& options) {
  std::vector<core::ModeUncertainty> out;
  for (auto& r : DeriveSrparUncertaintyReport(robot, nominal, relative_std, sample_time, options))
    out.push_back(std::move(r.uncertainty));
  return out;
}

double RequiredDeltaNorm(const core::ModeUncertainty& u, const Eigen::MatrixXd& D) {
  Eigen::MatrixXd E(u.E_F.rows(), u.E_F.cols() + u.E_B.cols());
  E << u.E_F, u.E_B;
  if (D.rows() != u.H.rows() || D.cols() != E.cols())
    throw std::invalid_argument("RequiredDeltaNorm: D must be " + std::to_string(u.H.rows()) + "x" +
                                std::to_string(E.cols()));
  const Eigen::MatrixXd H_pinv = u.H.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::MatrixXd E_pinv = E.completeOrthogonalDecomposition().pseudoInverse();
  return SpectralNorm(H_pinv * D * E_pinv);
}

}  // namespace mjls::hri
