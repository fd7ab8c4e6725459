// `mjls calibrate`: exit codes, messages and the JSON it writes.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_utils.h"

namespace mjls::test {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/calibrate_" + name;
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in);
}

// Runs `mjls calibrate <args> --json <tmp>` and returns the JSON it wrote.
nlohmann::json CalibrateJson(const std::string& args, const std::string& name) {
  const std::string json = TempPath(name);
  std::remove(json.c_str());
  const CommandResult r = RunMjls("calibrate " + args + " --json '" + json + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return ReadJson(json);
}

// The published Table 3 as reference/paper_results.yaml prints it, with the
// half unit of each printed last digit.
struct Published {
  double value, half_unit;
};
const Published kTable3[2][4] = {{{-0.07, 0.005}, {-5.60, 0.005}, {-0.33, 0.005}, {239.8, 0.05}},
                                 {{-0.04, 0.005}, {-2.78, 0.005}, {0.18, 0.005}, {147.0, 0.05}}};
const char* kGainNames[4] = {"K1", "K2", "K3", "K_int"};

// The table's entries agree with Table 3 and with themselves, and the summary
// (within_rounding, all_within_rounding, cost, max_abs_residual) with the table.
void ExpectConsistentTable(const nlohmann::json& j) {
  const nlohmann::json& table = j.at("table");
  ASSERT_EQ(table.size(), 8u);
  int within = 0;
  double cost = 0.0, max_abs = 0.0;
  for (std::size_t k = 0; k < table.size(); ++k) {
    const nlohmann::json& e = table[k];
    const int mode = static_cast<int>(k / 4), c = static_cast<int>(k % 4);
    EXPECT_EQ(e.at("mode").get<int>(), mode + 1);
    EXPECT_EQ(e.at("gain").get<std::string>(), kGainNames[c]);
    EXPECT_EQ(e.at("published").get<double>(), kTable3[mode][c].value) << k;
    EXPECT_DOUBLE_EQ(e.at("half_unit").get<double>(), kTable3[mode][c].half_unit) << k;
    const double ours = e.at("ours").get<double>(), published = e.at("published").get<double>();
    EXPECT_EQ(e.at("difference").get<double>(), ours - published) << k;
    const double scale = std::max(std::abs(published), e.at("half_unit").get<double>());
    EXPECT_DOUBLE_EQ(e.at("residual").get<double>(), (ours - published) / scale) << k;
    const bool in = std::abs(ours - published) <= e.at("half_unit").get<double>() * (1.0 + 1e-12);
    EXPECT_EQ(e.at("within_rounding").get<bool>(), in) << k;
    within += in ? 1 : 0;
    cost += 0.5 * std::pow(e.at("residual").get<double>(), 2);
    max_abs = std::max(max_abs, std::abs(e.at("residual").get<double>()));
  }
  EXPECT_EQ(j.at("within_rounding").get<int>(), within);
  EXPECT_EQ(j.at("all_within_rounding").get<bool>(), within == 8);
  EXPECT_NEAR(j.at("cost").get<double>(), cost, 1e-12 * cost);
  EXPECT_EQ(j.at("max_abs_residual").get<double>(), max_abs);
}

// Each bad flag exits 2 with one line that names the flag and the value.
TEST(CalibrateCommand, BadInputExitsTwoNamingTheFlag) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--scenario /nonexistent/scenario.yaml", "/nonexistent/scenario.yaml"},
      {"--free K_s,bogus", "--free: unknown robot parameter 'bogus'"},
      {"--free K_s,K_s", "--free: parameter K_s listed twice"},
      {"--multistarts 0", "--multistarts: expected at least 1"},
      {"--bound-factor 0.5", "--bound-factor: expected a finite number > 1"},
      {"--threads -1", "--threads: expected an integer >= 1"},
      {"--max-iterations 0", "--max-iterations: expected at least 1"},
      {"--start-spread 0.5", "--start-spread: expected a finite number >= 1"},
      {"--fit-horizon --min-horizon 500 --max-horizon 100", "--min-horizon/--max-horizon: expected"},
      {"--fit-horizon --max-horizon 2000000000", "max_horizon <= 1000000"},
      {"--horizon 2000000 --no-fit", "--horizon: expected 1..1000000 steps"},
      {"--horizon -3 --no-fit", "--horizon: expected an integer >= 1, got -3"},
      {"--horizon 0 --no-fit", "--horizon: expected an integer >= 1, got 0"},
      {"--mu-sweep 1e3,-5 --no-fit", "--mu-sweep: expected a comma-separated list of positive numbers (or inf), got '-5'"},
      {"--mu-sweep abc --no-fit", "got 'abc'"},
      {"--unknown-option", "--unknown-option"},
  };
  for (const auto& [args, message] : cases) {
    const CommandResult r = RunMjls("calibrate " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
    EXPECT_EQ(r.output.find("terminate"), std::string::npos) << args << "\n" << r.output;
  }
}

