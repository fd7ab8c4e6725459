#include "tune_history.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "cli_support.h"

namespace mjls::apps {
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

}  // namespace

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
  return h;
}

HistoryWriter::HistoryWriter(const std::string& path, const tuning::Evaluator& evaluator)
    : path_(path), out_(path, std::ios::trunc) {
  if (!out_) throw BadInput("--history " + path + ": cannot open for writing");
  out_ << HistoryHeader(evaluator) << "\n" << std::flush;
}

void HistoryWriter::Append(int index, const tuning::Evaluation& e) {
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
  out_ << row << "\n" << std::flush;
}

std::vector<tuning::Evaluation> ReadHistory(const std::string& path, const tuning::Evaluator& evaluator) {
  std::ifstream in(path);
  if (!in) throw BadInput("--resume " + path + ": cannot open file");
  std::string line;
  const std::string expected = HistoryHeader(evaluator);
  if (!std::getline(in, line) || line != expected)
    throw BadInput("--resume " + path + ": line 1: expected the header of this run's parameters and modes (" +
                   expected + ")");
  const int d = evaluator.num_parameters();
  const int s = evaluator.problem().scenario.num_modes();
  const int m = evaluator.num_constraints();
  const std::size_t columns = SplitCsv(expected).size();
  std::vector<tuning::Evaluation> out;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsv(line);
    const std::string where = "--resume " + path + ": line " + std::to_string(number);
    if (cells.size() != columns)
      throw BadInput(where + ": expected " + std::to_string(columns) + " columns, got " + std::to_string(cells.size()));
    std::size_t c = 1;
    auto next = [&]() {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(cells[c], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cells[c].size())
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
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace mjls::apps
