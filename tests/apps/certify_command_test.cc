// `mjls certify` end to end: the certificate's JSON fields and plain-words statement, the
// same certificate for any thread count, the generic spread warned, and bad input refused
// (exit 2, one line, no file).

#include <algorithm>
#include <cmath>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mjls/core/statistics.h"
#include "test_utils.h"

namespace mjls {
namespace {

namespace fs = std::filesystem;
using test::RunMjls;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

const std::string kPerson = std::string(MJLS_SOURCE_DIR) + "/scenarios/person_example.yaml";

class CertifyCommandTest : public test::TempDirTest {
 protected:
  CertifyCommandTest() : TempDirTest("certify_test") {}
  nlohmann::json Read(const std::string& name) const {
    std::ifstream in(Path(name));
    return nlohmann::json::parse(in);
  }
  void ExpectRefused(const std::string& args, const std::string& text) {
    const auto r = RunMjls("certify " + args + " --json " + Path("bad.json"));
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(text), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(Path("bad.json"))) << args;
  }
};

TEST_F(CertifyCommandTest, CertificateJsonAndStatement) {
  // A region reaching K_v = 90: some plants fail, not all.
  const std::string args = "certify " + kPerson + " --plants 300 --K-v 0:90 --B-v 0:2 --grid 4,3 --seed 5";
  const auto r = RunMjls(args + " --threads 1 --json " + Path("c1.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = Read("c1.json");
  EXPECT_EQ(j["plants"], 300);
  const long long k = j["failures"].get<long long>();
  EXPECT_GT(k, 0);
  EXPECT_LT(k, 300);
  EXPECT_EQ(j["confidence"], 0.99);
  EXPECT_EQ(j["violation_bound"].get<double>(), core::ClopperPearsonUpper(k, 300, 0.99));
  EXPECT_EQ(j["criterion"], "mss");
  EXPECT_EQ(j["impedance_region"]["K_v"], nlohmann::json({0.0, 90.0}));
  EXPECT_EQ(j["impedance_region"]["B_v"], nlohmann::json({0.0, 2.0}));
  EXPECT_EQ(j["impedance_region"]["grid"], nlohmann::json({4, 3}));
  EXPECT_EQ(j["distribution"]["form"], "lognormal");
  EXPECT_EQ(j["distribution"]["modes"][1]["mode"], 2);
  EXPECT_EQ(j["distribution"]["modes"][1]["log_covariance"][1][2], -0.015);
  EXPECT_EQ(j["distribution"]["inflation"], 1.5);
  EXPECT_EQ(j["controller"], "lqr");
  EXPECT_EQ(j["seed"], "5");
  EXPECT_EQ(j["status"]["termination"], "converged");
  EXPECT_TRUE(j["status"]["warnings"].empty());
  EXPECT_EQ(j["tests"], 300 * 12);
  EXPECT_NE(r.output.find("With confidence 99 %, a plant drawn from this person's distribution is mean-square "
                          "stable at every point of K_v in [0, 90] x B_v in [0, 2]"),
            std::string::npos)
      << r.output;
  // Any thread count: the same file, byte for byte.
  ASSERT_EQ(RunMjls(args + " --threads 2 --quiet --json " + Path("c2.json")).exit_code, 0);
  EXPECT_EQ(ReadFile(Path("c1.json")), ReadFile(Path("c2.json")));
}

TEST_F(CertifyCommandTest, GenericSpreadIsSaidSo) {
  const auto r = RunMjls("certify --plants 20 --K-v 0:0 --B-v 0:0 --grid 1,1 --json " + Path("g.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = Read("g.json");
  EXPECT_EQ(j["distribution"]["form"], "relative_std");
  EXPECT_EQ(j["failures"], 0);
  EXPECT_NEAR(j["violation_bound"].get<double>(), 1.0 - std::pow(0.01, 1.0 / 20), 1e-12);
  ASSERT_EQ(j["status"]["warnings"].size(), 1u);
  EXPECT_NE(r.output.find("warning: no robustness.human_distribution"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("a plant drawn from the generic relative_std spread around human_modes is mean-square"),
            std::string::npos)
      << r.output;
}

// --region safe: the stiffest region on the study's plants, then the certificate on plants drawn afresh over it.
TEST_F(CertifyCommandTest, SafeRegionIsSearchedThenCertified) {
  const auto r = RunMjls("certify " + kPerson + " --region safe --K-v 10:80 --B-v 0:0 --grid 8,1 --plants 200 --json " +
                         Path("s.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = Read("s.json");
  const nlohmann::json& region = j["safe_region"];
  EXPECT_EQ(region["plants"], 1000);  // robustness.plants_per_mode
  EXPECT_EQ(region["margin"], 1e-3);
  const double K_max = region["K_v"][1].get<double>();
  EXPECT_GE(K_max, 10.0);
  EXPECT_LT(K_max, 80.0);  // the search stops before the grid's end (it says where)
  EXPECT_NE(region["limit"].get<std::string>(), "");
  EXPECT_LE(std::sqrt(region["worst_mss_radius"].get<double>()), 1.0 - 1e-3);
  // The certificate is on that region, on the same grid spacing.
  EXPECT_EQ(j["impedance_region"]["K_v"], nlohmann::json({10.0, K_max}));
  EXPECT_EQ(j["impedance_region"]["grid"][0].get<int>(), region["K_points"].get<int>());
  EXPECT_EQ(j["plants"], 200);
  EXPECT_NE(r.output.find("safe region: K_v in [10, "), std::string::npos) << r.output;
  // No safe region (the paper's spread fails at once on B_v up to 20): exit 3, no file.
  const auto none = RunMjls("certify --region safe --plants 20 --json " + Path("none.json"));
  EXPECT_EQ(none.exit_code, 3) << none.output;
  EXPECT_NE(none.output.find("no safe impedance region on this grid"), std::string::npos) << none.output;
  EXPECT_FALSE(fs::exists(Path("none.json")));
}

TEST_F(CertifyCommandTest, BadInputIsRefusedWithoutAFile) {
  ExpectRefused(kPerson + " --confidence 1", "--confidence: expected a number in (0, 1)");
  ExpectRefused(kPerson + " --confidence 0", "--confidence: expected a number in (0, 1)");
  ExpectRefused(kPerson + " --controller pid", "--controller: expected lqr or rr, got 'pid'");
  ExpectRefused(kPerson + " --plants 0", "--plants: expected an integer >= 1");
  ExpectRefused(kPerson + " --K-v 10", "--K-v: expected lo:hi with 0 <= lo <= hi, got '10'");
  ExpectRefused(kPerson + " --B-v 5:1", "--B-v: expected lo:hi with 0 <= lo <= hi, got '5:1'");
  ExpectRefused(kPerson + " --grid 3", "--grid: expected two integers >= 1 as nK,nB");
  ExpectRefused(kPerson + " --region best", "--region: expected given or safe, got 'best'");
  ExpectRefused(kPerson + " --region safe --margin 1", "--margin: expected a number in [0, 1)");
  ExpectRefused(Path("missing.yaml"), "missing.yaml");
  // An output that cannot be written is refused before any work.
  const auto r = RunMjls("certify " + kPerson + " --plants 5 --json " + Path("no/such/dir/c.json"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--json"), std::string::npos) << r.output;
  std::string text = ReadFile(kPerson);
  text.replace(text.find("inflation: 1.5"), 14, "inflation: -2");
  ExpectRefused(Write("negative.yaml", text), "robustness.inflation: expected a finite number >= 0");
}

}  // namespace
}  // namespace mjls