TEST(CalibrateCommand, BadScenarioNamesTheKey) {
  const std::string path = TempPath("bad.yaml");
  WriteFile(path, "sample_time: 0.002\nrobot: {K_s: -3}\n");
  const CommandResult r = RunMjls("calibrate --no-fit --scenario '" + path + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("robot"), std::string::npos) << r.output;
}

// --no-fit evaluates the scenario's robot: no fit, no starts, the robot
// unchanged, and a table that is Table 3 against our gains.
TEST(CalibrateCommand, NoFitWritesTheTable) {
  const std::string json = TempPath("nofit.json");
  std::remove(json.c_str());
  const CommandResult r = RunMjls("calibrate --no-fit --horizon 200 --json '" + json + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| 1 | K_int | 239.8 |"), std::string::npos) << r.output;
  const nlohmann::json j = ReadJson(json);
  EXPECT_EQ(j.at("horizon").get<int>(), 200);
  EXPECT_FALSE(j.at("fitted").get<bool>());
  EXPECT_FALSE(j.at("horizon_fitted").get<bool>());
  EXPECT_TRUE(j.at("success").get<bool>());
  EXPECT_TRUE(j.at("free").empty());
  EXPECT_TRUE(j.at("starts").empty());
  EXPECT_EQ(j.at("robot"), j.at("initial_robot"));
  ExpectConsistentTable(j);
  // The text says the same count.
  EXPECT_NE(r.output.find("within rounding: " + std::to_string(j.at("within_rounding").get<int>()) + " of 8"),
            std::string::npos)
      << r.output;
}

// all_within_rounding tells the truth for --no-fit (it was always false):
// the shipped fit reproduces 4 of the 8 gains within the published rounding
// (scenarios/srpar_calibrated.yaml), the default robot 1.
TEST(CalibrateCommand, NoFitSummaryAgreesWithItsTable) {
  const nlohmann::json calibrated = CalibrateJson(
      std::string("--no-fit --scenario '") + MJLS_SOURCE_DIR + "/scenarios/srpar_calibrated.yaml'", "calibrated.json");
  ExpectConsistentTable(calibrated);
  EXPECT_EQ(calibrated.at("within_rounding").get<int>(), 4);
  const nlohmann::json paper = CalibrateJson("--no-fit", "paper.json");
  ExpectConsistentTable(paper);
  EXPECT_EQ(paper.at("within_rounding").get<int>(), 1);
}

// The mu study: one row per mu with two 1x4 gains, and the exact limit mu = inf
// rejects the uncertainty, |E_F + E_B K| = 0.
TEST(CalibrateCommand, MuSweepWritesOneRowPerMu) {
  const nlohmann::json j = CalibrateJson("--no-fit --horizon 300 --mu-sweep 1e3,inf", "mu.json");
  const nlohmann::json& study = j.at("mu_study");
  ASSERT_EQ(study.at("uncertainty").size(), 2u);
  ASSERT_EQ(study.at("rows").size(), 2u);
  EXPECT_EQ(study.at("rows")[0].at("mu").get<double>(), 1e3);
  EXPECT_EQ(study.at("rows")[1].at("mu"), nullptr);  // inf is written as null
  for (const auto& row : study.at("rows")) {
    EXPECT_EQ(row.at("termination").get<std::string>(), "horizon_reached");
    ASSERT_EQ(row.at("K").size(), 2u);
    EXPECT_EQ(row.at("K")[0][0].size(), 4u);
    EXPECT_GT(row.at("table5_distance").get<double>(), 0.0);
  }
  // |E_F + E_B K| per mode at mu = inf, against the size of its terms.
  for (int i = 0; i < 2; ++i) {
    const nlohmann::json& u = study.at("uncertainty")[i];
    const nlohmann::json& K = study.at("rows")[1].at("K")[i][0];
    const double E_B = u.at("E_B")[0][0].get<double>();
    double residual = 0.0, scale = 0.0;
    for (int c = 0; c < 4; ++c) {
      const double E_F = u.at("E_F")[0][c].get<double>(), k = K[c].get<double>();
      residual += std::pow(E_F + E_B * k, 2);
      scale += std::pow(std::abs(E_F) + std::abs(E_B * k), 2);
    }
    EXPECT_LT(std::sqrt(residual), 1e-12 * std::sqrt(scale)) << "mode " << i + 1;
  }
}

}  // namespace
}  // namespace mjls::test
