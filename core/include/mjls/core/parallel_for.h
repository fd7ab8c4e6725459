#pragma once

// The one thread pool helper of mjls (after Ceres' ParallelFor): the robustness
// study, the calibration multistarts and the tuner's multistarts use it.

#include <functional>

namespace mjls::core {

/// Splits [0, count) into `threads` contiguous chunks and runs
/// body(begin, end, chunk) for each, chunk k on its own thread (chunk 0 on the
/// calling thread when threads = 1). The chunks are the same for a given
/// (count, threads), so callers that write to disjoint slots and reduce in
/// index order are deterministic. The thread count is capped at `count`.
/// The first exception a chunk throws (in chunk order) is rethrown after every
/// thread has joined; a failure to create a thread is rethrown as the
/// std::system_error it is, after joining the threads already started.
/// Returns the number of chunks used (≥ 1 when count > 0, 0 when count ≤ 0).
int ParallelFor(int count, int threads, const std::function<void(int begin, int end, int chunk)>& body);

}  // namespace mjls::core
