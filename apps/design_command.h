#pragma once

// `mjls design` as a function: what the command and the Python module
// (mjls.design) both call, so that both give the same JSON.

#include <string>

#include <nlohmann/json.hpp>

#include "mjls/core/design.h"
#include "mjls/io/problem_file.h"

namespace mjls::apps {

/// The options of `mjls design` (--method, --steady-state, --stability-tolerance).
struct DesignSettings {
  std::string method = "lqr";  ///< lqr or rr
  bool steady_state = false;   ///< lqr only: Newton-Kleinman on the coupled algebraic equations
  double stability_tolerance = core::kStabilityTolerance;
};

/// The settings as core::Design's options; throws BadInput naming the flag
/// ("--method: expected lqr or rr, got 'x'").
core::DesignOptions CheckDesignSettings(const DesignSettings& settings);

/// A finished design: the JSON of `mjls design --json`, the summary the
/// command prints, and why it failed ("" when the gains converged and
/// stabilize in the mean square sense; the command then exits 3).
struct DesignReport {
  nlohmann::json json;
  std::string summary;
  std::string failure;
};

/// Designs the gains of `problem`; `source` (the file, or what stands for it)
/// names it in the summary and in errors. Throws BadInput for bad settings or a
/// problem without what the method needs (rr: robust:, H, E_F, E_B).
DesignReport RunDesign(const core::DesignProblem& problem, const std::string& source, const DesignSettings& settings);

}  // namespace mjls::apps
