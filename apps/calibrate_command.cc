// `mjls calibrate [--scenario FILE] [--json OUT] [--scenario-out FILE] [--fit-horizon] ...`
//
// Fits the SRPAR robot constants (and the horizon N) so that LQR-DMJLS
// reproduces the published Table 3 gains (identification/calibration.h), prints
// the comparison table, and optionally studies the RR-DMJLS penalty μ on the
// derived uncertainty against Table 5 with --mu-sweep (hri/mu_study.h). The
// published numbers come from reference/paper_results.yaml (PaperResults()).

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "commands.h"
#include "processes.h"
#include "mjls/hri/mu_study.h"
#include "mjls/hri/srpar.h"
#include "mjls/identification/calibration.h"
#include "file_formats.h"
#include "progress.h"

namespace mjls::apps {
namespace {

namespace id = mjls::identification;

struct CalibrateArgs {
  std::string scenario;
  std::string json;
  std::string scenario_out;
  bool fit_horizon = false;
  bool no_fit = false;
  bool quiet = false;
  int horizon = 0;  // 0: the scenario's lqr.horizon
  int min_horizon = 50;
  int max_horizon = 20000;
  std::string free;  // comma-separated; empty: the default set
  double bound_factor = 100.0;
  int multistarts = 8;
  double start_spread = 10.0;
  std::uint64_t seed = 1;
  int threads = 0;
  int max_iterations = 200;
  std::string mu_sweep;  // comma-separated μ values
};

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

std::vector<id::RobotParameter> ParseFreeList(const std::string& text) {
  std::vector<id::RobotParameter> free;
  for (const auto& name : SplitList(text)) {
    id::RobotParameter p;
    if (!hri::FromString(name, &p))
      throw BadInput("--free: unknown robot parameter '" + name +
                     "' (expected K_s, jacobian, J_plat, C_plat, J_m, C_m, J_p, C_p, N_p, rho)");
    free.push_back(p);
  }
  return free;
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

// CalibrationOptions::IsValid names the option's field; say the flag instead.
std::string NameTheFlag(const std::string& why) {
  return RenameField(why, {{"free", "--free"},
                           {"bound_factor", "--bound-factor"},
                           {"min_horizon/max_horizon", "--min-horizon/--max-horizon"},
                           {"horizon", "--horizon"},
                           {"multistarts", "--multistarts"},
                           {"start_spread", "--start-spread"},
                           {"max_iterations", "--max-iterations"},
                           {"num_threads", "--threads"}});
}

// The flags as calibration options; throws BadInput naming the flag.
id::CalibrationOptions MakeOptions(const CalibrateArgs& args, const hri::Scenario& sc) {
  if (args.horizon < 0)
    throw BadInput("--horizon: expected a number of steps >= 1, got " +
                   std::to_string(args.horizon));
  id::CalibrationOptions options;
  if (!args.free.empty()) options.free = ParseFreeList(args.free);
  options.horizon = args.horizon > 0 ? args.horizon : sc.lqr.horizon;
  options.fit_horizon = args.fit_horizon;
  options.min_horizon = args.min_horizon;
  options.max_horizon = args.max_horizon;
  options.bound_factor = args.bound_factor;
  options.multistarts = args.multistarts;
  options.start_spread = args.start_spread;
  options.seed = args.seed;
  options.num_threads = ResolveThreads(args.threads);
  options.max_iterations = args.max_iterations;
  if (args.fit_horizon)
    options.horizon = std::clamp(options.horizon, options.min_horizon, options.max_horizon);
  std::string why;
  if (!options.IsValid(&why)) throw BadInput(NameTheFlag(why));
  return options;
}

// The published gains are Table 3; the design comes from the scenario (paper
// Tables 1-2 by default).
id::CalibrationProblem ProblemFromScenario(const hri::Scenario& sc) {
  id::CalibrationProblem p = id::PaperCalibrationProblem(PaperResults(), sc.robot);
  p.humans = sc.human_modes;
  p.transition = sc.transition;
  p.sample_time = sc.sample_time;
  // Table 3 was designed with one Q and R for both modes.
  if (sc.lqr.Q_diag.size() != 1 || sc.lqr.R.size() != 1)
    throw BadInput("lqr: calibration against Table 3 needs one Q_diag and one R for every mode, as Table 2 has");
  p.Q_diag = sc.lqr.Q_diag[0];
  p.R = sc.lqr.R[0];
  p.terminal = sc.lqr.terminal;
  if (p.humans.size() != p.published.size())
    throw BadInput("human_modes: calibration against Table 3 needs exactly " +
                   std::to_string(p.published.size()) + " modes, got " +
                   std::to_string(p.humans.size()));
  return p;
}

// A free parameter that is 0 in the scenario starts from ZeroStart; returns the notes.
std::vector<std::string> PositiveStarts(const id::CalibrationOptions& options, id::CalibrationProblem* problem) {
  std::vector<std::string> notes;
  for (id::RobotParameter p : options.free) {
    if (hri::Get(problem->initial, p) != 0.0) continue;
    hri::Set(p, ZeroStart(p), &problem->initial);
    notes.push_back(std::string("robot.") + hri::ToString(p) + " is 0 in the scenario; fitted from " +
                    Sci(ZeroStart(p)) + " (a log-parameter needs a positive start)");
  }
  return notes;
}

id::CalibrationResult FitOrEvaluate(const CalibrateArgs& args, const id::CalibrationOptions& options,
                                    const id::CalibrationProblem& problem, std::ostream& os,
                                    ProgressReporter* progress) {
  if (args.no_fit) {
    id::CalibrationResult result = id::EvaluateRobot(problem, problem.initial, options.horizon);
    result.message = "no fit (--no-fit): the scenario's robot evaluated as is";
    return result;
  }
  std::string free_list;
  for (auto p : options.free) free_list += (free_list.empty() ? "" : ", ") + std::string(hri::ToString(p));
  os << "  fitting {" << free_list << "}" << (options.fit_horizon ? " and N" : "")
     << " in log space, bounds x0/" << options.bound_factor << " .. x0*" << options.bound_factor << ", "
     << options.multistarts << " starts (seed " << options.seed << ")\n";
  progress->Phase("fitting the robot constants to Table 3", options.multistarts, "starts");
  return id::CalibrateRobot(problem, options);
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

void PrintCalibration(const CalibrateArgs& args, const id::CalibrationOptions& options,
                      const id::CalibrationProblem& problem, const id::CalibrationResult& result,
                      std::ostream& os) {
  os << "  " << result.message << "\n";
  os << "  horizon N = " << result.horizon << (options.fit_horizon && !args.no_fit ? " (fitted)" : " (fixed)")
     << "; cost 1/2 sum r^2 = " << Sci(result.cost) << "; max |r| = " << Sci(result.max_abs_residual)
     << "; within rounding: " << result.within_rounding << " of " << result.table.size() << "\n\n";
  PrintTable(result.table, os);
  os << "\n  robot (fitted: marked *)\n";
  for (id::RobotParameter p : hri::AllRobotParameters()) {
    const bool fitted =
        !args.no_fit && std::find(options.free.begin(), options.free.end(), p) != options.free.end();
    os << "    " << std::left << std::setw(9) << hri::ToString(p) << std::right << " = "
       << std::setprecision(8) << hri::Get(result.robot, p) << (fitted ? "  *" : "") << "   (start "
       << hri::Get(problem.initial, p) << ")\n";
  }
  if (!args.no_fit) {
    os << "  starts (cost, iterations):";
    for (const auto& s : result.starts) os << " " << Sci(s.cost, 4) << "/" << s.iterations;
    os << "\n";
  }
}

nlohmann::json RobotJson(const hri::RobotParameters& r) {
  nlohmann::json j;
  for (id::RobotParameter p : hri::AllRobotParameters()) j[hri::ToString(p)] = hri::Get(r, p);
  return j;
}

nlohmann::json TableJson(const std::vector<id::GainComparison>& table) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& g : table)
    out.push_back({{"mode", g.mode + 1},
                   {"gain", kGainNames[g.entry]},
                   {"published", g.published},
                   {"ours", g.ours},
                   {"difference", g.ours - g.published},
                   {"half_unit", g.half_unit},
                   {"residual", g.residual},
                   {"within_rounding", g.within_rounding}});
  return out;
}

// Everything but "scenario", "initial_robot", "notes" and "mu_study".
void AddCalibrationJson(const CalibrateArgs& args, const id::CalibrationOptions& options,
                        const id::CalibrationResult& result, nlohmann::json* out) {
  nlohmann::json& j = *out;
  j["fitted"] = !args.no_fit;
  j["success"] = result.success;
  j["message"] = result.message;
  j["robot"] = RobotJson(result.robot);
  nlohmann::json free = nlohmann::json::array();
  if (!args.no_fit)
    for (auto p : options.free) free.push_back(hri::ToString(p));
  j["free"] = free;
  j["horizon"] = result.horizon;
  j["horizon_fitted"] = options.fit_horizon && !args.no_fit;
  j["cost"] = result.cost;
  j["max_abs_residual"] = result.max_abs_residual;
  j["within_rounding"] = result.within_rounding;
  j["all_within_rounding"] = result.all_within_rounding;
  j["table"] = TableJson(result.table);
  nlohmann::json starts = nlohmann::json::array();
  for (const auto& s : result.starts)
    starts.push_back({{"cost", s.cost}, {"iterations", s.iterations}, {"usable", s.usable},
                      {"horizon", s.start_horizon}, {"message", s.message}, {"start", RobotJson(s.start)}});
  j["starts"] = starts;
}

void PrintDerivedUncertainty(const std::vector<hri::ModeUncertaintyReport>& reports, std::ostream& os) {
  os << "\nDerived uncertainty (hri::DeriveSrparUncertainty with the scenario's rr.bound options: ours, not the "
        "paper's Table 4)\n";
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const auto& r = reports[i];
    os << "  mode " << i + 1 << ": gamma = " << Sci(r.gamma) << ", covered = " << r.covered
       << ", captured energy = " << Sci(r.captured_energy, 4) << ", max unmodelled = " << Sci(r.max_unmodelled, 3)
       << "\n"
       << "    H^T = [" << r.uncertainty.H.transpose() << "]\n"
       << "    E_F = [" << r.uncertainty.E_F << "], E_B = " << r.uncertainty.E_B(0, 0) << "\n";
  }
}

void PrintMuStudy(const hri::Scenario& sc, const hri::MuStudyResult& study, std::ostream& os) {
  PrintDerivedUncertainty(study.uncertainty, os);
  os << "\nRR-DMJLS mu study (alpha = " << sc.rr.alpha << ", N = " << sc.lqr.horizon
     << " steps, K_v = B_v = 0 for the radii; Table 5 distance = max |K - K_pub| / max(|K_pub|, half unit);\n"
     << " RR(H=0) vs LQR = max relative gain difference of RR without uncertainty from LQR-DMJLS)\n";
  os << "| mu | mode | K1 | K2 | K3 | K_int | |E_F+E_B K| | r(F+BK) | MSS radius | Table 5 distance | RR(H=0) vs LQR |\n";
  os << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const hri::MuStudyRow& row : study.rows) {
    if (row.K.empty()) {
      os << "| " << Sci(row.mu, 3) << " | - | recursion " << ToString(row.termination) << ": " << row.message
         << " |\n";
      continue;
    }
    for (std::size_t i = 0; i < row.K.size(); ++i) {
      os << "| " << Sci(row.mu, 3) << " | " << i + 1;
      for (int c = 0; c < 4; ++c) os << " | " << Fixed(row.K[i](0, c), 4);
      os << " | " << Sci(row.uncertainty_gain[i], 3) << " | " << Fixed(row.mode_radii[i], 9) << " | "
         << Fixed(row.mss_radius, 9) << " | " << Sci(row.table5_distance, 3) << " | "
         << Sci(row.rr_without_uncertainty_vs_lqr, 3) << " |\n";
    }
  }
}

