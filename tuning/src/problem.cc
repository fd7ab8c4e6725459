#include "mjls/tuning/problem.h"

#include <cmath>
#include <stdexcept>

#include "mjls/core/format.h"

namespace mjls::tuning {
namespace {

struct ParameterName {
  Parameter parameter;
  const char* name;
};
constexpr ParameterName kParameterNames[] = {
    {Parameter::kQ1, "Q1"}, {Parameter::kQ2, "Q2"}, {Parameter::kQ3, "Q3"}, {Parameter::kQ4, "Q4"},
    {Parameter::kR, "R"},   {Parameter::kMu, "mu"}, {Parameter::kAlpha, "alpha"},
    {Parameter::kUncertaintyScale, "uncertainty_scale"}, {Parameter::kKv, "K_v"}, {Parameter::kBv, "B_v"},
};

struct ObjectiveName {
  Objective objective;
  const char* name;
};
constexpr ObjectiveName kObjectiveNames[] = {
    {Objective::kStableFraction, "stable-fraction"},
    {Objective::kWorstRadius, "worst-radius"},
    {Objective::kRobustRegion, "robust-region"},
    {Objective::kImpedanceMargin, "impedance-margin"},
};

std::string Where(std::size_t k, Parameter p) {
  return "parameters[" + std::to_string(k + 1) + "] (" + ToString(p) + ")";
}

}  // namespace

const char* ToString(Parameter parameter) {
  for (const auto& n : kParameterNames)
    if (n.parameter == parameter) return n.name;
  return "unknown";
}

bool FromString(const std::string& name, Parameter* parameter) {
  for (const auto& n : kParameterNames) {
    if (name == n.name) {
      *parameter = n.parameter;
      return true;
    }
  }
  return false;
}

const char* ToString(Objective objective) {
  for (const auto& n : kObjectiveNames)
    if (n.objective == objective) return n.name;
  return "unknown";
}

bool FromString(const std::string& name, Objective* objective) {
  for (const auto& n : kObjectiveNames) {
    if (name == n.name) {
      *objective = n.objective;
      return true;
    }
  }
  return false;
}

bool Maximized(Objective objective) { return objective != Objective::kWorstRadius; }

namespace {

// A weight the search moves in every mode at once: the scenario must give it one value.
double SharedWeight(const std::vector<double>& per_mode, Parameter p, const std::string& key) {
  for (double v : per_mode) {
    if (v != per_mode.front())
      throw std::invalid_argument(std::string(ToString(p)) + ": " + key +
                                  " differs between modes; tuning moves a weight in every mode at once, so it needs "
                                  "one value for all modes");
  }
  return per_mode.front();
}

double SharedQ(const hri::Scenario& sc, int k, Parameter p) {
  std::vector<double> values;
  for (const auto& q : sc.lqr.Q_diag) values.push_back(q(k));
  return SharedWeight(values, p, "lqr.Q_diag[" + std::to_string(k + 1) + "]");
}

}  // namespace

double Get(const hri::Scenario& sc, Parameter p) {
  switch (p) {
    case Parameter::kQ1: return SharedQ(sc, 0, p);
    case Parameter::kQ2: return SharedQ(sc, 1, p);
    case Parameter::kQ3: return SharedQ(sc, 2, p);
    case Parameter::kQ4: return SharedQ(sc, 3, p);
    case Parameter::kR: return SharedWeight(sc.lqr.R, p, "lqr.R");
    case Parameter::kMu: return sc.rr.mu;
    case Parameter::kAlpha: return sc.rr.alpha;
    case Parameter::kUncertaintyScale: return sc.rr.uncertainty_scale;
    case Parameter::kKv: return sc.impedance.K_v;
    case Parameter::kBv: return sc.impedance.B_v;
  }
  return 0.0;
}

void Set(Parameter p, double v, hri::Scenario* sc) {
  switch (p) {
    case Parameter::kQ1: for (auto& q : sc->lqr.Q_diag) q(0) = v; break;
    case Parameter::kQ2: for (auto& q : sc->lqr.Q_diag) q(1) = v; break;
    case Parameter::kQ3: for (auto& q : sc->lqr.Q_diag) q(2) = v; break;
    case Parameter::kQ4: for (auto& q : sc->lqr.Q_diag) q(3) = v; break;
    case Parameter::kR: for (auto& r : sc->lqr.R) r = v; break;
    case Parameter::kMu: sc->rr.mu = v; break;
    case Parameter::kAlpha: sc->rr.alpha = v; break;
    case Parameter::kUncertaintyScale: sc->rr.uncertainty_scale = v; break;
    case Parameter::kKv: sc->impedance.K_v = v; break;
    case Parameter::kBv: sc->impedance.B_v = v; break;
  }
}

std::vector<Parameter> DefaultParameters(core::DesignMethod controller, Objective objective) {
  if (objective == Objective::kImpedanceMargin) return {Parameter::kKv, Parameter::kBv};
  const std::vector<Parameter> weights = {Parameter::kQ1, Parameter::kQ2, Parameter::kQ3, Parameter::kQ4,
                                          Parameter::kR};
  if (controller == core::DesignMethod::kLqr) return weights;
  std::vector<Parameter> out = {Parameter::kUncertaintyScale, Parameter::kMu, Parameter::kAlpha};
  out.insert(out.end(), weights.begin(), weights.end());
  return out;
}

ParameterRange DefaultRange(const hri::Scenario& sc, Parameter p) {
  ParameterRange r;
  r.parameter = p;
  const double v = Get(sc, p);
  auto around = [&](double factor) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(ToString(p)) + ": the scenario's value " + core::FormatNumber(v) +
                                  " gives no default bounds (expected a positive finite start); give --bounds " +
                                  ToString(p) + "=LO:HI");
    r.lower = v / factor;
    r.upper = v * factor;
  };
  switch (p) {
    case Parameter::kMu: around(1e4); break;
    case Parameter::kUncertaintyScale:
      r.lower = 1e-8;
      r.upper = 1.0;
      break;
    case Parameter::kKv:
      r.lower = sc.robustness.K_v[0];
      r.upper = sc.robustness.K_v[1];
      break;
    case Parameter::kBv:
      r.lower = sc.robustness.B_v[0];
      r.upper = sc.robustness.B_v[1];
      break;
    default: around(100.0); break;
  }
  r.log_scale = r.lower > 0.0;
  return r;
}

