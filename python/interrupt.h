#pragma once

// Ctrl-C during a long call of the module (mjls.analyze, mjls.tune).

#include <atomic>
#include <functional>
#include <stdexcept>

namespace mjls::python {

/// Thrown by a computation's cancel hook once RunInterruptibly has set its
/// flag; RunInterruptibly raises the Python exception instead.
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

/// Runs `body` (which must not touch Python objects) on a worker thread with
/// the GIL released. The calling thread, Python's main thread, meanwhile
/// checks for signals every 50 ms, re-acquiring the GIL only for
/// PyErr_CheckSignals (Python runs signal handlers on its main thread only,
/// and a study's callbacks come from its worker threads). When a handler
/// raises (KeyboardInterrupt on Ctrl-C), `*stop` is set, the computation's
/// cancel hook (tuning's stop flag, or a study progress callback that throws
/// Interrupted); once `body` has returned, that Python exception is raised
/// (py::error_already_set). Otherwise `body`'s exception, if any, is rethrown.
/// `poll`, if given, is called with the GIL at each check and once after
/// `body` returns (a progress= callback); a Python exception it raises is
/// treated as an interrupt.
void RunInterruptibly(std::atomic<bool>* stop, const std::function<void()>& body,
                      const std::function<void()>& poll = {});

}  // namespace mjls::python
