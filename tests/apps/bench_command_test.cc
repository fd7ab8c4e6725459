// `mjls bench` through the binary: the numbers of `mjls reproduce` and `mjls tune`, bit for
// bit; the same bytes on every run; nothing written but --out; bad suites refused.

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "bench_test_utils.h"
#include "mjls/io/scenario_file.h"
#include "mjls/io/table_formats.h"
#include "test_utils.h"

namespace mjls::test {
namespace {

namespace fs = std::filesystem;

class BenchCommand : public TempDirTest {
 public:
  BenchCommand() : TempDirTest("bench") {}

  // The default scenario made small (20 plants, a 3 x 3 grid), as suite.yaml's neighbour.
  std::string SmallScenario() const {
    YAML::Node root = YAML::Load(io::DefaultScenarioText());
    root["robustness"]["plants_per_mode"] = 20;
    root["robustness"]["grid"] = YAML::Load("[3, 3]");
    root["simulation"]["duration"] = 1.0;
    root["lqr"]["horizon"] = 1500;
    YAML::Emitter out;
    out << root;
    return Write("scenarios/small.yaml", std::string(out.c_str()) + "\n");
  }
};

const char kPaperLikeSuite[] = R"(name: small paper
scenarios:
  - name: small
    scenario: scenarios/small.yaml
analyze:
  designs: [lqr, rr, paper-lqr, paper-rr]
  cases: [minimal, variable]
  references: [force, torque]
)";

// The small scenario's bench holds every number reproduce's results.json has for it (the
// gains, the studies of both designs in both cases and conversions, the published gains'
// fractions), as doubles equal to the last bit.
TEST_F(BenchCommand, SmallPaperSuiteGivesReproducesNumbersToTheLastBit) {
  fs::create_directories(Path("scenarios"));
  const std::string scenario = SmallScenario();
  const std::string suite = Write("suite.yaml", kPaperLikeSuite);
  const CommandResult bench = RunMjls("bench '" + suite + "' --out '" + Path("bench") + "' --quiet --threads 2");
  ASSERT_EQ(bench.exit_code, 0) << bench.output;
  const CommandResult reproduce =
      RunMjls("reproduce --no-figures --quiet --threads 1 --scenario '" + scenario + "' --out '" + Path("r") + "'");
  ASSERT_EQ(reproduce.exit_code, 0) << reproduce.output;
  const nlohmann::json b = nlohmann::json::parse(ReadText(Path("bench/bench.json")));
  const nlohmann::json r = nlohmann::json::parse(ReadText(Path("r/results.json")));
  ExpectBenchMatchesReproduce(b, r, "small");
  EXPECT_EQ(b["rows"].size(), 12u);
  EXPECT_EQ(b["status"]["termination"], "converged");
  EXPECT_EQ(b["suite"]["text"], kPaperLikeSuite);
  EXPECT_EQ(b["suite"]["scenarios"][0]["robustness_seed"], "20240601");
}

const char kMixedSuite[] = R"(name: mixed
scenarios:
  - name: small
    scenario: scenarios/small.yaml
analyze:
  designs: [rr, paper-lqr]
  cases: [variable]
  safe_region: 0.001
tune:
  plants: 5
  max_evals: 4
  seed: 3
  validate_plants: 5
  runs:
    - {controller: lqr, objective: stable-fraction, optimizer: nlopt:LN_BOBYQA}
)";

// Two runs (1 and 2 threads) write the same bytes in every file but timings.json, and write
// nothing outside --out: not in the suite's folder, not in the source tree.
TEST_F(BenchCommand, TwoRunsGiveTheSameBytesAndWriteOnlyTheOutput) {
  fs::create_directories(Path("scenarios"));
  SmallScenario();
  const std::string suite = Write("suite.yaml", kMixedSuite);
  const auto before = SourceTreeSnapshot();
  for (const char* run : {"one", "two"}) {
    const std::string threads = std::string(run) == "one" ? "1" : "2";
    const CommandResult r = RunMjls("bench '" + suite + "' --out '" + Path(run) + "' --quiet --threads " + threads);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_EQ(SourceTreeSnapshot(), before) << "the source tree changed";
  std::vector<std::string> top;
  for (const auto& e : fs::directory_iterator(dir_)) top.push_back(e.path().filename().string());
  std::sort(top.begin(), top.end());
  EXPECT_EQ(top, (std::vector<std::string>{"one", "scenarios", "suite.yaml", "two"}));
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(Path("one"))) {
    if (!e.is_regular_file() || e.path().filename() == "timings.json") continue;
    const std::string relative = fs::relative(e.path(), Path("one")).string();
    EXPECT_EQ(ReadText(e.path().string()), ReadText(Path("two/" + relative))) << relative;
    ++compared;
  }
  // bench.md, bench.tex, bench.json, suite.yaml, two CSVs and the tuned scenario.
  EXPECT_EQ(compared, 7);
  EXPECT_NE(ReadText(Path("one/timings.json")).find("\"seconds\""), std::string::npos);
  EXPECT_EQ(ReadText(Path("one/bench.json")).find("seconds"), std::string::npos) << "a run time in bench.json";
}

