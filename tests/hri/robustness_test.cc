// Tests of mjls/hri/robustness.h (and the SRPAR model it evaluates).

#include "mjls/hri/robustness.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "mjls/core/riccati.h"
#include "mjls/core/second_moment.h"
#include "mjls/core/spectral_radius.h"
#include "mjls/hri/srpar.h"
#include "mjls/core/stability.h"
#include "mjls/hri/design.h"
#include "fake_communicator.h"
#include "srpar_fixtures.h"
#include "test_utils.h"

namespace mjls::hri {
namespace {

using test::CompareMatrices;

constexpr double kExact = 1e-12;

// Round numbers so that the model entries can be derived by hand.
RobotParameters HandRobot() {
  RobotParameters r;
  r.K_s = 1000.0;
  r.jacobian = 0.5;
  r.J_plat = 0.2;
  r.C_plat = 1.0;
  r.J_m = 0.001;
  r.C_m = 0.01;
  r.J_p = 0.001;
  r.C_p = 0.01;
  r.N_p = 2.0;
  r.rho = 10.0;
  return r;
}

using test::PaperHumans;
using test::PaperTransition;
RobotParameters PaperSizeRobot() { return test::EstimatedRobot(); }

std::vector<Eigen::MatrixXd> LqrGains(const RobotParameters& robot, int horizon = 2500) {
  const core::MarkovChain chain(PaperTransition());
  const core::JumpLinearSystem sys = BuildSrparJumpSystem(robot, PaperHumans(), chain, 0.002);
  const Eigen::MatrixXd Q = Eigen::Vector4d(1.0, 250.0, 1.0, 1e7).asDiagonal();
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 0.5);
  const core::QuadraticWeights w({Q, Q}, {R, R});
  core::RecursionOptions o;
  o.tolerance = 0.0;
  o.max_iterations = horizon;
  return core::SolveLqrRecursion(sys, w, core::ScaledIdentityTerminal(sys, 1e10), o).K;
}

// Hand derivation (DESIGN.md, eq. 20) with the HandRobot and J_h = 0.3,
// C_h = 1, K_h = 50: J_l = 0.5, C_l = 2, K_l = 50, M_meq = 10²(0.001 + 4·0.001)
// = 0.5, B_meq = 10²(0.01 + 4·0.01) = 5, ρN_p = 20, K_s𝒥 = 500.
//   A(0,0) = −C_l/J_l = −4
//   A(0,1) = −K_s/M − (K_l + K_s𝒥²)/J_l = −2000 − 300/0.5 = −2600
//   A(2,0) = −1/(K_s𝒥) = −0.002
//   B(0)   = K_s/(ρN_p)(C_l/J_l − B_meq/M) + ρN_p K_s C_m/M = 50(4 − 10) + 400 = 100
//   B(2)   = 1/(ρN_p𝒥) = 0.1;  B_τh(0) = K_s𝒥/J_l = 1000.
TEST(SrparModel, ContinuousMatricesMatchHandDerivation) {
  const SrparContinuous c = BuildSrparContinuous(HandRobot(), {0.3, 1.0, 50.0});
  Eigen::MatrixXd A(3, 3), B(3, 1), Bh(3, 1), C2(2, 3), D2(2, 1);
  A << -4.0, -2600.0, 0.0, 1.0, 0.0, 0.0, -0.002, 0.0, 0.0;
  B << 100.0, 0.0, 0.1;
  Bh << 1000.0, 0.0, 0.0;
  C2 << -0.002, 0.0, 0.0, 0.0, 0.0, 1.0;
  D2 << 0.1, 0.0;
  EXPECT_TRUE(CompareMatrices(c.A, A, kExact, test::Tolerance::kRelative));
  EXPECT_TRUE(CompareMatrices(c.B, B, kExact, test::Tolerance::kRelative));
  EXPECT_TRUE(CompareMatrices(c.B_tau_h, Bh, kExact, test::Tolerance::kRelative));
  EXPECT_TRUE(CompareMatrices(c.C2, C2, kExact, test::Tolerance::kRelative));
  EXPECT_TRUE(CompareMatrices(c.D2, D2, kExact, test::Tolerance::kRelative));
}

// Eq. (22): the integrator row [0 −T_s 0 1], B_r = [0 0 0 T_s]ᵀ, and for a
// tiny T_s the ZOH block is I + A T_s to first order.
TEST(SrparModel, DiscreteAugmentationMatchesEq22) {
  const double Ts = 1e-7;
  const SrparDiscrete d = BuildSrparDiscrete(HandRobot(), {0.3, 1.0, 50.0}, Ts);
  const SrparContinuous c = BuildSrparContinuous(HandRobot(), {0.3, 1.0, 50.0});
  Eigen::RowVectorXd integrator(4);
  integrator << 0.0, -Ts, 0.0, 1.0;
  EXPECT_TRUE(CompareMatrices(d.F.row(3), integrator, kExact));
  EXPECT_TRUE(CompareMatrices(d.F.topRightCorner(3, 1), Eigen::MatrixXd::Zero(3, 1), kExact));
  Eigen::MatrixXd Br = Eigen::MatrixXd::Zero(4, 1);
  Br(3, 0) = Ts;
  EXPECT_TRUE(CompareMatrices(d.B_r, Br, kExact));
  const Eigen::MatrixXd first_order = Eigen::MatrixXd::Identity(3, 3) + c.A * Ts;
  EXPECT_TRUE(CompareMatrices(d.F.topLeftCorner(3, 3), first_order, 1e-8));
  EXPECT_TRUE(CompareMatrices(d.B.topRows(3), c.B * Ts, 1e-9));
  EXPECT_EQ(d.B(3, 0), 0.0);
}

// DESIGN.md: φ_l and the integrator both sit at z = 1 with one input, so one
// mode at z = 1 is uncontrollable; without impedance (K_v = B_v = 0) every
// gain leaves r_σ = 1, and K_v > 0 moves it.
TEST(SrparModel, StructurallyMarginalModeDetectedAtZeroImpedance) {
  const core::MarkovChain chain(PaperTransition());
  const core::JumpLinearSystem sys = BuildSrparJumpSystem(PaperSizeRobot(), PaperHumans(), chain, 0.002);
  const std::vector<core::UncontrollableMode> found = core::FindUncontrollableModes(sys);
  std::set<int> modes;
  for (const auto& u : found) {
    EXPECT_NEAR(u.eigenvalue.real(), 1.0, 1e-9);
    EXPECT_NEAR(u.eigenvalue.imag(), 0.0, 1e-12);
    modes.insert(u.mode);
  }
  EXPECT_EQ(modes, (std::set<int>{0, 1}));

  const std::vector<Eigen::MatrixXd> K = LqrGains(PaperSizeRobot());
  const std::vector<HumanParameters> humans = PaperHumans();
  for (int i = 0; i < 2; ++i) {
    const SrparDiscrete plant = BuildSrparDiscrete(PaperSizeRobot(), humans[i], 0.002);
    const Eigen::MatrixXd A0 = ImpedanceClosedLoop(plant, K[i], {0.0, 0.0, 0.03, ReferenceConversion::kForce}, 0.1);
    EXPECT_NEAR(core::SpectralRadius(A0), 1.0, 1e-9) << "mode " << i + 1;
    // Any other gain too: the mode is structural.
    const Eigen::MatrixXd A1 = ImpedanceClosedLoop(plant, 0.5 * K[i], {0.0, 0.0, 0.0, ReferenceConversion::kForce}, 0.1);
    EXPECT_GE(core::SpectralRadius(A1), 1.0 - 1e-9);
    // The impedance loop feeds φ_l back and moves it inside the circle.
    const Eigen::MatrixXd A2 = ImpedanceClosedLoop(plant, K[i], {50.0, 1.0, 0.03, ReferenceConversion::kForce}, 0.1);
    EXPECT_LT(core::SpectralRadius(A2), 1.0 - 1e-6) << "mode " << i + 1;
  }
}

TEST(Linspace, InclusiveEndsAndSinglePoint) {
  const std::vector<double> v = Linspace(0.0, 100.0, 11);
  ASSERT_EQ(v.size(), 11u);
  EXPECT_EQ(v.front(), 0.0);
  EXPECT_EQ(v.back(), 100.0);
  EXPECT_DOUBLE_EQ(v[3], 30.0);
  EXPECT_EQ(Linspace(2.5, 7.0, 1), std::vector<double>{2.5});
  EXPECT_THROW(Linspace(0.0, 1.0, 0), std::invalid_argument);
}

RobustnessProblem Problem() {
  return {PaperSizeRobot(), PaperHumans(), PaperTransition(), 0.002, LqrGains(PaperSizeRobot())};
}

RobustnessOptions SmallOptions() {
  RobustnessOptions o;
  o.plants = 12;
  o.grid_K = 3;
  o.grid_B = 4;
  o.seed = 42;
  return o;
}

// A direct loop with the public building blocks: perturb, discretize, close the
// loop; per-mode radii by core::Assess, and r_σ(𝒯) from the full s·n² operator
// (core::SecondMomentOperator, Kronecker products) — not the symmetric-subspace
// construction the study's kernel shares with core::MeanSquareRadius.
TEST(RobustnessStudy, FractionsMatchDirectLoop) {
  const RobustnessProblem problem = Problem();
  const RobustnessOptions options = SmallOptions();
  const RobustnessResult result = RunRobustnessStudy(problem, options);
  const core::MarkovChain chain(problem.transition);
  const std::vector<double> Kv = Linspace(options.K_v_min, options.K_v_max, options.grid_K);
  const std::vector<double> Bv = Linspace(options.B_v_min, options.B_v_max, options.grid_B);
  int stable_pm = 0, stable_ms = 0, tests = 0;
  double worst_pm = 0.0;
  ASSERT_EQ(result.plant_per_mode_stable_fraction.size(), static_cast<std::size_t>(options.plants));
  ASSERT_EQ(result.plant_mss_stable_fraction.size(), static_cast<std::size_t>(options.plants));
  for (int p = 0; p < options.plants; ++p) {
    const int plant_pm = stable_pm, plant_ms = stable_ms;  // counts before this plant
    const auto humans = PerturbedPlant(problem.nominal, options.relative_std, options.seed, p);
    for (int iK = 0; iK < options.grid_K; ++iK) {
      for (int iB = 0; iB < options.grid_B; ++iB) {
        std::vector<Eigen::MatrixXd> A;
        for (int i = 0; i < 2; ++i)
          A.push_back(ImpedanceClosedLoop(BuildSrparDiscrete(problem.robot, humans[i], problem.sample_time),
                                          problem.K[i], {Kv[iK], Bv[iB], options.epsilon, options.reference},
                                          problem.robot.jacobian));
        const core::StabilityVerdict pm = core::Assess(chain, A, core::StabilityCriterion::kPerMode, options.tolerance);
        const double full = Eigen::EigenSolver<Eigen::MatrixXd>(core::SecondMomentOperator(chain, A), false)
                                .eigenvalues()
                                .cwiseAbs()
                                .maxCoeff();
        const core::StabilityVerdict ms = core::Assess(full, core::StabilityCriterion::kMeanSquare, options.tolerance);
        stable_pm += pm.stable;
        stable_ms += ms.stable;
        worst_pm = std::max(worst_pm, pm.radius);
        const long long t = static_cast<long long>(p) * 12 + iK * 4 + iB;
        EXPECT_NEAR(result.per_mode_radius[t], pm.radius, 1e-9 * pm.radius);
        EXPECT_NEAR(result.mss_radius[t], ms.radius, 1e-9 * ms.radius);
        ++tests;
      }
    }
    // Plant p's own fractions over its 12 grid points.
    EXPECT_DOUBLE_EQ(result.plant_per_mode_stable_fraction[p], (stable_pm - plant_pm) / 12.0) << "plant " << p;
    EXPECT_DOUBLE_EQ(result.plant_mss_stable_fraction[p], (stable_ms - plant_ms) / 12.0) << "plant " << p;
  }
  ASSERT_EQ(result.tests, tests);
  EXPECT_DOUBLE_EQ(result.per_mode_stable_fraction, static_cast<double>(stable_pm) / tests);
  EXPECT_DOUBLE_EQ(result.mss_stable_fraction, static_cast<double>(stable_ms) / tests);
  EXPECT_NEAR(result.worst_per_mode_radius, worst_pm, 1e-9 * worst_pm);
  // The grid spans stable and unstable loops (B_v up to 20 destabilizes).
  EXPECT_GT(stable_pm, 0);
  EXPECT_LT(stable_pm, tests);
}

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

TEST(RobustnessStudy, BitIdenticalForAnyThreadCountAndReproducibleForASeed) {
  const RobustnessProblem problem = Problem();
  RobustnessOptions options = SmallOptions();
  options.threads = 1;
  const RobustnessResult one = RunRobustnessStudy(problem, options);
  for (int threads : {2, 3, 5}) {
    options.threads = threads;
    const RobustnessResult many = RunRobustnessStudy(problem, options);
    EXPECT_EQ(many.per_mode_radius, one.per_mode_radius) << threads << " threads";
    EXPECT_EQ(many.mss_radius, one.mss_radius) << threads << " threads";
    EXPECT_EQ(many.per_mode_stable_fraction, one.per_mode_stable_fraction);
    EXPECT_EQ(many.mss_stable_fraction, one.mss_stable_fraction);
  }
  options.threads = 1;
  const RobustnessResult again = RunRobustnessStudy(problem, options);
  EXPECT_EQ(again.per_mode_radius, one.per_mode_radius);
  options.seed = 43;
  const RobustnessResult other = RunRobustnessStudy(problem, options);
  EXPECT_NE(other.per_mode_radius, one.per_mode_radius);
}

// The progress callback as a cancel hook (mjls.analyze on Ctrl-C): once it
// throws, every worker stops at its next plant and the study rethrows.
TEST(RobustnessStudy, AProgressCallbackThatThrowsAbandonsTheStudy) {
  struct Abandoned {};
  const RobustnessProblem problem = Problem();
  RobustnessOptions options = SmallOptions();
  options.plants = 40;
  for (int threads : {1, 2, 3}) {
    options.threads = threads;
    std::atomic<int> calls{0};
    options.progress = [&](long long) {
      if (++calls >= 5) throw Abandoned();
    };
    EXPECT_THROW(RunRobustnessStudy(problem, options), Abandoned) << threads << " threads";
    // The fifth call throws, and each other worker throws at its next one.
    EXPECT_LE(calls.load(), 4 + threads) << threads << " threads";
  }
}

// Bit for bit (NaN included), not numerically equal.
bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every field of a distributed study against the one-process study, except
// `threads` (the total over processes).
void ExpectSameStudy(const RobustnessResult& a, const RobustnessResult& b, const std::string& where) {
  SCOPED_TRACE(where);
  EXPECT_EQ(a.tests, b.tests);
  EXPECT_TRUE(SameBits(a.per_mode_radius, b.per_mode_radius));
  EXPECT_TRUE(SameBits(a.mss_radius, b.mss_radius));
  EXPECT_TRUE(SameBits(a.plant_per_mode_stable_fraction, b.plant_per_mode_stable_fraction));
  EXPECT_TRUE(SameBits(a.plant_mss_stable_fraction, b.plant_mss_stable_fraction));
  EXPECT_TRUE(SameBits(a.per_mode_stable_fraction, b.per_mode_stable_fraction));
  EXPECT_TRUE(SameBits(a.mss_stable_fraction, b.mss_stable_fraction));
  EXPECT_TRUE(SameBits(a.worst_per_mode_radius, b.worst_per_mode_radius));
  EXPECT_TRUE(SameBits(a.worst_mss_radius, b.worst_mss_radius));
  EXPECT_EQ(a.per_mode_only, b.per_mode_only);
  EXPECT_EQ(a.mss_only, b.mss_only);
  EXPECT_EQ(a.non_finite, b.non_finite);
  ASSERT_EQ(a.grid.size(), b.grid.size());
  for (std::size_t k = 0; k < a.grid.size(); ++k) {
    const GridPointSummary &x = a.grid[k], &y = b.grid[k];
    EXPECT_TRUE(SameBits(x.worst_per_mode_radius, y.worst_per_mode_radius)) << "point " << k;
    EXPECT_TRUE(SameBits(x.worst_mss_radius, y.worst_mss_radius)) << "point " << k;
    EXPECT_TRUE(SameBits(x.per_mode_stable_fraction, y.per_mode_stable_fraction)) << "point " << k;
    EXPECT_TRUE(SameBits(x.mss_stable_fraction, y.mss_stable_fraction)) << "point " << k;
  }
  ASSERT_EQ(a.humans.size(), b.humans.size());
  for (std::size_t k = 0; k < a.humans.size(); ++k) {
    EXPECT_TRUE(SameBits(a.humans[k].J_h, b.humans[k].J_h)) << "human " << k;
    EXPECT_TRUE(SameBits(a.humans[k].C_h, b.humans[k].C_h)) << "human " << k;
    EXPECT_TRUE(SameBits(a.humans[k].K_h, b.humans[k].K_h)) << "human " << k;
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

// The plants split over "processes" (threads sharing a fake communicator):
// every rank returns the one-process result, bit for bit, for 2, 3 and more
// ranks than plants (empty blocks), with 1 or 2 threads per rank, with and
// without kept radii; and each rank computed only its own block.
TEST(RobustnessStudy, DistributedOverProcessesIsBitIdenticalToOneProcess) {
  const RobustnessProblem problem = Problem();
  for (int plants : {12, 2}) {
    for (bool keep : {true, false}) {
      RobustnessOptions options = SmallOptions();
      options.plants = plants;
      options.keep_radii = keep;
      options.B_v_max = 60.0;  // some unstable loops: the maxima and counts matter
      const RobustnessResult one = RunRobustnessStudy(problem, options);
      ASSERT_GT(one.mss_stable_fraction, 0.0);
      ASSERT_LT(one.mss_stable_fraction, 1.0);
      for (int size : {2, 3, 5}) {
        for (int threads : {1, 2}) {
          std::vector<RobustnessResult> results(static_cast<std::size_t>(size));
          std::vector<int> collectives(static_cast<std::size_t>(size));
          test::RunRanks(size, [&](test::FakeCommunicator& comm) {
            RobustnessOptions o = options;
            o.threads = threads;
            o.communicator = &comm;
            results[comm.rank()] = RunRobustnessStudy(problem, o);
            collectives[comm.rank()] = comm.collectives();
          });
          int expected_threads = 0;  // Σ over ranks of min(threads, block size)
          for (int r = 0; r < size; ++r) {
            const core::Block b = core::BlockOf(plants, size, r);
            expected_threads += std::min(threads, b.end - b.begin);
          }
          for (int r = 0; r < size; ++r) {
            const std::string where = std::to_string(plants) + " plants, keep_radii " + std::to_string(keep) +
                                      ", rank " + std::to_string(r) + " of " + std::to_string(size) + ", " +
                                      std::to_string(threads) + " threads";
            ExpectSameStudy(results[r], one, where);
            EXPECT_EQ(results[r].threads, expected_threads) << where;
            EXPECT_GT(collectives[r], 0) << where;
          }
        }
      }
    }
  }
}

// Bad options are refused on every rank alike, before any collective (so no
// rank is left waiting for the others).
TEST(RobustnessStudy, DistributedRefusesBadInputBeforeAnyCollective) {
  RobustnessOptions options = SmallOptions();
  options.grid_K = 0;
  std::vector<int> collectives(3, -1), threw(3, 0);
  test::RunRanks(3, [&](test::FakeCommunicator& comm) {
    RobustnessOptions o = options;
    o.communicator = &comm;
    try {
      (void)RunRobustnessStudy(Problem(), o);
    } catch (const std::invalid_argument&) {
      threw[comm.rank()] = 1;
    }
    collectives[comm.rank()] = comm.collectives();
  });
  EXPECT_EQ(threw, std::vector<int>(3, 1));
  EXPECT_EQ(collectives, std::vector<int>(3, 0));
}

// Eq. (23): each mode is perturbed with its own draws (not one common factor),
// around the nominal with the requested spread.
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

TEST(RobustnessStudy, ModesPerturbedIndependentlyWithRequestedSpread) {
  const auto nominal = PaperHumans();
  const HumanRelativeStd rel;
  const int n = 4000;
  double mean_z[2] = {0, 0}, var_z[2] = {0, 0}, cov = 0.0;
  for (int p = 0; p < n; ++p) {
    const auto h = PerturbedPlant(nominal, rel, 9, p);
    double z[2];
    for (int i = 0; i < 2; ++i) z[i] = (h[i].K_h - nominal[i].K_h) / (rel.K_h * nominal[i].K_h);
    for (int i = 0; i < 2; ++i) {
      mean_z[i] += z[i] / n;
      var_z[i] += z[i] * z[i] / n;
    }
    cov += z[0] * z[1] / n;
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(mean_z[i], 0.0, 0.06);  // 4 standard errors
    EXPECT_NEAR(var_z[i], 1.0, 0.1);
  }
  EXPECT_NEAR(cov, 0.0, 0.06);
}

TEST(RobustnessStudy, MinimalImpedanceIsMarginalUnderThePaperCriterion) {
  RobustnessOptions options = RobustnessOptions::MinimalImpedance(SmallOptions());
  const RobustnessResult r = RunRobustnessStudy(Problem(), options);
  EXPECT_EQ(r.tests, 12);
  EXPECT_NEAR(r.worst_per_mode_radius, 1.0, 1e-9);
  EXPECT_EQ(r.per_mode_stable_fraction, 1.0);  // "≤ 1 + tol" accepts the structural 1
  // Every test sits on the structural eigenvalue 1 (round-off only): the
  // verdict is decided by the explicit tolerance, never by round-off.
  for (double radius : r.per_mode_radius) EXPECT_NEAR(radius, 1.0, 1e-9);
}

// Kept radii bound a study's size by memory (16 bytes a test); otherwise only
// time is at stake, and the verdict path (≈ 10× faster) allows 10× more.
TEST(RobustnessStudy, SizeBoundDependsOnThePath) {
  RobustnessOptions o;
  o.plants = 1000000;
  o.grid_K = o.grid_B = 11;  // 1.21e8 tests
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("expected at most 1e+08 tests when every test's radii are kept"), std::string::npos) << why;
  o.keep_radii = false;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.verdicts_only = true;
  o.keep_radii = true;  // ignored by the verdict path
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.grid_K = o.grid_B = 101;  // 1.02e10 tests
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.verdicts_only = o.keep_radii = false;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("expected at most 1e+10 tests on the radii path"), std::string::npos) << why;
  o.verdicts_only = true;
  o.plants = 10000000;  // 1.02e11 tests
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("expected at most 1e+11 tests on the verdict path"), std::string::npos) << why;
}

