// The Python module `mjls` (package python/mjls, extension mjls._mjls): the
// libraries' entry points as functions, as the CLI calls them (hri::StudyScenario,
// hri::CertifyScenario, identification::IdentifySession, tuning::TuneScenario),
// with the encoders of mjls::io: results are the dicts of the commands' JSON, to
// the last bit. Messages name the keywords where the CLI names its flags.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <glog/logging.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "arguments.h"
#include "bindings.h"
#include "convert.h"
#include "interrupt.h"
#include "mjls/core/types.h"
#include "mjls/hri/certificate.h"
#include "mjls/hri/study.h"
#include "mjls/identification/log.h"
#include "mjls/identification/session.h"
#include "mjls/io/file_identity.h"
#include "mjls/io/gains_file.h"
#include "mjls/io/identification_files.h"
#include "mjls/io/json.h"
#include "mjls/io/mat_file.h"
#include "mjls/io/option_text.h"
#include "mjls/io/personalize.h"
#include "mjls/io/scenario_file.h"
#include "mjls/io/study_json.h"
#include "mjls/io/tune_history.h"
#include "mjls/io/tuning_json.h"
#include "mjls/io/yaml_fields.h"
#include "mjls/tuning/scenario_tuning.h"

namespace mjls::python {
namespace {

namespace id = mjls::identification;
using io::BadInput;

// The class of mjls.NumericalError (set at import).
PyObject* g_numerical_error = nullptr;



// A long call (analyze, tune): its cancel hook `stop` (RunInterruptibly) and
// `done` of `total` units for a progress(done, total) callback.
struct Watch {
  std::atomic<bool> stop{false};
  std::atomic<long long> done{0}, total{0};

