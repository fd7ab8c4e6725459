// `mjls identify` and `mjls simulate --log` through the binary: exit codes,
// messages naming line and column, no output on failure, the JSON schema.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "test_utils.h"

namespace {

namespace fs = std::filesystem;
using mjls::test::RunMjls;

const std::string kScenario = std::string(MJLS_SOURCE_DIR) + "/scenarios/identification_example.yaml";

class IdentifyCommand : public mjls::test::TempDirTest {
 protected:
  IdentifyCommand() : TempDirTest("identify") {}
};

TEST_F(IdentifyCommand, SimulateThenIdentifyWritesTheJsonSchemaAndAScenario) {
  const auto sim = RunMjls("simulate --scenario '" + kScenario + "' --log '" + Path("a.csv") +
                           "' --duration 20 --seed 5 --encoder-counts 16384 --force-noise 1 "
                           "--outlier-rate 0.005 --gaps 1");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const auto run = RunMjls("identify '" + Path("a.csv") + "' --scenario '" + kScenario +
                           "' --json '" + Path("out.json") + "' --scenario-out '" +
                           Path("identified.yaml") + "'");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("mode 1:"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("95% CI"), std::string::npos) << run.output;
  std::ifstream in(Path("out.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  // modes, warnings, and the chain per step estimated from the labels.
  ASSERT_EQ(j.size(), 5u) << j.dump(1).substr(0, 2000);
  ASSERT_TRUE(j.contains("warnings"));
  ASSERT_TRUE(j.contains("dwell_time_s"));
  ASSERT_TRUE(j.contains("dwell_time_s_ci95"));
  ASSERT_EQ(j["transition"]["per_sample"].size(), 2u);
  ASSERT_EQ(j["modes"].size(), 2u);
  const double truth[2][3] = {{0.08, 5.0, 200.0}, {0.02, 0.5, 20.0}};
  for (int m = 0; m < 2; ++m) {
    const auto& mode = j["modes"][m];
    // The ten fields of before, the covariance model of each interval, the covariance of log θ and
    // the default (filtered) covariance's noise levels.
    EXPECT_EQ(mode.size(), 13u) << mode.dump();
    ASSERT_TRUE(mode.contains("noise_model")) << mode.dump();
    EXPECT_NEAR(mode["noise_model"]["F_s_N"].get<double>(), 1.0, 0.3) << mode.dump();
    const auto& log_cov = mode["log_covariance"]["matrix"];
    ASSERT_EQ(log_cov.size(), 3u) << mode.dump();
    EXPECT_EQ(mode["status"]["termination"], "converged") << mode.dump();
    EXPECT_EQ(mode["mode"], m + 1);
    const char* names[3] = {"J_h", "C_h", "K_h"};
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(mode[names[a]].get<double>(), truth[m][a], 0.03 * truth[m][a]) << names[a];
      EXPECT_GT(mode["std"][names[a]].get<double>(), 0.0);
      ASSERT_EQ(mode["ci95"][names[a]].size(), 2u);
      EXPECT_LT(mode["ci95"][names[a]][0].get<double>(), mode[names[a]].get<double>());
      EXPECT_EQ(mode["covariance_model"][names[a]], "filtered") << mode.dump();
      // The interval's s_log is the square root of the matrix's diagonal entry.
      const double s_log = mode["std"][names[a]].get<double>() / mode[names[a]].get<double>();
      EXPECT_NEAR(log_cov[a][a].get<double>(), s_log * s_log, 1e-9 * s_log * s_log) << mode.dump();
      for (int b = 0; b < 3; ++b) EXPECT_EQ(log_cov[a][b], log_cov[b][a]) << mode.dump();
    }
    EXPECT_GT(mode["segments"].get<int>(), 1);
    EXPECT_GT(mode["samples"].get<int>(), 1000);
    EXPECT_GT(mode["nrmse"].get<double>(), 0.0);
  }
  // The identified scenario keeps the robot and carries the estimates.
  const YAML::Node s = YAML::LoadFile(Path("identified.yaml"));
  EXPECT_DOUBLE_EQ(s["robot"]["J_plat"].as<double>(), 0.05);
  ASSERT_EQ(s["human_modes"].size(), 2u);
  EXPECT_DOUBLE_EQ(s["human_modes"][0]["K_h"].as<double>(), j["modes"][0]["K_h"].get<double>());
  EXPECT_TRUE(s["transition"]);
}

// With a robustness: section (the default scenario), the identified scenario describes this person: per mode
// the estimates and the fit's covariance of their logs (robustness.human_distribution) in place of the
// population's relative_std, and the study and the certificate read it.
TEST_F(IdentifyCommand, ScenarioOutCarriesThePersonsDistribution) {
  ASSERT_EQ(RunMjls("simulate --log '" + Path("a.csv") + "' --duration 20 --seed 6 --force-noise 1").exit_code, 0);
  const auto run = RunMjls("identify '" + Path("a.csv") + "' --json '" + Path("out.json") + "' --scenario-out '" +
                           Path("person.yaml") + "' --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream in(Path("out.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  const YAML::Node s = YAML::LoadFile(Path("person.yaml"));
  EXPECT_FALSE(s["robustness"]["relative_std"]);
  const YAML::Node d = s["robustness"]["human_distribution"];
  ASSERT_EQ(d.size(), 2u);
  const char* names[3] = {"J_h", "C_h", "K_h"};
  for (int m = 0; m < 2; ++m) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(d[m]["mean"][names[a]].as<double>(), j["modes"][m][names[a]].get<double>());
      for (int b = 0; b < 3; ++b)
        EXPECT_EQ(d[m]["log_covariance"][a][b].as<double>(),
                  j["modes"][m]["log_covariance"]["matrix"][a][b].get<double>());
    }
  }
  const auto study = RunMjls("analyze --scenario '" + Path("person.yaml") + "' --plants 3 --grid 1,1 --quiet");
  EXPECT_EQ(study.exit_code, 0) << study.output;
  const auto certificate = RunMjls("certify '" + Path("person.yaml") +
                                   "' --plants 20 --K-v 0:0 --B-v 5:5 --grid 1,1 --quiet");
  EXPECT_EQ(certificate.exit_code, 0) << certificate.output;
}

TEST_F(IdentifyCommand, ScenarioWithOnlyTheRobotIsEnough) {
  const std::string robot_only =
      Write("robot.yaml", "robot: {J_plat: 0.05, C_plat: 0.5, jacobian: 0.1}\n");
  ASSERT_EQ(RunMjls("simulate --log '" + Path("a.csv") + "' --duration 8 --scenario '" + kScenario +
                    "'").exit_code, 0);
  const auto run = RunMjls("identify '" + Path("a.csv") + "' --scenario '" + robot_only + "'");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  // simulate needs human_modes and transition too.
  const auto sim = RunMjls("simulate --log '" + Path("b.csv") + "' --scenario '" + robot_only + "'");
  EXPECT_EQ(sim.exit_code, 2) << sim.output;
  EXPECT_NE(sim.output.find("human_modes"), std::string::npos) << sim.output;
  EXPECT_FALSE(fs::exists(Path("b.csv")));
}

TEST_F(IdentifyCommand, EveryMalformedLogExitsTwoNamingLineAndColumnAndWritesNothing) {
  ASSERT_EQ(RunMjls("simulate --log '" + Path("good.csv") + "' --duration 8 --scenario '" +
                    kScenario + "'").exit_code, 0);
  std::ifstream good_in(Path("good.csv"));
  std::string header, row1, row2;
  std::getline(good_in, header);
  std::getline(good_in, row1);
  std::getline(good_in, row2);
  const std::string rows = row1 + "\n" + row2 + "\n";
  struct Case {
    std::string name, text, expected;
  };
  const Case cases[] = {
      {"missing_column", "t,mode,F_s\n0,1,0\n", ":1: missing required column 'phi_l'"},
      {"non_numeric", header + "\n" + row1 + "\n0.002,1,zero,3\n", ":3: column 'phi_l': expected a number"},
      {"non_finite", header + "\n" + row1 + "\n0.002,1,0,inf\n", ":3: column 'F_s': expected a finite number"},
      {"time_not_increasing", header + "\n" + row1 + "\n" + row1 + "\n", ":3: column 't': time 0 does not increase"},
      // (a label above the scenario's modes sets the number of modes: LabelsBeyondTheScenariosModes...)
      {"mode_not_positive", header + "\n" + rows + "0.004,0,0,0\n", ":4: column 'mode': expected a positive integer label"},
      {"too_little_data", header + "\n" + rows, "column 'mode': too little data to identify mode 1"},
      {"empty", "", "empty log"},
  };
  for (const Case& c : cases) {
    const std::string log = Write(c.name + ".csv", c.text);
    const std::string json = Path(c.name + ".json");
    const auto run = RunMjls("identify '" + log + "' --scenario '" + kScenario + "' --json '" +
                             json + "' --scenario-out '" + Path(c.name + ".yaml") + "'");
    EXPECT_EQ(run.exit_code, 2) << c.name << ": " << run.output;
    EXPECT_NE(run.output.find(c.expected), std::string::npos) << c.name << ": " << run.output;
    EXPECT_EQ(run.output.find('\n'), run.output.size() - 1) << c.name << ": one line expected\n"
                                                            << run.output;
    EXPECT_FALSE(fs::exists(json)) << c.name;
    EXPECT_FALSE(fs::exists(Path(c.name + ".yaml"))) << c.name;
  }
  // One bad log among good ones refuses the whole run.
  const auto run = RunMjls("identify '" + Path("good.csv") + "' '" + Path("non_finite.csv") +
                           "' --scenario '" + kScenario + "' --json '" + Path("x.json") + "'");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_FALSE(fs::exists(Path("x.json")));
}

// Labels beyond the scenario's human_modes: the labels set the number of
// modes, and a warning says so; --modes 2 still refuses label 3 by line.
TEST_F(IdentifyCommand, LabelsBeyondTheScenariosModesSetTheNumberOfModes) {
  const std::string three = Write("three.yaml",
                                  "robot: {J_plat: 0.05, C_plat: 0.5, jacobian: 0.1}\n"
                                  "human_modes:\n  - {J_h: 0.08, C_h: 5.0, K_h: 200.0}\n"
                                  "  - {J_h: 0.02, C_h: 0.5, K_h: 20.0}\n  - {J_h: 0.04, C_h: 2.0, K_h: 80.0}\n"
                                  "transition: [[0.999, 0.0005, 0.0005], [0.0005, 0.999, 0.0005], "
                                  "[0.0005, 0.0005, 0.999]]\n");
  ASSERT_EQ(RunMjls("simulate --scenario '" + three + "' --log '" + Path("l.csv") +
                    "' --duration 20 --mean-dwell 1 --seed 8 --initial-mode 1").exit_code, 0);
  const auto run = RunMjls("identify '" + Path("l.csv") + "' --scenario '" + kScenario + "' --json '" +
                           Path("l.json") + "'");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("labels go up to 3 but " + kScenario + " has 2 human_modes: identified 3 modes"),
            std::string::npos) << run.output;
  std::ifstream in(Path("l.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["modes"].size(), 3u);
  EXPECT_NEAR(j["modes"][2]["K_h"].get<double>(), 80.0, 0.03 * 80.0);
  const auto forced = RunMjls("identify '" + Path("l.csv") + "' --scenario '" + kScenario + "' --modes 2");
  EXPECT_EQ(forced.exit_code, 2) << forced.output;
  EXPECT_NE(forced.output.find("column 'mode': label 3 outside 1..2"), std::string::npos) << forced.output;
}

TEST_F(IdentifyCommand, BadScenarioAndOptionsExitTwo) {
  ASSERT_EQ(RunMjls("simulate --log '" + Path("a.csv") + "' --duration 8 --scenario '" + kScenario +
                    "'").exit_code, 0);
  const std::string no_jacobian = Write("r.yaml", "robot: {J_plat: 0.05, C_plat: 0.5}\n");
  auto run = RunMjls("identify '" + Path("a.csv") + "' --scenario '" + no_jacobian + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("robot.jacobian: missing required key"), std::string::npos) << run.output;
  run = RunMjls("identify '" + Path("a.csv") + "' --scenario '" + kScenario + "' --loss tukey");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--loss"), std::string::npos) << run.output;
  run = RunMjls("identify '" + Path("missing.csv") + "' --scenario '" + kScenario + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("cannot open log file"), std::string::npos) << run.output;
  run = RunMjls("simulate --log '" + Path("b.csv") + "' --scenario '" + kScenario +
                "' --force-noise -1");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_FALSE(fs::exists(Path("b.csv")));
}

TEST_F(IdentifyCommand, NumericalTroubleIsReportedWithoutSolverLogLines) {
  // A static load (constant F_s) leaves J_h and C_h unidentifiable: the
  // covariance's rank test flags it (the scaled condition number does not);
  // no solver log line reaches stderr, the trouble is in the table's
  // warnings, and no estimate is reported as one: exit 3 with the reason.
  std::string text = "t,mode,phi_l,F_s\n";
  for (int k = 0; k < 2000; ++k) {
    char row[96];
    std::snprintf(row, sizeof row, "%.10g,1,%.12g,200\n", 0.002 * k,
                  0.1 * (1.0 + 1e-6 * std::sin(0.37 * k)));
    text += row;
  }
  const auto run = RunMjls("identify '" + Write("static.csv", text) + "' --scenario '" + kScenario +
                           "' --modes 1");
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_NE(run.output.find("rank deficient"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("numerical failure: mode 1: J_h, C_h, K_h are not identifiable"), std::string::npos)
      << run.output;
  EXPECT_EQ(run.output.find("InitGoogleLogging"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find(".cc:"), std::string::npos) << run.output;  // glog's "file.cc:line]"
}

TEST_F(IdentifyCommand, DefaultScenarioIsTheShippedOne) {
  ASSERT_EQ(RunMjls("simulate --log '" + Path("a.csv") + "' --duration 8").exit_code, 0);
  const auto run = RunMjls("identify '" + Path("a.csv") + "'");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("(built in)"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("scenarios/"), std::string::npos) << run.output;
}

}  // namespace
