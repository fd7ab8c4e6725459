#include "mjls/io/bench_suite.h"

#include <cmath>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mjls/io/scenario_file.h"
#include "mjls/io/yaml_fields.h"

namespace mjls::io {
namespace {

// The suite's folder, against which relative paths are read.
std::string Resolve(const std::string& suite_path, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return relative;
  return (std::filesystem::path(suite_path).parent_path() / p).lexically_normal().string();
}

// A list of strings (a single string is a list of one), each non-empty.
std::vector<std::string> ReadStrings(const YAML::Node& node, const std::string& where) {
  std::vector<std::string> out;
  if (node.IsScalar()) {
    out.push_back(ReadString(node, where));
  } else if (node.IsSequence() && node.size() > 0) {
    for (std::size_t i = 0; i < node.size(); ++i) out.push_back(ReadString(node[i], ItemKey(where, i)));
  } else {
    throw BadInput(where + ": expected a non-empty list of names");
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    if (std::count(out.begin(), out.end(), out[i]) > 1) throw BadInput(where + ": " + out[i] + " given twice");
  return out;
}

void CheckMembers(const std::vector<std::string>& values, const std::string& where,
                  const std::vector<std::string>& allowed, const std::string& expected) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (std::find(allowed.begin(), allowed.end(), values[i]) == allowed.end())
      throw BadInput(ItemKey(where, i) + ": expected " + expected + ", got '" + values[i] + "'");
}

int ReadCount(const YAML::Node& node, const std::string& where, int least) {
  const int n = ReadInt(node, where);
  if (n < least) throw BadInput(where + ": expected an integer >= " + std::to_string(least) + ", got " + node.Scalar());
  return n;
}

hri::Scenario BuiltinScenario(const std::string& name) {
  if (name == "paper") return LoadScenario("");
  const bool robust = name == "tuned-rr";
  return WithContext("embedded scenarios/srpar_tuned_" + std::string(robust ? "rr" : "lqr") + ".yaml",
                     [&] { return ParseScenario(YAML::Load(TunedScenarioText(robust))); });
}

BenchScenario DecodeScenario(const YAML::Node& node, const std::string& where, const std::string& suite_path) {
  if (!node.IsMap()) throw BadInput(where + ": expected {name, scenario[, robot, note]}");
  RejectUnknownKeys(node, where, {"name", "scenario", "robot", "note"});
  BenchScenario s;
  s.name = ReadString(Require(node, where, "name"), JoinKey(where, "name"));
  if (s.name.empty() || s.name.find_first_of("/\\ \t") != std::string::npos)
    throw BadInput(JoinKey(where, "name") + ": expected a name without blanks or slashes, got '" + s.name + "'");
  s.source = ReadString(Require(node, where, "scenario"), JoinKey(where, "scenario"));
  if (node["note"]) s.note = ReadString(node["note"], JoinKey(where, "note"));
  const auto& builtins = kBenchBuiltinScenarios;
  if (std::find(builtins.begin(), builtins.end(), s.source) != builtins.end()) {
    s.scenario = BuiltinScenario(s.source);
  } else {
    if (s.source.empty())
      throw BadInput(JoinKey(where, "scenario") + ": expected paper, tuned-lqr, tuned-rr or a scenario file");
    s.path = Resolve(suite_path, s.source);
    s.scenario = WithContext(JoinKey(where, "scenario"), [&] { return LoadScenario(s.path); });
  }
  if (const YAML::Node robot = node["robot"]) {
    s.scenario.robot = ParseRobot(robot, JoinKey(where, "robot"));
    s.robot_replaced = true;
    WithContext(where, [&] { s.scenario.Validate(); });
  }
  return s;
}

// A time budget: seconds > 0, finite.
double ReadSeconds(const YAML::Node& node, const std::string& where) {
  const double seconds = ReadDouble(node, where);
  if (!(seconds > 0.0 && std::isfinite(seconds)))
    throw BadInput(where + ": expected a time budget in seconds > 0, got " + node.Scalar());
  return seconds;
}

BenchAnalyze DecodeAnalyze(const YAML::Node& node, const std::string& suite_path) {
  const std::string where = "analyze";
  if (!node.IsMap()) throw BadInput("analyze: expected a mapping {designs, cases, ...}");
  RejectUnknownKeys(node, where, {"designs", "cases", "references", "plants", "grid", "fractions_only", "safe_region",
                                 "max_seconds"});
  BenchAnalyze a;
  a.design_labels = ReadStrings(Require(node, where, "designs"), "analyze.designs");
  for (std::size_t i = 0; i < a.design_labels.size(); ++i) {
    const std::string& d = a.design_labels[i];
    const bool named = d == "lqr" || d == "rr" || d == "paper-lqr" || d == "paper-rr";
    const std::string path = named ? d : Resolve(suite_path, d);
    std::error_code ec;
    if (!named && !std::filesystem::is_regular_file(path, ec))
      throw BadInput(ItemKey("analyze.designs", i) + ": expected lqr, rr, paper-lqr, paper-rr or a gains file, got '" +
                     d + "' (no such file: " + path + ")");
    a.designs.push_back(path);
  }
  if (node["cases"]) {
    a.cases = ReadStrings(node["cases"], "analyze.cases");
    CheckMembers(a.cases, "analyze.cases", {"minimal", "variable"}, "minimal or variable");
  }
  if (node["references"]) {
    a.references = ReadStrings(node["references"], "analyze.references");
    CheckMembers(a.references, "analyze.references", {"torque", "force"}, "torque or force");
  }
  if (node["plants"]) a.plants = ReadCount(node["plants"], "analyze.plants", 1);
  if (const YAML::Node g = node["grid"]) {
    const std::string error = "analyze.grid: expected [nK, nB], two integers >= 1";
    if (!g.IsSequence() || g.size() != 2) throw BadInput(error);
    int n[2];
    for (int k = 0; k < 2; ++k) {
      try {
        n[k] = ReadInt(g[k], "analyze.grid");
      } catch (const std::invalid_argument&) {
        throw BadInput(error);
      }
      if (n[k] < 1) throw BadInput(error + ", got " + g[k].Scalar());
    }
    a.grid = std::to_string(n[0]) + "," + std::to_string(n[1]);
  }
  if (node["fractions_only"]) a.fractions_only = ReadBool(node["fractions_only"], "analyze.fractions_only");
  if (const YAML::Node s = node["safe_region"]) {
    const double margin = ReadDouble(s, "analyze.safe_region");
    if (!(margin >= 0.0 && margin < 1.0))
      throw BadInput("analyze.safe_region: expected a margin in [0, 1) on the |lambda| scale, got " + s.Scalar());
    if (a.fractions_only)
      throw BadInput("analyze.safe_region: needs the radii, not fractions_only: true");
    a.safe_region_margin = margin;
  }
  if (node["max_seconds"]) a.max_seconds = ReadSeconds(node["max_seconds"], "analyze.max_seconds");
  return a;
}

BenchTune DecodeTune(const YAML::Node& node) {
  if (!node.IsMap()) throw BadInput("tune: expected a mapping {runs, plants, max_evals, seed, validate_plants}");
  RejectUnknownKeys(node, "tune", {"runs", "plants", "max_evals", "seed", "validate_plants"});
  BenchTune t;
  const YAML::Node runs = Require(node, "tune", "runs");
  if (!runs.IsSequence() || runs.size() == 0)
    throw BadInput("tune.runs: expected a list of {controller, objective, optimizer}");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string where = ItemKey("tune.runs", i);
    if (!runs[i].IsMap()) throw BadInput(where + ": expected {controller, objective, optimizer}");
    RejectUnknownKeys(runs[i], where, {"controller", "objective", "optimizer", "max_evals", "max_seconds"});
    BenchTuneRun r;
    if (runs[i]["controller"]) r.controller = ReadString(runs[i]["controller"], JoinKey(where, "controller"));
    if (runs[i]["objective"]) r.objective = ReadString(runs[i]["objective"], JoinKey(where, "objective"));
    if (runs[i]["optimizer"]) r.optimizer = ReadString(runs[i]["optimizer"], JoinKey(where, "optimizer"));
    if (runs[i]["max_evals"]) r.max_evals = ReadCount(runs[i]["max_evals"], JoinKey(where, "max_evals"), 1);
    if (runs[i]["max_seconds"]) r.max_seconds = ReadSeconds(runs[i]["max_seconds"], JoinKey(where, "max_seconds"));
    t.runs.push_back(r);
  }
  if (node["plants"]) t.plants = ReadCount(node["plants"], "tune.plants", 1);
  if (node["max_evals"]) t.max_evals = ReadCount(node["max_evals"], "tune.max_evals", 1);
  if (node["seed"]) t.seed = ReadSeed(node["seed"], "tune.seed");
  if (node["validate_plants"]) t.validate_plants = ReadCount(node["validate_plants"], "tune.validate_plants", 0);
  return t;
}

BenchSuite DecodeSuite(const YAML::Node& root, const std::string& path) {
  if (!root.IsMap()) throw BadInput("expected a suite: a mapping {name, scenarios, analyze, tune}");
  RejectUnknownKeys(root, "", {"name", "scenarios", "analyze", "tune"});
  BenchSuite suite;
  suite.name = ReadString(Require(root, "", "name"), "name");
  const YAML::Node list = Require(root, "", "scenarios");
  if (!list.IsSequence() || list.size() == 0)
    throw BadInput("scenarios: expected a list of {name, scenario[, robot, note]}");
  for (std::size_t i = 0; i < list.size(); ++i) {
    suite.scenarios.push_back(DecodeScenario(list[i], ItemKey("scenarios", i), path));
    for (std::size_t k = 0; k < i; ++k)
      if (suite.scenarios[k].name == suite.scenarios[i].name)
        throw BadInput(JoinKey(ItemKey("scenarios", i), "name") + ": " + suite.scenarios[i].name + " given twice");
  }
  if (root["analyze"]) suite.analyze = DecodeAnalyze(root["analyze"], path);
  if (root["tune"]) suite.tune = DecodeTune(root["tune"]);
  if (!suite.analyze && !suite.tune) throw BadInput("expected an analyze: or a tune: section (or both)");
  return suite;
}

}  // namespace

BenchSuite ParseBenchSuite(const std::string& text, const std::string& path) {
  const YAML::Node root = LoadYamlText(text, path);
  BenchSuite suite = WithContext(path, [&] { return DecodeSuite(root, path); });
  suite.text = text;
  return suite;
}

BenchSuite LoadBenchSuite(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw BadInput(path + ": is a directory, expected a suite file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadInput(path + ": cannot open the suite file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseBenchSuite(text.str(), path);
}

}  // namespace mjls::io
