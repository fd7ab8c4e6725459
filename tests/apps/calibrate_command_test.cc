// `mjls calibrate`: exit codes and output of the command line.

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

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

TEST(CalibrateCommand, BadInputExitsTwo) {
  const char* cases[] = {
      "calibrate --scenario /nonexistent/scenario.yaml",
      "calibrate --free K_s,bogus",
      "calibrate --multistarts 0",
      "calibrate --bound-factor 0.5",
      "calibrate --mu-sweep 1e3,-5 --no-fit",
      "calibrate --fit-horizon --min-horizon 500 --max-horizon 100",
      "calibrate --unknown-option",
  };
  for (const char* c : cases) {
    const CommandResult r = RunMjls(c);
    EXPECT_EQ(r.exit_code, 2) << c << "\n" << r.output;
    EXPECT_NE(r.output.find("mjls"), std::string::npos) << c << "\n" << r.output;
  }
}

TEST(CalibrateCommand, BadScenarioNamesTheKey) {
  const std::string path = TempPath("bad.yaml");
  WriteFile(path, "sample_time: 0.002\nrobot: {K_s: -3}\n");
  const CommandResult r = RunMjls("calibrate --no-fit --scenario '" + path + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("robot"), std::string::npos) << r.output;
}

TEST(CalibrateCommand, NoFitWritesTheTable) {
  const std::string json = TempPath("nofit.json");
  std::remove(json.c_str());
  const CommandResult r = RunMjls("calibrate --no-fit --horizon 200 --json '" + json + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| 1 | K_int | 239.8 |"), std::string::npos) << r.output;
  std::ifstream in(json);
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j.at("table").size(), 8u);
  EXPECT_EQ(j.at("horizon").get<int>(), 200);
  EXPECT_EQ(j.at("fitted").get<bool>(), false);
  EXPECT_DOUBLE_EQ(j.at("table")[3].at("published").get<double>(), 239.8);
}

}  // namespace
}  // namespace mjls::test
