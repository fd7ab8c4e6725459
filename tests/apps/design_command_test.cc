// `mjls design` through the binary: exit codes, JSON output, refused input.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_utils.h"

namespace mjls {
namespace {

namespace fs = std::filesystem;
using test::RunMjls;

class DesignCommandTest : public test::TempDirTest {
 protected:
  DesignCommandTest() : TempDirTest("design_test") {}
  std::string Out() const { return (dir_ / "out.json").string(); }
  nlohmann::json ReadOut() const {
    std::ifstream in(Out());
    return nlohmann::json::parse(in);
  }
};

const char* kExample = MJLS_SOURCE_DIR "/examples/two_mode_rr.yaml";

// A valid 2-mode scalar problem; tests corrupt one field at a time.
const char* kScalar = R"(transition: [[0.9, 0.1], [0.2, 0.8]]
modes:
  - {F: [[1.2]], B: [[1.0]], Q: [[1.0]], R: [[1.0]], H: [[1.0]], E_F: [[0.1]], E_B: [[0.05]]}
  - {F: [[0.5]], B: [[0.5]], Q: [[2.0]], R: [[1.0]], H: [[1.0]], E_F: [[0.1]], E_B: [[0.05]]}
terminal: 1e10
horizon: 1e5
tolerance: 1e-13
robust: {mu: .inf, alpha: 0.5}
)";

TEST_F(DesignCommandTest, RobustCrossCheckSucceedsAndWritesJson) {
  const auto r = RunMjls(std::string("design ") + kExample + " --method rr --json " + Out());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("mean-square stable"), std::string::npos) << r.output;
  const nlohmann::json j = ReadOut();
  EXPECT_EQ(j["method"], "rr");
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["iterations"], 2000);
  EXPECT_EQ(j["termination"], "horizon_reached");
  ASSERT_EQ(j["modes"].size(), 2u);
  // DESIGN.md cross-check, 6 digits.
  EXPECT_NEAR(j["modes"][0]["K"][0][1].get<double>(), -0.207225, 5e-7);
  EXPECT_NEAR(j["modes"][1]["K"][0][0].get<double>(), -0.381737, 5e-7);
  EXPECT_LT(j["mss_spectral_radius"].get<double>(), 1.0);
  EXPECT_TRUE(j["warnings"].is_array());
  EXPECT_EQ(j["modes"][0]["P"].size(), 3u);
}

TEST_F(DesignCommandTest, AcceptsScientificNumbersAndInfiniteMu) {
  const std::string problem = Write("p.yaml", kScalar);
  const auto rr = RunMjls("design " + problem + " --method rr --json " + Out());
  ASSERT_EQ(rr.exit_code, 0) << rr.output;
  const nlohmann::json j = ReadOut();
  EXPECT_EQ(j["mu_is_infinite"], true);
  // Exact limit: E_F + E_B K = 0 → K = −0.1/0.05 = −2 in both modes.
  EXPECT_NEAR(j["modes"][0]["K"][0][0].get<double>(), -2.0, 1e-12);
  EXPECT_NEAR(j["modes"][1]["K"][0][0].get<double>(), -2.0, 1e-12);
  EXPECT_EQ(j["termination"], "converged");
}

TEST_F(DesignCommandTest, SteadyStateMatchesRecursion) {
  const std::string problem = Write("p.yaml", kScalar);
  ASSERT_EQ(RunMjls("design " + problem + " --json " + Out()).exit_code, 0);
  const nlohmann::json recursion = ReadOut();
  const auto r = RunMjls("design " + problem + " --steady-state --json " + Out());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json newton = ReadOut();
  EXPECT_EQ(newton["solver"], "newton_kleinman");
  for (int i = 0; i < 2; ++i) {
    const double a = recursion["modes"][i]["K"][0][0], b = newton["modes"][i]["K"][0][0];
    EXPECT_NEAR(a, b, 1e-10 * std::abs(b));
  }
}

// No gain can stabilize x₁ (|2| > 1, not reached by u): exit 3, JSON says why.
TEST_F(DesignCommandTest, NoStabilizingSolutionExitsThree) {
  const std::string problem = Write("p.yaml", R"(transition: [[1.0]]
modes:
  - {F: [[2.0, 0.0], [0.0, 0.5]], B: [[0.0], [1.0]], Q: [[1, 0], [0, 1]], R: [[1.0]]}
)");
  for (const std::string extra : {"", " --steady-state"}) {
    fs::remove(Out());
    const auto r = RunMjls("design " + problem + extra + " --json " + Out());
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_NE(r.output.find("numerical failure"), std::string::npos) << r.output;
    ASSERT_TRUE(fs::exists(Out())) << extra;
    const nlohmann::json j = ReadOut();
    EXPECT_EQ(j["converged"], false);
    EXPECT_TRUE(j["termination"] == "diverged" || j["termination"] == "not_stabilizing") << j["termination"];
    EXPECT_FALSE(j["message"].get<std::string>().empty());
    // The PBH warning names the culprit.
    EXPECT_NE(j["warnings"].dump().find("uncontrollable"), std::string::npos) << j["warnings"].dump();
  }
}

TEST_F(DesignCommandTest, NotConvergedWithinHorizonExitsThree) {
  std::string text = kScalar;
  text.replace(text.find("horizon: 1e5"), 12, "horizon: 3");
  const auto r = RunMjls("design " + Write("p.yaml", text) + " --json " + Out());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_EQ(ReadOut()["termination"], "max_iterations");
}

