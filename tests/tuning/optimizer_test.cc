// The optimizer drivers of tuning/tune.h on analytic problems with known optima.

#include "mjls/tuning/tune.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fake_communicator.h"

namespace mjls::tuning {
namespace {

// maximize  f(x, y) = −(x − a)² − (y − b)²   on [0, 2]² (linear),
// optionally subject to  c(x, y) = r² − x² − y² ≥ 0.
// Unconstrained optimum (a, b); with the disc of radius r < |(a, b)| the optimum
// is the disc's point nearest (a, b): r (a, b)/|(a, b)|.
class Paraboloid : public SearchProblem {
 public:
  Paraboloid(double a, double b, bool constrained, double r = 0.0, std::vector<double> start = {0.1, 0.15})
      : a_(a), b_(b), constrained_(constrained), r_(r), start_(std::move(start)) {}
  int num_parameters() const override { return 2; }
  int num_constraints() const override { return constrained_ ? 1 : 0; }
  bool maximize() const override { return true; }
  bool smooth() const override { return true; }
  std::vector<double> StartUnit() const override { return start_; }
  std::vector<double> FromUnit(const std::vector<double>& u) const override {
    return {2.0 * std::clamp(u[0], 0.0, 1.0), 2.0 * std::clamp(u[1], 0.0, 1.0)};
  }
  Evaluation Evaluate(const std::vector<double>& x) const override {
    ++calls;
    Evaluation e;
    e.x = x;
    e.value = e.smooth_value = -(x[0] - a_) * (x[0] - a_) - (x[1] - b_) * (x[1] - b_);
    if (constrained_) e.constraints = {r_ * r_ - x[0] * x[0] - x[1] * x[1]};
    for (double c : e.constraints) e.violation += std::max(0.0, -c);
    e.feasible = e.violation == 0.0;
    e.design_ok = true;
    return e;
  }
  mutable int calls = 0;

