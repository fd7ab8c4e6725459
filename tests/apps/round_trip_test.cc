// Round trips between commands, through the binary: one meaning per concept
// (issue 22). Each test is a path a researcher takes from one command's output
// to another command's input, and each failed on the commit before its fix.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_utils.h"

namespace mjls {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;
using test::RunMjls;

const std::string kProblem = std::string(MJLS_SOURCE_DIR) + "/examples/two_mode_rr.yaml";

std::string Quote(const std::string& path) { return "'" + path + "'"; }
bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

class RoundTrip : public test::TempDirTest {
 protected:
  RoundTrip() : TempDirTest("round_trip") {}
  nlohmann::json Json(const std::string& name) const {
    std::ifstream in(Path(name));
    return nlohmann::json::parse(in);
  }
  // `mjls ARGS` run inside the test's directory (for relative output paths).
  CommandResult RunHere(const std::string& args) const {
    return test::RunCommand("cd " + Quote(dir_.string()) + " && '" MJLS_BINARY "' " + args);
  }
  bool Empty() const { return fs::is_empty(dir_); }
};

// One output-path policy: a missing directory is refused whatever the path's
// form, and nothing is created. Before, `nodir/a.json` was refused while
// `./nodir/a.json` and absolute paths silently created the directories.
TEST_F(RoundTrip, AMissingOutputDirectoryIsRefusedInEveryPathForm) {
  for (const std::string& out :
       std::vector<std::string>{"nodir/a.json", "./nodir/a.json", "./nodir/deeper/a.json", Path("nodir/x/a.json")}) {
    const CommandResult r = RunHere("design " + Quote(kProblem) + " --quiet --json " + Quote(out));
    EXPECT_EQ(r.exit_code, 2) << out << ": " << r.output;
    EXPECT_TRUE(Contains(r.output, "does not exist")) << out << ": " << r.output;
    EXPECT_TRUE(Empty()) << out << " created something";
  }
  const CommandResult d = RunHere("reproduce --quiet --no-figures --out nodir/out");
  EXPECT_EQ(d.exit_code, 2) << d.output;
  EXPECT_TRUE(Contains(d.output, "does not exist")) << d.output;
  EXPECT_TRUE(Empty());
}

// A device output that fails leaves no regular output behind: devices are
// written before files are renamed into place (out.json stayed before).
TEST_F(RoundTrip, AFailingDeviceOutputLeavesNoOtherOutput) {
  const CommandResult r = RunMjls("analyze --quiet --plants 2 --grid 2,2 --json " + Quote(Path("out.json")) +
                                  " --csv /dev/full");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Contains(r.output, "/dev/full")) << r.output;
  EXPECT_TRUE(Empty());
}

// Gains carry their sign: MATLAB's dlqr gains (u = −K x), declared as such,
// give the loop of the paper's u = K x gains; undeclared, they are another loop.
TEST_F(RoundTrip, GainsDeclaredAsMatlabsGiveTheSameLoop) {
  ASSERT_EQ(RunMjls("design " + Quote(kProblem) + " --method rr --quiet --json " + Quote(Path("d.json"))).exit_code, 0);
  const nlohmann::json design = Json("d.json");
  EXPECT_EQ(design["gain_convention"], "u = K x");
  nlohmann::json negated = nlohmann::json::array();
  for (const auto& mode : design["modes"]) {
    nlohmann::json K = mode["K"];
    for (auto& row : K)
      for (auto& v : row) v = -v.get<double>();
    negated.push_back(K);
  }
  std::ofstream(Path("matlab.json")) << nlohmann::json{{"gains", negated}, {"convention", "u = -K x"}}.dump();
  std::ofstream(Path("plain.json")) << nlohmann::json{{"gains", negated}}.dump();

  const auto stability = [&](const std::string& gains, const std::string& flags, const std::string& out) {
    return RunMjls("stability " + Quote(kProblem) + " --quiet --gains " + Quote(Path(gains)) + " " + flags +
                   " --json " + Quote(Path(out)));
  };
  ASSERT_EQ(stability("d.json", "", "paper.json").exit_code, 0);
  ASSERT_EQ(stability("matlab.json", "", "declared.json").exit_code, 0);
  ASSERT_EQ(stability("plain.json", "--gain-convention u=-Kx", "flag.json").exit_code, 0);
  ASSERT_EQ(stability("plain.json", "", "undeclared.json").exit_code, 0);
  const double paper = Json("paper.json")["mean_square"]["radius"].get<double>();
  EXPECT_EQ(Json("declared.json")["mean_square"]["radius"].get<double>(), paper);
  EXPECT_EQ(Json("flag.json")["mean_square"]["radius"].get<double>(), paper);
  EXPECT_EQ(Json("declared.json")["modes"][0]["K"], design["modes"][0]["K"]);  // written as u = K x
  EXPECT_EQ(Json("declared.json")["gain_convention"], "u = K x");
  EXPECT_GT(std::abs(Json("undeclared.json")["mean_square"]["radius"].get<double>() - paper), 1e-3);

  const CommandResult conflict = stability("matlab.json", "--gain-convention u=Kx", "c.json");
  EXPECT_EQ(conflict.exit_code, 2) << conflict.output;
  EXPECT_TRUE(Contains(conflict.output, "contradicts")) << conflict.output;
  EXPECT_FALSE(fs::exists(Path("c.json")));
  const CommandResult bad = stability("plain.json", "--gain-convention u=Kx^T", "c.json");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_TRUE(Contains(bad.output, "--gain-convention: expected u = K x")) << bad.output;
  // The printed table says the sign.
  const CommandResult printed = RunMjls("design " + Quote(kProblem) + " --method rr");
  EXPECT_TRUE(Contains(printed.output, "u = K x")) << printed.output;
}

