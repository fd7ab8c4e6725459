// The figures and the report of `mjls reproduce` as a reviewer reads them (issue 25): histogram
// bins with an edge at 1, one radius colour scale centred on 1 shared by the heatmaps, masked
// structural cells, Fig. 5's titles and y ranges, radii printed on their side of 1, the
// scoreboard's structural-only marks and margins.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "mjls/report/figure_style.h"
#include "mjls/report/figures.h"
#include "report.h"
#include "mjls/report/reproduce.h"
#include "file_formats.h"
#include "test_utils.h"

namespace mjls::apps {
using namespace mjls::report;  // the figures and the report (mjls::report)
namespace {

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::vector<std::vector<double>> Csv(const std::string& path) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(Read(path));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// One reproduce of the default scenario made small (20 plants, 3 × 3 grid, a 2 s interaction
// test: long enough for today's RR run to diverge), with figures when gnuplot is installed.
class ReproduceFigures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = ::testing::TempDir() + "mjls_figures_" + std::to_string(::getpid());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    YAML::Node root = YAML::Load(DefaultScenarioText());
    root["robustness"]["plants_per_mode"] = 20;
    root["robustness"]["grid"] = YAML::Load("[3, 3]");
    root["simulation"]["duration"] = 2.0;
    root["lqr"]["horizon"] = 1500;
    YAML::Emitter e;
    e << root;
    std::ofstream(dir_ + "/small.yaml") << e.c_str() << "\n";
    out_ = dir_ + "/out";
    const test::CommandResult r = test::RunMjls("reproduce --quiet " + std::string(GnuplotAvailable() ? "" : "--no-figures ") +
                                                "--scenario '" + dir_ + "/small.yaml' --out '" + out_ + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    results_ = nlohmann::json::parse(Read(out_ + "/results.json"));
    report_ = Read(out_ + "/report.md");
  }
  static std::string Script(const std::string& name) { return Read(out_ + "/figures/" + name + ".gp"); }

