// `mjls reproduce [--scenario FILE] [--out DIR] [--quiet] [--threads T] [--no-figures] [--format png|svg|pdf]`:
// the project's main job. Designs LQR-DMJLS and RR-DMJLS on the nominal SRPAR
// plant, runs the robustness studies of Section 6 (both controllers, minimal
// and variable impedance, both reference conversions, both stability
// criteria), the published gains (Tables 3 and 5) on the same robot, the
// interaction test of Section 6.1, and writes report.md, results.json,
// timing.json, scenario.yaml, data/*.csv and figures/*.{png,svg,pdf} with
// their gnuplot scripts (mjls/report/figures.h) into DIR. The computation is
// report::Reproduce (mjls/report/reproduce.h); here: flags, progress, figures and output. Run times
// go to stderr and timing.json only, so that two runs give the same report.md
// and results.json byte for byte.
//
// Order of work: every input is validated and gnuplot is located before
// anything is computed; all results and figures are produced in memory / a
// temporary directory; only then are the files written, all staged before any
// is renamed into place: DIR is staged as a fresh sibling directory and
// swapped in whole (WriteDirectoryAtomically), old files never mix with new.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "commands.h"
#include "figure_output.h"
#include "file_formats.h"
#include "mjls/core/parallel_for.h"
#include "mjls/report/figures.h"
#include "mjls/report/reproduce.h"
#include "processes.h"
#include "report.h"

namespace mjls::apps {
namespace {

using report::FigureFormat;
using report::ReproduceData;

struct ReproduceArgs {
  std::string scenario;
  std::string out = "reproduction";
  bool quiet = false;
  int threads = 0;
  bool no_figures = false;
  std::string format = "png";
};

class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), start_(std::chrono::steady_clock::now()) {}
  void operator()(const std::string& what) const {
    if (quiet_) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::cerr << "mjls reproduce [" << Format(s, 3) << " s] " << what << "\n";
  }
  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  bool quiet_;
  std::chrono::steady_clock::time_point start_;
};

using Files = std::vector<std::pair<std::string, std::string>>;  // relative path, content

// Every input is checked, and gnuplot located, before anything is computed.
void CheckArgs(const ReproduceArgs& args) {
  if (args.out.empty()) throw BadInput("--out: expected a directory");
  CheckOutputDirectory("--out", args.out, "results.json");
}

// The closing summary and the warnings, on stderr (with the run time: stdout
// and the report carry no time).
void PrintSummary(const ReproduceArgs& args, const ReproduceData& data, double seconds) {
  auto fractions = [](const hri::RobustnessResult& minimal, const hri::RobustnessResult& variable) {
    return "minimal " + Percent(minimal.per_mode_stable_fraction) + " / " + Percent(minimal.mss_stable_fraction) +
           ", variable " + Percent(variable.per_mode_stable_fraction) + " / " + Percent(variable.mss_stable_fraction);
  };
  const hri::Scenario& sc = *data.scenario;
  std::cerr << "mjls reproduce: wrote " << args.out << "/report.md, results.json, timing.json, scenario.yaml"
            << (args.no_figures ? " (figures skipped: --no-figures)" : ", figures/*." + args.format) << " in "
            << Format(seconds, 3) << " s\n";
  std::cerr << "  scoreboard: " << report::ScoreboardSummary(report::Scoreboard(data, PaperResults())) << "\n";
  std::cerr << "  LQR-DMJLS stable (per-mode / MSS): " << fractions(data.lqr.minimal, data.lqr.variable) << "\n";
  std::cerr << "  RR-DMJLS  stable (per-mode / MSS): " << fractions(data.rr.minimal, data.rr.variable) << "\n";
  if (data.published_applicable) {
    std::cerr << "  Table 3 gains on our robot:        "
              << fractions(data.published_lqr.minimal, data.published_lqr.variable) << "\n";
    std::cerr << "  Table 5 gains on our robot:        "
              << fractions(data.published_rr.minimal, data.published_rr.variable) << "\n";
  }
  const double Ts = sc.sample_time;
  std::cerr << "  interaction (" << (sc.simulation.controller == core::DesignMethod::kRobust ? "RR" : "LQR")
            << "-DMJLS, K_v = " << Format(sc.simulation.options.impedance.K_v)
            << ", B_v = " << Format(sc.simulation.options.impedance.B_v) << "): ";
  if (data.interaction.finite)
    std::cerr << "K_r = " << Format(data.interaction.K_r, 5) << ", B_r = " << Format(data.interaction.B_r, 5) << "\n";
  else
    std::cerr << report::MetricText(0.0, data.interaction, Ts) << "\n";
  for (const auto& w : report::ReproduceWarnings(data)) std::cerr << "  warning: " << w << "\n";
}

