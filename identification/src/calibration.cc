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
// log-parameters, DynamicNumericDiffCostFunction). Inside the cost we run a
// fixed-size (4×4) copy of core's LQR-DMJLS step in the same Joseph form; the
// final gains are recomputed with core::SolveLqrRecursion itself.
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
#include <thread>

#include <ceres/ceres.h>

#include "mjls/core/jump_linear_system.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/riccati.h"

namespace mjls::identification {
namespace {

using Matrix4 = Eigen::Matrix4d;
using Vector4 = Eigen::Vector4d;
using RowVector4 = Eigen::RowVector4d;

constexpr int kStates = 4;

// The problem in fixed-size form for the hot loop.
struct FastPlant {
  std::vector<Matrix4> F;
  std::vector<Vector4> B;
};

FastPlant BuildFastPlant(const CalibrationProblem& problem, const hri::RobotParameters& robot) {
  FastPlant plant;
  for (const auto& human : problem.humans) {
    const hri::SrparDiscrete d = hri::BuildSrparDiscrete(robot, human, problem.sample_time);
    plant.F.push_back(d.F);
    plant.B.push_back(d.B);
  }
  return plant;
}

// `steps` backward steps of LQR-DMJLS from terminal·I; gains after steps − 1
// and after `steps` steps. Same Joseph form as core's LqrModeStep.
bool FastRecursion(const CalibrationProblem& problem, const FastPlant& plant, int steps,
                   std::vector<RowVector4>* K_before_last, std::vector<RowVector4>* K_last) {
  const int s = static_cast<int>(plant.F.size());
  const Matrix4 Q = problem.Q_diag.asDiagonal();
  std::vector<Matrix4> P(s, problem.terminal * Matrix4::Identity()), P_new(s);
  K_before_last->assign(s, RowVector4::Zero());
  K_last->assign(s, RowVector4::Zero());
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < s; ++i) {
      Matrix4 Psi = problem.transition(i, 0) * P[0];
      for (int j = 1; j < s; ++j) Psi += problem.transition(i, j) * P[j];
      const Vector4 PsiB = Psi * plant.B[i];
      const double S = problem.R + plant.B[i].dot(PsiB);
      const RowVector4 K = -(PsiB.transpose() * plant.F[i]) / S;
      const Matrix4 A = plant.F[i] + plant.B[i] * K;
      const Matrix4 next = A.transpose() * Psi * A + problem.R * K.transpose() * K + Q;
      P_new[i] = 0.5 * (next + next.transpose());
      (*K_before_last)[i] = (*K_last)[i];
      (*K_last)[i] = K;
    }
    std::swap(P, P_new);
  }
  for (int i = 0; i < s; ++i)
    if (!(*K_last)[i].allFinite() || !P[i].allFinite()) return false;
  return true;
}