 private:
  double a_, b_;
  bool constrained_;
  double r_;
  std::vector<double> start_;
};

struct Case {
  std::string optimizer;
  int budget;
  double tolerance;  // per coordinate, of the best point to the unconstrained optimum
  // Of the best point to the constrained optimum on the disc's boundary: about 3 times
  // the distance each optimizer reaches there with its budget and seed (measured: BOBYQA
  // 2.1e-5, COBYLA 9.8e-6, Nelder-Mead and Sbplx 2.6e-3, DIRECT-L 0.027, CRS2 4.7e-4,
  // ISRES 0.033, MLSL 0.016, Ipopt 1.5e-3), not one loose bound of 0.4-0.6 for all on a
  // disc of radius 0.8.
  double point_tolerance;
};

class EveryOptimizer : public ::testing::TestWithParam<Case> {};

TEST_P(EveryOptimizer, FindsTheUnconstrainedOptimumInsideTheBounds) {
  const Case c = GetParam();
  const Paraboloid problem(1.3, 0.6, false);
  TuneOptions o;
  o.optimizer = c.optimizer;
  o.max_evals = c.budget;
  bool inside = true;
  o.on_evaluation = [&](const HistoryEntry& h, bool) {
    for (double v : h.evaluation.x) inside = inside && v >= 0.0 && v <= 2.0;
  };
  const TuneResult r = Tune(problem, o);
  ASSERT_TRUE(r.found_feasible);
  EXPECT_TRUE(inside) << "an evaluation left the bounds";
  EXPECT_LE(r.evaluations, c.budget);
  EXPECT_NEAR(r.best.x[0], 1.3, c.tolerance) << c.optimizer;
  EXPECT_NEAR(r.best.x[1], 0.6, c.tolerance) << c.optimizer;
}

TEST_P(EveryOptimizer, NeverReturnsAnInfeasiblePoint) {
  const Case c = GetParam();
  // Optimum (1.3, 0.6) outside the disc of radius 0.8: the constrained optimum
  // is 0.8·(1.3, 0.6)/|(1.3, 0.6)|.
  const Paraboloid problem(1.3, 0.6, true, 0.8);
  TuneOptions o;
  o.optimizer = c.optimizer;
  o.max_evals = c.budget;
  const TuneResult r = Tune(problem, o);
  ASSERT_TRUE(r.found_feasible) << c.optimizer;
  EXPECT_TRUE(r.best.feasible);
  EXPECT_GE(r.best.constraints[0], 0.0);
  const double norm = std::hypot(1.3, 0.6);
  // The optimum value is −(|(a, b)| − r)². The penalized optimizers meet a kink
  // at the boundary and stop nearby along it: each has its own point tolerance.
  EXPECT_NEAR(r.best.value, -(norm - 0.8) * (norm - 0.8), 2 * c.tolerance) << c.optimizer;
  EXPECT_LE(std::hypot(r.best.x[0] - 0.8 * 1.3 / norm, r.best.x[1] - 0.8 * 0.6 / norm), c.point_tolerance)
      << c.optimizer << " stopped at (" << r.best.x[0] << ", " << r.best.x[1] << ")";
}

INSTANTIATE_TEST_SUITE_P(Tuning, EveryOptimizer,
                         ::testing::Values(Case{"nlopt:LN_BOBYQA", 200, 1e-3, 1e-4},
                                           Case{"nlopt:LN_COBYLA", 300, 1e-3, 5e-5},
                                           Case{"nlopt:LN_NELDERMEAD", 300, 1e-2, 1e-2},
                                           Case{"nlopt:LN_SBPLX", 300, 1e-2, 1e-2},
                                           Case{"nlopt:GN_DIRECT_L", 600, 2e-2, 0.08},
                                           Case{"nlopt:GN_CRS2_LM", 800, 2e-2, 2e-3},
                                           Case{"nlopt:GN_ISRES", 3000, 3e-2, 0.1},
                                           Case{"nlopt:GN_MLSL_LDS", 800, 1e-2, 0.05},
                                           Case{"ipopt", 300, 1e-3, 5e-3}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = info.param.optimizer;
                           for (char& ch : name)
                             if (ch == ':') ch = '_';
                           return name;
                         });

// From outside the disc (x = (1.8, 1.8)): phase 1 finds a feasible point, phase 2 the optimum.
TEST(Tune, InfeasibleStartFindsTheFeasibleOptimum) {
  const Paraboloid problem(1.3, 0.6, true, 0.8, {0.9, 0.9});
  for (const char* optimizer : {"nlopt:LN_BOBYQA", "nlopt:LN_NELDERMEAD", "nlopt:LN_SBPLX", "nlopt:LN_COBYLA"}) {
    TuneOptions o;
    o.optimizer = optimizer;
    o.max_evals = 300;
    const TuneResult r = Tune(problem, o);
    EXPECT_FALSE(r.initial.feasible);
    ASSERT_TRUE(r.found_feasible) << optimizer;
    const double norm = std::hypot(1.3, 0.6);
    EXPECT_NEAR(r.best.value, -(norm - 0.8) * (norm - 0.8), 1e-2) << optimizer;
  }
}

TEST(Tune, ResumeEndsWhereAnUninterruptedRunEnds) {
  const Paraboloid problem(1.3, 0.6, true, 0.8);
  TuneOptions full;
  full.optimizer = "nlopt:LN_COBYLA";
  full.max_evals = 40;
  std::vector<Evaluation> all;
  full.on_evaluation = [&](const HistoryEntry& h, bool) { all.push_back(h.evaluation); };
  const TuneResult uninterrupted = Tune(problem, full);

  TuneOptions first = full;
  first.max_evals = 15;
  std::vector<Evaluation> partial;
  first.on_evaluation = [&](const HistoryEntry& h, bool) { partial.push_back(h.evaluation); };
  (void)Tune(problem, first);
  ASSERT_EQ(partial.size(), 15u);

  TuneOptions resumed = full;
  resumed.replay = partial;
  std::vector<Evaluation> again;
  int replayed = 0;
  resumed.on_evaluation = [&](const HistoryEntry& h, bool r) {
    again.push_back(h.evaluation);
    replayed += r;
  };
  const int calls_before = problem.calls;
  const TuneResult r = Tune(problem, resumed);
  EXPECT_EQ(replayed, 15);
  EXPECT_EQ(r.replayed, 15);
  ASSERT_EQ(again.size(), all.size());
  for (std::size_t k = 0; k < all.size(); ++k) EXPECT_EQ(again[k].x, all[k].x) << "evaluation " << k + 1;
  EXPECT_EQ(r.best.x, uninterrupted.best.x);
  EXPECT_EQ(r.outcome.termination, uninterrupted.outcome.termination);
  // Only the evaluations after the replayed ones were computed (plus the final re-evaluations).
  EXPECT_LE(problem.calls - calls_before, static_cast<int>(all.size()) - 15 + 2);
}

TEST(Tune, StopFlagKeepsTheBestSoFar) {
  const Paraboloid problem(1.3, 0.6, false);
  std::atomic<bool> stop{false};
  TuneOptions o;
  o.max_evals = 100;
  o.stop = &stop;
  o.on_evaluation = [&](const HistoryEntry& h, bool) {
    if (h.index == 7) stop.store(true);
  };
  const TuneResult r = Tune(problem, o);
  EXPECT_EQ(r.outcome.termination, core::Termination::kInterrupted);
  EXPECT_EQ(r.evaluations, 7);
  EXPECT_TRUE(r.found_feasible);
}

// A distributed run: an interrupt seen by one process stops every process at
// the same evaluation (else the others would wait for it in the next study).
TEST(Tune, AStopOnOneProcessStopsEveryProcessAtTheSameEvaluation) {
  std::vector<TuneResult> results(2);
  test::RunRanks(2, [&](test::FakeCommunicator& comm) {
    const Paraboloid problem(1.3, 0.6, false);
    std::atomic<bool> stop{false};
    TuneOptions o;
    o.max_evals = 100;
    o.stop = &stop;
    o.communicator = &comm;
    o.on_evaluation = [&](const HistoryEntry& h, bool) {
      if (comm.rank() == 1 && h.index == 7) stop.store(true);
    };
    results[comm.rank()] = Tune(problem, o);
  });
  for (const TuneResult& r : results) {
    EXPECT_EQ(r.outcome.termination, core::Termination::kInterrupted);
    EXPECT_EQ(r.evaluations, 7);
  }
}

TEST(Tune, MultistartSharesTheBudget) {
  const Paraboloid problem(1.3, 0.6, false);
  TuneOptions o;
  o.max_evals = 90;
  o.starts = 3;
  const TuneResult r = Tune(problem, o);
  EXPECT_LE(r.evaluations, 90);
  EXPECT_NEAR(r.best.x[0], 1.3, 1e-3);
}

TEST(Tune, RefusesBadOptions) {
  const Paraboloid problem(1.3, 0.6, false);
  TuneOptions o;
  o.optimizer = "nlopt:LN_PRAXIS";
  EXPECT_THROW((void)Tune(problem, o), std::invalid_argument);
  o.optimizer = "nlopt:LN_BOBYQA";
  o.max_evals = 0;
  EXPECT_THROW((void)Tune(problem, o), std::invalid_argument);
  o.max_evals = 10;
  o.starts = 0;
  EXPECT_THROW((void)Tune(problem, o), std::invalid_argument);
  o.starts = 1;
  o.max_seconds = -1.0;
  EXPECT_THROW((void)Tune(problem, o), std::invalid_argument);
}

}  // namespace
}  // namespace mjls::tuning