  // A study's progress callback: throws once `stop` is set, else counts (if `count`).
  core::ProgressCallback OnPlant(bool count) {
    return [this, count](long long units) {
      if (stop.load(std::memory_order_relaxed)) throw Interrupted();
      if (count) done.fetch_add(units, std::memory_order_relaxed);
    };
  }
  // RunInterruptibly's poll: progress(done, total) when the count changed; empty for None.
  std::function<void()> Poll(const py::object& progress) {
    if (progress.is_none()) return {};
    if (!PyCallable_Check(progress.ptr())) throw BadInput("progress: expected None or a callable progress(done, total)");
    return [this, progress, last = -1LL]() mutable {
      const long long d = done.load();
      if (d == last) return;
      last = d;
      progress(d, total.load());
    };
  }
};

// grid=None | (nK, nB) | "nK,nB".
std::optional<std::array<int, 2>> GridArgument(const py::object& grid) {
  if (grid.is_none()) return std::nullopt;
  if (py::isinstance<py::str>(grid)) return io::ParseGrid(grid.cast<std::string>(), "grid");
  if ((py::isinstance<py::tuple>(grid) || py::isinstance<py::list>(grid)) && py::len(grid) == 2)
    return std::array<int, 2>{IntArgument(grid[py::int_(0)], "grid", 1, "two integers >= 1 as (nK, nB)"),
                              IntArgument(grid[py::int_(1)], "grid", 1, "two integers >= 1 as (nK, nB)")};
  throw BadInput("grid: expected two integers >= 1 as (nK, nB), got " + py::repr(grid).cast<std::string>());
}

// The per-grid-point results as (nK, nB) arrays, and the per-test radii when kept.
py::dict StudyArrays(const hri::RobustnessResult& r) {
  py::dict arrays;
  arrays["K_v"] = ToArray(r.K_v_values);
  arrays["B_v"] = ToArray(r.B_v_values);
  auto grid = [&](auto field) {
    std::vector<double> v;
    for (const auto& p : r.grid) v.push_back(field(p));
    return ToArray(v).reshape({r.grid_K, r.grid_B});
  };
  arrays["per_mode_stable_fraction"] = grid([](const auto& p) { return p.per_mode_stable_fraction; });
  arrays["mss_stable_fraction"] = grid([](const auto& p) { return p.mss_stable_fraction; });
  if (r.radii) {
    arrays["worst_per_mode_radius"] = grid([](const auto& p) { return p.worst_per_mode_radius; });
    arrays["worst_mss_radius"] = grid([](const auto& p) { return p.worst_mss_radius; });
  }
  if (!r.mss_radius.empty()) {
    arrays["per_mode_radius"] = ToArray(r.per_mode_radius);
    arrays["mss_radius"] = ToArray(r.mss_radius);
  }
  return arrays;
}

// Gains given as data: a dict in the gains-file schema (a design() result
// too), or the list of gains itself.
YAML::Node GainsNode(const py::object& gains) {
  if (py::isinstance<py::dict>(gains)) return ToYaml(gains, "gains");
  YAML::Node root(YAML::NodeType::Map);
  root["gains"] = ToYaml(gains, "gains");
  return root;
}

py::dict Analyze(const py::object& scenario, const py::object& controller, const std::string& study_case,
                 const py::object& reference, const py::object& grid, const py::object& plants,
                 const py::object& threads, const py::object& gains, const std::string& gain_convention,
                 bool fractions_only, bool radii, const py::object& progress) {
  hri::ScenarioStudyOptions options;
  if (!controller.is_none()) options.controller = io::ParseDesignMethod(controller.cast<std::string>(), "controller");
  options.study_case = io::ParseStudyCase(study_case, "case");
  if (!reference.is_none()) options.reference = io::ParseReference(reference.cast<std::string>(), "reference");
  options.grid = GridArgument(grid);
  if (!plants.is_none()) options.plants = IntArgument(plants, "plants", 1, "an integer >= 1");
  options.threads = Threads(threads);
  options.fractions_only = fractions_only;
  options.keep_radii = radii;
  Watch watch;
  options.progress = watch.OnPlant(/*count=*/true);
  const std::function<void()> poll = watch.Poll(progress);
  const ScenarioArgument sa = ReadScenarioArgument(scenario);
  std::string gains_source;
  const bool gains_given = !gains.is_none();
  const bool gains_as_data = gains_given && !AsPath(gains, &gains_source);
  if (gains_as_data) gains_source = "python";
  const YAML::Node gains_node = gains_as_data ? GainsNode(gains) : YAML::Node();
  std::string label;
  hri::ScenarioStudy study;
  RunInterruptibly(&watch.stop, [&] {
    const hri::Scenario sc = LoadScenarioArgument(sa, &label);
    if (gains_given) {
      const io::GainConvention declared = io::GainConventionOption(gain_convention, "gain_convention");
      options.gains = gains_as_data ? io::ParseGains(gains_node, "gains", sc.num_modes(), 1, 4, declared)
                                    : io::LoadGains(gains_source, sc.num_modes(), 1, 4, declared);
    }
    watch.total = options.plants.value_or(sc.robustness.plants_per_mode);
    study = io::WithScenarioLabel(label, [&] { return hri::StudyScenario(sc, options); });
  }, poll);
  py::dict out = FromJson(io::ScenarioStudyJson(study, label, gains_source));
  out["arrays"] = StudyArrays(study.result);
  return out;
}

// K_v=None | (lo, hi) | "lo:hi"; the range itself is checked by hri::CertifyOptionsFor.
std::optional<std::array<double, 2>> RangeArgument(const py::object& range, const std::string& name) {
  if (range.is_none()) return std::nullopt;
  if (py::isinstance<py::str>(range)) return io::ParseRange(range.cast<std::string>(), name);
  if ((py::isinstance<py::tuple>(range) || py::isinstance<py::list>(range)) && py::len(range) == 2) {
    try {
      return std::array<double, 2>{range[py::int_(0)].cast<double>(), range[py::int_(1)].cast<double>()};
    } catch (const py::cast_error&) {
    }
  }
  throw BadInput(name + ": expected (lo, hi) with 0 <= lo <= hi, got " + py::repr(range).cast<std::string>());
}

// The certificate's keywords shared by certify and personalize, as hri::CertifyRequest.
hri::CertifyRequest CertifyRequestArgument(const py::object& plants, double confidence, const py::object& seed,
                                           const py::object& K_v, const py::object& B_v, const py::object& grid,
                                           double margin, const py::object& threads) {
  hri::CertifyRequest request;
  if (!plants.is_none()) request.plants = IntArgument(plants, "plants", 1, "an integer >= 1");
  request.confidence = confidence;
  if (!seed.is_none()) {
    if (seed.cast<long long>() < 0) throw BadInput("seed: expected an integer >= 0");
    request.seed = seed.cast<std::uint64_t>();
  }
  request.K_v = RangeArgument(K_v, "K_v");
  request.B_v = RangeArgument(B_v, "B_v");
  request.grid = GridArgument(grid);
  request.margin = margin;
  request.threads = Threads(threads);
  return request;
}

py::dict Certify(const py::object& scenario, const py::object& controller, const py::object& plants,
                 double confidence, const py::object& seed, const py::object& K_v, const py::object& B_v,
                 const py::object& grid, const std::string& region, double margin, const py::object& threads,
                 const py::object& progress) {
  std::optional<core::DesignMethod> method;  // parsed first, as before the other keywords
  if (!controller.is_none()) method = io::ParseDesignMethod(controller.cast<std::string>(), "controller");
  hri::CertifyRequest request = CertifyRequestArgument(plants, confidence, seed, K_v, B_v, grid, margin, threads);
  request.controller = method;
  if (region != "given" && region != "safe")
    throw BadInput("region: expected given or safe, got '" + io::EscapeControlCharacters(region) + "'");
  request.safe_region = region == "safe";
  const ScenarioArgument sa = ReadScenarioArgument(scenario);
  std::string label;
  hri::Scenario sc = LoadScenarioArgument(sa, &label);
  hri::ScenarioCertifyOptions options =
      io::WithScenarioLabel(label, [&] { return hri::CertifyOptionsFor(request, &sc); });
  Watch watch;
  options.certify.study.progress = watch.OnPlant(/*count=*/true);
  options.stage = [&watch](const std::string&, long long plants) {
    watch.done = 0;
    watch.total = plants;
  };
  hri::ScenarioCertificate certificate;
  RunInterruptibly(&watch.stop, [&] { certificate = hri::CertifyScenario(sc, options); }, watch.Poll(progress));
  if (certificate.outcome.termination == core::Termination::kNumericalFailure)
    RaiseNumericalError(certificate.outcome.message, {{"status", io::ToJson(certificate.outcome)}});
  return FromJson(io::CertificateJson(certificate, sc, label, options.controller));
}

std::vector<id::ExperimentLog> ReadLogs(const py::object& logs, const std::string& column_spec) {
  id::LogColumnMap columns;
  try {
    columns = id::ParseLogColumnMap(column_spec);
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("columns: ") + e.what());
  }
  std::vector<py::object> items;
  std::string path;
  if (AsPath(logs, &path) || py::isinstance<py::dict>(logs)) {
    items.push_back(logs);
  } else {
    for (const auto& item : logs) items.push_back(py::reinterpret_borrow<py::object>(item));
  }
  if (items.empty()) throw BadInput("logs: expected at least one log (a path or a dict of columns)");
  std::vector<std::string> paths;
  std::vector<std::string> csv(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string where = io::ItemKey("logs", i);
    if (AsPath(items[i], &path)) {
      paths.push_back(path);
    } else if (py::isinstance<py::dict>(items[i])) {
      csv[i] = LogCsv(items[i].cast<py::dict>(), where);
    } else {
      throw BadInput(where + ": expected a path or a dict of columns (t, mode, phi_l, F_s [, omega_l, tau_h])");
    }
  }
  io::RejectRepeatedInputs(paths, "logs");
  std::vector<id::ExperimentLog> out;
  py::gil_scoped_release release;
  for (std::size_t i = 0, p = 0; i < items.size(); ++i) {
    if (csv[i].empty()) {
      out.push_back(io::ReadLogFile(paths[p++], columns, /*mode_required=*/false));
    } else {
      std::istringstream in(csv[i]);
      out.push_back(id::ParseLogCsv(in, io::ItemKey("logs", i), {}, /*mode_required=*/false));
    }
  }
  return out;
}

// modes=None | S | "auto" (io::ParseModes gives the message).
int ModesArgument(const py::object& modes) {
  if (modes.is_none()) return 0;
  if (py::isinstance<py::str>(modes)) return io::ParseModes(modes.cast<std::string>(), "modes");
  if (PyIndex_Check(modes.ptr()) && !py::isinstance<py::bool_>(modes))  // int, NumPy integers
    return io::ParseModes(py::str(py::int_(modes)).cast<std::string>(), "modes");
  throw BadInput("modes: expected a positive number of modes or auto, got " + py::repr(modes).cast<std::string>());
}

// The decoded modes as arrays: t, mode, probability (and log, 1-based, with several logs), as --labels-out.
py::dict LabelArrays(const std::vector<id::ExperimentLog>& logs, const std::vector<id::SampleLabels>& labels) {
  std::vector<double> t, probability;
  std::vector<int> mode, log;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    t.insert(t.end(), logs[i].t.begin(), logs[i].t.end());
    mode.insert(mode.end(), labels[i].mode.begin(), labels[i].mode.end());
    probability.insert(probability.end(), labels[i].probability.begin(), labels[i].probability.end());
    log.insert(log.end(), logs[i].size(), static_cast<int>(i) + 1);
  }
  py::dict out;
  if (logs.size() > 1) out["log"] = py::array_t<int>(log.size(), log.data());
  out["t"] = ToArray(t);
  out["mode"] = py::array_t<int>(mode.size(), mode.data());
  out["probability"] = ToArray(probability);
  return out;
}