  static std::string dir_, out_, report_;
  static nlohmann::json results_;
};
std::string ReproduceFigures::dir_, ReproduceFigures::out_, ReproduceFigures::report_;
nlohmann::json ReproduceFigures::results_;

// No bin straddles 1, and the bins below 1 hold exactly the tests a verdict can call stable:
// every mean-square stable test (radius < 1 − tol) and at most the undecided ones besides;
// every per-mode stable test (structural ones may sit on either side of 1, by rounding).
TEST_F(ReproduceFigures, HistogramBinsHaveAnEdgeAtOneAndSplitTheVerdicts) {
  for (const char* controller : {"lqr", "rr"})
    for (const char* study : {"minimal", "variable"}) {
      SCOPED_TRACE(std::string(controller) + " " + study);
      const auto rows = Csv(out_ + "/data/" + controller + "_" + study + "_histogram.csv");
      ASSERT_FALSE(rows.empty());
      long long pm_below = 0, ms_below = 0, ms_above = 0;
      bool edge_at_one = false;
      for (const auto& r : rows) {
        ASSERT_EQ(r.size(), 4u);
        EXPECT_FALSE(r[0] < 1.0 && 1.0 < r[1]) << "bin [" << r[0] << ", " << r[1] << ") straddles 1";
        edge_at_one = edge_at_one || r[0] == 1.0 || r[1] == 1.0;
        if (r[1] <= 1.0) pm_below += static_cast<long long>(r[2]), ms_below += static_cast<long long>(r[3]);
        else ms_above += static_cast<long long>(r[3]);
      }
      EXPECT_TRUE(edge_at_one);
      const auto& v = results_["robustness"][controller]["details"][study]["verdicts"];
      const long long ms_stable = v["mean_square"]["stable"], ms_undecided = v["mean_square"]["undecided"];
      EXPECT_GE(ms_below, ms_stable);
      EXPECT_LE(ms_below, ms_stable + ms_undecided);
      EXPECT_GE(ms_above, v["mean_square"]["unstable"].get<long long>() -
                              results_["robustness"][controller]["details"][study]["non_finite"].get<long long>());
      EXPECT_GE(pm_below, v["per_mode"]["stable"].get<long long>());
    }
}

// The heatmaps of one report share one colour scale: the same lines in every script, centred on
// r = 1 (white, symmetric cbrange) and wide enough for every radius any of them draws.
TEST_F(ReproduceFigures, HeatmapsShareOneColourScaleCentredOnOne) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "no gnuplot";
  const std::vector<std::pair<std::string, std::string>> maps = {
      {"fig3b_lqr_variable", "lqr_variable_grid.csv"},
      {"fig3b_lqr_variable_torque", "lqr_variable_torque_grid.csv"},
      {"fig4b_rr_variable", "rr_variable_grid.csv"}};
  std::string first;
  double largest = 0.0;
  for (const auto& [name, csv] : maps) {
    const std::string g = Script(name);
    const auto a = g.find("rdelta = "), b = g.find("set cbtics (", a);
    ASSERT_NE(a, std::string::npos) << name;
    ASSERT_NE(b, std::string::npos) << name;
    const std::string block = g.substr(a, g.find('\n', b) - a);
    if (first.empty()) first = block;
    EXPECT_EQ(block, first) << name << " has another colour scale";
    EXPECT_NE(block.find("set cbrange [-rlimit : rlimit]"), std::string::npos);
    EXPECT_NE(block.find("0 '#f7f7f7'"), std::string::npos);  // white at s = 0, r = 1
    EXPECT_NE(block.find("rs(r) = (r < 1 ? -1 : 1) * log10(1 + abs(r - 1) / rdelta)"), std::string::npos);
    for (const auto& row : Csv(out_ + "/data/" + csv))
      for (double r : {row[2], std::sqrt(row[3])})
        if (std::isfinite(r)) largest = std::max(largest, std::abs(SignedLogRadius(r, 1e-3)));
  }
  std::smatch m;
  ASSERT_TRUE(std::regex_search(first, m, std::regex("rdelta = ([^;]+); rlimit = ([^;]+);")));
  EXPECT_EQ(std::stod(m[1]), 1e-3);
  EXPECT_GE(std::stod(m[2]), largest);
  EXPECT_LE(std::stod(m[2]), std::max(largest, SignedLogRadius(1.01, 1e-3)) * (1 + 1e-12));
  // Near 1 the scale keeps the sides apart: 1.015 and 0.98 are far from white and opposite.
  EXPECT_GT(SignedLogRadius(1.015, 1e-3), 0.35 * std::stod(m[2]));
  EXPECT_LT(SignedLogRadius(0.98, 1e-3), -0.35 * std::stod(m[2]));
}

// The r = 1 boundary runs between grid points decided on opposite sides of 1: never along a
// masked (marginal, structural or undecided) cell, so round-off at z = 1 draws no line.
TEST_F(ReproduceFigures, BoundaryNeverTouchesAMaskedCell) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "no gnuplot";
  for (const char* name : {"fig3b_lqr_variable", "fig3b_lqr_variable_torque", "fig4b_rr_variable"}) {
    const std::string g = Script(name);
    const std::string csv = std::string(name) == "fig4b_rr_variable" ? "rr_variable_grid.csv"
                            : std::string(name).find("torque") != std::string::npos ? "lqr_variable_torque_grid.csv"
                                                                                     : "lqr_variable_grid.csv";
    const auto grid = Csv(out_ + "/data/" + csv);
    std::vector<double> K, B;
    for (const auto& row : grid) {
      if (std::find(K.begin(), K.end(), row[0]) == K.end()) K.push_back(row[0]);
      if (std::find(B.begin(), B.end(), row[1]) == B.end()) B.push_back(row[1]);
    }
    const double hK = (K.back() - K.front()) / (K.size() - 1) / 2, hB = (B.back() - B.front()) / (B.size() - 1) / 2;
    for (const auto& [block, column] : {std::pair{"$pm_one << EOD\n", 2}, std::pair{"$ms_one << EOD\n", 3}}) {
      const auto a = g.find(block);
      ASSERT_NE(a, std::string::npos) << name;
      std::istringstream in(g.substr(a + std::string(block).size(), g.find("EOD\n", a + 10) - a));
      std::vector<double> p;
      std::string line;
      const int radius_column = column;  // a structured binding is not captured by a C++17 lambda (clang)
      auto value = [&](double k, double b) {
        for (const auto& row : grid)
          if (std::abs(row[0] - k) < 1e-9 && std::abs(row[1] - b) < 1e-9)
            return radius_column == 2 ? row[2] : std::sqrt(row[3]);
        ADD_FAILURE() << "no grid point at " << k << ", " << b;
        return std::nan("");
      };
      while (std::getline(in, line)) {
        if (line == "EOD" || line == "NaN NaN") break;
        if (line.empty()) continue;
        std::istringstream xy(line);
        double x, y;
        xy >> x >> y;
        p.push_back(x), p.push_back(y);
        if (p.size() < 4) continue;
        const bool vertical = p[0] == p[2];
        const double xm = (p[0] + p[2]) / 2, ym = (p[1] + p[3]) / 2;
        const double r1 = vertical ? value(xm - hK, ym) : value(xm, ym - hB);
        const double r2 = vertical ? value(xm + hK, ym) : value(xm, ym + hB);
        EXPECT_GT(std::abs(r1 - 1), 1e-6) << name << " segment at " << xm << ", " << ym;
        EXPECT_GT(std::abs(r2 - 1), 1e-6) << name << " segment at " << xm << ", " << ym;
        EXPECT_LT((r1 - 1) * (r2 - 1), 0.0) << name << " segment at " << xm << ", " << ym;
        p.clear();
      }
    }
  }
}

