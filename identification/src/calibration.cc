#include "mjls/identification/calibration.h"

// Calibration of the SRPAR constants against the published LQR-DMJLS gains.
//
// Identifiability. With J_l = J_plat + J_h, C_l = C_plat + C_h, M = M_meq,
// B_m = B_meq, the continuous model (DESIGN.md) has entries
//   A₀₁ = −K_s/M − (K_h + K_s𝒥²)/J_l,   A₂₀ = −1/(K_s𝒥),
//   B₀ = K_s/(ρN_p)·(C_l/J_l − B_m/M) + ρN_p K_s C_m/M,   B₂ = 1/(ρN_p𝒥).
// Expanding B_m = ρ²(C_p + N_p²C_m):
//   K_s B_m/(ρN_p M) = K_s ρ C_p/(N_p M) + ρN_p K_s C_m/M,
// so the C_m terms cancel and B₀ = K_s/(ρN_p)·C_l/J_l − K_s ρ C_p/(N_p M).
// The gains therefore see only K_s, 𝒥, J_plat, C_plat, M, ρN_p and
// ρC_p/N_p: seven combinations. C_m is not identifiable at all, J_p and J_m
// only through M, N_p and ρ only through ρN_p and ρ/N_p (which, with C_p free,
// leaves one of them redundant). The default free set is
// {K_s, 𝒥, J_plat, C_plat, J_m, C_p, ρ} with C_m, J_p, N_p fixed.
//
// Residuals. r = (K_ours − K_pub)/max(|K_pub|, h) with h half a unit of the
// last published digit: relative errors, floored so a published 0.0 does not
// blow up. "Within rounding" is |K_ours − K_pub| ≤ h.
//
// Derivatives. The gains come out of N steps of the backward recursion, so
// Ceres differentiates numerically (central differences on the
// log-parameters, DynamicNumericDiffCostFunction). Inside the cost we run
// core::SolveLqrAtHorizons, the LQR-DMJLS step of core::SolveLqrRecursion in
// fixed-size (4×4) storage; the final gains come from core::SolveLqrRecursion.
//
// Horizon. The φ_l gain decays like 1/N (the marginal mode, DESIGN.md), so
// N is a real unknown. With fit_horizon, log N is one more parameter and the
// gains are interpolated linearly between ⌊N⌋ and ⌊N⌋+1 steps (continuous,
// piecewise smooth); the result is then rounded to the better neighbouring
// integer and polished at that fixed N. Each start first fits the robot at its
// own N, then N and the robot jointly.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include <ceres/ceres.h>

#include "mjls/core/jump_linear_system.h"
#include "mjls/core/riccati.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/parallel_for.h"
#include "mjls/core/riccati.h"

