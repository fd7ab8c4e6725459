#include "mjls/tuning/scenario_tuning.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "mjls/core/format.h"
#include "mjls/hri/design.h"
#include "mjls/hri/robustness.h"

namespace mjls::tuning {

std::vector<Parameter> ParametersNamed(const std::vector<std::string>& names) {
  std::vector<Parameter> out;
  for (const std::string& name : names) {
    if (name == "Q_diag") {
      for (auto p : {Parameter::kQ1, Parameter::kQ2, Parameter::kQ3, Parameter::kQ4}) out.push_back(p);
      continue;
    }
    Parameter p;
    if (!FromString(name, &p))
      throw std::invalid_argument("parameters: unknown parameter '" + name +
                                  "' (expected Q_diag, Q1..Q4, R, mu, alpha, uncertainty_scale, K_v, B_v)");
    out.push_back(p);
  }
  if (out.empty()) throw std::invalid_argument("parameters: expected at least one parameter");
  return out;
}

namespace {

ParameterRange* RangeOf(Parameter p, std::vector<ParameterRange>* ranges) {
  for (auto& r : *ranges)
    if (r.parameter == p) return &r;
  return nullptr;
}

}  // namespace

TuningProblem MakeTuningProblem(hri::Scenario scenario, const TuningRequest& request) {
  TuningProblem problem;
  problem.controller = request.controller;
  problem.objective = request.objective;
  problem.scenario = std::move(scenario);
  for (Parameter p : request.parameters.value_or(DefaultParameters(request.controller, request.objective)))
    problem.parameters.push_back(DefaultRange(problem.scenario, p));
  std::vector<Parameter> given;
  for (const ParameterBound& b : request.bounds) {
    const std::string where = std::string("bounds ") + ToString(b.parameter);
    ParameterRange* r = RangeOf(b.parameter, &problem.parameters);
    if (r == nullptr) throw std::invalid_argument(where + ": not among the tuned parameters");
    if (std::find(given.begin(), given.end(), b.parameter) != given.end())
      throw std::invalid_argument(where + ": given twice");
    given.push_back(b.parameter);
    if (!(b.lower < b.upper)) throw std::invalid_argument(where + ": expected LO < HI");
    r->lower = b.lower;
    r->upper = b.upper;
    r->log_scale = r->lower > 0.0;
  }
  if (const auto& target = request.target_stiffness) {
    if (!(*target >= 0.0) || !std::isfinite(*target))
      throw std::invalid_argument("target_stiffness: expected a finite number >= 0 [N m/rad], got " +
                                  core::FormatNumber(*target));
    ParameterRange* kv = RangeOf(Parameter::kKv, &problem.parameters);
    if (kv == nullptr)
      throw std::invalid_argument("target_stiffness: needs K_v among the tuned parameters (impedance-margin)");
    if (!(*target < kv->upper))
      throw std::invalid_argument("target_stiffness: expected a value below K_v's upper bound " +
                                  core::FormatNumber(kv->upper));
    kv->lower = std::max(kv->lower, *target);
    kv->log_scale = kv->lower > 0.0;
  }
  if (request.plants < 1) throw std::invalid_argument("plants: expected an integer >= 1");
  problem.plants = request.plants;
  problem.kv_min = request.kv_min;
  problem.bandwidth_floor = request.bandwidth_floor;
  problem.floor_margin = request.floor_margin;
  problem.threads = request.threads;
  problem.communicator = request.communicator;
  return problem;
}

hri::Scenario TunedScenario(const Evaluator& ev, const std::vector<double>& x) {
  hri::Scenario sc = ev.ScenarioAt(x);
  // The tuned file says which controller it was tuned for: the study and the
  // interaction run use it.
  sc.controller = ev.problem().controller;
  sc.simulation.controller = ev.problem().controller;
  if (ev.problem().controller == core::DesignMethod::kRobust) {
    sc.rr.matrices = hri::ResolveUncertainty(sc);
    sc.rr.derived = false;
    sc.rr.has_bound = false;
    sc.rr.uncertainty_scale = 1.0;
  }
  return sc;
}

namespace {

// The validation study of the design at x.
hri::RobustnessOptions ValidationOptions(const Evaluator& ev, const hri::Scenario& sc,
                                         const ScenarioTuningOptions& options) {
  hri::RobustnessOptions o = hri::StudyOptions(sc, sc.impedance.reference, ev.problem().threads);
  o.plants = options.validate_plants;
  o.communicator = ev.problem().communicator;
  o.progress = options.on_validation_plant;
  // Abandoned on the search's stop flag, as an evaluation (one process only, as
  // Evaluator::EvaluateUnlessStopped).
  if (const std::atomic<bool>* stop = options.search.stop; stop != nullptr && o.communicator == nullptr)
    o.progress = [stop, each = options.on_validation_plant](long long plants) {
      if (stop->load(std::memory_order_relaxed)) throw Interrupted();
      if (each) each(plants);
    };
  // Fractions and the worst radius over K_v >= kv_min only: the verdict path
  // with the bounded worst radius (the radii path's numbers, bit for bit).
  o.verdicts_only = true;
  o.worst_mss_radius_K_v_min = ev.problem().kv_min;
  return o;
}

}  // namespace

void CheckValidationStudy(const Evaluator& ev, const ScenarioTuningOptions& options) {
  if (options.validate_plants <= 0) return;
  const hri::Scenario sc = ev.ScenarioAt(ev.StartPoint());
  std::string why;
  if (ValidationOptions(ev, sc, options).IsValidFor(sc.num_modes(), &why)) return;
  const std::string field = why.substr(0, why.find(':'));
  const std::string named = field == "plants"          ? "validate_plants"
                            : field == "plants x grid" ? "validate_plants x robustness.grid"
                                                       : "robustness." + field;
  throw std::invalid_argument(named + why.substr(field.size()));
}

namespace {

Validation Validate(const Evaluator& ev, const Evaluation& e, const ScenarioTuningOptions& options) {
  hri::Scenario sc = ev.ScenarioAt(e.x);
  const hri::RobustnessOptions o = ValidationOptions(ev, sc, options);
  const hri::RobustnessResult r = hri::RunRobustnessStudy(hri::StudyProblem(sc, e.K), o);
  return {options.validate_plants, sc.robustness.seed, r.mss_stable_fraction, r.per_mode_stable_fraction,
          std::max(0.0, hri::WorstMssRadius(r, ev.problem().kv_min))};
}

}  // namespace

ScenarioTuning TuneScenario(const Evaluator& evaluator, const ScenarioTuningOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ScenarioTuning out;
  CheckValidationStudy(evaluator, options);
  out.result = Tune(evaluator, options.search);
  const TuneResult& r = out.result;
  if (r.evaluations == 0)  // interrupted in the first evaluation
    throw core::NumericalFailure("interrupted during the first evaluation (the start): no design to write");
  if (!r.found_feasible)
    throw core::NumericalFailure("no design holding the performance floor in " + std::to_string(r.evaluations) +
                                 " evaluations (" + ToString(r.outcome.termination) + "); the start violates it by " +
                                 core::FormatNumber(r.initial.violation, 4) +
                                 (options.history.empty() ? "" : "; history in " + options.history));
  if (options.validate_plants > 0) {
    if (options.on_validation) options.on_validation();
    try {
      out.initial_validation = Validate(evaluator, r.initial, options);
      out.best_validation = Validate(evaluator, r.best, options);
    } catch (const Interrupted&) {  // the stop flag: no validation, the search's result stands
      out.initial_validation.reset();
      out.result.outcome.termination = core::Termination::kInterrupted;
      out.result.outcome.message = "interrupted";
    }
  }
  out.tuned = TunedScenario(evaluator, r.best.x);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace mjls::tuning
