#pragma once

// The bench runner of `mjls bench SUITE.yaml --out DIR` (apps/bench_command.cc: flags,
// progress, Ctrl-C, output staging): a table of scenarios × designs × study cases (each row one hri::StudyScenario, the entry point of `mjls analyze`) and of
// scenarios × tuning runs (each row one tuning::TuneScenario, `mjls tune`'s), written as
// Markdown, CSV, LaTeX and JSON (docs/bench.md).

#include <atomic>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mjls/core/distribution.h"
#include "mjls/io/bench_suite.h"
#include "mjls/io/table_formats.h"

namespace mjls::report {

/// One row of a bench: what was computed and its cells.
struct BenchRow {
  /// "<scenario>/<design>/variable/<reference>", "<scenario>/<design>/minimal" or
  /// "<scenario>/tune/<controller>/<objective>/<optimizer>"
  std::string id;
  bool tune = false;
  nlohmann::json json;  ///< the row of bench.json (with its status); the tables' cells are read from it
  double seconds = 0.0;  ///< wall time, for timings.json only
  std::string tuned_yaml;  ///< a tune row's tuned scenario (tuned/<id>.yaml)
  std::string failure;     ///< "" or why the row has no result (a diverged design, no feasible design)
};

/// How a bench runs (none of it changes a table).
struct BenchSettings {
  int threads = 1;  ///< study threads per row, >= 1
  core::Communicator* communicator = nullptr;  ///< nullptr: one process
  /// Finished rows of an earlier run (ReadBenchRows), used instead of computing rows with their id.
  std::vector<BenchRow> done;
  /// Progress hooks (may be empty): once, after the suite is checked, with the row count; before
  /// each row with its id; after each row.
  std::function<void(long long rows)> on_start;
  std::function<void(const std::string& id)> on_row;
  std::function<void()> on_row_done;
};

/// The rows a whole bench of `suite` has.
long long BenchRowCount(const io::BenchSuite& suite);

/// Every row of `suite` (checked first: BadInput("<label>: <field>: ...")); `stop` set ends the
/// bench after the current row, the rows done kept (fewer than BenchRowCount).
std::vector<BenchRow> RunBench(const io::BenchSuite& suite, const std::string& label, const BenchSettings& settings,
                               const std::atomic<bool>* stop);

/// bench.json's status: termination converged, numerical_failure (a row failed: `failures`
/// lists them) or interrupted; message "<done> of <all> rows".
nlohmann::json BenchStatus(const io::BenchSuite& suite, const std::vector<BenchRow>& rows, bool interrupted);

/// The output directory's files (`label` names the suite in bench.json): bench.md, bench_analyze.csv, bench_tune.csv, bench.tex,
/// bench.json (suite text, seeds, rows, status), suite.yaml, tuned/*.yaml, and timings.json
/// (the only file that changes between runs).
std::vector<std::pair<std::string, std::string>> BenchFiles(const io::BenchSuite& suite, const std::string& label,
                                                            const std::vector<BenchRow>& rows, bool interrupted,
                                                            int threads);

/// The finished rows of an earlier bench of the same suite text in `dir` (its bench.json,
/// timings.json and tuned/*.yaml), to be reused as they are (BenchSettings::done), so that a
/// resumed bench writes the bytes of one whole run. BadInput("<where>: ...") when `dir` is not
/// an mjls bench's output or is of another suite.
std::vector<BenchRow> ReadBenchRows(const std::string& dir, const io::BenchSuite& suite, const std::string& where);

}  // namespace mjls::report
