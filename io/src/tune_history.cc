#include "mjls/io/tune_history.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "mjls/io/yaml_fields.h"
#include "mjls/io/scenario_file.h"
#include "mjls/io/yaml_fields.h"

namespace mjls::io {
namespace {

std::string Number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// FNV-1a, 64 bits: a fingerprint, not a security measure.
std::uint64_t Hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

std::string HistoryFingerprint(const tuning::Evaluator& evaluator) {
  const tuning::TuningProblem& p = evaluator.problem();
  std::string f = "# mjls tune history: controller=" + std::string(ToString(p.controller)) +
                  " objective=" + tuning::ToString(p.objective) + " plants=" + std::to_string(p.plants) +
                  " kv_min=" + Number(p.kv_min) + " bandwidth_floor=" + Number(p.bandwidth_floor) +
                  " floor_margin=" + Number(p.floor_margin) + " bounds=";
  for (const auto& r : p.parameters)
    f += std::string(tuning::ToString(r.parameter)) + ":" + Number(r.lower) + ":" + Number(r.upper) +
         (r.log_scale ? ":log;" : ":lin;");
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(Hash(io::EmitScenario(p.scenario))));
  return f + " scenario=" + hash;
}

std::string HistoryHeader(const tuning::Evaluator& evaluator) {
  std::string h = "eval";
  for (const auto& r : evaluator.problem().parameters) h += std::string(",") + tuning::ToString(r.parameter);
  h += ",objective,smooth_objective,feasible,violation,design_ok,mss_stable_fraction,worst_radius,robust_region";
  const int s = evaluator.problem().scenario.num_modes();
  for (int i = 1; i <= s; ++i) {
    const std::string m = std::to_string(i);
    h += ",bandwidth_ratio_" + m + ",dc_gain_" + m + ",f3db_hz_" + m + ",loop_radius_" + m;
  }
  for (int k = 1; k <= evaluator.num_constraints(); ++k) h += ",constraint_" + std::to_string(k);
  return h + ",check";
}

std::string HistoryRowCheck(const std::string& fingerprint, const std::string& row) {
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(Hash(fingerprint + "\n" + row)));
  return hash;
}

HistoryWriter::HistoryWriter(const std::string& path, const tuning::Evaluator& evaluator)
    : path_(path), fingerprint_(HistoryFingerprint(evaluator)), out_(path, std::ios::trunc) {
  if (!out_) throw BadInput("history " + path + ": cannot open for writing");
  out_ << fingerprint_ << "\n" << HistoryHeader(evaluator) << "\n" << std::flush;
  CheckWritten();
  if (!failure_.empty()) throw BadInput(failure_);
}

void HistoryWriter::CheckWritten() {
  if (out_) return;
  const int error = errno;
  failure_ = "history " + path_ + ": writing failed after " + std::to_string(rows_) + " row(s) (" +
             (error != 0 ? std::strerror(error) : "write error") + "); the history is incomplete";
}

std::string HistoryRow(const std::string& fingerprint, int index, const tuning::Evaluation& e) {
  const std::string row = HistoryValues(index, e);
  return row + "," + HistoryRowCheck(fingerprint, row);
}

std::string HistoryValues(int index, const tuning::Evaluation& e) {
  std::string row = std::to_string(index);
  for (double v : e.x) row += "," + Number(v);
  row += "," + Number(e.value) + "," + Number(e.smooth_value) + "," + (e.feasible ? "1" : "0") + "," +
         Number(e.violation) + "," + (e.design_ok ? "1" : "0") + "," + Number(e.mss_stable_fraction) + "," +
         Number(e.worst_radius) + "," + Number(e.robust_region);
  const std::size_t s = e.constraints.size() / 2;
  for (std::size_t i = 0; i < s; ++i) {
    const bool have = i < e.loops.size();
    row += "," + Number(have ? e.bandwidth_ratio[i] : 0.0) + "," + Number(have ? e.loops[i].dc_gain : 0.0) + "," +
           Number(have ? e.loops[i].f3db_hz : 0.0) + "," + Number(have ? e.loops[i].radius : 0.0);
  }
  for (double c : e.constraints) row += "," + Number(c);
  return row;
}

