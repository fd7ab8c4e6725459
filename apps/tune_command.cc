// `mjls tune`: search design parameters for stability margin (tuning/tune.h),
// keep the force-loop performance floor, write the tuned scenario.

#include "tune_command.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "commands.h"
#include "processes.h"
#include "progress.h"
#include "mjls/core/format.h"
#include "mjls/tuning.h"
#include "file_formats.h"
#include "tune_history.h"

namespace mjls::apps {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnInterrupt(int) { g_stop.store(true); }

std::vector<tuning::Parameter> ParseParameters(const std::optional<std::string>& text, core::DesignMethod controller,
                                               tuning::Objective objective) {
  if (!text) return tuning::DefaultParameters(controller, objective);
  std::vector<tuning::Parameter> out;
  for (const std::string& name : SplitList(*text)) {
    if (name == "Q_diag") {
      for (auto p : {tuning::Parameter::kQ1, tuning::Parameter::kQ2, tuning::Parameter::kQ3, tuning::Parameter::kQ4})
        out.push_back(p);
      continue;
    }
    tuning::Parameter p;
    if (!tuning::FromString(name, &p))
      throw BadInput("--parameters: unknown parameter '" + name +
                     "' (expected Q_diag, Q1..Q4, R, mu, alpha, uncertainty_scale, K_v, B_v)");
    out.push_back(p);
  }
  if (out.empty()) throw BadInput("--parameters: expected at least one parameter");
  return out;
}

// NAME=LO:HI overrides the default range of a listed parameter.
void ApplyBounds(const std::vector<std::string>& specs, std::vector<tuning::ParameterRange>* ranges) {
  std::vector<tuning::Parameter> given;
  for (const std::string& spec : specs) {
    const std::string where = "--bounds " + spec;
    const auto eq = spec.find('='), colon = spec.find(':');
    if (eq == std::string::npos || colon == std::string::npos || colon < eq)
      throw BadInput(where + ": expected NAME=LO:HI");
    tuning::Parameter p;
    const std::string name = spec.substr(0, eq);
    if (!tuning::FromString(name, &p)) throw BadInput(where + ": unknown parameter '" + name + "'");
    tuning::ParameterRange* r = nullptr;
    for (auto& candidate : *ranges)
      if (candidate.parameter == p) r = &candidate;
    if (r == nullptr) throw BadInput(where + ": " + name + " is not among the tuned parameters");
    if (std::find(given.begin(), given.end(), p) != given.end()) throw BadInput(where + ": " + name + " given twice");
    given.push_back(p);
    r->lower = ParseNumber(spec.substr(eq + 1, colon - eq - 1), where + " (LO)");
    r->upper = ParseNumber(spec.substr(colon + 1), where + " (HI)");
    if (!(r->lower < r->upper)) throw BadInput(where + ": expected LO < HI");
    r->log_scale = r->lower > 0.0;
  }
}

tuning::TuningProblem BuildProblem(const TuneArgs& args) {
  tuning::TuningProblem problem;
  if (!FromString(args.controller, &problem.controller))
    throw BadInput("--controller: expected lqr or rr, got '" + args.controller + "'");
  if (!tuning::FromString(args.objective, &problem.objective))
    throw BadInput("--objective: expected stable-fraction, worst-radius, robust-region or impedance-margin, got '" +
                   args.objective + "'");
  problem.scenario = args.scenario_value ? *args.scenario_value : LoadScenario(args.scenario);
  for (tuning::Parameter p : ParseParameters(args.parameters, problem.controller, problem.objective))
    problem.parameters.push_back(tuning::DefaultRange(problem.scenario, p));
  ApplyBounds(args.bounds, &problem.parameters);
  if (args.target_stiffness) {
    if (!(*args.target_stiffness >= 0.0) || !std::isfinite(*args.target_stiffness))
      throw BadInput("--target-stiffness: expected a finite number >= 0 [N m/rad], got " +
                     core::FormatNumber(*args.target_stiffness));
    tuning::ParameterRange* kv = nullptr;
    for (auto& r : problem.parameters)
      if (r.parameter == tuning::Parameter::kKv) kv = &r;
    if (kv == nullptr) throw BadInput("--target-stiffness: needs K_v among the tuned parameters (impedance-margin)");
    if (!(*args.target_stiffness < kv->upper))
      throw BadInput("--target-stiffness: expected a value below K_v's upper bound " + core::FormatNumber(kv->upper));
    kv->lower = std::max(kv->lower, *args.target_stiffness);
    kv->log_scale = kv->lower > 0.0;
  }
  if (args.plants < 1) throw BadInput("--plants: expected an integer >= 1");
  if (args.validate_plants && *args.validate_plants < 0)
    throw BadInput("--validate-plants: expected an integer >= 0 (0: no validation), got " +
                   std::to_string(*args.validate_plants));
  problem.plants = args.plants;
  problem.kv_min = args.kv_min;
  problem.bandwidth_floor = args.bandwidth_floor;
  problem.floor_margin = args.floor_margin;
  problem.threads = ResolveThreads(args.threads);
  problem.communicator = Processes();
  return problem;
}

// Counts the evaluations on the command's progress line, with the best
// feasible value so far.
class Progress {
 public:
  Progress(const tuning::Evaluator& ev, ProgressReporter* reporter) : ev_(ev), reporter_(reporter) {}