// Fig. 5: the controller named as in the paper, the reference conversion named on both
// variants; a diverged run states it, and the torque panel's range covers all three traces.
TEST_F(ReproduceFigures, InteractionFiguresNameTheControllerAndTheirRanges) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "no gnuplot";
  const std::string primary = Script("fig5_interaction"), lqr = Script("fig5_interaction_lqr");
  EXPECT_NE(primary.find("Fig. 5: interaction test, RR-DMJLS"), std::string::npos);
  EXPECT_EQ(primary.find("rr-DMJLS"), std::string::npos);
  for (const std::string* g : {&primary, &lqr}) EXPECT_NE(g->find("force reference F_d = τ_d/𝒥"), std::string::npos);
  ASSERT_FALSE(results_["interaction"]["diverged_at"].is_null()) << "the small RR run no longer diverges";
  EXPECT_NE(primary.find("the run diverged at t = "), std::string::npos);
  EXPECT_NE(primary.find("later samples leave the plot"), std::string::npos);
  const auto samples = Csv(out_ + "/data/interaction.csv").size();
  for (int c : {3, 4, 5})  // τ_plat, τ_d and τ_h all set the torque axis, over the first half of the run
    EXPECT_NE(primary.find("every ::0::" + std::to_string(samples / 2 - 1) + " using " + std::to_string(c) +
                           " nooutput name 'C" + std::to_string(c) + "'\na0 = max(a0"),
              std::string::npos)
        << "column " << c;
  // A design unstable on its own nominal plant says so on Figs. 4(a) and 4(b).
  const bool rr_unstable = report_.find("RR-DMJLS (our design) does not stabilize") != std::string::npos ||
                           report_.find("RR-DMJLS (our design) is not mean-square stable") != std::string::npos;
  for (const char* f : {"fig4a_rr_minimal", "fig4b_rr_variable"})
    EXPECT_EQ(Script(f).find("The design is unstable on its own nominal plant") != std::string::npos, rr_unstable) << f;
}

// A radius is printed on its side of 1: the published gains' nominal MSS radius 1.0000030549630947
// (section 4) reads 1.0000031, never 1; every printed radius near 1 parses to its side.
TEST(RadiusText, PrintsTheSideOfOne) {
  EXPECT_EQ(RadiusText(1.0000030549630947), "1.0000031");
  EXPECT_EQ(RadiusText(0.99924), "0.99924");  // 10 units of the last digit from 1 at least
  EXPECT_EQ(RadiusText(1.194), "1.194");
  for (int k = 1; k <= 15; ++k)
    for (double sign : {-1.0, 1.0}) {
      const double r = 1.0 + sign * 3.7 * std::pow(10.0, -k);
      const double printed = std::stod(RadiusText(r));
      EXPECT_TRUE(sign < 0 ? printed < 1.0 : printed > 1.0) << r << " printed " << RadiusText(r);
    }
  core::StabilityVerdict v;
  v.radius = 1.0 + 1e-10;
  v.radius_bound = 1e-8;
  v.verdict = core::Verdict::kUndecided;
  EXPECT_EQ(RadiusText(v).rfind("undecided (", 0), 0u) << RadiusText(v);
}