namespace mjls::identification {
namespace {

constexpr int kStates = 4;

double Scale(const CalibrationProblem& problem, int i, int c) {
  const hri::PublishedNumber& k = problem.published[i][c];
  return std::max(std::abs(k.value), k.half_unit);
}

// The problem's design in core's types, built once per fit and shared
// read-only by the threads.
struct Design {
  core::MarkovChain chain;
  core::QuadraticWeights weights;
  std::vector<Eigen::MatrixXd> terminal;
};

Design MakeDesign(const CalibrationProblem& problem) {
  const std::size_t s = problem.humans.size();
  core::QuadraticWeights weights(
      std::vector<Eigen::MatrixXd>(s, Eigen::MatrixXd(problem.Q_diag.asDiagonal())),
      std::vector<Eigen::MatrixXd>(s, Eigen::MatrixXd::Constant(1, 1, problem.R)));
  return {core::MarkovChain(problem.transition), std::move(weights),
          std::vector<Eigen::MatrixXd>(s, problem.terminal * Eigen::MatrixXd::Identity(kStates, kStates))};
}

// The parameter vector: log of each free robot parameter, then log N when the
// horizon is fitted.
struct Layout {
  std::vector<RobotParameter> free;
  bool fit_horizon = false;
  int fixed_horizon = 0;
  int size() const { return static_cast<int>(free.size()) + (fit_horizon ? 1 : 0); }
};

hri::RobotParameters Unpack(const CalibrationProblem& problem, const Layout& layout,
                             const double* theta) {
  hri::RobotParameters robot = problem.initial;
  for (std::size_t k = 0; k < layout.free.size(); ++k) Set(layout.free[k], std::exp(theta[k]), &robot);
  return robot;
}

// Gains at the horizon of `layout` (interpolated between ⌊N⌋ and ⌊N⌋ + 1
// steps when N is fitted); false when the model cannot be evaluated.
bool GainsAt(const CalibrationProblem& problem, const Design& design, const Layout& layout,
             const double* theta, std::vector<Eigen::MatrixXd>* K) {
  const hri::RobotParameters robot = Unpack(problem, layout, theta);
  int n0 = layout.fixed_horizon;
  double frac = 0.0;
  if (layout.fit_horizon) {
    const double N = std::exp(theta[layout.free.size()]);
    n0 = std::max(1, static_cast<int>(std::floor(N)));
    frac = std::clamp(N - n0, 0.0, 1.0);
  }
  core::HorizonGains gains;
  try {
    const core::JumpLinearSystem system =
        hri::BuildSrparJumpSystem(robot, problem.humans, design.chain, problem.sample_time);
    gains = core::SolveLqrAtHorizons(system, design.weights, design.terminal,
                                     layout.fit_horizon ? std::vector<int>{n0, n0 + 1} : std::vector<int>{n0});
  } catch (const std::exception&) {
    return false;  // e.g. a robot the model refuses
  }
  if (gains.termination != core::Termination::kHorizonReached) return false;
  *K = gains.K[0];
  if (layout.fit_horizon)
    for (std::size_t i = 0; i < K->size(); ++i) (*K)[i] = (1.0 - frac) * gains.K[0][i] + frac * gains.K[1][i];
  return true;
}

// Residuals for a parameter vector; false when the model cannot be evaluated.
bool EvaluateResiduals(const CalibrationProblem& problem, const Design& design, const Layout& layout,
                       const double* theta, double* residuals) {
  std::vector<Eigen::MatrixXd> K;
  if (!GainsAt(problem, design, layout, theta, &K)) return false;
  int r = 0;
  for (std::size_t i = 0; i < K.size(); ++i)
    for (int c = 0; c < kStates; ++c, ++r)
      residuals[r] = (K[i](0, c) - problem.published[i][c].value) / Scale(problem, static_cast<int>(i), c);
  return true;
}

// Ceres functor: never throws across the library boundary.
class GainResidual {
 public:
  GainResidual(const CalibrationProblem& problem, const Design& design, Layout layout)
      : problem_(problem), design_(design), layout_(std::move(layout)) {}
  bool operator()(double const* const* parameters, double* residuals) const {
    try {
      return EvaluateResiduals(problem_, design_, layout_, parameters[0], residuals);
    } catch (...) {
      return false;
    }
  }