// A grid is bounded on its own (one summary per point), whatever the number of
// plants; grid_K x grid_B beyond the range of int is not an overflow.
TEST(RobustnessStudy, GridSizeIsBoundedOnItsOwn) {
  RobustnessOptions o;
  o.plants = 1;
  o.verdicts_only = true;
  o.grid_K = o.grid_B = 1000;  // 1e6 points
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.grid_B = 1001;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("grid: expected at most 1e+06 points (grid_K x grid_B), got 1.001e+06"), std::string::npos) << why;
  o.grid_K = o.grid_B = 100000;  // 1e10: overflows int
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("got 1e+10"), std::string::npos) << why;
}

TEST(RobustnessStudy, RejectsInvalidInput) {
  RobustnessOptions o = SmallOptions();
  o.grid_K = 0;
  EXPECT_THROW((void)RunRobustnessStudy(Problem(), o), std::invalid_argument);
  o = SmallOptions();
  o.plants = 0;
  EXPECT_THROW((void)RunRobustnessStudy(Problem(), o), std::invalid_argument);
  o = SmallOptions();
  o.K_v_min = 10.0;
  o.K_v_max = 0.0;
  EXPECT_THROW((void)RunRobustnessStudy(Problem(), o), std::invalid_argument);
  RobustnessProblem p = Problem();
  p.K.pop_back();
  EXPECT_THROW((void)RunRobustnessStudy(p, SmallOptions()), std::invalid_argument);
  p = Problem();
  p.transition(0, 0) = 0.7;  // row sums to 1.1
  EXPECT_THROW((void)RunRobustnessStudy(p, SmallOptions()), std::invalid_argument);
}

}  // namespace
}  // namespace mjls::hri