void TuningProblem::Validate() const {
  scenario.Validate();
  if (parameters.empty()) throw std::invalid_argument("parameters: expected at least one parameter to tune");
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    const ParameterRange& r = parameters[k];
    for (std::size_t j = 0; j < k; ++j)
      if (parameters[j].parameter == r.parameter)
        throw std::invalid_argument(Where(k, r.parameter) + ": listed twice");
    if (!std::isfinite(r.lower) || !std::isfinite(r.upper))
      throw std::invalid_argument(Where(k, r.parameter) + ": expected finite bounds");
    if (!(r.lower < r.upper))
      throw std::invalid_argument(Where(k, r.parameter) + ": expected lower < upper, got [" +
                                  core::FormatNumber(r.lower) + ", " + core::FormatNumber(r.upper) + "]");
    if (r.log_scale && !(r.lower > 0.0))
      throw std::invalid_argument(Where(k, r.parameter) + ": log scale needs a positive lower bound");
    // The optimizer works on log(x): its span must be a finite, positive number.
    if (r.log_scale && !(std::log(r.upper) - std::log(r.lower) > 0.0))
      throw std::invalid_argument(Where(k, r.parameter) + ": expected log(upper) > log(lower), got [" +
                                  core::FormatNumber(r.lower) + ", " + core::FormatNumber(r.upper) + "]");
    const bool must_be_positive = r.parameter == Parameter::kR || r.parameter == Parameter::kMu ||
                                  r.parameter == Parameter::kAlpha;
    if (must_be_positive ? !(r.lower > 0.0) : r.lower < 0.0)
      throw std::invalid_argument(Where(k, r.parameter) + ": expected a lower bound " +
                                  (must_be_positive ? "> 0" : ">= 0") + ", got " + core::FormatNumber(r.lower));
    const bool impedance = r.parameter == Parameter::kKv || r.parameter == Parameter::kBv;
    if (impedance != (objective == Objective::kImpedanceMargin))
      throw std::invalid_argument(Where(k, r.parameter) + ": " +
                                  (impedance ? "K_v and B_v are tuned by the impedance-margin objective only"
                                             : "the impedance-margin objective tunes K_v and B_v only (the gains are fixed)"));
    const bool rr_only = r.parameter == Parameter::kMu || r.parameter == Parameter::kAlpha ||
                         r.parameter == Parameter::kUncertaintyScale;
    if (rr_only && controller != core::DesignMethod::kRobust)
      throw std::invalid_argument(Where(k, r.parameter) + ": a parameter of RR-DMJLS; use --controller rr");
  }
  if (plants < 1) throw std::invalid_argument("plants: expected an integer >= 1, got " + std::to_string(plants));
  if (!(kv_min >= 0.0) || !std::isfinite(kv_min))
    throw std::invalid_argument("kv_min: expected a number >= 0, got " + core::FormatNumber(kv_min));
  if (objective == Objective::kWorstRadius && kv_min > scenario.robustness.K_v[1])
    throw std::invalid_argument("kv_min: " + core::FormatNumber(kv_min) +
                                " leaves no grid point (robustness.K_v ends at " +
                                core::FormatNumber(scenario.robustness.K_v[1]) + ")");
  if (!(bandwidth_floor >= 0.0) || !(bandwidth_floor <= 10.0))
    throw std::invalid_argument("bandwidth_floor: expected a number in [0, 10], got " +
                                core::FormatNumber(bandwidth_floor));
  std::string why;
  if (!force_loop.IsValid(&why)) throw std::invalid_argument("force_loop." + why);
  if (!(floor_margin >= 0.0) || !(floor_margin < force_loop.dc_tolerance))
    throw std::invalid_argument("floor_margin: expected a number in [0, dc_tolerance = " +
                                core::FormatNumber(force_loop.dc_tolerance) + "), got " + core::FormatNumber(floor_margin));
  if (!(smooth_temperature > 0.0) || !std::isfinite(smooth_temperature))
    throw std::invalid_argument("smooth_temperature: expected a positive number");
  if (threads < 1) throw std::invalid_argument("threads: expected an integer >= 1");
}

}  // namespace mjls::tuning
