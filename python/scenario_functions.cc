// mjls.simulate, mjls.export and mjls.calibrate: the library calls of `mjls simulate`
// (io::SetUpSimulation, identification::SimulateLog), `mjls export` (io::ExportScenarioProblem)
// and `mjls calibrate` (identification::CalibrateScenario, io::CalibrationJson).

#include <sstream>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "arguments.h"
#include "bindings.h"
#include "convert.h"
#include "mjls/identification/log.h"
#include "mjls/identification/synthetic.h"
#include "mjls/identification/scenario_calibration.h"
#include "mjls/io/calibration_json.h"
#include "mjls/io/identification_files.h"
#include "mjls/io/option_text.h"
#include "mjls/io/paper_results_file.h"
#include "mjls/io/json.h"
#include "mjls/io/scenario_problem.h"
#include "mjls/io/yaml_fields.h"

namespace mjls::python {
namespace {

namespace id = mjls::identification;
using io::BadInput;

// A scenario argument as the YAML node `mjls simulate` reads (robot, human_modes, transition,
// sample_time, simulation.mean_dwell).
io::ScenarioNode ScenarioNodeArgument(const py::object& scenario, std::string* label) {
  const ScenarioArgument sa = ReadScenarioArgument(scenario);
  if (sa.is_dict) {
    *label = "scenario (dict)";
    return io::ScenarioNode{sa.node, "scenario", "scenario"};
  }
  io::ScenarioNode node = io::LoadScenarioNode(sa.path);
  *label = node.name;
  return node;
}

double NumberArgument(const py::handle& value, const std::string& name) {
  if (py::isinstance<py::bool_>(value) || !(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)))
    throw BadInput(name + ": expected a number, got " + py::repr(value).cast<std::string>());
  return value.cast<double>();
}

bool BoolArgument(const py::handle& value, const std::string& name) {
  if (!py::isinstance<py::bool_>(value))
    throw BadInput(name + ": expected True or False, got " + py::repr(value).cast<std::string>());
  return value.cast<bool>();
}

// seed=: a Python int >= 0.
std::uint64_t SeedArgument(const py::handle& value) {
  if (!py::isinstance<py::int_>(value) || value.cast<long long>() < 0)
    throw BadInput("seed: expected an integer >= 0, got " + py::repr(value).cast<std::string>());
  return value.cast<std::uint64_t>();
}

// A number or a non-empty list of numbers (mean_dwell, mu_sweep); `expected` says what they are.
std::vector<double> NumbersArgument(const py::handle& value, const std::string& name, const std::string& expected) {
  if (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) return {NumberArgument(value, name)};
  std::vector<double> out;
  if (py::isinstance<py::str>(value) || !py::hasattr(value, "__iter__"))
    throw BadInput(name + ": expected " + expected + ", got " + py::repr(value).cast<std::string>());
  for (const py::handle item : value) out.push_back(NumberArgument(item, name));
  if (out.empty()) throw BadInput(name + ": expected " + expected + ", got an empty list");
  return out;
}

// The keyword arguments as the request; the names are SyntheticLogOptions' and SimulationRequest's.
io::SimulationRequest SimulationRequestOf(const py::kwargs& kwargs) {
  io::SimulationRequest r;
  id::SyntheticLogOptions& o = r.log;
  const struct {
    const char* name;
    double* value;
  } numbers[] = {{"duration", &o.duration},           {"excitation_phi", &o.excitation_phi},
                 {"f_min", &o.f_min},                 {"f_max", &o.f_max},
                 {"phi_noise", &o.phi_noise},         {"encoder_resolution", &o.encoder_resolution},
                 {"force_noise", &o.force_noise},     {"outlier_rate", &o.outlier_rate},
                 {"outlier_magnitude", &o.outlier_magnitude}, {"gap_duration", &o.gap_duration},
                 {"omega_noise", &o.omega_noise},     {"tau_h_amplitude", &o.tau_h_amplitude},
                 {"encoder_counts", &r.encoder_counts}};
  const struct {
    const char* name;
    bool* value;
  } flags[] = {{"log_omega", &o.log_omega}, {"log_tau_h", &o.log_tau_h},
               {"piecewise_linear_input", &o.piecewise_linear_input}};
  for (const auto& item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    const py::object v = py::reinterpret_borrow<py::object>(item.second);
    if (v.is_none()) continue;  // the default
    bool known = false;
    for (const auto& n : numbers)
      if (key == n.name) *n.value = NumberArgument(v, key), known = true;
    for (const auto& f : flags)
      if (key == f.name) *f.value = BoolArgument(v, key), known = true;
    if (known) continue;
    if (key == "seed") {
      o.seed = SeedArgument(v);
    } else if (key == "initial_mode") {
      o.initial_mode = IntArgument(v, key, 0, "a mode >= 1 (0: random)");
    } else if (key == "gaps") {
      o.gaps = IntArgument(v, key, 0, "an integer >= 0");
    } else if (key == "sample_rate") {
      r.sample_rate = NumberArgument(v, key);
    } else if (key == "segment_min") {
      r.segment_min = NumberArgument(v, key);
    } else if (key == "segment_max") {
      r.segment_max = NumberArgument(v, key);
    } else if (key == "mean_dwell") {
      r.mean_dwell = NumbersArgument(v, key, "seconds, one number or one per mode");
    } else {
      throw py::type_error("simulate() got an unexpected keyword argument '" + key + "'");
    }
  }
  return r;
}

py::dict Simulate(const py::object& scenario, const py::kwargs& kwargs) {
  const io::SimulationRequest request = SimulationRequestOf(kwargs);
  std::string label;
  io::ScenarioNode node = ScenarioNodeArgument(scenario, &label);
  const io::SimulationSetUp setup = io::SetUpSimulation(request, std::move(node));
  std::string csv;
  {
    py::gil_scoped_release release;
    csv = id::FormatLogCsv(id::SimulateLog(setup.robot, setup.human, setup.transition, setup.options));
  }
  // The log as `mjls simulate --log` writes it, read back: mjls.identify on this dict equals
  // `mjls identify` on the CLI's file.
  std::istringstream in(csv);
  const id::ExperimentLog log = id::ParseLogCsv(in, "simulate");
  py::dict out;
  out["t"] = ToArray(log.t);
  out["mode"] = py::array_t<int>(static_cast<py::ssize_t>(log.mode.size()), log.mode.data());
  out["phi_l"] = ToArray(log.phi_l);
  out["F_s"] = ToArray(log.F_s);
  if (log.has_omega_l) out["omega_l"] = ToArray(log.omega_l);
  if (log.has_tau_h) out["tau_h"] = ToArray(log.tau_h);
  out["sample_rate"] = setup.options.sample_rate;
  out["transition"] = FromJson(io::ToJson(setup.transition));
  out["scenario"] = label;
  out["csv"] = csv;
  return out;
}

py::dict Export(const py::object& scenario) {
  const ScenarioArgument sa = ReadScenarioArgument(scenario);
  std::string label;
  const hri::Scenario sc = LoadScenarioArgument(sa, &label);
  const io::ScenarioProblem exported =
      io::WithScenarioLabel(label, [&] { return io::ExportScenarioProblem(sc, label); });
  py::dict out;
  out["problem"] = exported.text;
  out["modes"] = exported.problem.system.num_modes();
  out["states"] = exported.problem.system.num_states();
  out["inputs"] = exported.problem.system.num_inputs();
  out["scenario"] = label;
  return out;
}

// free=None | ["K_s", ...] | "K_s,jacobian".
std::vector<hri::RobotParameter> FreeArgument(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return io::ParseRobotParameters(value.cast<std::string>(), "free");
  std::string text;
  if (py::hasattr(value, "__iter__"))
    for (const py::handle item : value) {
      if (!py::isinstance<py::str>(item))
        throw BadInput("free: expected robot parameter names, got " + py::repr(item).cast<std::string>());
      text += (text.empty() ? "" : ",") + item.cast<std::string>();
    }
  if (text.empty()) throw BadInput("free: expected a list of robot parameter names, got " + py::repr(value).cast<std::string>());
  return io::ParseRobotParameters(text, "free");
}

py::dict Calibrate(const py::object& scenario, const py::kwargs& kwargs) {
  id::ScenarioCalibrationOptions options;
  id::CalibrationOptions& c = options.calibration;
  c.num_threads = Threads(py::none());
  for (const auto& item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    const py::object v = py::reinterpret_borrow<py::object>(item.second);
    if (v.is_none()) continue;  // the default
    if (key == "free") c.free = FreeArgument(v);
    else if (key == "horizon") c.horizon = IntArgument(v, key, 1, "a number of steps >= 1");
    else if (key == "fit_horizon") c.fit_horizon = BoolArgument(v, key);
    else if (key == "fit") options.fit = BoolArgument(v, key);
    else if (key == "min_horizon") c.min_horizon = IntArgument(v, key, 1, "an integer >= 1");
    else if (key == "max_horizon") c.max_horizon = IntArgument(v, key, 1, "an integer >= 1");
    else if (key == "bound_factor") c.bound_factor = NumberArgument(v, key);
    else if (key == "multistarts") c.multistarts = IntArgument(v, key, 1, "an integer >= 1");
    else if (key == "start_spread") c.start_spread = NumberArgument(v, key);
    else if (key == "max_iterations") c.max_iterations = IntArgument(v, key, 1, "an integer >= 1");
    else if (key == "threads") c.num_threads = Threads(v);
    else if (key == "seed") {
      c.seed = SeedArgument(v);
    } else if (key == "mu_sweep") {
      options.mu_sweep = NumbersArgument(v, key, "mu values, one number or a list");
    } else {
      throw py::type_error("calibrate() got an unexpected keyword argument '" + key + "'");
    }
  }
  const ScenarioArgument sa = ReadScenarioArgument(scenario);
  std::string label;
  const hri::Scenario sc = LoadScenarioArgument(sa, &label);
  // The CLI's name of the embedded scenario in this JSON.
  const std::string source = sa.is_dict || !sa.path.empty() ? label : "embedded scenarios/srpar_paper.yaml";
  id::ScenarioCalibration calibration;
  {
    py::gil_scoped_release release;
    calibration = io::WithScenarioLabel(label, [&] { return id::CalibrateScenario(sc, io::PaperResults(), options); });
  }
  const nlohmann::json json = io::CalibrationJson(calibration, source);
  if (!calibration.result.success) RaiseNumericalError(calibration.result.message, json);
  py::dict out = FromJson(json);
  out["scenario_out"] = io::CalibratedScenarioText(calibration, source);
  return out;
}

}  // namespace

