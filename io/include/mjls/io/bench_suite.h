#pragma once

// The suite file of `mjls bench` (docs/bench.md): which scenarios, which
// designs and study cases (rows computed by `mjls analyze`'s function), which
// tuning runs (rows computed by `mjls tune`'s). Every error names the key
// ("analyze.cases[2]: expected minimal or variable, got 'minimum'").

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mjls/hri/scenario.h"

namespace mjls::io {

/// One scenario of a suite.
struct BenchScenario {
  std::string name;    ///< the rows' label; unique in the suite
  std::string source;  ///< as written: a built-in name (kBenchBuiltinScenarios) or a path
  /// The file read (a path relative to the suite's folder, resolved); empty for a built-in.
  std::string path;
  std::string note;  ///< where the numbers come from (`note:`), recorded in the JSON
  bool robot_replaced = false;  ///< `robot:` given: the scenario's robot replaced by it
  hri::Scenario scenario;       ///< loaded, robot replaced, validated
};

/// The built-in scenario names: the embedded default and the two shipped tuned designs.
inline const std::vector<std::string> kBenchBuiltinScenarios = {"paper", "tuned-lqr", "tuned-rr"};

/// The `analyze:` section: one row per scenario × design × case × reference.
struct BenchAnalyze {
  /// lqr, rr (designed on each scenario), paper-lqr, paper-rr (Tables 3 and 5), or a gains
  /// file (resolved against the suite's folder), in the order written.
  std::vector<std::string> designs;
  std::vector<std::string> design_labels;  ///< as written (a file as its relative path)
  std::vector<std::string> cases{"variable"};  ///< minimal, variable
  std::vector<std::string> references;  ///< torque, force; empty: each scenario's impedance.reference
  std::optional<int> plants;            ///< unset: each scenario's robustness.plants_per_mode
  std::string grid;                     ///< "nK,nB"; empty: each scenario's robustness.grid
  bool fractions_only = false;          ///< the verdict path (no radii)
  std::optional<double> safe_region_margin;  ///< set: hri::SafeImpedanceRegion of each variable row
  /// Each row's time budget [s] (`max_seconds:`): a study still running when it is spent stops,
  /// its row recorded with status time_limit and no result. Unset: none.
  std::optional<double> max_seconds;
};

/// One `mjls tune` run of the `tune:` section (checked by the command, which knows the tuner).
struct BenchTuneRun {
  std::string controller = "lqr", objective = "stable-fraction", optimizer = "nlopt:LN_BOBYQA";
  /// The row's budgets: evaluations (`max_evals:`, unset: the section's) and wall time [s]
  /// (`max_seconds:`, unset: none; spent, the search stops with status time_limit and its best).
  std::optional<int> max_evals;
  std::optional<double> max_seconds;
};

/// The `tune:` section: one row per scenario × run.
struct BenchTune {
  std::vector<BenchTuneRun> runs;
  int plants = 100;
  int max_evals = 200;
  std::uint64_t seed = 1;
  std::optional<int> validate_plants;  ///< unset: each scenario's robustness.plants_per_mode
};

struct BenchSuite {
  std::string name;  ///< `name:`, the tables' title
  std::string text;  ///< the file's bytes, recorded in bench.json
  std::vector<BenchScenario> scenarios;
  std::optional<BenchAnalyze> analyze;
  std::optional<BenchTune> tune;
};

/// Decodes `text` (the file at `path`: relative scenario and gains paths are resolved against
/// its folder) and loads every scenario. Throws BadInput("<path>: <key>: expected ...").
BenchSuite ParseBenchSuite(const std::string& text, const std::string& path);
/// Reads `path` and ParseBenchSuite.
BenchSuite LoadBenchSuite(const std::string& path);

}  // namespace mjls::io
