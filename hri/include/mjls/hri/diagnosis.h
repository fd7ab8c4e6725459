#pragma once

// Diagnoses of a scenario's designs and studies: the findings a reproduction
// report explains (RR-DMJLS without integral action, gains that fail on the
// nominal plant, mean-square radii at the structural z = 1 mode, a diverged
// interaction run, a stable fraction that agrees with the published one within
// rounding and sampling error,
// where on the K_v × B_v grid the loop is unstable).
// Numbers and verdicts only, with their thresholds as documented options; the
// wording is the command line's.

#include <string>
#include <vector>

#include "mjls/core/stability.h"
#include "mjls/hri/design.h"
#include "mjls/hri/interaction.h"
#include "mjls/hri/published.h"
#include "mjls/hri/robustness.h"
#include "mjls/hri/scenario.h"

namespace mjls::hri {

/// Thresholds of the diagnoses. Defaults are the ones the reproduction report states.
struct DiagnosisOptions {
  /// RR-DMJLS has no integral action when |K_int(RR)| < integral_ratio · |K_int(LQR)|
  /// in every mode (default: below 0.1 % of LQR-DMJLS's). In [0, 1].
  double integral_ratio = 1e-3;
  /// An E_F column is zero when every entry is ≤ zero_column · max(1, ‖E_F‖_F). ≥ 0.
  double zero_column = 1e-12;
  /// A mean-square radius in [1 − tolerance, 1 + marginal_band] is marginal: the
  /// structural z = 1 mode (DESIGN.md), which the strict "< 1 − tol" verdict calls unstable. ≥ 0.
  double marginal_band = 1e-6;
  /// A stable fraction agrees with a published one when the difference is within
  /// the published rounding plus sampling_sigmas standard errors of the
  /// difference of the two samples (CompareFraction). ≥ 0.
  double sampling_sigmas = 3.0;

  /// False (with the field named in *why, if given) unless every threshold is finite and in range.
  bool IsValid(std::string* why) const;
};

/// The nominal closed loop x_{k+1} = (F_i + B_i K_i) x_k, without the impedance loop (K_v = B_v = 0).
struct NominalClosedLoop {
  std::vector<double> mode_radius;  ///< r_σ(F_i + B_i K_i), one per mode; empty without gains
  double mss_radius = 0.0;          ///< r_σ(𝒯) of the same loop
  /// core::AssessClosedLoop's three-valued verdicts of the same loop (with the plant's structural z = 1).
  std::vector<core::StabilityVerdict> mode_verdict;
  core::StabilityVerdict per_mode, mean_square;
};

/// Structural facts of a scenario's nominal plant (eqs. 20–22) and of both designs on it.
struct NominalAnalysis {
  /// Eigenvalues of the nominal F_i with |z| ≥ 1 that no gain can move (PBH test).
  std::vector<core::UncontrollableMode> uncontrollable;
  NominalClosedLoop lqr;
  NominalClosedLoop rr;  ///< empty when the design has no RR-DMJLS gains
};

/// PBH test of the nominal (F_i, B_i) and the closed-loop radii of design.lqr.K
/// and design.rr.K on the nominal plant. Throws std::invalid_argument for an
/// invalid scenario or gains of the wrong size.
[[nodiscard]] NominalAnalysis AnalyzeNominal(const Scenario& scenario, const ScenarioDesign& design);

/// What the RR-DMJLS gains of a design show against its LQR-DMJLS gains.
/// Every verdict is false when the design has no RR gains.
struct DesignDiagnosis {
  /// max_i |K_int,i(RR)| / |K_int,i(LQR)| over the modes (NaN without RR gains).
  double integral_ratio = 0.0;
  /// |K_int(RR)| < options.integral_ratio · |K_int(LQR)| in every mode: the force
  /// reference F_d has no path to the motor.
  bool rr_without_integral_action = false;
  /// Every mode's E_F has zero φ_l and x_int columns (the human parameters enter
  /// only the first row of F), so a large μ drives E_F + E_B K → 0, i.e.
  /// K3 = K_int = 0 (DESIGN.md, RR-DMJLS).
  bool uncertainty_spares_phi_l_and_x_int = false;
  /// The RR gains are not per-mode stable on the nominal plant:
  /// max_i r_σ(F_i + B_i K_i) > 1 + tolerance (the paper's eq. 19).
  bool rr_unstable_on_nominal = false;
};

/// Diagnoses `design` (as returned by DesignControllers) with `nominal` =
/// AnalyzeNominal(scenario, design) and the scenario's verdict tolerance.
/// Throws std::invalid_argument for invalid options, a negative tolerance, or
/// RR and LQR gains that do not match (modes, 1×4 per mode).
[[nodiscard]] DesignDiagnosis DiagnoseDesign(const ScenarioDesign& design, const NominalAnalysis& nominal,
                                             double tolerance, const DiagnosisOptions& options = {});

/// Tests of a study whose mean-square radius is marginal:
/// 1 − result.tolerance ≤ r_σ(𝒯) ≤ 1 + options.marginal_band. From the
/// per-test radii (RobustnessOptions::keep_radii), or the study's own count
/// (RobustnessOptions::histogram_bins; throws std::invalid_argument if it was
/// counted for another band); 0 without either.
[[nodiscard]] long long CountMarginalMeanSquare(const RobustnessResult& result,
                                                const DiagnosisOptions& options = {});

/// Per B_v of the grid (result.B_v_values), the per-mode stable fraction of the
/// grid points averaged over K_v: where on the grid instability sits (the paper,
/// Section 6: "instability occurs for big values of B_v"). grid_B entries.
[[nodiscard]] std::vector<double> PerModeStableFractionByB_v(const RobustnessResult& result);

/// The sampling standard error of a study's stable fraction under `criterion`:
/// the plants are independent draws, the grid points of one plant are not, so
/// SE = sqrt(Var(f_p) / plants), f_p = the plant's stable fraction over the grid
/// (RobustnessResult::plant_*; sample variance). NaN with fewer than 2 plants.
[[nodiscard]] double StableFractionStandardError(const RobustnessResult& result, core::StabilityCriterion criterion);

/// A study's stable fraction against a published one.
struct FractionComparison {
  double ours = 0.0;
  double difference = 0.0;  ///< ours − published
  /// Of the difference: sqrt(Var(f_p) · (1/plants + 1/published_plants)), both
  /// samples drawn from the same distribution if they agree (Var(f_p) is ours).
  double standard_error = 0.0;
  /// |difference| ≤ published half unit + sampling_sigmas · standard_error.
  bool agrees = false;
};

/// Compares result's fraction under `criterion` with `published`, itself the
/// fraction of a sample of `published_plants` (≥ 1) plants. Throws
/// std::invalid_argument for invalid options or published_plants < 1.
[[nodiscard]] FractionComparison CompareFraction(const RobustnessResult& result, core::StabilityCriterion criterion,
                                                 const PublishedNumber& published, int published_plants,
                                                 const DiagnosisOptions& options = {});

/// Whether an interaction run blew up, and when.
struct InteractionDiagnosis {
  bool diverged = false;  ///< the state left the finite range (InteractionResult::finite = false)
  /// Simulated time before the run stopped [s]: samples × T_s; 0 when it did not diverge.
  double diverged_after = 0.0;
};

/// `result` of SimulateInteraction run with sample time `sample_time` [s] (> 0).
[[nodiscard]] InteractionDiagnosis DiagnoseInteraction(const InteractionResult& result, double sample_time);

}  // namespace mjls::hri