void DefineScenarioFunctions(py::module_& m) {
  using py::arg;
  m.def("simulate", &Simulate, arg("scenario") = py::none(),
        "`mjls simulate --log`: a synthetic experiment log (load-side model, multisine F_s) with the flags\n"
        "as keywords named as the options (duration, sample_rate, seed, mean_dwell=s or one per mode,\n"
        "segment_min, segment_max, initial_mode, excitation_phi, f_min, f_max, phi_noise, encoder_counts,\n"
        "encoder_resolution, force_noise, outlier_rate, outlier_magnitude, gaps, gap_duration, log_omega,\n"
        "omega_noise, tau_h_amplitude, log_tau_h, piecewise_linear_input). Returns the log's columns as\n"
        "arrays (t, mode, phi_l, F_s [, omega_l, tau_h]) as the CLI's CSV holds them (mjls.identify on this\n"
        "dict equals `mjls identify` on that file), 'csv' (the file's bytes), 'sample_rate', 'transition'\n"
        "(the chain per sample step the modes followed) and 'scenario'.");
  m.def("export", &Export, arg("scenario") = py::none(),
        "`mjls export`: the scenario's design problem (nominal F_i, B_i, Q, R, RR uncertainty, P_i(N), N, mu,\n"
        "alpha). 'problem' is the YAML text of --problem (mjls.design(result['problem']) gives the gains\n"
        "`mjls reproduce` designs, bit for bit); 'modes', 'states', 'inputs', 'scenario'.");
  m.def("calibrate", &Calibrate, arg("scenario") = py::none(),
        "`mjls calibrate`: the robot constants (and N with fit_horizon=True) fitted so that LQR-DMJLS reproduces\n"
        "the paper's Table 3 gains; keywords named as the flags (free=['K_s', ...] or 'K_s,jacobian', horizon,\n"
        "fit_horizon, fit=False for --no-fit, min_horizon, max_horizon, bound_factor, multistarts, start_spread,\n"
        "seed, threads, max_iterations, mu_sweep=[mu, ...]). The dict of its --json plus 'scenario_out', the\n"
        "YAML of --scenario-out; mjls.NumericalError (with that dict) when no start is usable.");
}

}  // namespace mjls::python
