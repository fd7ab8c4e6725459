#pragma once

// `mjls tune`'s engine: NLopt (derivative-free local and global) or Ipopt (a
// smooth formulation with central-difference gradients) over a TuningProblem.
// The optimizers are private to mjls::tuning: no NLopt or Ipopt type appears here.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "mjls/core/distribution.h"
#include "mjls/core/types.h"
#include "mjls/tuning/evaluator.h"

namespace mjls::tuning {

/// "nlopt:LN_BOBYQA" (and LN_COBYLA, LN_NELDERMEAD, LN_SBPLX, GN_DIRECT_L,
/// GN_CRS2_LM, GN_ISRES, GN_MLSL_LDS — MLSL around LN_BOBYQA) or "ipopt".
/// Returns false for an unknown name.
bool IsKnownOptimizer(const std::string& name);
std::vector<std::string> KnownOptimizers();

/// A recorded evaluation, enough to replay a run without recomputing it.
struct HistoryEntry {
  int index = 0;  ///< 1-based evaluation number
  Evaluation evaluation;  ///< K is empty for replayed entries
};

struct TuneOptions {
  std::string optimizer = "nlopt:LN_BOBYQA";
  int max_evals = 200;         ///< ≥ 1: evaluations (studies) in all, replayed ones included
  double max_seconds = 0.0;    ///< > 0: wall-clock budget; 0 = none
  std::uint64_t seed = 1;      ///< random starts and NLopt's global algorithms
  int starts = 1;              ///< local algorithms: the start point, then starts − 1 random ones
  /// Set to true (e.g. from a SIGINT handler) to stop: the current evaluation is abandoned
  /// (SearchProblem::EvaluateUnlessStopped; with a communicator it ends first) and the run
  /// returns what it has, outcome kInterrupted (evaluations = 0 when the start was abandoned).
  const std::atomic<bool>* stop = nullptr;
  /// Earlier evaluations (from a history file): an evaluation at exactly the
  /// same x is taken from here instead of being recomputed, so a resumed run
  /// follows the same path and ends where an uninterrupted run would.
  std::vector<Evaluation> replay;
  /// Called after every evaluation (new or replayed), in order.
  std::function<void(const HistoryEntry&, bool replayed)> on_evaluation;
  /// The processes running this same tuning, each evaluation's study split
  /// over them (TuningProblem::communicator; not owned; nullptr: one process).
  /// The stops that are not deterministic (`stop`, max_seconds) are agreed
  /// over them — any process's wish stops all — so every process follows the
  /// same path through the same evaluations.
  core::Communicator* communicator = nullptr;

  bool IsValid(std::string* why) const;
};

struct TuneResult {
  Evaluation initial;   ///< the start point
  Evaluation best;      ///< the best feasible evaluation (if any), re-evaluated with gains
  bool found_feasible = false;
  int evaluations = 0;
  int replayed = 0;
  /// How the run ended, iterations = evaluations: kConverged (the optimizer's own test),
  /// kMaxIterations (max_evals), kTimeLimit (max_seconds), kInterrupted (`stop`), or
  /// kNumericalFailure with the optimizer's reason in the message.
  core::Outcome outcome;
};

/// Runs the optimizer from problem.StartUnit(). Throws std::invalid_argument for invalid options or an
/// optimizer that does not fit the objective (ipopt needs a smooth one: worst-radius or impedance-margin).
/// Numerical trouble is in the result. Cost: at most max_evals evaluations (replayed ones are free), each
/// SearchProblem::Evaluate; ipopt spends up to 2d more per gradient (central differences on the d parameters).
[[nodiscard]] TuneResult Tune(const SearchProblem& problem, const TuneOptions& options);

}  // namespace mjls::tuning
