#pragma once

// `mjls tune` as a function: what the command and the Python module
// (mjls.tune) both call, so that both give the same JSON and tuned scenario.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mjls/core/progress.h"
#include "mjls/hri/scenario.h"
#include "mjls/tuning/tune.h"

namespace mjls::apps {

/// The options of `mjls tune`, one field per flag (README "Tuning").
struct TuneArgs {
  std::string scenario;                        ///< file; empty: the embedded default
  std::optional<hri::Scenario> scenario_value; ///< set: tuned instead of reading `scenario`
  std::string controller = "lqr";
  std::string objective = "stable-fraction";
  std::optional<std::string> parameters;  // comma-separated; unset: the defaults ("" is refused)
  std::vector<std::string> bounds;   // NAME=LO:HI
  std::string optimizer = "nlopt:LN_BOBYQA";
  int max_evals = 200;
  bool quiet = false;
  double max_seconds = 0.0;
  std::uint64_t seed = 1;
  int starts = 1;
  int plants = 100;
  double kv_min = 10.0;
  std::optional<double> target_stiffness;  // impedance-margin: K_v >= this (the lower bound of K_v), >= 0
  double bandwidth_floor = 0.8;
  double floor_margin = 0.005;
  int threads = 0;
  std::optional<int> validate_plants;  // unset: the scenario's plants_per_mode; 0: skip; >= 0
  std::string out, json, history, resume;
  /// Called per plant of the validation studies; may throw to abandon them (mjls.tune on Ctrl-C). Empty: none.
  core::ProgressCallback on_validation_plant;
  /// Called after each evaluation (replayed ones too), from the search's thread (mjls.tune's progress). Empty: none.
  std::function<void()> on_evaluation;
};

/// A finished search: the JSON of --json, the tuned scenario of --out, and
/// why it is a failure ("interrupted"; "" otherwise).
struct TuneReport {
  nlohmann::json json;
  std::string scenario_yaml;
  tuning::TuneResult result;
  int validate_plants = 0;  ///< plants per mode of the validation (0: none)
  std::string failure;
  /// HistoryWriter::Failure() when a history row could not be written.
  std::string history_failure;
};

/// Runs the search (writing args.history as it goes, replaying args.resume);
/// `stop` set ends it after the current evaluation. Throws BadInput for bad
/// options and NumericalFailure when no evaluated design holds the performance floor.
TuneReport RunTuning(const TuneArgs& args, const std::atomic<bool>* stop);

}  // namespace mjls::apps
