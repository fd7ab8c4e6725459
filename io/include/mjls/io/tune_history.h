#pragma once

// The history CSV of `mjls tune`: one row per evaluation, every number with
// 17 significant digits so that `--resume` replays a run exactly.

#include <fstream>
#include <string>
#include <vector>

#include "mjls/tuning/evaluator.h"

namespace mjls::io {

/// The first line: "# mjls tune history: " and what makes two runs the same
/// problem (controller, objective, plants, floors, bounds, and a hash of the
/// scenario). A history is only replayed into the problem that wrote it.
std::string HistoryFingerprint(const tuning::Evaluator& evaluator);
/// The column header for this problem's parameters and modes.
std::string HistoryHeader(const tuning::Evaluator& evaluator);

/// One row of the history: the evaluation's index, then every value with 17
/// significant digits (ParseHistory reads it back to the same doubles), then the
/// row's check value, HistoryRowCheck(fingerprint, the text before it).
std::string HistoryRow(const std::string& fingerprint, int index, const tuning::Evaluation& e);
/// The row without its check value.
std::string HistoryValues(int index, const tuning::Evaluation& e);
/// A row's last column: 16 hex digits of FNV-1a (64 bits) of the fingerprint line, a newline
/// and the row's text before ",check". ParseHistory refuses a row whose check differs (a value
/// edited by hand, or a row of another problem's history): a guard against edits and damage,
/// not against forgery.
std::string HistoryRowCheck(const std::string& fingerprint, const std::string& values);

/// Appends rows as evaluations arrive (flushed each time, so a killed run
/// keeps its history). Throws std::invalid_argument naming the path when the
/// file cannot be opened or its header cannot be written. A row that cannot be
/// written (a full disk) stops the writing; Failure() then says so, and the
/// command exits non-zero after writing its other outputs.
class HistoryWriter {
 public:
  HistoryWriter(const std::string& path, const tuning::Evaluator& evaluator);
  void Append(int index, const tuning::Evaluation& e);
  /// "" while every row was written; otherwise "--history PATH: ..." with the
  /// rows written and the system's reason.
  const std::string& Failure() const { return failure_; }

 private:
  void CheckWritten();

  std::string path_;
  std::string fingerprint_;
  std::ofstream out_;
  int rows_ = 0;
  std::string failure_;
};

/// Reads a history written for the same problem; throws std::invalid_argument
/// naming the path and line when the header or a row does not match, a row's
/// check value differs, or the history is of an older mjls (no check column).
std::vector<tuning::Evaluation> ReadHistory(const std::string& path, const tuning::Evaluator& evaluator);
/// ReadHistory on an open stream; `path` names it in messages (fuzz/tune_history_fuzz.cc).
std::vector<tuning::Evaluation> ParseHistory(std::istream& in, const std::string& path,
                                             const tuning::Evaluator& evaluator);

}  // namespace mjls::io
