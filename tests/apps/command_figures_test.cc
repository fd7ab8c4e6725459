// `mjls analyze --figures DIR` and `mjls tune --figures DIR` (issue 25): the directory holds the
// data, the scripts and the rendered figures; the scripts run as shipped from DIR/figures; every
// y axis of the tuning figures contains the values it plots; bad combinations are refused
// before anything is written.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mjls/report/figures.h"
#include "test_utils.h"

namespace mjls::apps {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// The rows of a CSV with a header line, as text cells.
std::vector<std::vector<std::string>> Rows(const std::string& path) {
  std::istringstream in(ReadText(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// Every "set yrange [lo : hi]" of a script, in order.
std::vector<std::pair<double, double>> YRanges(const std::string& script) {
  std::vector<std::pair<double, double>> ranges;
  const std::regex re("set yrange \\[([^ ]+) : ([^\\]]+)\\]");
  for (auto it = std::sregex_iterator(script.begin(), script.end(), re); it != std::sregex_iterator(); ++it)
    ranges.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  return ranges;
}

// The scripts run as shipped: a copy of the directory, its figures removed, then
// `cd figures && gnuplot NAME.gp` gives them back.
void ExpectScriptsRun(const std::string& dir, const std::vector<std::string>& names) {
  const std::string copy = dir + "_copy";
  fs::remove_all(copy);
  fs::copy(dir, copy, fs::copy_options::recursive);
  for (const std::string& name : names) {
    fs::remove(copy + "/figures/" + name + ".png");
    const test::CommandResult r = test::RunCommand("cd '" + copy + "/figures' && gnuplot " + name + ".gp");
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.output;
    EXPECT_GT(fs::file_size(copy + "/figures/" + name + ".png"), 1000u) << name;
  }
}

class CommandFigures : public test::TempDirTest {
 protected:
  CommandFigures() : TempDirTest("command_figures") {}
};

TEST_F(CommandFigures, AnalyzeWritesItsStudyAsADirectoryWhoseScriptRuns) {
  if (!report::GnuplotAvailable()) GTEST_SKIP() << "no gnuplot";
  const std::string out = Path("analyze");
  const test::CommandResult r =
      test::RunMjls("analyze --quiet --plants 20 --grid 4,3 --threads 2 --figures '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"data/study_grid.csv", "figures/study_grid.gp", "figures/study_grid.png"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_EQ(Rows(out + "/data/study_grid.csv").size(), 12u);
  // The heatmap reads the data the directory holds, from ../data as shipped.
  EXPECT_NE(ReadText(out + "/figures/study_grid.gp").find("\"../data/study_grid.csv\""), std::string::npos);
  ExpectScriptsRun(out, {"study_grid"});

  const std::string minimal = Path("minimal");
  ASSERT_EQ(test::RunMjls("analyze --quiet --case minimal --plants 20 --threads 2 --figures '" + minimal + "'")
                .exit_code,
            0);
  // One row per perturbed plant (the per-plant radii of the single grid point).
  EXPECT_EQ(Rows(minimal + "/data/study_plants.csv").size(), 20u);
  ExpectScriptsRun(minimal, {"study_plants"});
}

TEST_F(CommandFigures, TuneDrawsTheConvergenceAndTheParametersInsideTheirAxes) {
  if (!report::GnuplotAvailable()) GTEST_SKIP() << "no gnuplot";
  const std::string out = Path("tune");
  const test::CommandResult r = test::RunMjls("tune --quiet --plants 10 --max-evals 12 --validate-plants 0 "
                                              "--threads 2 --out '" + Path("tuned.yaml") + "' --figures '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = Rows(out + "/data/tune_history.csv");
  ASSERT_EQ(rows.size(), 12u);
  // The convergence: every finite objective value and the best-so-far line inside the y range,
  // and the best so far never gets worse (stable-fraction is maximized).
  const auto conv = YRanges(ReadText(out + "/figures/tune_convergence.gp"));
  ASSERT_EQ(conv.size(), 1u);
  double best = -INFINITY;
  for (const auto& row : rows) {
    for (int c : {1, 3}) {
      const double v = std::stod(row[c]);
      if (std::isfinite(v)) {
        EXPECT_GT(v, conv[0].first) << "column " << c;
        EXPECT_LT(v, conv[0].second) << "column " << c;
      }
    }
    const double so_far = std::stod(row[3]);
    if (std::isfinite(so_far)) {
      EXPECT_GE(so_far, best);
      best = so_far;
    }
  }
  // One panel per parameter (LQR's default: Q1..Q4, R), each value within its panel's range.
  const auto panels = YRanges(ReadText(out + "/figures/tune_parameters.gp"));
  ASSERT_EQ(panels.size(), rows[0].size() - 4);
  for (const auto& row : rows)
    for (std::size_t k = 0; k < panels.size(); ++k) {
      const double x = std::stod(row[4 + k]);
      EXPECT_GE(x, panels[k].first) << "parameter " << k;
      EXPECT_LE(x, panels[k].second) << "parameter " << k;
    }
  ExpectScriptsRun(out, {"tune_convergence", "tune_parameters"});
}

TEST_F(CommandFigures, BadCombinationsAreRefusedBeforeAnythingIsWritten) {
  const std::string out = Path("figs");
  test::CommandResult r = test::RunMjls("analyze --quiet --fractions-only --plants 5 --figures '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--figures"), std::string::npos) << r.output;
  // A directory of other files is not replaced.
  fs::create_directories(out);
  Write("figs/keep.txt", "mine");
  r = test::RunMjls("analyze --quiet --plants 5 --grid 2,2 --figures '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(ReadText(out + "/keep.txt"), "mine");
  EXPECT_FALSE(fs::exists(out + "/figures"));
  r = test::RunMjls("tune --quiet --figures '" + out + "' --out '" + Path("t.yaml") + "' --max-evals 2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(Path("t.yaml")));
}

}  // namespace
}  // namespace mjls::apps
