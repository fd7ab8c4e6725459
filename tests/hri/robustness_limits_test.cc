// Tests of mjls/hri/robustness.h: what a study refuses (bad input, the size
// bounds), on every process alike.

#include "mjls/hri/robustness.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fake_communicator.h"
#include "robustness_fixtures.h"

namespace mjls::hri {
namespace {

using test::Problem;
using test::SmallOptions;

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

// The perturbed humans a study keeps (3 numbers per mode and plant, gathered
// with int counts) bound the plants by the number of modes: 2e9 / (3·modes).
TEST(RobustnessStudy, KeptHumansBoundThePlantsForTheModes) {
  RobustnessOptions o;
  o.verdicts_only = true;
  o.grid_K = o.grid_B = 1;
  o.plants = 333333333;
  std::string why;
  EXPECT_TRUE(o.IsValidFor(2, &why)) << why;
  o.plants = 333333334;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  EXPECT_TRUE(o.IsValidFor(1, &why)) << why;
  EXPECT_FALSE(o.IsValidFor(2, &why));
  EXPECT_EQ(why, "plants: expected at most 333333333 plants for 2 modes (the perturbed humans are kept), got 333333334");
  try {
    (void)RunRobustnessStudy(Problem(), o);
    ADD_FAILURE() << "not refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "robustness." + why);
  }
  o.grid_K = 0;  // IsValid's own reasons first
  EXPECT_FALSE(o.IsValidFor(2, &why));
  EXPECT_EQ(why, "grid: expected two integers >= 1");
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