double Scale(const CalibrationProblem& problem, int i, int c) {
  return std::max(std::abs(problem.published[i](c)), problem.half_unit[i](c));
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

// Residuals for a parameter vector; false when the model cannot be evaluated.
bool EvaluateResiduals(const CalibrationProblem& problem, const Layout& layout, const double* theta,
                       double* residuals) {
  const hri::RobotParameters robot = Unpack(problem, layout, theta);
  FastPlant plant;
  try {
    plant = BuildFastPlant(problem, robot);
  } catch (const std::exception&) {
    return false;
  }
  std::vector<RowVector4> K_lo, K_hi;
  std::vector<RowVector4> K(plant.F.size());
  if (layout.fit_horizon) {
    const double N = std::exp(theta[layout.free.size()]);
    const int n0 = std::max(1, static_cast<int>(std::floor(N)));
    const double frac = std::clamp(N - n0, 0.0, 1.0);
    // K after n0 steps is K_lo of an (n0 + 1)-step run.
    if (!FastRecursion(problem, plant, n0 + 1, &K_lo, &K_hi)) return false;
    for (std::size_t i = 0; i < K.size(); ++i) K[i] = (1.0 - frac) * K_lo[i] + frac * K_hi[i];
  } else {
    if (!FastRecursion(problem, plant, layout.fixed_horizon, &K_lo, &K_hi)) return false;
    K = K_hi;
  }
  int r = 0;
  for (std::size_t i = 0; i < K.size(); ++i)
    for (int c = 0; c < kStates; ++c, ++r)
      residuals[r] = (K[i](c) - problem.published[i](c)) / Scale(problem, static_cast<int>(i), c);
  return true;
}

// Ceres functor: never throws across the library boundary.
class GainResidual {
 public:
  GainResidual(const CalibrationProblem& problem, Layout layout)
      : problem_(problem), layout_(std::move(layout)) {}
  bool operator()(double const* const* parameters, double* residuals) const {
    try {
      return EvaluateResiduals(problem_, layout_, parameters[0], residuals);
    } catch (...) {
      return false;
    }
  }

 private:
  const CalibrationProblem& problem_;
  Layout layout_;
};

struct SolveOutcome {
  std::vector<double> theta;
  double cost = std::numeric_limits<double>::infinity();
  int iterations = 0;
  bool usable = false;
  std::string message;
};

SolveOutcome Solve(const CalibrationProblem& problem, const CalibrationOptions& options,
                   const Layout& layout, std::vector<double> theta,
                   const std::vector<double>& lower, const std::vector<double>& upper) {
  SolveOutcome outcome;
  const int num_residuals = kStates * static_cast<int>(problem.humans.size());
  std::vector<double> check(num_residuals);
  if (!EvaluateResiduals(problem, layout, theta.data(), check.data())) {
    outcome.theta = theta;
    outcome.message = "model not evaluable at the starting point";
    return outcome;
  }
  ceres::NumericDiffOptions diff;
  diff.relative_step_size = options.relative_step;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<GainResidual, ceres::CENTRAL>(
      new GainResidual(problem, layout), ceres::TAKE_OWNERSHIP, diff);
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

double CostAt(const CalibrationProblem& problem, const Layout& layout, const std::vector<double>& theta) {
  std::vector<double> r(kStates * problem.humans.size());
  if (!EvaluateResiduals(problem, layout, theta.data(), r.data()))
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

double HalfUnitOfLastDigit(const std::string& text) {
  std::size_t used = 0;
  try {
    (void)std::stod(text, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument("published gain: expected a decimal number, got '" + text + "'");
  }
  if (used != text.size())
    throw std::invalid_argument("published gain: expected a decimal number, got '" + text + "'");
  const std::size_t exponent = text.find_first_of("eE");
  const std::string mantissa = text.substr(0, exponent);
  const int power = exponent == std::string::npos ? 0 : std::stoi(text.substr(exponent + 1));
  const std::size_t dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return 0.5 * std::pow(10.0, power - decimals);
}

void CalibrationProblem::Validate() const {
  initial.Validate();
  const int s = static_cast<int>(humans.size());
  if (s < 1) throw std::invalid_argument("human_modes: expected at least one mode");
  for (int i = 0; i < s; ++i) humans[i].Validate("human_modes[" + std::to_string(i) + "]");
  if (transition.rows() != s || transition.cols() != s)
    throw std::invalid_argument("transition: expected " + std::to_string(s) + "x" +
                                std::to_string(s) + " (one row per human mode)");
  (void)core::MarkovChain(transition);  // throws naming "transition"
  RequireFinitePositive(sample_time, "sample_time");
  if (Q_diag.size() != kStates || !Q_diag.allFinite() || (Q_diag.array() < 0.0).any())
    throw std::invalid_argument("lqr.Q_diag: expected 4 finite entries >= 0");
  RequireFinitePositive(R, "lqr.R");
  RequireFinitePositive(terminal, "lqr.terminal");
  if (static_cast<int>(published.size()) != s || static_cast<int>(half_unit.size()) != s)
    throw std::invalid_argument("published gains: expected one row of 4 gains per mode (" +
                                std::to_string(s) + ")");
  for (int i = 0; i < s; ++i) {
    if (published[i].size() != kStates || !published[i].allFinite())
      throw std::invalid_argument("published gains[" + std::to_string(i) + "]: expected 4 finite numbers");
    if (half_unit[i].size() != kStates || !(half_unit[i].array() > 0.0).all())
      throw std::invalid_argument("published rounding[" + std::to_string(i) +
                                  "]: expected 4 positive numbers");
  }
}

CalibrationProblem PaperCalibrationProblem(const hri::RobotParameters& initial) {
  CalibrationProblem p;
  p.initial = initial;
  p.humans = {{0.08, 5.0, 200.0}, {0.02, 0.5, 20.0}};  // Table 1
  p.transition.resize(2, 2);
  p.transition << 0.6, 0.4, 0.4, 0.6;  // Table 2
  p.sample_time = 0.002;               // Section 5.2
  p.Q_diag.resize(4);
  p.Q_diag << 1.0, 250.0, 1.0, 10.0e6;  // Table 2
  p.R = 0.5;
  p.terminal = 1e10;
  // Table 3, as printed.
  const std::vector<std::vector<std::string>> printed = {{"-0.07", "-5.60", "-0.33", "239.8"},
                                                         {"-0.04", "-2.78", "0.18", "147.0"}};
  for (const auto& row : printed) {
    Eigen::RowVectorXd K(4), h(4);
    for (int c = 0; c < 4; ++c) {
      K(c) = std::stod(row[c]);
      h(c) = HalfUnitOfLastDigit(row[c]);
    }
    p.published.push_back(K);
    p.half_unit.push_back(h);
  }
  return p;
}

bool CalibrationOptions::IsValid(std::string* why) const {
  if (free.empty()) {
    *why = "free: expected at least one parameter to fit";
    return false;
  }
  for (std::size_t a = 0; a < free.size(); ++a)
    for (std::size_t b = a + 1; b < free.size(); ++b)
      if (free[a] == free[b]) {
        *why = std::string("free: parameter ") + ToString(free[a]) + " listed twice";
        return false;
      }
  if (!(bound_factor > 1.0) || !std::isfinite(bound_factor)) {
    *why = "bound_factor: expected a finite number > 1";
    return false;
  }
  if (min_horizon < 1 || max_horizon < min_horizon) {
    *why = "min_horizon/max_horizon: expected 1 <= min_horizon <= max_horizon";
    return false;
  }
  if (horizon < 1 || (fit_horizon && (horizon < min_horizon || horizon > max_horizon))) {
    *why = "horizon: expected at least 1 step (and within [min_horizon, max_horizon] when fitted), got " +
           std::to_string(horizon);
    return false;
  }
  if (multistarts < 1) {
    *why = "multistarts: expected at least 1";
    return false;
  }
  if (!(start_spread >= 1.0) || !std::isfinite(start_spread)) {
    *why = "start_spread: expected a finite number >= 1";
    return false;
  }
  if (max_iterations < 1) {
    *why = "max_iterations: expected at least 1";
    return false;
  }
  if (!(relative_step > 0.0) || !(relative_step < 0.1)) {
    *why = "relative_step: expected a number in (0, 0.1)";
    return false;
  }
  if (num_threads < 1) {
    *why = "num_threads: expected at least 1";
    return false;
  }
  return true;
}

std::vector<Eigen::MatrixXd> LqrGainsForRobot(const CalibrationProblem& problem,
                                              const hri::RobotParameters& robot, int horizon) {
  const core::MarkovChain chain(problem.transition);
  const core::JumpLinearSystem system =
      hri::BuildSrparJumpSystem(robot, problem.humans, chain, problem.sample_time);
  const int s = system.num_modes();
  const core::QuadraticWeights weights(
      std::vector<Eigen::MatrixXd>(s, Eigen::MatrixXd(problem.Q_diag.asDiagonal())),
      std::vector<Eigen::MatrixXd>(s, Eigen::MatrixXd::Constant(1, 1, problem.R)));
  core::RecursionOptions options;
  options.max_iterations = horizon;
  options.tolerance = 0.0;  // exactly N steps
  const core::RecursionResult result = core::SolveLqrRecursion(
      system, weights, core::ScaledIdentityTerminal(system, problem.terminal), options);
  return result.K;
}

std::vector<GainComparison> CompareGains(const CalibrationProblem& problem,
                                         const std::vector<Eigen::MatrixXd>& K) {
  std::vector<GainComparison> table;
  for (std::size_t i = 0; i < problem.published.size() && i < K.size(); ++i) {
    for (int c = 0; c < kStates; ++c) {
      GainComparison g;
      g.mode = static_cast<int>(i);
      g.entry = c;
      g.published = problem.published[i](c);
      g.ours = K[i](0, c);
      g.half_unit = problem.half_unit[i](c);
      g.residual = (g.ours - g.published) / Scale(problem, static_cast<int>(i), c);
      g.within_rounding = std::abs(g.ours - g.published) <= g.half_unit * (1.0 + 1e-12);
      table.push_back(g);
    }
  }
  return table;
}

CalibrationResult CalibrateRobot(const CalibrationProblem& problem, const CalibrationOptions& options) {
  problem.Validate();
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  for (RobotParameter p : options.free)
    if (!(Get(problem.initial, p) > 0.0))
      throw std::invalid_argument(std::string("robot.") + ToString(p) +
                                  ": a fitted parameter needs a positive starting value (log scale)");

  Layout layout{options.free, options.fit_horizon, options.horizon};
  const int n = layout.size();
  const int n_robot = static_cast<int>(options.free.size());
  std::vector<double> theta0(n), lower(n), upper(n);
  const double log_bound = std::log(options.bound_factor);
  for (int k = 0; k < n_robot; ++k) {
    theta0[k] = std::log(Get(problem.initial, options.free[k]));
    lower[k] = theta0[k] - log_bound;
    upper[k] = theta0[k] + log_bound;
  }
  if (options.fit_horizon) {
    theta0[n_robot] = std::log(static_cast<double>(options.horizon));
    lower[n_robot] = std::log(static_cast<double>(options.min_horizon));
    upper[n_robot] = std::log(static_cast<double>(options.max_horizon));
  }

  // Starting points: the given one, then log-uniform draws around it.
  std::vector<std::vector<double>> starts(options.multistarts, theta0);
  std::mt19937_64 rng(options.seed);
  const double log_spread = std::log(options.start_spread);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int m = 1; m < options.multistarts; ++m)
    for (int k = 0; k < n; ++k)
      starts[m][k] = std::clamp(theta0[k] + log_spread * unit(rng), lower[k], upper[k]);

  std::vector<SolveOutcome> outcomes(options.multistarts);
  // With the horizon free, each start is solved in two stages: the robot
  // parameters at the start's N (K1, K2, K_int barely depend on N), then
  // everything jointly. Fitting N first from a wrong robot lets the 1/N decay
  // of K3 absorb robot errors and drift to a horizon bound.
  auto solve_start = [&](const std::vector<double>& start) {
    if (!options.fit_horizon) return Solve(problem, options, layout, start, lower, upper);
    Layout stage1{options.free, false,
                  std::max(1, static_cast<int>(std::lround(std::exp(start[n_robot]))))};
    std::vector<double> robot_start(start.begin(), start.begin() + n_robot);
    std::vector<double> lo(lower.begin(), lower.begin() + n_robot);
    std::vector<double> hi(upper.begin(), upper.begin() + n_robot);
    const SolveOutcome first = Solve(problem, options, stage1, robot_start, lo, hi);
    std::vector<double> joint = start;
    if (first.usable) std::copy(first.theta.begin(), first.theta.end(), joint.begin());
    SolveOutcome second = Solve(problem, options, layout, joint, lower, upper);
    second.iterations += first.iterations;
    return second;
  };
  auto run = [&](int first, int stride) {
    for (int m = first; m < options.multistarts; m += stride) outcomes[m] = solve_start(starts[m]);
  };
  const int threads = std::min(options.num_threads, options.multistarts);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(run, t, threads);
  run(0, threads);
  for (auto& t : pool) t.join();

  CalibrationResult result;
  result.free = options.free;
  int best = -1;
  for (int m = 0; m < options.multistarts; ++m) {
    StartSummary summary;
    summary.start = Unpack(problem, layout, starts[m].data());
    summary.start_horizon = options.fit_horizon
                                ? static_cast<int>(std::lround(std::exp(starts[m][n_robot])))
                                : options.horizon;
    summary.cost = outcomes[m].cost;
    summary.iterations = outcomes[m].iterations;
    summary.usable = outcomes[m].usable;
    summary.message = outcomes[m].message;
    result.starts.push_back(summary);
    if (outcomes[m].usable && std::isfinite(outcomes[m].cost) &&
        (best < 0 || outcomes[m].cost < outcomes[best].cost))
      best = m;
  }
  if (best < 0) {
    result.robot = problem.initial;
    result.horizon = options.horizon;
    result.message = "no starting point gave a usable solution (" + outcomes[0].message + ")";
    return result;
  }
  result.best_start = best;
  std::vector<double> theta = outcomes[best].theta;
  int horizon = options.horizon;
  if (options.fit_horizon) {
    // Round N to the better neighbouring integer, then polish the robot
    // parameters at that fixed N.
    const double N = std::exp(theta[n_robot]);
    Layout fixed{options.free, false, 0};
    std::vector<double> robot_theta(theta.begin(), theta.begin() + n_robot);
    std::vector<double> lo(lower.begin(), lower.begin() + n_robot);
    std::vector<double> hi(upper.begin(), upper.begin() + n_robot);
    double best_cost = std::numeric_limits<double>::infinity();
    std::vector<double> best_theta = robot_theta;
    const int candidates[2] = {std::max(1, static_cast<int>(std::floor(N))),
                               std::max(1, static_cast<int>(std::ceil(N)))};
    for (int candidate : candidates) {
      fixed.fixed_horizon = candidate;
      SolveOutcome polished = Solve(problem, options, fixed, robot_theta, lo, hi);
      const double c = polished.usable ? polished.cost : CostAt(problem, fixed, robot_theta);
      if (c < best_cost) {
        best_cost = c;
        best_theta = polished.usable ? polished.theta : robot_theta;
        horizon = candidate;
      }
      if (candidates[0] == candidates[1]) break;
    }
    theta = best_theta;
    theta.resize(n_robot);
  }
  Layout final_layout{options.free, false, horizon};
  result.robot = Unpack(problem, final_layout, theta.data());
  result.horizon = horizon;
  result.K = LqrGainsForRobot(problem, result.robot, horizon);
  result.table = CompareGains(problem, result.K);
  for (const auto& g : result.table) {
    result.cost += 0.5 * g.residual * g.residual;
    result.max_abs_residual = std::max(result.max_abs_residual, std::abs(g.residual));
    result.within_rounding += g.within_rounding ? 1 : 0;
  }
  result.all_within_rounding = result.within_rounding == static_cast<int>(result.table.size());
  result.success = true;
  std::ostringstream os;
  os << "best of " << options.multistarts << " starts (start " << best << "): "
     << result.within_rounding << " of " << result.table.size()
     << " gains within the published rounding; " << outcomes[best].message;
  result.message = os.str();
  return result;
}

}  // namespace mjls::identification
