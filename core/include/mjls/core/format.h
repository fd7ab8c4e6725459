#pragma once

// The one number formatter of mjls: error messages, reports and emitted files.

#include <string>

namespace mjls::core {

/// `value` as text. significant_digits = 0: the shortest decimal that reads
/// back to the same double (0.1, not 0.10000000000000001; integers below 1e6
/// without exponent: 250); otherwise %.{digits}g. Non-finite values print as
/// "inf", "-inf", "nan" (whatever the NaN's sign bit).
std::string FormatNumber(double value, int significant_digits = 0);

}  // namespace mjls::core
