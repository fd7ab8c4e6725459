// `mjls bench SUITE.yaml --out DIR [--threads T] [--resume DIR] [--quiet]`: the benchmark
// tables of a suite, computed by report::RunBench (mjls/report/bench.h). Here: the flags, the
// progress line, Ctrl-C (SIGINT and SIGTERM end the bench after the current row; the rows done
// are written, status interrupted, exit 3) and the output directory, written whole after the
// last row (WriteDirectoryAtomically).

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "commands.h"
#include "mjls/report/bench.h"
#include "processes.h"
#include "progress.h"

namespace mjls::apps {
namespace {

using report::BenchFiles;
using report::BenchRow;
using report::BenchRowCount;
using report::BenchSettings;
using report::BenchStatus;
using report::ReadBenchRows;
using report::RunBench;

struct BenchArgs {
  std::string suite, out, resume;
  int threads = 0;  // 0: the hardware count
  bool quiet = false;
};

std::atomic<bool> g_stop{false};
extern "C" void OnBenchInterrupt(int) { g_stop.store(true); }

// While it lives, SIGINT and SIGTERM set g_stop (the bench ends after the current row); the
// handlers before it (main's cleanup of temporary files) come back when it ends.
class StopOnSignal {
 public:
  StopOnSignal()
      : int_((g_stop.store(false), std::signal(SIGINT, OnBenchInterrupt))),
        term_(std::signal(SIGTERM, OnBenchInterrupt)) {}
  ~StopOnSignal() {
    std::signal(SIGINT, int_);
    std::signal(SIGTERM, term_);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

 private:
  void (*int_)(int);
  void (*term_)(int);
};

void RunBenchCommand(const BenchArgs& args) {
  CheckOutputDirectory("--out", args.out, "bench.json");
  const io::BenchSuite suite = io::LoadBenchSuite(args.suite);
  const int threads = ResolveThreads(args.threads);
  BenchSettings settings;
  settings.threads = threads;
  settings.communicator = Processes();
  if (!args.resume.empty()) settings.done = ReadBenchRows(args.resume, suite, "--resume " + args.resume);
  ProgressReporter progress("mjls bench", args.quiet);
  settings.on_start = [&](long long total) {
    progress.Phase("suite " + suite.name + ", " + std::to_string(total) + " rows", total, "rows");
  };
  settings.on_row = [&](const std::string& id) { progress.Detail(id); };
  settings.on_row_done = [&] { progress.Advance(); };
  std::vector<BenchRow> rows;
  {
    const StopOnSignal stop_on_signal;
    rows = RunBench(suite, args.suite, settings, &g_stop);
  }
  progress.Finish();
  // Stopped before the last row ended (a stopped tune row is kept, with status interrupted).
  bool interrupted = static_cast<long long>(rows.size()) < BenchRowCount(suite);
  for (const BenchRow& r : rows) interrupted = interrupted || r.json["status"]["termination"] == "interrupted";
  const auto files = BenchFiles(suite, args.suite, rows, interrupted, threads);
  WriteDirectoryAtomically(args.out, files);
  const nlohmann::json status = BenchStatus(suite, rows, interrupted);
  if (!args.quiet)
    std::cout << "mjls bench: " << status["message"].get<std::string>() << " of suite " << suite.name << "; wrote "
              << args.out << "/bench.md, bench.json, bench.tex, bench_*.csv, timings.json\n";
  if (interrupted) throw NumericalFailure("interrupted; the rows done were written to " + args.out);
  if (status["termination"] != "converged") {
    std::string what;
    for (const auto& f : status["failures"]) what += (what.empty() ? "" : "; ") + f.get<std::string>();
    throw NumericalFailure(what + " (the other rows were written to " + args.out + ")");
  }
}

}  // namespace

void RegisterBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Benchmark tables of a suite (docs/bench.md): scenarios x designs x study cases, each row the study of "
      "mjls analyze, and scenarios x tuning runs, each row a run of mjls tune; Markdown, CSV, LaTeX (booktabs) "
      "and JSON, the same bytes on every run (run times in timings.json)");
  cmd->add_option("suite", args->suite, "Suite file (YAML; e.g. benchmarks/suites/paper.yaml)")->required();
  cmd->add_option("--out", args->out,
                  "Output directory, replaced as a whole (new, empty, or an earlier bench's: it holds bench.json)")
      ->required();
  cmd->add_option("--threads", args->threads, "worker threads (default: the hardware count); no effect on the tables")
      ->check(kAtLeastOne);
  cmd->add_option("--resume", args->resume,
                  "the --out of an earlier, interrupted bench of the same suite: its finished rows are kept as they "
                  "are, the others computed (the same bytes as one whole run)");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr, no summary on stdout (errors only)");
  cmd->callback([args] { RunBenchCommand(*args); });
}

}  // namespace mjls::apps
