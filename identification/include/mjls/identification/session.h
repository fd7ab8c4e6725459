#pragma once

// A session's logs identified as `mjls identify` and mjls.identify do it: the
// per-mode fit (identify.h) when every log carries its mode, else the hidden
// Markov model of switching.h with the number of modes given or chosen by BIC
// and an optional parametric bootstrap; in both cases the chain per sample step
// with its intervals. One entry point, so that every caller gets the same result.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mjls/hri/srpar.h"
#include "mjls/identification/identify.h"
#include "mjls/identification/log.h"
#include "mjls/identification/switching.h"
#include "mjls/identification/transition_estimate.h"

namespace mjls::identification {

/// SessionOptions::modes: the number of modes chosen by BIC among 1..kMaxChosenModes.
inline constexpr int kChooseModes = -1;
inline constexpr int kMaxChosenModes = 4;

struct SessionOptions {
  /// S ≥ 1; kChooseModes (logs without labels only); 0: on labeled logs the
  /// largest label or `expected_modes`, whichever is larger (logs without
  /// labels need S or kChooseModes).
  int modes = 0;
  /// With modes = 0: the modes the caller expects (e.g. a scenario's human_modes; 0: none). Labels above it are
  /// followed, with a warning naming `expected_source`.
  int expected_modes = 0;
  std::string expected_source;
  /// Decode the modes from the data even when the logs carry labels.
  bool ignore_mode_column = false;
  /// Without labels: replicates of the parametric bootstrap (0: none, else 2..10000).
  int bootstrap = 0;
  std::uint64_t seed = 1;  ///< of the bootstrap
  /// The per-mode fit's options; num_modes is set from the fields above.
  IdentificationOptions fit;
  /// Called with a short description as each stage starts (no effect on the result); empty: none.
  std::function<void(const std::string& stage)> stage;

  /// The fields alone ("bootstrap: expected 0 (none) or 2..10000 replicates, got 1").
  bool IsValid(std::string* why) const;
};

struct SessionResult {
  /// The per-mode fit was on the logs' labels (else on the HMM's decoded modes).
  bool labeled = true;
  /// Per mode, in label order (labeled) or by increasing K_h (decoded).
  IdentificationResult fit;
  /// The chain per sample step: from the labels' one-step counts, or the HMM's expected ones.
  TransitionEstimate chain;
  /// Decoded only: the HMM (its `fit` is `fit` above, before the bootstrap replaced the errors).
  /// switching.failure non-empty: the logs do not support the modes asked for, and nothing else is set.
  SwitchingResult switching;
  std::vector<ModeCount> selection;          ///< decoded with kChooseModes: the BIC table
  std::optional<BootstrapResult> bootstrap;  ///< decoded with a bootstrap
  /// With a bootstrap of ≥ 2 replicates: the output-error errors (segmentation taken as known) that the
  /// bootstrap's replaced in `fit`; empty otherwise.
  std::vector<ModeEstimate> output_error;
  /// Why the result holds no usable estimate ("" when every mode has one): a non-finite estimate, a fit that
  /// did not converge, parameters not identifiable from the data.
  std::string failure;
};

/// Throws std::invalid_argument naming the option or the log for inputs that do not go together (labeled and
/// unlabeled logs mixed, kChooseModes or a bootstrap on labeled logs, no number of modes for unlabeled logs, more
/// than kMaxSwitchingModes decoded modes) and as Identify / IdentifySwitching do. Logs that do not support the
/// modes asked for give switching.failure; a fit that fails is reported in `failure`.
[[nodiscard]] SessionResult IdentifySession(const std::vector<ExperimentLog>& logs, const hri::RobotParameters& robot,
                                            const SessionOptions& options);

/// True when IdentifySession fits on the logs' labels: every log has a mode column and it is not ignored.
bool UsesLabels(const std::vector<ExperimentLog>& logs, bool ignore_mode_column);

/// Why `fit` holds no usable estimate ("" when every mode has one); SessionResult::failure.
std::string IdentificationFailure(const IdentificationResult& fit);

}  // namespace mjls::identification
