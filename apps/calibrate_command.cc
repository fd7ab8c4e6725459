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
#include "mjls/identification/scenario_calibration.h"
#include "mjls/io/calibration_json.h"
#include "mjls/io/option_text.h"
#include "file_formats.h"
#include "progress.h"

namespace mjls::apps {
namespace {

namespace id = mjls::identification;

struct CalibrateArgs {
  std::string scenario;
  std::string json;
  std::string scenario_out;
  bool no_fit = false;
  bool quiet = false;
  int threads = 0;
  std::string free;      // comma-separated; empty: the default set
  std::string mu_sweep;  // comma-separated μ values
  id::ScenarioCalibrationOptions options;  // the other flags
};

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

// The options' names in the libraries' messages, as this command's flags.
const std::vector<std::string> kCalibrateOptionNames = {
    "free", "bound_factor", "min_horizon", "max_horizon", "horizon", "multistarts", "start_spread",
    "max_iterations", "num_threads=threads", "mu_sweep"};

// The flags as the entry point's options.
id::ScenarioCalibrationOptions MakeOptions(const CalibrateArgs& args) {
  id::ScenarioCalibrationOptions o = args.options;
  if (!args.free.empty()) o.calibration.free = WithFlagNames({}, [&] { return io::ParseRobotParameters(args.free, "--free"); });
  o.calibration.num_threads = ResolveThreads(args.threads);
  o.fit = !args.no_fit;
  if (!args.mu_sweep.empty()) o.mu_sweep = ParseMuList(args.mu_sweep);
  return o;
}

void PrintTable(const std::vector<id::GainComparison>& table, std::ostream& os) {
  os << "| mode | gain | published | ours | difference | residual | within rounding (±half unit) |\n";
  os << "|---:|---|---:|---:|---:|---:|---|\n";
  for (const auto& g : table) {
    os << "| " << g.mode + 1 << " | " << id::GainName(g.entry) << " | " << Sci(g.published, 6) << " | "
       << Sci(g.ours, 6) << " | " << Sci(g.ours - g.published, 3) << " | " << Sci(g.residual, 3)
       << " | " << (g.within_rounding ? "yes" : "no") << " (±" << Sci(g.half_unit, 2) << ") |\n";
  }
}

void PrintCalibration(const id::ScenarioCalibration& calibration, std::ostream& os) {
  const id::CalibrationOptions& options = calibration.options;
  const id::CalibrationResult& result = calibration.result;
  os << "  " << result.message << "\n";
  os << "  horizon N = " << result.horizon << (options.fit_horizon && calibration.fitted ? " (fitted)" : " (fixed)")
     << "; cost 1/2 sum r^2 = " << Sci(result.cost) << "; max |r| = " << Sci(result.max_abs_residual)
     << "; within rounding: " << result.within_rounding << " of " << result.table.size() << "\n\n";
  PrintTable(result.table, os);
  os << "\n  robot (fitted: marked *)\n";
  for (id::RobotParameter p : hri::AllRobotParameters()) {
    const bool fitted =
        calibration.fitted && std::find(options.free.begin(), options.free.end(), p) != options.free.end();
    os << "    " << std::left << std::setw(9) << hri::ToString(p) << std::right << " = "
       << std::setprecision(8) << hri::Get(result.robot, p) << (fitted ? "  *" : "") << "   (start "
       << hri::Get(calibration.problem.initial, p) << ")\n";
  }
  if (calibration.fitted) {
    os << "  starts (cost, iterations):";
    for (const auto& s : result.starts) os << " " << Sci(s.cost, 4) << "/" << s.iterations;
    os << "\n";
  }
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

void RunCalibrate(const CalibrateArgs& args) {
  CheckOutputPaths({{"--json", args.json}, {"--scenario-out", args.scenario_out}}, {args.scenario});
  const hri::Scenario sc = LoadScenario(args.scenario);
  const std::string source = args.scenario.empty() ? "embedded scenarios/srpar_paper.yaml" : args.scenario;
  id::ScenarioCalibrationOptions options = MakeOptions(args);
  ProgressReporter progress("mjls calibrate", args.quiet);
  options.calibration.progress = progress.Callback();
  if (options.fit) progress.Phase("fitting the robot constants to Table 3", options.calibration.multistarts, "starts");
  const id::ScenarioCalibration calibration = WithFlagNames(
      kCalibrateOptionNames, [&] { return id::CalibrateScenario(sc, PaperResults(), options); });
  progress.Finish();
  if (!args.quiet) {
    std::ostream& os = std::cout;
    os << "mjls calibrate: " << source << "\n";
    for (const auto& n : calibration.notes) os << "  note: " << n << "\n";
    if (calibration.fitted) {
      std::string free_list;
      for (auto p : calibration.options.free) free_list += (free_list.empty() ? "" : ", ") + std::string(hri::ToString(p));
      os << "  fitting {" << free_list << "}" << (calibration.options.fit_horizon ? " and N" : "")
         << " in log space, bounds x0/" << calibration.options.bound_factor << " .. x0*"
         << calibration.options.bound_factor << ", " << calibration.options.multistarts << " starts (seed "
         << calibration.options.seed << ")\n";
    }
    PrintCalibration(calibration, os);
    if (calibration.mu_study) PrintMuStudy(calibration.calibrated, *calibration.mu_study, os);
  }
  std::vector<std::pair<std::string, std::string>> files;
  if (!args.json.empty()) files.emplace_back(args.json, DumpJson(io::CalibrationJson(calibration, source)));
  if (!args.scenario_out.empty() && calibration.result.success)
    files.emplace_back(args.scenario_out, io::CalibratedScenarioText(calibration, source));
  WriteFilesAtomically(files);
  if (!calibration.result.success) throw NumericalFailure(calibration.result.message);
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
  id::CalibrationOptions& c = args->options.calibration;
  cmd->add_flag("--fit-horizon", c.fit_horizon, "also fit the horizon N");
  cmd->add_flag("--no-fit", args->no_fit, "only evaluate the scenario's robot against Table 3");
  cmd->add_option("--horizon", c.horizon, "N (or the start of the N fit); default: lqr.horizon")->check(kAtLeastOne);
  cmd->add_option("--min-horizon", c.min_horizon, "lower bound of the N fit")->capture_default_str();
  cmd->add_option("--max-horizon", c.max_horizon, "upper bound of the N fit")->capture_default_str();
  cmd->add_option("--free", args->free,
                  "comma-separated robot parameters to fit (default: K_s,jacobian,J_plat,C_plat,J_m,C_p,rho)");
  cmd->add_option("--bound-factor", c.bound_factor, "each parameter within start/f .. start*f")
      ->capture_default_str();
  cmd->add_option("--multistarts", c.multistarts, "number of starting points")->capture_default_str();
  cmd->add_option("--start-spread", c.start_spread,
                  "random starts are log-uniform in start/s .. start*s")
      ->capture_default_str();
  cmd->add_option("--seed", c.seed, "seed of the random starts")->capture_default_str()->check(kSeed);
  cmd->add_option("--threads", args->threads, "starts solved in parallel (default: the hardware count)")->check(kAtLeastOne);
  cmd->add_option("--max-iterations", c.max_iterations, "Ceres iterations per start")->capture_default_str();
  cmd->add_option("--mu-sweep", args->mu_sweep,
                  "comma-separated mu values: RR-DMJLS gains on the derived uncertainty with the fitted robot");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr, no summary on stdout (errors only)");
  cmd->callback([args] { RunCalibrate(*args); });
}

}  // namespace mjls::apps