// The session's set-up with the scenario argument (None, a path, a dict or YAML text).
io::SessionSetUp SetUpSession(const id::SessionOptions& options, const py::object& scenario) {
  const ScenarioArgument sa = ReadScenarioArgument(scenario);
  return io::SetUpSession(
      options, sa.is_dict ? io::ScenarioNode{sa.node, "scenario", "scenario"} : io::LoadScenarioNode(sa.path));
}

// identification::IdentifySession without the GIL; a decoder that fails raises its message.
id::SessionResult IdentifyLogs(const std::vector<id::ExperimentLog>& data, const io::SessionSetUp& setup) {
  id::SessionResult r;
  {
    py::gil_scoped_release release;
    r = id::IdentifySession(data, setup.robot, setup.options);
  }
  if (!r.switching.failure.empty()) throw core::NumericalFailure(r.switching.failure);
  return r;
}

py::dict Identify(const py::object& logs, const py::object& scenario, const py::object& modes, bool ignore_mode_column,
                  int bootstrap, long long seed, bool scenario_out, const std::string& loss,
                  const std::string& covariance, const std::string& interpolation, double gap_factor, int substeps,
                  const py::object& threads, const std::string& columns) {
  id::SessionOptions options;
  options.fit.loss = io::ParseLoss(loss, "loss");
  options.fit.covariance = io::ParseCovariance(covariance, "covariance");
  options.fit.interpolation = io::ParseInterpolation(interpolation, "interpolation");
  options.fit.gap_factor = gap_factor;
  options.fit.substeps = substeps;
  options.fit.num_threads = Threads(threads);
  options.modes = ModesArgument(modes);
  options.ignore_mode_column = ignore_mode_column;
  options.bootstrap = bootstrap;
  if (seed < 0) throw BadInput("seed: expected an integer >= 0");
  options.seed = static_cast<std::uint64_t>(seed);
  const io::SessionSetUp setup = SetUpSession(options, scenario);
  const std::vector<id::ExperimentLog> data = ReadLogs(logs, columns);
  const id::SessionResult r = IdentifyLogs(data, setup);
  const nlohmann::json json = io::SessionJson(r);
  if (!r.failure.empty()) RaiseNumericalError(r.failure, json);
  py::dict result = FromJson(json);
  if (!r.switching.labels.empty()) result["labels"] = LabelArrays(data, r.switching.labels);
  if (scenario_out) result["scenario_out"] = io::ScenarioWithModes(setup.scenario, r);
  return result;
}

