// The Python module `mjls` (package python/mjls, extension mjls._mjls): the
// commands of the CLI as functions. Arguments become the YAML nodes and
// settings the commands read, results the dicts of their JSON, so that the
// messages and the numbers are the CLI's.

#include <atomic>
#include <complex>
#include <cstdint>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <glog/logging.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "analyze_command.h"
#include "certify_command.h"
#include "cli_support.h"
#include "bindings.h"
#include "convert.h"
#include "file_formats.h"
#include "identify_command.h"
#include "interrupt.h"
#include "mjls/core/design.h"
#include "mjls/core/jump_linear_system.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/riccati.h"
#include "mjls/core/stability.h"
#include "mjls/identification/log.h"
#include "mjls/io/json.h"
#include "mjls/io/problem_file.h"
#include "mjls/io/study_json.h"
#include "mjls/io/yaml_fields.h"
#include "progress.h"
#include "report.h"
#include "tune_command.h"

namespace mjls::python {
namespace {

namespace id = mjls::identification;
using apps::BadInput;

// The class of mjls.NumericalError (set at import).
PyObject* g_numerical_error = nullptr;



// A scenario argument: None (the embedded default), a path, a dict, or the
// YAML text of a scenario (a str with a line break: what tune and identify
// return as 'tuned_scenario' and 'scenario', never a path).
struct ScenarioArgument {
  std::string path;  ///< empty for None, a dict and YAML text
  bool is_dict = false;  ///< a dict or YAML text: `node` holds it
  YAML::Node node;
};

ScenarioArgument ReadScenarioArgument(const py::object& scenario) {
  ScenarioArgument a;
  if (py::isinstance<py::str>(scenario)) {
    const std::string text = scenario.cast<std::string>();
    if (text.find('\n') != std::string::npos) {
      a.is_dict = true;
      a.node = apps::LoadYamlText(text, "scenario (YAML text)");
      return a;
    }
  }
  if (scenario.is_none() || AsPath(scenario, &a.path)) return a;
  if (!py::isinstance<py::dict>(scenario))
    throw BadInput("scenario: expected None, a path, a dict in the scenario-file schema, or its YAML text");
  a.is_dict = true;
  a.node = ToYaml(scenario, "scenario");
  return a;
}

// An int argument as the CLI's flag reads it: a Python int within `lo`..INT_MAX,
// with the CLI's message (not pybind11's "Unable to cast Python instance").
int IntArgument(const py::object& value, const std::string& name, int lo, const std::string& expected) {
  if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value))
    throw BadInput(name + ": expected " + expected + ", got " + py::repr(value).cast<std::string>());
  const long long v = PyLong_AsLongLong(value.ptr());
  if (PyErr_Occurred() != nullptr || v < lo || v > std::numeric_limits<int>::max()) {
    PyErr_Clear();
    throw BadInput(name + ": expected " + expected + ", got " + py::repr(value).cast<std::string>());
  }
  return static_cast<int>(v);
}

// None: the hardware count; otherwise >= 1, as --threads.
int Threads(const py::object& threads) {
  return threads.is_none() ? 0 : IntArgument(threads, "threads", 1, "an integer >= 1 (or None: the hardware count)");
}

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

std::string GridText(const py::object& grid) {
  if (grid.is_none()) return "";
  if (py::isinstance<py::str>(grid)) return grid.cast<std::string>();
  if ((py::isinstance<py::tuple>(grid) || py::isinstance<py::list>(grid)) && py::len(grid) == 2)
    return py::str(grid[py::int_(0)]).cast<std::string>() + "," + py::str(grid[py::int_(1)]).cast<std::string>();
  throw BadInput("--grid: expected two integers >= 1 as (nK, nB), got " + py::repr(grid).cast<std::string>());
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
                 const py::object& threads, const py::object& gains, bool fractions_only, bool radii,
                 const py::object& progress) {
  apps::AnalyzeSettings settings;
  if (!controller.is_none()) settings.controller = controller.cast<std::string>();
  settings.study_case = study_case;
  if (!reference.is_none()) settings.reference = reference.cast<std::string>();
  settings.grid = GridText(grid);
  if (!plants.is_none()) settings.plants = IntArgument(plants, "plants", 1, "an integer >= 1");
  settings.threads = Threads(threads);
  settings.fractions_only = fractions_only;
  settings.keep_radii = radii;
  settings.quiet = true;
  Watch watch;
  settings.on_plant = watch.OnPlant(/*count=*/true);
  const std::function<void()> poll = watch.Poll(progress);
  apps::CheckAnalyzeSettings(settings);
  const ScenarioArgument sa = ReadScenarioArgument(scenario);
  std::string gains_source;
  const bool gains_given = !gains.is_none();
  const bool gains_as_data = gains_given && !AsPath(gains, &gains_source);
  if (gains_as_data) gains_source = "python";
  const YAML::Node gains_node = gains_as_data ? GainsNode(gains) : YAML::Node();
  apps::AnalyzeReport report;
  RunInterruptibly(&watch.stop, [&] {
    const hri::Scenario sc = sa.is_dict ? apps::WithContext("scenario", [&] { return apps::ParseScenario(sa.node); })
                                        : apps::LoadScenario(sa.path);
    const int modes = static_cast<int>(sc.transition.rows());
    const std::vector<Eigen::MatrixXd> K =
        !gains_given          ? std::vector<Eigen::MatrixXd>()
        : !gains_as_data ? apps::LoadGains(gains_source, modes, 1, 4)
                              : apps::ParseGains(gains_node, "gains", modes, 1, 4);
    const std::string label = sa.is_dict ? "scenario (dict)"
                              : sa.path.empty() ? "scenarios/srpar_paper.yaml (embedded)"
                                                : sa.path;
    watch.total = settings.plants.value_or(sc.robustness.plants_per_mode);
    report = apps::RunAnalyze(settings, sc, label, K, gains_source);
  }, poll);
  py::dict out = FromJson(report.json);
  out["arrays"] = StudyArrays(report.result);
  return out;
}

