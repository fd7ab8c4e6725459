#pragma once

// report.md and results.json of `mjls reproduce`.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mjls/hri/design.h"
#include "mjls/hri/diagnosis.h"
#include "mjls/hri/interaction.h"
#include "mjls/hri/published.h"
#include "mjls/hri/robustness.h"
#include "mjls/hri/scenario.h"
#include "tuned_designs.h"

namespace mjls::apps {

/// The robustness studies of one controller (Section 6).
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
  hri::NominalAnalysis nominal;  ///< PBH test and nominal closed-loop radii of both designs
  hri::DiagnosisOptions diagnosis_options;
  hri::DesignDiagnosis diagnosis;  ///< of `design` on `nominal`
  ControllerStudies lqr, rr;
  hri::InteractionResult interaction;        ///< scenario's reference conversion
  hri::InteractionResult interaction_other;  ///< the other conversion
  /// LQR-DMJLS in the same test, both conversions (the comparison of the
  /// conversions does not depend on the RR uncertainty, which is ours).
  hri::InteractionResult interaction_lqr, interaction_lqr_other;
  hri::InteractionDiagnosis interaction_diagnosis;  ///< of `interaction`
  std::vector<TunedDesign> tuned;  ///< the shipped tuned designs on this run's study
  double seconds = 0.0;
};

/// The conversion that is not `reference` (the report's second column).
hri::ReferenceConversion OtherReference(hri::ReferenceConversion reference);

/// report.md: every published number of `paper` next to ours.
std::string ReproduceReportMarkdown(const ReproduceData& data, const hri::PublishedResults& paper,
                                    const std::vector<std::string>& figures);
/// results.json (schema in README.md).
nlohmann::json ReproduceResultsJson(const ReproduceData& data);

}  // namespace mjls::apps
