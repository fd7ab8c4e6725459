#pragma once

// The bounds of mjls on what one computation may hold or take, checked before anything is
// allocated (docs/reliability.md, "Caps"): the memory the machine can give, and the size of a
// second-moment operator whose eigenvalues are computed.

#include <string>

namespace mjls::core {

/// The memory this process can be given: the smallest of the physical memory
/// (sysconf(_SC_PHYS_PAGES) × _SC_PAGESIZE) and the soft limits RLIMIT_AS and RLIMIT_DATA.
struct MemoryLimit {
  double bytes = 0.0;  ///< +inf when nothing is known
  std::string source;  ///< "physical memory", "RLIMIT_AS (ulimit -v)" or "RLIMIT_DATA (ulimit -d)"
};
MemoryLimit AvailableMemory();

/// "6.4 GB", "19 GB" (decimal units; one decimal below 10).
std::string FormatBytes(double bytes);

/// Throws std::invalid_argument("<field>: <what> need about <estimate> of memory, more than the
/// <limit> this process can be given (<source>)") when `bytes` exceeds AvailableMemory().
void RequireMemory(double bytes, const std::string& field, const std::string& what);

/// The largest second-moment operator s·n² (s modes of n states) whose spectral radius mjls
/// computes: a dense eigenvalue problem took 36 s for s = 2, n = 24 (s·n² = 1152) and 203 s for n = 32.
inline constexpr long long kMaxSecondMomentSize = 1024;

/// Throws std::invalid_argument("<field>: 2 <modes_name> of 23 states give a second-moment
/// operator of size s*n^2 = 1058, more than the limit of mjls, 1024 (...)") when
/// modes × states² > kMaxSecondMomentSize: the one check of `mjls stability` (its problem file
/// and --detector's pair chain of s² modes) and of the Python module's mss_radius, mss_stable
/// and stability.
void CheckSecondMomentSize(long long modes, long long states, const std::string& field,
                           const std::string& modes_name = "modes");

}  // namespace mjls::core