 private:
  const CalibrationProblem& problem_;
  const Design& design_;
  Layout layout_;
};

struct SolveOutcome {
  std::vector<double> theta;
  double cost = std::numeric_limits<double>::infinity();
  int iterations = 0;
  bool usable = false;
  std::string message;
};

SolveOutcome Solve(const CalibrationProblem& problem, const Design& design,
                   const CalibrationOptions& options, const Layout& layout, std::vector<double> theta,
                   const std::vector<double>& lower, const std::vector<double>& upper) {
  SolveOutcome outcome;
  const int num_residuals = kStates * static_cast<int>(problem.humans.size());
  std::vector<double> check(num_residuals);
  if (!EvaluateResiduals(problem, design, layout, theta.data(), check.data())) {
    outcome.theta = theta;
    outcome.message = "model not evaluable at the starting point";
    return outcome;
  }
  ceres::NumericDiffOptions diff;
  diff.relative_step_size = options.relative_step;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<GainResidual, ceres::CENTRAL>(
      new GainResidual(problem, design, layout), ceres::TAKE_OWNERSHIP, diff);
  cost->AddParameterBlock(layout.size());
  cost->SetNumResiduals(num_residuals);
  ceres::Problem ceres_problem;
  ceres_problem.AddResidualBlock(cost, nullptr, theta.data());
  for (int k = 0; k < layout.size(); ++k) {
    ceres_problem.SetParameterLowerBound(theta.data(), k, lower[k]);
    ceres_problem.SetParameterUpperBound(theta.data(), k, upper[k]);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-16;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &ceres_problem, &summary);
  outcome.theta = theta;
  outcome.iterations = static_cast<int>(summary.iterations.size());
  outcome.usable = summary.IsSolutionUsable();
  outcome.cost = summary.final_cost;
  outcome.message = ceres::TerminationTypeToString(summary.termination_type) + std::string(": ") +
                    summary.message;
  return outcome;
}

double CostAt(const CalibrationProblem& problem, const Design& design, const Layout& layout,
              const std::vector<double>& theta) {
  std::vector<double> r(kStates * problem.humans.size());
  if (!EvaluateResiduals(problem, design, layout, theta.data(), r.data()))
    return std::numeric_limits<double>::infinity();
  double c = 0.0;
  for (double v : r) c += v * v;
  return 0.5 * c;
}

void RequireFinitePositive(double v, const std::string& field) {
  if (!std::isfinite(v) || !(v > 0.0))
    throw std::invalid_argument(field + ": expected a positive finite number, got " + std::to_string(v));
}

}  // namespace

std::vector<RobotParameter> DefaultFreeParameters() {
  return {RobotParameter::kK_s, RobotParameter::kJacobian, RobotParameter::kJ_plat,
          RobotParameter::kC_plat, RobotParameter::kJ_m, RobotParameter::kC_p, RobotParameter::kRho};
}

void CalibrationProblem::Validate() const {
  initial.Validate();
  const int s = static_cast<int>(humans.size());
  if (s < 1) throw std::invalid_argument("human_modes: expected at least one mode");
  for (int i = 0; i < s; ++i) humans[i].Validate("human_modes[" + std::to_string(i + 1) + "]");
  if (transition.rows() != s || transition.cols() != s)
    throw std::invalid_argument("transition: expected " + std::to_string(s) + "x" +
                                std::to_string(s) + " (one row per human mode)");
  (void)core::MarkovChain(transition);  // throws naming "transition"
  RequireFinitePositive(sample_time, "sample_time");
  if (Q_diag.size() != kStates || !Q_diag.allFinite() || (Q_diag.array() < 0.0).any())
    throw std::invalid_argument("lqr.Q_diag: expected 4 finite entries >= 0");
  RequireFinitePositive(R, "lqr.R");
  RequireFinitePositive(terminal, "lqr.terminal");
  if (static_cast<int>(published.size()) != s)
    throw std::invalid_argument("published: expected one row of 4 gains per mode (" + std::to_string(s) +
                                "), got " + std::to_string(published.size()));
  for (int i = 0; i < s; ++i) {
    const std::string where = "published[" + std::to_string(i + 1) + "]";
    if (published[i].size() != kStates)
      throw std::invalid_argument(where + ": expected 4 gains [K1 K2 K3 K_int], got " +
                                  std::to_string(published[i].size()));
    for (const hri::PublishedNumber& k : published[i])
      if (!std::isfinite(k.value) || !(k.half_unit > 0.0) || !std::isfinite(k.half_unit))
        throw std::invalid_argument(where + ": expected finite gains with a positive finite half unit");
  }
}

CalibrationProblem PaperCalibrationProblem(const hri::PublishedResults& paper,
                                           const hri::RobotParameters& initial) {
  CalibrationProblem p;
  p.initial = initial;
  p.humans = paper.human_modes;       // Table 1
  p.transition = paper.transition;    // Table 2
  p.sample_time = paper.sample_time;  // Section 5.2
  p.Q_diag = paper.Q_diag;            // Table 2
  p.R = paper.R;
  p.terminal = paper.terminal;
  p.published = paper.lqr_gains;  // Table 3
  return p;
}

bool CalibrationOptions::IsValid(std::string* why) const {
  if (free.empty()) {
    if (why != nullptr) *why = "free: expected at least one parameter to fit";
    return false;
  }
  for (std::size_t a = 0; a < free.size(); ++a)
    for (std::size_t b = a + 1; b < free.size(); ++b)
      if (free[a] == free[b]) {
        if (why != nullptr) *why = std::string("free: parameter ") + ToString(free[a]) + " listed twice";
        return false;
      }
  if (!(bound_factor > 1.0) || !std::isfinite(bound_factor)) {
    if (why != nullptr) *why = "bound_factor: expected a finite number > 1";
    return false;
  }
  if (min_horizon < 1 || max_horizon < min_horizon || max_horizon > core::kMaxRecursionSteps) {
    if (why != nullptr)
      *why = "min_horizon/max_horizon: expected 1 <= min_horizon <= max_horizon <= " +
             std::to_string(core::kMaxRecursionSteps);
    return false;
  }
  if (horizon < 1 || horizon > core::kMaxRecursionSteps ||
      (fit_horizon && (horizon < min_horizon || horizon > max_horizon))) {
    if (why != nullptr)
      *why = "horizon: expected 1.." + std::to_string(core::kMaxRecursionSteps) +
             " steps (and within [min_horizon, max_horizon] when fitted), got " + std::to_string(horizon);
    return false;
  }
  if (multistarts < 1) {
    if (why != nullptr) *why = "multistarts: expected at least 1";
    return false;
  }
  if (!(start_spread >= 1.0) || !std::isfinite(start_spread)) {
    if (why != nullptr) *why = "start_spread: expected a finite number >= 1";
    return false;
  }
  if (max_iterations < 1) {
    if (why != nullptr) *why = "max_iterations: expected at least 1";
    return false;
  }
  if (!(relative_step > 0.0) || !(relative_step < 0.1)) {
    if (why != nullptr) *why = "relative_step: expected a number in (0, 0.1)";
    return false;
  }
  if (num_threads < 1) {
    if (why != nullptr) *why = "num_threads: expected at least 1";
    return false;
  }
  return true;
}

std::vector<Eigen::MatrixXd> LqrGainsForRobot(const CalibrationProblem& problem,
                                              const hri::RobotParameters& robot, int horizon) {
  const Design design = MakeDesign(problem);
  const core::JumpLinearSystem system =
      hri::BuildSrparJumpSystem(robot, problem.humans, design.chain, problem.sample_time);
  core::RecursionOptions options;
  options.max_iterations = horizon;
  options.tolerance = 0.0;  // exactly N steps
  return core::SolveLqrRecursion(system, design.weights, design.terminal, options).K;
}

std::vector<GainComparison> CompareGains(const CalibrationProblem& problem,
                                         const std::vector<Eigen::MatrixXd>& K) {
  std::vector<GainComparison> table;
  for (std::size_t i = 0; i < problem.published.size() && i < K.size(); ++i) {
    for (int c = 0; c < kStates; ++c) {
      const hri::PublishedNumber& published = problem.published[i][c];
      GainComparison g;
      g.mode = static_cast<int>(i);
      g.entry = c;
      g.published = published.value;
      g.ours = K[i](0, c);
      g.half_unit = published.half_unit;
      g.residual = (g.ours - g.published) / Scale(problem, static_cast<int>(i), c);
      g.within_rounding = published.WithinRounding(g.ours);
      table.push_back(g);
    }
  }
  return table;
}

CalibrationResult EvaluateRobot(const CalibrationProblem& problem, const hri::RobotParameters& robot,
                                int horizon) {
  problem.Validate();
  robot.Validate();
  if (horizon < 1) throw std::invalid_argument("horizon: expected at least 1 step, got " + std::to_string(horizon));
  CalibrationResult result;
  result.robot = robot;
  result.horizon = horizon;
  result.K = LqrGainsForRobot(problem, robot, horizon);
  result.table = CompareGains(problem, result.K);
  for (const auto& g : result.table) {
    result.cost += 0.5 * g.residual * g.residual;
    result.max_abs_residual = std::max(result.max_abs_residual, std::abs(g.residual));
    result.within_rounding += g.within_rounding ? 1 : 0;
  }
  result.all_within_rounding = result.within_rounding == static_cast<int>(result.table.size());
  result.success = result.table.size() == kStates * problem.published.size();
  std::ostringstream os;
  os << result.within_rounding << " of " << result.table.size() << " gains within the published rounding";
  result.message = os.str();
  return result;
}

namespace {

// The search space: theta0 (log of the starting values, then log N when
// fitted) and its bounds.
struct SearchSpace {
  Layout layout;
  int n_robot = 0;
  std::vector<double> theta0, lower, upper;