// Run time and threads: they vary between runs, so they stay out of report.md and results.json.
std::string TimingJson(double seconds, int threads) {
  return DumpJson({{"seconds", seconds}, {"threads", threads}});
}

void RunReproduce(const ReproduceArgs& args) {
  CheckArgs(args);
  const hri::Scenario sc = LoadScenario(args.scenario);
  if (!args.no_figures) CheckGnuplot("or pass --no-figures to write the report and data without figures");
  const int threads = ResolveThreads(args.threads);
  Progress progress(args.quiet);

  report::ReproduceOptions options;
  options.threads = threads;
  options.progress = [&progress](const std::string& what) { progress(what); };
  const ReproduceData data = report::Reproduce(
      sc, args.scenario.empty() ? "scenarios/srpar_paper.yaml (embedded default)" : args.scenario, options);

  Files files = report::ReproduceDataFiles(data);
  Files pngs;
  FigureFormat format = FigureFormat::kPng;
  report::FromString(args.format, &format);  // checked by the parser (IsMember)
  if (!args.no_figures) {
    progress("figures (gnuplot)");
    pngs = RenderFigures(report::ReproduceFigures(data, format), format, threads, &files);
  }
  std::vector<std::string> figure_names;
  for (const auto& p : pngs) figure_names.push_back(p.first);
  const std::string report_md = report::ReproduceReportMarkdown(data, PaperResults(), figure_names);

  progress("writing " + args.out + "/");
  files.insert(files.end(), pngs.begin(), pngs.end());
  files.emplace_back("scenario.yaml", EmitScenario(sc));
  files.emplace_back("results.json", DumpJson(report::ReproduceResultsJson(data, PaperResults())));
  files.emplace_back("report.md", report_md);
  files.emplace_back("timing.json", TimingJson(progress.Elapsed(), threads));
  WriteDirectoryAtomically(args.out, files);
  progress("done");
  if (!args.quiet) PrintSummary(args, data, progress.Elapsed());
}

}  // namespace

void RegisterReproduceCommand(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Reproduce the paper end to end: a scoreboard of every published number, gains, robustness studies, the "
      "published gains on our robot, interaction test, report and figures");
  cmd->add_option("--scenario", args->scenario, "Scenario file (default: embedded scenarios/srpar_paper.yaml)");
  cmd->add_option("--out", args->out, "Output directory, replaced as a whole (new, empty, or an earlier reproduction)")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No progress, summary or warnings on stderr (errors only)");
  cmd->add_option("--threads", args->threads, "Worker threads (default: the hardware count)")->check(kAtLeastOne);
  cmd->add_flag("--no-figures", args->no_figures, "Skip the gnuplot figures (data files are still written)");
  cmd->add_option("--format", args->format,
                  "Figure file format: png, svg or pdf (vector, for papers); the figures/*.gp scripts regenerate "
                  "them from their folder (cd OUT/figures && gnuplot NAME.gp)")
      ->capture_default_str()
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  cmd->callback([args] { RunReproduce(*args); });
}

}  // namespace mjls::apps
