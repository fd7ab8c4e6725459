#pragma once

// Experiment logs for identification: a CSV reader that validates once, at the
// boundary, and the split of a log into contiguous single-mode segments.

#include <cstddef>
#include <istream>
#include <string>
#include <vector>

namespace mjls::identification {

/// One experiment log, column by column. Rows are samples, in file order.
/// Required CSV columns: `t` (s, strictly increasing), `mode` (integer label,
/// 1-based), `phi_l` (rad), `F_s` (N). Optional: `omega_l` (rad/s), `tau_h`
/// (N·m). Other columns are ignored.
struct ExperimentLog {
  std::string source;            ///< file name (or a label), used in messages
  std::vector<double> t;
  std::vector<int> mode;         ///< labels as written (1..s once validated)
  std::vector<double> phi_l;
  std::vector<double> F_s;
  std::vector<double> omega_l;   ///< empty unless has_omega_l
  std::vector<double> tau_h;     ///< empty unless has_tau_h
  std::vector<int> line;         ///< 1-based line number in the file of each row
  bool has_omega_l = false;
  bool has_tau_h = false;

  std::size_t size() const { return t.size(); }
};

/// Parses CSV text (header line first; blank lines and lines starting with '#'
/// are skipped). Throws std::invalid_argument naming `source`, the line and the
/// column for: no header or no data rows, a missing required column, a
/// duplicated column, a row with the wrong number of fields, a non-numeric or
/// non-finite value, a non-integer or non-positive mode label, and a time that
/// does not strictly increase.
ExperimentLog ParseLogCsv(std::istream& in, const std::string& source);

/// Opens `path` and calls ParseLogCsv. Throws std::invalid_argument when the
/// file cannot be opened.
ExperimentLog ReadLogCsv(const std::string& path);

/// Writes a log as CSV (header `t,mode,phi_l,F_s[,omega_l][,tau_h]`), with
/// enough digits to read it back exactly enough for identification.
std::string FormatLogCsv(const ExperimentLog& log);

/// A contiguous run of samples [begin, end) of one log, all in one mode and
/// with no time gap.
struct Segment {
  int log_index = 0;
  int mode = 0;  ///< 1-based label
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t size() const { return end - begin; }
};

/// Splits `log` where the mode label changes or where a time step exceeds
/// gap_factor × (median time step of the log). gap_factor > 1.
std::vector<Segment> SplitSegments(const ExperimentLog& log, int log_index, double gap_factor);

}  // namespace mjls::identification
