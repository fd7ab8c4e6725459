#pragma once

// What the translation units of the Python module share.

#include <string>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

namespace mjls::python {

namespace py = pybind11;

/// Raises mjls.NumericalError(message) with `result` (what the CLI writes before it exits 3)
/// as its `result` attribute.
[[noreturn]] void RaiseNumericalError(const std::string& message, const nlohmann::json& result);

/// dlqr, dare, design, mode_radii, mss_radius, mss_stable, stability (core_functions.cc):
/// the functions on mjls::core and mjls::io alone.
void DefineCoreFunctions(py::module_& m);

/// simulate, export, calibrate (scenario_functions.cc).
void DefineScenarioFunctions(py::module_& m);

}  // namespace mjls::python
