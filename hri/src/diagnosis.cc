#include "mjls/hri/diagnosis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mjls/core/format.h"

namespace mjls::hri {
namespace {

// Columns of the augmented state x = [Ḟ_s, F_s, φ_l, x_int] (eq. 22).
constexpr int kLoadAngle = 2;
constexpr int kIntegral = 3;
constexpr int kStates = 4;

bool InRange(double value, double lo, double hi) { return std::isfinite(value) && value >= lo && value <= hi; }

NominalClosedLoop ClosedLoopOf(const core::JumpLinearSystem& nominal, const std::vector<Eigen::MatrixXd>& K,
                               double tolerance) {
  if (K.empty()) return {};
  const core::ClosedLoopStability loop = core::AssessClosedLoop(nominal, K, tolerance);
  return NominalClosedLoop{loop.mode_radius, loop.mean_square.radius, loop.mode_verdict, loop.per_mode,
                           loop.mean_square};
}

void CheckGains(const std::vector<Eigen::MatrixXd>& lqr, const std::vector<Eigen::MatrixXd>& rr) {
  if (rr.size() != lqr.size())
    throw std::invalid_argument("DiagnoseDesign: expected RR-DMJLS gains for the " + std::to_string(lqr.size()) +
                                " modes of LQR-DMJLS, got " + std::to_string(rr.size()));
  for (std::size_t i = 0; i < rr.size(); ++i)
    if (rr[i].rows() != 1 || rr[i].cols() != kStates || lqr[i].rows() != 1 || lqr[i].cols() != kStates)
      throw std::invalid_argument("DiagnoseDesign: expected 1x4 gains [K1 K2 K3 K_int] in mode " +
                                  std::to_string(i + 1));
}

// ‖E_F‖ sets the scale of "zero": a column is zero when it is negligible next to 1 or to E_F.
bool SparesLoadAngleAndIntegral(const std::vector<core::ModeUncertainty>& uncertainty, double zero_column) {
  if (uncertainty.empty()) return false;
  for (const auto& u : uncertainty) {
    if (u.E_F.cols() != kStates) return false;
    const double zero = zero_column * std::max(1.0, u.E_F.norm());
    if (!u.E_F.col(kLoadAngle).isZero(zero) || !u.E_F.col(kIntegral).isZero(zero)) return false;
  }
  return true;
}

}  // namespace

bool DiagnosisOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& field, const std::string& expected, double value) {
    if (why != nullptr) *why = field + ": expected " + expected + ", got " + core::FormatNumber(value);
    return false;
  };
  if (!InRange(integral_ratio, 0.0, 1.0)) return fail("integral_ratio", "a number in [0, 1]", integral_ratio);
  const double inf = std::numeric_limits<double>::max();
  if (!InRange(zero_column, 0.0, inf)) return fail("zero_column", "a finite number >= 0", zero_column);
  if (!InRange(marginal_band, 0.0, inf)) return fail("marginal_band", "a finite number >= 0", marginal_band);
  if (!InRange(sampling_sigmas, 0.0, inf)) return fail("sampling_sigmas", "a finite number >= 0", sampling_sigmas);
  return true;
}

NominalAnalysis AnalyzeNominal(const Scenario& scenario, const ScenarioDesign& design) {
  const core::JumpLinearSystem nominal = NominalSystem(scenario, false);
  NominalAnalysis analysis;
  analysis.uncontrollable = core::FindUncontrollableModes(nominal);
  analysis.lqr = ClosedLoopOf(nominal, design.lqr.K, scenario.robustness.tolerance);
  analysis.rr = ClosedLoopOf(nominal, design.rr.K, scenario.robustness.tolerance);
  return analysis;
}

DesignDiagnosis DiagnoseDesign(const ScenarioDesign& design, const NominalAnalysis& nominal, double tolerance,
                               const DiagnosisOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("DiagnosisOptions." + why);
  if (!(tolerance >= 0.0)) throw std::invalid_argument("DiagnoseDesign: expected a tolerance >= 0");
  DesignDiagnosis d;
  const auto& rr = design.rr.K;
  const auto& lqr = design.lqr.K;
  if (rr.empty()) {
    d.integral_ratio = std::numeric_limits<double>::quiet_NaN();
    return d;
  }
  CheckGains(lqr, rr);
  d.rr_without_integral_action = true;
  for (std::size_t i = 0; i < rr.size(); ++i) {
    const double ours = std::abs(rr[i](0, kIntegral));
    const double reference = std::abs(lqr[i](0, kIntegral));
    d.integral_ratio = std::max(d.integral_ratio, ours / reference);
    d.rr_without_integral_action = d.rr_without_integral_action && ours < options.integral_ratio * reference;
  }
  d.uncertainty_spares_phi_l_and_x_int = SparesLoadAngleAndIntegral(design.uncertainty, options.zero_column);
  // Not decided stable (unstable, or undecided in double precision) under the paper's criterion.
  d.rr_unstable_on_nominal = !nominal.rr.mode_radius.empty() && !nominal.rr.per_mode.stable;
  return d;
}

