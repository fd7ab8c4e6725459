// `mjls calibrate [--scenario FILE] [--json OUT] [--scenario-out FILE] [--fit-horizon] ...`
//
// Fits the SRPAR robot constants (and the horizon N) so that LQR-DMJLS
// reproduces the published Table 3 gains (identification/calibration.h), prints
// the comparison table, and optionally studies the RR-DMJLS penalty μ on the
// derived uncertainty (core/uncertainty_bound.h) with --mu-sweep.

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "commands.h"
#include "mjls/core/robust_regulator.h"
#include "mjls/hri/srpar.h"
#include "mjls/core/stability.h"
#include "mjls/hri/uncertainty_bound.h"
#include "mjls/identification/calibration.h"
#include "scenario_file.h"

namespace mjls::apps {
namespace {

namespace id = mjls::identification;

struct CalibrateArgs {
  std::string scenario;
  std::string json;
  std::string scenario_out;
  bool fit_horizon = false;
  bool no_fit = false;
  int horizon = 0;  // 0: the scenario's lqr.horizon
  int min_horizon = 50;
  int max_horizon = 20000;
  std::string free;  // comma-separated; empty: the default set
  double bound_factor = 100.0;
  int multistarts = 8;
  double start_spread = 10.0;
  std::uint64_t seed = 1;
  int threads = 2;
  int max_iterations = 200;
  std::string mu_sweep;  // comma-separated μ values
};

// Published RR-DMJLS gains (paper Table 5), for the μ study.
const double kTable5[2][4] = {{-0.01, -8.36, 2.18, 80.98}, {-0.03, -3.35, 12.81, 46.86}};
const char* kGainNames[4] = {"K1", "K2", "K3", "K_int"};

// Starting value of a free parameter whose scenario value is 0 (a log-parameter
// needs a positive start): small, physically plausible magnitudes.
double ZeroStart(id::RobotParameter p) {
  switch (p) {
    case id::RobotParameter::kC_plat: return 0.1;
    case id::RobotParameter::kC_m: return 1e-5;
    case id::RobotParameter::kC_p: return 1e-4;
    case id::RobotParameter::kJ_m: return 1e-5;
    case id::RobotParameter::kJ_p: return 1e-6;
    default: return 1.0;
  }
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::vector<double> ParseMuList(const std::string& text) {
  std::vector<double> out;
  for (const auto& item : SplitList(text)) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !(v > 0.0))
      throw BadInput("--mu-sweep: expected a comma-separated list of positive numbers (or inf), got '" +
                     item + "'");
    out.push_back(v);
  }
  if (out.empty()) throw BadInput("--mu-sweep: expected at least one value");
  return out;
}

std::string Fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

std::string Sci(double v, int digits = 6) {
  std::ostringstream os;
  os << std::setprecision(digits) << v;
  return os.str();
}

id::CalibrationProblem ProblemFromScenario(const hri::Scenario& sc) {
  id::CalibrationProblem p = id::PaperCalibrationProblem(sc.robot);
  // The design comes from the scenario (paper Tables 1-2 by default); the
  // published gains are Table 3.
  p.humans = sc.human_modes;
  p.transition = sc.transition;
  p.sample_time = sc.sample_time;
  p.Q_diag = sc.lqr.Q_diag;
  p.R = sc.lqr.R;
  p.terminal = sc.lqr.terminal;
  if (p.humans.size() != p.published.size())
    throw BadInput("human_modes: calibration against Table 3 needs exactly " +
                   std::to_string(p.published.size()) + " modes, got " +
                   std::to_string(p.humans.size()));
  return p;
}

void PrintTable(const std::vector<id::GainComparison>& table, std::ostream& os) {
  os << "| mode | gain | published | ours | difference | residual | within rounding (±half unit) |\n";
  os << "|---:|---|---:|---:|---:|---:|---|\n";
  for (const auto& g : table) {
    os << "| " << g.mode + 1 << " | " << kGainNames[g.entry] << " | " << Sci(g.published, 6) << " | "
       << Sci(g.ours, 6) << " | " << Sci(g.ours - g.published, 3) << " | " << Sci(g.residual, 3)
       << " | " << (g.within_rounding ? "yes" : "no") << " (±" << Sci(g.half_unit, 2) << ") |\n";
  }
}

nlohmann::json RobotJson(const hri::RobotParameters& r) {
  nlohmann::json j;
  for (id::RobotParameter p : hri::AllRobotParameters()) j[hri::ToString(p)] = hri::Get(r, p);
  return j;
}

// The μ study: RR-DMJLS gains on the derived uncertainty for each μ.
nlohmann::json MuSweep(const hri::Scenario& sc, const std::vector<double>& mus, std::ostream& os) {
  // The scenario's `rr.bound:` options (or their defaults), as `reproduce` uses them.
  const std::vector<hri::ModeUncertaintyReport> reports = hri::DeriveSrparUncertaintyReport(
      sc.robot, sc.human_modes, sc.robustness.relative_std, sc.sample_time, sc.rr.bound);
  std::vector<core::ModeUncertainty> uncertainty;
  for (const auto& r : reports) uncertainty.push_back(r.uncertainty);
  const core::MarkovChain chain(sc.transition);
  const core::JumpLinearSystem system =
      hri::BuildSrparJumpSystem(sc.robot, sc.human_modes, chain, sc.sample_time, uncertainty);
  const core::QuadraticWeights weights = hri::Weights(sc);
  const auto terminal = core::ScaledIdentityTerminal(system, sc.lqr.terminal);
  // Reference: LQR-DMJLS and RR-DMJLS without uncertainty (H = 0), to see from
  // which μ on RR enforces the nominal model at all (it must dominate P ~ terminal).
  const core::JumpLinearSystem certain = hri::BuildSrparJumpSystem(
      sc.robot, sc.human_modes, chain, sc.sample_time,
      std::vector<core::ModeUncertainty>(
          sc.human_modes.size(),
          core::ModeUncertainty{Eigen::MatrixXd::Zero(4, 1), Eigen::MatrixXd::Zero(1, 4),
                                Eigen::MatrixXd::Zero(1, 1)}));
  core::RecursionOptions lqr_options;
  lqr_options.max_iterations = sc.lqr.horizon;
  lqr_options.tolerance = 0.0;
  const core::RecursionResult lqr = core::SolveLqrRecursion(certain, weights, terminal, lqr_options);

  nlohmann::json out;
  nlohmann::json unc = nlohmann::json::array();
  os << "\nDerived uncertainty (hri::DeriveSrparUncertainty with the scenario's rr.bound options: ours, not the "
        "paper's Table 4)\n";
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const auto& r = reports[i];
    os << "  mode " << i + 1 << ": gamma = " << Sci(r.gamma) << ", covered = " << r.covered
       << ", captured energy = " << Sci(r.captured_energy, 4)
       << ", max unmodelled = " << Sci(r.max_unmodelled, 3) << "\n"
       << "    H^T = [" << r.uncertainty.H.transpose() << "]\n"
       << "    E_F = [" << r.uncertainty.E_F << "], E_B = " << r.uncertainty.E_B(0, 0) << "\n";
    unc.push_back({{"H", ToJson(r.uncertainty.H)},
                   {"E_F", ToJson(r.uncertainty.E_F)},
                   {"E_B", ToJson(r.uncertainty.E_B)},
                   {"gamma", r.gamma},
                   {"covered", r.covered},
                   {"captured_energy", r.captured_energy},
                   {"max_unmodelled", r.max_unmodelled}});
  }
  out["uncertainty"] = unc;