void HistoryWriter::Append(int index, const tuning::Evaluation& e) {
  const std::string row = HistoryRow(fingerprint_, index, e);
  if (!failure_.empty()) return;
  errno = 0;
  out_ << row << "\n" << std::flush;
  CheckWritten();
  if (failure_.empty()) ++rows_;
}

std::vector<tuning::Evaluation> ReadHistory(const std::string& path, const tuning::Evaluator& evaluator) {
  std::string text;  // a device or a pipe, read up to the size bound
  try {
    std::error_code ec;
    if (!io::CheckInputFileSize(path, io::kMaxDataFileBytes, "tune history") && std::filesystem::exists(path, ec))
      text = io::ReadInputFile(path, io::kMaxDataFileBytes, "tune history");
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("resume ") + e.what());
  }
  if (!text.empty()) {
    std::istringstream in(text);
    return ParseHistory(in, path, evaluator);
  }
  std::ifstream in(path);
  if (!in) throw BadInput("resume " + path + ": cannot open file");
  return ParseHistory(in, path, evaluator);
}

std::vector<tuning::Evaluation> ParseHistory(std::istream& in, const std::string& path,
                                             const tuning::Evaluator& evaluator) {
  std::string line;
  if (!std::getline(in, line) || line.rfind("# mjls tune history:", 0) != 0)
    throw BadInput("resume " + path + ": line 1: expected the header of a `mjls tune --history` file");
  const std::string fingerprint = HistoryFingerprint(evaluator);
  if (line != fingerprint)
    throw BadInput("resume " + path + ": written for another problem (scenario, controller, objective, plants, "
                   "floors or bounds differ): " + line.substr(2));
  const std::string expected = HistoryHeader(evaluator);
  const std::string unchecked = expected.substr(0, expected.size() - std::strlen(",check"));
  if (std::getline(in, line) && line == unchecked)
    throw BadInput("resume " + path + ": line 2: a history of an older mjls, whose rows carry no check value (they "
                   "cannot be told from rows edited by hand); run again without --resume");
  if (line != expected)
    throw BadInput("resume " + path + ": line 2: expected the header of this run's parameters and modes (" +
                   expected + ")");
  const int d = evaluator.num_parameters();
  const int s = evaluator.problem().scenario.num_modes();
  const int m = evaluator.num_constraints();
  const std::size_t columns = SplitCsv(expected).size();
  std::vector<tuning::Evaluation> out;
  for (int number = 3; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsv(line);
    const std::string where = "resume " + path + ": line " + std::to_string(number);
    if (cells.size() != columns)
      throw BadInput(where + ": expected " + std::to_string(columns) + " columns, got " + std::to_string(cells.size()));
    std::size_t c = 1;
    auto next = [&]() {
      // strtod, not stod: a subnormal (4.9406564584124654e-324, which Number writes) reads back;
      // stod refused it as out of range, so a history holding one could not be resumed.
      const char* begin = cells[c].c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(begin, &end);
      const std::size_t used = static_cast<std::size_t>(end - begin);
      if (used == 0 || used != cells[c].size() || (errno == ERANGE && std::isinf(v)))
        throw BadInput(where + ": column " + std::to_string(c + 1) + ": expected a number, got '" + cells[c] + "'");
      ++c;
      return v;
    };
    tuning::Evaluation e;
    for (int k = 0; k < d; ++k) e.x.push_back(next());
    e.value = next();
    e.smooth_value = next();
    e.feasible = next() != 0.0;
    e.violation = next();
    e.design_ok = next() != 0.0;
    e.mss_stable_fraction = next();
    e.worst_radius = next();
    e.robust_region = next();
    for (int i = 0; i < s; ++i) {
      hri::ForceLoopPerformance p;
      p.mode = i;
      const double ratio = next();
      p.dc_gain = next();
      p.f3db_hz = next();
      p.radius = next();
      if (e.design_ok) {
        e.bandwidth_ratio.push_back(ratio);
        e.loops.push_back(p);
      }
    }
    for (int k = 0; k < m; ++k) e.constraints.push_back(next());
    // The last cell checks the text before it: a value changed by hand is refused, not replayed.
    const std::string values = line.substr(0, line.size() - cells.back().size() - 1);
    if (cells.back() != HistoryRowCheck(fingerprint, values))
      throw BadInput(where + ": the row does not match its check value (column " + std::to_string(columns) +
                     "): it was edited or damaged; a history is replayed only as mjls tune wrote it");
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace mjls::io
