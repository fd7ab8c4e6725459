// Tests of mjls/hri/robustness.h: the verdict path (--fractions-only) and
// the bounded worst radii give the radii path's verdicts and radii, to the bit.

#include "mjls/hri/robustness.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "mjls/core/second_moment.h"
#include "mjls/core/spectral_radius.h"
#include "mjls/hri/design.h"
#include "fake_communicator.h"
#include "robustness_fixtures.h"

namespace mjls::hri {
namespace {

using test::ExpectSameStudy;
using test::LqrGains;
using test::PaperHumans;
using test::PaperSizeRobot;
using test::PaperTransition;
using test::Problem;
using test::SameBits;
using test::SmallOptions;
// Every fraction and count of a verdict-path study equals the radii path's.
void ExpectSameVerdicts(const RobustnessResult& verdicts, const RobustnessResult& radii) {
  EXPECT_EQ(verdicts.per_mode_stable_fraction, radii.per_mode_stable_fraction);
  EXPECT_EQ(verdicts.mss_stable_fraction, radii.mss_stable_fraction);
  EXPECT_EQ(verdicts.per_mode_only, radii.per_mode_only);
  EXPECT_EQ(verdicts.mss_only, radii.mss_only);
  EXPECT_EQ(verdicts.plant_per_mode_stable_fraction, radii.plant_per_mode_stable_fraction);
  EXPECT_EQ(verdicts.plant_mss_stable_fraction, radii.plant_mss_stable_fraction);
  ASSERT_EQ(verdicts.grid.size(), radii.grid.size());
  for (std::size_t g = 0; g < radii.grid.size(); ++g) {
    EXPECT_EQ(verdicts.grid[g].per_mode_stable_fraction, radii.grid[g].per_mode_stable_fraction) << g;
    EXPECT_EQ(verdicts.grid[g].mss_stable_fraction, radii.grid[g].mss_stable_fraction) << g;
  }
}

// The eigenvalue-free verdict path gives the radii path's verdicts on every
// test of the SRPAR study (both criteria, per grid point), for LQR gains (a
// mix of stable and unstable loops) and for gains of a shorter horizon; the
// K_v = 0 column holds the structurally marginal loops (r = 1): the Jury test
// of each mode's characteristic polynomial (or else the Lyapunov certificate)
// proves their per-mode verdicts (r ≤ 1 + tol), whatever is left goes to the
// eigenvalues.
TEST(RobustnessStudy, VerdictPathEqualsRadiiPath) {
  for (int horizon : {2500, 300}) {
    RobustnessProblem problem = Problem();
    problem.K = LqrGains(PaperSizeRobot(), horizon);
    RobustnessOptions options = SmallOptions();
    options.plants = 40;
    options.grid_K = options.grid_B = 11;
    const RobustnessResult radii = RunRobustnessStudy(problem, options);
    options.verdicts_only = true;
    const RobustnessResult verdicts = RunRobustnessStudy(problem, options);
    EXPECT_FALSE(verdicts.radii);
    EXPECT_TRUE(verdicts.per_mode_radius.empty());
    EXPECT_TRUE(std::isnan(verdicts.worst_mss_radius));
    ExpectSameVerdicts(verdicts, radii);
    EXPECT_GT(radii.mss_stable_fraction, 0.05);
    EXPECT_LT(radii.mss_stable_fraction, 0.95);
    // Fewer fallbacks than the marginal K_v = 0 column has tests (each of them
    // fell back before the certificate's guard was its own rounding).
    EXPECT_LT(verdicts.fallbacks, options.plants * options.grid_B);
  }
}

// The scenario's RR-DMJLS gains: no integral action, so every closed-loop mode
// has a double eigenvalue at z = 1, next to an unstable mode (r_σ(𝒯) ≈ 1.18).
// I − 𝒯/ρ is then nearly singular at ρ = 1 − tol and the decision at ρ
// refuses; the instability proof at the second shift decides the loops
// instead. Verdicts equal the radii path's on every test; before that proof
// every verdict but a handful fell back to eigenvalues (241 637 of 242 000 in
// the default study).
TEST(RobustnessStudy, VerdictPathDecidesRrStudiesWithoutEigenvalues) {
  const Scenario sc = test::PaperScenario();
  const ScenarioDesign design = DesignControllers(sc);
  const RobustnessProblem problem = StudyProblem(sc, design.rr.K);
  for (bool minimal : {false, true}) {
    RobustnessOptions options = StudyOptions(sc, sc.impedance.reference, 1);
    options.plants = 30;
    options.grid_K = options.grid_B = 11;
    if (minimal) options = RobustnessOptions::MinimalImpedance(options);
    const RobustnessResult radii = RunRobustnessStudy(problem, options);
    options.verdicts_only = true;
    const RobustnessResult verdicts = RunRobustnessStudy(problem, options);
    ExpectSameVerdicts(verdicts, radii);
    EXPECT_GT(radii.worst_mss_radius, 1.1);  // the case this test is about
    // Two verdicts per test; the default study measured 15 % (35 785 of 242 000),
    // the per-mode verdicts whose only r ≥ 1 modes are the blocks at z = 1.
    EXPECT_LT(verdicts.fallbacks, verdicts.tests / 2) << (minimal ? "minimal" : "variable");
  }
}

// The verdict path's bounded worst MSS radius (worst_mss_radius_K_v_min) is the
// radii path's WorstMssRadius to the bit, for LQR gains (stable and unstable
// loops), the scenario's RR gains (a Jordan block at z = 1 next to an unstable
// mode) and a bound above the grid (−∞); any thread count; and only a few
// radii are computed.
TEST(RobustnessStudy, VerdictPathsBoundedWorstRadiusIsTheRadiiPaths) {
  const Scenario sc = test::PaperScenario();
  const std::vector<std::vector<Eigen::MatrixXd>> gains = {LqrGains(PaperSizeRobot()),
                                                           LqrGains(PaperSizeRobot(), 300), DesignControllers(sc).rr.K};
  for (std::size_t g = 0; g < gains.size(); ++g) {
    RobustnessProblem problem = Problem();
    problem.K = gains[g];
    RobustnessOptions options = SmallOptions();
    options.plants = 30;
    options.grid_K = options.grid_B = 11;
    options.B_v_max = 40.0;
    const RobustnessResult radii = RunRobustnessStudy(problem, options);
    options.verdicts_only = true;
    for (double kv_min : {0.0, 10.0, 55.0, 200.0}) {
      options.worst_mss_radius_K_v_min = kv_min;
      for (int threads : {1, 3}) {
        options.threads = threads;
        const RobustnessResult bounded = RunRobustnessStudy(problem, options);
        const std::string where = "gains " + std::to_string(g) + ", K_v >= " + std::to_string(kv_min) + ", " +
                                  std::to_string(threads) + " threads";
        ExpectSameVerdicts(bounded, radii);
        EXPECT_TRUE(SameBits(WorstMssRadius(bounded, kv_min), WorstMssRadius(radii, kv_min)))
            << where << ": " << WorstMssRadius(bounded, kv_min) << " vs " << WorstMssRadius(radii, kv_min);
        // Few radii (the split over threads starts each thread's bound afresh).
        EXPECT_LT(bounded.bounded_radii, bounded.tests / (threads == 1 ? 4 : 2)) << where;
      }
    }
    EXPECT_EQ(WorstMssRadius(radii, 200.0), -std::numeric_limits<double>::infinity());
    // Two processes: the bound and the count of radii reduced as well.
    options.worst_mss_radius_K_v_min = 10.0;
    std::vector<RobustnessResult> ranks(2);
    test::RunRanks(2, [&](test::FakeCommunicator& comm) {
      RobustnessOptions o = options;
      o.communicator = &comm;
      ranks[comm.rank()] = RunRobustnessStudy(problem, o);
    });
    for (const RobustnessResult& r : ranks) {
      EXPECT_TRUE(SameBits(WorstMssRadius(r, 10.0), WorstMssRadius(radii, 10.0))) << "gains " << g;
      EXPECT_EQ(r.bounded_radii, ranks[0].bounded_radii);  // summed over the ranks
      EXPECT_GT(r.bounded_radii, 0);
    }
  }
  // The margin itself: 30 plants perturbed by a millionth of the paper's
  // spreads at one grid point, so every radius lies within 1e-5 of the largest
  // and none can be proved below W·(1 − kRadiusBoundMargin): every radius is
  // computed, and the largest is not the first plant's. A bound without its
  // margin (r < W is provable at these gaps) or on the wrong side skips some.
  RobustnessOptions cluster = SmallOptions();
  cluster.plants = 30;
  cluster.grid_K = cluster.grid_B = 1;
  cluster.K_v_min = cluster.K_v_max = 100.0;
  cluster.B_v_min = cluster.B_v_max = 40.0;
  cluster.relative_std = {0.08e-6, 0.2e-6, 0.2e-6};
  const RobustnessResult radii = RunRobustnessStudy(Problem(), cluster);
  const auto [lo, hi] = std::minmax_element(radii.mss_radius.begin(), radii.mss_radius.end());
  ASSERT_LT(*hi - *lo, 1e-5 * *hi);
  ASSERT_GT(*hi, *lo);
  ASSERT_NE(hi, radii.mss_radius.begin());
  cluster.verdicts_only = true;
  cluster.worst_mss_radius_K_v_min = 0.0;
  const RobustnessResult bounded = RunRobustnessStudy(Problem(), cluster);
  EXPECT_EQ(bounded.bounded_radii, bounded.tests);
  EXPECT_TRUE(SameBits(WorstMssRadius(bounded, 0.0), *hi)) << WorstMssRadius(bounded, 0.0) << " vs " << *hi;
}

// Without kept radii the study computes r_σ(𝒯) only where it may raise the
// grid point's worst radius (StabilityKernel::MeanSquareVerdictAbove): every
// field, worst radii included, is the same bits as the study that computes
// and keeps every radius, for LQR gains (most tests skipped by the
// certificate below the worst) and the RR gains (Jordan blocks at z = 1,
// r_σ(𝒯) ≈ 1.18), minimal and variable impedance, one and two threads.
TEST(RobustnessStudy, WorstRadiiWithoutKeptRadiiAreTheSameBits) {
  const Scenario sc = test::PaperScenario();
  const ScenarioDesign design = DesignControllers(sc);
  for (const auto& [name, K] : {std::pair{"LQR", &design.lqr.K}, std::pair{"RR", &design.rr.K}}) {
    const RobustnessProblem problem = StudyProblem(sc, *K);
    for (bool minimal : {false, true}) {
      RobustnessOptions options = StudyOptions(sc, sc.impedance.reference, 1);
      options.plants = 25;
      options.grid_K = options.grid_B = 6;
      if (minimal) options = RobustnessOptions::MinimalImpedance(options);
      options.keep_radii = true;
      RobustnessResult kept = RunRobustnessStudy(problem, options);
      kept.per_mode_radius.clear();
      kept.mss_radius.clear();
      for (int threads : {1, 2}) {
        options.keep_radii = false;
        options.threads = threads;
        const RobustnessResult worst = RunRobustnessStudy(problem, options);
        ExpectSameStudy(worst, kept,
                        std::string(name) + (minimal ? " minimal, " : " variable, ") + std::to_string(threads) + " threads");
      }
    }
  }
}

// The radii path's eigen-solver gives EigenSolver's bits on SRPAR loops: the
// 20×20 operators r_σ(𝒯) and the 4×4 modes, LQR and RR gains (the RR modes'
// defective eigenvalue at z = 1 is where any change of arithmetic would show).
TEST(RobustnessStudy, SpectralRadiusSolverGivesEigenSolversBitsOnSrparLoops) {
  const Scenario sc = test::PaperScenario();
  const ScenarioDesign design = DesignControllers(sc);
  using Mat20 = Eigen::Matrix<double, 20, 20>;
  core::SpectralRadiusSolver<20> operator_solver;
  core::SpectralRadiusSolver<4> mode_solver;
  int compared = 0;
  for (const auto& K : {design.lqr.K, design.rr.K}) {
    const RobustnessProblem problem = StudyProblem(sc, K);
    const RobustnessOptions options = StudyOptions(sc, sc.impedance.reference, 1);
    const std::vector<double> Kv = Linspace(options.K_v_min, options.K_v_max, 8);
    const std::vector<double> Bv = Linspace(options.B_v_min, options.B_v_max, 8);
    for (int p = 0; p < 25; ++p) {
      const auto humans = PerturbedPlant(problem.nominal, options.relative_std, options.seed, p);
      for (double kv : Kv) {
        for (double bv : Bv) {
          std::vector<Eigen::Matrix4d> A;
          for (int i = 0; i < 2; ++i)
            A.push_back(ImpedanceClosedLoop(BuildSrparDiscrete(problem.robot, humans[i], problem.sample_time),
                                            problem.K[i], {kv, bv, options.epsilon, options.reference},
                                            problem.robot.jacobian));
          Mat20 T;
          core::SymmetricSecondMomentOperator(problem.transition, A, &T);
          const double expected = Eigen::EigenSolver<Mat20>(T, false).eigenvalues().cwiseAbs().maxCoeff();
          ASSERT_TRUE(SameBits(operator_solver.Compute(T), expected)) << "plant " << p << ", K_v " << kv << ", B_v " << bv;
          for (const Eigen::Matrix4d& a : A) {
            const double mode = Eigen::EigenSolver<Eigen::Matrix4d>(a, false).eigenvalues().cwiseAbs().maxCoeff();
            ASSERT_TRUE(SameBits(mode_solver.Compute(a), mode)) << "plant " << p;
          }
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 2 * 25 * 64);
}

}  // namespace
}  // namespace mjls::hri
