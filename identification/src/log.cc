#include "mjls/identification/log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mjls::identification {
namespace {

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(Trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

[[noreturn]] void Fail(const std::string& source, int line, const std::string& what) {
  throw std::invalid_argument(source + ":" + std::to_string(line) + ": " + what);
}

double ParseNumber(const std::string& text, const std::string& source, int line,
                   const std::string& column) {
  if (text.empty()) Fail(source, line, "column '" + column + "': empty value, expected a number");
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end == begin || *end != '\0') {
    Fail(source, line, "column '" + column + "': expected a number, got '" + text + "'");
  }
  if (!std::isfinite(value)) {
    Fail(source, line, "column '" + column + "': expected a finite number, got '" + text + "'");
  }
  return value;
}

void RejectNul(const std::string& text, const std::string& source, int line) {
  if (text.find('\0') != std::string::npos) Fail(source, line, "a NUL byte (expected a text CSV file)");
}

}  // namespace

ExperimentLog ParseLogCsv(std::istream& in, const std::string& source) {
  ExperimentLog log;
  log.source = source;
  std::string text;
  int line_number = 0;
  std::vector<std::string> header;
  int header_line = 0;
  while (std::getline(in, text)) {
    ++line_number;
    if (line_number == 1 && text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // a UTF-8 BOM
    RejectNul(text, source, line_number);
    const std::string trimmed = Trim(text);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    header = SplitFields(trimmed);
    header_line = line_number;
    break;
  }
  if (header.empty()) throw std::invalid_argument(source + ": empty log (no header line)");

  // Column indices; -1 when absent.
  const std::vector<std::string> known = {"t", "mode", "phi_l", "F_s", "omega_l", "tau_h"};
  std::vector<int> index(known.size(), -1);
  for (std::size_t c = 0; c < header.size(); ++c) {
    for (std::size_t k = 0; k < known.size(); ++k) {
      if (header[c] != known[k]) continue;
      if (index[k] >= 0) Fail(source, header_line, "column '" + known[k] + "' appears twice");
      index[k] = static_cast<int>(c);
    }
  }
  for (std::size_t k = 0; k < 4; ++k) {
    if (index[k] < 0) {
      Fail(source, header_line, "missing required column '" + known[k] +
                                    "' (required: t, mode, phi_l, F_s)");
    }
  }
  log.has_omega_l = index[4] >= 0;
  log.has_tau_h = index[5] >= 0;

  while (std::getline(in, text)) {
    ++line_number;
    RejectNul(text, source, line_number);
    const std::string trimmed = Trim(text);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<std::string> fields = SplitFields(trimmed);
    if (fields.size() != header.size()) {
      Fail(source, line_number, "expected " + std::to_string(header.size()) + " fields, found " +
                                    std::to_string(fields.size()));
    }
    const double t = ParseNumber(fields[index[0]], source, line_number, "t");
    const double mode = ParseNumber(fields[index[1]], source, line_number, "mode");
    if (mode != std::floor(mode) || mode < 1 || mode > 1e6) {
      Fail(source, line_number,
           "column 'mode': expected a positive integer label, got '" + fields[index[1]] + "'");
    }
    if (!log.t.empty() && !(t > log.t.back())) {
      std::ostringstream os;
      os.precision(10);
      os << "column 't': time " << t << " does not increase (previous sample, line "
         << log.line.back() << ", has t = " << log.t.back() << ")";
      Fail(source, line_number, os.str());
    }
    log.t.push_back(t);
    log.mode.push_back(static_cast<int>(mode));
    log.phi_l.push_back(ParseNumber(fields[index[2]], source, line_number, "phi_l"));
    log.F_s.push_back(ParseNumber(fields[index[3]], source, line_number, "F_s"));
    if (log.has_omega_l) {
      log.omega_l.push_back(ParseNumber(fields[index[4]], source, line_number, "omega_l"));
    }
    if (log.has_tau_h) {
      log.tau_h.push_back(ParseNumber(fields[index[5]], source, line_number, "tau_h"));
    }
    log.line.push_back(line_number);
  }
  if (log.t.empty()) throw std::invalid_argument(source + ": empty log (header but no data rows)");
  return log;
}

ExperimentLog ReadLogCsv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw std::invalid_argument(path + ": is a directory, expected a CSV log");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open log file");
  return ParseLogCsv(in, path);
}

std::string FormatLogCsv(const ExperimentLog& log) {
  std::string out = "t,mode,phi_l,F_s";
  if (log.has_omega_l) out += ",omega_l";
  if (log.has_tau_h) out += ",tau_h";
  out += "\n";
  char buffer[256];
  for (std::size_t k = 0; k < log.size(); ++k) {
    int n = std::snprintf(buffer, sizeof buffer, "%.10g,%d,%.12g,%.12g", log.t[k], log.mode[k],
                          log.phi_l[k], log.F_s[k]);
    out.append(buffer, n);
    if (log.has_omega_l) {
      n = std::snprintf(buffer, sizeof buffer, ",%.12g", log.omega_l[k]);
      out.append(buffer, n);
    }
    if (log.has_tau_h) {
      n = std::snprintf(buffer, sizeof buffer, ",%.12g", log.tau_h[k]);
      out.append(buffer, n);
    }
    out += "\n";
  }
  return out;
}

std::vector<Segment> SplitSegments(const ExperimentLog& log, int log_index, double gap_factor) {
  std::vector<Segment> segments;
  if (log.size() == 0) return segments;
  std::vector<double> dt;
  dt.reserve(log.size());
  for (std::size_t k = 1; k < log.size(); ++k) dt.push_back(log.t[k] - log.t[k - 1]);
  double gap = std::numeric_limits<double>::infinity();
  if (!dt.empty()) {
    std::vector<double> sorted = dt;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    gap = gap_factor * sorted[sorted.size() / 2];
  }
  Segment current{log_index, log.mode[0], 0, 1};
  for (std::size_t k = 1; k < log.size(); ++k) {
    if (log.mode[k] != current.mode || dt[k - 1] > gap) {
      segments.push_back(current);
      current = Segment{log_index, log.mode[k], k, k + 1};
    } else {
      current.end = k + 1;
    }
  }
  segments.push_back(current);
  return segments;
}

}  // namespace mjls::identification
