// Tests of the radii histogram of mjls/hri/robustness.h (RobustnessOptions::
// histogram_bins, RadiusHistogramOf, RadiusBin).

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "mjls/hri/design.h"
#include "mjls/hri/diagnosis.h"
#include "mjls/hri/robustness.h"
#include "srpar_fixtures.h"
#include "test_utils.h"

namespace mjls::hri {
namespace {

using test::SameBits;

// The histogram of a study that bins its tests by certificates (pass 1 computes
// an MSS radius only at a grid point's worst, the smallest radius or the
// marginal band; pass 2 places the others between the bin edges) has the
// counts, range, marginal count and worst radii of the same study keeping
// every radius: LQR and RR gains, 300 plants x 4 x 4, one and two threads.
// 60 bins as reproduce; 400 bins put many radii within the certificates'
// margin of an edge (bin width ≈ 5e-3, margin 1e-3 relative), where the
// radius must be computed: trusting a certificate there miscounts.
TEST(RobustnessHistogram, CountsByCertificatesEqualTheCountsOfKeptRadii) {
  const Scenario sc = test::PaperScenario();
  const ScenarioDesign design = DesignControllers(sc);
  DiagnosisOptions wide;
  wide.marginal_band = 0.05;  // the default band holds no radius of these studies
  for (const auto& [name, K] : {std::pair{"LQR", &design.lqr.K}, std::pair{"RR", &design.rr.K}}) {
    const RobustnessProblem problem = StudyProblem(sc, *K);
    RobustnessOptions options = StudyOptions(sc, sc.impedance.reference, 1);
    options.plants = 300;
    options.grid_K = options.grid_B = 4;
    const RobustnessResult kept = RunRobustnessStudy(problem, options);
    for (int bins : {60, 400}) {
      const RadiusHistogram expected = RadiusHistogramOf(kept, bins);
      ASSERT_EQ(expected.mss.size(), static_cast<std::size_t>(bins));
      for (int threads : {1, 2}) {
        SCOPED_TRACE(std::string(name) + ", " + std::to_string(bins) + " bins, " + std::to_string(threads) +
                     " threads");
        RobustnessOptions binned = options;
        binned.keep_radii = false;
        binned.histogram_bins = bins;
        binned.marginal_band = wide.marginal_band;
        binned.threads = threads;
        const RobustnessResult r = RunRobustnessStudy(problem, binned);
        EXPECT_TRUE(r.per_mode_radius.empty() && r.mss_radius.empty());
        const RadiusHistogram h = RadiusHistogramOf(r, bins);
        EXPECT_TRUE(SameBits(h.lo, expected.lo) && SameBits(h.hi, expected.hi))
            << h.lo << " " << expected.lo << ", " << h.hi << " " << expected.hi;
        EXPECT_EQ(h.per_mode, expected.per_mode);
        EXPECT_EQ(h.mss, expected.mss);
        EXPECT_EQ(CountMarginalMeanSquare(r, wide), CountMarginalMeanSquare(kept, wide));
        EXPECT_THROW((void)CountMarginalMeanSquare(r), std::invalid_argument);  // counted for another band
        ASSERT_EQ(r.grid.size(), kept.grid.size());
        for (std::size_t k = 0; k < r.grid.size(); ++k) {
          EXPECT_TRUE(SameBits(r.grid[k].worst_mss_radius, kept.grid[k].worst_mss_radius)) << "point " << k;
          EXPECT_TRUE(SameBits(r.grid[k].worst_per_mode_radius, kept.grid[k].worst_per_mode_radius)) << "point " << k;
          EXPECT_EQ(r.grid[k].mss_stable_fraction, kept.grid[k].mss_stable_fraction) << "point " << k;
        }
        EXPECT_GT(r.histogram_radii, 0);
      }
    }
    EXPECT_THROW((void)RadiusHistogramOf(RunRobustnessStudy(problem, [&] {
                   RobustnessOptions o = options;
                   o.keep_radii = false;
                   o.plants = 2;
                   return o;
                 }()),
                                         60),
                 std::invalid_argument);  // neither radii nor a histogram
  }
}

// RadiusBin: equal bins with an edge at 1 exactly (no bin holds radii on both sides of 1, issue
// 25), every radius inside [lo, hi], the last bin closed. The ranges are reproduce's: radii
// round-off below and above a structural 1, the LQR study's 0.9 … 3.87, the RR study's 1 … 1.35.
TEST(RobustnessHistogram, BinsHaveAnEdgeAtOneAndCoverTheRadii) {
  const double below_one = std::nextafter(1.0, 0.0), above_one = std::nextafter(1.0, 2.0);
  for (const auto& [lo, hi] : {std::pair{0.8987, 3.8734}, std::pair{0.99999999999999245, 1.3505},
                               std::pair{0.9987, 1.00017}, std::pair{1.0, 1.0}, std::pair{1.2, 1.5},
                               std::pair{0.3, 0.7}, std::pair{below_one, above_one}}) {
    for (int bins : {2, 7, 60}) {
      SCOPED_TRACE(std::to_string(lo) + " .. " + std::to_string(hi) + ", " + std::to_string(bins) + " bins");
      const RadiusHistogram h = RadiusHistogramLayout(lo, hi, bins);
      EXPECT_EQ(h.bins, bins);
      EXPECT_GT(h.width, 0.0);
      ASSERT_GE(h.below, 0);
      ASSERT_LE(h.below, bins);
      EXPECT_LE(h.lo, std::min(lo, 1.0) * (1 + 1e-15));
      EXPECT_GE(h.hi, std::max(hi, 1.0) * (1 - 1e-15));
      // The edge at 1: the largest double below 1 falls below bin `below`, 1 in it (and the
      // next double above 1 in it or after it: a bin may be narrower than 2.2e-16).
      if (h.below > 0) EXPECT_LT(RadiusBin(below_one, h), h.below);
      if (h.below < bins) EXPECT_EQ(RadiusBin(1.0, h), h.below);
      if (h.below < bins) EXPECT_GE(RadiusBin(above_one, h), h.below);
      if (h.below < bins && h.width > 1e-15) EXPECT_EQ(RadiusBin(above_one, h), h.below);
      if (h.below > 0 && h.width > 1e-15) EXPECT_EQ(RadiusBin(below_one, h), h.below - 1);
      EXPECT_EQ(RadiusBin(hi + 1e3, h), bins - 1);  // the last bin is closed: clamped
      EXPECT_EQ(RadiusBin(lo - 1e3, h), 0);
      // The data fill the bins: the smallest radius in the first bin when it is below 1.
      if (lo < 1.0) EXPECT_EQ(RadiusBin(lo, h), 0);
    }
  }
  // Equal bins: 1 .. 2 in 5 bins of 0.25 (span / (bins − 1)), none below 1.
  const RadiusHistogram h = RadiusHistogramLayout(1.0, 2.0, 5);
  EXPECT_EQ(h.below, 0);
  EXPECT_DOUBLE_EQ(h.width, 0.25);
  EXPECT_EQ(RadiusBin(1.0, h), 0);
  EXPECT_EQ(RadiusBin(1.25, h), 1);
  EXPECT_EQ(RadiusBin(1.7499, h), 2);
  EXPECT_EQ(RadiusBin(2.0, h), 4);
}

TEST(RobustnessHistogram, RefusesBadOptions) {
  RobustnessOptions o;
  std::string why;
  o.histogram_bins = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("histogram_bins"), std::string::npos) << why;
  o.histogram_bins = 60;
  o.marginal_band = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("marginal_band"), std::string::npos) << why;
}

}  // namespace
}  // namespace mjls::hri