  void Report(const tuning::HistoryEntry& h, bool replayed) {
    const tuning::Evaluation& e = h.evaluation;
    if (e.feasible && (!have_best_ || Better(e.value, best_))) {
      best_ = e.value;
      have_best_ = true;
    }
    reporter_->Detail(std::string(replayed ? "replayed; " : "") + "best feasible " +
                      tuning::ToString(ev_.problem().objective) + " " +
                      (have_best_ ? core::FormatNumber(best_, 6) : std::string("none")));
    reporter_->Advance();
  }

 private:
  bool Better(double a, double b) const { return tuning::Maximized(ev_.problem().objective) ? a > b : a < b; }

  const tuning::Evaluator& ev_;
  ProgressReporter* reporter_;
  double best_ = 0.0;
  bool have_best_ = false;
};

// The tuned scenario: parameters set, RR uncertainty explicit with the scale applied.
hri::Scenario Export(const tuning::Evaluator& ev, const std::vector<double>& x) {
  hri::Scenario sc = ev.ScenarioAt(x);
  // The tuned file says which controller it was tuned for: analyze studies it
  // and the interaction run of reproduce uses it.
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

nlohmann::json Parameters(const tuning::Evaluator& ev, const std::vector<double>& x) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t k = 0; k < x.size(); ++k) j[tuning::ToString(ev.problem().parameters[k].parameter)] = x[k];
  return j;
}

nlohmann::json Validation(const tuning::Evaluator& ev, const tuning::Evaluation& e, int plants,
                          const core::ProgressCallback& on_plant) {
  hri::Scenario sc = ev.ScenarioAt(e.x);
  hri::RobustnessOptions o = hri::StudyOptions(sc, sc.impedance.reference, ev.problem().threads);
  o.plants = plants;
  o.progress = on_plant;
  // Fractions and the worst radius over K_v >= kv_min only: the verdict path
  // with the bounded worst radius (the radii path's numbers, bit for bit).
  o.verdicts_only = true;
  o.worst_mss_radius_K_v_min = ev.problem().kv_min;
  o.communicator = Processes();
  const hri::RobustnessResult r = hri::RunRobustnessStudy(hri::StudyProblem(sc, e.K), o);
  return {{"plants", plants}, {"seed", std::to_string(sc.robustness.seed)},
          {"mss_stable_fraction", r.mss_stable_fraction}, {"per_mode_stable_fraction", r.per_mode_stable_fraction},
          {"worst_radius", std::max(0.0, hri::WorstMssRadius(r, ev.problem().kv_min))}};
}