nlohmann::json MuStudyJson(const hri::MuStudyResult& study) {
  nlohmann::json unc = nlohmann::json::array();
  for (const auto& r : study.uncertainty)
    unc.push_back({{"H", ToJson(r.uncertainty.H)},
                   {"E_F", ToJson(r.uncertainty.E_F)},
                   {"E_B", ToJson(r.uncertainty.E_B)},
                   {"gamma", r.gamma},
                   {"covered", r.covered},
                   {"captured_energy", r.captured_energy},
                   {"max_unmodelled", r.max_unmodelled}});
  nlohmann::json rows = nlohmann::json::array();
  for (const hri::MuStudyRow& row : study.rows) {
    nlohmann::json j;
    j["mu"] = row.mu;
    j["termination"] = ToString(row.termination);
    if (!row.K.empty()) {
      nlohmann::json K = nlohmann::json::array();
      for (const auto& Ki : row.K) K.push_back(ToJson(Ki));
      j["K"] = K;
      j["mode_radii"] = row.mode_radii;
      j["mss_radius"] = row.mss_radius;
      j["table5_distance"] = row.table5_distance;
      j["rr_without_uncertainty_vs_lqr"] = row.rr_without_uncertainty_vs_lqr;
      j["min_rcond"] = row.min_rcond;
    }
    rows.push_back(j);
  }
  return {{"uncertainty", unc}, {"rows", rows}};
}

