#pragma once

// MATLAB MAT files (libmatio): experiment logs in (v5 and v7.3) and command
// results out (v5, the JSON's content as MATLAB variables).

#include <string>

#include <nlohmann/json.hpp>

#include "mjls/identification/log.h"

namespace mjls::io {

/// True when `path` ends in ".mat" (any case) or starts with a MAT file's
/// header ("MATLAB 5.0 MAT-file" or "MATLAB 7.3 MAT-file").
bool IsMatFile(const std::string& path);

/// Reads a log from the variables t, mode, phi_l, F_s [, omega_l, tau_h] (or
/// the names `map` gives) of a v5 or v7.3 MAT file: real numeric vectors (row
/// or column, any numeric class, logical accepted), all of one length; other
/// variables are ignored. The values then pass identification::ValidateLog,
/// the rules of a CSV log, with elements in place of lines. Throws BadInput
/// "<path>: variable 'x': ..." for a missing variable (listing those the file
/// holds), a struct, cell, char,
/// sparse, complex, empty or non-vector variable, and vectors of different lengths.
/// With `mode_required` false a file without a `mode` variable is accepted.
identification::ExperimentLog ReadLogMat(const std::string& path, const identification::LogColumnMap& map,
                                         bool mode_required = true);

/// ReadLogMat when IsMatFile(path), else identification::ReadLogCsv.
identification::ExperimentLog ReadLogFile(const std::string& path, const identification::LogColumnMap& map,
                                          bool mode_required = true);

/// Writes `path` as a MAT file (v5, compressed) holding each key of the JSON
/// object `result` as one variable, converted as MATLAB's jsondecode does:
///   object -> 1×1 struct; number -> double; null (a non-finite number in the
///   JSON) -> NaN, while a non-finite double keeps its value (Inf); true/false
///   -> logical; string -> char row (UTF-16; "" -> 0×0 char);
///   array of numbers/nulls -> N×1 double; array of booleans -> N×1 logical;
///   array of N equal-length arrays of numbers (a matrix as rows) -> N×L double;
///   array of objects with the same keys -> N×1 struct array;
///   [] -> 0×0 double; any other array -> N×1 cell of the converted elements.
/// Keys that are not MATLAB identifiers are made valid as
/// matlab.lang.makeValidName does: invalid characters -> '_', an 'x' before a
/// leading non-letter, a keyword `case` -> `xCase`; at most 63 characters.
/// Throws BadInput when the file cannot be written (matio writes only to a path:
/// the CLI writes a temporary file and renames it, apps::MatFileBytes).
void WriteMatFile(const nlohmann::json& result, const std::string& path);

/// `key` as a valid MATLAB identifier (the rule of WriteMatFile).
std::string MatlabName(const std::string& key);

}  // namespace mjls::io
