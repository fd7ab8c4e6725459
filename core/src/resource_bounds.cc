#include "mjls/core/resource_bounds.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <limits>
#include <stdexcept>

#include "mjls/core/format.h"

namespace mjls::core {

MemoryLimit AvailableMemory() {
  MemoryLimit limit{std::numeric_limits<double>::infinity(), "physical memory"};
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) limit.bytes = static_cast<double>(pages) * static_cast<double>(page);
  const struct {
    int resource;
    const char* source;
  } rlimits[] = {{RLIMIT_AS, "RLIMIT_AS (ulimit -v)"}, {RLIMIT_DATA, "RLIMIT_DATA (ulimit -d)"}};
  for (const auto& r : rlimits) {
    struct rlimit rl {};
    if (::getrlimit(r.resource, &rl) != 0 || rl.rlim_cur == RLIM_INFINITY) continue;
    if (static_cast<double>(rl.rlim_cur) < limit.bytes) limit = {static_cast<double>(rl.rlim_cur), r.source};
  }
  return limit;
}

std::string FormatBytes(double bytes) {
  static const char* const kUnits[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  int unit = 0;
  double v = bytes;
  while (v >= 1000.0 && unit < 6) {
    v /= 1000.0;
    ++unit;
  }
  char buffer[48];
  if (unit == 0)
    std::snprintf(buffer, sizeof buffer, "%.0f bytes", v);
  else
    std::snprintf(buffer, sizeof buffer, v < 10.0 ? "%.1f %s" : "%.0f %s", v, kUnits[unit]);
  return buffer;
}

void RequireMemory(double bytes, const std::string& field, const std::string& what) {
  const MemoryLimit limit = AvailableMemory();
  if (!(bytes > limit.bytes)) return;
  throw std::invalid_argument(field + ": " + what + " need about " + FormatBytes(bytes) +
                              " of memory, more than the " + FormatBytes(limit.bytes) +
                              " this process can be given (" + limit.source + ")");
}

}  // namespace mjls::core

namespace mjls::core {

void CheckSecondMomentSize(long long modes, long long states, const std::string& field, const std::string& modes_name) {
  const double size = static_cast<double>(modes) * static_cast<double>(states) * static_cast<double>(states);
  if (size <= static_cast<double>(kMaxSecondMomentSize)) return;
  throw std::invalid_argument(field + ": " + std::to_string(modes) + " " + modes_name + " of " +
                              std::to_string(states) + " states give a second-moment operator of size s*n^2 = " +
                              FormatNumber(size) + ", more than the limit of mjls, " +
                              std::to_string(kMaxSecondMomentSize) +
                              " (its eigenvalues take minutes beyond; n = 24, s = 2 took 36 s)");
}

}  // namespace mjls::core
