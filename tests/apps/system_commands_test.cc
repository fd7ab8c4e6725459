// `mjls stability` and `mjls export` through the binary: verdicts on cases
// with closed-form radii, the gains of `mjls design` read as is, a scenario's
// exported problem designed bit for bit like `mjls reproduce`, and refused input.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mjls/hri/design.h"
#include "file_formats.h"
#include "test_utils.h"

namespace mjls {
namespace {

namespace fs = std::filesystem;
using test::RunMjls;

class SystemCommandsTest : public test::TempDirTest {
 protected:
  SystemCommandsTest() : TempDirTest("system_test") {}
  nlohmann::json Read(const std::string& name) const {
    std::ifstream in(Path(name));
    return nlohmann::json::parse(in);
  }
  // Bad input: exit 2, one line on stderr, no output file.
  void ExpectRefused(const std::string& args, const std::string& text, const std::string& output) {
    const auto r = RunMjls(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(text), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    if (!output.empty()) EXPECT_FALSE(fs::exists(output)) << args;
  }
};

// Scalar modes with an i.i.d. chain (p = 0.2, 0.8): A_i = f_i + k_i = 1.5 and 0.1,
// r_σ(𝒯) = Σ_j p_j A_j² = 0.458: per-mode unstable, mean-square stable.
const char* kScalar = R"(transition: [[0.2, 0.8], [0.2, 0.8]]
modes:
  - {F: [[2.0]], B: [[1.0]]}
  - {F: [[0.5]], B: [[2.0]]}
)";

// A plain stability question (issue 23): modes that give only F (or A with
// sample_time), no B and no gains: x_{k+1} = F_i x_k. Diagonal modes decouple the
// second moments per coordinate: coordinate 1 has the 2×2 operator
// [[p11 a1², p21 a2²], [p12 a1², p22 a2²]] with a = (1.2, 0.1), whose radius is
// the closed form below; per-mode unstable (1.2), mean-square stable.
TEST_F(SystemCommandsTest, StabilityOfModesWithoutInputOrGains) {
  const std::string problem = Write("plain.yaml", R"(transition: [[0.2, 0.8], [0.9, 0.1]]
modes:
  - F: [[1.2, 0], [0, 0.1]]
  - F: [[0.1, 0], [0, 0.2]]
)");
  const auto r = RunMjls("stability " + problem + " --json " + Path("plain.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no input), open loop x_{k+1} = F_i x_k (no gains)"), std::string::npos) << r.output;
  const nlohmann::json j = Read("plain.json");
  const double t11 = 0.2 * 1.44, t12 = 0.9 * 0.01, t21 = 0.8 * 1.44, t22 = 0.1 * 0.01;
  const double tr = t11 + t22, det = t11 * t22 - t12 * t21;
  const double expected = (tr + std::sqrt(tr * tr - 4 * det)) / 2;  // ≈ 0.3205
  EXPECT_NEAR(j["mean_square"]["radius"].get<double>(), expected, 1e-14);
  EXPECT_EQ(j["mean_square"]["stable"], true);
  EXPECT_EQ(j["per_mode"]["stable"], false);
  EXPECT_DOUBLE_EQ(j["modes"][0]["spectral_radius"].get<double>(), 1.2);
  EXPECT_FALSE(j["modes"][0].contains("K"));
  EXPECT_TRUE(j["gains_file"].is_null());
  EXPECT_TRUE(j["uncontrollable"].empty());
  // Gains for a system without input are refused; a system with B and no gains is its open loop.
  ExpectRefused("stability " + problem + " --gains paper-lqr --json " + Path("x.json"), "give no B", Path("x.json"));
  const auto open = RunMjls("stability " + Write("p.yaml", kScalar) + " --json " + Path("open.json"));
  ASSERT_EQ(open.exit_code, 0) << open.output;
  EXPECT_DOUBLE_EQ(Read("open.json")["modes"][0]["spectral_radius"].get<double>(), 2.0);
}

TEST_F(SystemCommandsTest, StabilityGivesBothVerdictsInClosedForm) {
  const std::string problem = Write("p.yaml", kScalar);
  const std::string gains = Write("g.yaml", "gains: [[-0.5], [-0.2]]\n");
  const auto r = RunMjls("stability " + problem + " --gains " + gains + " --json " + Path("out.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("per-mode (paper eq. 19, max_i r_sigma against 1 +/- (1e-09 + bound)): NOT stable "
                          "(unstable), max radius 1.5 +/- "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("mean-square (r_sigma(T) against 1 +/- (1e-09 + bound), |lambda|^2 scale): stable"),
            std::string::npos)
      << r.output;
  const nlohmann::json j = Read("out.json");
  EXPECT_DOUBLE_EQ(j["modes"][0]["spectral_radius"].get<double>(), 1.5);
  EXPECT_EQ(j["modes"][0]["stable"], false);
  EXPECT_EQ(j["modes"][0]["verdict"], "unstable");
  EXPECT_EQ(j["modes"][1]["stable"], true);
  EXPECT_EQ(j["per_mode"]["stable"], false);
  EXPECT_EQ(j["per_mode"]["verdict"], "unstable");
  EXPECT_LT(j["per_mode"]["radius_bound"].get<double>(), 1e-15);  // scalar modes: ≈ ε|a|
  EXPECT_NEAR(j["mean_square"]["radius"].get<double>(), 0.2 * 2.25 + 0.8 * 0.01, 1e-14);
  EXPECT_EQ(j["mean_square"]["stable"], true);
  EXPECT_TRUE(j["uncontrollable"].empty());
  EXPECT_EQ(j["stability_tolerance"], 1e-9);
}

// x₂ at z = 1 is reached by no input: listed, and every gain leaves r = 1.
TEST_F(SystemCommandsTest, StabilityListsTheModesNoGainMoves) {
  const std::string problem = Write("p.yaml", "transition: [[1]]\nmodes:\n  - {F: [[0.5, 0], [0, 1]], B: [[1], [0]]}\n");
  const std::string gains = Write("g.json", R"({"gains": [[-0.5, 3.0]]})");
  const auto r = RunMjls("stability " + problem + " --gains " + gains + " --json " + Path("out.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("mode 1: eigenvalue 1 (|z| = 1) is uncontrollable (PBH)"), std::string::npos) << r.output;
  const nlohmann::json j = Read("out.json");
  ASSERT_EQ(j["uncontrollable"].size(), 1u);
  EXPECT_EQ(j["uncontrollable"][0]["mode"], 1);
  EXPECT_NEAR(j["uncontrollable"][0]["eigenvalue"][0].get<double>(), 1.0, 1e-12);
  // Per mode: marginal (structural z = 1), stable under the paper's "≤ 1"; mean square: undecided.
  EXPECT_EQ(j["per_mode"]["stable"], true);
  EXPECT_EQ(j["per_mode"]["verdict"], "stable");
  EXPECT_EQ(j["per_mode"]["marginal_structural"], true);
  EXPECT_EQ(j["modes"][0]["marginal_structural"], true);
  EXPECT_EQ(j["mean_square"]["stable"], false);
  EXPECT_EQ(j["mean_square"]["verdict"], "undecided");
  EXPECT_NE(r.output.find("marginal (structural z = 1), stable under <= 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mean-square (r_sigma(T) against 1 +/- (1e-09 + bound), |lambda|^2 scale): undecided "
                          "(radius "),
            std::string::npos)
      << r.output;
}

// The JSON of `mjls design` is a gains file: stability finds the radii design reported.
TEST_F(SystemCommandsTest, StabilityReadsTheDesignJsonAsIs) {
  const std::string example = MJLS_SOURCE_DIR "/examples/two_mode_rr.yaml";
  ASSERT_EQ(RunMjls("design " + example + " --method rr --json " + Path("design.json")).exit_code, 0);
  const auto r = RunMjls("stability " + example + " --gains " + Path("design.json") + " --json " + Path("out.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json design = Read("design.json"), j = Read("out.json");
  for (int i = 0; i < 2; ++i)
    EXPECT_EQ(j["modes"][i]["spectral_radius"], design["modes"][i]["spectral_radius"]) << "mode " << i + 1;
  EXPECT_EQ(j["mean_square"]["radius"], design["mss_spectral_radius"]);
  EXPECT_EQ(j["mean_square"]["stable"], true);
}

TEST_F(SystemCommandsTest, StabilityRefusesBadInputAndWritesNothing) {
  const std::string problem = Write("p.yaml", kScalar);
  const std::string out = Path("out.json");
  const std::string good = Write("g.yaml", "gains: [[-0.5], [-0.2]]\n");
  ExpectRefused("stability " + problem + " --gains " + Write("few.yaml", "gains: [[-0.5]]\n") + " --json " + out,
                "few.yaml: gains: expected 2 gains (one per mode), got 1", out);
  ExpectRefused("stability " + problem + " --gains " + Write("wide.yaml", "gains: [[1, 2], [3, 4]]\n") + " --json " + out,
                "wide.yaml: gains[1]: expected 1x1 (inputs x states), got 1x2", out);
  ExpectRefused("stability " + problem + " --gains " + Path("missing.json") + " --json " + out, "cannot open file",
                out);
  // Without --gains the open loop is judged (StabilityOfModesWithoutInputOrGains); B in some modes only is refused.
  ExpectRefused("stability " + Write("mixed.yaml", "transition: [[1]]\nmodes:\n  - {F: [[0.5]]}\n") + " --gains " +
                    good + " --json " + out,
                "give no B", out);
  ExpectRefused("stability " +
                    Write("half.yaml", "transition: [[0.5, 0.5], [0.5, 0.5]]\nmodes:\n  - {F: [[0.5]]}\n  - {F: [[0.5]], B: [[1]]}\n") +
                    " --json " + out,
                "modes[1].B: missing required key", out);
  ExpectRefused("stability " + problem + " --gains " + good + " --stability-tolerance -1 --json " + out,
                "--stability-tolerance: expected a number in [0, 1)", out);
  ExpectRefused("stability " + Write("bad.yaml", "transition: [[1]]\nmodes:\n  - {F: [[1, 2]], B: [[1]]}\n") +
                    " --gains " + good + " --json " + out,
                "bad.yaml: modes", out);
  ExpectRefused("stability " + problem + " --gains " + good + " --json " + problem + "/out.json", "cannot write",
                problem + "/out.json");
}

// The scenario's design path (as `mjls reproduce` runs it) against `mjls design`
// on the exported file: the same doubles, bit for bit, for both methods.
TEST_F(SystemCommandsTest, ExportedProblemDesignsTheGainsOfReproduce) {
  const std::string problem = Path("srpar.yaml");
  const auto r = RunMjls("export --problem " + problem);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const hri::ScenarioDesign reference = hri::DesignControllers(apps::LoadScenario(""));
  for (const std::string method : {"lqr", "rr"}) {
    // The default RR design does not stabilize mode 2 (r ≈ 1.19): design exits 3 and still writes the gains.
    const auto d = RunMjls("design " + problem + " --method " + method + " --json " + Path(method + ".json"));
    ASSERT_TRUE(d.exit_code == 0 || d.exit_code == 3) << d.output;
    const nlohmann::json j = Read(method + ".json");
    const auto& K = method == "lqr" ? reference.lqr.K : reference.rr.K;
    ASSERT_EQ(j["iterations"], method == "lqr" ? reference.lqr.iterations : reference.rr.iterations);
    for (int i = 0; i < 2; ++i)
      for (int c = 0; c < 4; ++c)
        EXPECT_EQ(j["modes"][i]["K"][0][c].get<double>(), K[i](0, c)) << method << " mode " << i + 1 << " K" << c + 1;
  }
  // The file says where it came from.
  std::ifstream in(problem);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("State x = [dF_s/dt, F_s, phi_l, x_int]"), std::string::npos) << text;
}

TEST_F(SystemCommandsTest, ExportRefusesBadInputAndWritesNothing) {
  const std::string out = Path("out.yaml");
  ExpectRefused("export --scenario " + Path("missing.yaml") + " --problem " + out, "cannot open file", out);
  ExpectRefused("export --scenario " + std::string(MJLS_SOURCE_DIR "/examples/two_mode_rr.yaml") + " --problem " + out,
                "this is a design problem file", out);
  ExpectRefused("export", "--problem is required", "");
}

// `stability --detector`: the gain of the detected mode (issue 24, item 5). Scalar modes and an
// i.i.d. chain (rows π = (0.4, 0.6)) make the pair state i.i.d. with law π_j ψ_jm, so
// r_σ(𝒯) = Σ_jm π_j ψ_jm a_jm², a_jm = f_j + b_j k_m: a_11 = 1.5, a_12 = 1.8, a_21 = −0.5,
// a_22 = 0.1. Under Ψ = [0.9 0.1; 0.05 0.95]: 0.4(0.9·2.25 + 0.1·3.24) + 0.6(0.05·0.25 + 0.95·0.01)
// = 0.9528. Under Ψ(e): 0.906 + 0.54 e, so e* = 0.094/0.54 = 0.1740740…
const char* kIid = R"(transition: [[0.4, 0.6], [0.4, 0.6]]
modes:
  - {F: [[2.0]], B: [[1.0]]}
  - {F: [[0.5]], B: [[2.0]]}
)";

TEST_F(SystemCommandsTest, StabilityWithADetector) {
  const std::string problem = Write("iid.yaml", kIid), gains = Write("g.yaml", "gains: [[-0.5], [-0.2]]\n");
  const std::string psi = Write("psi.yaml", "detector: [[0.9, 0.1], [0.05, 0.95]]\n");
  const auto r =
      RunMjls("stability " + problem + " --gains " + gains + " --detector " + psi + " --json " + Path("d.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = Read("d.json");
  const nlohmann::json& d = j["detector"];
  EXPECT_NEAR(d["mean_square"]["radius"].get<double>(), 0.9528, 1e-14);
  EXPECT_EQ(d["mean_square"]["verdict"], "stable");
  EXPECT_EQ(d["file"], psi);
  EXPECT_EQ(d["pair_modes"], nlohmann::json::parse("[[1, 1], [1, 2], [2, 1], [2, 2]]"));
  const nlohmann::json& t = d["tolerance"];
  const double exact = 0.094 / 0.54;
  EXPECT_LT(t["error_rate"].get<double>(), exact);
  EXPECT_GT(t["first_not_stable"].get<double>(), exact - 1e-8);
  EXPECT_LE(t["first_not_stable"].get<double>() - t["error_rate"].get<double>(), 1e-6);
  EXPECT_EQ(t["verdict_at_error_rate"], "stable");
  EXPECT_EQ(t["termination"], "converged");
  EXPECT_EQ(t["max_error_rate"], 0.5);
  EXPECT_NE(r.output.find("r_sigma(T) = 0.9528"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("e* = 0.17407"), std::string::npos) << r.output;
  // The plain verdicts are those without --detector, whose JSON has no "detector".
  const auto plain = RunMjls("stability " + problem + " --gains " + gains + " --json " + Path("plain.json"));
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  nlohmann::json without = j;
  without.erase("detector");
  EXPECT_EQ(Read("plain.json"), without);
  EXPECT_EQ(plain.output.find("detect"), std::string::npos) << plain.output;
  // The bare matrix reads the same; a perfect detector gives the plain mean-square radius exactly.
  const std::string bare = Write("bare.yaml", "[[0.9, 0.1], [0.05, 0.95]]\n");
  ASSERT_EQ(RunMjls("stability " + problem + " --gains " + gains + " --detector " + bare + " --json " +
                    Path("bare.json")).exit_code, 0);
  nlohmann::json b = Read("bare.json")["detector"];
  b["file"] = psi;
  EXPECT_EQ(b, d);
  const std::string perfect = Write("eye.yaml", "detector: [[1, 0], [0, 1]]\n");
  ASSERT_EQ(RunMjls("stability " + problem + " --gains " + gains + " --detector " + perfect + " --json " +
                    Path("eye.json")).exit_code, 0);
  const nlohmann::json eye = Read("eye.json");
  EXPECT_EQ(eye["detector"]["mean_square"]["radius"], eye["mean_square"]["radius"]);
  EXPECT_EQ(eye["detector"]["pair_modes"].size(), 2u);
}

TEST_F(SystemCommandsTest, StabilityRefusesABadDetectorAndWritesNothing) {
  const std::string problem = Write("iid.yaml", kIid), gains = Write("g.yaml", "gains: [[-0.5], [-0.2]]\n");
  const std::string out = Path("out.json");
  const auto refused = [&](const std::string& file, const std::string& text, const std::string& message) {
    ExpectRefused("stability " + problem + " --gains " + gains + " --detector " + Write(file, text) + " --json " + out,
                  Path(file) + ": " + message, out);
  };
  refused("sum.yaml", "detector: [[0.9, 0.1], [0.2, 0.7]]\n", "detector: row 2 sums to 0.9, expected 1");
  refused("shape.yaml", "detector: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n",
          "detector: expected 2x2 (one row and column per mode), got 3x3");
  refused("entry.yaml", "[[1.5, -0.5], [0, 1]]\n", "detector: entry (1, 1) = 1.5, expected a probability in [0, 1]");
  refused("key.yaml", "detektor: [[1, 0], [0, 1]]\n", "detektor");
  ExpectRefused("stability " + problem + " --detector " + Path("missing.yaml") + " --json " + out, "cannot open file",
                out);
}

// A file handed to the command that does not read it is named, with the command that does.
TEST_F(SystemCommandsTest, WrongKindOfFileSaysWhichCommandReadsIt) {
  const std::string example = MJLS_SOURCE_DIR "/examples/two_mode_rr.yaml";
  ExpectRefused("analyze --scenario " + example + " --plants 1 --grid 1,1",
                "two_mode_rr.yaml: this is a design problem file (transition:, modes:), which mjls design and "
                "mjls stability read",
                "");
  const std::string scenario = MJLS_SOURCE_DIR "/scenarios/srpar_paper.yaml";
  ExpectRefused("design " + scenario, "srpar_paper.yaml: this is a scenario file", "");
  ExpectRefused("stability " + scenario + " --gains " + Write("g.yaml", "gains: [[1]]\n"),
                "`mjls export --scenario FILE --problem OUT.yaml`", "");
}

}  // namespace
}  // namespace mjls
