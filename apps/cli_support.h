#pragma once

// Shared by every `mjls` subcommand: exit codes, atomic output, and the field
// readers of mjls::io.

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "mjls/core/types.h"
#include "mjls/io/json.h"
#include "mjls/io/yaml_fields.h"
#include "output_files.h"

namespace mjls::apps {

/// Exit codes of every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNumericalFailure = 3;

/// Thrown by a library or by a command after it has written its (failure) output, to make
/// main() exit with kExitNumericalFailure and print the message.
using core::NumericalFailure;

/// Bad user input is std::invalid_argument (exit 2), as mjls::io throws it.
using io::BadInput;

/// A library's message with its options named by the command's flags: every whole-word
/// occurrence of a listed option before the message's first ':' becomes "--" + the option with
/// '-' for '_' ("plants x grid: ..." → "--plants x --grid: ...", "max_evals: ..." → "--max-evals: ...");
/// an entry "option=flag" names a flag that is not the option's name ("tau_h_amplitude=tau_h").
std::string FlagNames(const std::string& message, const std::vector<std::string>& options);

/// Runs `step`; an std::invalid_argument it throws is rethrown with FlagNames(options), and
/// prefixed with "<scenario_label>: " when it names a field of the scenario ("robustness.grid: ...").
template <class Step>
auto WithFlagNames(const std::vector<std::string>& options, const std::string& scenario_label, Step step) {
  try {
    return step();
  } catch (const std::invalid_argument& e) {
    throw BadInput(io::InScenario(scenario_label, FlagNames(e.what(), options)));
  }
}
template <class Step>
auto WithFlagNames(const std::vector<std::string>& options, Step step) {
  try {
    return step();
  } catch (const std::invalid_argument& e) {
    throw BadInput(FlagNames(e.what(), options));
  }
}

// The file formats live in mjls::io; the commands read fields with its functions.
using io::DumpJson;
using io::EmitMatrix;
using io::EscapeControlCharacters;
using io::ItemKey;
using io::JoinKey;
using io::LoadYamlFile;
using io::LoadYamlText;
using io::ParseNumber;
using io::ParseNumberList;
using io::ReadDouble;
using io::ReadInt;
using io::ReadMatrix;
using io::ReadString;
using io::ReadVector;
using io::RejectUnknownKeys;
using io::Require;
using io::ShortestDecimals;
using io::SplitList;
using io::ToJson;
using io::WithContext;
using io::kMaxYamlDepth;
using io::kMaxYamlNodes;

}  // namespace mjls::apps