// `mjls personalize`: identify (as Identify, with the CLI's defaults), then io::Personalize.
py::dict Personalize(const py::object& logs, const py::object& scenario, const py::object& modes,
                     bool ignore_mode_column, const std::string& columns, int tune_evals, int tune_plants,
                     const py::object& plants, double confidence, const py::object& seed, const py::object& K_v,
                     const py::object& B_v, const py::object& grid, double margin, const py::object& threads,
                     const py::object& progress) {
  io::PersonalizeOptions options;
  options.tune_evals = tune_evals;
  options.tune_plants = tune_plants;
  options.certify = CertifyRequestArgument(plants, confidence, seed, K_v, B_v, grid, margin, threads);
  const hri::CertifyRequest& request = options.certify;
  std::string why;
  if (!options.IsValid(&why)) throw BadInput(why);
  id::SessionOptions session;
  session.fit.num_threads = request.threads;
  session.modes = ModesArgument(modes);
  session.ignore_mode_column = ignore_mode_column;
  const io::SessionSetUp setup = SetUpSession(session, scenario);
  const std::vector<id::ExperimentLog> data = ReadLogs(logs, columns);
  const id::SessionResult r = IdentifyLogs(data, setup);
  const nlohmann::json identification = io::SessionJson(r);
  if (!r.failure.empty()) RaiseNumericalError(r.failure + "; nothing written", identification);
  Watch watch;
  options.stop = &watch.stop;
  options.stage = [&watch](const std::string&, long long count, const std::string&) {
    watch.done = 0;
    watch.total = count;
  };
  options.on_evaluation = [&watch] { watch.done.fetch_add(1, std::memory_order_relaxed); };
  options.on_plant = watch.OnPlant(/*count=*/true);
  io::Personalization p;
  const std::string person = io::ScenarioWithModes(setup.scenario, r);
  RunInterruptibly(&watch.stop, [&] { p = io::Personalize(setup.scenario.name, r.fit, identification, person, options); },
                   watch.Poll(progress));
  if (p.certificate.outcome.termination == core::Termination::kNumericalFailure)
    RaiseNumericalError(p.certificate.outcome.message +
                            " (a smaller B_v range, a smaller margin or tune_evals N); nothing written",
                        {{"status", io::ToJson(p.certificate.outcome)}});
  py::dict out, files;
  for (const auto& [name, text] : p.files) {
    files[py::str(name)] = text;
    const std::string key = name.substr(0, name.find('.'));
    const bool is_json = name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0;
    out[py::str(key)] = is_json ? FromJson(nlohmann::json::parse(text)) : py::object(py::str(text));
  }
  out["files"] = files;
  return out;
}

