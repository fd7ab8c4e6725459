// `mjls tune`: search design parameters for stability margin (tuning/tune.h),
// keep the force-loop performance floor, write the tuned scenario.

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "figure_output.h"
#include "commands.h"
#include "processes.h"
#include "progress.h"
#include "mjls/core/format.h"
#include "mjls/tuning.h"
#include "file_formats.h"
#include "mjls/io/option_text.h"
#include "mjls/io/tune_history.h"
#include "mjls/io/tuning_json.h"

namespace mjls::apps {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnInterrupt(int) { g_stop.store(true); }

// The flags of `mjls tune` (README "Tuning"); the run's options are tuning::TuningRequest and
// tuning::ScenarioTuningOptions.
struct TuneArgs {
  std::string scenario;  // file; empty: the embedded default
  std::string controller = "lqr";
  std::string objective = "stable-fraction";
  std::optional<std::string> parameters;  // comma-separated; unset: the defaults ("" is refused)
  std::vector<std::string> bounds;        // NAME=LO:HI
  std::string optimizer = "nlopt:LN_BOBYQA";
  int max_evals = 200;
  bool quiet = false;
  double max_seconds = 0.0;
  std::uint64_t seed = 1;
  int starts = 1;
  int plants = 100;
  double kv_min = 10.0;
  std::optional<double> target_stiffness;
  double bandwidth_floor = 0.8;
  double floor_margin = 0.005;
  int threads = 0;
  std::optional<int> validate_plants;  // unset: the scenario's plants_per_mode; 0: skip
  std::string out, json, history, resume;
  std::string figures, figure_format = "png";  // --figures DIR (figure_output.h), --figure-format
};

// The flags' names in the library's messages.
const std::vector<std::string> kTuneOptions{"parameters", "bounds", "target_stiffness", "plants", "optimizer",
                                            "max_evals", "max_seconds", "starts", "history", "resume",
                                            "validate_plants"};

tuning::TuningRequest RequestOf(const TuneArgs& args) {
  tuning::TuningRequest r;
  r.controller = io::ParseDesignMethod(args.controller, "--controller");
  r.objective = io::ParseObjective(args.objective, "--objective");
  if (args.parameters) r.parameters = WithFlagNames(kTuneOptions, [&] { return tuning::ParametersNamed(SplitList(*args.parameters)); });
  for (const std::string& spec : args.bounds) r.bounds.push_back(io::ParseParameterBound(spec, "--bounds"));
  r.target_stiffness = args.target_stiffness;
  r.plants = args.plants;
  r.kv_min = args.kv_min;
  r.bandwidth_floor = args.bandwidth_floor;
  r.floor_margin = args.floor_margin;
  r.threads = ResolveThreads(args.threads);
  r.communicator = Processes();
  return r;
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

// Rank 0's part, after the last collective: the files (both or neither:
// rendered first, then written) and the summary.
void Report(const TuneArgs& args, const tuning::ScenarioTuning& tuning, const nlohmann::json& j, const std::string& yaml) {
  std::vector<std::pair<std::string, std::string>> files{{args.out, yaml}};
  if (!args.json.empty()) files.emplace_back(args.json, DumpJson(j) + "\n");
  WriteFilesAtomically(files);
  if (args.quiet) return;

  const tuning::TuneResult& result = tuning.result;
  std::cout << "mjls tune: " << args.controller << ", " << args.objective << " " << core::FormatNumber(result.initial.value, 6)
            << " -> " << core::FormatNumber(result.best.value, 6) << " (" << result.evaluations << " evaluations, "
            << ToString(result.outcome.termination) << ")\n";
  for (std::size_t i = 0; i < result.best.loops.size(); ++i)
    std::cout << "  mode " << i + 1 << ": DC gain " << core::FormatNumber(result.best.loops[i].dc_gain, 4)
              << ", bandwidth " << core::FormatNumber(result.best.loops[i].f3db_hz, 4) << " Hz (ratio "
              << core::FormatNumber(result.best.bandwidth_ratio[i], 3) << ")\n";
  if (tuning.initial_validation && tuning.best_validation)
    std::cout << "  " << tuning.best_validation->plants << " plants per mode (scenario study): MSS fraction "
              << core::FormatNumber(tuning.initial_validation->mss_stable_fraction, 4) << " -> "
              << core::FormatNumber(tuning.best_validation->mss_stable_fraction, 4) << "\n";
  std::cout << "  wrote " << args.out << (args.json.empty() ? "" : ", " + args.json) << "\n";
}

void RunTune(const TuneArgs& args) {
  if (args.out.empty()) throw BadInput("--out: required (the tuned scenario YAML)");
  // The history is an output: it is truncated when the run starts. It may be the
  // --resume file (read in full before), never the scenario or another output.
  std::vector<OutputPath> outputs{{"--out", args.out}, {"--json", args.json}};
  if (args.history != args.resume) outputs.push_back({"--history", args.history});
  CheckOutputPaths(outputs, {args.scenario, args.resume});
  if (!args.figures.empty()) {
    CheckOutputDirectory("--figures", args.figures, "figures");
    CheckGnuplot("or drop --figures");
  }
  if (args.validate_plants && *args.validate_plants < 0)
    throw BadInput("--validate-plants: expected an integer >= 0 (0: no validation), got " +
                   std::to_string(*args.validate_plants));
  const tuning::TuningRequest request = RequestOf(args);
  const tuning::Evaluator evaluator = WithFlagNames(kTuneOptions, [&] {
    return tuning::Evaluator(tuning::MakeTuningProblem(LoadScenario(args.scenario), request));
  });

  tuning::ScenarioTuningOptions options;
  tuning::TuneOptions& search = options.search;
  search.optimizer = args.optimizer;
  search.max_evals = args.max_evals;
  search.max_seconds = args.max_seconds;
  search.seed = args.seed;
  search.starts = args.starts;
  search.stop = &g_stop;
  search.communicator = Processes();
  std::string why;
  if (!search.IsValid(&why)) throw BadInput(FlagNames(why, kTuneOptions));
  if (!args.resume.empty())
    search.replay = WithFlagNames(kTuneOptions, [&] { return io::ReadHistory(args.resume, evaluator); });
  options.validate_plants = args.validate_plants.value_or(evaluator.problem().scenario.robustness.plants_per_mode);
  WithFlagNames(kTuneOptions, [&] { tuning::CheckValidationStudy(evaluator, options); });  // before the history
  // The history is rank 0's file; every process learns whether writing it failed.
  std::unique_ptr<io::HistoryWriter> history;
  if (!args.history.empty())
    OnReportingProcess([&] {
      WithFlagNames(kTuneOptions, [&] { history = std::make_unique<io::HistoryWriter>(args.history, evaluator); });
    });
  ProgressReporter reporter("mjls tune", args.quiet);
  Progress progress(evaluator, &reporter);
  reporter.Phase("tuning (" + args.optimizer + ")", args.max_evals, "evaluations");
  std::vector<tuning::HistoryEntry> evaluations;  // the figures' data (--figures)
  search.on_evaluation = [&](const tuning::HistoryEntry& h, bool replayed) {
    if (!args.figures.empty()) evaluations.push_back(h);
    if (!args.history.empty()) OnReportingProcess([&] { history->Append(h.index, h.evaluation); });  // a collective
    if (Reports()) progress.Report(h, replayed);
  };
  options.on_validation = [&reporter] { reporter.Phase("validating the initial and the best design on the scenario's study"); };
  options.history = args.history;

  g_stop.store(false);
  auto previous_int = std::signal(SIGINT, OnInterrupt);
  auto previous_term = std::signal(SIGTERM, OnInterrupt);
  tuning::ScenarioTuning tuning;
  try {
    tuning = WithFlagNames(kTuneOptions, [&] { return tuning::TuneScenario(evaluator, options); });
  } catch (...) {
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
    throw;
  }
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  reporter.Finish();
  if (Reports())
    Report(args, tuning, io::TuningJson(evaluator, tuning, args.optimizer),
           EmitScenario(tuning.tuned, io::TunedScenarioHeader(evaluator, tuning.result, args.optimizer)));
  if (Reports() && !args.figures.empty()) {
    report::FigureFormat format = report::FigureFormat::kPng;
    report::FromString(args.figure_format, &format);  // checked by the parser (IsMember)
    WriteFigureDirectory(args.figures, report::TuneFigures(evaluator.problem(), evaluations, tuning.result, format),
                         format, request.threads);
  }
  if (history && !history->Failure().empty()) throw BadInput(FlagNames(history->Failure(), kTuneOptions));
  if (tuning.result.outcome.termination == core::Termination::kInterrupted)
    throw NumericalFailure("interrupted; the best design so far was written");
}

}  // namespace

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
  cmd->add_option("--figures", args->figures,
                  "write the convergence of the objective and the chosen parameters into this directory, replaced "
                  "as a whole: data/*.csv, figures/*.gp (cd DIR/figures && gnuplot NAME.gp) and the rendered "
                  "figures (docs/figures.md)");
  cmd->add_option("--figure-format", args->figure_format, "png, svg or pdf (with --figures)")
      ->capture_default_str()
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  cmd->add_option("--json", args->json, "the run as JSON (initial, best, bandwidth, gains, validation)");
  cmd->add_option("--history", args->history, "one CSV row per evaluation (written as the run goes)");
  cmd->add_option("--resume", args->resume, "replay a history file, then continue where it ended");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr, no summary on stdout (errors only)");
  cmd->callback([args] { RunTune(*args); });
}

}  // namespace mjls::apps
