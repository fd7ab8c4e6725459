#pragma once

// The value checks of mjls::hri (private): one wording for every field,
// "<key>: expected ..., got <value>".

#include <cmath>
#include <stdexcept>
#include <string>

#include "mjls/core/format.h"

namespace mjls::hri::internal {

/// What is wrong with v ("" when nothing is).
inline std::string NotFinite(double v) {
  return std::isfinite(v) ? "" : "expected a finite number, got " + core::FormatNumber(v);
}
inline std::string NotPositive(double v) {
  if (!std::isfinite(v)) return "expected a positive finite number, got " + core::FormatNumber(v);
  return v > 0.0 ? "" : "expected a positive number, got " + core::FormatNumber(v);
}
inline std::string NotNonNegative(double v) {
  if (!std::isfinite(v)) return NotFinite(v);
  return v >= 0.0 ? "" : "expected a number >= 0, got " + core::FormatNumber(v);
}

/// Throws std::invalid_argument("<key>: <problem>") unless problem is empty.
inline void Require(const std::string& problem, const std::string& key) {
  if (!problem.empty()) throw std::invalid_argument(key + ": " + problem);
}
inline void RequireFinite(double v, const std::string& key) { Require(NotFinite(v), key); }
inline void RequirePositive(double v, const std::string& key) { Require(NotPositive(v), key); }
inline void RequireNonNegative(double v, const std::string& key) { Require(NotNonNegative(v), key); }

/// "<key>[<i + 1>]": list items (modes, rows) are numbered from 1 in every message, as modes are in files.
inline std::string ItemKey(const std::string& key, int i) { return key + "[" + std::to_string(i + 1) + "]"; }

}  // namespace mjls::hri::internal