// A tune row is the run of `mjls tune` with the same options: its JSON (run time aside) and
// its tuned scenario are tune's, byte for byte.
TEST_F(BenchCommand, TuneRowIsMjlsTunesRun) {
  fs::create_directories(Path("scenarios"));
  const std::string scenario = SmallScenario();
  const std::string suite = Write("suite.yaml", kMixedSuite);
  ASSERT_EQ(RunMjls("bench '" + suite + "' --out '" + Path("b") + "' --quiet").exit_code, 0);
  const CommandResult tune = RunMjls("tune --quiet --scenario '" + scenario +
                                     "' --controller lqr --objective stable-fraction --optimizer nlopt:LN_BOBYQA "
                                     "--plants 5 --max-evals 4 --seed 3 --validate-plants 5 --out '" +
                                     Path("t.yaml") + "' --json '" + Path("t.json") + "'");
  ASSERT_EQ(tune.exit_code, 0) << tune.output;
  nlohmann::json expected = nlohmann::json::parse(ReadText(Path("t.json")));
  expected.erase("timing");
  const nlohmann::json b = nlohmann::json::parse(ReadText(Path("b/bench.json")));
  ASSERT_EQ(b["rows"].size(), 3u);
  EXPECT_EQ(b["rows"][2]["tune"], expected);
  EXPECT_EQ(ReadText(Path("b/tuned/small_tune_lqr_stable-fraction_nlopt_LN_BOBYQA.yaml")), ReadText(Path("t.yaml")));
  // The safe region of the variable rows, from the rows' own study.
  EXPECT_TRUE(b["rows"][0].contains("safe_region"));
  EXPECT_EQ(b["rows"][0]["safe_region"]["plants"], b["rows"][0]["analyze"]["study"]["plants"]);
}

// --resume keeps the finished rows of an earlier run as they are and computes the others: the
// result is the bytes of one whole run (timings aside), and the kept rows' times are the earlier run's.
TEST_F(BenchCommand, ResumeKeepsTheFinishedRowsAndGivesTheBytesOfOneRun) {
  fs::create_directories(Path("scenarios"));
  SmallScenario();
  const std::string suite = Write("suite.yaml", kMixedSuite);
  ASSERT_EQ(RunMjls("bench '" + suite + "' --out '" + Path("full") + "' --quiet").exit_code, 0);
  // An interrupted run as Ctrl-C leaves it: the first row done, the others not.
  fs::create_directories(Path("part"));
  nlohmann::json bench = nlohmann::json::parse(ReadText(Path("full/bench.json")));
  bench["rows"].erase(1);
  bench["rows"].erase(1);
  bench["status"]["termination"] = "interrupted";
  Write("part/bench.json", bench.dump());
  nlohmann::json timings = nlohmann::json::parse(ReadText(Path("full/timings.json")));
  timings["rows"][0]["seconds"] = 12345.0;
  Write("part/timings.json", timings.dump());
  const CommandResult r =
      RunMjls("bench '" + suite + "' --resume '" + Path("part") + "' --out '" + Path("part") + "' --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"bench.json", "bench.md", "bench.tex", "bench_analyze.csv", "bench_tune.csv",
                        "tuned/small_tune_lqr_stable-fraction_nlopt_LN_BOBYQA.yaml"})
    EXPECT_EQ(ReadText(Path(std::string("part/") + f)), ReadText(Path(std::string("full/") + f))) << f;
  const nlohmann::json resumed = nlohmann::json::parse(ReadText(Path("part/timings.json")));
  EXPECT_EQ(resumed["rows"][0]["seconds"], 12345.0) << "the finished row was computed again";
  EXPECT_NE(resumed["rows"][1]["seconds"], 12345.0);
  // Another suite's output is refused.
  const std::string other = Write("other.yaml", std::string(kMixedSuite) + "# changed\n");
  const CommandResult refused =
      RunMjls("bench '" + other + "' --resume '" + Path("full") + "' --out '" + Path("x") + "'");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.output.find("--resume " + Path("full") + ": bench.json is of another suite"), std::string::npos)
      << refused.output;
  EXPECT_FALSE(fs::exists(Path("x")));
}

