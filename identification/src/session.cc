#include "mjls/identification/session.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace mjls::identification {
namespace {

void Stage(const SessionOptions& options, const std::string& what) {
  if (options.stage) options.stage(what);
}

// True for the per-mode fit on the labels (every log has them and they are
// used), false for the HMM; refuses what cannot be meant.
bool UseLabels(const SessionOptions& options, const std::vector<ExperimentLog>& logs) {
  const ExperimentLog* with = nullptr;
  const ExperimentLog* without = nullptr;
  for (const auto& log : logs) (log.has_mode ? with : without) = &log;
  if (UsesLabels(logs, options.ignore_mode_column)) {
    if (options.modes == kChooseModes)
      throw std::invalid_argument(
          "modes auto: the logs have a mode column; add ignore_mode_column to identify the modes from the data");
    if (options.bootstrap > 0)
      throw std::invalid_argument("bootstrap: only for logs without a mode column (or with ignore_mode_column)");
    return true;
  }
  if (!options.ignore_mode_column && with != nullptr)
    throw std::invalid_argument(without->source + ": no 'mode' column, but " + with->source +
                                " has one: give ignore_mode_column to identify all logs without labels");
  if (options.modes == 0)
    throw std::invalid_argument(
        (without != nullptr ? without->source + (without->rows_are_lines ? ": no 'mode' column" : ": no 'mode' variable")
                            : std::string("ignore_mode_column")) +
        ": give modes S (the number of modes) or modes auto to identify the modes from the data");
  if (options.modes > kMaxSwitchingModes)
    throw std::invalid_argument("modes: at most " + std::to_string(kMaxSwitchingModes) +
                                " modes without a mode column, got " + std::to_string(options.modes));
  return false;
}

// The bootstrap's errors in place of the output-error ones (which take the
// decoded segmentation as known); without a bootstrap, a warning says so.
void UseBootstrapErrors(SessionResult* r) {
  if (!r->bootstrap || r->bootstrap->replicates < 2) {
    if (r->fit.modes.size() < 2) return;  // one mode: no segmentation to estimate
    r->fit.warnings.push_back(
        "the per-mode std and 95 % intervals are the output-error fit's, which takes the decoded segmentation as "
        "known; " + std::string(!r->bootstrap ? "a bootstrap (e.g. of 200 replicates) gives ones that include its uncertainty"
                                              : "fewer than 2 bootstrap replicates kept every mode"));
    return;
  }
  r->output_error = r->fit.modes;
  SwitchingResult with_bootstrap = r->switching;
  UseBootstrapUncertainty(*r->bootstrap, &with_bootstrap);
  r->fit = std::move(with_bootstrap.fit);
}

SessionResult IdentifyDecoded(const std::vector<ExperimentLog>& logs, const hri::RobotParameters& robot,
                              const SessionOptions& options) {
  SwitchingOptions switching;
  switching.num_modes = options.modes == kChooseModes ? 1 : options.modes;
  IdentificationOptions fit = options.fit;
  fit.num_modes = std::max(options.modes, 0);
  SessionResult r;
  r.labeled = false;
  if (options.modes == kChooseModes) {
    Stage(options, "HMM for 1.." + std::to_string(kMaxChosenModes) + " modes, BIC, then J_h, C_h, K_h per mode");
    ModeSelection selection = SelectModeCount(logs, robot, fit, switching, kMaxChosenModes);
    r.switching = std::move(selection.result);
    r.selection = std::move(selection.table);
  } else {
    Stage(options, "HMM for " + std::to_string(options.modes) + " modes, then J_h, C_h, K_h per mode");
    r.switching = IdentifySwitching(logs, robot, fit, switching);
  }
  if (!r.switching.failure.empty()) return r;
  if (options.bootstrap > 0) {
    Stage(options, "parametric bootstrap, " + std::to_string(options.bootstrap) + " simulated logs");
    r.bootstrap = BootstrapSwitching(logs, robot, fit, switching, r.switching, options.bootstrap, options.seed);
  }
  r.fit = r.switching.fit;
  r.chain = r.switching.chain;
  UseBootstrapErrors(&r);
  SwitchingResult reported = r.switching;
  reported.fit = r.fit;
  for (auto& w : DistinguishabilityWarnings(reported, r.bootstrap ? &*r.bootstrap : nullptr))
    r.fit.warnings.push_back(w);
  r.failure = IdentificationFailure(r.fit);
  return r;
}

}  // namespace

bool UsesLabels(const std::vector<ExperimentLog>& logs, bool ignore_mode_column) {
  return !ignore_mode_column &&
         std::all_of(logs.begin(), logs.end(), [](const ExperimentLog& log) { return log.has_mode; });
}

bool SessionOptions::IsValid(std::string* why) const {
  if (modes < kChooseModes) {
    *why = "modes: expected a positive number of modes, auto or 0 (the labels'), got " + std::to_string(modes);
    return false;
  }
  if (expected_modes < 0) {
    *why = "expected_modes: expected an integer >= 0, got " + std::to_string(expected_modes);
    return false;
  }
  if (bootstrap != 0 && (bootstrap < 2 || bootstrap > 10000)) {
    *why = "bootstrap: expected 0 (none) or 2..10000 replicates, got " + std::to_string(bootstrap);
    return false;
  }
  IdentificationOptions with_modes = fit;
  with_modes.num_modes = std::max(modes, 0);
  if (modes == 0) with_modes.num_modes = expected_modes;
  return with_modes.IsValid(why);
}

std::string IdentificationFailure(const IdentificationResult& fit) {
  for (const auto& m : fit.modes) {
    const std::string mode = "mode " + std::to_string(m.mode) + ": ";
    if (!std::isfinite(m.estimate.J_h) || !std::isfinite(m.estimate.C_h) || !std::isfinite(m.estimate.K_h))
      return mode + "the fit gave non-finite estimates";
    if (!m.converged) return mode + "the fit did not converge; no estimates (see the warnings)";
    if (!m.covariance_ok)
      return mode + "J_h, C_h, K_h are not identifiable from these data (rank-deficient covariance: is the "
                    "input F_s exciting, the log not pure noise?)";
  }
  return "";
}

SessionResult IdentifySession(const std::vector<ExperimentLog>& logs, const hri::RobotParameters& robot,
                              const SessionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  if (!UseLabels(options, logs)) return IdentifyDecoded(logs, robot, options);
  // Labels beyond the expected modes (and no number given): the labels set the number of modes.
  IdentificationOptions fit = options.fit;
  fit.num_modes = options.modes > 0 ? options.modes : options.expected_modes;
  int largest = 0;
  for (const auto& log : logs) {
    for (int m : log.mode) largest = std::max(largest, m);
  }
  const bool from_labels = options.modes == 0 && largest > fit.num_modes && fit.num_modes > 0;
  if (from_labels) fit.num_modes = 0;  // the largest label (one above kMaxModes is refused by file and line)
  Stage(options, "fitting J_h, C_h, K_h per mode");
  SessionResult r;
  r.fit = Identify(logs, robot, fit);
  if (from_labels) {
    r.fit.warnings.push_back("the logs' labels go up to " + std::to_string(largest) + " but " +
                             options.expected_source + " has " + std::to_string(options.expected_modes) +
                             " human_modes: identified " + std::to_string(largest) +
                             " modes, as the labels say (the number of modes, if given, sets it)");
  }
  r.chain = EstimateTransition(logs, static_cast<int>(r.fit.modes.size()), options.fit.gap_factor);
  r.failure = IdentificationFailure(r.fit);
  return r;
}

}  // namespace mjls::identification