std::string ScenarioText(const std::string& source, const hri::Scenario& sc) {
  return "# Written by `mjls calibrate` from " + source +
                           ": robot values fitted so that LQR-DMJLS reproduces the paper's Table 3 gains\n"
                           "# (not Jutinico et al. 2017, Table I).\n" +
                           EmitScenario(sc);
}

void RunCalibrate(const CalibrateArgs& args) {
  CheckOutputPaths({{"--json", args.json}, {"--scenario-out", args.scenario_out}}, {args.scenario});
  hri::Scenario sc = LoadScenario(args.scenario);
  const std::string source = args.scenario.empty() ? "embedded scenarios/srpar_paper.yaml" : args.scenario;
  const std::vector<double> mus = args.mu_sweep.empty() ? std::vector<double>{} : ParseMuList(args.mu_sweep);
  id::CalibrationOptions options = MakeOptions(args, sc);
  ProgressReporter progress("mjls calibrate", args.quiet);
  options.progress = progress.Callback();
  std::ostream nothing(nullptr);  // --quiet: the summary is not printed
  std::ostream& os = args.quiet ? nothing : std::cout;
  id::CalibrationProblem problem = ProblemFromScenario(sc);
  const std::vector<std::string> notes = args.no_fit ? std::vector<std::string>{} : PositiveStarts(options, &problem);

  os << "mjls calibrate: " << source << "\n";
  for (const auto& n : notes) os << "  note: " << n << "\n";
  const id::CalibrationResult result = FitOrEvaluate(args, options, problem, os, &progress);
  progress.Finish();
  PrintCalibration(args, options, problem, result, os);

  nlohmann::json out;
  out["scenario"] = source;
  out["initial_robot"] = RobotJson(problem.initial);
  AddCalibrationJson(args, options, result, &out);
  out["notes"] = notes;
  if (result.success) {
    sc.robot = result.robot;
    sc.lqr.horizon = result.horizon;
  }
  if (!mus.empty()) {
    const hri::MuStudyResult study = hri::RunMuStudy(sc, mus, PaperResults().rr_gains);
    PrintMuStudy(sc, study, os);
    out["mu_study"] = MuStudyJson(study);
  }
  std::vector<std::pair<std::string, std::string>> files;
  if (!args.json.empty()) files.emplace_back(args.json, DumpJson(out));
  if (!args.scenario_out.empty() && result.success) files.emplace_back(args.scenario_out, ScenarioText(source, sc));
  WriteFilesAtomically(files);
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
  cmd->add_option("--horizon", args->horizon, "N (or the start of the N fit); default: lqr.horizon")->check(kAtLeastOne);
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
  cmd->add_option("--seed", args->seed, "seed of the random starts")->capture_default_str()->check(kSeed);
  cmd->add_option("--threads", args->threads, "starts solved in parallel (default: the hardware count)")->check(kAtLeastOne);
  cmd->add_option("--max-iterations", args->max_iterations, "Ceres iterations per start")->capture_default_str();
  cmd->add_option("--mu-sweep", args->mu_sweep,
                  "comma-separated mu values: RR-DMJLS gains on the derived uncertainty with the fitted robot");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr, no summary on stdout (errors only)");
  cmd->callback([args] { RunCalibrate(*args); });
}

}  // namespace mjls::apps