  // The robot parameters' part (without log N).
  std::vector<double> RobotPart(const std::vector<double>& v) const {
    return std::vector<double>(v.begin(), v.begin() + n_robot);
  }
};

SearchSpace MakeSearchSpace(const CalibrationProblem& problem, const CalibrationOptions& options) {
  SearchSpace space{Layout{options.free, options.fit_horizon, options.horizon},
                    static_cast<int>(options.free.size()), {}, {}, {}};
  const int n = space.layout.size();
  space.theta0.resize(n);
  space.lower.resize(n);
  space.upper.resize(n);
  const double log_bound = std::log(options.bound_factor);
  for (int k = 0; k < space.n_robot; ++k) {
    space.theta0[k] = std::log(Get(problem.initial, options.free[k]));
    space.lower[k] = space.theta0[k] - log_bound;
    space.upper[k] = space.theta0[k] + log_bound;
  }
  if (options.fit_horizon) {
    space.theta0[space.n_robot] = std::log(static_cast<double>(options.horizon));
    space.lower[space.n_robot] = std::log(static_cast<double>(options.min_horizon));
    space.upper[space.n_robot] = std::log(static_cast<double>(options.max_horizon));
  }
  return space;
}

// Starting points: the given one, then log-uniform draws around it.
std::vector<std::vector<double>> DrawStarts(const SearchSpace& space, const CalibrationOptions& options) {
  std::vector<std::vector<double>> starts(options.multistarts, space.theta0);
  std::mt19937_64 rng(options.seed);
  const double log_spread = std::log(options.start_spread);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int m = 1; m < options.multistarts; ++m)
    for (int k = 0; k < space.layout.size(); ++k)
      starts[m][k] = std::clamp(space.theta0[k] + log_spread * unit(rng), space.lower[k], space.upper[k]);
  return starts;
}

// One start. With the horizon free it is solved in two stages: the robot
// parameters at the start's N (K1, K2, K_int barely depend on N), then
// everything jointly. Fitting N first from a wrong robot lets the 1/N decay
// of K3 absorb robot errors and drift to a horizon bound.
SolveOutcome SolveStart(const CalibrationProblem& problem, const Design& design,
                        const CalibrationOptions& options, const SearchSpace& space,
                        const std::vector<double>& start) {
  if (!options.fit_horizon) return Solve(problem, design, options, space.layout, start, space.lower, space.upper);
  const Layout stage1{options.free, false,
                      std::max(1, static_cast<int>(std::lround(std::exp(start[space.n_robot]))))};
  const SolveOutcome first = Solve(problem, design, options, stage1, space.RobotPart(start),
                                   space.RobotPart(space.lower), space.RobotPart(space.upper));
  std::vector<double> joint = start;
  if (first.usable) std::copy(first.theta.begin(), first.theta.end(), joint.begin());
  SolveOutcome second = Solve(problem, design, options, space.layout, joint, space.lower, space.upper);
  second.iterations += first.iterations;
  return second;
}

// The per-start summaries; returns the best usable start, or −1.
int SummarizeStarts(const CalibrationProblem& problem, const CalibrationOptions& options,
                    const SearchSpace& space, const std::vector<std::vector<double>>& starts,
                    const std::vector<SolveOutcome>& outcomes, std::vector<StartSummary>* summaries) {
  int best = -1;
  for (int m = 0; m < options.multistarts; ++m) {
    StartSummary summary;
    summary.start = Unpack(problem, space.layout, starts[m].data());
    summary.start_horizon = options.fit_horizon
                                ? static_cast<int>(std::lround(std::exp(starts[m][space.n_robot])))
                                : options.horizon;
    summary.cost = outcomes[m].cost;
    summary.iterations = outcomes[m].iterations;
    summary.usable = outcomes[m].usable;
    summary.message = outcomes[m].message;
    summaries->push_back(summary);
    if (outcomes[m].usable && std::isfinite(outcomes[m].cost) &&
        (best < 0 || outcomes[m].cost < outcomes[best].cost))
      best = m;
  }
  return best;
}

// With the horizon fitted: rounds N to the better neighbouring integer and
// polishes the robot parameters at that fixed N. Returns the robot part of
// theta; *horizon is the chosen N.
std::vector<double> PolishAtIntegerHorizon(const CalibrationProblem& problem, const Design& design,
                                           const CalibrationOptions& options, const SearchSpace& space,
                                           const std::vector<double>& theta, int* horizon) {
  const double N = std::exp(theta[space.n_robot]);
  Layout fixed{options.free, false, 0};
  const std::vector<double> robot_theta = space.RobotPart(theta);
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<double> best_theta = robot_theta;
  const int candidates[2] = {std::max(1, static_cast<int>(std::floor(N))),
                             std::max(1, static_cast<int>(std::ceil(N)))};
  for (int candidate : candidates) {
    fixed.fixed_horizon = candidate;
    const SolveOutcome polished = Solve(problem, design, options, fixed, robot_theta,
                                        space.RobotPart(space.lower), space.RobotPart(space.upper));
    const double c = polished.usable ? polished.cost : CostAt(problem, design, fixed, robot_theta);
    if (c < best_cost) {
      best_cost = c;
      best_theta = polished.usable ? polished.theta : robot_theta;
      *horizon = candidate;
    }
    if (candidates[0] == candidates[1]) break;
  }
  return best_theta;
}

}  // namespace