// (lo, hi) or "lo:hi", as the text of --K-v / --B-v (their checks give the CLI's messages).
std::string RangeText(const py::object& range, const std::string& flag) {
  if (range.is_none()) return "";
  if (py::isinstance<py::str>(range)) return range.cast<std::string>();
  if ((py::isinstance<py::tuple>(range) || py::isinstance<py::list>(range)) && py::len(range) == 2)
    return py::repr(py::float_(range[py::int_(0)])).cast<std::string>() + ":" +
           py::repr(py::float_(range[py::int_(1)])).cast<std::string>();
  throw BadInput(flag + ": expected lo:hi with 0 <= lo <= hi, got " + py::repr(range).cast<std::string>());
}

py::dict Certify(const py::object& scenario, const py::object& controller, const py::object& plants,
                 double confidence, const py::object& seed, const py::object& K_v, const py::object& B_v,
                 const py::object& grid, const std::string& region, double margin, const py::object& threads,
                 const py::object& progress) {
  apps::CertifySettings settings;
  if (!controller.is_none()) settings.controller = controller.cast<std::string>();
  if (!plants.is_none()) settings.plants = IntArgument(plants, "plants", 1, "an integer >= 1");
  settings.confidence = confidence;
  if (!seed.is_none()) {
    if (seed.cast<long long>() < 0) throw BadInput("--seed: expected an integer >= 0");
    settings.seed = seed.cast<std::uint64_t>();
  }
  settings.K_v = RangeText(K_v, "--K-v");
  settings.B_v = RangeText(B_v, "--B-v");
  settings.grid = GridText(grid);
  settings.region = region;
  settings.margin = margin;
  settings.threads = Threads(threads);
  const ScenarioArgument sa = ReadScenarioArgument(scenario);
  hri::Scenario sc = sa.is_dict ? apps::WithContext("scenario", [&] { return apps::ParseScenario(sa.node); })
                                : apps::LoadScenario(sa.path);
  const std::string label = sa.is_dict ? "scenario (dict)"
                            : sa.path.empty() ? "scenarios/srpar_paper.yaml (embedded)"
                                              : sa.path;
  hri::ScenarioCertifyOptions options = apps::CertifyOptionsFor(settings, &sc, label);
  Watch watch;
  options.certify.study.progress = watch.OnPlant(/*count=*/true);
  options.stage = [&watch](const std::string&, long long plants) {
    watch.done = 0;
    watch.total = plants;
  };
  hri::ScenarioCertificate certificate;
  RunInterruptibly(&watch.stop, [&] { certificate = hri::CertifyScenario(sc, options); }, watch.Poll(progress));
  if (certificate.outcome.termination == core::Termination::kNumericalFailure)
    RaiseNumericalError(certificate.outcome.message, {{"status", {{"termination", "numerical_failure"},
                                                                  {"message", certificate.outcome.message}}}});
  return FromJson(io::CertificateJson(certificate, sc, label, options.controller));
}

