// The SRPAR tuning problem (tuning/evaluator.h): objectives against direct
// computations, the performance floor, the uncertainty scale, bad input.

#include "mjls/tuning/evaluator.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "mjls/core/stability.h"
#include "mjls/hri/design.h"
#include "mjls/hri/robustness.h"
#include "mjls/tuning/tune.h"
#include "fake_communicator.h"
#include "srpar_fixtures.h"
#include "test_utils.h"

namespace mjls::tuning {
namespace {

// The default scenario's design with a small study: 3 plants, 3 × 3 grid.
hri::Scenario SmallScenario() {
  hri::Scenario sc = test::PaperScenario();
  sc.robustness.plants_per_mode = 3;
  sc.robustness.grid[0] = sc.robustness.grid[1] = 3;
  sc.robustness.seed = 11;
  return sc;
}

TuningProblem Problem(Objective objective, core::DesignMethod controller = core::DesignMethod::kLqr) {
  TuningProblem p;
  p.scenario = SmallScenario();
  p.controller = controller;
  p.objective = objective;
  p.plants = 3;
  p.threads = 1;
  for (Parameter q : DefaultParameters(controller, objective)) p.parameters.push_back(DefaultRange(p.scenario, q));
  return p;
}

// r_σ(𝒯) of every test, computed without the study's kernel: the perturbed
// humans, the plant, the impedance closed loop and core::MeanSquareRadius.
std::vector<std::vector<double>> DirectRadii(const hri::Scenario& sc, const std::vector<Eigen::MatrixXd>& K, int plants) {
  const std::vector<double> Kv = hri::Linspace(sc.robustness.K_v[0], sc.robustness.K_v[1], sc.robustness.grid[0]);
  const std::vector<double> Bv = hri::Linspace(sc.robustness.B_v[0], sc.robustness.B_v[1], sc.robustness.grid[1]);
  const core::MarkovChain chain(sc.transition);
  std::vector<std::vector<double>> radii(Kv.size() * Bv.size());
  for (int p = 0; p < plants; ++p) {
    const auto humans = hri::PerturbedPlant(sc.human_modes, sc.robustness.relative_std, sc.robustness.seed, p);
    for (std::size_t a = 0; a < Kv.size(); ++a)
      for (std::size_t b = 0; b < Bv.size(); ++b) {
        std::vector<Eigen::MatrixXd> A;
        for (std::size_t i = 0; i < humans.size(); ++i)
          A.push_back(hri::ImpedanceClosedLoop(hri::BuildSrparDiscrete(sc.robot, humans[i], sc.sample_time), K[i],
                                               {Kv[a], Bv[b], sc.impedance.epsilon, sc.impedance.reference},
                                               sc.robot.jacobian));
        radii[a * Bv.size() + b].push_back(core::MeanSquareRadius(chain, A));
      }
  }
  return radii;
}

// A weight the search moves is one value in every mode: Set sets every mode, Get refuses per-mode values.
TEST(Parameters, WeightsMoveInEveryModeAndRefusePerModeValues) {
  hri::Scenario sc = SmallScenario();
  sc.lqr.Q_diag = {sc.lqr.Q_diag[0], sc.lqr.Q_diag[0]};
  sc.lqr.R = {0.5, 0.5};
  Set(Parameter::kQ2, 7.0, &sc);
  Set(Parameter::kR, 3.0, &sc);
  EXPECT_EQ(sc.lqr.ModeQDiag(0)(1), 7.0);
  EXPECT_EQ(sc.lqr.ModeQDiag(1)(1), 7.0);
  EXPECT_EQ(Get(sc, Parameter::kQ2), 7.0);
  EXPECT_EQ(sc.lqr.ModeR(1), 3.0);
  sc.lqr.Q_diag[1](3) = 1e5;
  EXPECT_EQ(Get(sc, Parameter::kQ1), sc.lqr.Q_diag[0](0));  // Q1 is still shared
  try {
    (void)Get(sc, Parameter::kQ4);
    ADD_FAILURE() << "per-mode Q4 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("Q4: lqr.Q_diag[4] differs between modes", 0), 0u) << e.what();
  }
}

TEST(Evaluator, ObjectivesMatchADirectComputation) {
  for (Objective objective : {Objective::kStableFraction, Objective::kWorstRadius, Objective::kRobustRegion}) {
    const Evaluator ev(Problem(objective));
    const Evaluation e = ev.Evaluate(ev.StartPoint());
    ASSERT_TRUE(e.design_ok);
    const hri::Scenario sc = ev.ScenarioAt(ev.StartPoint());
    const auto radii = DirectRadii(sc, e.K, 3);
    const std::vector<double> Kv = hri::Linspace(0.0, 100.0, 3);
    int stable = 0, tests = 0, robust_points = 0;
    double worst = 0.0;
    for (std::size_t point = 0; point < radii.size(); ++point) {
      bool all = true;
      for (double r : radii[point]) {
        const bool s = r < 1.0 - core::kStabilityTolerance;
        stable += s;
        all = all && s;
        ++tests;
        if (Kv[point / 3] >= 10.0) worst = std::max(worst, r);
      }
      robust_points += all;
    }
    EXPECT_DOUBLE_EQ(e.mss_stable_fraction, static_cast<double>(stable) / tests);
    EXPECT_DOUBLE_EQ(e.robust_region, static_cast<double>(robust_points) / radii.size());
    // The fraction objectives run the verdict path: no radii.
    if (objective == Objective::kWorstRadius)
      EXPECT_NEAR(e.worst_radius, worst, 1e-9 * worst);
    else
      EXPECT_TRUE(std::isnan(e.worst_radius)) << ToString(objective);
    const double expected = objective == Objective::kStableFraction ? e.mss_stable_fraction
                            : objective == Objective::kRobustRegion ? e.robust_region
                                                                    : e.worst_radius;
    EXPECT_EQ(e.value, expected) << ToString(objective);
  }
}

TEST(Evaluator, SmoothWorstRadiusIsBelowTheMaxAndClose) {
  const Evaluator ev(Problem(Objective::kWorstRadius));
  const Evaluation e = ev.Evaluate(ev.StartPoint());
  EXPECT_LE(e.smooth_value, e.worst_radius);
  // m + τ log(mean exp((r − m)/τ)) ≥ m + τ log(1/N), N = 3 plants × 2 K_v columns × 3 B_v.
  EXPECT_GE(e.smooth_value, e.worst_radius + 2e-3 * std::log(1.0 / 18.0) - 1e-12);
}

TEST(Evaluator, ImpedanceMarginIsOneMinusTheWorstRadiusAtThePoint) {
  const Evaluator ev(Problem(Objective::kImpedanceMargin));
  const std::vector<double> x = {30.0, 4.0};  // K_v, B_v
  const Evaluation e = ev.Evaluate(x);
  hri::Scenario sc = ev.ScenarioAt(x);
  sc.robustness.K_v[0] = sc.robustness.K_v[1] = 30.0;
  sc.robustness.B_v[0] = sc.robustness.B_v[1] = 4.0;
  sc.robustness.grid[0] = sc.robustness.grid[1] = 1;
  const auto radii = DirectRadii(sc, e.K, 3);
  double worst = 0.0;
  for (double r : radii[0]) worst = std::max(worst, r);
  EXPECT_NEAR(e.value, 1.0 - worst, 1e-9);
}

TEST(Evaluator, TheStartIsTheReferenceDesignOnTheFloor) {
  const Evaluator ev(Problem(Objective::kStableFraction));
  const Evaluation e = ev.Evaluate(ev.StartPoint());
  ASSERT_EQ(e.bandwidth_ratio.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(e.bandwidth_ratio[i], 1.0);
    EXPECT_TRUE(e.loops[i].dc_tracking);
    EXPECT_NEAR(e.constraints[i], 1.0 - 0.8 - 0.005, 1e-12);  // ratio − (floor + margin)
  }
  EXPECT_TRUE(e.feasible);
  // More weight on Ḟ_s (Q1 × 100) damps the force loop: below the floor, infeasible.
  std::vector<double> x = ev.StartPoint();
  x[0] *= 100.0;
  const Evaluation soft = ev.Evaluate(x);
  EXPECT_LT(soft.bandwidth_ratio[0], 0.8);
  EXPECT_FALSE(soft.feasible);
  EXPECT_GT(soft.violation, 0.0);
}

// The −3 dB force bandwidth of F_s/r for the loop x⁺ = (F + BK)x + B_r r, computed here
// without hri's resolvent solve: |G(e^{jωT})| from the eigen-decomposition
// G(z) = Σ_k (C v_k)(w_k B_r)/(z − λ_k) (C = [0 1 0 0], w_k the rows of V⁻¹), a scan of
// 20 000 log-spaced frequencies from 0.01 Hz to Nyquist, then bisection to 1e-12 relative.
double IndependentF3db(const hri::SrparDiscrete& plant, const Eigen::MatrixXd& K, double Ts) {
  const Eigen::MatrixXd A = plant.F + plant.B * K;
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(A);
  const Eigen::MatrixXcd V = eig.eigenvectors();
  const Eigen::VectorXcd lambda = eig.eigenvalues();
  const Eigen::VectorXcd right = V.row(1).transpose();                     // C v_k
  const Eigen::VectorXcd left = V.inverse() * plant.B_r.col(0).cast<std::complex<double>>();  // w_k B_r
  auto gain = [&](double f) {
    const std::complex<double> z = std::polar(1.0, 2.0 * M_PI * f * Ts);
    std::complex<double> g = 0.0;
    for (Eigen::Index k = 0; k < lambda.size(); ++k) g += right(k) * left(k) / (z - lambda(k));
    return std::abs(g);
  };
  const double level = gain(0.01) / std::sqrt(2.0), nyquist = 0.5 / Ts;
  const int n = 20000;
  double lo = 0.01;
  for (int k = 1; k < n; ++k) {
    const double f = 0.01 * std::pow(nyquist / 0.01, static_cast<double>(k) / (n - 1));
    if (gain(f) < level) {
      double hi = f;
      while (hi - lo > 1e-12 * hi) {
        const double mid = std::sqrt(lo * hi);
        (gain(mid) < level ? hi : lo) = mid;
      }
      return 0.5 * (lo + hi);
    }
    lo = f;
  }
  return nyquist;
}

// The bandwidth ratio at the start is 1 by construction (the start is the
// reference); at other points it is checked against IndependentF3db: the
// reference's bandwidths, and the ratio where Q1 × 100 (below the floor) and
// Q1 / 10 (above it) move it. Tolerance 1e-8 relative: hri bisects to 1e-9 in
// frequency, here to 1e-12.
TEST(Evaluator, BandwidthRatiosMatchAnIndependentResponse) {
  const Evaluator ev(Problem(Objective::kStableFraction));
  const hri::Scenario sc = ev.ScenarioAt(ev.StartPoint());
  const Evaluation start = ev.Evaluate(ev.StartPoint());
  ASSERT_TRUE(start.design_ok);
  std::vector<double> reference;
  for (int i = 0; i < 2; ++i) {
    const hri::SrparDiscrete plant = hri::BuildSrparDiscrete(sc.robot, sc.human_modes[i], sc.sample_time);
    reference.push_back(IndependentF3db(plant, start.K[i], sc.sample_time));
    EXPECT_NEAR(ev.reference_f3db()[i], reference[i], 1e-8 * reference[i]) << "mode " << i + 1;
  }
  for (const double factor : {100.0, 0.1}) {
    std::vector<double> x = ev.StartPoint();
    x[0] *= factor;
    const Evaluation e = ev.Evaluate(x);
    ASSERT_TRUE(e.design_ok);
    const hri::Scenario at = ev.ScenarioAt(x);
    for (int i = 0; i < 2; ++i) {
      const hri::SrparDiscrete plant = hri::BuildSrparDiscrete(at.robot, at.human_modes[i], at.sample_time);
      const double expected = IndependentF3db(plant, e.K[i], at.sample_time) / reference[i];
      EXPECT_NEAR(e.bandwidth_ratio[i], expected, 1e-8 * expected) << "Q1 x " << factor << ", mode " << i + 1;
      EXPECT_GT(std::abs(expected - 1.0), 0.01) << "Q1 x " << factor << " does not move the bandwidth";
    }
  }
}

TEST(Evaluator, UncertaintyScaleZeroIsLqr) {
  TuningProblem p = Problem(Objective::kStableFraction, core::DesignMethod::kRobust);
  p.scenario.rr.mu = std::numeric_limits<double>::infinity();  // exact limit: W = 0
  p.parameters = {DefaultRange(p.scenario, Parameter::kR)};
  p.scenario.rr.uncertainty_scale = 0.0;
  const Evaluator rr(p);
  const Evaluation e_rr = rr.Evaluate(rr.StartPoint());
  const Evaluator lqr(Problem(Objective::kStableFraction));
  const Evaluation e_lqr = lqr.Evaluate(lqr.StartPoint());
  ASSERT_TRUE(e_rr.design_ok);
  for (int i = 0; i < 2; ++i)
    EXPECT_TRUE(test::CompareMatrices(e_rr.K[i], e_lqr.K[i], 1e-6, test::Tolerance::kRelative)) << "mode " << i + 1;
  EXPECT_EQ(e_rr.mss_stable_fraction, e_lqr.mss_stable_fraction);
}

// Each evaluation's study split over 2 or 3 processes gives every process the
// one-process evaluation (the smooth surrogate uses the gathered radii).
TEST(Evaluator, DistributedEvaluationIsTheOneProcessEvaluation) {
  for (Objective objective : {Objective::kWorstRadius, Objective::kStableFraction}) {
    TuningProblem p = Problem(objective);
    p.plants = 5;
    const Evaluator one(p);
    const std::vector<double> x = one.StartPoint();
    const Evaluation e = one.Evaluate(x);
    for (int size : {2, 3}) {
      std::vector<Evaluation> results(static_cast<std::size_t>(size));
      std::vector<int> collectives(static_cast<std::size_t>(size));
      test::RunRanks(size, [&](test::FakeCommunicator& comm) {
        TuningProblem q = p;
        q.communicator = &comm;
        results[comm.rank()] = Evaluator(q).Evaluate(x);
        collectives[comm.rank()] = comm.collectives();
      });
      for (int c : collectives) EXPECT_GT(c, 0) << "the study was not split";
      for (const Evaluation& d : results) {
        EXPECT_EQ(d.value, e.value) << ToString(objective) << ", " << size << " processes";
        EXPECT_EQ(d.smooth_value, e.smooth_value);
        EXPECT_EQ(d.mss_stable_fraction, e.mss_stable_fraction);
        EXPECT_TRUE(d.worst_radius == e.worst_radius || (std::isnan(d.worst_radius) && std::isnan(e.worst_radius)));
        EXPECT_EQ(d.robust_region, e.robust_region);
        EXPECT_EQ(d.feasible, e.feasible);
      }
    }
  }
}

TEST(Evaluator, RefusesBadProblems) {
  TuningProblem p = Problem(Objective::kStableFraction);
  p.parameters[0].lower = p.parameters[0].upper;
  EXPECT_THROW(Evaluator{p}, std::invalid_argument);
  p = Problem(Objective::kStableFraction);
  p.parameters[1].lower = 10.0 * p.parameters[1].upper;
  EXPECT_THROW(Evaluator{p}, std::invalid_argument);
  p = Problem(Objective::kStableFraction);
  p.parameters.push_back(p.parameters[0]);  // twice
  EXPECT_THROW(Evaluator{p}, std::invalid_argument);
  p = Problem(Objective::kStableFraction);
  p.parameters.push_back(DefaultRange(p.scenario, Parameter::kMu));  // an RR parameter for LQR
  EXPECT_THROW(Evaluator{p}, std::invalid_argument);
  p = Problem(Objective::kStableFraction);
  p.parameters.clear();
  EXPECT_THROW(Evaluator{p}, std::invalid_argument);
  p = Problem(Objective::kWorstRadius);
  p.kv_min = 500.0;  // beyond the grid
  EXPECT_THROW(Evaluator{p}, std::invalid_argument);
  hri::Scenario sc = SmallScenario();
  sc.lqr.Q_diag[0](2) = 0.0;
  EXPECT_THROW(DefaultRange(sc, Parameter::kQ3), std::invalid_argument);  // no default bounds around 0
  Parameter q;
  EXPECT_FALSE(FromString("Q5", &q));
  EXPECT_TRUE(FromString("uncertainty_scale", &q));
  EXPECT_EQ(q, Parameter::kUncertaintyScale);
}

// The optimizer on the real problem: a few BOBYQA steps never return a design
// below the floor or outside the bounds, and the design returned is the best of
// the evaluations the run made, reproducible from its parameters. ("Best ≥
// initial" alone would hold by construction: the best starts as the start.)
// The worst radius (minimized) moves with every parameter, so the start is not the best.
TEST(Evaluator, TuningKeepsTheFloorAndReturnsTheBestEvaluation) {
  const Evaluator ev(Problem(Objective::kWorstRadius));
  TuneOptions o;
  o.max_evals = 15;
  double best_seen = std::numeric_limits<double>::infinity();
  int seen = 0;
  o.on_evaluation = [&](const HistoryEntry& h, bool) {
    ++seen;
    if (h.evaluation.feasible) best_seen = std::min(best_seen, h.evaluation.value);
  };
  const TuneResult r = Tune(ev, o);
  ASSERT_TRUE(r.found_feasible);
  EXPECT_EQ(seen, r.evaluations);
  EXPECT_TRUE(r.best.feasible);
  for (double ratio : r.best.bandwidth_ratio) EXPECT_GE(ratio, 0.8);
  EXPECT_EQ(r.best.value, best_seen);
  EXPECT_LT(r.best.value, r.initial.value);
  EXPECT_EQ(ev.Evaluate(r.best.x).value, r.best.value);
  for (std::size_t k = 0; k < r.best.x.size(); ++k) {
    EXPECT_GE(r.best.x[k], ev.problem().parameters[k].lower);
    EXPECT_LE(r.best.x[k], ev.problem().parameters[k].upper);
  }
}

}  // namespace
}  // namespace mjls::tuning