// Bad suites: exit 2, one line naming the field and what was expected, no output directory.
TEST_F(BenchCommand, BadSuitesExitTwoNamingTheFieldAndWriteNothing) {
  fs::create_directories(Path("scenarios"));
  SmallScenario();
  struct Case {
    std::string name, text, message;
  };
  const std::string head = "name: bad\nscenarios:\n  - {name: small, scenario: scenarios/small.yaml}\n";
  const std::vector<Case> cases = {
      {"no_section", head, "expected an analyze: or a tune: section"},
      {"unknown_key", head + "analyze: {designs: [lqr]}\nplants: 3\n", "unknown key"},
      {"bad_case", head + "analyze: {designs: [lqr], cases: [minimum]}\n",
       "analyze.cases[1]: expected minimal or variable, got 'minimum'"},
      {"bad_reference", head + "analyze: {designs: [lqr], references: [force, tork]}\n",
       "analyze.references[2]: expected torque or force, got 'tork'"},
      {"missing_gains", head + "analyze: {designs: [lqr, gains/none.yaml]}\n",
       "analyze.designs[2]: expected lqr, rr, paper-lqr, paper-rr or a gains file, got 'gains/none.yaml'"},
      {"bad_grid", head + "analyze: {designs: [lqr], grid: [3, 0]}\n", "analyze.grid: expected [nK, nB]"},
      {"bad_plants", head + "analyze: {designs: [lqr], plants: 0}\n", "analyze.plants: expected an integer >= 1"},
      {"safe_without_radii", head + "analyze: {designs: [lqr], fractions_only: true, safe_region: 0.001}\n",
       "analyze.safe_region: needs the radii"},
      {"bad_margin", head + "analyze: {designs: [lqr], safe_region: 1.5}\n", "analyze.safe_region: expected a margin"},
      {"twice", head + "analyze: {designs: [lqr, lqr]}\n", "analyze.designs: lqr given twice"},
      {"bad_scenario", "name: bad\nscenarios:\n  - {name: s, scenario: nowhere.yaml}\nanalyze: {designs: [lqr]}\n",
       "scenarios[1].scenario: "},
      {"bad_robot", "name: bad\nscenarios:\n  - {name: s, scenario: paper, robot: {K_s: 1}}\nanalyze: {designs: [lqr]}\n",
       "scenarios[1].robot.jacobian: missing required key"},
      {"same_name",
       "name: bad\nscenarios:\n  - {name: s, scenario: paper}\n  - {name: s, scenario: tuned-rr}\nanalyze: {designs: [lqr]}\n",
       "scenarios[2].name: s given twice"},
      {"bad_objective", head + "tune: {runs: [{objective: fastest}]}\n",
       "tune.runs[1].objective: expected stable-fraction"},
      {"bad_optimizer", head + "tune: {runs: [{optimizer: nlopt:LN_FOO}]}\n", "tune.runs[1].optimizer: expected one of"},
      {"ipopt_not_smooth", head + "tune: {runs: [{optimizer: ipopt}]}\n",
       "tune.runs[1].optimizer: ipopt needs a smooth objective"},
      {"bad_seed", head + "tune: {runs: [{}], seed: -1}\n", "tune.seed: expected an integer >= 0"},
  };
  for (const Case& c : cases) {
    const std::string suite = Write(c.name + ".yaml", c.text);
    const std::string out = Path("out_" + c.name);
    const CommandResult r = RunMjls("bench '" + suite + "' --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(suite + ": "), std::string::npos) << c.name << " does not name the file: " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.name << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
  const CommandResult missing = RunMjls("bench '" + Path("none.yaml") + "' --out '" + Path("out") + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("none.yaml: cannot open the suite file"), std::string::npos) << missing.output;
  const CommandResult no_out = RunMjls("bench '" + Write("ok.yaml", head + "analyze: {designs: [lqr]}\n") + "'");
  EXPECT_EQ(no_out.exit_code, 2);
  EXPECT_NE(no_out.output.find("--out"), std::string::npos) << no_out.output;
}

// An output directory of other files is not replaced (no marker bench.json).
TEST_F(BenchCommand, RefusesToReplaceADirectoryOfOtherFiles) {
  const std::string suite = Write("ok.yaml", "name: ok\nscenarios:\n  - {name: p, scenario: paper}\nanalyze: {designs: [lqr]}\n");
  fs::create_directories(Path("mine"));
  Write("mine/thesis.tex", "keep");
  const CommandResult r = RunMjls("bench '" + suite + "' --out '" + Path("mine") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
  EXPECT_EQ(ReadText(Path("mine/thesis.tex")), "keep");
}

// The table writers: CSV quoting, Markdown pipes, LaTeX's special characters and symbols.
TEST(TableFormats, EscapeWhatEachFormatNeeds) {
  io::TextTable t;
  t.title = "T_1 & co";
  t.columns = {"a", "r(T) (|λ|²)"};
  t.numeric = {false, true};
  t.rows = {{"x, \"y\"", "0.5 → 0.9"}, {"100%", "≥ 1 $"}};
  EXPECT_EQ(io::TableCsv(t), "a,r(T) (|λ|²)\n\"x, \"\"y\"\"\",0.5 → 0.9\n100%,≥ 1 $\n");
  const std::string md = io::TableMarkdown(t);
  EXPECT_NE(md.find("| a | r(T) (\\|λ\\|²) |\n|---|---:|\n"), std::string::npos) << md;
  const std::string tex = io::TableLatex(t);
  EXPECT_NE(tex.find("\\caption{T\\_1 \\& co}"), std::string::npos) << tex;
  EXPECT_NE(tex.find("\\begin{tabular}{lr}\n\\toprule\n"), std::string::npos) << tex;
  EXPECT_NE(tex.find("x, \"y\" & 0.5 $\\to$ 0.9 \\\\\n100\\% & $\\geq$ 1 \\$ \\\\\n\\bottomrule"), std::string::npos)
      << tex;
  EXPECT_NE(tex.find("r(T) (|$\\lambda$|$^2$)"), std::string::npos) << tex;
}

}  // namespace
}  // namespace mjls::test

namespace mjls::test {
namespace {

// Per-row budgets (issue 25): an analyze row past its time budget stops with status time_limit
// and no result, recorded in the row and in the bench's status; a tune run's own evaluation
// budget replaces the section's. Neither is a failure (exit 0); a budget <= 0 is refused.
TEST_F(BenchCommand, RowsOverTheirBudgetStopWithStatusTimeLimitAndAreRecorded) {
  const std::string suite = Write("budget.yaml", R"(name: budgets
scenarios:
  - name: paper
    scenario: paper
analyze:
  designs: [lqr]
  cases: [variable]
  plants: 400
  max_seconds: 0.000001
tune:
  plants: 5
  max_evals: 20
  validate_plants: 0
  runs:
    - {controller: lqr, objective: stable-fraction, max_evals: 3}
)");
  const CommandResult r = RunMjls("bench '" + suite + "' --out '" + Path("b") + "' --quiet --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json bench = nlohmann::json::parse(ReadText(Path("b/bench.json")));
  const nlohmann::json& analyze = bench["rows"][0];
  EXPECT_EQ(analyze["status"]["termination"], "time_limit") << analyze.dump();
  EXPECT_EQ(analyze["budget"]["max_seconds"], 1e-6);
  EXPECT_FALSE(analyze.contains("analyze"));
  EXPECT_EQ(bench["status"]["termination"], "converged");
  EXPECT_EQ(bench["status"]["over_budget"], nlohmann::json::array({analyze["id"]}));
  const nlohmann::json& tune = bench["rows"][1];
  EXPECT_EQ(tune["budget"]["max_evals"], 3);
  EXPECT_EQ(tune["tune"]["evaluations"], 3);
  EXPECT_EQ(tune["status"]["termination"], "max_iterations");
  EXPECT_NE(ReadText(Path("b/bench.md")).find("time_limit"), std::string::npos);

  const std::string bad = Write("bad.yaml", R"(name: bad
scenarios: [{name: paper, scenario: paper}]
analyze: {designs: [lqr], max_seconds: 0}
)");
  const CommandResult refused = RunMjls("bench '" + bad + "' --out '" + Path("x") + "' --quiet");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("analyze.max_seconds"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(Path("x")));
}

}  // namespace
}  // namespace mjls::test
