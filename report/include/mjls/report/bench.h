#pragma once

// `mjls bench SUITE.yaml --out DIR`: a table of scenarios × designs × study
// cases (each row one hri::StudyScenario, the entry point of `mjls analyze`) and of
// scenarios × tuning runs (each row one tuning::TuneScenario, `mjls tune`'s), written as
// Markdown, CSV, LaTeX and JSON (docs/bench.md).

#include <atomic>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mjls/io/bench_suite.h"
#include "mjls/io/table_formats.h"

namespace mjls::apps {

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

/// The options of `mjls bench` that are not files.
struct BenchSettings {
  int threads = 0;     ///< 0: the hardware count; never changes a result
  bool quiet = false;  ///< no progress on stderr
  /// Finished rows of an earlier run (--resume), used instead of computing rows with their id.
  std::vector<BenchRow> done;
};

/// Every row of `suite` (checked first: BadInput("<label>: <field>: ...")); `stop` set ends the
/// bench after the current row, the rows done kept.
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

}  // namespace mjls::apps
