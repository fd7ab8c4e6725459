// libFuzzer: any bytes as a `mjls tune --resume` history (io/src/tune_history.cc)
// of one problem (the paper's scenario, LQR, stable-fraction, the default
// parameters Q1..Q4, R, 2 plants), read three ways:
//   1. as the whole file;
//   2. as rows after this problem's own two header lines (the fingerprint and
//      the column header, which mutations rarely keep intact);
//   3. as rows after those lines, each line given its correct check value (so that the
//      reader's number parsing is reached, not only its check);
//   4. as raw doubles filling one evaluation, written with HistoryRow and read back.
// A read either gives evaluations of the problem's shape or throws
// std::invalid_argument; an evaluation read writes back to a row that reads
// back to the same row (a resumed run replays the history exactly); and every
// row HistoryRow writes is read back to the same doubles (NaN as NaN).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mjls/io/scenario_file.h"
#include "mjls/io/yaml_fields.h"
#include "mjls/io/tune_history.h"

namespace {

using mjls::tuning::Evaluation;
using mjls::tuning::Evaluator;

const Evaluator& Problem() {
  static const Evaluator evaluator = [] {
    mjls::tuning::TuningProblem p;
    p.scenario = mjls::io::ParseScenario(
        mjls::io::LoadYamlText(mjls::io::DefaultScenarioText(), "default scenario"));
    p.controller = mjls::core::DesignMethod::kLqr;
    p.objective = mjls::tuning::Objective::kStableFraction;
    for (auto parameter : mjls::tuning::DefaultParameters(p.controller, p.objective))
      p.parameters.push_back(mjls::tuning::DefaultRange(p.scenario, parameter));
    p.plants = 2;
    return Evaluator(p);
  }();
  return evaluator;
}

const std::string& Fingerprint() {
  static const std::string fingerprint = mjls::io::HistoryFingerprint(Problem());
  return fingerprint;
}

// The text's lines, each followed by ",<its check value>".
std::string WithChecks(const std::string& text) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) out += line + "," + mjls::io::HistoryRowCheck(Fingerprint(), line) + "\n";
  return out;
}

const std::string& Header() {
  static const std::string header =
      mjls::io::HistoryFingerprint(Problem()) + "\n" + mjls::io::HistoryHeader(Problem()) + "\n";
  return header;
}

// A read history has the problem's shape; each row writes back and reads back as itself.
void CheckRead(const std::vector<Evaluation>& history) {
  const Evaluator& ev = Problem();
  const std::size_t d = ev.num_parameters(), s = ev.problem().scenario.num_modes(), m = ev.num_constraints();
  for (std::size_t k = 0; k < history.size(); ++k) {
    const Evaluation& e = history[k];
    if (e.x.size() != d || e.constraints.size() != m) std::abort();
    if (e.loops.size() != (e.design_ok ? s : 0) || e.bandwidth_ratio.size() != e.loops.size()) std::abort();
    const std::string row = mjls::io::HistoryRow(Fingerprint(), static_cast<int>(k), e);
    std::istringstream again(Header() + row + "\n");
    const std::vector<Evaluation> back = mjls::io::ParseHistory(again, "row.csv", ev);  // throws: a finding
    if (back.size() != 1 || mjls::io::HistoryRow(Fingerprint(), static_cast<int>(k), back[0]) != row) std::abort();
  }
}

bool Same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0; }

// Mode 3: the bytes as doubles of one evaluation, which must read back bit for bit.
void CheckWritten(const std::uint8_t* data, std::size_t size) {
  const Evaluator& ev = Problem();
  const std::size_t d = ev.num_parameters(), s = ev.problem().scenario.num_modes(), m = ev.num_constraints();
  std::size_t at = 0;
  const auto next = [&]() {
    double v = 0.0;
    if (at + sizeof v <= size) std::memcpy(&v, data + at, sizeof v);
    at += sizeof v;
    return v;
  };
  Evaluation e;
  for (std::size_t k = 0; k < d; ++k) e.x.push_back(next());
  e.value = next();
  e.smooth_value = next();
  e.violation = next();
  e.mss_stable_fraction = next();
  e.worst_radius = next();
  e.robust_region = next();
  e.feasible = size > 0 && (data[0] & 1) != 0;
  e.design_ok = size > 0 && (data[0] & 2) != 0;
  for (std::size_t i = 0; e.design_ok && i < s; ++i) {
    mjls::hri::ForceLoopPerformance p;
    p.mode = static_cast<int>(i);
    e.bandwidth_ratio.push_back(next());
    p.dc_gain = next();
    p.f3db_hz = next();
    p.radius = next();
    e.loops.push_back(p);
  }
  for (std::size_t k = 0; k < m; ++k) e.constraints.push_back(next());
  std::istringstream in(Header() + mjls::io::HistoryRow(Fingerprint(), 1, e) + "\n");
  const std::vector<Evaluation> back = mjls::io::ParseHistory(in, "written.csv", ev);  // throws: a finding
  if (back.size() != 1) std::abort();
  const Evaluation& b = back[0];
  bool same = b.feasible == e.feasible && b.design_ok == e.design_ok && Same(b.value, e.value) &&
              Same(b.smooth_value, e.smooth_value) && Same(b.violation, e.violation) &&
              Same(b.mss_stable_fraction, e.mss_stable_fraction) && Same(b.worst_radius, e.worst_radius) &&
              Same(b.robust_region, e.robust_region) && b.loops.size() == e.loops.size();
  for (std::size_t k = 0; same && k < d; ++k) same = Same(b.x[k], e.x[k]);
  for (std::size_t k = 0; same && k < m; ++k) same = Same(b.constraints[k], e.constraints[k]);
  for (std::size_t i = 0; same && i < e.loops.size(); ++i)
    same = Same(b.bandwidth_ratio[i], e.bandwidth_ratio[i]) && Same(b.loops[i].dc_gain, e.loops[i].dc_gain) &&
           Same(b.loops[i].f3db_hz, e.loops[i].f3db_hz) && Same(b.loops[i].radius, e.loops[i].radius);
  if (!same) std::abort();  // a written row does not read back as the evaluation
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const std::string& file : {text, Header() + text, Header() + WithChecks(text)}) {
    std::istringstream in(file);
    std::vector<Evaluation> history;
    try {
      history = mjls::io::ParseHistory(in, "fuzz.csv", Problem());
    } catch (const std::invalid_argument&) {
      continue;
    }
    CheckRead(history);
  }
  CheckWritten(data, size);
  return 0;
}