// parameters= as a list of names or a comma-separated string.
std::vector<std::string> ParameterNames(const py::object& parameters) {
  if (py::isinstance<py::str>(parameters)) return io::SplitList(parameters.cast<std::string>());
  std::vector<std::string> names;
  for (const auto& p : parameters) names.push_back(py::str(p).cast<std::string>());
  return names;
}

// bounds= as a dict {name: (lo, hi)} or a list of "NAME=LO:HI".
std::vector<tuning::ParameterBound> BoundsArgument(const py::object& bounds) {
  std::vector<tuning::ParameterBound> out;
  if (!py::isinstance<py::dict>(bounds)) {
    for (const std::string& spec : bounds.cast<std::vector<std::string>>())
      out.push_back(io::ParseParameterBound(spec, "bounds"));
    return out;
  }
  for (const auto& item : bounds.cast<py::dict>()) {
    const std::string name = py::str(item.first).cast<std::string>();
    const py::object range = py::reinterpret_borrow<py::object>(item.second);
    tuning::ParameterBound b;
    if (!tuning::FromString(name, &b.parameter)) throw BadInput("bounds " + name + ": unknown parameter '" + name + "'");
    if (py::len(range) != 2) throw BadInput("bounds " + name + ": expected (LO, HI)");
    b.lower = range[py::int_(0)].cast<double>();
    b.upper = range[py::int_(1)].cast<double>();
    out.push_back(b);
  }
  return out;
}

