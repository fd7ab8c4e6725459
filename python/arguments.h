#pragma once

// The arguments every function of the Python module reads the same way: a scenario (None, a
// path, a dict or YAML text), integers and threads with the CLI's messages.

#include <string>

#include <pybind11/pybind11.h>
#include <yaml-cpp/yaml.h>

#include "mjls/hri/scenario.h"
#include "mjls/io/scenario_file.h"
#include "mjls/io/yaml_fields.h"

namespace mjls::python {

namespace py = pybind11;

/// A scenario argument: None (the embedded default), a path, a dict, or the YAML text of a
/// scenario (a str with a line break: what tune and identify return as 'tuned_scenario' and
/// 'scenario', never a path).
struct ScenarioArgument {
  std::string path;      ///< empty for None, a dict and YAML text
  bool is_dict = false;  ///< a dict or YAML text: `node` holds it
  YAML::Node node;
};
/// Throws BadInput("scenario: expected ...") for anything else.
ScenarioArgument ReadScenarioArgument(const py::object& scenario);

/// The name of the embedded default scenario in results and messages.
inline constexpr char kEmbeddedLabel[] = "scenarios/srpar_paper.yaml (embedded)";

/// The scenario of an argument and its name in the results and messages (*label).
hri::Scenario LoadScenarioArgument(const ScenarioArgument& a, std::string* label);

/// An int argument as the CLI's flag reads it: a Python int within `lo`..INT_MAX, with the
/// CLI's message "<name>: expected <expected>, got <repr>" (not pybind11's "Unable to cast").
int IntArgument(const py::object& value, const std::string& name, int lo, const std::string& expected);

/// None: the hardware count; otherwise >= 1, capped at the hardware count with a
/// RuntimeWarning (as the CLI's --threads, which warns on stderr).
int Threads(const py::object& threads);

}  // namespace mjls::python
