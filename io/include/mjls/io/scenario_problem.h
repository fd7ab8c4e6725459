#pragma once

// A scenario's design problem as a problem file of `mjls design` (`mjls export`, mjls.export):
// the nominal DMJLS (SRPAR + human ankle, ZOH, with the force-error integrator), Q, R, the RR
// uncertainty, P_i(N), N, mu and alpha, headed by where every number comes from.

#include <string>

#include "mjls/core/design.h"
#include "mjls/hri/scenario.h"

namespace mjls::io {

struct ScenarioProblem {
  core::DesignProblem problem;
  /// The problem file: `mjls design` on it gives the gains `mjls reproduce` designs, bit for bit
  /// (numbers in shortest exact decimals).
  std::string text;
};

/// `name` names the scenario in the file's header. Throws std::invalid_argument for an invalid
/// scenario (hri::ScenarioDesignInputs).
ScenarioProblem ExportScenarioProblem(const hri::Scenario& scenario, const std::string& name);

}  // namespace mjls::io
