#pragma once

// One evaluation of a candidate design: set the parameters, design the gains
// on the nominal plant, check the performance floor, run the study.

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/hri/performance.h"
#include "mjls/tuning/problem.h"

namespace mjls::tuning {

struct Evaluation {
  std::vector<double> x;  ///< parameter values, in problem.parameters order (natural units)
  /// The objective in its own sense (a fraction, a radius or a margin).
  double value = 0.0;
  /// The smooth surrogate of worst-radius (smooth max of radii, temperature
  /// problem.smooth_temperature); equals `value` for the other objectives.
  double smooth_value = 0.0;
  bool design_ok = false;     ///< the recursion did not diverge and gains are finite
  bool feasible = false;      ///< design_ok and the performance floor holds in every mode
  /// Constraint values, feasible iff all ≥ 0: per mode ratio − (floor + margin),
  /// then per mode dc_tolerance − margin − |dc_gain − 1|.
  std::vector<double> constraints;
  double violation = 0.0;     ///< Σ max(0, −constraint)
  std::vector<hri::ForceLoopPerformance> loops;
  std::vector<double> bandwidth_ratio;  ///< f3db / reference f3db per mode
  double mss_stable_fraction = 0.0;
  /// Over grid points with K_v ≥ kv_min (NaN for the fraction objectives,
  /// which run the verdict path). Radii above 10 enter as 10 + ln(r/10)
  /// (and non-finite ones as 1000), here and in the objective.
  double worst_radius = 0.0;
  double robust_region = 0.0;
  std::vector<Eigen::MatrixXd> K;  ///< the designed gains (1×4 per mode)
  std::string message;             ///< why design_ok is false
};

/// What an optimizer sees: d parameters on the unit box [0, 1]^d and a
/// deterministic evaluation with inequality constraints (feasible iff all ≥ 0).
/// Evaluator is the SRPAR tuning problem; tests use small analytic ones.
class SearchProblem {
 public:
  virtual ~SearchProblem() = default;
  virtual int num_parameters() const = 0;
  virtual int num_constraints() const = 0;
  /// The objective's sense (Evaluation::value is maximized or minimized).
  virtual bool maximize() const = 0;
  /// Whether Evaluation::smooth_value is smooth in x (a gradient-based optimizer may use it).
  virtual bool smooth() const = 0;
  /// The start point, in unit coordinates.
  virtual std::vector<double> StartUnit() const = 0;
  /// Natural units from unit coordinates (each clamped into [0, 1] first).
  virtual std::vector<double> FromUnit(const std::vector<double>& u) const = 0;
  [[nodiscard]] virtual Evaluation Evaluate(const std::vector<double>& x) const = 0;
  /// Evaluate, abandoned soon after *stop becomes true (not null): throws Interrupted. A
  /// problem whose evaluations are short need not override it (then it is Evaluate).
  [[nodiscard]] virtual Evaluation EvaluateUnlessStopped(const std::vector<double>& x,
                                                         const std::atomic<bool>* /*stop*/) const {
    return Evaluate(x);
  }
};

/// Thrown by SearchProblem::EvaluateUnlessStopped when its stop flag is set during the evaluation.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

class Evaluator : public SearchProblem {
 public:
  /// Validates the problem, resolves the RR uncertainty once (derived uncertainty does not depend on the tuned
  /// parameters) and designs the reference controller; throws std::invalid_argument. Each Evaluate is one design
  /// (lqr.horizon steps) and one study of problem.plants plants; a failed design is in design_ok, never thrown.
  explicit Evaluator(TuningProblem problem);

  const TuningProblem& problem() const { return problem_; }
  int num_parameters() const override { return static_cast<int>(problem_.parameters.size()); }
  int num_constraints() const override { return 2 * problem_.scenario.num_modes(); }
  bool maximize() const override { return Maximized(problem_.objective); }
  /// worst-radius has its smooth max; impedance-margin's single grid point is
  /// smooth where the worst plant does not change.
  bool smooth() const override {
    return problem_.objective == Objective::kWorstRadius || problem_.objective == Objective::kImpedanceMargin;
  }
  std::vector<double> StartUnit() const override { return ToUnit(StartPoint()); }
  /// The start: the scenario's own values, clamped into the bounds.
  std::vector<double> StartPoint() const;
  /// −3 dB bandwidth per mode of the reference design [Hz].
  const std::vector<double>& reference_f3db() const { return reference_f3db_; }

  /// The scenario with the parameters set, RR uncertainty explicit (scale applied).
  hri::Scenario ScenarioAt(const std::vector<double>& x) const;
  [[nodiscard]] Evaluation Evaluate(const std::vector<double>& x) const override;
  /// The study stops at its next plant once *stop is true (each worker thread within one plant's
  /// grid, a few milliseconds): throws Interrupted. Not with problem.communicator (the processes'
  /// flags are agreed between evaluations only, TuneOptions::stop): then it is Evaluate.
  [[nodiscard]] Evaluation EvaluateUnlessStopped(const std::vector<double>& x,
                                                 const std::atomic<bool>* stop) const override;

  /// Normalized coordinates u ∈ [0, 1]^d (log or linear per parameter) and back.
  std::vector<double> ToUnit(const std::vector<double>& x) const;
  std::vector<double> FromUnit(const std::vector<double>& u) const override;

 private:
  /// The study of one evaluation on `sc` (ScenarioAt): problem.plants, the objective's grid and path.
  hri::RobustnessOptions StudyOptionsAt(const hri::Scenario& sc) const;

  TuningProblem problem_;
  std::vector<double> reference_f3db_;
};

}  // namespace mjls::tuning