// The margin of a reproduced number is printed on its side of the bound: 0.0049996 of ±0.005
// does not read "0.005 of ±0.005".
TEST(MarginText, PrintsTheSideOfTheBound) {
  EXPECT_EQ(MarginText(-0.00467, 0.005), "ours − paper = -0.00467 of ±0.005");
  const std::string near = MarginText(0.0049996, 0.005);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(near, m, std::regex("= ([0-9.e-]+) of")));
  EXPECT_LT(std::stod(m[1]), 0.005) << near;
  const std::string over = MarginText(0.0050004, 0.005);
  ASSERT_TRUE(std::regex_search(over, m, std::regex("= ([0-9.e-]+) of")));
  EXPECT_GT(std::stod(m[1]), 0.005) << over;
}

// In the report: section 4's nominal MSS radii are on their side of 1 as results.json has them;
// the scoreboard marks the rows that hold only by the structural z = 1, and shows the margin of
// every reproduced gain inside its bound.
TEST_F(ReproduceFigures, ReportPrintsRadiiOnTheirSideAndScoreboardMarks) {
  for (const char* table : {"Table 3 (LQR-DMJLS)", "Table 5 (RR-DMJLS)"}) {
    const auto at = report_.find("| " + std::string(table) + " | ");
    ASSERT_NE(at, std::string::npos) << table;
    std::vector<std::string> cells;
    std::istringstream row(report_.substr(at + 1, report_.find('\n', at) - at - 1));
    std::string cell;
    while (std::getline(row, cell, '|')) cells.push_back(cell.substr(1, cell.size() - 2));
    ASSERT_GE(cells.size(), 3u);
    const double json = results_["published_gains"][table[6] == '3' ? "lqr" : "rr"]["nominal_mss_radius"];
    if (cells[2].rfind("undecided", 0) == 0) continue;
    const double printed = std::stod(cells[2]);
    EXPECT_EQ(printed < 1.0, json < 1.0) << table << ": " << cells[2] << " for " << json;
    EXPECT_EQ(printed > 1.0, json > 1.0) << table << ": " << cells[2] << " for " << json;
  }
  int marked = 0;
  for (const auto& r : results_["scoreboard"]) {
    const std::string number = r["number"], detail = r["detail"];
    const bool only = r["structural_only"];
    if (only) {
      ++marked;
      EXPECT_EQ(r["verdict"], "reproduced") << number;
      EXPECT_TRUE(r["structural"].get<bool>()) << number;
      EXPECT_NE(report_.find("| " + number + " | "), std::string::npos);
      EXPECT_NE(report_.find("**reproduced, S only** | " + detail), std::string::npos) << number;
    }
    if (r["verdict"] == "reproduced" && r["source"] != "Section 6") {
      std::smatch m;
      ASSERT_TRUE(std::regex_search(detail, m, std::regex("ours − paper = (-?[0-9.e-]+) of ±([0-9.e-]+)"))) << detail;
      EXPECT_LE(std::abs(std::stod(m[1])), std::stod(m[2])) << number;
    }
  }
  // The minimal-impedance LQR fraction (100 %, every test structural) holds only by them.
  EXPECT_GE(marked, 1);
  EXPECT_NE(report_.find(std::to_string(marked) + " of them only by the structural z = 1 mode"), std::string::npos);
  // Section 5 says over which window the occupancy of a diverged run was counted.
  EXPECT_NE(report_.find("Mode occupancy (over the "), std::string::npos);
  EXPECT_NE(report_.find("s simulated before the run diverged, not the 2 s test)"), std::string::npos);
}

}  // namespace
}  // namespace mjls::apps
