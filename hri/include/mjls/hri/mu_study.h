#pragma once

// The RR-DMJLS penalty study: the robust regulator's gains on the derived
// uncertainty (uncertainty_bound.h) for a list of μ, each compared with the
// published RR-DMJLS gains (paper Table 5) and with LQR-DMJLS. The paper's μ
// and uncertainty (its Table 4) are not available, and with one uncertainty
// row μ → ∞ forces E_F + E_B K = 0 whatever Q and R are, so μ is a design
// choice; the study shows where it moves the gains.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/types.h"
#include "mjls/hri/published.h"
#include "mjls/hri/scenario.h"
#include "mjls/hri/uncertainty_bound.h"

namespace mjls::hri {

/// One μ of the study.
struct MuStudyRow {
  double mu = 0.0;
  /// Of the RR-DMJLS recursion with uncertainty (kHorizonReached when all N
  /// steps were taken); its message says why when no gains came back.
  core::Termination termination = core::Termination::kHorizonReached;
  std::string message;
  /// K_i (1×4 per mode, u = K x); empty when the recursion returned no gains,
  /// and then the numbers below are left at their defaults.
  std::vector<Eigen::MatrixXd> K;
  /// ||E_F,i + E_B,i K_i||_F per mode: the gain of the uncertainty channel,
  /// 0 in the exact limit μ = ∞.
  std::vector<double> uncertainty_gain;
  /// r_σ(F_i + B_i K_i) per mode and the mean-square radius r_σ(𝒯) of the
  /// nominal closed loop with K_v = B_v = 0.
  std::vector<double> mode_radii;
  double mss_radius = 0.0;
  /// max over modes and entries of |K − K_pub| / max(|K_pub|, half unit), K_pub from Table 5.
  double table5_distance = 0.0;
  /// max_i max|K_i(H = 0) − K_i^LQR| / max|K_i^LQR|: RR-DMJLS with zero
  /// uncertainty at this μ against LQR-DMJLS (→ 0 once μ dominates P(N); the
  /// two coincide in the limit μ = ∞).
  double rr_without_uncertainty_vs_lqr = std::numeric_limits<double>::infinity();
  /// Smallest reciprocal condition estimate of the RR block matrix.
  double min_rcond = 1.0;
};

struct MuStudyResult {
  /// The derived uncertainty per mode (DeriveSrparUncertaintyReport).
  std::vector<ModeUncertaintyReport> uncertainty;
  /// One row per μ, in the order given.
  std::vector<MuStudyRow> rows;
};

/// For each μ: RR-DMJLS (α = rr.alpha, exactly lqr.horizon steps from
/// P_i(N) = lqr.terminal · I₄, the scenario's Q, R) on the nominal plant with
/// the uncertainty DeriveSrparUncertaintyReport derives from the robustness
/// spread with the rr.bound options (whatever rr.uncertainty says: the study is
/// of the derived uncertainty); the same recursion with H = 0; and LQR-DMJLS
/// with the same horizon. `mu`: at least one value, each > 0 (+∞ = the exact
/// limit). `table5`: per mode [K1 K2 K3 K_int] with half units, one row per
/// mode of the scenario. Throws std::invalid_argument naming the field for an
/// invalid scenario, μ list or table; a recursion that fails is reported in
/// its row.
[[nodiscard]] MuStudyResult RunMuStudy(const Scenario& scenario, const std::vector<double>& mu,
                                       const std::vector<std::vector<PublishedNumber>>& table5);

}  // namespace mjls::hri