py::dict Tune(const py::object& scenario, const py::kwargs& kwargs) {
  tuning::TuningRequest request;
  tuning::ScenarioTuningOptions options;
  tuning::TuneOptions& search = options.search;
  std::optional<int> validate_plants;
  std::string history, resume;
  int threads = Threads(py::none());
  py::object progress = py::none();
  for (const auto& item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    const py::object v = py::reinterpret_borrow<py::object>(item.second);
    if (v.is_none()) continue;  // the default
    if (key == "controller") request.controller = io::ParseDesignMethod(v.cast<std::string>(), "controller");
    else if (key == "objective") request.objective = io::ParseObjective(v.cast<std::string>(), "objective");
    else if (key == "parameters") request.parameters = tuning::ParametersNamed(ParameterNames(v));
    else if (key == "bounds") request.bounds = BoundsArgument(v);
    else if (key == "optimizer") search.optimizer = v.cast<std::string>();
    else if (key == "max_evals") search.max_evals = v.cast<int>();
    else if (key == "max_seconds") search.max_seconds = v.cast<double>();
    else if (key == "seed") {
      if (v.cast<long long>() < 0) throw BadInput("seed: expected an integer >= 0");
      search.seed = v.cast<std::uint64_t>();
    } else if (key == "starts") search.starts = v.cast<int>();
    else if (key == "plants") request.plants = v.cast<int>();
    else if (key == "kv_min") request.kv_min = v.cast<double>();
    else if (key == "target_stiffness") request.target_stiffness = v.cast<double>();
    else if (key == "bandwidth_floor") request.bandwidth_floor = v.cast<double>();
    else if (key == "floor_margin") request.floor_margin = v.cast<double>();
    else if (key == "threads") threads = Threads(v);
    else if (key == "validate_plants") {
      validate_plants = v.cast<int>();
      if (*validate_plants < 0)
        throw BadInput("validate_plants: expected an integer >= 0 (0: no validation), got " + std::to_string(*validate_plants));
    } else if (key == "history") AsPath(v, &history);
    else if (key == "resume") AsPath(v, &resume);
    else if (key == "progress") progress = v;
    else
      throw py::type_error("tune() got an unexpected keyword argument '" + key + "'");
  }
  request.threads = threads;
  const ScenarioArgument sa = ReadScenarioArgument(scenario);
  std::string label;
  const tuning::Evaluator evaluator(tuning::MakeTuningProblem(LoadScenarioArgument(sa, &label), request));
  std::string why;
  if (!search.IsValid(&why)) throw BadInput(why);
  if (!resume.empty()) search.replay = io::ReadHistory(resume, evaluator);
  std::unique_ptr<io::HistoryWriter> writer;
  if (!history.empty()) writer = std::make_unique<io::HistoryWriter>(history, evaluator);
  Watch watch;
  watch.total = search.max_evals;
  search.stop = &watch.stop;
  search.on_evaluation = [&](const tuning::HistoryEntry& h, bool) {
    if (writer) writer->Append(h.index, h.evaluation);
    watch.done.fetch_add(1, std::memory_order_relaxed);
  };
  options.validate_plants = validate_plants.value_or(evaluator.problem().scenario.robustness.plants_per_mode);
  options.on_validation_plant = watch.OnPlant(/*count=*/false);
  options.history = history;
  tuning::ScenarioTuning tuned;
  RunInterruptibly(&watch.stop, [&] { tuned = tuning::TuneScenario(evaluator, options); }, watch.Poll(progress));
  if (writer && !writer->Failure().empty()) throw BadInput(writer->Failure());
  py::dict out = FromJson(io::TuningJson(evaluator, tuned, search.optimizer));
  out["tuned_scenario"] = io::EmitScenario(tuned.tuned, io::TunedScenarioHeader(evaluator, tuned.result, search.optimizer));
  return out;
}

}  // namespace

// Raises mjls.NumericalError(message) with the command's result (what the
// CLI writes before it exits 3) as its `result` attribute.
[[noreturn]] void RaiseNumericalError(const std::string& message, const nlohmann::json& result) {
  py::object error = py::reinterpret_borrow<py::object>(g_numerical_error)(message);
  error.attr("result") = FromJson(result);
  PyErr_SetObject(g_numerical_error, error.ptr());
  throw py::error_already_set();
}