long long CountMarginalMeanSquare(const RobustnessResult& result, const DiagnosisOptions& options) {
  if (result.mss_radius.empty() && result.marginal_mss >= 0) {
    if (result.marginal_band != options.marginal_band)
      throw std::invalid_argument("CountMarginalMeanSquare: the study counted marginal radii for marginal_band " +
                                  std::to_string(result.marginal_band) + ", not " +
                                  std::to_string(options.marginal_band));
    return result.marginal_mss;
  }
  long long marginal = 0;
  for (double radius : result.mss_radius)
    marginal += radius >= 1.0 - result.tolerance && radius <= 1.0 + options.marginal_band;
  return marginal;
}

std::vector<double> PerModeStableFractionByB_v(const RobustnessResult& result) {
  if (result.grid.size() != static_cast<std::size_t>(result.num_points()) || result.grid_K < 1)
    throw std::invalid_argument("PerModeStableFractionByB_v: expected grid_K x grid_B grid points");
  std::vector<double> fraction(result.grid_B, 0.0);
  for (int iB = 0; iB < result.grid_B; ++iB) {
    double sum = 0.0;
    for (int iK = 0; iK < result.grid_K; ++iK) sum += result.grid[iK * result.grid_B + iB].per_mode_stable_fraction;
    fraction[iB] = sum / result.grid_K;
  }
  return fraction;
}

namespace {

const std::vector<double>& PlantFractions(const RobustnessResult& result, core::StabilityCriterion criterion) {
  return criterion == core::StabilityCriterion::kPerMode ? result.plant_per_mode_stable_fraction
                                                         : result.plant_mss_stable_fraction;
}

double StudyFraction(const RobustnessResult& result, core::StabilityCriterion criterion) {
  return criterion == core::StabilityCriterion::kPerMode ? result.per_mode_stable_fraction
                                                         : result.mss_stable_fraction;
}

// Sample variance of the per-plant fractions (NaN below 2 plants).
double PlantVariance(const RobustnessResult& result, core::StabilityCriterion criterion) {
  const std::vector<double>& f = PlantFractions(result, criterion);
  if (f.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double mean = 0.0;
  for (double x : f) mean += x;
  mean /= static_cast<double>(f.size());
  double sum = 0.0;
  for (double x : f) sum += (x - mean) * (x - mean);
  return sum / static_cast<double>(f.size() - 1);
}

}  // namespace

double StableFractionStandardError(const RobustnessResult& result, core::StabilityCriterion criterion) {
  return std::sqrt(PlantVariance(result, criterion) / static_cast<double>(PlantFractions(result, criterion).size()));
}

FractionComparison CompareFraction(const RobustnessResult& result, core::StabilityCriterion criterion,
                                   const PublishedNumber& published, int published_plants,
                                   const DiagnosisOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("DiagnosisOptions." + why);
  if (published_plants < 1) throw std::invalid_argument("CompareFraction: expected published_plants >= 1");
  FractionComparison c;
  c.ours = StudyFraction(result, criterion);
  c.difference = c.ours - published.value;
  const double plants = static_cast<double>(PlantFractions(result, criterion).size());
  c.standard_error = std::sqrt(PlantVariance(result, criterion) * (1.0 / plants + 1.0 / published_plants));
  // Without a variance (fewer than 2 plants) only the rounding counts.
  const double sampling = std::isfinite(c.standard_error) ? options.sampling_sigmas * c.standard_error : 0.0;
  c.agrees = std::abs(c.difference) <= published.half_unit * (1.0 + 1e-12) + sampling;
  return c;
}

InteractionDiagnosis DiagnoseInteraction(const InteractionResult& result, double sample_time) {
  if (!(sample_time > 0.0) || !std::isfinite(sample_time))
    throw std::invalid_argument("DiagnoseInteraction: expected a sample time > 0, got " +
                                core::FormatNumber(sample_time));
  InteractionDiagnosis d;
  d.diverged = !result.finite;
  if (d.diverged) d.diverged_after = static_cast<double>(result.time.size()) * sample_time;
  return d;
}

}  // namespace mjls::hri
