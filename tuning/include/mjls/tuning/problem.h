#pragma once

// What a tuning run searches and what it optimizes: design parameters of a
// scenario (the diagonal of Q and R; RR's μ, α and uncertainty scale; an
// impedance operating point), bounds, the objective computed by the same
// robustness study as `mjls analyze`, and the force-loop performance floor
// every candidate must hold (hri/performance.h).

#include <string>
#include <vector>

#include "mjls/core/distribution.h"
#include "mjls/core/types.h"
#include "mjls/hri/performance.h"
#include "mjls/hri/scenario.h"

namespace mjls::tuning {

/// A scalar of the scenario a tuner may move.
enum class Parameter {
  kQ1, kQ2, kQ3, kQ4,  ///< lqr.Q_diag[1..4] (LQR and RR weights), in every mode at once
  kR,                  ///< lqr.R, in every mode at once
  kMu,                 ///< rr.mu
  kAlpha,              ///< rr.alpha
  kUncertaintyScale,   ///< rr.uncertainty_scale (multiplies H_i; 0 = no robust penalty)
  kKv,                 ///< impedance.K_v (the operating point of impedance tuning)
  kBv,                 ///< impedance.B_v
};
const char* ToString(Parameter parameter);  // "Q1".."Q4", "R", "mu", "alpha", "uncertainty_scale", "K_v", "B_v"
bool FromString(const std::string& name, Parameter* parameter);
/// Natural units (K_v N·m/rad, B_v N·m·s/rad); Set does not validate (hri::Scenario::Validate does).
/// A weight (Q1..Q4, R) is one value for every mode: Get throws std::invalid_argument("Q1: lqr.Q_diag[1]
/// differs between modes; ...") for a scenario with per-mode weights, Set sets it in every mode.
double Get(const hri::Scenario& scenario, Parameter parameter);
void Set(Parameter parameter, double value, hri::Scenario* scenario);

/// One searched parameter: its bounds and whether it is searched in log scale
/// (default for positive bounds: the tuner works on log(value)).
struct ParameterRange {
  Parameter parameter = Parameter::kR;
  double lower = 0.0;
  double upper = 0.0;
  bool log_scale = true;
};

/// What a design is judged by (computed by hri::RunRobustnessStudy on the
/// tuning plants: the same code as `mjls analyze`).
enum class Objective {
  kStableFraction,   ///< fraction of tests mean-square stable (r_σ(𝒯) < 1 − tol), maximize
  kWorstRadius,      ///< max r_σ(𝒯) over plants and the grid with K_v ≥ kv_min, minimize
  kRobustRegion,     ///< fraction of grid points where every plant is MSS, maximize
  kImpedanceMargin,  ///< 1 − max over plants of r_σ(𝒯) at impedance.{K_v, B_v}, maximize
};
const char* ToString(Objective objective);  // "stable-fraction", "worst-radius", "robust-region", "impedance-margin"
bool FromString(const std::string& name, Objective* objective);
bool Maximized(Objective objective);

/// The defaults of `--parameters`: lqr → Q1..Q4, R; rr → uncertainty_scale,
/// mu, alpha, Q1..Q4, R; impedance-margin (either controller) → K_v, B_v.
std::vector<Parameter> DefaultParameters(core::DesignMethod controller, Objective objective);

/// Default bounds around the scenario's value v of the parameter: Q_i, R,
/// alpha: [v/100, v·100]; mu: [v/1e4, v·1e4]; uncertainty_scale: [1e-8, 1];
/// K_v: robustness.K_v (linear); B_v: robustness.B_v (linear). Log scale when
/// the lower bound is positive. Throws std::invalid_argument when v is 0 or
/// infinite and the bounds cannot be derived from it (give explicit bounds).
ParameterRange DefaultRange(const hri::Scenario& scenario, Parameter parameter);

struct TuningProblem {
  /// The start point and everything the tuner does not move. Validated.
  hri::Scenario scenario;
  core::DesignMethod controller = core::DesignMethod::kLqr;
  Objective objective = Objective::kStableFraction;
  std::vector<ParameterRange> parameters;
  /// Plants per mode of the objective's study (drawn once: every evaluation
  /// sees the same plants, so the objective is a deterministic function).
  int plants = 100;
  /// worst-radius looks at grid points with K_v ≥ kv_min only (K_v = 0 leaves
  /// the structurally marginal mode of the paper's model at r_σ = 1).
  double kv_min = 10.0;
  /// Per mode, the −3 dB force bandwidth must be ≥ bandwidth_floor × that of
  /// the reference design (the scenario's own LQR weights on the same robot).
  double bandwidth_floor = 0.8;
  /// Head-room the tuner keeps on both floors: ratio ≥ bandwidth_floor +
  /// floor_margin and |dc_gain − 1| ≤ dc_tolerance − floor_margin, so that a
  /// design on the boundary still holds the floor under another (coarser)
  /// computation of the −3 dB point.
  double floor_margin = 0.005;
  hri::ForceLoopOptions force_loop;
  /// Smooth-max temperature of the gradient-based formulation of worst-radius.
  double smooth_temperature = 2e-3;
  /// Study threads, per process.
  int threads = 1;
  /// The processes each evaluation's study is split over (not owned; nullptr:
  /// this process alone). See hri::RobustnessOptions::communicator: every
  /// process evaluates the same x and gets the same Evaluation.
  core::Communicator* communicator = nullptr;

  /// Throws std::invalid_argument naming the field (e.g. "parameters[2] (mu):
  /// expected lower < upper").
  void Validate() const;
};

}  // namespace mjls::tuning
