#pragma once

// report.md and results.json of `mjls reproduce`.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "mjls/core/interaction.h"
#include "mjls/core/robustness.h"
#include "mjls/core/stability.h"
#include "scenario.h"

namespace mjls::apps {

struct ControllerStudies {
  core::RobustnessResult minimal;         ///< K_v = B_v = 0
  core::RobustnessResult variable;        ///< the grid, scenario's reference conversion
  core::RobustnessResult variable_other;  ///< the grid, the other conversion
};

/// Everything `mjls reproduce` computed.
struct ReproduceData {
  const Scenario* scenario = nullptr;
  std::string scenario_name;
  int threads = 1;
  ScenarioDesign design;
  std::vector<core::UncontrollableMode> uncontrollable;  ///< of the nominal F_i, B_i
  std::vector<std::vector<double>> nominal_radius;       ///< [lqr, rr][mode] r_σ(F_i + B_i K_i)
  std::vector<double> nominal_mss_radius;                ///< [lqr, rr]
  ControllerStudies lqr, rr;
  core::InteractionResult interaction;        ///< scenario's reference conversion
  core::InteractionResult interaction_other;  ///< the other conversion
  /// LQR-DMJLS in the same test, both conversions (the comparison of the
  /// conversions does not depend on the RR uncertainty, which is ours).
  core::InteractionResult interaction_lqr, interaction_lqr_other;
  bool figures_written = false;
  double seconds = 0.0;
};

/// report.md: every number of reference/paper_results.yaml next to ours.
std::string ReproduceReportMarkdown(const ReproduceData& data, const YAML::Node& paper,
                                    const std::vector<std::string>& figures);
/// results.json (schema in README.md).
nlohmann::json ReproduceResultsJson(const ReproduceData& data);

}  // namespace mjls::apps
