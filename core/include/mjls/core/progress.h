#pragma once

// How a long computation tells its caller how far it got, without printing:
// the caller passes a callback in the computation's options; the computation
// calls it from its worker threads as units of work finish. Displaying it is
// the caller's job (the command line: apps/progress.h).

#include <functional>

namespace mjls::core {

/// Called with the number of units just finished (a computation documents its
/// unit and total), from any worker thread, concurrently: it must be
/// thread-safe and cheap (e.g. one relaxed atomic add). Empty: not reported.
/// It must not throw (unless the computation documents that a throw abandons it), and it has no effect on the result.
using ProgressCallback = std::function<void(long long units)>;

}  // namespace mjls::core
