#include "mjls/tuning/tune.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "run.h"

namespace mjls::tuning {
namespace internal {

Run::Run(const SearchProblem& problem, const TuneOptions& options)
    : problem_(problem), options_(options), start_(std::chrono::steady_clock::now()) {
  for (const Evaluation& e : options.replay) replay_.emplace(e.x, &e);
}

bool Run::ShouldStop() {
  if (!stop_reason_.empty()) return true;
  // The flag and the clock are this process's own: agree on them (a sum of
  // wishes) so that every process of a distributed run stops at the same call.
  std::vector<long long> wish{
      options_.stop != nullptr && options_.stop->load(),
      options_.max_seconds > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() >= options_.max_seconds};
  if (options_.communicator != nullptr) options_.communicator->AllReduceSum(&wish);
  if (wish[0] > 0) {
    stop_reason_ = "interrupted";
  } else if (evaluations() >= options_.max_evals) {
    stop_reason_ = "max_evals";
  } else if (wish[1] > 0) {
    stop_reason_ = "max_seconds";
  }
  return !stop_reason_.empty();
}

const Evaluation& Run::At(const std::vector<double>& u) {
  const std::vector<double> x = problem_.FromUnit(u);
  auto found = memo_.find(x);
  if (found != memo_.end()) return found->second;
  bool replayed = false;
  Evaluation e;
  auto recorded = replay_.find(x);
  if (recorded != replay_.end()) {
    e = *recorded->second;
    replayed = true;
    ++replayed_;
  } else {
    try {
      e = problem_.EvaluateUnlessStopped(x, options_.stop);
    } catch (const Interrupted&) {
      stop_reason_ = "interrupted";  // the optimizer's callback passes it on; Tune catches it
      throw;
    }
  }
  const Evaluation& stored = memo_.emplace(x, std::move(e)).first->second;
  unit_.emplace(x, u);
  order_.push_back(&stored);
  if (stored.feasible) {
    const bool better = best_ == nullptr || (problem_.maximize() ? stored.value > best_->value
                                                                   : stored.value < best_->value);
    if (better) best_ = &stored;
  }
  if (options_.on_evaluation) options_.on_evaluation({evaluations(), stored}, replayed);
  return stored;
}

double Run::Score(const Evaluation& e, bool penalized, bool smooth) const {
  const double v = smooth ? e.smooth_value : e.value;
  return (problem_.maximize() ? -v : v) + (penalized ? kPenaltyWeight * e.violation : 0.0);
}

}  // namespace internal

namespace {

// The optimizers' stop reasons ("converged", "max_evals", "max_seconds", "interrupted",
// "failure: <why>") as the Outcome every result of mjls carries.
core::Outcome StopOutcome(const std::string& reason, int evaluations) {
  core::Outcome outcome;
  outcome.iterations = evaluations;
  const std::string failure = "failure: ";
  if (reason == "converged") {
    outcome.termination = core::Termination::kConverged;
    outcome.message = "the optimizer's stopping test holds";
  } else if (reason == "max_evals") {
    outcome.termination = core::Termination::kMaxIterations;
    outcome.message = "max_evals evaluations spent";
  } else if (reason == "max_seconds") {
    outcome.termination = core::Termination::kTimeLimit;
    outcome.message = "max_seconds reached";
  } else if (reason == "interrupted") {
    outcome.termination = core::Termination::kInterrupted;
    outcome.message = "interrupted";
  } else {
    outcome.termination = core::Termination::kNumericalFailure;
    outcome.message = reason.rfind(failure, 0) == 0 ? reason.substr(failure.size()) : reason;
  }
  return outcome;
}

}  // namespace

std::vector<std::string> KnownOptimizers() {
  return {"nlopt:LN_BOBYQA", "nlopt:LN_COBYLA", "nlopt:LN_NELDERMEAD", "nlopt:LN_SBPLX",
          "nlopt:GN_DIRECT_L", "nlopt:GN_CRS2_LM", "nlopt:GN_ISRES", "nlopt:GN_MLSL_LDS", "ipopt"};
}

bool IsKnownOptimizer(const std::string& name) {
  const auto known = KnownOptimizers();
  return std::find(known.begin(), known.end(), name) != known.end();
}

bool TuneOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (!IsKnownOptimizer(optimizer)) {
    std::string list;
    for (const auto& k : KnownOptimizers()) list += (list.empty() ? "" : ", ") + k;
    return fail("optimizer: expected one of " + list + ", got " + optimizer);
  }
  if (max_evals < 1) return fail("max_evals: expected an integer >= 1, got " + std::to_string(max_evals));
  if (!(max_seconds >= 0.0)) return fail("max_seconds: expected a number >= 0 (0: no limit)");
  if (starts < 1) return fail("starts: expected an integer >= 1, got " + std::to_string(starts));
  return true;
}

TuneResult Tune(const SearchProblem& problem, const TuneOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  const bool ipopt = options.optimizer == "ipopt";
  if (ipopt && !problem.smooth())
    throw std::invalid_argument("optimizer: ipopt needs a smooth objective (worst-radius or impedance-margin)");
  internal::Run run(problem, options);
  const std::vector<double> start = problem.StartUnit();
  TuneResult result;
  std::string termination;
  try {
    result.initial = run.At(start);
    if (!run.ShouldStop())
      termination = ipopt ? internal::RunIpopt(start, &run)
                          : internal::RunNlopt(options.optimizer.substr(6), start, &run, options);
  } catch (const Interrupted&) {
    // An evaluation abandoned on `stop` (run.stop_reason() is "interrupted"): the run ends with what it has.
  }
  result.evaluations = run.evaluations();
  result.outcome = StopOutcome(run.stop_reason().empty() ? termination : run.stop_reason(), result.evaluations);
  result.replayed = run.replayed();
  if (run.best() != nullptr) {
    result.found_feasible = true;
    result.best = *run.best();
    // A replayed entry carries no gains: recompute them (deterministic).
    if (result.best.K.empty()) result.best = problem.Evaluate(result.best.x);
  }
  if (result.evaluations > 0 && result.initial.K.empty()) result.initial = problem.Evaluate(result.initial.x);
  return result;
}

}  // namespace mjls::tuning
