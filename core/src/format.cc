#include "mjls/core/format.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mjls::core {

std::string FormatNumber(double value, int significant_digits) {
  if (std::isnan(value)) return "nan";  // whatever its sign bit
  char buffer[40];
  if (significant_digits > 0) {
    std::snprintf(buffer, sizeof buffer, "%.*g", significant_digits, value);
    return buffer;
  }
  if (!std::isfinite(value)) {
    std::snprintf(buffer, sizeof buffer, "%g", value);
    return buffer;
  }
  // Integers below a million print without an exponent (250, not 2.5e+02).
  if (value == std::floor(value) && std::abs(value) < 1e6) {
    std::snprintf(buffer, sizeof buffer, "%.0f", value);
    return buffer;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

}  // namespace mjls::core
