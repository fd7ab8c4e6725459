// `mjls identify` on logs without a mode column (HMM/EM): the refusal without
// --modes, the outputs (transition, dwell, labels, scenario), --modes auto,
// --bootstrap, and the flags refused on labeled logs.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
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

class IdentifyUnlabeled : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mjls_unlabeled_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A chain that switches at every dwell end (dwell 0.8-3 s).
    std::ofstream(File("chain.yaml")) << "sample_time: 0.002\n"
                                         "robot: {J_plat: 0.05, C_plat: 0.5, jacobian: 0.1}\n"
                                         "human_modes:\n"
                                         "  - {J_h: 0.08, C_h: 5.0, K_h: 200.0}\n"
                                         "  - {J_h: 0.02, C_h: 0.5, K_h: 20.0}\n"
                                         "transition: [[0, 1], [1, 0]]\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return "'" + (dir_ / name).string() + "'"; }
  std::string File(const std::string& name) const { return (dir_ / name).string(); }

  // Simulates `name` (with its mode column) and writes raw_<name> without it.
  void Simulate(const std::string& name, double seconds, int seed) const {
    const auto sim = RunMjls("simulate --scenario " + Path("chain.yaml") + " --log " + Path(name) +
                             " --duration " + std::to_string(seconds) + " --seed " + std::to_string(seed) +
                             " --segment-min 0.8 --segment-max 3 --encoder-counts 16384 --force-noise 1 "
                             "--outlier-rate 0.005 --quiet");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    std::ifstream in(File(name));
    std::ofstream out(File("raw_" + name));
    std::string line;
    while (std::getline(in, line)) {
      const auto first = line.find(','), second = line.find(',', first + 1);
      out << line.substr(0, first) << line.substr(second) << "\n";
    }
  }
  fs::path dir_;
};

