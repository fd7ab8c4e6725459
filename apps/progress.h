#pragma once

// The progress of a long command on stderr (analyze, calibrate, identify, tune).
// On a terminal: one line updated in place (carriage return) at most once a
// second, with the percentage and an ETA of the counted phase. Otherwise: one
// plain line per phase that lasts more than a second (quick work and quick
// failures stay silent: bad input is one error line), flushed at once.
// --quiet, or a process that does not
// report (processes.h): nothing. Results never depend on it: it only counts.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "mjls/core/progress.h"

namespace mjls::apps {

class ProgressReporter {
 public:
  /// `command`: the prefix of every line ("mjls analyze"). silent: print nothing.
  ProgressReporter(std::string command, bool silent);
  /// Finish().
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// Starts a phase: `what` is printed; a total > 0 of `unit`s makes it counted
  /// (percentage and ETA on a terminal). Ends the previous phase.
  void Phase(const std::string& what, long long total = 0, const std::string& unit = "");
  /// Counts `units` finished in the current phase; any thread, lock-free.
  void Advance(long long units = 1) { done_.fetch_add(units, std::memory_order_relaxed); }
  /// A short text shown after the count on a terminal (e.g. the best value so
  /// far); takes a lock: for units that take milliseconds, not per test.
  void Detail(const std::string& text);
  /// Ends the current phase (a terminal's line is completed) and the reporting:
  /// call it before printing results. Idempotent.
  void Finish();
  /// A callback for a computation's options (empty when silent).
  core::ProgressCallback Callback();

 private:
  void Loop();
  void DrawLocked(bool final);
  double Elapsed() const;  // in the current phase [s]

  const std::string command_;
  const bool silent_;
  const bool terminal_;
  std::atomic<long long> done_{0};
  std::mutex mutex_;  // the line and the phase; never taken per unit
  std::condition_variable wake_;
  bool stop_ = false;
  std::string what_, unit_, detail_;
  long long total_ = 0;
  bool open_line_ = false;  // a terminal line not yet ended by '\n'
  bool printed_ = false;    // not a terminal: the phase's line was printed
  std::chrono::steady_clock::time_point phase_start_;
  std::thread thread_;
};

}  // namespace mjls::apps
