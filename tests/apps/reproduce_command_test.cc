// End-to-end tests of `mjls analyze` and `mjls reproduce` through the binary.

#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "mjls/hri/diagnosis.h"
#include "file_formats.h"
#include "mjls/report/figures.h"
#include "report.h"
#include "test_utils.h"

namespace mjls::apps {
using namespace mjls::report;  // the figures and the report (mjls::report)
namespace {

// A fresh, empty directory for one test.
std::string TempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "mjls_analysis_" + name + "_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// The default scenario made small: 20 plants, a 3×3 grid, a 1 s interaction test.
YAML::Node Small() {
  YAML::Node root = YAML::Load(DefaultScenarioText());
  root["robustness"]["plants_per_mode"] = 20;
  root["robustness"]["grid"] = YAML::Load("[3, 3]");
  root["simulation"]["duration"] = 1.0;
  root["lqr"]["horizon"] = 1500;
  return root;
}

std::string Write(const std::string& dir, const std::string& name, const YAML::Node& root) {
  YAML::Emitter out;
  out << root;
  const std::string path = dir + "/" + name;
  std::ofstream(path) << out.c_str() << "\n";
  return path;
}

// Bad scenarios exit 2, name the key, and write nothing.
TEST(ReproduceCommand, BadScenariosExit2NamingTheKeyAndWriteNothing) {
  const std::string dir = TempDir("bad");
  struct Case {
    std::string name, key;
    void (*edit)(YAML::Node&);
  };
  const std::vector<Case> cases = {
      {"missing_robot_key", "robot.K_s: missing required key", [](YAML::Node& r) { r["robot"].remove("K_s"); }},
      {"negative_inertia", "robot.J_plat: expected a positive number", [](YAML::Node& r) { r["robot"]["J_plat"] = -0.05; }},
      {"non_stochastic", "transition", [](YAML::Node& r) { r["transition"] = YAML::Load("[[0.6, 0.6], [0.4, 0.6]]"); }},
      {"empty_grid", "robustness.grid: expected two integers >= 1", [](YAML::Node& r) { r["robustness"]["grid"] = YAML::Load("[]"); }},
      {"huge_spread", "robustness.relative_std.K_h: expected a relative standard deviation in [0, 10]",
       [](YAML::Node& r) { r["robustness"]["relative_std"]["K_h"] = 1e308; }},
      {"too_many_tests", "expected at most 1e+11",
       [](YAML::Node& r) {
         r["robustness"]["grid"] = YAML::Load("[1000, 1000]");
         r["robustness"]["plants_per_mode"] = 200000;
       }},
      {"huge_grid", "robustness.grid: expected at most 1e+06 points (nK x nB), got 1e+10",
       [](YAML::Node& r) { r["robustness"]["grid"] = YAML::Load("[100000, 100000]"); }},
      {"infinite_weight", "lqr.R: expected a positive finite number", [](YAML::Node& r) { r["lqr"]["R"] = ".inf"; }},
  };
  for (const auto& c : cases) {
    YAML::Node root = Small();
    c.edit(root);
    const std::string path = Write(dir, c.name + ".yaml", root);
    const std::string out = dir + "/out_" + c.name;
    const test::CommandResult r = test::RunMjls("reproduce --quiet --scenario '" + path + "' --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.key), std::string::npos) << c.name << ": " << r.output;
    EXPECT_FALSE(Exists(out + "/report.md")) << c.name;
    EXPECT_FALSE(Exists(out)) << c.name << ": the output directory was created";
    const test::CommandResult a = test::RunMjls("analyze --scenario '" + path + "' --json '" + out + ".json'");
    EXPECT_EQ(a.exit_code, 2) << c.name << ": " << a.output;
    EXPECT_NE(a.output.find(c.key), std::string::npos) << c.name << ": " << a.output;
    EXPECT_FALSE(Exists(out + ".json"));
  }
  const test::CommandResult g = test::RunMjls("analyze --grid 3 --plants 2");
  EXPECT_EQ(g.exit_code, 2) << g.output;
  EXPECT_NE(g.output.find("--grid"), std::string::npos) << g.output;
  // Overrides on the command line are bounded like the file's values.
  const test::CommandResult big = test::RunMjls("analyze --grid 1000,1000 --plants 100000");
  EXPECT_EQ(big.exit_code, 2) << big.output;
  EXPECT_NE(big.output.find("at most 1e+10 tests on the radii path"), std::string::npos) << big.output;
  // --out naming a file is refused before anything is computed.
  const std::string file = dir + "/a_file";
  std::ofstream(file) << "x\n";
  const test::CommandResult o = test::RunMjls("reproduce --quiet --out '" + file + "'");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("is not a directory"), std::string::npos) << o.output;
}

TEST(AnalyzeCommand, WritesJsonAndCsvWithBothCriteria) {
  const std::string dir = TempDir("analyze");
  const std::string path = Write(dir, "small.yaml", Small());
  const test::CommandResult r = test::RunMjls("analyze --scenario '" + path + "' --controller lqr --grid 2,3 --plants 7 --threads 2 --json '" +
                                              dir + "/a.json' --csv '" + dir + "/a.csv'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(Read(dir + "/a.json"));
  EXPECT_EQ(j["study"]["tests"].get<int>(), 42);
  const double pm = j["study"]["per_mode_stable_fraction"].get<double>();
  EXPECT_GE(pm, 0.0);
  EXPECT_LE(pm, 1.0);
  EXPECT_TRUE(j["study"].contains("mss_stable_fraction"));
  EXPECT_EQ(j["study"]["grid_points"].size(), 6u);
  const std::string csv = Read(dir + "/a.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);  // header + 6 points
}

// Progress is only counted and printed: the outputs of a study are the same
// bytes with it (on a pseudo-terminal: the carriage-return line, counted to
// 100 %; in a pipe: one line per phase longer than a second) and without it (--quiet: nothing on
// stderr or stdout). Wall-clock fields aside.
TEST(AnalyzeCommand, ProgressChangesNoResultAndQuietPrintsNothing) {
  const std::string dir = TempDir("progress");
  const std::string path = Write(dir, "small.yaml", Small());
  const std::string base = std::string("'") + MJLS_BINARY + "' analyze --scenario '" + path +
                           "' --grid 3,3 --plants 40 --threads 2 --json '" + dir;
  const test::CommandResult quiet = test::RunCommand(base + "/quiet.json' --quiet");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
  EXPECT_TRUE(quiet.output.empty()) << quiet.output;
  const test::CommandResult piped = test::RunCommand(base + "/piped.json'");
  ASSERT_EQ(piped.exit_code, 0) << piped.output;
  EXPECT_EQ(piped.output.find("mjls analyze: study"), std::string::npos) << "a phase under a second: " << piped.output;
  EXPECT_EQ(piped.output.find('\r'), std::string::npos) << piped.output;
  // A phase that lasts more than a second gets its one plain line (605 000
  // tests on one thread, worst radii only: 0.6 s per 121 000 on the
  // development machine, so about 3 s).
  const test::CommandResult long_piped = test::RunCommand(std::string("'") + MJLS_BINARY + "' analyze --scenario '" +
                                                          path + "' --grid 11,11 --plants 5000 --threads 1");
  ASSERT_EQ(long_piped.exit_code, 0) << long_piped.output;
  EXPECT_NE(long_piped.output.find("mjls analyze: study of 5000 plants x 121 grid points\n"), std::string::npos)
      << long_piped.output;
  EXPECT_EQ(long_piped.output.find('\r'), std::string::npos) << long_piped.output;
  // script(1) gives the command a terminal.
  const test::CommandResult terminal =
      test::RunCommand("script -qec \"" + base + "/terminal.json'\" /dev/null");
  ASSERT_EQ(terminal.exit_code, 0) << terminal.output;
  EXPECT_NE(terminal.output.find("\rmjls analyze: study of 40 plants x 9 grid points: 100 % (40/40 plants)"),
            std::string::npos)
      << terminal.output;
  auto study = [&](const std::string& name) {
    nlohmann::json j = nlohmann::json::parse(Read(dir + "/" + name));
    j.erase("seconds");
    return j.dump();
  };
  EXPECT_EQ(study("piped.json"), study("quiet.json"));
  EXPECT_EQ(study("terminal.json"), study("quiet.json"));
}

// --quiet on the other subcommands: nothing but errors.
TEST(Commands, QuietPrintsNothing) {
  const std::string dir = TempDir("quiet");
  const std::string log = dir + "/log.csv";
  for (const std::string& args :
       {std::string("design '") + MJLS_SOURCE_DIR + "/examples/two_mode_rr.yaml' --method rr --quiet",
        "simulate --log '" + log + "' --quiet", "identify '" + log + "' --quiet",
        std::string("calibrate --no-fit --quiet"), "export --problem '" + dir + "/p.yaml' --quiet",
        "stability '" + dir + "/p.yaml' --gains paper-lqr --quiet"}) {
    const test::CommandResult r = test::RunMjls(args);
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 3) << args << ": " << r.output;
    EXPECT_TRUE(r.output.empty()) << args << ": " << r.output;
  }
}

// --fractions-only: the verdict path gives the same fractions and counts as
// the radii path, and its outputs carry no radii (nor pretend to).
TEST(AnalyzeCommand, FractionsOnlyGivesTheSameVerdictsWithoutRadii) {
  const std::string dir = TempDir("fractions_only");
  const std::string base = "analyze --grid 4,4 --plants 30 --threads 1 ";
  ASSERT_EQ(test::RunMjls(base + "--json '" + dir + "/r.json'").exit_code, 0);
  const test::CommandResult v =
      test::RunMjls(base + "--fractions-only --json '" + dir + "/v.json' --csv '" + dir + "/v.csv'");
  ASSERT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("verdict path"), std::string::npos) << v.output;
  const nlohmann::json r = nlohmann::json::parse(Read(dir + "/r.json"))["study"];
  const nlohmann::json f = nlohmann::json::parse(Read(dir + "/v.json"))["study"];
  for (const char* key : {"per_mode_stable_fraction", "mss_stable_fraction", "per_mode_only", "mss_only", "tests"})
    EXPECT_EQ(f[key], r[key]) << key;
  EXPECT_EQ(f["path"], "verdicts");
  EXPECT_FALSE(f.contains("worst_mss_radius"));
  EXPECT_FALSE(f["grid_points"][0].contains("worst_mss_radius"));
  EXPECT_EQ(Read(dir + "/v.csv").substr(0, 52), "K_v,B_v,per_mode_stable_fraction,mss_stable_fraction");
}

// An output file that cannot be written is the user's error (exit 2, one line
// naming the path), and neither file of a --json/--csv pair is left behind.
TEST(AnalyzeCommand, UnwritableOutputExitsTwoNamingThePathAndWritesNothing) {
  const std::string dir = TempDir("unwritable");
  const std::string json = dir + "/a.json";
  for (const std::string& csv : {std::string("/proc/nope/x.csv"), dir + "/a_directory"}) {
    std::filesystem::create_directories(dir + "/a_directory");
    const test::CommandResult r =
        test::RunMjls("analyze --plants 2 --grid 2,2 --json '" + json + "' --csv '" + csv + "'");
    EXPECT_EQ(r.exit_code, 2) << csv << ": " << r.output;
    EXPECT_NE(r.output.find(csv), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(Exists(json)) << "partial output next to the failed " << csv;
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
  const test::CommandResult r = test::RunMjls("analyze --plants 2 --grid 2,2 --json /proc/nope/x.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/proc/nope/x.json"), std::string::npos) << r.output;
}

// The last cell of the gain rows of one table of report.md ("### <title>").
std::vector<std::string> GainVerdicts(const std::string& report, const std::string& title) {
  std::istringstream in(report.substr(report.find("### " + title)));
  std::vector<std::string> verdicts;
  std::string line;
  std::getline(in, line);  // the title
  while (std::getline(in, line) && verdicts.size() < 8) {
    if (line.rfind("| 1 |", 0) != 0 && line.rfind("| 2 |", 0) != 0) continue;
    const std::string cells = line.substr(0, line.size() - 2);  // drop the closing " |"
    verdicts.push_back(cells.substr(cells.rfind("| ") + 2));
  }
  return verdicts;
}

// report.md says what hri says: the within-rounding verdict of every gain of
// Tables 3 and 5 (against the gains in results.json), and the RR finding.
TEST(ReproduceCommand, ReportStatesTheLibraryVerdicts) {
  const std::string dir = TempDir("verdicts");
  const std::string path = Write(dir, "small.yaml", Small());
  const std::string out = dir + "/out";
  const test::CommandResult r = test::RunMjls("reproduce --quiet --no-figures --scenario '" + path + "' --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string report = Read(out + "/report.md");
  const nlohmann::json j = nlohmann::json::parse(Read(out + "/results.json"));
  const hri::PublishedResults& paper = PaperResults();
  for (const auto& [title, key, published] :
       {std::tuple{"LQR-DMJLS (Table 3)", "lqr", &paper.lqr_gains}, std::tuple{"RR-DMJLS (Table 5)", "rr", &paper.rr_gains}}) {
    const std::vector<std::string> verdicts = GainVerdicts(report, title);
    ASSERT_EQ(verdicts.size(), 8u) << title;
    for (int i = 0; i < 2; ++i)
      for (int c = 0; c < 4; ++c) {
        const bool within = (*published)[i][c].WithinRounding(j[key]["gains"][i][c].get<double>());
        EXPECT_EQ(verdicts[4 * i + c], within ? "yes" : "no") << title << " mode " << i + 1 << " gain " << c;
      }
  }
  EXPECT_EQ(report.find("Largest relative difference"), std::string::npos);
  const hri::Scenario sc = LoadScenario(path);
  const hri::ScenarioDesign design = hri::DesignControllers(sc);
  const hri::DesignDiagnosis d = hri::DiagnoseDesign(design, hri::AnalyzeNominal(sc, design), sc.robustness.tolerance);
  EXPECT_EQ(report.find("have no integral action") != std::string::npos, d.rr_without_integral_action);
  EXPECT_EQ(report.find("already fail on the nominal plant") != std::string::npos, d.rr_unstable_on_nominal);
}

// An --out that cannot be created: exit 2 naming it, before computing, and nothing written.
TEST(ReproduceCommand, UnwritableOutExitsTwoNamingThePath) {
  const std::string dir = TempDir("unwritable_out");
  const std::string path = Write(dir, "small.yaml", Small());
  const test::CommandResult r =
      test::RunMjls("reproduce --quiet --no-figures --scenario '" + path + "' --out /proc/nope/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--out: cannot write /proc/nope/out"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

// A rerun over an earlier run whose figures/ cannot be emptied (immutable: root
// ignores permission bits) is refused before computing: it exited 0 and left the
// old run in a hidden `.out.staging.PID` before.
TEST(ReproduceCommand, AnEarlierRunThatCannotBeRemovedIsRefusedBeforeComputing) {
  const std::string dir = TempDir("stuck_figures");
  const std::string path = Write(dir, "small.yaml", Small());
  const std::string out = dir + "/out";
  const std::string run = "reproduce --quiet --no-figures --scenario '" + path + "' --out '" + out + "'";
  ASSERT_EQ(test::RunMjls(run).exit_code, 0);
  std::filesystem::create_directory(out + "/figures");
  std::ofstream(out + "/figures/old.png") << "old";
  if (std::system(("chattr +i '" + out + "/figures' 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "chattr +i is not available here";
  const test::CommandResult r = test::RunMjls(run);
  std::system(("chattr -R -i '" + dir + "' 2>/dev/null").c_str());  // wherever the figures went
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--out: the earlier run in " + out + " cannot be replaced: cannot create files in " +
                          out + "/figures"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_TRUE(Exists(out + "/figures/old.png"));
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".staging."), std::string::npos) << entry.path();
}

TEST(ReproduceCommand, SmallScenarioEndToEnd) {
  const std::string dir = TempDir("reproduce");
  const std::string path = Write(dir, "small.yaml", Small());
  const std::string out = dir + "/out";
  const test::CommandResult r = test::RunMjls("reproduce --quiet --threads 2 --scenario '" + path + "' --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(r.output.empty()) << "--quiet printed: " << r.output;
  for (const char* f : {"report.md", "results.json", "scenario.yaml", "data/lqr_variable_grid.csv",
                        "data/interaction.csv"})
    EXPECT_TRUE(Exists(out + "/" + f)) << f;
  const nlohmann::json j = nlohmann::json::parse(Read(out + "/results.json"));
  ASSERT_EQ(j["lqr"]["gains"].size(), 2u);
  EXPECT_EQ(j["lqr"]["gains"][0].size(), 4u);
  EXPECT_EQ(j["lqr"]["horizon"].get<int>(), 1500);
  EXPECT_EQ(j["rr"]["gains"].size(), 2u);
  EXPECT_TRUE(j["rr"].contains("mu"));
  for (const char* c : {"lqr", "rr"})
    for (const char* k : {"minimal", "variable", "mss_minimal", "mss_variable", "variable_torque", "mss_variable_torque"}) {
      ASSERT_TRUE(j["robustness"][c].contains(k)) << c << "." << k;
      const double f = j["robustness"][c][k].get<double>();
      EXPECT_GE(f, 0.0);
      EXPECT_LE(f, 1.0);
    }
  // K_r, B_r are numbers, or null when the simulated loop diverged (reported by "finite").
  ASSERT_TRUE(j["interaction"].contains("K_r"));
  ASSERT_TRUE(j["interaction"].contains("B_r"));
  if (j["interaction"]["finite"].get<bool>()) {
    EXPECT_TRUE(j["interaction"]["K_r"].is_number());
    EXPECT_TRUE(j["interaction"]["B_r"].is_number());
  } else {
    EXPECT_TRUE(j["interaction"]["K_r"].is_null());
  }
  EXPECT_TRUE(j["interaction"]["lqr"].contains("force"));
  EXPECT_TRUE(j["interaction"]["lqr"].contains("torque"));
  // The shipped tuned designs, on this run's plants: more MSS-stable tests than
  // the paper's LQR-DMJLS design, with the force bandwidth kept.
  ASSERT_EQ(j["tuned"].size(), 2u);
  for (const auto& t : j["tuned"]) {
    ASSERT_TRUE(t["applicable"].get<bool>()) << t.dump();
    EXPECT_GT(t["mss_stable_fraction"].get<double>(), j["robustness"]["lqr"]["mss_variable"].get<double>() + 0.1);
    for (const auto& b : t["bandwidth"]) EXPECT_GT(b["ratio"].get<double>(), 0.75);
  }
  const std::string report = Read(out + "/report.md");
  EXPECT_NE(report.find("## 8. Tuned designs"), std::string::npos);
  for (const char* s : {"49.16", "239.8", "80.98", "49.47", "2.97", "Table 3", "Table 5", "mean-square"})
    EXPECT_NE(report.find(s), std::string::npos) << s;
  // The effective scenario reproduces the run: same gains from it.
  const hri::Scenario again = LoadScenario(out + "/scenario.yaml");
  EXPECT_EQ(again.robustness.plants_per_mode, 20);
  EXPECT_EQ(again.lqr.horizon, 1500);
  if (GnuplotAvailable()) {
    for (const char* f : {"figures/fig3b_lqr_variable.png", "figures/fig4b_rr_variable.png",
                          "figures/fig5_interaction.png", "figures/radius_histograms.png"}) {
      const std::string png = Read(out + "/" + f);
      ASSERT_GT(png.size(), 8u) << f;
      EXPECT_EQ(png.substr(1, 3), "PNG") << f;
    }
  }
}

// Two runs (1 and 2 threads) give the same report.md and results.json byte for
// byte: run times and threads are only in timing.json (and on stderr). Run on
// the small scenario with a 2 s interaction test, long enough for today's RR
// run to diverge, so that every section, the scoreboard and the warnings are
// exercised.
TEST(ReproduceCommand, TwoRunsGiveByteIdenticalReportAndResults) {
  const std::string dir = TempDir("twice");
  YAML::Node small = Small();
  small["simulation"]["duration"] = 2.0;
  const std::string path = Write(dir, "small.yaml", small);
  std::string report[2], results[2];
  for (int k = 0; k < 2; ++k) {
    const std::string out = dir + "/out" + std::to_string(k);
    const test::CommandResult r = test::RunMjls("reproduce --quiet --no-figures --threads " + std::to_string(k + 1) +
                                                " --scenario '" + path + "' --out '" + out + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    report[k] = Read(out + "/report.md");
    results[k] = Read(out + "/results.json");
    const nlohmann::json timing = nlohmann::json::parse(Read(out + "/timing.json"));
    EXPECT_GT(timing["seconds"].get<double>(), 0.0);
    EXPECT_EQ(timing["threads"].get<int>(), k + 1);
  }
  ASSERT_FALSE(report[0].empty());
  EXPECT_TRUE(report[0] == report[1]) << "report.md differs between two runs";
  EXPECT_TRUE(results[0] == results[1]) << "results.json differs between two runs";
  const nlohmann::json j = nlohmann::json::parse(results[0]);
  EXPECT_FALSE(j.contains("seconds"));
  EXPECT_FALSE(j.contains("threads"));

  // The scoreboard opens the report: one row per published number (16 gains,
  // 4 fractions, K_r, B_r) and the four fractions with the published gains.
  const std::string& md = report[0];
  ASSERT_NE(md.find("## Scoreboard"), std::string::npos);
  EXPECT_LT(md.find("## Scoreboard"), md.find("## 1. Inputs"));
  ASSERT_EQ(j["scoreboard"].size(), 26u);
  for (const auto& row : j["scoreboard"]) {
    const std::string verdict = row["verdict"];
    EXPECT_TRUE(verdict == "reproduced" || verdict == "differs" || verdict == "not reproducible from the text")
        << verdict;
    EXPECT_NE(md.find("| " + row["number"].get<std::string>() + " | "), std::string::npos) << row.dump();
    if (verdict == "not reproducible from the text")
      EXPECT_EQ(row["detail"].get<std::string>().rfind("needs Table I", 0), 0u) << row.dump();
  }
  EXPECT_EQ(md.find("Largest relative difference"), std::string::npos);
  // Table 3 printed with its digits, and the gains within rounding say so (no relative difference).
  EXPECT_NE(md.find("| LQR K2, mode 1 | Table 3 | -5.60 |"), std::string::npos);

  // A diverged run says when, in the report and results.json; not "nan".
  const nlohmann::json& interaction = j["interaction"];
  ASSERT_TRUE(interaction.contains("diverged_at"));
  ASSERT_FALSE(interaction["diverged_at"].is_null()) << "the small scenario's RR run no longer diverges";
  const double t = interaction["diverged_at"].get<double>();
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 2.0);
  EXPECT_TRUE(interaction["K_r"].is_null());
  EXPECT_NE(md.find("diverged at t = " + Format(t, 3) + " s"), std::string::npos);
  EXPECT_TRUE(interaction["lqr"]["force"]["diverged_at"].is_null());
  const std::string scoreboard = md.substr(0, md.find("## 1. Inputs"));
  EXPECT_EQ(scoreboard.find("nan"), std::string::npos) << scoreboard;

  // Our RR design fails on its own nominal plant: flagged in the report and results.json.
  const hri::Scenario sc = LoadScenario(path);
  const hri::ScenarioDesign design = hri::DesignControllers(sc);
  const hri::DesignDiagnosis d = hri::DiagnoseDesign(design, hri::AnalyzeNominal(sc, design), sc.robustness.tolerance);
  ASSERT_TRUE(d.rr_unstable_on_nominal);
  EXPECT_NE(scoreboard.find("RR-DMJLS (our design) does not stabilize its own nominal plant"), std::string::npos);
  bool flagged = false;
  for (const auto& w : j["warnings"]) flagged |= w.get<std::string>().find("does not stabilize") != std::string::npos;
  EXPECT_TRUE(flagged);

  // The published gains: both tables, both cases, both criteria, equal to
  // `analyze --gains` on the same scenario (the same plants and grid).
  ASSERT_NE(md.find("## 4. The published gains on our robot"), std::string::npos);
  for (const char* table : {"lqr", "rr"}) {
    for (const char* c : {"minimal", "variable"}) {
      const std::string json = dir + "/" + table + "_" + c + ".json";
      const test::CommandResult a = test::RunMjls("analyze --fractions-only --scenario '" + path + "' --gains paper-" +
                                                  table + " --case " + c + " --json '" + json + "'");
      ASSERT_EQ(a.exit_code, 0) << a.output;
      const nlohmann::json study = nlohmann::json::parse(Read(json))["study"];
      const nlohmann::json& ours = j["published_gains"][table];
      EXPECT_EQ(ours[c].get<double>(), study["per_mode_stable_fraction"].get<double>()) << table << " " << c;
      EXPECT_EQ(ours[std::string("mss_") + c].get<double>(), study["mss_stable_fraction"].get<double>())
          << table << " " << c;
    }
  }
}

// `analyze --gains`: the published tables by name, a gains file and the JSON
// of `mjls design` as is; the same gains give the same study.
TEST(AnalyzeCommand, GainsFromTablesAndFiles) {
  const std::string dir = TempDir("gains");
  const std::string base = "analyze --fractions-only --plants 5 --grid 3,3 --gains ";
  ASSERT_EQ(test::RunMjls(base + "paper-lqr --json '" + dir + "/table.json'").exit_code, 0);
  const nlohmann::json table = nlohmann::json::parse(Read(dir + "/table.json"));
  EXPECT_EQ(table["controller"], "given");
  EXPECT_EQ(table["gains_source"], "paper-lqr");
  const std::vector<Eigen::MatrixXd> K = PublishedGains(core::DesignMethod::kLqr);
  ASSERT_EQ(table["gains"].size(), K.size());
  for (std::size_t i = 0; i < K.size(); ++i)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(table["gains"][i][c].get<double>(), K[i](0, c));
  // The same gains as a YAML file, as the JSON of `design` (modes[].K), and the
  // analyze output itself (it has "gains").
  std::ofstream(dir + "/g.yaml") << "gains:\n  - [-0.07, -5.60, -0.33, 239.8]\n  - [-0.04, -2.78, 0.18, 147.0]\n";
  std::ofstream(dir + "/design.json")
      << R"({"method": "lqr", "converged": true, "modes": [{"K": [[-0.07, -5.60, -0.33, 239.8]], "P": [[1]]},)"
      << R"( {"K": [[-0.04, -2.78, 0.18, 147.0]], "P": [[1]]}], "mu": null})";
  for (const std::string file : {dir + "/g.yaml", dir + "/design.json", dir + "/table.json"}) {
    ASSERT_EQ(test::RunMjls(base + "'" + file + "' --json '" + dir + "/f.json'").exit_code, 0) << file;
    const nlohmann::json f = nlohmann::json::parse(Read(dir + "/f.json"));
    EXPECT_EQ(f["gains"], table["gains"]) << file;
    EXPECT_EQ(f["study"], table["study"]) << file;
  }
  // Table 5 is another controller.
  ASSERT_EQ(test::RunMjls(base + "paper-rr --json '" + dir + "/rr.json'").exit_code, 0);
  EXPECT_NE(nlohmann::json::parse(Read(dir + "/rr.json"))["gains"], table["gains"]);
}

// Bad gains: exit 2, one line naming the field, nothing written.
TEST(AnalyzeCommand, BadGainsExitTwoNamingTheFieldAndWriteNothing) {
  const std::string dir = TempDir("bad_gains");
  const std::string three_state = dir + "/three.json";
  ASSERT_EQ(test::RunMjls("design '" + std::string(MJLS_SOURCE_DIR) + "/examples/two_mode_rr.yaml' --method rr --json '" +
                          three_state + "'")
                .exit_code,
            0);
  struct Case {
    std::string name, text, expected;
  };
  const std::vector<Case> cases = {
      {"no gains", "gain: [[1, 2, 3, 4], [1, 2, 3, 4]]\n", "gains: missing required key"},
      {"one mode", "gains: [[1, 2, 3, 4]]\n", "gains: expected 2 gains"},
      {"short row", "gains: [[1, 2, 3, 4], [1, 2, 3]]\n", "gains[2]: expected 1x4"},
      {"not a number", "gains: [[1, 2, x, 4], [1, 2, 3, 4]]\n", "gains[1][3]: expected a number"},
      {"not a list", "gains: 3\n", "gains: expected a list"},
      {"mode without K", "modes: [{K: [[1, 2, 3, 4]]}, {P: [[1]]}]\n", "modes[2].K: missing required key"},
  };
  for (const Case& c : cases) {
    const std::string file = dir + "/bad.yaml";
    std::ofstream(file) << c.text;
    const std::string json = dir + "/out.json";
    const test::CommandResult r = test::RunMjls("analyze --plants 2 --grid 2,2 --gains '" + file + "' --json '" + json + "'");
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << c.name << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.name << ": " << r.output;
    EXPECT_FALSE(Exists(json)) << c.name;
  }
  // The design JSON of a 3-state problem: the size check names the field.
  const test::CommandResult r = test::RunMjls("analyze --plants 2 --grid 2,2 --gains '" + three_state + "' --json '" +
                                              dir + "/out.json'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("modes[1].K: expected 1x4"), std::string::npos) << r.output;
  EXPECT_FALSE(Exists(dir + "/out.json"));
  for (const std::string args : {"--gains '" + dir + "/missing.yaml'", std::string("--gains paper-lqr --controller rr")}) {
    const test::CommandResult m = test::RunMjls("analyze --plants 2 --grid 2,2 " + args + " --json '" + dir + "/out.json'");
    EXPECT_EQ(m.exit_code, 2) << args << ": " << m.output;
    EXPECT_FALSE(Exists(dir + "/out.json")) << args;
  }
}

// The figure scripts run as shipped: from OUT/figures, reading ../data, they
// regenerate each figure (here as SVG, the vector format for papers).
TEST(ReproduceCommand, SvgFiguresAndTheirScriptsRunFromTheirFolder) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot not on PATH";
  const std::string dir = TempDir("svg");
  const std::string path = Write(dir, "small.yaml", Small());
  const std::string out = dir + "/out";
  const test::CommandResult r =
      test::RunMjls("reproduce --quiet --format svg --scenario '" + path + "' --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  int scripts = 0;
  for (const auto& entry : std::filesystem::directory_iterator(out + "/figures")) {
    if (entry.path().extension() != ".gp") continue;
    ++scripts;
    const std::string figure = entry.path().stem().string() + ".svg";
    const std::string svg = Read(out + "/figures/" + figure);
    EXPECT_NE(svg.find("<svg"), std::string::npos) << figure;
    std::filesystem::remove(out + "/figures/" + figure);
    const test::CommandResult g =
        test::RunCommand("cd '" + out + "/figures' && gnuplot '" + entry.path().filename().string() + "'");
    EXPECT_EQ(g.exit_code, 0) << entry.path() << ": " << g.output;
    EXPECT_EQ(Read(out + "/figures/" + figure), svg) << figure << " not regenerated as shipped";
  }
  EXPECT_EQ(scripts, 8);
  EXPECT_FALSE(Exists(out + "/figures/fig5_interaction.png"));
}

// gnuplot runs without a shell: an apostrophe and a command in TMPDIR (where
// the figures are rendered) neither break the run nor execute; PDF output.
TEST(ReproduceCommand, ShellTextInTmpdirIsNotExecuted) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot not on PATH";
  const std::string dir = TempDir("tmpdir_quote");
  const std::string marker = dir + "/injected";
  const std::string tmp = dir + "/q'; touch " + marker + "; echo '";
  std::filesystem::create_directories(tmp);
  const std::string path = Write(dir, "small.yaml", Small());
  const std::string out = dir + "/out";
  // The shell of the test harness gets TMPDIR double-quoted (it has no " or $).
  const test::CommandResult r = test::RunCommand("TMPDIR=\"" + tmp + "\" '" MJLS_BINARY "' reproduce --quiet --format pdf "
                                                 "--scenario '" + path + "' --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(Exists(marker)) << "a command in TMPDIR was executed";
  EXPECT_EQ(Read(out + "/figures/fig3b_lqr_variable.pdf").substr(0, 5), "%PDF-");
  EXPECT_EQ(Read(out + "/figures/fig5_interaction.pdf").substr(0, 5), "%PDF-");
}

// --format accepts png, svg, pdf only: exit 2 naming the flag, nothing written.
TEST(ReproduceCommand, UnknownFigureFormatExitsTwo) {
  const std::string dir = TempDir("bad_format");
  const test::CommandResult r = test::RunMjls("reproduce --format jpeg --out '" + dir + "/out'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--format"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

}  // namespace
}  // namespace mjls::apps
