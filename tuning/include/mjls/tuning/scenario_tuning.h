#pragma once

// Tuning a scenario (`mjls tune`, mjls.tune): the problem as a user states it
// (controller, objective, parameters and bounds), the search, the validation of
// its start and best on the scenario's own study, and the tuned scenario.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mjls/core/distribution.h"
#include "mjls/core/progress.h"
#include "mjls/core/types.h"
#include "mjls/hri/scenario.h"
#include "mjls/tuning/evaluator.h"
#include "mjls/tuning/problem.h"
#include "mjls/tuning/tune.h"

namespace mjls::tuning {

/// A range given for one tuned parameter (log scale when lower > 0).
struct ParameterBound {
  Parameter parameter = Parameter::kR;
  double lower = 0.0;
  double upper = 0.0;
};

/// What a user asks to tune.
struct TuningRequest {
  core::DesignMethod controller = core::DesignMethod::kLqr;
  Objective objective = Objective::kStableFraction;
  /// Unset: DefaultParameters(controller, objective).
  std::optional<std::vector<Parameter>> parameters;
  /// Override DefaultRange for listed parameters.
  std::vector<ParameterBound> bounds;
  /// impedance-margin: K_v ≥ this (raises K_v's lower bound), ≥ 0 [N m/rad].
  std::optional<double> target_stiffness;
  int plants = 100;  ///< per mode, of the tuning study
  double kv_min = 10.0;
  double bandwidth_floor = 0.8;
  double floor_margin = 0.005;
  int threads = 1;
  core::Communicator* communicator = nullptr;
};

/// Parameter names as a user lists them: "Q_diag" is Q1..Q4, the others as tuning::FromString.
/// Throws std::invalid_argument("parameters: unknown parameter 'x' (expected ...)") or for none.
std::vector<Parameter> ParametersNamed(const std::vector<std::string>& names);

/// The problem of `request` on `scenario`. Throws std::invalid_argument naming the request's
/// field ("bounds: K_v: ...", "target_stiffness: ...", "plants: ...").
[[nodiscard]] TuningProblem MakeTuningProblem(hri::Scenario scenario, const TuningRequest& request);

/// A design's fractions on the scenario's own study (robustness.seed), at `plants` per mode:
/// the verdict path with the worst radius over K_v ≥ kv_min.
struct Validation {
  int plants = 0;
  std::uint64_t seed = 0;
  double mss_stable_fraction = 0.0;
  double per_mode_stable_fraction = 0.0;
  double worst_radius = 0.0;
};

struct ScenarioTuningOptions {
  TuneOptions search;
  int validate_plants = 0;  ///< plants per mode of the validation of the start and the best (0: none)
  core::ProgressCallback on_validation_plant;  ///< per plant of the validation; may throw to abandon it
  std::function<void()> on_validation;         ///< called as the validation starts
  std::string history;                         ///< the history file, named in the failure message ("": none)
};

struct ScenarioTuning {
  TuneResult result;
  std::optional<Validation> initial_validation, best_validation;  ///< with validate_plants > 0
  hri::Scenario tuned;  ///< the best parameters set, its controller recorded, RR's uncertainty explicit
  double seconds = 0.0;
};

/// The tuned scenario at x: the evaluator's scenario with the parameters set, `controller:`
/// and simulation.controller set to the tuned controller, and for RR the uncertainty resolved
/// (scale applied, written as matrices).
hri::Scenario TunedScenario(const Evaluator& evaluator, const std::vector<double>& x);

/// Throws std::invalid_argument("validate_plants: ...") when the validation study cannot run
/// (hri::RobustnessOptions::IsValidFor: the memory its plants keep); TuneScenario calls it
/// before the search, a caller may call it before creating its outputs.
void CheckValidationStudy(const Evaluator& evaluator, const ScenarioTuningOptions& options);

/// Tune, then validate. Throws std::invalid_argument for invalid options (as Tune) and
/// core::NumericalFailure when no evaluated design holds the performance floor. An interrupted
/// search returns its best so far (result.outcome says so).
[[nodiscard]] ScenarioTuning TuneScenario(const Evaluator& evaluator, const ScenarioTuningOptions& options);

}  // namespace mjls::tuning
