// The benchmark tables of a suite (`mjls bench`, apps/bench_command.cc) (io/bench_suite.h). Each analyze row is one hri::StudyScenario
// (`mjls analyze`'s function, with the row's design, case and reference), each
// tune row one tuning::TuneScenario (`mjls tune`'s), the safe region hri::SafeImpedanceRegion
// on the row's study: a cell holds the number the command prints, bit for bit.
// Every check runs before any row; run times go to timings.json only, so that two
// runs give the same bench.* bytes. A stop flag ends the bench after the current row.

#include "mjls/report/bench.h"

#include <chrono>
#include <fstream>
#include <sstream>

#include "mjls/hri/certificate.h"
#include "mjls/hri/study.h"
#include "mjls/io/option_text.h"
#include "mjls/io/study_json.h"
#include "mjls/io/tuning_json.h"
#include "mjls/io/gains_file.h"
#include "mjls/io/json.h"
#include "mjls/io/scenario_file.h"
#include "mjls/io/yaml_fields.h"
#include "mjls/report/report.h"
#include "mjls/tuning.h"

namespace mjls::report {

using io::BadInput;
using io::DumpJson;
using io::ItemKey;
using io::WithContext;
using core::NumericalFailure;

namespace {

constexpr char kNone[] = "—";

// Thrown from a study's progress callback when the bench is stopped, or when the row's time
// budget is spent.
struct Stopped {};
struct OverBudget {};

nlohmann::json Status(core::Termination termination, const std::string& message) {
  return {{"termination", ToString(termination)}, {"message", message}};
}

std::string Exact(double value) { return Format(value, 0); }

// lqr and rr are designed on each scenario; paper-lqr, paper-rr and a gains file are given gains.
bool Designed(const std::string& design) { return design == "lqr" || design == "rr"; }

// Every field of the suite the commands would refuse, refused before any row runs.
void CheckSuite(const io::BenchSuite& suite) {
  if (suite.analyze) {
    const io::BenchAnalyze& a = *suite.analyze;
    for (const io::BenchScenario& s : suite.scenarios)
      for (std::size_t d = 0; d < a.designs.size(); ++d)
        if (!Designed(a.designs[d]))
          WithContext(ItemKey("analyze.designs", d) + " (scenario " + s.name + ")",
                      [&] { io::LoadGains(a.designs[d], s.scenario.num_modes(), 1, 4); });
  }
  if (suite.tune) {
    for (std::size_t k = 0; k < suite.tune->runs.size(); ++k) {
      const io::BenchTuneRun& r = suite.tune->runs[k];
      const std::string where = ItemKey("tune.runs", k);
      core::DesignMethod method;
      if (!FromString(r.controller, &method))
        throw BadInput(where + ".controller: expected lqr or rr, got '" + r.controller + "'");
      tuning::Objective objective;
      if (!tuning::FromString(r.objective, &objective))
        throw BadInput(where + ".objective: expected stable-fraction, worst-radius, robust-region or "
                               "impedance-margin, got '" + r.objective + "'");
      tuning::TuneOptions options;
      options.optimizer = r.optimizer;
      options.max_evals = r.max_evals.value_or(suite.tune->max_evals);
      if (r.max_seconds) options.max_seconds = *r.max_seconds;
      std::string why;
      if (!options.IsValid(&why)) throw BadInput(where + "." + why);
      const bool smooth = objective == tuning::Objective::kWorstRadius ||
                          objective == tuning::Objective::kImpedanceMargin;
      if (r.optimizer == "ipopt" && !smooth)
        throw BadInput(where + ".optimizer: ipopt needs a smooth objective (worst-radius or impedance-margin)");
    }
  }
}

// The stop flag as a study's progress hook: a stopped bench abandons the study. With a time
// budget (seconds > 0), a study still running when it is spent is abandoned too.
core::ProgressCallback StopHook(const std::atomic<bool>* stop, double seconds = 0.0) {
  const auto start = std::chrono::steady_clock::now();
  return [stop, seconds, start](long long) {
    if (stop != nullptr && stop->load()) throw Stopped{};
    if (seconds > 0.0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > seconds)
      throw OverBudget{};
  };
}

std::string AnalyzeRowId(const io::BenchScenario& s, const std::string& design, const std::string& c,
                         const std::string& reference) {
  return s.name + "/" + design + "/" + c + (c == "minimal" ? "" : "/" + reference);
}

std::string TuneRowId(const io::BenchScenario& s, const io::BenchTuneRun& run) {
  return s.name + "/tune/" + run.controller + "/" + run.objective + "/" + run.optimizer;
}

// The row `id` of an earlier run (--resume), or null.
const BenchRow* Done(const BenchSettings& settings, const std::string& id) {
  for (const BenchRow& r : settings.done)
    if (r.id == id) return &r;
  return nullptr;
}

BenchRow AnalyzeRow(const io::BenchScenario& s, const io::BenchAnalyze& a, std::size_t d, const std::string& c,
                    const std::string& reference, const BenchSettings& settings, const std::atomic<bool>* stop) {
  const std::string& design = a.designs[d];
  BenchRow row;
  // K_v = B_v = 0: no reference enters the loop, one row per design.
  row.id = AnalyzeRowId(s, a.design_labels[d], c, reference);
  hri::ScenarioStudyOptions options;
  if (Designed(design)) options.controller = io::ParseDesignMethod(design, "design");
  options.study_case = io::ParseStudyCase(c, "case");
  if (!reference.empty()) options.reference = io::ParseReference(reference, "reference");
  if (!a.grid.empty()) options.grid = io::ParseGrid(a.grid, "grid");
  options.plants = a.plants;
  options.threads = settings.threads;
  options.fractions_only = a.fractions_only;
  options.communicator = settings.communicator;
  options.progress = StopHook(stop, a.max_seconds.value_or(0.0));
  if (!Designed(design)) options.gains = io::LoadGains(design, s.scenario.num_modes(), 1, 4);
  nlohmann::json& j = row.json;
  j = {{"id", row.id}, {"kind", "analyze"}, {"scenario", s.name}, {"design", a.design_labels[d]}, {"case", c}};
  if (a.max_seconds) j["budget"] = {{"max_seconds", *a.max_seconds}};
  try {
    const hri::ScenarioStudy study = hri::StudyScenario(s.scenario, options);
    row.seconds = study.seconds;
    nlohmann::json analyze = io::ScenarioStudyJson(study, s.source, Designed(design) ? "" : a.design_labels[d]);
    analyze.erase("seconds");
    analyze.erase("threads");
    j["analyze"] = analyze;
    if (a.safe_region_margin && c == "variable") {
      const hri::SafeRegion region = hri::SafeImpedanceRegion(study.result, *a.safe_region_margin);
      j["safe_region"] = io::SafeRegionJson(region, study.result.plants, s.scenario.robustness.seed);
    }
    j["status"] = Status(core::Termination::kConverged, "");
  } catch (const OverBudget&) {
    j["status"] = Status(core::Termination::kTimeLimit, "budget: the study ran past max_seconds = " +
                                                            Exact(*a.max_seconds) + " s; no result");
  } catch (const NumericalFailure& e) {
    row.failure = e.what();
    j["status"] = Status(core::Termination::kNumericalFailure, row.failure);
  }
  return row;
}

BenchRow TuneRow(const io::BenchScenario& s, const io::BenchTune& tune, const io::BenchTuneRun& run,
                 const BenchSettings& settings, const std::atomic<bool>* stop) {
  BenchRow row;
  row.tune = true;
  row.id = TuneRowId(s, run);
  tuning::TuningRequest request;
  request.controller = io::ParseDesignMethod(run.controller, "controller");
  request.objective = io::ParseObjective(run.objective, "objective");
  request.plants = tune.plants;
  request.threads = settings.threads;
  request.communicator = settings.communicator;
  tuning::ScenarioTuningOptions options;
  options.search.optimizer = run.optimizer;
  options.search.max_evals = run.max_evals.value_or(tune.max_evals);
  if (run.max_seconds) options.search.max_seconds = *run.max_seconds;
  options.search.seed = tune.seed;
  options.search.stop = stop;
  options.search.communicator = settings.communicator;
  options.validate_plants = tune.validate_plants.value_or(s.scenario.robustness.plants_per_mode);
  options.on_validation_plant = StopHook(stop);
  nlohmann::json& j = row.json;
  j = {{"id", row.id}, {"kind", "tune"}, {"scenario", s.name}, {"controller", run.controller},
       {"objective", run.objective}, {"optimizer", run.optimizer}};
  if (run.max_evals || run.max_seconds) {
    j["budget"] = {{"max_evals", options.search.max_evals}};
    if (run.max_seconds) j["budget"]["max_seconds"] = *run.max_seconds;
  }
  try {
    const tuning::Evaluator evaluator(tuning::MakeTuningProblem(s.scenario, request));
    const tuning::ScenarioTuning tuned = tuning::TuneScenario(evaluator, options);
    row.seconds = tuned.seconds;
    nlohmann::json result = io::TuningJson(evaluator, tuned, run.optimizer);
    result.erase("timing");
    j["tune"] = result;
    row.tuned_yaml = io::EmitScenario(tuned.tuned, io::TunedScenarioHeader(evaluator, tuned.result, run.optimizer));
    // The search's own outcome: max_iterations (the budget spent) is a result, interrupted is not.
    if (tuned.result.outcome.termination == core::Termination::kInterrupted)
      row.failure = "interrupted; the best design so far was written";
    j["status"] = Status(tuned.result.outcome.termination, tuned.result.outcome.message);
  } catch (const NumericalFailure& e) {
    row.failure = e.what();
    j["status"] = Status(core::Termination::kNumericalFailure, row.failure);
  }
  return row;
}

}  // namespace

long long BenchRowCount(const io::BenchSuite& suite) {
  std::size_t per_scenario = suite.tune ? suite.tune->runs.size() : 0;
  if (const auto& a = suite.analyze)
    for (const std::string& c : a->cases)
      per_scenario += a->designs.size() * (c == "minimal" ? 1 : std::max<std::size_t>(1, a->references.size()));
  return static_cast<long long>(per_scenario * suite.scenarios.size());
}

std::vector<BenchRow> RunBench(const io::BenchSuite& suite, const std::string& label, const BenchSettings& settings,
                               const std::atomic<bool>* stop) {
  WithContext(label, [&] { CheckSuite(suite); });
  // A study's time budget is this process's clock: under MPI the processes would not agree.
  if (settings.communicator != nullptr && suite.analyze && suite.analyze->max_seconds)
    throw BadInput(label + ": analyze.max_seconds: a time budget needs one process (no MPI launcher)");
  if (settings.on_start) settings.on_start(BenchRowCount(suite));
  std::vector<BenchRow> rows;
  auto stopped = [stop] { return stop != nullptr && stop->load(); };
  try {
    for (const io::BenchScenario& s : suite.scenarios) {
      if (const auto& a = suite.analyze) {
        const std::vector<std::string> references =
            a->references.empty() ? std::vector<std::string>{ToString(s.scenario.impedance.reference)} : a->references;
        for (std::size_t d = 0; d < a->designs.size(); ++d)
          for (const std::string& c : a->cases)
            for (std::size_t k = 0; k < (c == "minimal" ? 1 : references.size()); ++k) {
              if (stopped()) return rows;
              const std::string id = AnalyzeRowId(s, a->design_labels[d], c, references[k]);
              if (settings.on_row) settings.on_row(id);
              const BenchRow* done = Done(settings, id);
              rows.push_back(done != nullptr ? *done : AnalyzeRow(s, *a, d, c, references[k], settings, stop));
              if (settings.on_row_done) settings.on_row_done();
            }
      }
      if (const auto& t = suite.tune) {
        for (const io::BenchTuneRun& run : t->runs) {
          if (stopped()) return rows;
          if (settings.on_row) settings.on_row(TuneRowId(s, run));
          const BenchRow* done = Done(settings, TuneRowId(s, run));
          rows.push_back(done != nullptr ? *done : TuneRow(s, *t, run, settings, stop));
          if (settings.on_row_done) settings.on_row_done();
          if (rows.back().json["status"]["termination"] == "interrupted") return rows;
        }
      }
    }
  } catch (const Stopped&) {
    // The row under way is dropped: the rows done are the bench's result.
  }
  return rows;
}

namespace {

// A row's cells from its JSON (a resumed row shows what the run that computed it found): as
// displayed (Markdown, LaTeX: enough digits to show a radius's side of 1) or exact (CSV).
class Cells {
 public:
  explicit Cells(bool exact) : exact_(exact) {}
  void Text(const std::string& text) { cells_.push_back(text); }
  void Count(const nlohmann::json& n) { cells_.push_back(std::to_string(n.get<long long>())); }
  void Missing() { cells_.push_back(exact_ ? "" : kNone); }
  void Number(const nlohmann::json& v, int digits) { cells_.push_back(Shown(v, digits, false)); }
  void Radius(const nlohmann::json& v, int digits) { cells_.push_back(Shown(v, digits, true)); }
  /// "start → best".
  void Change(const nlohmann::json& start, const nlohmann::json& best, int digits, bool radius = false) {
    cells_.push_back(Shown(start, digits, radius) + " → " + Shown(best, digits, radius));
  }
  std::vector<std::string> Take() { return std::move(cells_); }