  os << "\nRR-DMJLS mu study (alpha = " << sc.rr.alpha << ", N = " << sc.lqr.horizon
     << " steps, K_v = B_v = 0 for the radii; Table 5 distance = max |K - K_pub| / max(|K_pub|, half unit);\n"
     << " RR(H=0) vs LQR = max relative gain difference of RR without uncertainty from LQR-DMJLS)\n";
  os << "| mu | mode | K1 | K2 | K3 | K_int | |E_F+E_B K| | r(F+BK) | MSS radius | Table 5 distance | RR(H=0) vs LQR |\n";
  os << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  nlohmann::json rows = nlohmann::json::array();
  const double half_unit[2][4] = {{0.005, 0.005, 0.005, 0.005}, {0.005, 0.005, 0.005, 0.005}};
  for (double mu : mus) {
    core::RobustOptions options;
    options.mu = mu;
    options.alpha = sc.rr.alpha;
    options.recursion.max_iterations = sc.lqr.horizon;
    options.recursion.tolerance = 0.0;
    const core::RobustResult r = core::SolveRobustRecursion(system, weights, terminal, options);
    const core::RobustResult r0 = core::SolveRobustRecursion(certain, weights, terminal, options);
    double nominal_gap = std::numeric_limits<double>::infinity();
    if (r0.K.size() == lqr.K.size()) {
      nominal_gap = 0.0;
      for (std::size_t i = 0; i < lqr.K.size(); ++i)
        nominal_gap = std::max(nominal_gap, (r0.K[i] - lqr.K[i]).cwiseAbs().maxCoeff() /
                                                lqr.K[i].cwiseAbs().maxCoeff());
    }
    nlohmann::json row;
    row["mu"] = mu;
    row["termination"] = ToString(r.termination);
    if (r.K.size() != uncertainty.size()) {
      os << "| " << Sci(mu, 3) << " | - | recursion " << ToString(r.termination) << ": "
         << r.message << " |\n";
      rows.push_back(row);
      continue;
    }
    const auto A = core::ClosedLoop(system, r.K);
    const auto radii = core::ModeSpectralRadii(A);
    const double mss = core::MeanSquareRadius(chain, A);
    double distance = 0.0;
    for (std::size_t i = 0; i < r.K.size() && i < 2; ++i)
      for (int c = 0; c < 4; ++c)
        distance = std::max(distance, std::abs(r.K[i](0, c) - kTable5[i][c]) /
                                          std::max(std::abs(kTable5[i][c]), half_unit[i][c]));
    nlohmann::json K = nlohmann::json::array();
    for (std::size_t i = 0; i < r.K.size(); ++i) {
      const double limit =
          (uncertainty[i].E_F + uncertainty[i].E_B * r.K[i]).norm();
      os << "| " << Sci(mu, 3) << " | " << i + 1;
      for (int c = 0; c < 4; ++c) os << " | " << Fixed(r.K[i](0, c), 4);
      os << " | " << Sci(limit, 3) << " | " << Fixed(radii[i], 9) << " | " << Fixed(mss, 9) << " | "
         << Sci(distance, 3) << " | " << Sci(nominal_gap, 3) << " |\n";
      K.push_back(ToJson(r.K[i]));
    }
    row["K"] = K;
    row["mode_radii"] = radii;
    row["mss_radius"] = mss;
    row["table5_distance"] = distance;
    row["rr_without_uncertainty_vs_lqr"] = nominal_gap;
    row["min_rcond"] = r.min_rcond;
    rows.push_back(row);
  }
  out["rows"] = rows;
  return out;
}

