#pragma once

// Calibration of the SRPAR robot constants (Jutinico et al. 2017, Table I, not
// available here) so that LQR-DMJLS on the model of paper eqs. (20)–(22)
// reproduces the published Table 3 gains. Ceres least squares in
// log-parameters with bounds, numeric (central) derivatives through the
// backward recursion, several starting points. The fitted values are ours —
// they are whatever makes the model reproduce Table 3, not the paper's robot.
// The published numbers come in as data (hri::PublishedResults), never typed here.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/progress.h"
#include "mjls/hri/published.h"
#include "mjls/hri/srpar.h"

namespace mjls::identification {

/// The robot constants a calibration can free: hri::RobotParameter.
using hri::RobotParameter;

/// Which robot parameters the gains can determine. The model depends on the
/// ten constants only through K_s, 𝒥, J_plat, C_plat, M_meq, ρN_p and
/// K_s ρ C_p /(N_p M_meq) (C_m cancels from B_a; see calibration.cc), so at most
/// seven are identifiable. The default frees K_s, jacobian, J_plat, C_plat, J_m,
/// C_p, rho and keeps C_m, J_p, N_p at their starting values.
std::vector<RobotParameter> DefaultFreeParameters();

/// The design whose gains are matched (paper Table 2) and the published gains.
struct CalibrationProblem {
  /// Starting values of the free parameters, and the values of the fixed ones.
  hri::RobotParameters initial;
  std::vector<hri::HumanParameters> humans;  ///< one per mode (Table 1)
  Eigen::MatrixXd transition;                 ///< s×s, row-stochastic
  double sample_time = 0.002;                 ///< T_s [s]
  Eigen::VectorXd Q_diag;                     ///< 4 entries, ≥ 0
  double R = 0.5;                             ///< > 0
  double terminal = 1e10;                     ///< P_i(N) = terminal · I₄, > 0
  /// Published K_i = [K1 K2 K3 K_int] per mode (u = K x), each with half a unit
  /// of its last printed digit: |K − K_pub| ≤ half_unit is "within rounding".
  std::vector<std::vector<hri::PublishedNumber>> published;

  /// Throws std::invalid_argument naming the field unless sizes agree and all
  /// values are finite and valid (robot and humans as in their Validate).
  void Validate() const;
};

/// The paper's problem: T_s (Section 5.2), the human modes (Table 1), the chain
/// and LQR weights (Table 2) and the LQR-DMJLS gains (Table 3) from `paper`,
/// with `initial` as the robot start. Copies only; Validate() checks.
CalibrationProblem PaperCalibrationProblem(const hri::PublishedResults& paper,
                                           const hri::RobotParameters& initial);

struct CalibrationOptions {
  /// Parameters fitted (in log space); the others stay at problem.initial.
  std::vector<RobotParameter> free = DefaultFreeParameters();
  /// Each free parameter stays in [initial / bound_factor, initial · bound_factor].
  double bound_factor = 100.0;
  /// Horizon N of the finite recursion (exactly N backward steps), or the start
  /// of the horizon fit when fit_horizon is set.
  int horizon = 2000;
  /// Also fit N (as a continuous log N with gains interpolated between the
  /// neighbouring integers, then rounded and polished at the best integer).
  bool fit_horizon = false;
  int min_horizon = 50;
  int max_horizon = 200000;
  /// Starting points: the first is problem.initial (and `horizon`), the others
  /// are drawn log-uniformly in [x0 / start_spread, x0 · start_spread] (clipped
  /// to the bounds) from a std::mt19937_64 seeded with `seed`.
  int multistarts = 8;
  double start_spread = 10.0;
  std::uint64_t seed = 1;
  /// Ceres trust-region iterations per start.
  int max_iterations = 200;
  /// Relative step of the central differences on the log-parameters.
  double relative_step = 1e-6;
  int num_threads = 1;
  /// Called with 1 as each start is solved (from the worker threads); empty:
  /// not reported. No effect on the result.
  core::ProgressCallback progress;

  bool IsValid(std::string* why) const;
};

/// One entry of the comparison table.
struct GainComparison {
  int mode = 0;       ///< 0-based
  int entry = 0;      ///< 0..3 (K1, K2, K3, K_int)
  double published = 0.0;
  double ours = 0.0;
  double half_unit = 0.0;
  /// (ours − published) / max(|published|, half_unit): the fitted residual.
  double residual = 0.0;
  bool within_rounding = false;  ///< |ours − published| ≤ half_unit
};

struct StartSummary {
  hri::RobotParameters start;
  int start_horizon = 0;
  double cost = 0.0;  ///< ½ Σ residual² at the end of this start
  int iterations = 0;
  bool usable = false;  ///< Ceres returned a usable solution
  std::string message;
};

struct CalibrationResult {
  hri::RobotParameters robot;  ///< the best fit (free and fixed values)
  int horizon = 0;              ///< N used for the final gains
  /// Gains of core::SolveLqrRecursion on hri::BuildSrparJumpSystem(robot) with
  /// tolerance 0 and N steps: what a design with the fitted robot gives (the
  /// cost function takes the same step through core::SolveLqrAtHorizons).
  std::vector<Eigen::MatrixXd> K;
  std::vector<GainComparison> table;
  double cost = 0.0;            ///< ½ Σ residual²
  double max_abs_residual = 0.0;
  int within_rounding = 0;      ///< how many entries are within the published rounding
  bool all_within_rounding = false;
  int best_start = 0;
  std::vector<StartSummary> starts;
  std::vector<RobotParameter> free;
  /// True when at least one start produced a usable solution.
  bool success = false;
  std::string message;
};

/// Fits the free robot parameters (and N when options.fit_horizon) by
/// minimizing Σ residual² over every gain entry, with residual as in
/// GainComparison. The starts run on options.num_threads threads
/// (core::ParallelFor). Throws std::invalid_argument for an invalid problem or
/// options; numerical trouble (no usable start) is reported in the result.
[[nodiscard]] CalibrationResult CalibrateRobot(const CalibrationProblem& problem,
                                               const CalibrationOptions& options = {});

/// `robot` evaluated as is, without a fit: the gains after exactly `horizon`
/// steps (LqrGainsForRobot), their table against the published gains and its
/// summary (cost, max_abs_residual, within_rounding, all_within_rounding);
/// success when every mode has a gain. The summary CalibrateRobot returns for
/// its best fit. Throws std::invalid_argument for an invalid problem or robot,
/// or horizon < 1.
[[nodiscard]] CalibrationResult EvaluateRobot(const CalibrationProblem& problem,
                                              const hri::RobotParameters& robot, int horizon);

/// LQR-DMJLS gains for `robot` with the problem's design and exactly `horizon`
/// backward steps (core::SolveLqrRecursion, tolerance 0), one 1×4 K per mode.
std::vector<Eigen::MatrixXd> LqrGainsForRobot(const CalibrationProblem& problem,
                                              const hri::RobotParameters& robot, int horizon);

/// The comparison table of `K` against the problem's published gains.
std::vector<GainComparison> CompareGains(const CalibrationProblem& problem,
                                         const std::vector<Eigen::MatrixXd>& K);

}  // namespace mjls::identification