std::vector<id::ExperimentLog> ReadLogs(const py::object& logs, const std::string& column_spec) {
  id::LogColumnMap columns;
  try {
    columns = id::ParseLogColumnMap(column_spec);
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("--columns: ") + e.what());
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
    const std::string where = apps::ItemKey("logs", i);
    if (AsPath(items[i], &path)) {
      paths.push_back(path);
    } else if (py::isinstance<py::dict>(items[i])) {
      csv[i] = LogCsv(items[i].cast<py::dict>(), where);
    } else {
      throw BadInput(where + ": expected a path or a dict of columns (t, mode, phi_l, F_s [, omega_l, tau_h])");
    }
  }
  apps::RejectRepeatedInputs(paths, "logs");
  std::vector<id::ExperimentLog> out;
  py::gil_scoped_release release;
  for (std::size_t i = 0, p = 0; i < items.size(); ++i) {
    if (csv[i].empty()) {
      out.push_back(apps::ReadLogFile(paths[p++], columns, /*mode_required=*/false));
    } else {
      std::istringstream in(csv[i]);
      out.push_back(id::ParseLogCsv(in, apps::ItemKey("logs", i), {}, /*mode_required=*/false));
    }
  }
  return out;
}

// modes=None | S | "auto", as the text of --modes (ParseModes gives the CLI's messages).
std::string ModesText(const py::object& modes) {
  if (modes.is_none()) return "";
  if (py::isinstance<py::str>(modes)) return modes.cast<std::string>();
  if (PyIndex_Check(modes.ptr()) && !py::isinstance<py::bool_>(modes))  // int, NumPy integers
    return py::str(py::int_(modes)).cast<std::string>();
  throw BadInput("--modes: expected a positive number of modes or auto, got " + py::repr(modes).cast<std::string>());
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

py::dict Identify(const py::object& logs, const py::object& scenario, const py::object& modes, bool ignore_mode_column,
                  int bootstrap, long long seed, bool scenario_out, const std::string& loss,
                  const std::string& covariance, const std::string& interpolation, double gap_factor, int substeps,
                  const py::object& threads, const std::string& columns) {
  apps::IdentifySettings settings;
  settings.ignore_mode_column = ignore_mode_column;
  settings.bootstrap = bootstrap;
  if (seed < 0) throw BadInput("--seed: expected an integer >= 0");
  settings.seed = static_cast<std::uint64_t>(seed);
  settings.loss = loss;
  settings.covariance = covariance;
  settings.interpolation = interpolation;
  settings.gap_factor = gap_factor;
  settings.substeps = substeps;
  settings.threads = Threads(threads);
  apps::CheckIdentifySettings(settings);
  settings.modes = apps::ParseModes(ModesText(modes));
  const ScenarioArgument sa = ReadScenarioArgument(scenario);
  const apps::IdentifySetup setup = apps::SetUpIdentify(
      settings, sa.is_dict ? apps::ScenarioNode{sa.node, "scenario", "scenario"} : apps::LoadScenarioNode(sa.path));
  const std::vector<id::ExperimentLog> data = ReadLogs(logs, columns);
  apps::IdentifyOutputs out;
  {
    py::gil_scoped_release release;
    apps::ProgressReporter silent("mjls identify", /*silent=*/true);
    out = apps::RunIdentification(setup, data, {scenario_out, false}, &silent);
  }
  if (!out.failure.empty()) RaiseNumericalError(out.failure, out.json);
  py::dict result = FromJson(out.json);
  if (!out.sample_labels.empty()) result["labels"] = LabelArrays(data, out.sample_labels);
  if (scenario_out) result["scenario_out"] = out.scenario;
  return result;
}

// --parameters as a list or a comma-separated string; --bounds as a dict
// {name: (lo, hi)} or a list of "NAME=LO:HI".
std::string ParametersText(const py::object& parameters) {
  if (py::isinstance<py::str>(parameters)) return parameters.cast<std::string>();
  std::string text;
  for (const auto& p : parameters) text += (text.empty() ? "" : ",") + py::str(p).cast<std::string>();
  return text;
}

std::vector<std::string> BoundsText(const py::object& bounds) {
  std::vector<std::string> out;
  if (bounds.is_none()) return out;
  if (!py::isinstance<py::dict>(bounds)) return bounds.cast<std::vector<std::string>>();
  for (const auto& item : bounds.cast<py::dict>()) {
    const py::object range = py::reinterpret_borrow<py::object>(item.second);
    if (py::len(range) != 2)
      throw BadInput("--bounds " + py::str(item.first).cast<std::string>() + ": expected (LO, HI)");
    out.push_back(py::str(item.first).cast<std::string>() + "=" + py::repr(py::float_(range[py::int_(0)])).cast<std::string>() +
                  ":" + py::repr(py::float_(range[py::int_(1)])).cast<std::string>());
  }
  return out;
}

py::dict Tune(const py::object& scenario, const py::kwargs& kwargs) {
  apps::TuneArgs args;
  args.quiet = true;
  py::object progress = py::none();
  for (const auto& item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    const py::object v = py::reinterpret_borrow<py::object>(item.second);
    if (v.is_none()) continue;  // the default
    if (key == "controller") args.controller = v.cast<std::string>();
    else if (key == "objective") args.objective = v.cast<std::string>();
    else if (key == "parameters") {
      if (!v.is_none()) args.parameters = ParametersText(v);  // None: the defaults; "" is refused as by the CLI
    }
    else if (key == "bounds") args.bounds = BoundsText(v);
    else if (key == "optimizer") args.optimizer = v.cast<std::string>();
    else if (key == "max_evals") args.max_evals = v.cast<int>();
    else if (key == "max_seconds") args.max_seconds = v.cast<double>();
    else if (key == "seed") {
      if (v.cast<long long>() < 0) throw BadInput("--seed: expected an integer >= 0");
      args.seed = v.cast<std::uint64_t>();
    } else if (key == "starts") args.starts = v.cast<int>();
    else if (key == "plants") args.plants = v.cast<int>();
    else if (key == "kv_min") args.kv_min = v.cast<double>();
    else if (key == "target_stiffness") args.target_stiffness = v.cast<double>();
    else if (key == "bandwidth_floor") args.bandwidth_floor = v.cast<double>();
    else if (key == "floor_margin") args.floor_margin = v.cast<double>();
    else if (key == "threads") args.threads = v.cast<int>();
    else if (key == "validate_plants") args.validate_plants = v.cast<int>();
    else if (key == "history") AsPath(v, &args.history);
    else if (key == "resume") AsPath(v, &args.resume);
    else if (key == "progress") progress = v;
    else
      throw py::type_error("tune() got an unexpected keyword argument '" + key + "'");
  }
  const ScenarioArgument sa = ReadScenarioArgument(scenario);
  args.scenario = sa.path;
  Watch watch;
  watch.total = args.max_evals;
  args.on_validation_plant = watch.OnPlant(/*count=*/false);
  args.on_evaluation = [&watch] { watch.done.fetch_add(1, std::memory_order_relaxed); };
  const std::function<void()> poll = watch.Poll(progress);
  apps::TuneReport report;
  RunInterruptibly(&watch.stop, [&] {
    if (sa.is_dict) args.scenario_value = apps::WithContext("scenario", [&] { return apps::ParseScenario(sa.node); });
    report = apps::RunTuning(args, &watch.stop);
  }, poll);
  py::dict out = FromJson(report.json);
  out["tuned_scenario"] = report.scenario_yaml;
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

  static py::exception<apps::NumericalFailure> numerical_error(m, "NumericalError", PyExc_RuntimeError);
  g_numerical_error = numerical_error.ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const apps::NumericalFailure& e) {
      PyErr_SetString(g_numerical_error, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, apps::EscapeControlCharacters(e.what()).c_str());
    } catch (const YAML::Exception& e) {
      PyErr_SetString(PyExc_ValueError, apps::EscapeControlCharacters(e.what()).c_str());
    }
  });

  using py::arg;
  DefineCoreFunctions(m);
  m.def("analyze", &Analyze, arg("scenario") = py::none(), py::kw_only(), arg("controller") = py::none(),
        arg("case") = "variable", arg("reference") = py::none(), arg("grid") = py::none(),
        arg("plants") = py::none(), arg("threads") = py::none(), arg("gains") = py::none(),
        arg("fractions_only") = false, arg("radii") = false, arg("progress") = py::none(),
        "The robustness study of `mjls analyze` (paper Section 6); the dict of its --json, plus 'arrays'\n"
        "(K_v, B_v, per grid point fractions and worst radii; per test radii with radii=True).\n"
        "Ctrl-C raises KeyboardInterrupt within one plant per thread. progress(done, total): called with the\n"
        "plants done about every 50 ms (and at the end); an exception it raises abandons the study.");
  m.def("identify", &Identify, arg("logs"), arg("scenario") = py::none(), py::kw_only(), arg("modes") = py::none(),
        arg("ignore_mode_column") = false, arg("bootstrap") = 0, arg("seed") = 1, arg("scenario_out") = false,
        arg("loss") = "huber", arg("covariance") = apps::IdentifySettings{}.covariance, arg("interpolation") = "cubic", arg("gap_factor") = 3.0,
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
  m.def("tune", &Tune, arg("scenario") = py::none(),
        "`mjls tune` with its flags as keywords (max_evals=..., plants=...); the dict of its --json plus\n"
        "'tuned_scenario', the YAML of --out. Ctrl-C raises KeyboardInterrupt after the current evaluation\n"
        "(or plant of the validation study); nothing is returned (the history file keeps the evaluations).\n"
        "progress=callable(done, total): the evaluations done of max_evals, about every 50 ms (and at the end);\n"
        "an exception it raises abandons the search.");
}

}  // namespace mjls::python

PYBIND11_MODULE(_mjls, m) { mjls::python::DefineModule(m); }