CalibrationResult CalibrateRobot(const CalibrationProblem& problem, const CalibrationOptions& options) {
  problem.Validate();
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  for (RobotParameter p : options.free)
    if (!(Get(problem.initial, p) > 0.0))
      throw std::invalid_argument(std::string("robot.") + ToString(p) +
                                  ": a fitted parameter needs a positive starting value (log scale)");
  const Design design = MakeDesign(problem);
  const SearchSpace space = MakeSearchSpace(problem, options);
  const std::vector<std::vector<double>> starts = DrawStarts(space, options);

  // Each start writes its own slot; exceptions reach the caller after the join.
  std::vector<SolveOutcome> outcomes(options.multistarts);
  core::ParallelFor(options.multistarts, options.num_threads, [&](int begin, int end, int) {
    for (int m = begin; m < end; ++m) {
      outcomes[m] = SolveStart(problem, design, options, space, starts[m]);
      if (options.progress) options.progress(1);
    }
  });

  std::vector<StartSummary> summaries;
  const int best = SummarizeStarts(problem, options, space, starts, outcomes, &summaries);
  if (best < 0) {
    CalibrationResult result;
    result.free = options.free;
    result.starts = std::move(summaries);
    result.robot = problem.initial;
    result.horizon = options.horizon;
    result.message = "no starting point gave a usable solution (" + outcomes[0].message + ")";
    return result;
  }
  int horizon = options.horizon;
  const std::vector<double> theta =
      options.fit_horizon ? PolishAtIntegerHorizon(problem, design, options, space, outcomes[best].theta, &horizon)
                          : outcomes[best].theta;
  const Layout final_layout{options.free, false, horizon};
  CalibrationResult result = EvaluateRobot(problem, Unpack(problem, final_layout, theta.data()), horizon);
  result.free = options.free;
  result.starts = std::move(summaries);
  result.best_start = best;
  std::ostringstream os;
  os << "best of " << options.multistarts << " starts (start " << best << "): " << result.message << "; "
     << outcomes[best].message;
  result.message = os.str();
  return result;
}

}  // namespace mjls::identification