void RunCalibrate(const CalibrateArgs& args) {
  hri::Scenario sc = LoadScenario(args.scenario);
  const std::string source = args.scenario.empty() ? "embedded scenarios/srpar_paper.yaml" : args.scenario;
  std::vector<double> mus;
  if (!args.mu_sweep.empty()) mus = ParseMuList(args.mu_sweep);

  id::CalibrationOptions options;
  if (!args.free.empty()) {
    options.free.clear();
    for (const auto& name : SplitList(args.free)) {
      id::RobotParameter p;
      if (!hri::FromString(name, &p))
        throw BadInput("--free: unknown robot parameter '" + name +
                       "' (expected K_s, jacobian, J_plat, C_plat, J_m, C_m, J_p, C_p, N_p, rho)");
      options.free.push_back(p);
    }
  }
  options.horizon = args.horizon > 0 ? args.horizon : sc.lqr.horizon;
  options.fit_horizon = args.fit_horizon;
  options.min_horizon = args.min_horizon;
  options.max_horizon = args.max_horizon;
  options.bound_factor = args.bound_factor;
  options.multistarts = args.multistarts;
  options.start_spread = args.start_spread;
  options.seed = args.seed;
  options.num_threads = args.threads;
  options.max_iterations = args.max_iterations;
  if (args.fit_horizon)
    options.horizon = std::clamp(options.horizon, options.min_horizon, options.max_horizon);
  std::string why;
  if (!options.IsValid(&why)) throw BadInput("--" + why);

  id::CalibrationProblem problem = ProblemFromScenario(sc);
  std::vector<std::string> notes;
  for (id::RobotParameter p : options.free) {
    if (!args.no_fit && hri::Get(problem.initial, p) == 0.0) {
      hri::Set(p, ZeroStart(p), &problem.initial);
      notes.push_back(std::string("robot.") + hri::ToString(p) + " is 0 in the scenario; fitted from " +
                      Sci(ZeroStart(p)) + " (a log-parameter needs a positive start)");
    }
  }

  nlohmann::json out;
  out["scenario"] = source;
  out["initial_robot"] = RobotJson(problem.initial);
  std::cout << "mjls calibrate: " << source << "\n";
  for (const auto& n : notes) std::cout << "  note: " << n << "\n";

  id::CalibrationResult result;
  if (args.no_fit) {
    result.robot = problem.initial;
    result.horizon = options.horizon;
    result.K = id::LqrGainsForRobot(problem, result.robot, result.horizon);
    result.table = id::CompareGains(problem, result.K);
    for (const auto& g : result.table) {
      result.cost += 0.5 * g.residual * g.residual;
      result.max_abs_residual = std::max(result.max_abs_residual, std::abs(g.residual));
      result.within_rounding += g.within_rounding ? 1 : 0;
    }
    result.success = true;
    result.message = "no fit (--no-fit): the scenario's robot evaluated as is";
  } else {
    std::string free_list;
    for (auto p : options.free) free_list += (free_list.empty() ? "" : ", ") + std::string(hri::ToString(p));
    std::cout << "  fitting {" << free_list << "}" << (options.fit_horizon ? " and N" : "")
              << " in log space, bounds x0/" << options.bound_factor << " .. x0*" << options.bound_factor
              << ", " << options.multistarts << " starts (seed " << options.seed << ")\n";
    result = id::CalibrateRobot(problem, options);
  }

  std::cout << "  " << result.message << "\n";
  std::cout << "  horizon N = " << result.horizon << (options.fit_horizon && !args.no_fit ? " (fitted)" : " (fixed)")
            << "; cost 1/2 sum r^2 = " << Sci(result.cost) << "; max |r| = " << Sci(result.max_abs_residual)
            << "; within rounding: " << result.within_rounding << " of " << result.table.size() << "\n\n";
  PrintTable(result.table, std::cout);
  std::cout << "\n  robot (fitted: marked *)\n";
  for (id::RobotParameter p : hri::AllRobotParameters()) {
    const bool fitted = !args.no_fit &&
                        std::find(options.free.begin(), options.free.end(), p) != options.free.end();
    std::cout << "    " << std::left << std::setw(9) << hri::ToString(p) << std::right << " = "
              << std::setprecision(8) << hri::Get(result.robot, p) << (fitted ? "  *" : "") << "   (start "
              << hri::Get(problem.initial, p) << ")\n";
  }
  if (!args.no_fit) {
    std::cout << "  starts (cost, iterations):";
    for (const auto& s : result.starts) std::cout << " " << Sci(s.cost, 4) << "/" << s.iterations;
    std::cout << "\n";
  }

  out["fitted"] = !args.no_fit;
  out["success"] = result.success;
  out["message"] = result.message;
  out["robot"] = RobotJson(result.robot);
  nlohmann::json free = nlohmann::json::array();
  if (!args.no_fit)
    for (auto p : options.free) free.push_back(hri::ToString(p));
  out["free"] = free;
  out["horizon"] = result.horizon;
  out["horizon_fitted"] = options.fit_horizon && !args.no_fit;
  out["cost"] = result.cost;
  out["max_abs_residual"] = result.max_abs_residual;
  out["within_rounding"] = result.within_rounding;
  out["all_within_rounding"] = result.all_within_rounding;
  nlohmann::json table = nlohmann::json::array();
  for (const auto& g : result.table)
    table.push_back({{"mode", g.mode + 1},
                     {"gain", kGainNames[g.entry]},
                     {"published", g.published},
                     {"ours", g.ours},
                     {"difference", g.ours - g.published},
                     {"half_unit", g.half_unit},
                     {"residual", g.residual},
                     {"within_rounding", g.within_rounding}});
  out["table"] = table;
  nlohmann::json starts = nlohmann::json::array();
  for (const auto& s : result.starts)
    starts.push_back({{"cost", s.cost}, {"iterations", s.iterations}, {"usable", s.usable},
                      {"horizon", s.start_horizon}, {"message", s.message}, {"start", RobotJson(s.start)}});
  out["starts"] = starts;
  out["notes"] = notes;

  if (result.success) {
    sc.robot = result.robot;
    sc.lqr.horizon = result.horizon;
  }
  if (!mus.empty()) out["mu_study"] = MuSweep(sc, mus, std::cout);

  if (!args.json.empty()) WriteFileAtomically(args.json, DumpJson(out));
  if (!args.scenario_out.empty() && result.success) {
    std::string text = EmitScenario(sc);
    text = "# Written by `mjls calibrate` from " + source +
           ": robot values fitted so that LQR-DMJLS reproduces the paper's Table 3 gains\n"
           "# (not Jutinico et al. 2017, Table I).\n" +
           text;
    WriteFileAtomically(args.scenario_out, text);
  }
  if (!result.success) throw NumericalFailure(result.message);
}

}  // namespace