 private:
  std::string Shown(const nlohmann::json& v, int digits, bool radius) const {
    if (!v.is_number()) return exact_ ? "" : kNone;
    const double x = v.get<double>();
    return exact_ ? Exact(x) : radius ? RadiusText(x, digits) : Format(x, digits);
  }
  bool exact_;
  std::vector<std::string> cells_;
};

std::vector<std::string> AnalyzeCells(const nlohmann::json& row, bool safe_region, bool exact) {
  Cells c(exact);
  c.Text(row["scenario"]);
  c.Text(row["design"]);
  c.Text(row["case"]);
  const bool done = row.contains("analyze");
  if (row["case"] == "minimal" || !done) c.Missing(); else c.Text(row["analyze"]["reference"]);
  if (done) {
    const nlohmann::json& s = row["analyze"]["study"];
    c.Count(s["plants"]);
    c.Count(s["tests"]);
    c.Number(s["per_mode_stable_fraction"], 6);
    c.Count(s["verdicts"]["per_mode"]["marginal_structural"]);
    c.Count(s["verdicts"]["per_mode"]["undecided"]);
    c.Number(s["mss_stable_fraction"], 6);
    c.Count(s["verdicts"]["mean_square"]["undecided"]);
    c.Radius(s.value("worst_per_mode_radius", nlohmann::json()), 6);
    c.Radius(s.value("worst_mss_radius", nlohmann::json()), 6);
  } else {
    for (int k = 0; k < 9; ++k) c.Missing();
  }
  if (safe_region) {
    if (!row.contains("safe_region")) {
      c.Missing();
    } else if (row["safe_region"]["K_points"].get<int>() == 0) {
      c.Text("none");
    } else {
      const nlohmann::json& kv = row["safe_region"]["K_v"];
      c.Text(exact ? Exact(kv[0].get<double>()) + ":" + Exact(kv[1].get<double>())
                   : "[" + Format(kv[0].get<double>()) + ", " + Format(kv[1].get<double>()) + "]");
    }
  }
  c.Text(row["status"]["termination"]);
  return c.Take();
}

std::vector<std::string> TuneCells(const nlohmann::json& row, bool exact) {
  Cells c(exact);
  for (const char* key : {"scenario", "controller", "objective", "optimizer"}) c.Text(row[key]);
  if (row.contains("tune")) {
    const nlohmann::json& t = row["tune"];
    c.Change(t["initial"]["value"], t["best"]["value"], 4);
    if (t.contains("validation")) {
      const nlohmann::json& v = t["validation"];
      for (const char* key : {"mss_stable_fraction", "per_mode_stable_fraction"})
        c.Change(v["initial"][key], v["best"][key], 4);
      c.Change(v["initial"]["worst_radius"], v["best"]["worst_radius"], 5, true);
    } else {
      for (int k = 0; k < 3; ++k) c.Missing();
    }
    for (const char* key : {"ratio", "dc_gain"}) {
      Cells per_mode(exact);
      for (const auto& b : t["bandwidth"]) per_mode.Number(b[key], 4);
      std::string joined;
      for (const std::string& cell : per_mode.Take()) joined += (joined.empty() ? "" : " / ") + cell;
      c.Text(joined);
    }
    c.Count(t["evaluations"]);
  } else {
    for (int k = 0; k < 7; ++k) c.Missing();
  }
  c.Text(row["status"]["termination"]);
  return c.Take();
}

io::TextTable AnalyzeTable(const io::BenchSuite& suite, const std::vector<BenchRow>& rows, bool exact) {
  io::TextTable t;
  t.title = suite.name + ": robustness studies (mjls analyze)";
  t.note = "One row per scenario x design x case x reference conversion (one per design with minimal impedance, "
           "K_v = B_v = 0, where no reference enters), each the study of `mjls analyze` "
           "(the scenario's plants, grid and seed unless the suite sets them). Stable fractions: per-mode "
           "max r(A_i) < 1 (marginal at a structural z = 1 counted stable, as the paper's eq. 19) and "
           "mean-square r(T) < 1, both outside the undecided band; worst radii over every test, r(T) on the "
           "|λ|² scale; gains u = K x.";
  t.columns = {"scenario", "design", "case", "reference", "plants", "tests", "per-mode stable", "structural z = 1",
               "per-mode undecided", "MSS stable", "MSS undecided", "worst r(A_i)", "worst r(T) (|λ|²)"};
  t.numeric = {false, false, false, false, true, true, true, true, true, true, true, true, true};
  if (suite.analyze && suite.analyze->safe_region_margin) {
    t.columns.push_back("safe K_v (margin " + Format(*suite.analyze->safe_region_margin) + ")");
    t.numeric.push_back(false);
  }
  t.columns.push_back("status");
  t.numeric.push_back(false);
  const bool safe_region = suite.analyze && suite.analyze->safe_region_margin;
  for (const BenchRow& r : rows)
    if (!r.tune) t.rows.push_back(AnalyzeCells(r.json, safe_region, exact));
  return t;
}

io::TextTable TuneTable(const io::BenchSuite& suite, const std::vector<BenchRow>& rows, bool exact) {
  const io::BenchTune& tune = *suite.tune;
  io::TextTable t;
  t.title = suite.name + ": tuning runs (mjls tune)";
  t.note = "One row per scenario x run of `mjls tune` (" + std::to_string(tune.plants) + " tuning plants per mode, " +
           std::to_string(tune.max_evals) + " evaluations, seed " + std::to_string(tune.seed) +
           "). Objective on the tuning plants; MSS and per-mode fractions and the worst MSS radius (K_v ≥ 10, "
           "|λ|² scale) on the validation study (" +
           (tune.validate_plants ? std::to_string(*tune.validate_plants) : std::string("the scenario's")) +
           " plants per mode), start → tuned; bandwidth ratio (floor 0.8) and DC gain of the tuned design per mode.";
  t.columns = {"scenario", "controller", "objective", "optimizer", "objective (tuning plants)", "MSS fraction",
               "per-mode fraction", "worst r(T) (K_v ≥ 10)", "bandwidth ratio", "DC gain", "evaluations", "status"};
  t.numeric = {false, false, false, false, true, true, true, true, true, true, true, false};
  for (const BenchRow& r : rows)
    if (r.tune) t.rows.push_back(TuneCells(r.json, exact));
  return t;
}

// A tuned scenario's file name: the row's id with '/' and ':' as '_'.
std::string TunedName(const std::string& id) {
  std::string name = id;
  for (char& c : name)
    if (c == '/' || c == ':') c = '_';
  return "tuned/" + name + ".yaml";
}

nlohmann::json SuiteJson(const io::BenchSuite& suite, const std::string& label) {
  nlohmann::json scenarios = nlohmann::json::array();
  for (const io::BenchScenario& s : suite.scenarios)
    scenarios.push_back({{"name", s.name}, {"scenario", s.source}, {"robot_replaced", s.robot_replaced},
                         {"note", s.note}, {"robustness_seed", std::to_string(s.scenario.robustness.seed)}});
  nlohmann::json j = {{"name", suite.name}, {"file", label}, {"text", suite.text}, {"scenarios", scenarios}};
  if (suite.tune) j["tune_seed"] = std::to_string(suite.tune->seed);
  return j;
}

}  // namespace

nlohmann::json BenchStatus(const io::BenchSuite& suite, const std::vector<BenchRow>& rows, bool interrupted) {
  std::vector<std::string> failures, over_budget;
  for (const BenchRow& r : rows) {
    if (!r.failure.empty()) failures.push_back(r.id + ": " + r.failure);
    if (r.json["status"]["termination"] == "time_limit") over_budget.push_back(r.id);
  }
  std::string message = std::to_string(rows.size()) + " of " + std::to_string(BenchRowCount(suite)) + " rows";
  core::Termination termination = core::Termination::kConverged;
  if (interrupted) {
    termination = core::Termination::kInterrupted;
    message += "; interrupted";
  } else if (!failures.empty()) {
    termination = core::Termination::kNumericalFailure;
  }
  nlohmann::json status = {{"termination", ToString(termination)}, {"message", message}, {"failures", failures}};
  // Rows stopped by their budget (status time_limit) are results, not failures; listed (new key).
  if (!over_budget.empty()) status["over_budget"] = over_budget;
  return status;
}

std::vector<std::pair<std::string, std::string>> BenchFiles(const io::BenchSuite& suite, const std::string& label,
                                                            const std::vector<BenchRow>& rows, bool interrupted,
                                                            int threads) {
  std::vector<std::pair<std::string, std::string>> files;
  nlohmann::json j;
  j["suite"] = SuiteJson(suite, label);
  j["gain_convention"] = io::kGainConventionText;
  j["rows"] = nlohmann::json::array();
  nlohmann::json timings = {{"threads", threads}, {"rows", nlohmann::json::array()}};
  double total = 0.0;
  for (const BenchRow& r : rows) {
    j["rows"].push_back(r.json);
    timings["rows"].push_back({{"id", r.id}, {"seconds", r.seconds}});
    total += r.seconds;
    if (!r.tuned_yaml.empty()) files.emplace_back(TunedName(r.id), r.tuned_yaml);
  }
  timings["seconds"] = total;
  j["status"] = BenchStatus(suite, rows, interrupted);
  const std::string termination = j["status"]["termination"], message = j["status"]["message"];

  std::string md = "# " + suite.name + "\n\nWritten by `mjls bench " + label + " --out DIR`; the suite is DIR/suite.yaml, "
                   "every number with its inputs in DIR/bench.json, the run times in DIR/timings.json.\n\n";
  std::string tex;
  if (suite.analyze) {
    md += TableMarkdown(AnalyzeTable(suite, rows, false)) + "\n";
    tex += TableLatex(AnalyzeTable(suite, rows, false)) + "\n";
    files.emplace_back("bench_analyze.csv", TableCsv(AnalyzeTable(suite, rows, true)));
  }
  if (suite.tune) {
    md += TableMarkdown(TuneTable(suite, rows, false)) + "\n";
    tex += TableLatex(TuneTable(suite, rows, false)) + "\n";
    files.emplace_back("bench_tune.csv", TableCsv(TuneTable(suite, rows, true)));
  }
  md += "Status: " + termination + " (" + message + ").\n";
  files.emplace_back("bench.md", md);
  files.emplace_back("bench.tex", "% Written by mjls bench; needs \\usepackage{booktabs}.\n" + tex);
  files.emplace_back("bench.json", DumpJson(j) + "\n");
  files.emplace_back("suite.yaml", suite.text);
  files.emplace_back("timings.json", DumpJson(timings) + "\n");
  return files;
}

std::vector<BenchRow> ReadBenchRows(const std::string& dir, const io::BenchSuite& suite, const std::string& where) {
  auto read = [&](const std::string& name) {
    std::ifstream in(dir + "/" + name, std::ios::binary);
    if (!in) throw BadInput(where + ": cannot read " + name + " (expected the --out of an earlier mjls bench)");
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
  };
  nlohmann::json bench, timings;
  try {
    bench = nlohmann::json::parse(read("bench.json"));
    timings = nlohmann::json::parse(read("timings.json"));
    if (bench.at("suite").at("text") != suite.text)
      throw BadInput(where + ": bench.json is of another suite (its suite text differs from " + "this one's)");
    std::vector<BenchRow> rows;
    for (const nlohmann::json& row : bench.at("rows")) {
      if (row.at("status").at("termination") == "interrupted") continue;
      BenchRow r;
      r.id = row.at("id").get<std::string>();
      r.tune = row.at("kind") == "tune";
      r.json = row;
      if (row.at("status").at("termination") == "numerical_failure") r.failure = row["status"].at("message");
      for (const nlohmann::json& t : timings.at("rows"))
        if (t.at("id") == r.id) r.seconds = t.at("seconds").get<double>();
      if (r.tune) r.tuned_yaml = read(TunedName(r.id));
      rows.push_back(std::move(r));
    }
    return rows;
  } catch (const nlohmann::json::exception& e) {
    throw BadInput(where + ": bench.json or timings.json is not an mjls bench's (" + std::string(e.what()) + ")");
  }
}


}  // namespace mjls::report