// An output file that cannot be written is the user's error: exit 2, one
// line naming the path, no summary before it and no temporary file after it.
TEST_F(DesignCommandTest, UnwritableJsonPathExitsTwoNamingThePath) {
  const std::string blocker = Write("a_file", "x\n");
  const fs::path existing_dir = dir_ / "a_directory";
  fs::create_directories(existing_dir);
  for (const std::string& path :
       {std::string("/proc/nope/x.json"), blocker + "/x.json", existing_dir.string()}) {
    const auto r = RunMjls(std::string("design ") + kExample + " --method lqr --json '" + path + "'");
    EXPECT_EQ(r.exit_code, 2) << path << ": " << r.output;
    EXPECT_NE(r.output.find(path), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << path << ": " << r.output;
  }
  // No temporary left beside the targets (the directory target fails at the rename).
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
  EXPECT_TRUE(fs::is_directory(existing_dir));
}

struct BadCase {
  const char* name;
  const char* find;     // text of kScalar to replace
  const char* replace;  // with this
  const char* message;  // expected in the error line
};

TEST_F(DesignCommandTest, MalformedFilesExitTwoWithoutOutput) {
  const BadCase cases[] = {
      {"not_stochastic", "[[0.9, 0.1], [0.2, 0.8]]", "[[0.9, 0.2], [0.2, 0.8]]", "transition: row 1 sums to"},
      {"negative_probability", "[[0.9, 0.1], [0.2, 0.8]]", "[[1.1, -0.1], [0.2, 0.8]]", "expected a probability"},
      {"not_square", "[[0.9, 0.1], [0.2, 0.8]]", "[[0.9, 0.1]]", "transition: expected a non-empty square"},
      {"ragged_row", "F: [[1.2]]", "F: [[1.2], [1.0, 2.0]]", "modes[1].F[2]: expected 1 entries"},
      {"wrong_B", "B: [[0.5]]", "B: [[0.5], [1.0]]", "B of mode 2: expected 1x1, got 2x1"},
      {"R_not_pd", "R: [[1.0]], H: [[1.0]], E_F: [[0.1]], E_B: [[0.05]]}\n  - {F: [[0.5]]",
       "R: [[-1.0]], H: [[1.0]], E_F: [[0.1]], E_B: [[0.05]]}\n  - {F: [[0.5]]", "R of mode 1: expected positive definite"},
      {"Q_not_psd", "Q: [[2.0]]", "Q: [[-2.0]]", "Q of mode 2: expected positive semidefinite"},
      {"nan_entry", "F: [[0.5]]", "F: [[.nan]]", "modes[2].F[1][1]: expected a number, got '.nan'"},
      {"text_entry", "F: [[0.5]]", "F: [[abc]]", "modes[2].F[1][1]: expected a number, got 'abc'"},
      {"missing_F", "F: [[0.5]], ", "", "modes[2].F: missing required key"},
      {"missing_modes", "modes:", "nodes:", "nodes: unknown key"},
      {"too_few_modes", "  - {F: [[0.5]], B: [[0.5]], Q: [[2.0]], R: [[1.0]], H: [[1.0]], E_F: [[0.1]], E_B: [[0.05]]}\n", "",
       "modes: expected a list of 2 entries"},
      {"partial_uncertainty", ", E_B: [[0.05]]}\nterminal", "}\nterminal", "modes[2]: expected all of H, E_F, E_B"},
      {"bad_horizon", "horizon: 1e5", "horizon: 0.5", "horizon: expected an integer"},
      {"bad_tolerance", "tolerance: 1e-13", "tolerance: -1", "tolerance: expected a finite number >= 0"},
      {"bad_mu", "mu: .inf", "mu: -3", "robust.mu: expected a positive number"},
      {"bad_terminal", "terminal: 1e10", "terminal: -1", "terminal: expected a finite number >= 0"},
      {"bad_yaml", "transition: [[0.9, 0.1], [0.2, 0.8]]", "transition: [[0.9, 0.1], [0.2, 0.8]", "not valid YAML"},
      {"duplicate_key", "horizon: 1e5", "horizon: 1e5\nhorizon: 10", "horizon: duplicate key"},
  };
  for (const BadCase& c : cases) {
    std::string text = kScalar;
    const auto at = text.find(c.find);
    ASSERT_NE(at, std::string::npos) << c.name;
    text.replace(at, std::string(c.find).size(), c.replace);
    const std::string problem = Write(std::string(c.name) + ".yaml", text);
    for (const char* method : {"lqr", "rr"}) {
      const auto r = RunMjls("design " + problem + " --method " + method + " --json " + Out());
      EXPECT_EQ(r.exit_code, 2) << c.name << " " << method << ": " << r.output;
      EXPECT_NE(r.output.find(c.message), std::string::npos) << c.name << ": " << r.output;
      // One clear line, no partial output file.
      EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.name << ": " << r.output;
      EXPECT_FALSE(fs::exists(Out())) << c.name;
    }
  }
}

TEST_F(DesignCommandTest, BadCommandLineExitsTwo) {
  const std::string problem = Write("p.yaml", kScalar);
  EXPECT_EQ(RunMjls("design " + problem + " --method foo").exit_code, 2);
  EXPECT_EQ(RunMjls("design " + problem + " --method rr --steady-state").exit_code, 2);
  EXPECT_EQ(RunMjls("design").exit_code, 2);
  EXPECT_EQ(RunMjls("design /nonexistent/problem.yaml").exit_code, 2);
  EXPECT_EQ(RunMjls("nonsense").exit_code, 2);
  // rr without uncertainty matrices or a robust section.
  const std::string nominal = Write("n.yaml", "transition: [[1.0]]\nmodes:\n  - {F: [[0.5]], B: [[1]], Q: [[1]], R: [[1]]}\n");
  const auto r = RunMjls("design " + nominal + " --method rr --json " + Out());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(Out()));
  EXPECT_EQ(RunMjls("design " + nominal + " --json " + Out()).exit_code, 0);
}

}  // namespace
}  // namespace mjls
