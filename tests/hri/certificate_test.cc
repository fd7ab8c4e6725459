// Tests of mjls/hri/certificate.h: the failures are the plants not MSS-stable at some grid
// point (recounted independently with core::AssessMeanSquare on the closed loops built by
// ImpedanceClosedLoop), the bound is Clopper–Pearson's, the plants are not the study's
// of the same seed, and the certificate does not depend on the thread count.

#include "mjls/hri/certificate.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "mjls/core/markov_chain.h"
#include "mjls/core/stability.h"
#include "mjls/core/statistics.h"
#include "mjls/hri/design.h"
#include "certificate_fixtures.h"

namespace mjls::hri {
namespace {

using test::RegionReachingInstability;

// A 3 x 2 study written by hand: the safe region ends at the first K_v column with a point not proved stable
// for every plant, or above 1 - margin on the |lambda| scale.
RobustnessResult HandStudy(const double worst[3][2], const double fraction[3][2]) {
  RobustnessResult r;
  r.radii = true;
  r.grid_K = 3;
  r.grid_B = 2;
  r.K_v_values = {10.0, 20.0, 30.0};
  r.B_v_values = {0.0, 1.0};
  for (int k = 0; k < 3; ++k)
    for (int b = 0; b < 2; ++b) {
      GridPointSummary p;
      p.K_v = r.K_v_values[k];
      p.B_v = r.B_v_values[b];
      p.worst_mss_radius = worst[k][b];
      p.mss_stable_fraction = fraction[k][b];
      r.grid.push_back(p);
    }
  return r;
}

TEST(SafeImpedanceRegion, EndsAtTheFirstColumnThatIsNotSafe) {
  const double all[3][2] = {{1, 1}, {1, 1}, {1, 1}};
  const double worst[3][2] = {{0.90, 0.95}, {0.97, 0.99}, {0.995, 0.90}};
  // margin 0.004: sqrt(0.99) = 0.99499 <= 0.996, sqrt(0.995) = 0.99750 > 0.996.
  SafeRegion r = SafeImpedanceRegion(HandStudy(worst, all), 0.004);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.K_points, 2);
  EXPECT_EQ(r.K_v[0], 10.0);
  EXPECT_EQ(r.K_v[1], 20.0);
  EXPECT_EQ(r.B_v[1], 1.0);
  EXPECT_EQ(r.worst_mss_radius, 0.99);
  EXPECT_EQ(r.limit.rfind("K_v = 30, B_v = 0: worst sqrt(r(T)) 0.9974", 0), 0u) << r.limit;
  // No margin: the whole grid; a larger one: only the first column.
  r = SafeImpedanceRegion(HandStudy(worst, all), 0.0);
  EXPECT_EQ(r.K_points, 3);
  EXPECT_EQ(r.limit, "");
  EXPECT_EQ(SafeImpedanceRegion(HandStudy(worst, all), 0.02).K_points, 1);
  // One plant of a point not proved stable ends the region there, whatever its radius.
  const double one_fails[3][2] = {{1, 1}, {1, 0.999}, {1, 1}};
  r = SafeImpedanceRegion(HandStudy(worst, one_fails), 0.0);
  EXPECT_EQ(r.K_points, 1);
  EXPECT_EQ(r.limit.rfind("K_v = 20, B_v = 1: 0.1 % of the plants not proved", 0), 0u) << r.limit;
  const double first_fails[3][2] = {{0.5, 1}, {1, 1}, {1, 1}};
  EXPECT_FALSE(SafeImpedanceRegion(HandStudy(worst, first_fails), 0.0).found);
  EXPECT_THROW((void)SafeImpedanceRegion(HandStudy(worst, all), 1.0), std::invalid_argument);
  RobustnessResult verdicts = HandStudy(worst, all);
  verdicts.radii = false;
  EXPECT_THROW((void)SafeImpedanceRegion(verdicts, 0.0), std::invalid_argument);
}

TEST(Certify, FailuresArePlantsNotMssStableSomewhereOnTheGrid) {
  const RobustnessProblem problem = test::Problem();
  const CertifyOptions options = RegionReachingInstability(40, 5);
  const CertifyResult r = Certify(problem, options);
  // Independently: each plant's humans from the certificate's stream, its closed loops at
  // every grid point, the mean-square verdict of the coupled loop; fails unless all stable.
  const HumanSampler sampler(problem.nominal, options.study.relative_std, options.study.human_distribution);
  const core::MarkovChain chain(problem.transition);
  long long failures = 0;
  for (int p = 0; p < options.study.plants; ++p) {
    const auto humans = PerturbedPlant(sampler, CertificateStreamSeed(5), static_cast<std::uint64_t>(p));
    bool fails = false;
    for (double kv : Linspace(0.0, 90.0, 4))
      for (double bv : Linspace(0.0, 2.0, 3)) {
        std::vector<Eigen::MatrixXd> A;
        for (int i = 0; i < 2; ++i)
          A.push_back(ImpedanceClosedLoop(BuildSrparDiscrete(problem.robot, humans[i], problem.sample_time),
                                          problem.K[i], {kv, bv, 0.03, ReferenceConversion::kForce},
                                          problem.robot.jacobian));
        fails |= core::AssessMeanSquare(chain, A).verdict != core::Verdict::kStable;
      }
    failures += fails;
  }
  EXPECT_EQ(r.failures, failures);
  EXPECT_GT(failures, 0);   // the region discriminates: neither none
  EXPECT_LT(failures, 40);  // nor all
  EXPECT_EQ(r.plants, 40);
  EXPECT_EQ(r.violation_bound, core::ClopperPearsonUpper(failures, 40, 0.99));
  EXPECT_EQ(r.outcome.termination, core::Termination::kConverged);
  EXPECT_TRUE(r.outcome.warnings.empty());
}

TEST(Certify, PlantsAreNotTheStudysOfTheSameSeed) {
  const RobustnessProblem problem = test::Problem();
  CertifyOptions options = RegionReachingInstability(5, 11);
  const CertifyResult r = Certify(problem, options);
  RobustnessOptions study = options.study;
  study.verdicts_only = true;
  const RobustnessResult s = RunRobustnessStudy(problem, study);
  ASSERT_EQ(r.study.humans.size(), s.humans.size());
  for (std::size_t k = 0; k < s.humans.size(); ++k) EXPECT_NE(r.study.humans[k].K_h, s.humans[k].K_h);
  EXPECT_EQ(r.seed, 11u);
  EXPECT_EQ(r.stream_seed, CertificateStreamSeed(11));
  EXPECT_NE(CertificateStreamSeed(11), 11u);
}

TEST(Certify, SameCertificateForAnyThreadCount) {
  const RobustnessProblem problem = test::Problem();
  CertifyOptions one = RegionReachingInstability(30, 3), two = one;
  two.study.threads = 2;
  const CertifyResult a = Certify(problem, one), b = Certify(problem, two);
  EXPECT_EQ(a.failures, b.failures);
  EXPECT_TRUE(test::SameBits(a.violation_bound, b.violation_bound));
  test::ExpectSameStudy(a.study, b.study, "threads 1 vs 2");
}

TEST(Certify, GenericSpreadIsWarnedAndBadConfidenceRefused) {
  const RobustnessProblem problem = test::Problem();
  CertifyOptions options = RegionReachingInstability(3, 1);
  options.study.human_distribution = {};
  EXPECT_FALSE(Certify(problem, options).outcome.warnings.empty());
  options.confidence = 1.0;
  EXPECT_THROW((void)Certify(problem, options), std::invalid_argument);
}

TEST(ScenarioDistribution, StudyTuningAndRrDerivationDrawFromIt) {
  // StudyOptions (analyze, tune) and ResolveUncertainty (the derived RR uncertainty) take the
  // scenario's distribution: the study's humans are the sampler's, and the derivation is the
  // sampler overload's, not relative_std's.
  hri::Scenario sc = test::PaperScenario();
  hri::UncertaintyBoundOptions bound;
  bound.samples = 200;
  sc.rr.has_bound = true;
  sc.rr.bound = bound;
  const std::vector<core::ModeUncertainty> generic = ResolveUncertainty(sc);
  sc.robustness.human_distribution = test::PersonDistribution();
  sc.Validate();
  RobustnessOptions o = StudyOptions(sc, ReferenceConversion::kForce, 1);
  ASSERT_EQ(o.human_distribution.modes.size(), 2u);
  o.plants = 3;
  o.grid_K = o.grid_B = 1;
  const RobustnessResult r = RunRobustnessStudy(StudyProblem(sc, test::LqrGains(sc.robot)), o);
  const HumanSampler sampler = ScenarioHumanSampler(sc);
  for (int p = 0; p < 3; ++p)
    for (int i = 0; i < 2; ++i)
      EXPECT_EQ(r.humans[2 * p + i].C_h, PerturbedPlant(sampler, sc.robustness.seed, p)[i].C_h);
  const std::vector<core::ModeUncertainty> person = ResolveUncertainty(sc);
  const auto expected = DeriveSrparUncertaintyReport(sc.robot, sc.human_modes, sampler, sc.sample_time, bound);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(test::SameBits(person[i].H, expected[i].uncertainty.H));
    EXPECT_FALSE(test::SameBits(person[i].H, generic[i].H));
  }
}

}  // namespace
}  // namespace mjls::hri
