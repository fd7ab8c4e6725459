// Tests of the radii histogram of mjls/hri/robustness.h (RobustnessOptions::
// histogram_bins, RadiusHistogramOf, RadiusBin).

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

// RadiusBin: the bins of reproduce's histograms, the last one closed.
TEST(RobustnessHistogram, RadiusBinSplitsTheRangeIntoEqualBins) {
  EXPECT_EQ(RadiusBin(1.0, 1.0, 2.0, 4), 0);
  EXPECT_EQ(RadiusBin(1.25, 1.0, 2.0, 4), 1);
  EXPECT_EQ(RadiusBin(1.7499, 1.0, 2.0, 4), 2);
  EXPECT_EQ(RadiusBin(2.0, 1.0, 2.0, 4), 3);  // hi belongs to the last bin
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
