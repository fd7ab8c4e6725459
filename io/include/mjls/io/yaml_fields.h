#pragma once

// Reading YAML files and fields with errors that name the field ("modes[2].B:
// expected 4x1, got 3x1"), the rules every mjls file follows: one document,
// bounded size and depth, numbers as YAML writes them (1e10, .inf), list items
// numbered from 1. Bad input is std::invalid_argument with a one-line message.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

namespace mjls::io {

/// Bad user input: every reader of mjls::io throws it with a one-line message
/// naming the field ("modes[2].B: expected 4x1, got 3x1"); the CLI exits 2 on it.
using BadInput = std::invalid_argument;

/// Re-throws a validation error (std::invalid_argument) with `where: ` in front:
/// the file's key path, the file name, or (in the Python module) the argument's
/// name, so that "B of mode 2: expected 3x1" reads "modes: B of mode 2: expected 3x1".
template <typename Fn>
auto WithContext(const std::string& where, Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
}

/// `text` with control characters written as \n, \t, \xHH: an echoed value
/// keeps an error message on one line.
std::string EscapeControlCharacters(const std::string& text);

/// The size bounds of input files, checked before anything is parsed
/// (ReadInputFile): a YAML file (scenario, problem, gains, robot) may hold
/// kMaxYamlFileBytes (no mjls file needs more than a few kB; a 50 MB one took
/// 22 s and 3 GB before its node count refused it); a log (CSV or MAT, and a
/// MAT variable's data) or a tune history kMaxDataFileBytes.
inline constexpr std::uint64_t kMaxYamlFileBytes = std::uint64_t{16} << 20;   // 16 MiB
inline constexpr std::uint64_t kMaxDataFileBytes = std::uint64_t{1} << 30;    // 1 GiB

/// The bytes of the input file `path` (`what` names it in messages: "YAML
/// file", "log file"): a directory, a file that cannot be opened or read, and
/// one of more than `limit` bytes (a regular file by its size, before reading;
/// a device or pipe, such as /dev/zero, once `limit` bytes are read) are
/// BadInput "<path>: ... (limit of mjls: <limit> bytes)".
/// With `text_only`, a NUL byte in the first kTextProbeBytes is BadInput "<path>:<line>: a NUL
/// byte (a binary file, not a text <what>)": /dev/zero or an image is refused on its first
/// block, not read up to the limit.
std::string ReadInputFile(const std::string& path, std::uint64_t limit, const std::string& what,
                          bool text_only = false);
/// ReadInputFile's `text_only` check of a regular file's first kTextProbeBytes, for a reader that streams.
void RefuseBinaryFile(const std::string& path, const std::string& what);
inline constexpr std::size_t kTextProbeBytes = std::size_t{1} << 16;  // 64 kB
/// ReadInputFile's checks without the reading, for a reader that streams:
/// true when `path` is a regular file of at most `limit` bytes, false when it
/// is no regular file (a device, a pipe: read it with ReadInputFile).
bool CheckInputFileSize(const std::string& path, std::uint64_t limit, const std::string& what);

/// Loads a YAML file; throws std::invalid_argument("<path>: <parser message>") on
/// failure, for a directory, for a second document (`---`) and for a document that
/// expands (through anchors and aliases) to more than kMaxYamlNodes nodes or
/// nests deeper than kMaxYamlDepth levels (which a self-referential alias does).
YAML::Node LoadYamlFile(const std::string& path);
/// The rules of LoadYamlFile for text already read (`name` for messages).
YAML::Node LoadYamlText(const std::string& text, const std::string& name);
/// The size cap of a YAML document, aliases counted each time they are used.
inline constexpr long long kMaxYamlNodes = 1000000;
/// The nesting cap of a YAML document (no mjls file nests more than 5 levels).
inline constexpr int kMaxYamlDepth = 64;

/// Field access with errors of the form "<where>.<key>: expected ...".
/// `where` is the dotted path of `node` in the file ("" for the root).
std::string JoinKey(const std::string& where, const std::string& key);
/// "<where>[<index + 1>]": list items (modes, rows, entries) are numbered from 1
/// in every message, as modes are in every file and output.
std::string ItemKey(const std::string& where, std::size_t index);
YAML::Node Require(const YAML::Node& node, const std::string& where, const std::string& key);
double ReadDouble(const YAML::Node& node, const std::string& where);  // accepts 1e10, .inf
/// A number written as text (a flag's value): the rules of ReadDouble.
double ParseNumber(const std::string& text, const std::string& where);
/// A comma-separated list, items trimmed of blanks, empty items dropped.
std::vector<std::string> SplitList(const std::string& text);
/// A comma-separated list of numbers (ParseNumber's rules), at least one; `where` names the flag.
std::vector<double> ParseNumberList(const std::string& text, const std::string& where);
int ReadInt(const YAML::Node& node, const std::string& where);
/// A seed: an integer from 0 to 2^64 - 1 (written without sign or exponent).
std::uint64_t ReadSeed(const YAML::Node& node, const std::string& where);
/// true/yes/on or false/no/off.
bool ReadBool(const YAML::Node& node, const std::string& where);
std::string ReadString(const YAML::Node& node, const std::string& where);
/// A matrix as a list of rows (a scalar is accepted as 1×1, a flat list as one row).
Eigen::MatrixXd ReadMatrix(const YAML::Node& node, const std::string& where);
/// A list of numbers.
Eigen::VectorXd ReadVector(const YAML::Node& node, const std::string& where);
/// Throws std::invalid_argument naming every key of `node` not in `allowed` (catches typos).
void RejectUnknownKeys(const YAML::Node& node, const std::string& where,
                       const std::vector<std::string>& allowed);

/// Writes a matrix to YAML flow style (list of rows) with full precision.
void EmitMatrix(YAML::Emitter& out, const Eigen::MatrixXd& M);

/// Emitted YAML with every floating-point literal rewritten in its shortest
/// exact form (core::FormatNumber): 0.1, not 0.10000000000000001 (the same double).
std::string ShortestDecimals(const std::string& yaml);

/// A library's message about a scenario's field ("robustness.grid: ...") prefixed with the
/// scenario's name ("<label>: robustness.grid: ..."), as the scenario's own checks write it; any
/// other message as it is.
std::string InScenario(const std::string& label, const std::string& message);

/// Runs `fn`; a std::invalid_argument it throws is rethrown with InScenario(label, message).
template <typename Fn>
auto WithScenarioLabel(const std::string& label, Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(InScenario(label, e.what()));
  }
}

}  // namespace mjls::io
