#include "arguments.h"

#include <algorithm>
#include <limits>
#include <thread>

#include "convert.h"
#include "mjls/io/yaml_fields.h"

namespace mjls::python {

using io::BadInput;

ScenarioArgument ReadScenarioArgument(const py::object& scenario) {
  ScenarioArgument a;
  if (py::isinstance<py::str>(scenario)) {
    const std::string text = scenario.cast<std::string>();
    if (text.find('\n') != std::string::npos) {
      a.is_dict = true;
      a.node = io::LoadYamlText(text, "scenario (YAML text)");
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

// The scenario of an argument and its name in the results and messages.
hri::Scenario LoadScenarioArgument(const ScenarioArgument& a, std::string* label) {
  *label = a.is_dict ? "scenario (dict)" : a.path.empty() ? kEmbeddedLabel : a.path;
  return a.is_dict ? io::WithContext("scenario", [&] { return io::ParseScenario(a.node); }) : io::LoadScenario(a.path);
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

// None: the hardware count; otherwise >= 1, capped at the hardware count with a RuntimeWarning
// (as the CLI's --threads, which warns on stderr).
int Threads(const py::object& threads) {
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (threads.is_none()) return hardware;
  const int requested = IntArgument(threads, "threads", 1, "an integer >= 1 (or None: the hardware count)");
  if (requested <= hardware) return requested;
  const std::string warning = "threads=" + std::to_string(requested) + " is above the " + std::to_string(hardware) +
                              " hardware threads; using " + std::to_string(hardware);
  if (PyErr_WarnEx(PyExc_RuntimeWarning, warning.c_str(), 1) != 0) throw py::error_already_set();
  return hardware;
}

}  // namespace mjls::python
