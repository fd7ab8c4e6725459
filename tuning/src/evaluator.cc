#include "mjls/tuning/evaluator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mjls/hri/design.h"
#include "mjls/hri/robustness.h"

namespace mjls::tuning {
namespace {

// Radii above kRadiusKnee grow logarithmically in scores (10 + ln(r/10)), and a
// non-finite one counts as kRadiusCap: a wildly unstable candidate is bad, not
// infinitely bad, and the landscape keeps a slope (a flat cap stalls Ipopt).
constexpr double kRadiusKnee = 10.0;
constexpr double kRadiusCap = 1e3;

double Capped(double r) {
  if (!std::isfinite(r)) return kRadiusCap;
  return r <= kRadiusKnee ? r : std::min(kRadiusCap, kRadiusKnee + std::log(r / kRadiusKnee));
}

}  // namespace

Evaluator::Evaluator(TuningProblem problem) : problem_(std::move(problem)) {
  problem_.Validate();
  hri::Scenario& sc = problem_.scenario;
  if (problem_.controller == core::DesignMethod::kRobust) {
    // The derived uncertainty depends on the robot and the humans only: resolve
    // it once (unscaled) and keep it explicit, so every evaluation and the
    // written scenario use the same matrices.
    hri::Scenario unscaled = sc;
    unscaled.rr.uncertainty_scale = 1.0;
    sc.rr.matrices = hri::ResolveUncertainty(unscaled);
    sc.rr.derived = false;
    sc.rr.has_bound = false;
  }
  // Every evaluation's study has the same size: refuse one that cannot run (the plants' memory)
  // before the first design.
  std::string why;
  if (!StudyOptionsAt(sc).IsValidFor(sc.num_modes(), &why)) throw std::invalid_argument(why);
  // The reference: the scenario's own LQR weights on the same robot.
  const core::RecursionResult reference = hri::DesignControllers(sc, false).lqr;
  if (reference.termination == core::Termination::kDiverged)
    throw std::invalid_argument("reference design (the scenario's lqr weights): the recursion diverged");
  for (const hri::ForceLoopPerformance& p : hri::AnalyzeForceLoops(sc, reference.K, problem_.force_loop)) {
    if (!(p.f3db_hz > 0.0))
      throw std::invalid_argument("reference design (the scenario's lqr weights): mode " +
                                  std::to_string(p.mode + 1) +
                                  "'s force loop is not stable, so there is no bandwidth to keep");
    reference_f3db_.push_back(p.f3db_hz);
  }
}

std::vector<double> Evaluator::StartPoint() const {
  std::vector<double> x;
  for (const ParameterRange& r : problem_.parameters)
    x.push_back(std::clamp(Get(problem_.scenario, r.parameter), r.lower, r.upper));
  return x;
}

std::vector<double> Evaluator::ToUnit(const std::vector<double>& x) const {
  std::vector<double> u(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const ParameterRange& r = problem_.parameters[k];
    // Log scale in differences of logs: upper / lower overflows for wide bounds (1e-200:1e200).
    u[k] = r.log_scale ? (std::log(x[k]) - std::log(r.lower)) / (std::log(r.upper) - std::log(r.lower))
                       : (x[k] - r.lower) / (r.upper - r.lower);
  }
  return u;
}

std::vector<double> Evaluator::FromUnit(const std::vector<double>& u) const {
  std::vector<double> x(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    const ParameterRange& r = problem_.parameters[k];
    const double t = std::clamp(u[k], 0.0, 1.0);
    x[k] = r.log_scale ? std::exp(std::log(r.lower) + t * (std::log(r.upper) - std::log(r.lower)))
                       : r.lower + t * (r.upper - r.lower);
    x[k] = std::clamp(x[k], r.lower, r.upper);  // round-off at the ends
  }
  return x;
}

hri::Scenario Evaluator::ScenarioAt(const std::vector<double>& x) const {
  if (x.size() != problem_.parameters.size())
    throw std::invalid_argument("x: expected " + std::to_string(problem_.parameters.size()) + " values");
  hri::Scenario sc = problem_.scenario;
  for (std::size_t k = 0; k < x.size(); ++k) Set(problem_.parameters[k].parameter, x[k], &sc);
  return sc;
}

hri::RobustnessOptions Evaluator::StudyOptionsAt(const hri::Scenario& sc) const {
  hri::RobustnessOptions options = hri::StudyOptions(sc, sc.impedance.reference, problem_.threads);
  options.plants = problem_.plants;
  options.communicator = problem_.communicator;
  if (problem_.objective == Objective::kImpedanceMargin) {
    options.K_v_min = options.K_v_max = sc.impedance.K_v;
    options.B_v_min = options.B_v_max = sc.impedance.B_v;
    options.grid_K = options.grid_B = 1;
  }
  const bool smooth = problem_.objective == Objective::kWorstRadius;
  options.keep_radii = smooth;
  // Only worst-radius's smooth max needs every radius. The others take the
  // eigenvalue-free verdict path (same verdicts): the fractions leave
  // worst_radius NaN (not computed); impedance-margin needs only the largest
  // radius, which the bounded path gives with the radii path's bits.
  options.verdicts_only = !smooth;
  if (problem_.objective == Objective::kImpedanceMargin) options.worst_mss_radius_K_v_min = 0.0;
  return options;
}

Evaluation Evaluator::Evaluate(const std::vector<double>& x) const { return EvaluateUnlessStopped(x, nullptr); }

Evaluation Evaluator::EvaluateUnlessStopped(const std::vector<double>& x, const std::atomic<bool>* stop) const {
  Evaluation e;
  e.x = x;
  const hri::Scenario sc = ScenarioAt(x);
  const int s = sc.num_modes();
  e.value = e.smooth_value = Maximized(problem_.objective) ? 0.0 : kRadiusCap;
  hri::RobustnessOptions options = StudyOptionsAt(sc);
  // The study's per-plant callback may throw to abandon it (rethrown after the join).
  if (stop != nullptr && problem_.communicator == nullptr)
    options.progress = [stop](long long) {
      if (stop->load(std::memory_order_relaxed)) throw Interrupted();
    };
  const bool smooth = problem_.objective == Objective::kWorstRadius;
  const double kv_min = problem_.objective == Objective::kImpedanceMargin ? 0.0 : problem_.kv_min;
  const hri::DesignAssessment a =
      hri::AssessDesign(sc, problem_.controller, reference_f3db_, options, kv_min, problem_.force_loop);
  e.design_ok = a.design_ok;
  e.message = a.message;
  if (!e.design_ok) {
    e.constraints.assign(2 * s, -1.0);
    e.violation = 2.0 * s;
    e.worst_radius = kRadiusCap;
    return e;
  }
  e.K = a.K;
  e.loops = a.loops;
  e.bandwidth_ratio = a.bandwidth_ratio;
  e.constraints.resize(2 * s);
  for (int i = 0; i < s; ++i) {
    e.constraints[i] = e.bandwidth_ratio[i] - (problem_.bandwidth_floor + problem_.floor_margin);
    e.constraints[s + i] =
        problem_.force_loop.dc_tolerance - problem_.floor_margin - std::abs(e.loops[i].dc_gain - 1.0);
    if (!(e.loops[i].f3db_hz > 0.0)) e.constraints[s + i] = std::min(e.constraints[s + i], -1.0);  // no response
  }
  for (double c : e.constraints) e.violation += std::max(0.0, -c);
  e.feasible = e.violation == 0.0;
  const hri::RobustnessResult& study = a.study;
  e.mss_stable_fraction = study.mss_stable_fraction;
  e.robust_region = a.robust_region;
  const int points = study.num_points();
  e.worst_radius = std::isinf(a.worst_radius) && a.worst_radius < 0 ? std::numeric_limits<double>::quiet_NaN()
                                                                    : Capped(std::max(0.0, a.worst_radius));

  switch (problem_.objective) {
    case Objective::kStableFraction: e.value = e.mss_stable_fraction; break;
    case Objective::kRobustRegion: e.value = e.robust_region; break;
    case Objective::kImpedanceMargin: e.value = 1.0 - e.worst_radius; break;
    case Objective::kWorstRadius: e.value = e.worst_radius; break;
  }
  e.smooth_value = e.value;
  if (smooth) {
    // Smooth max: m + τ log(mean exp((r − m)/τ)) over the tests with K_v ≥ kv_min.
    const double tau = problem_.smooth_temperature;
    double sum = 0.0;
    long long n = 0;
    for (long long t = 0; t < study.tests; ++t) {
      if (study.grid[t % points].K_v < problem_.kv_min) continue;
      sum += std::exp((Capped(study.mss_radius[t]) - e.worst_radius) / tau);
      ++n;
    }
    e.smooth_value = e.worst_radius + tau * std::log(sum / static_cast<double>(n));
  }
  return e;
}

}  // namespace mjls::tuning