void DefineModule(py::module_& m) {
  m.doc() = "mjls: Markov jump linear systems for human-robot interaction (the functions of the mjls CLI)";
  // Ceres (identify) logs through glog; its outcomes are in the results (as in the CLI).
  FLAGS_minloglevel = google::GLOG_FATAL;

  static py::exception<core::NumericalFailure> numerical_error(m, "NumericalError", PyExc_RuntimeError);
  g_numerical_error = numerical_error.ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const core::NumericalFailure& e) {
      PyErr_SetString(g_numerical_error, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, io::EscapeControlCharacters(e.what()).c_str());
    } catch (const YAML::Exception& e) {
      PyErr_SetString(PyExc_ValueError, io::EscapeControlCharacters(e.what()).c_str());
    }
  });

  using py::arg;
  DefineCoreFunctions(m);
  DefineScenarioFunctions(m);
  m.def("analyze", &Analyze, arg("scenario") = py::none(), py::kw_only(), arg("controller") = py::none(),
        arg("case") = "variable", arg("reference") = py::none(), arg("grid") = py::none(),
        arg("plants") = py::none(), arg("threads") = py::none(), arg("gains") = py::none(), arg("gain_convention") = "",
        arg("fractions_only") = false, arg("radii") = false, arg("progress") = py::none(),
        "The robustness study of `mjls analyze` (paper Section 6); the dict of its --json, plus 'arrays'\n"
        "(K_v, B_v, per grid point fractions and worst radii; per test radii with radii=True).\n"
        "Ctrl-C raises KeyboardInterrupt within one plant per thread. progress(done, total): called with the\n"
        "plants done about every 50 ms (and at the end); an exception it raises abandons the study.");
  m.def("identify", &Identify, arg("logs"), arg("scenario") = py::none(), py::kw_only(), arg("modes") = py::none(),
        arg("ignore_mode_column") = false, arg("bootstrap") = 0, arg("seed") = 1, arg("scenario_out") = false,
        arg("loss") = "huber", arg("covariance") = "filtered", arg("interpolation") = "cubic", arg("gap_factor") = 3.0,
        arg("substeps") = 2, arg("threads") = py::none(), arg("columns") = "",
        "Human ankle J_h, C_h, K_h per mode from logs (CSV/.mat paths or dicts of columns t, [mode,] phi_l,\n"
        "F_s [, omega_l, tau_h]); the dict of `mjls identify --json`. Logs without a mode column (or with\n"
        "ignore_mode_column=True) need modes=S or modes='auto' (HMM; S = 1..4 by BIC); the dict then also\n"
        "holds 'labels' (arrays t, mode, probability: the decoded mode of every sample, as --labels-out).\n"
        "bootstrap=N, seed: the parametric bootstrap of --bootstrap. scenario_out=True adds 'scenario_out',\n"
        "the YAML of --scenario-out.");
  m.def("certify", &Certify, arg("scenario") = py::none(), py::kw_only(), arg("controller") = py::none(),
        arg("plants") = py::none(), arg("confidence") = 0.99, arg("seed") = py::none(), arg("K_v") = py::none(),
        arg("B_v") = py::none(), arg("grid") = py::none(), arg("region") = "given", arg("margin") = 1e-3,
        arg("threads") = py::none(), arg("progress") = py::none(),
        "`mjls certify`: the dict of its --json (certificate.json, docs/certify.md). K_v, B_v: (lo, hi); grid:\n"
        "(nK, nB); region='safe' searches the stiffest safe K_v range first (safe_region in the result).\n"
        "mjls.NumericalError when no safe region exists. Ctrl-C raises KeyboardInterrupt within one plant.");
  m.def("personalize", &Personalize, arg("logs"), arg("scenario") = py::none(), py::kw_only(),
        arg("modes") = py::none(), arg("ignore_mode_column") = false, arg("columns") = "", arg("tune_evals") = 0,
        arg("tune_plants") = 50, arg("plants") = py::none(), arg("confidence") = 0.99, arg("seed") = py::none(),
        arg("K_v") = py::none(), arg("B_v") = py::none(), arg("grid") = py::none(), arg("margin") = 1e-3,
        arg("threads") = py::none(), arg("progress") = py::none(),
        "`mjls personalize`: identify the person from the logs (as identify), optionally tune Q_diag and R on\n"
        "the person's plants (tune_evals=N), then find the stiffest safe impedance region and certify it. Returns\n"
        "'identification' and 'certificate' (dicts), 'person' (YAML), 'summary', with tuning 'tuning' and\n"
        "'tuned', and 'files' (name -> text: what `mjls personalize --out DIR` writes in DIR, byte for byte).\n"
        "mjls.NumericalError when no safe region exists. Ctrl-C raises KeyboardInterrupt.");
  m.def("tune", &Tune, arg("scenario") = py::none(),
        "`mjls tune` with its flags as keywords (max_evals=..., plants=...); the dict of its --json plus\n"
        "'tuned_scenario', the YAML of --out. Ctrl-C raises KeyboardInterrupt after the current evaluation\n"
        "(or plant of the validation study); nothing is returned (the history file keeps the evaluations).\n"
        "progress=callable(done, total): the evaluations done of max_evals, about every 50 ms (and at the end);\n"
        "an exception it raises abandons the search.");
}

}  // namespace mjls::python

PYBIND11_MODULE(_mjls, m) { mjls::python::DefineModule(m); }
