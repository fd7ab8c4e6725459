#pragma once

// The scenario file of `mjls reproduce` and `mjls analyze` (default: the
// embedded scenarios/srpar_paper.yaml). Keys and meanings: README.md and the
// comments of scenarios/srpar_paper.yaml. Every error names the key.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "mjls/core/interaction.h"
#include "mjls/core/jump_linear_system.h"
#include "mjls/core/riccati.h"
#include "mjls/core/robust_regulator.h"
#include "mjls/core/robustness.h"
#include "mjls/core/srpar.h"
#include "mjls/core/uncertainty_bound.h"
#include "mjls/core/types.h"

namespace mjls::apps {

struct LqrScenario {
  Eigen::VectorXd Q_diag;  ///< 4 entries ≥ 0
  double R = 0.5;          ///< > 0
  double terminal = 1e10;  ///< P_i(N) = terminal · I, > 0
  int horizon = 2500;      ///< N ≥ 1 backward steps (finite horizon, tolerance 0)
};

struct RrScenario {
  double mu = 1e6;
  double alpha = 0.5;
  /// `uncertainty: derived` (DeriveSrparUncertainty) or explicit matrices.
  bool derived = true;
  std::vector<core::ModeUncertainty> matrices;
  /// Optional `rr.bound:` options of the derivation (UncertaintyBoundOptions
  /// fields; absent = its documented defaults). Only with `derived`.
  bool has_bound = false;
  core::UncertaintyBoundOptions bound;
};

struct RobustnessScenario {
  int plants_per_mode = 1000;
  core::HumanRelativeStd relative_std;
  double K_v[2] = {0.0, 100.0};
  double B_v[2] = {0.0, 20.0};
  int grid[2] = {11, 11};
  std::uint64_t seed = 1;
  double tolerance = core::kStabilityTolerance;
};

struct SimulationScenario {
  core::DesignMethod controller = core::DesignMethod::kRobust;
  /// impedance.{K_v, B_v} from here; epsilon and reference from `impedance:`.
  core::InteractionOptions options;
};

/// A validated scenario.
struct Scenario {
  double sample_time = 0.002;
  core::RobotParameters robot;
  std::vector<core::HumanParameters> human_modes;
  Eigen::MatrixXd transition;
  LqrScenario lqr;
  RrScenario rr;
  core::ImpedanceParameters impedance;
  RobustnessScenario robustness;
  SimulationScenario simulation;
};

/// The embedded default scenario (scenarios/srpar_paper.yaml at build time).
const std::string& DefaultScenarioText();
/// The embedded published numbers (reference/paper_results.yaml at build time).
const std::string& PaperResultsText();

/// Parses and validates; throws std::invalid_argument naming the key, e.g.
/// "robustness.grid: expected two integers >= 1".
Scenario ParseScenario(const YAML::Node& root);
/// `path` empty: the embedded default. Throws std::invalid_argument.
Scenario LoadScenario(const std::string& path);
/// The effective scenario as YAML (full precision), parseable by ParseScenario.
std::string EmitScenario(const Scenario& scenario);

/// The `robot:` mapping alone (the ten keys of core::RobotParameters), for
/// commands that need only the robot (e.g. `mjls identify`). Other top-level
/// keys of the file are ignored. Throws std::invalid_argument("robot.<key>: ...").
core::RobotParameters ParseRobot(const YAML::Node& robot, const std::string& where = "robot");
/// Reads only `robot:` from a scenario file ("" = the embedded default).
core::RobotParameters LoadScenarioRobot(const std::string& path);

/// The nominal DMJLS (eqs. 20-22) of the scenario, with the RR uncertainty if asked.
core::JumpLinearSystem NominalSystem(const Scenario& scenario, bool with_uncertainty);
/// rr.uncertainty resolved: explicit matrices, or DeriveSrparUncertainty.
std::vector<core::ModeUncertainty> ResolveUncertainty(const Scenario& scenario);
core::QuadraticWeights Weights(const Scenario& scenario);

/// LQR-DMJLS and RR-DMJLS gains designed on the nominal plant.
struct ScenarioDesign {
  core::RecursionResult lqr;
  core::RobustResult rr;
  std::vector<core::ModeUncertainty> uncertainty;
};
/// Throws NumericalFailure if a recursion diverges.
ScenarioDesign DesignControllers(const Scenario& scenario, bool with_rr = true);

/// Study options for the variable-impedance case (the grid of `robustness:`);
/// RobustnessOptions::MinimalImpedance gives the minimal case.
core::RobustnessOptions StudyOptions(const Scenario& scenario, core::ReferenceConversion reference,
                                     int threads);

}  // namespace mjls::apps