nlohmann::json ResultJson(const TuneArgs& args, const tuning::Evaluator& ev, const tuning::TuneResult& r,
                          int validate_plants) {
  const tuning::Evaluation& b = r.best;
  nlohmann::json j;
  j["controller"] = args.controller;
  j["objective"] = args.objective;
  j["optimizer"] = args.optimizer;
  j["plants"] = ev.problem().plants;
  j["kv_min"] = ev.problem().kv_min;
  j["bandwidth_floor"] = ev.problem().bandwidth_floor;
  j["floor_margin"] = ev.problem().floor_margin;
  j["initial"] = {{"value", r.initial.value}, {"feasible", r.initial.feasible}, {"parameters", Parameters(ev, r.initial.x)},
                  {"mss_stable_fraction", r.initial.mss_stable_fraction}, {"worst_radius", r.initial.worst_radius}};
  j["best"] = {{"value", b.value}, {"parameters", Parameters(ev, b.x)}};
  j["evaluations"] = r.evaluations;
  j["replayed"] = r.replayed;
  j["termination"] = ToString(r.outcome.termination);
  j["message"] = r.outcome.message;
  j["bandwidth"] = nlohmann::json::array();
  for (std::size_t i = 0; i < b.loops.size(); ++i)
    j["bandwidth"].push_back({{"mode", i + 1}, {"dc_gain", b.loops[i].dc_gain}, {"dc_tracking", b.loops[i].dc_tracking},
                              {"f3db_hz", b.loops[i].f3db_hz}, {"reference_f3db_hz", ev.reference_f3db()[i]},
                              {"ratio", b.bandwidth_ratio[i]}});
  j["gains"] = nlohmann::json::array();
  for (const auto& K : b.K) j["gains"].push_back(ToJson(Eigen::MatrixXd(K)).at(0));
  j["mss_stable_fraction"] = b.mss_stable_fraction;
  j["worst_radius"] = b.worst_radius;
  j["robust_region"] = b.robust_region;
  if (validate_plants > 0)
    j["validation"] = {{"initial", Validation(ev, r.initial, validate_plants, args.on_validation_plant)},
                       {"best", Validation(ev, b, validate_plants, args.on_validation_plant)}};
  return j;
}

std::string TunedHeader(const TuneArgs& args, const tuning::TuneResult& r) {
  return "Tuned by `mjls tune --controller " + args.controller + " --objective " + args.objective + " --optimizer " +
         args.optimizer + "`: " + args.objective + " " + core::FormatNumber(r.initial.value, 6) + " -> " +
         core::FormatNumber(r.best.value, 6) + " on " + std::to_string(args.plants) + " plants per mode, " +
         std::to_string(r.evaluations) + " evaluations (" + ToString(r.outcome.termination) + ").";
}

// Rank 0's part, after the last collective: the files (both or neither:
// rendered first, then written) and the summary.
void Report(const TuneArgs& args, const tuning::TuneResult& result, const nlohmann::json& j, const std::string& yaml,
            int validate) {
  std::vector<std::pair<std::string, std::string>> files{{args.out, yaml}};
  if (!args.json.empty()) files.emplace_back(args.json, DumpJson(j) + "\n");
  WriteFilesAtomically(files);
  if (args.quiet) return;

  std::cout << "mjls tune: " << args.controller << ", " << args.objective << " " << core::FormatNumber(result.initial.value, 6)
            << " -> " << core::FormatNumber(result.best.value, 6) << " (" << result.evaluations << " evaluations, "
            << ToString(result.outcome.termination) << ")\n";
  for (std::size_t i = 0; i < result.best.loops.size(); ++i)
    std::cout << "  mode " << i + 1 << ": DC gain " << core::FormatNumber(result.best.loops[i].dc_gain, 4)
              << ", bandwidth " << core::FormatNumber(result.best.loops[i].f3db_hz, 4) << " Hz (ratio "
              << core::FormatNumber(result.best.bandwidth_ratio[i], 3) << ")\n";
  if (validate > 0)
    std::cout << "  " << validate << " plants per mode (scenario study): MSS fraction "
              << core::FormatNumber(j["validation"]["initial"]["mss_stable_fraction"].get<double>(), 4) << " -> "
              << core::FormatNumber(j["validation"]["best"]["mss_stable_fraction"].get<double>(), 4) << "\n";
  std::cout << "  wrote " << args.out << (args.json.empty() ? "" : ", " + args.json) << "\n";
}