void RegisterCalibrateCommand(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Fit the SRPAR robot constants (and N) so that LQR-DMJLS reproduces Table 3");
  cmd->add_option("--scenario", args->scenario, "scenario YAML (default: the embedded srpar_paper.yaml)");
  cmd->add_option("--json", args->json, "write the calibration (and the mu study) as JSON");
  cmd->add_option("--scenario-out", args->scenario_out,
                  "write the scenario with the fitted robot (and horizon) to this file");
  cmd->add_flag("--fit-horizon", args->fit_horizon, "also fit the horizon N");
  cmd->add_flag("--no-fit", args->no_fit, "only evaluate the scenario's robot against Table 3");
  cmd->add_option("--horizon", args->horizon, "N (or the start of the N fit); default: lqr.horizon");
  cmd->add_option("--min-horizon", args->min_horizon, "lower bound of the N fit")->capture_default_str();
  cmd->add_option("--max-horizon", args->max_horizon, "upper bound of the N fit")->capture_default_str();
  cmd->add_option("--free", args->free,
                  "comma-separated robot parameters to fit (default: K_s,jacobian,J_plat,C_plat,J_m,C_p,rho)");
  cmd->add_option("--bound-factor", args->bound_factor, "each parameter within start/f .. start*f")
      ->capture_default_str();
  cmd->add_option("--multistarts", args->multistarts, "number of starting points")->capture_default_str();
  cmd->add_option("--start-spread", args->start_spread,
                  "random starts are log-uniform in start/s .. start*s")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the random starts")->capture_default_str();
  cmd->add_option("--threads", args->threads, "starts solved in parallel")->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "Ceres iterations per start")->capture_default_str();
  cmd->add_option("--mu-sweep", args->mu_sweep,
                  "comma-separated mu values: RR-DMJLS gains on the derived uncertainty with the fitted robot");
  cmd->callback([args] { RunCalibrate(*args); });
}

}  // namespace mjls::apps
