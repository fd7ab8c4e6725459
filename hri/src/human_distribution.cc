#include "mjls/hri/human_distribution.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "mjls/core/format.h"
#include "checks.h"

namespace mjls::hri {
namespace {

const char* const kParameterNames[3] = {"J_h", "C_h", "K_h"};

double Scale(const Eigen::Matrix3d& M) { return std::max(1.0, M.cwiseAbs().maxCoeff()); }

Eigen::Vector3d LogOf(const HumanParameters& h) { return {std::log(h.J_h), std::log(h.C_h), std::log(h.K_h)}; }

}  // namespace

Eigen::Matrix3d HumanDistribution::Covariance(int mode) const {
  const HumanRelativeStd& r = session_relative_std;
  const Eigen::Vector3d day(std::log1p(r.J_h * r.J_h), std::log1p(r.C_h * r.C_h), std::log1p(r.K_h * r.K_h));
  return inflation * inflation * modes.at(static_cast<std::size_t>(mode)).log_covariance +
         Eigen::Matrix3d(day.asDiagonal());
}

void HumanDistribution::Validate(int num_modes) const {
  const std::string key = "robustness.human_distribution";
  if (static_cast<int>(modes.size()) != num_modes)
    throw std::invalid_argument(key + ": expected one entry per mode (" + std::to_string(num_modes) +
                                " modes, in mode order), got " + std::to_string(modes.size()));
  if (!(inflation >= 0.0) || !std::isfinite(inflation))
    throw std::invalid_argument("robustness.inflation: expected a finite number >= 0, got " +
                                core::FormatNumber(inflation));
  std::string why;
  if (!session_relative_std.IsValid(&why)) throw std::invalid_argument("robustness.session_relative_std." + why);
  for (int i = 0; i < num_modes; ++i) {
    const std::string where = internal::ItemKey(key, i);
    const HumanParameters& m = modes[static_cast<std::size_t>(i)].mean;
    internal::RequirePositive(m.J_h, where + ".mean.J_h");
    internal::RequirePositive(m.C_h, where + ".mean.C_h");
    internal::RequirePositive(m.K_h, where + ".mean.K_h");
    (void)CovarianceFactor(modes[static_cast<std::size_t>(i)].log_covariance, where + ".log_covariance");
    const Eigen::Matrix3d Sigma = Covariance(i);
    for (int k = 0; k < 3; ++k)
      if (!(Sigma(k, k) <= kMaxLogVariance))
        throw std::invalid_argument(where + ".log_covariance: expected a log variance of " + kParameterNames[k] +
                                    " (after inflation and session spread) <= " +
                                    core::FormatNumber(kMaxLogVariance) + ", got " + core::FormatNumber(Sigma(k, k)));
  }
}

Eigen::Matrix3d CovarianceFactor(const Eigen::Matrix3d& Sigma, const std::string& where) {
  if (!Sigma.allFinite()) throw std::invalid_argument(where + ": expected finite entries");
  const double scale = Scale(Sigma);
  if ((Sigma - Sigma.transpose()).cwiseAbs().maxCoeff() > kLogCovarianceSymmetry * scale)
    throw std::invalid_argument(where + ": expected a symmetric 3x3 matrix");
  const Eigen::Matrix3d S = 0.5 * (Sigma + Sigma.transpose());
  // Σ = Pᵀ L D Lᵀ P (pivoted, so a semidefinite Σ factors too): G = Pᵀ L D^{1/2}.
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(S);
  Eigen::Vector3d d = ldlt.vectorD();
  for (int k = 0; k < 3; ++k) {
    if (d(k) < -kLogCovarianceSemidefinite * scale)
      throw std::invalid_argument(where + ": expected a positive semidefinite matrix (an LDL^T pivot is " +
                                  core::FormatNumber(d(k)) + ")");
    d(k) = std::sqrt(std::max(d(k), 0.0));
  }
  const Eigen::Matrix3d L = ldlt.matrixL();
  const Eigen::Matrix3d LD = L * d.asDiagonal();
  return ldlt.transpositionsP().transpose() * LD;
}

HumanSampler::HumanSampler(std::vector<HumanParameters> nominal, const HumanRelativeStd& relative_std,
                           const HumanDistribution& distribution)
    : nominal_(std::move(nominal)), relative_std_(relative_std) {
  std::string why;
  if (!relative_std_.IsValid(&why)) throw std::invalid_argument("robustness.relative_std." + why);
  if (distribution.empty()) return;
  distribution.Validate(num_modes());
  for (int i = 0; i < num_modes(); ++i) {
    log_median_.push_back(LogOf(distribution.modes[static_cast<std::size_t>(i)].mean));
    factor_.push_back(CovarianceFactor(distribution.Covariance(i),
                                       internal::ItemKey("robustness.human_distribution", i) + ".log_covariance"));
  }
}

std::vector<HumanParameters> HumanSampler::Draw(std::mt19937_64& stream) const {
  std::vector<HumanParameters> humans;
  humans.reserve(nominal_.size());
  if (factor_.empty()) {
    // Modes drawn one after the other from the plant's own stream: independent
    // perturbations of each mode (eq. 23), reproducible from the stream's seed.
    for (const HumanParameters& h : nominal_) humans.push_back(PerturbHuman(h, relative_std_, stream));
    return humans;
  }
  for (std::size_t i = 0; i < factor_.size(); ++i) {
    std::normal_distribution<double> normal(0.0, 1.0);  // fresh per mode: no cached draw carries over
    Eigen::Vector3d z;
    for (int k = 0; k < 3; ++k) z(k) = normal(stream);
    const Eigen::Vector3d theta = (log_median_[i] + factor_[i] * z).array().exp();
    humans.push_back(HumanParameters{theta(0), theta(1), theta(2)});
  }
  return humans;
}

std::vector<HumanParameters> PerturbedPlant(const HumanSampler& sampler, std::uint64_t seed, std::uint64_t index) {
  std::mt19937_64 stream = PlantStream(seed, index);
  return sampler.Draw(stream);
}

}  // namespace mjls::hri
