#include "progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <unistd.h>

#include "processes.h"
#include "report.h"  // Format

namespace mjls::apps {
namespace {
// "3.1 s": tenths of a second are enough for a progress line.
std::string Seconds(double s) { return Format(std::round(10.0 * s) / 10.0) + " s"; }
}  // namespace

ProgressReporter::ProgressReporter(std::string command, bool silent)
    : command_(std::move(command)), silent_(silent || !Reports()), terminal_(::isatty(STDERR_FILENO) == 1) {
  if (!silent_) thread_ = std::thread([this] { Loop(); });
}

ProgressReporter::~ProgressReporter() { Finish(); }

void ProgressReporter::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    if (open_line_) DrawLocked(true);
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

core::ProgressCallback ProgressReporter::Callback() {
  if (silent_) return {};
  return [this](long long units) { Advance(units); };
}

void ProgressReporter::Phase(const std::string& what, long long total, const std::string& unit) {
  if (silent_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (open_line_) DrawLocked(true);
  what_ = what;
  unit_ = unit;
  detail_.clear();
  total_ = total;
  done_.store(0, std::memory_order_relaxed);
  phase_start_ = std::chrono::steady_clock::now();
  printed_ = false;
  if (terminal_) {
    DrawLocked(false);
    open_line_ = true;
  }
}

void ProgressReporter::Detail(const std::string& text) {
  if (silent_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  detail_ = text;
}

double ProgressReporter::Elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - phase_start_).count();
}

// "\r<command>: <what>: 45 % (450/1000 plants), 3 s, ETA 4 s" and clear to the
// end of the line; `final` ends the line (the phase is over).
void ProgressReporter::DrawLocked(bool final) {
  const double elapsed = Elapsed();
  std::string line = "\r" + command_ + ": " + what_;
  if (total_ > 0) {
    const long long done = std::min(done_.load(std::memory_order_relaxed), total_);
    const double fraction = static_cast<double>(done) / static_cast<double>(total_);
    line += ": " + Format(100.0 * fraction, 3) + " % (" + std::to_string(done) + "/" + std::to_string(total_) +
            (unit_.empty() ? "" : " " + unit_) + "), " + Seconds(elapsed);
    if (!final && done > 0) line += ", ETA " + Seconds(elapsed / fraction - elapsed);
    if (!detail_.empty()) line += "; " + detail_;
  } else if (final) {
    line += ": " + Seconds(elapsed);
  }
  line += "\033[K";
  if (final) {
    line += "\n";
    open_line_ = false;
  }
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
}

void ProgressReporter::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto next = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (!stop_) {
    if (wake_.wait_until(lock, next, [this] { return stop_; })) break;
    next += std::chrono::seconds(1);  // at most one redraw a second
    if (open_line_) {
      DrawLocked(false);
    } else if (!terminal_ && !printed_ && !what_.empty() && Elapsed() >= 1.0) {
      // Not a terminal: one plain line for a phase that has lasted a second.
      std::fprintf(stderr, "%s: %s\n", command_.c_str(), what_.c_str());
      std::fflush(stderr);
      printed_ = true;
    }
  }
}

}  // namespace mjls::apps
