#pragma once

// The numbers the source paper publishes, as data (read from
// reference/paper_results.yaml by the command line; never typed into code).
// Every number keeps half a unit of its last printed digit, so a comparison
// can say "within rounding" (|ours − published| ≤ half_unit).

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/types.h"
#include "mjls/hri/srpar.h"

namespace mjls::hri {

/// A published number and its rounding: "−5.60" is {−5.6, 0.005}.
struct PublishedNumber {
  double value = 0.0;
  double half_unit = 0.0;
  bool WithinRounding(double ours) const;
};

/// Half a unit of the last digit of `text` as printed ("−5.60" → 0.005,
/// "239.8" → 0.05, "1.5e3" → 50). Throws std::invalid_argument unless `text`
/// is a decimal number.
double HalfUnitOfLastDigit(const std::string& text);
/// {std::stod(text), HalfUnitOfLastDigit(text)}.
PublishedNumber ParsePublishedNumber(const std::string& text);

struct PublishedResults {
  double sample_time = 0.0;                  ///< Section 5.2 [s]
  std::vector<HumanParameters> human_modes;  ///< Table 1 (θ = 1 active, θ = 2 passive)
  Eigen::MatrixXd transition;                ///< Table 2
  Eigen::VectorXd Q_diag;                    ///< Table 2
  double R = 0.0;                            ///< Table 2
  double terminal = 0.0;                     ///< Table 2: P_i(N) = terminal · I₄
  /// Table 3 (LQR-DMJLS) and Table 5 (RR-DMJLS): per mode [K1 K2 K3 K_int], u = K x.
  std::vector<std::vector<PublishedNumber>> lqr_gains;
  std::vector<std::vector<PublishedNumber>> rr_gains;
  /// Section 6.
  int plants_per_mode = 0;
  HumanRelativeStd relative_std;
  double K_v[2] = {0.0, 0.0};
  double B_v[2] = {0.0, 0.0};
  double epsilon = 0.0;
  PublishedNumber lqr_minimal_fraction, lqr_variable_fraction;
  PublishedNumber rr_minimal_fraction, rr_variable_fraction;
  /// Section 6.1: the interaction test and its RMS stiffness and damping (eqs. 24–25).
  core::DesignMethod interaction_controller = core::DesignMethod::kRobust;
  double interaction_K_v = 0.0;
  double interaction_B_v = 0.0;
  PublishedNumber K_r, B_r;
  /// What the available text does not give (e.g. the robot's Table I).
  std::vector<std::string> unknown_here;

  /// Gains as matrices (one 1×4 per mode), values only.
  static std::vector<Eigen::MatrixXd> Values(const std::vector<std::vector<PublishedNumber>>& gains);
};

}  // namespace mjls::hri