TEST_F(IdentifyUnlabeled, WithoutModesExitsTwoSayingWhatToGive) {
  Simulate("a.csv", 4, 1);
  const auto run = RunMjls("identify " + Path("raw_a.csv") + " --scenario '" + kScenario + "' --json " + Path("o.json"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("no 'mode' column: give --modes S (the number of modes) or --modes auto"),
            std::string::npos)
      << run.output;
  EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
  EXPECT_FALSE(fs::exists(File("o.json")));
}

TEST_F(IdentifyUnlabeled, TwoModesWriteTransitionDwellLabelsAndScenario) {
  Simulate("a.csv", 20, 2);
  const auto run = RunMjls("identify " + Path("raw_a.csv") + " --modes 2 --scenario " + Path("chain.yaml") +
                           " --json " + Path("o.json") + " --labels-out " + Path("labels.csv") +
                           " --scenario-out " + Path("out.yaml"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("modes decoded from the data"), std::string::npos) << run.output;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(File("o.json")));
  ASSERT_EQ(j["modes"].size(), 2u);
  EXPECT_LT(j["modes"][0]["K_h"].get<double>(), j["modes"][1]["K_h"].get<double>());  // K_h order
  EXPECT_NEAR(j["modes"][0]["K_h"].get<double>(), 20.0, 0.6);
  EXPECT_NEAR(j["modes"][1]["K_h"].get<double>(), 200.0, 6.0);
  const auto& P = j["transition"]["per_sample"];
  ASSERT_EQ(P.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(P[i][0].get<double>() + P[i][1].get<double>(), 1.0, 1e-12);
    // (1 - P_ii) / h, per second: a dwell of about 1.9 s.
    EXPECT_NEAR(-j["transition"]["rate_per_s"][i][i].get<double>(), 1.0 / 1.9, 0.6 / 1.9);
    EXPECT_GT(j["dwell_time_s"][i].get<double>(), 0.8);
    // The chain's mean dwell h/(1 - P_ii) inside its interval; the decoded runs beside it.
    EXPECT_NEAR(j["dwell_time_s"][i].get<double>(), 0.002 / (1.0 - P[i][i].get<double>()), 1e-9);
    EXPECT_LT(j["dwell_time_s_ci95"][i][0].get<double>(), j["dwell_time_s"][i].get<double>());
    EXPECT_GT(j["dwell_time_s_ci95"][i][1].get<double>(), j["dwell_time_s"][i].get<double>());
    EXPECT_GT(j["decoded_run_s"][i].get<double>(), 0.8);
  }
  EXPECT_EQ(j["transition"]["ci95_lower"].size(), 2u);
  EXPECT_TRUE(j["log_likelihood"].is_number());
  // Without --bootstrap the errors take the segmentation as known, and say so.
  EXPECT_EQ(j["uncertainty"]["std"], "output_error");
  EXPECT_EQ(j["uncertainty"]["segmentation"], "taken as known");
  EXPECT_NE(run.output.find("warning: the per-mode std and 95 % intervals are the output-error fit's, which takes the "
                            "decoded segmentation as known"),
            std::string::npos) << run.output;
  // Labels: one row per sample, header t,mode,probability; compared with the simulated truth.
  std::ifstream labels(File("labels.csv")), truth(File("a.csv"));
  std::string l, t;
  std::getline(labels, l);
  std::getline(truth, t);
  EXPECT_EQ(l, "t,mode,probability");
  int rows = 0, right = 0;
  while (std::getline(labels, l) && std::getline(truth, t)) {
    ++rows;
    const int decoded = std::stoi(l.substr(l.find(',') + 1));
    const int simulated = std::stoi(t.substr(t.find(',') + 1));
    right += decoded == 3 - simulated;  // simulated mode 1 is the stiff one: mode 2 by K_h
  }
  EXPECT_EQ(rows, 10000);
  EXPECT_GE(right, 0.97 * rows);
  // The scenario: human_modes by K_h and the chain at its sample_time (= the log's).
  const YAML::Node out = YAML::LoadFile(File("out.yaml"));
  EXPECT_NEAR(out["human_modes"][0]["K_h"].as<double>(), j["modes"][0]["K_h"].get<double>(), 1e-9);
  EXPECT_NEAR(out["transition"][0][1].as<double>(), P[0][1].get<double>(), 1e-15);
}

TEST_F(IdentifyUnlabeled, ScenarioOutResamplesTheChainToTheScenarioStep) {
  Simulate("a.csv", 12, 3);
  std::ofstream(File("fine.yaml")) << "sample_time: 0.001\nrobot: {J_plat: 0.05, C_plat: 0.5, jacobian: 0.1}\n";
  const auto run = RunMjls("identify " + Path("raw_a.csv") + " --modes 2 --scenario " + Path("fine.yaml") +
                           " --json " + Path("o.json") + " --scenario-out " + Path("out.yaml") + " --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(File("o.json")));
  const YAML::Node out = YAML::LoadFile(File("out.yaml"));
  for (int i = 0; i < 2; ++i) {
    const double per_log_step = j["transition"]["per_sample"][i][1 - i].get<double>();
    // Half the step: half the switching probability (to first order).
    EXPECT_NEAR(out["transition"][i][1 - i].as<double>(), 0.5 * per_log_step, 0.01 * per_log_step);
    EXPECT_NEAR(out["transition"][i][0].as<double>() + out["transition"][i][1].as<double>(), 1.0, 1e-12);
  }
}

TEST_F(IdentifyUnlabeled, ModesAutoPicksTwoByBicAndReportsTheTable) {
  Simulate("a.csv", 12, 4);
  const auto run = RunMjls("identify " + Path("raw_a.csv") + " --modes auto --scenario " + Path("chain.yaml") +
                           " --json " + Path("o.json"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("smallest BIC: 2 mode(s)"), std::string::npos) << run.output;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(File("o.json")));
  ASSERT_EQ(j["model_selection"].size(), 4u);
  EXPECT_EQ(j["modes"].size(), 2u);
  EXPECT_EQ(j["model_selection"][1]["modes"], 2);
  EXPECT_EQ(j["model_selection"][1]["status"], "fitted");
  for (const auto& row : j["model_selection"]) {
    EXPECT_TRUE(row["status"] == "fitted" || row["status"] == "not_fitted") << row.dump();
    EXPECT_EQ(row["reason"].get<std::string>().empty(), row["status"] == "fitted") << row.dump();
  }
  for (int s = 0; s < 4; ++s) {
    if (s != 1) EXPECT_GT(j["model_selection"][s]["bic"].get<double>(), j["model_selection"][1]["bic"].get<double>());
  }
}

TEST_F(IdentifyUnlabeled, BootstrapGivesStandardErrorsWithTheSegmentation) {
  Simulate("a.csv", 8, 5);
  const auto run = RunMjls("identify " + Path("a.csv") + " --ignore-mode-column --modes 2 --bootstrap 3 --scenario " +
                           Path("chain.yaml") + " --json " + Path("o.json"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("parametric bootstrap ("), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("takes the decoded segmentation as known"), std::string::npos) << run.output;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(File("o.json")));
  EXPECT_EQ(j["bootstrap"]["replicates"].get<int>() + j["bootstrap"]["failed"].get<int>(), 3);
  // The per-mode std and ci95 are the bootstrap's; the output-error ones are kept.
  EXPECT_EQ(j["uncertainty"]["std"], "bootstrap");
  const auto& output_error = j["uncertainty"]["output_error"];
  ASSERT_EQ(output_error.size(), 2u);
  for (int m = 0; m < 2; ++m) {
    for (const char* p : {"J_h", "C_h", "K_h"}) {
      const double se = j["modes"][m]["std"][p].get<double>();
      const double value = j["modes"][m][p].get<double>();
      EXPECT_GT(se, 0.0) << p;
      EXPECT_LT(se, 0.1 * value) << p;
      EXPECT_NE(se, output_error[m]["std"][p].get<double>()) << p;
      EXPECT_GT(output_error[m]["std"][p].get<double>(), 0.0) << p;
      EXPECT_LE(j["modes"][m]["ci95"][p][0].get<double>(), j["modes"][m]["ci95"][p][1].get<double>()) << p;
      // Each interval names its model; the log-space covariance is the bootstrap's too.
      EXPECT_EQ(j["modes"][m]["covariance_model"][p], "bootstrap") << p;
      EXPECT_EQ(output_error[m]["covariance_model"][p], "filtered") << p;
    }
    const auto& log_cov = j["modes"][m]["log_covariance"]["matrix"];
    const double s_log = j["modes"][m]["std"]["K_h"].get<double>() / j["modes"][m]["K_h"].get<double>();
    EXPECT_GT(log_cov[2][2].get<double>(), 0.25 * s_log * s_log);
    EXPECT_LT(log_cov[2][2].get<double>(), 4.0 * s_log * s_log);
    EXPECT_NE(log_cov[2][2].get<double>(), output_error[m]["log_covariance"]["matrix"][2][2].get<double>());
  }
}

TEST_F(IdentifyUnlabeled, LabeledLogsRefuseTheUnlabeledFlags) {
  Simulate("a.csv", 4, 6);
  for (const std::string& flags : {std::string("--modes auto"), std::string("--labels-out ") + Path("l.csv"),
                                   std::string("--bootstrap 5")}) {
    const auto run = RunMjls("identify " + Path("a.csv") + " " + flags + " --scenario " + Path("chain.yaml"));
    EXPECT_EQ(run.exit_code, 2) << flags << ": " << run.output;
    EXPECT_NE(run.output.find("--ignore-mode-column"), std::string::npos) << run.output;
  }
  const auto mixed = RunMjls("identify " + Path("a.csv") + " " + Path("raw_a.csv") + " --modes 2 --scenario " +
                             Path("chain.yaml"));
  EXPECT_EQ(mixed.exit_code, 2) << mixed.output;
  EXPECT_NE(mixed.output.find("no 'mode' column, but"), std::string::npos) << mixed.output;
  const auto bad = RunMjls("identify " + Path("raw_a.csv") + " --modes two --scenario " + Path("chain.yaml"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--modes: expected a positive number of modes or auto"), std::string::npos) << bad.output;
}

}  // namespace
