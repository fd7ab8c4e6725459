// `mjls personalize` end to end: one command from a log to a certificate equals the path of
// separate commands (identify --scenario-out, certify --region safe), byte for byte; with
// --tune-evals the tuned scenario records the region and certifies to the same bytes; bad input
// is refused (exit 2, one line, no directory); no safe region exits 3 and writes nothing.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_utils.h"

namespace mjls {
namespace {

namespace fs = std::filesystem;
using test::RunMjls;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// `mjls ARGS` run in `dir`.
test::CommandResult RunMjlsIn(const std::string& args, const std::string& dir) {
  return test::RunCommand("cd '" + dir + "' && '" + std::string(MJLS_BINARY) + "' " + args);
}

class PersonalizeCommandTest : public test::TempDirTest {
 protected:
  PersonalizeCommandTest() : TempDirTest("personalize_test") {}
  void SetUp() override {
    TempDirTest::SetUp();
    // The README's example: a 30 s simulated session of the paper's two humans.
    ASSERT_EQ(RunMjls("simulate --log " + Path("log.csv") + " --duration 30 --seed 3 --force-noise 0.5 --quiet").exit_code,
              0);
  }
  const std::string kRegion = " --K-v 10:100 --B-v 0:0 --grid 10,1 --plants 2000 --threads 2";
};

TEST_F(PersonalizeCommandTest, EqualsIdentifyThenCertify) {
  const auto r = RunMjls("personalize " + Path("log.csv") + " --out " + Path("out") + kRegion);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("safe region: K_v in [10, "), std::string::npos) << r.output;
  ASSERT_EQ(RunMjls("identify " + Path("log.csv") + " --json " + Path("id.json") + " --scenario-out " +
                    Path("person.yaml") + " --quiet")
                .exit_code,
            0);
  EXPECT_EQ(ReadFile(Path("out/identification.json")), ReadFile(Path("id.json")));
  EXPECT_EQ(ReadFile(Path("out/person.yaml")), ReadFile(Path("person.yaml")));
  // certify names its scenario as given: run it where personalize's label points.
  const auto c = RunMjlsIn("certify person.yaml --region safe" + kRegion + " --json " + Path("c.json") + " --quiet",
                           Path("out"));
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_EQ(ReadFile(Path("out/certificate.json")), ReadFile(Path("c.json")));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(Path("out/certificate.json")));
  EXPECT_EQ(j["distribution"]["form"], "lognormal");  // the person's, not the generic spread
  EXPECT_TRUE(j.contains("safe_region"));
  EXPECT_FALSE(fs::exists(Path("out/tuned.yaml")));
}

TEST_F(PersonalizeCommandTest, TunedScenarioRecordsTheRegionAndCertifiesToTheSameBytes) {
  const auto r = RunMjls("personalize " + Path("log.csv") + " --out " + Path("out") + kRegion +
                         " --tune-evals 5 --tune-plants 10 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json tuning = nlohmann::json::parse(ReadFile(Path("out/tuning.json")));
  EXPECT_EQ(tuning["evaluations"], 5);
  EXPECT_EQ(tuning["objective"], "stable-fraction");
  // No flags: the region and the weights come from the tuned file.
  const auto c = RunMjlsIn("certify tuned.yaml --region safe --plants 2000 --threads 1 --json " + Path("c.json") +
                               " --quiet",
                           Path("out"));
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_EQ(ReadFile(Path("out/certificate.json")), ReadFile(Path("c.json")));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(Path("c.json")));
  EXPECT_EQ(j["gains"], tuning["gains"]);  // the tuned design is what is certified
}

TEST_F(PersonalizeCommandTest, RefusesBadInputAndWritesNothing) {
  for (const std::string& flags : {std::string(" --K-v 5:1"), std::string(" --margin 1"),
                                   std::string(" --tune-evals -1"), std::string(" --modes x"),
                                   std::string(" --confidence 0")}) {
    const auto r = RunMjls("personalize " + Path("log.csv") + " --out " + Path("bad") + flags);
    EXPECT_EQ(r.exit_code, 2) << flags << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(Path("bad"))) << flags;
  }
  // The certificate's options are checked before any log is read (a missing log is not reached).
  for (const std::string& flags : {std::string(" --margin 1"), std::string(" --confidence 0")}) {
    const auto r = RunMjls("personalize " + Path("missing.csv") + " --out " + Path("bad") + flags);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(flags.substr(1, flags.find(' ', 1) - 1) + ": expected"), std::string::npos) << r.output;
  }
  // K_v = 0 with no margin left: no safe region (exit 3), nothing written.
  const auto r = RunMjls("personalize " + Path("log.csv") + " --out " + Path("none") +
                         " --K-v 0:100 --B-v 0:0 --grid 10,1 --margin 0.5 --threads 2");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("nothing written"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(Path("none")));
}

}  // namespace
}  // namespace mjls
