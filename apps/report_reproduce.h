#pragma once

// report.md and results.json of `mjls reproduce`.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "mjls/hri/interaction.h"
#include "mjls/hri/robustness.h"
#include "mjls/core/stability.h"
#include "scenario_file.h"

namespace mjls::apps {

struct ControllerStudies {
  hri::RobustnessResult minimal;         ///< K_v = B_v = 0
  hri::RobustnessResult variable;        ///< the grid, scenario's reference conversion
  hri::RobustnessResult variable_other;  ///< the grid, the other conversion
};

/// Everything `mjls reproduce` computed.
struct ReproduceData {
  const hri::Scenario* scenario = nullptr;
  std::string scenario_name;
  int threads = 1;
  hri::ScenarioDesign design;
  std::vector<core::UncontrollableMode> uncontrollable;  ///< of the nominal F_i, B_i
  std::vector<std::vector<double>> nominal_radius;       ///< [lqr, rr][mode] r_σ(F_i + B_i K_i)
  std::vector<double> nominal_mss_radius;                ///< [lqr, rr]
  ControllerStudies lqr, rr;
  hri::InteractionResult interaction;        ///< scenario's reference conversion
  hri::InteractionResult interaction_other;  ///< the other conversion
  /// LQR-DMJLS in the same test, both conversions (the comparison of the
  /// conversions does not depend on the RR uncertainty, which is ours).
  hri::InteractionResult interaction_lqr, interaction_lqr_other;
  bool figures_written = false;
  double seconds = 0.0;
};

/// report.md: every number of reference/paper_results.yaml next to ours.
std::string ReproduceReportMarkdown(const ReproduceData& data, const YAML::Node& paper,
                                    const std::vector<std::string>& figures);
/// results.json (schema in README.md).
nlohmann::json ReproduceResultsJson(const ReproduceData& data);

}  // namespace mjls::apps