// Messages number list items from 1, as modes are numbered in every file.
TEST_F(RoundTrip, MessagesNumberModesAndRowsFromOne) {
  std::ofstream(Path("g.yaml")) << "gains: [[1, 2, 3], [1, 2]]\n";
  const CommandResult r = RunMjls("stability " + Quote(kProblem) + " --gains " + Quote(Path("g.yaml")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Contains(r.output, "gains[2]: expected 1x3 (inputs x states), got 1x2")) << r.output;
  // One prefix per message (it read "transition: transition: row 1 ...").
  std::ifstream in(kProblem);
  std::string problem((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  problem.replace(problem.find("[[0.6, 0.4]"), 11, "[[0.5, 0.4]");
  std::ofstream(Path("p.yaml")) << problem;
  const CommandResult t = RunMjls("design " + Quote(Path("p.yaml")));
  EXPECT_EQ(t.exit_code, 2) << t.output;
  EXPECT_TRUE(Contains(t.output, "transition: row 1")) << t.output;
  EXPECT_FALSE(Contains(t.output, "transition: transition")) << t.output;
}


// CLI11's own errors read like the project's: the subcommand, what was wrong,
// and where the help is.
TEST_F(RoundTrip, ParseErrorsNameTheSubcommandAndItsHelp) {
  const CommandResult flag = RunMjls("design " + Quote(kProblem) + " --metod rr");
  EXPECT_EQ(flag.exit_code, 2) << flag.output;
  EXPECT_TRUE(Contains(flag.output, "mjls design: unknown argument")) << flag.output;
  EXPECT_TRUE(Contains(flag.output, "--metod")) << flag.output;
  EXPECT_TRUE(Contains(flag.output, "(see `mjls design --help`)")) << flag.output;
  const CommandResult sub = RunMjls("desing " + Quote(kProblem));
  EXPECT_EQ(sub.exit_code, 2) << sub.output;
  EXPECT_TRUE(Contains(sub.output, "unknown subcommand 'desing'; did you mean design?")) << sub.output;
}


// Switches between consecutive rows of a simulated log (t,mode,...).
int Switches(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  int switches = 0, last = 0;
  while (std::getline(in, line)) {
    const int mode = std::stoi(line.substr(line.find(',') + 1));
    switches += last != 0 && mode != last;
    last = mode;
  }
  return switches;
}

// `transition` is the chain per sample step in simulate and identify alike:
// a log simulated from it, identified, written with --scenario-out and
// simulated again switches at the same rate (identify estimates the per-step
// chain from the labels; simulate used to hold 1-3 s segments and draw from
// the row, so a per-step chain with p_ii = 0.999 gave almost no switch).
TEST_F(RoundTrip, IdentifyThenSimulateKeepsTheSwitchingRate) {
  const std::string scenario = std::string(MJLS_SOURCE_DIR) + "/scenarios/identification_example.yaml";
  ASSERT_EQ(RunMjls("simulate --quiet --scenario " + Quote(scenario) + " --duration 80 --seed 4 --log " +
                    Quote(Path("a.csv"))).exit_code, 0);
  const CommandResult id = RunMjls("identify --quiet " + Quote(Path("a.csv")) + " --scenario " + Quote(scenario) +
                                   " --json " + Quote(Path("id.json")) + " --scenario-out " + Quote(Path("out.yaml")));
  ASSERT_EQ(id.exit_code, 0) << id.output;
  const nlohmann::json j = Json("id.json");
  for (int i = 0; i < 2; ++i) {  // the scenario's chain, p_ii = 0.999, within the 95 % interval
    EXPECT_LE(j["transition"]["ci95_lower"][i][i].get<double>(), 0.999);
    EXPECT_GE(j["transition"]["ci95_upper"][i][i].get<double>(), 0.999);
    EXPECT_EQ(j["modes"][i]["status"]["termination"], "converged");
  }
  ASSERT_EQ(RunMjls("simulate --quiet --scenario " + Quote(Path("out.yaml")) + " --duration 80 --seed 5 --log " +
                    Quote(Path("b.csv"))).exit_code, 0);
  const int before = Switches(Path("a.csv")), after = Switches(Path("b.csv"));
  // 80 s at a mean dwell of 2 s: about 40 switches each (Poisson, σ ≈ 6.3).
  EXPECT_GE(before, 20);
  EXPECT_LE(before, 60);
  EXPECT_GE(after, 20);
  EXPECT_LE(after, 60);
}

}  // namespace
}  // namespace mjls
