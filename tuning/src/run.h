#pragma once

// Bookkeeping shared by the optimizer drivers (private to mjls::tuning): the
// evaluation memo (an x evaluated once is never recomputed), the replay of a
// resumed run, the budgets, the stop flag and the best feasible point.

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "mjls/tuning/tune.h"

namespace mjls::tuning::internal {

/// The exact-penalty weight of optimizers without constraints: an infeasible
/// candidate scores its objective plus this times its violation. Continuous
/// across the floor (an extreme barrier's jump stalls BOBYQA at the boundary,
/// away from the constrained optimum); large against the objectives' slopes
/// (fractions and radii of order one per unit of bandwidth ratio).
inline constexpr double kPenaltyWeight = 100.0;
/// Returned to an optimizer after a stop: above every score it has seen.
inline constexpr double kStoppedScore = 1e6;

class Run {
 public:
  Run(const SearchProblem& problem, const TuneOptions& options);

  const SearchProblem& problem() const { return problem_; }
  /// The evaluation at unit coordinates u (memoized; replayed if recorded).
  /// Callers check ShouldStop() first: a stopped run evaluates nothing new.
  const Evaluation& At(const std::vector<double>& u);
  /// True once a budget is spent or the stop flag is set; sets stop_reason().
  bool ShouldStop();
  const std::string& stop_reason() const { return stop_reason_; }
  int evaluations() const { return static_cast<int>(order_.size()); }
  int replayed() const { return replayed_; }
  int remaining() const { return options_.max_evals - evaluations(); }

  /// Score to minimize. penalized: plus kPenaltyWeight × violation (for
  /// optimizers without constraints); smooth: the smooth surrogate of worst-radius.
  double Score(const Evaluation& e, bool penalized, bool smooth = false) const;

  const Evaluation* best() const { return best_; }
  /// The unit coordinates an evaluation was made at.
  const std::vector<double>& UnitOf(const Evaluation& e) const { return unit_.at(e.x); }

 private:
  const SearchProblem& problem_;
  const TuneOptions& options_;
  std::chrono::steady_clock::time_point start_;
  std::map<std::vector<double>, Evaluation> memo_;      // keyed by x (natural units)
  std::map<std::vector<double>, const Evaluation*> replay_;
  std::map<std::vector<double>, std::vector<double>> unit_;  // x → the u it was asked at
  std::vector<const Evaluation*> order_;
  const Evaluation* best_ = nullptr;
  int replayed_ = 0;
  std::string stop_reason_;
};

/// The NLopt drivers (tune_nlopt.cc) and the Ipopt driver (tune_ipopt.cc).
/// Return the termination ("converged", "failure: ...") when the run did not stop on a budget.
std::string RunNlopt(const std::string& algorithm, const std::vector<double>& start_unit, Run* run,
                     const TuneOptions& options);
std::string RunIpopt(const std::vector<double>& start_unit, Run* run);

}  // namespace mjls::tuning::internal
