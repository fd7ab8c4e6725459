#pragma once

// The scenario model: everything `mjls reproduce`, `analyze` and `tune` need to
// design the paper's controllers and study them. Plain structs with the
// defaults of scenarios/srpar_paper.yaml's comments, and one validation whose
// errors name the scenario file's keys ("robustness.grid: ..."). Reading and
// writing the YAML file is mjls::io's job (io/include/mjls/io/scenario_file.h).

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/jump_linear_system.h"
#include "mjls/core/stability.h"
#include "mjls/core/types.h"
#include "mjls/hri/human_distribution.h"
#include "mjls/hri/interaction.h"
#include "mjls/hri/srpar.h"
#include "mjls/hri/uncertainty_bound.h"

namespace mjls::hri {

/// `lqr:` — LQR-DMJLS weights (paper Table 2) and the finite horizon.
struct LqrScenario {
  /// Q_i = diag(Q_diag[i]) in mode i (4 entries ≥ 0 each): one entry for every mode (the file's
  /// `Q_diag: [q1, q2, q3, q4]`) or one per mode (`Q_diag: [[...], [...]]`), as MJLS theory allows.
  std::vector<Eigen::VectorXd> Q_diag;
  /// R_i = R[i] > 0: one entry for every mode (`R: 0.5`, or a list of one) or one per mode (`R: [0.5, 1]`).
  std::vector<double> R = {0.5};
  double terminal = 1e10;  ///< P_i(N) = terminal · I, > 0
  int horizon = 2500;      ///< N ≥ 1 backward steps (finite horizon, tolerance 0)

  /// The weights of mode i (0-based), whichever form they were given in.
  const Eigen::VectorXd& ModeQDiag(std::size_t i) const { return Q_diag.size() == 1 ? Q_diag[0] : Q_diag.at(i); }
  double ModeR(std::size_t i) const { return R.size() == 1 ? R[0] : R.at(i); }
};

/// `rr:` — RR-DMJLS penalty and uncertainty.
struct RrScenario {
  double mu = 1e6;     ///< > 0, +∞ = the exact limit
  double alpha = 0.5;  ///< > 0
  /// `uncertainty: derived` (DeriveSrparUncertainty) or explicit matrices.
  bool derived = true;
  std::vector<core::ModeUncertainty> matrices;
  /// Optional `rr.bound:` options of the derivation (absent = its defaults). Only with `derived`.
  bool has_bound = false;
  UncertaintyBoundOptions bound;
  /// `rr.uncertainty_scale` ≥ 0 multiplies every H_i (derived or explicit): the
  /// size of the uncertainty the regulator is asked to reject. 0 leaves no
  /// robust penalty (with μ → ∞ exactly LQR-DMJLS); 1 is the uncertainty as given.
  double uncertainty_scale = 1.0;
};

/// `robustness:` — the Section 6 study.
struct RobustnessScenario {
  int plants_per_mode = 1000;
  /// The simple form (paper eq. 23); not used when human_distribution is given (a file
  /// gives one or the other, never both).
  HumanRelativeStd relative_std;
  /// `human_distribution:` with `session_relative_std:` and `inflation:` (empty: absent).
  HumanDistribution human_distribution;
  double K_v[2] = {0.0, 100.0};
  double B_v[2] = {0.0, 20.0};
  int grid[2] = {11, 11};
  std::uint64_t seed = 1;
  double tolerance = core::kStabilityTolerance;
};

/// `simulation:` — the interaction run of Section 6.1.
struct SimulationScenario {
  core::DesignMethod controller = core::DesignMethod::kRobust;
  /// impedance.{K_v, B_v} from `simulation:`; epsilon and reference from `impedance:`.
  InteractionOptions options;
};

/// A complete scenario.
struct Scenario {
  double sample_time = 0.002;
  RobotParameters robot;
  std::vector<HumanParameters> human_modes;
  Eigen::MatrixXd transition;
  LqrScenario lqr;
  RrScenario rr;
  ImpedanceParameters impedance;
  RobustnessScenario robustness;
  SimulationScenario simulation;
  /// `controller:` (optional): the controller the scenario was tuned for
  /// (`mjls tune` writes it). `analyze` studies it unless --controller says
  /// otherwise; absent, `analyze` studies LQR-DMJLS.
  std::optional<core::DesignMethod> controller;

  int num_modes() const { return static_cast<int>(human_modes.size()); }

  /// Throws std::invalid_argument naming the scenario key and what was
  /// expected, e.g. "robustness.grid: expected two integers >= 1".
  void Validate() const;
};

}  // namespace mjls::hri