void RunTune(const TuneArgs& args) {
  if (args.out.empty()) throw BadInput("--out: required (the tuned scenario YAML)");
  // The history is an output: it is truncated when the run starts. It may be the
  // --resume file (read in full before), never the scenario or another output.
  std::vector<OutputPath> outputs{{"--out", args.out}, {"--json", args.json}};
  if (args.history != args.resume) outputs.push_back({"--history", args.history});
  CheckOutputPaths(outputs, {args.scenario, args.resume});
  g_stop.store(false);
  auto previous_int = std::signal(SIGINT, OnInterrupt);
  auto previous_term = std::signal(SIGTERM, OnInterrupt);
  TuneReport report;
  try {
    report = RunTuning(args, &g_stop);
  } catch (...) {
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
    throw;
  }
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  if (Reports()) Report(args, report.result, report.json, report.scenario_yaml, report.validate_plants);
  if (!report.history_failure.empty()) throw BadInput(report.history_failure);
  if (!report.failure.empty()) throw NumericalFailure(report.failure);
}

}  // namespace

TuneReport RunTuning(const TuneArgs& args, const std::atomic<bool>* stop) {
  const tuning::Evaluator evaluator(BuildProblem(args));
  tuning::TuneOptions options;
  options.optimizer = args.optimizer;
  options.max_evals = args.max_evals;
  options.max_seconds = args.max_seconds;
  options.seed = args.seed;
  options.starts = args.starts;
  options.stop = stop;
  options.communicator = Processes();
  std::string why;
  if (!options.IsValid(&why)) throw BadInput("--" + why);
  if (!args.resume.empty()) options.replay = ReadHistory(args.resume, evaluator);
  // The history is rank 0's file; every process learns whether writing it failed.
  std::unique_ptr<HistoryWriter> history;
  if (!args.history.empty())
    OnReportingProcess([&] { history = std::make_unique<HistoryWriter>(args.history, evaluator); });
  ProgressReporter reporter("mjls tune", args.quiet);
  Progress progress(evaluator, &reporter);
  reporter.Phase("tuning (" + args.optimizer + ")", args.max_evals, "evaluations");
  options.on_evaluation = [&](const tuning::HistoryEntry& h, bool replayed) {
    if (!args.history.empty()) OnReportingProcess([&] { history->Append(h.index, h.evaluation); });
    if (Reports()) progress.Report(h, replayed);
    if (args.on_evaluation) args.on_evaluation();
  };

  const auto start = std::chrono::steady_clock::now();
  TuneReport report;
  report.result = tuning::Tune(evaluator, options);
  const tuning::TuneResult& result = report.result;
  if (!result.found_feasible)
    throw NumericalFailure("no design holding the performance floor in " + std::to_string(result.evaluations) +
                           " evaluations (" + ToString(result.outcome.termination) + "); the start violates it by " +
                           core::FormatNumber(result.initial.violation, 4) +
                           (args.history.empty() ? "" : "; history in " + args.history));

  reporter.Phase("validating the initial and the best design on the scenario's study");
  report.validate_plants = args.validate_plants.value_or(evaluator.problem().scenario.robustness.plants_per_mode);
  report.json = ResultJson(args, evaluator, result, report.validate_plants);
  report.json["timing"] = {{"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
  report.scenario_yaml = EmitScenario(Export(evaluator, result.best.x), TunedHeader(args, result));
  reporter.Finish();
  if (result.outcome.termination == core::Termination::kInterrupted) report.failure = "interrupted; the best design so far was written";
  if (history && !history->Failure().empty()) report.history_failure = history->Failure();
  return report;
}

void RegisterTuneCommand(CLI::App& app) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Search Q, R (and RR's mu, alpha, uncertainty_scale, or K_v/B_v) for stability margin, "
      "keeping the force-loop performance floor; writes the tuned scenario");
  cmd->add_option("--scenario", args->scenario, "Scenario file (default: embedded scenarios/srpar_paper.yaml)");
  cmd->add_option("--controller", args->controller, "lqr or rr")->capture_default_str();
  cmd->add_option("--objective", args->objective,
                  "stable-fraction (max), worst-radius (min, K_v >= --kv-min), robust-region (max: share of the "
                  "K_v x B_v grid where every plant is MSS), impedance-margin (max 1 - worst radius at impedance.K_v/B_v)")
      ->capture_default_str();
  cmd->add_option("--parameters", args->parameters,
                  "comma-separated: Q_diag (= Q1..Q4), Q1..Q4, R, mu, alpha, uncertainty_scale, K_v, B_v. Default: "
                  "lqr: Q_diag,R; rr: uncertainty_scale,mu,alpha,Q_diag,R; impedance-margin: K_v,B_v");
  cmd->add_option("--bounds", args->bounds,
                  "NAME=LO:HI (repeatable). Defaults: Q_i, R, alpha in [start/100, start*100]; mu in "
                  "[start/1e4, start*1e4]; uncertainty_scale in [1e-8, 1]; K_v, B_v: robustness.K_v, B_v. "
                  "Log scale when LO > 0");
  cmd->add_option("--optimizer", args->optimizer,
                  "nlopt:LN_BOBYQA, nlopt:LN_COBYLA, nlopt:LN_NELDERMEAD, nlopt:LN_SBPLX, nlopt:GN_DIRECT_L, "
                  "nlopt:GN_CRS2_LM, nlopt:GN_ISRES, nlopt:GN_MLSL_LDS or ipopt (worst-radius, impedance-margin)")
      ->capture_default_str();
  cmd->add_option("--max-evals", args->max_evals, "evaluation budget (one study each)")->capture_default_str();
  cmd->add_option("--max-seconds", args->max_seconds, "wall-clock budget (0: none)")->capture_default_str();
  cmd->add_option("--seed", args->seed, "random starts and NLopt's stochastic algorithms")->capture_default_str()->check(kSeed);
  cmd->add_option("--starts", args->starts, "local optimizers: the start, then random points (budget shared)")
      ->capture_default_str();
  cmd->add_option("--plants", args->plants, "perturbed plants per mode of the tuning study (drawn once)")
      ->capture_default_str();
  cmd->add_option("--kv-min", args->kv_min, "worst-radius looks at K_v >= this (K_v = 0 is structurally marginal)")
      ->capture_default_str();
  cmd->add_option("--target-stiffness", args->target_stiffness,
                  "impedance-margin: the safest (K_v, B_v) with K_v >= this virtual stiffness [N m/rad]");
  cmd->add_option("--bandwidth-floor", args->bandwidth_floor,
                  "per mode, force bandwidth >= this x that of the scenario's own LQR design")
      ->capture_default_str();
  cmd->add_option("--floor-margin", args->floor_margin,
                  "head-room kept on both floors: ratio >= floor + this, |DC gain - 1| <= 0.05 - this")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "study threads (default: the hardware count)")->check(kAtLeastOne);
  cmd->add_option("--validate-plants", args->validate_plants,
                  "re-run the start and the best on this many plants per mode (default: robustness.plants_per_mode; 0: skip)");
  cmd->add_option("--out", args->out, "the tuned scenario (YAML, accepted by analyze, reproduce, tune)")->required();
  cmd->add_option("--json", args->json, "the run as JSON (initial, best, bandwidth, gains, validation)");
  cmd->add_option("--history", args->history, "one CSV row per evaluation (written as the run goes)");
  cmd->add_option("--resume", args->resume, "replay a history file, then continue where it ended");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr, no summary on stdout (errors only)");
  cmd->callback([args] { RunTune(*args); });
}

}  // namespace mjls::apps
