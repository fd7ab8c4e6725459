// `mjls tune` through the binary: the tuned scenario is accepted by analyze and
// reproduces the reported numbers, bad input exits 2 writing nothing, an
// infeasible start exits 3 writing only the history, resume replays.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "test_utils.h"

namespace mjls {
namespace {

namespace fs = std::filesystem;
using test::RunMjls;

// A small study so that a tuning run takes a second: 6 plants, 5 × 5 grid.
const char* kSmall = "--plants 6 --threads 2";

class TuneCommandTest : public test::TempDirTest {
 protected:
  TuneCommandTest() : TempDirTest("tune_test") {}
  void SetUp() override {
    TempDirTest::SetUp();
    // The default scenario with a 5 × 5 grid.
    const auto r = RunMjls("reproduce --help");  // the binary runs
    ASSERT_EQ(r.exit_code, 0);
    YAML::Node sc = YAML::LoadFile(std::string(MJLS_SOURCE_DIR) + "/scenarios/srpar_paper.yaml");
    sc["robustness"]["grid"][0] = 5;
    sc["robustness"]["grid"][1] = 5;
    std::ofstream(Path("scenario.yaml")) << sc;
  }
  nlohmann::json Json(const std::string& name) const {
    std::ifstream in(Path(name));
    return nlohmann::json::parse(in);
  }
  std::string Base() const { return "tune --scenario '" + Path("scenario.yaml") + "' " + kSmall + " "; }
};

TEST_F(TuneCommandTest, TunedScenarioIsSelfContainedAndAnalyzeAgrees) {
  // RR near its LQR limit (a small uncertainty scale), tuning the scale and R.
  const auto r = RunMjls(Base() + "--controller rr --parameters uncertainty_scale,R "
                         "--bounds uncertainty_scale=1e-9:1e-5 --validate-plants 6 --max-evals 12 --out '" + Path("tuned.yaml") + "' --json '" +
                         Path("tuned.json") + "' --history '" + Path("h.csv") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = Json("tuned.json");
  EXPECT_EQ(j["controller"], "rr");
  EXPECT_LE(j["evaluations"].get<int>(), 12);
  ASSERT_EQ(j["bandwidth"].size(), 2u);
  for (const auto& b : j["bandwidth"]) {
    EXPECT_GE(b["ratio"].get<double>(), 0.805);  // floor + margin
    EXPECT_LE(std::abs(b["dc_gain"].get<double>() - 1.0), 0.045);
  }
  // The RR uncertainty is written as explicit matrices with the scale applied.
  const YAML::Node tuned = YAML::LoadFile(Path("tuned.yaml"));
  ASSERT_TRUE(tuned["rr"]["uncertainty"].IsSequence());
  EXPECT_FALSE(tuned["rr"]["uncertainty_scale"]);
  // The tuned file records its controller: analyze studies it without being told
  // (it studied LQR-DMJLS before), and the interaction run uses it.
  EXPECT_EQ(tuned["controller"].as<std::string>(), "rr");
  EXPECT_EQ(tuned["simulation"]["controller"].as<std::string>(), "rr");
  // analyze on the tuned file, same plants: the same fraction as the tuner's validation.
  const auto a = RunMjls("analyze --scenario '" + Path("tuned.yaml") + "' --plants 6 --json '" +
                         Path("analyze.json") + "'");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const nlohmann::json an = Json("analyze.json");
  EXPECT_EQ(an["controller"], "rr");
  EXPECT_DOUBLE_EQ(an["study"]["mss_stable_fraction"].get<double>(),
                   j["validation"]["best"]["mss_stable_fraction"].get<double>())
      << an.dump(1).substr(0, 2000);
  // One history row per evaluation, plus the header.
  std::ifstream h(Path("h.csv"));
  int lines = 0;
  for (std::string line; std::getline(h, line);) ++lines;
  EXPECT_EQ(lines, j["evaluations"].get<int>() + 2);  // the fingerprint, the header, one row each
}

TEST_F(TuneCommandTest, ResumeReplaysTheHistoryAndEndsLikeAnUninterruptedRun) {
  const std::string common = Base() + "--max-evals 14 --validate-plants 0 ";
  ASSERT_EQ(RunMjls(common + "--out '" + Path("a.yaml") + "' --json '" + Path("a.json") + "'").exit_code, 0);
  const auto part = RunMjls(Base() + "--max-evals 6 --validate-plants 0 --out '" + Path("p.yaml") + "' --history '" +
                            Path("p.csv") + "'");
  ASSERT_EQ(part.exit_code, 0) << part.output;
  const auto r = RunMjls(common + "--resume '" + Path("p.csv") + "' --out '" + Path("b.yaml") + "' --json '" +
                         Path("b.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json a = Json("a.json"), b = Json("b.json");
  EXPECT_EQ(b["replayed"].get<int>(), 6);
  EXPECT_EQ(a["best"], b["best"]);
  EXPECT_EQ(a["evaluations"], b["evaluations"]);
  EXPECT_EQ(a["gains"], b["gains"]);
  std::ifstream ya(Path("a.yaml")), yb(Path("b.yaml"));
  std::stringstream sa, sb;
  sa << ya.rdbuf();
  sb << yb.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
}

// "Which virtual impedance is safe for this person": the margin at the best
// (K_v, B_v) with K_v at least the target. "Best >= initial" would hold by
// construction (the best starts as the start); instead the result is judged by
// an independent grid search: `mjls analyze` over K_v in [60, 100] x B_v in
// [0, 20] (5 x 11 points, the same 6 plants) finds a margin above the start's
// (so the start is known not to be optimal: at K_v = 60, B_v = 2 beats B_v = 1),
// and the tuned point must be at least as good as the grid's best (measured:
// 0.07391 tuned, 0.07387 grid at B_v = 2, 0.06304 start) and equal to analyze's
// margin at the tuned point. A tuner that returned the start fails.
TEST_F(TuneCommandTest, ImpedanceMarginBeatsAGridSearchAndTheStart) {
  const auto r = RunMjls(Base() + "--objective impedance-margin --target-stiffness 60 --max-evals 25 "
                         "--validate-plants 0 --out '" + Path("imp.yaml") + "' --json '" + Path("imp.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = Json("imp.json");
  const double K_v = j["best"]["parameters"]["K_v"].get<double>(), B_v = j["best"]["parameters"]["B_v"].get<double>();
  EXPECT_GE(K_v, 60.0);
  EXPECT_LE(B_v, 20.0);
  const YAML::Node tuned = YAML::LoadFile(Path("imp.yaml"));
  EXPECT_DOUBLE_EQ(tuned["impedance"]["K_v"].as<double>(), K_v);

  // analyze on a grid (and at the tuned point): margin = 1 − worst mean-square radius over the plants.
  auto margins = [&](double kv_lo, double kv_hi, double bv_lo, double bv_hi, int nK, int nB) {
    YAML::Node sc = YAML::LoadFile(Path("scenario.yaml"));
    sc["robustness"]["K_v"][0] = kv_lo;
    sc["robustness"]["K_v"][1] = kv_hi;
    sc["robustness"]["B_v"][0] = bv_lo;
    sc["robustness"]["B_v"][1] = bv_hi;
    std::ofstream(Path("grid.yaml")) << sc;
    const auto a = RunMjls("analyze --scenario '" + Path("grid.yaml") + "' " + kSmall + " --grid " +
                           std::to_string(nK) + "," + std::to_string(nB) + " --json '" + Path("grid.json") + "'");
    EXPECT_EQ(a.exit_code, 0) << a.output;
    const nlohmann::json study = Json("grid.json")["study"];
    std::vector<double> out;
    for (const auto& p : study["grid_points"]) out.push_back(1.0 - p["worst_mss_radius"].get<double>());
    return out;
  };
  const std::vector<double> grid = margins(60.0, 100.0, 0.0, 20.0, 5, 11);
  ASSERT_EQ(grid.size(), 55u);
  const double grid_best = *std::max_element(grid.begin(), grid.end());
  const double initial = j["initial"]["value"].get<double>(), best = j["best"]["value"].get<double>();
  EXPECT_GT(grid_best, initial + 5e-3) << "the start is not optimal";
  EXPECT_GE(best, grid_best) << "the tuner found less than a 5 x 11 grid search";
  const std::vector<double> at_best = margins(K_v, K_v, B_v, B_v, 1, 1);
  ASSERT_EQ(at_best.size(), 1u);
  EXPECT_NEAR(best, at_best[0], 1e-12);
}

TEST_F(TuneCommandTest, BadInputExitsTwoWithOneLineAndWritesNothing) {
  // A history of the same problem with --kv-min 10: not resumable with 20.
  ASSERT_EQ(RunMjls(Base() + "--max-evals 2 --validate-plants 0 --out '" + Path("p.yaml") + "' --history '" +
                    Path("p.csv") + "'").exit_code, 0);
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"--parameters Q1,P9", "--parameters: unknown parameter 'P9'"},
      {"--bounds R=2:1", "--bounds R: expected LO < HI"},
      {"--bounds R=1", "expected NAME=LO:HI"},
      {"--bounds mu=1:2", "--bounds mu: not among the tuned parameters"},
      {"--max-evals 0", "--max-evals: expected an integer >= 1"},
      {"--optimizer nlopt:LN_FOO", "--optimizer: expected one of"},
      {"--optimizer ipopt", "--optimizer: ipopt needs a smooth objective"},
      {"--objective fastest", "--objective: expected"},
      {"--parameters mu", "a parameter of RR-DMJLS"},
      {"--objective worst-radius --kv-min 1000", "kv_min"},
      {"--target-stiffness 50", "--target-stiffness: needs K_v"},
      {"--objective impedance-margin --target-stiffness 500", "below K_v's upper bound"},
      {"--resume '" + std::string(MJLS_SOURCE_DIR) + "/README.md'", "expected the header"},
      {"--kv-min 20 --resume '" + Path("p.csv") + "'", "written for another problem"},
      // Values that used to be taken silently as "not given".
      {"--parameters ''", "--parameters: expected at least one parameter"},
      {"--validate-plants -1", "--validate-plants: expected an integer >= 0"},
      {"--objective impedance-margin --target-stiffness -5", "--target-stiffness: expected a finite number >= 0"},
      {"--bounds R=1:2 --bounds R=0.5:3", "--bounds R: given twice"},
  };
  for (const Case& c : cases) {
    const auto r = RunMjls(Base() + c.args + " --out '" + Path("t.yaml") + "' --json '" + Path("t.json") + "'");
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(Path("t.yaml"))) << c.args;
    EXPECT_FALSE(fs::exists(Path("t.json"))) << c.args;
  }
}

TEST_F(TuneCommandTest, InfeasibleStartWithNoFeasiblePointExitsThreeAndKeepsOnlyTheHistory) {
  // A floor of 5 × the reference bandwidth: nothing within the bounds holds it.
  const auto r = RunMjls(Base() + "--bandwidth-floor 5 --max-evals 8 --out '" + Path("t.yaml") + "' --json '" +
                         Path("t.json") + "' --history '" + Path("h.csv") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("no design holding the performance floor"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(Path("t.yaml")));
  EXPECT_FALSE(fs::exists(Path("t.json")));
  EXPECT_TRUE(fs::exists(Path("h.csv")));
}

// --history is an output: it may not be an input (it destroyed the scenario),
// and a history that cannot be written is an error, not a silent cut.
TEST_F(TuneCommandTest, HistoryIsAnOutputWhoseWriteErrorsAreReported) {
  std::ifstream original(Path("scenario.yaml"));
  const std::string before((std::istreambuf_iterator<char>(original)), std::istreambuf_iterator<char>());
  const auto same = RunMjls(Base() + "--max-evals 2 --out '" + Path("t.yaml") + "' --history '" +
                            Path("scenario.yaml") + "'");
  EXPECT_EQ(same.exit_code, 2) << same.output;
  EXPECT_NE(same.output.find("--history"), std::string::npos) << same.output;
  std::ifstream after(Path("scenario.yaml"));
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(after)), std::istreambuf_iterator<char>()), before);
  EXPECT_FALSE(fs::exists(Path("t.yaml")));

  // A full device: the header cannot be written, nothing is computed.
  const auto full = RunMjls(Base() + "--max-evals 2 --out '" + Path("t.yaml") + "' --history /dev/full");
  EXPECT_EQ(full.exit_code, 2) << full.output;
  EXPECT_NE(full.output.find("--history /dev/full: writing failed after 0 row(s)"), std::string::npos) << full.output;
  EXPECT_FALSE(fs::exists(Path("t.yaml")));

  // A file-size limit (8 KiB; SIGXFSZ ignored, so writes fail with EFBIG) cuts the
  // history after a few rows: the run ends, writes its results, and exits 2.
  const auto cut = test::RunCommand("bash -c \"trap '' XFSZ; ulimit -f 8; '" MJLS_BINARY "' " + Base() +
                                    "--max-evals 40 --validate-plants 0 --out '" + Path("t.yaml") + "' --history '" +
                                    Path("h.csv") + "'\"");
  EXPECT_EQ(cut.exit_code, 2) << cut.output;
  EXPECT_NE(cut.output.find("the history is incomplete"), std::string::npos) << cut.output;
  EXPECT_TRUE(fs::exists(Path("t.yaml")));
  EXPECT_LE(fs::file_size(Path("h.csv")), 8192u);
}


// Log-scale bounds as wide as a double allows: the search starts at the
// scenario's value (upper / lower = 1e400 overflowed, and it started at 1e-200).
TEST_F(TuneCommandTest, VeryWideLogBoundsStartAtTheScenariosValue) {
  const auto r = RunMjls(Base() + "--parameters Q1,R --bounds Q1=1e-200:1e200 --max-evals 3 --validate-plants 0 "
                         "--out '" + Path("t.yaml") + "' --json '" + Path("t.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double q1 = YAML::LoadFile(Path("scenario.yaml"))["lqr"]["Q_diag"][0].as<double>();
  const double start = Json("t.json")["initial"]["parameters"]["Q1"].get<double>();
  EXPECT_NEAR(start, q1, 1e-9 * q1);
}

// A history's rows carry a check value of their text: a value changed by hand is refused
// with one line naming the line (it was replayed as data before, e.g. an edited objective), and
// a history of an older mjls (no check column) is refused as such, not read unverified.
TEST_F(TuneCommandTest, ResumeRefusesAHistoryEditedByHandOrWithoutCheckValues) {
  ASSERT_EQ(RunMjls(Base() + "--max-evals 3 --validate-plants 0 --quiet --out '" + Path("p.yaml") + "' --history '" +
                    Path("p.csv") + "'").exit_code, 0);
  const auto edit = [&](const std::string& awk, const std::string& name) {
    const auto r = test::RunCommand("awk -F, 'BEGIN { OFS = \",\" } " + awk + " { print }' '" + Path("p.csv") +
                                    "' > '" + Path(name) + "'");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return Path(name);
  };
  struct Case {
    std::string history, message;
  };
  const std::vector<Case> cases = {
      // Row 2's objective (column 7: eval, Q1..Q4, R, objective) raised by 0.125.
      {edit("NR == 4 { $7 = $7 + 0.125 }", "objective.csv"),
       "--resume " + Path("objective.csv") + ": line 4: the row does not match its check value"},
      {edit("NR == 3 { $2 = $2 \"1\" }", "x.csv"), "--resume " + Path("x.csv") + ": line 3: the row does not match"},
      {edit("NR >= 2 { $NF = \"\"; sub(/,$/, \"\") }", "old.csv"),
       "--resume " + Path("old.csv") + ": line 2: a history of an older mjls, whose rows carry no check value"},
  };
  for (const Case& c : cases) {
    const auto r = RunMjls(Base() + "--max-evals 4 --validate-plants 0 --resume '" + c.history + "' --out '" +
                           Path("t.yaml") + "'");
    EXPECT_EQ(r.exit_code, 2) << c.history << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(Path("t.yaml"))) << c.history;
  }
  // The history as written resumes.
  const auto ok = RunMjls(Base() + "--max-evals 4 --validate-plants 0 --quiet --resume '" + Path("p.csv") + "' --out '" +
                          Path("t.yaml") + "'");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

// SIGINT inside one long evaluation (30000 plants per mode of the tuning study, seconds each) is
// honoured within about a second: the study stops at its next plant, tune writes the best design
// so far (the first evaluation's) and exits 3; the abandoned evaluation leaves no history row.
// Before, the signal was looked at between evaluations only, so the second evaluation ran to its end.
// Interrupted in the first evaluation, there is nothing to write: exit 3, one line, no output.
TEST_F(TuneCommandTest, AnInterruptInsideALongEvaluationIsHonouredWithinASecond) {
  const auto interrupted = [&](const std::string& name, int rows) {
    const std::string history = Path(name + ".csv");
    // Wait for `rows` history rows (+ the two header lines), then SIGINT; print the seconds from the signal to the exit.
    return test::RunCommand(
        "'" MJLS_BINARY "' tune --scenario '" + Path("scenario.yaml") + "' --plants 30000 --threads 2 --max-evals 3 "
        "--validate-plants 0 --quiet --out '" + Path(name + ".yaml") + "' --history '" + history + "' 2>&1 & pid=$!; "
        "while [ \"$(cat '" + history + "' 2>/dev/null | wc -l)\" -lt " + std::to_string(rows + 2) + " ]; do "
        "sleep 0.05; done; sleep 0.3; start=$(date +%s.%N); kill -INT $pid; wait $pid; status=$?; "
        "echo \"exit=$status after $(awk \"BEGIN { print $(date +%s.%N) - $start }\") s\"");
  };
  const auto seconds = [](const std::string& output) {
    const std::size_t at = output.find(" after ");
    return at == std::string::npos ? 1e9 : std::stod(output.substr(at + 7));
  };
  const auto second = interrupted("second", 1);
  EXPECT_NE(second.output.find("interrupted; the best design so far was written"), std::string::npos)
      << second.output;
  EXPECT_NE(second.output.find("exit=3 "), std::string::npos) << second.output;
  EXPECT_LT(seconds(second.output), 1.5) << second.output;
  EXPECT_TRUE(fs::exists(Path("second.yaml")));
  std::ifstream h(Path("second.csv"));
  int lines = 0;
  for (std::string line; std::getline(h, line);) ++lines;
  EXPECT_EQ(lines, 3);  // the fingerprint, the header, the first evaluation's row

  const auto first = interrupted("first", 0);
  EXPECT_NE(first.output.find("interrupted during the first evaluation (the start): no design to write"),
            std::string::npos) << first.output;
  EXPECT_NE(first.output.find("exit=3 "), std::string::npos) << first.output;
  EXPECT_LT(seconds(first.output), 1.5) << first.output;
  EXPECT_FALSE(fs::exists(Path("first.yaml")));
}

}  // namespace
}  // namespace mjls
