// The figures of `mjls tune --figures DIR` (figures.h: TuneFigures): how the objective
// converged over the evaluations and where each parameter went, in the one figure style
// (figure_style.h). The y ranges are computed here from the data they plot (the scripts
// carry them as numbers), so a test can check that every plotted value is inside its axis.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "mjls/report/figure_style.h"
#include "mjls/report/figures.h"
#include "mjls/report/report.h"

namespace mjls::report {
namespace {

// [lo, hi] around the finite values, padded by 5 % of the span (or of |value| when they are all
// equal, or ±1 around 0), so that no plotted point sits on the frame.
std::pair<double, double> PaddedRange(const std::vector<double>& values) {
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  double pad = 0.05 * (hi - lo);
  if (pad == 0.0) pad = lo == 0.0 ? 1.0 : 0.05 * std::abs(lo);
  return {lo - pad, hi + pad};
}

// A name without gnuplot's enhanced-text subscript ("max_iterations" → "max iterations").
std::string Plain(std::string text) {
  std::replace(text.begin(), text.end(), '_', ' ');
  return text;
}

std::string Range(const std::string& axis, std::pair<double, double> r) {
  return "set " + axis + "range [" + Format(r.first, 17) + " : " + Format(r.second, 17) + "]\n";
}

std::string HistoryCsv(const tuning::TuningProblem& problem, const std::vector<tuning::HistoryEntry>& history,
                       bool maximize, std::vector<double>* plotted) {
  std::ostringstream os;
  os << "evaluation,value,feasible,best_feasible_so_far";
  for (const auto& p : problem.parameters) os << "," << tuning::ToString(p.parameter);
  os << "\n";
  double best = NAN;
  for (const tuning::HistoryEntry& h : history) {
    const tuning::Evaluation& e = h.evaluation;
    if (e.feasible && std::isfinite(e.value) && (std::isnan(best) || (maximize ? e.value > best : e.value < best)))
      best = e.value;
    os << h.index << "," << Format(e.value, 17) << "," << (e.feasible ? 1 : 0) << "," << Format(best, 17);
    for (double x : e.x) os << "," << Format(x, 17);
    os << "\n";
    plotted->push_back(e.value);
  }
  return os.str();
}

std::string ConvergenceScript(const tuning::TuningProblem& problem, const tuning::TuneResult& result,
                              const std::vector<double>& values, FigureFormat format) {
  const std::string objective = tuning::ToString(problem.objective);
  std::ostringstream g;
  g << Preamble("tune_convergence", format, 900, 560) << "data = " << Quote("../data/tune_history.csv") << "\n"
    << "set title " << Quote("mjls tune: " + objective + " (" + (tuning::Maximized(problem.objective) ? "maximized" : "minimized") +
                             ") over the evaluations, " + std::to_string(problem.plants) + " tuning plants per mode\n" +
                             "{/*0.85 " + std::to_string(result.evaluations) + " evaluations, " +
                             Plain(core::ToString(result.outcome.termination)) + "; best feasible " +
                             (result.found_feasible ? Format(result.best.value, 6) : std::string("none")) + "}")
    << "\n"
    << "set xlabel 'evaluation'\nset ylabel " << Quote(objective + " (tuning plants)") << "\n"
    << Range("y", PaddedRange(values)) << "set xrange [0.5 : " << std::max<std::size_t>(values.size(), 1) + 0.5
    << "]\nset bmargin 6\nset key at screen 0.5, 0.015 center bottom horizontal samplen 2 maxcols 3 width -3\nset grid lc rgb '#dddddd'\n"
    << "plot data skip 1 using 1:($3 == 1 ? finite($2) : NaN) with points pt 7 ps 0.7 lc rgb '" << kBlue
    << "' title 'feasible (bandwidth, DC-gain floors hold)', '' skip 1 using 1:($3 == 0 ? finite($2) : NaN) "
       "with points pt 6 ps 0.7 lc rgb '"
    << kVermillion << "' title 'infeasible (a floor fails)', '' skip 1 using 1:(finite($4)) with steps lw 2 lc rgb '" << kBlack
    << "' title 'best feasible so far'\n";
  return g.str();
}

std::string ParametersScript(const tuning::TuningProblem& problem, const tuning::TuneResult& result,
                             std::size_t history_size, FigureFormat format) {
  const int n = static_cast<int>(problem.parameters.size());
  const int columns = n <= 3 ? n : 3, rows = (n + columns - 1) / columns;
  std::ostringstream g;
  g << Preamble("tune_parameters", format, 380 * columns + 120, 300 * rows + 110)
    << "data = " << Quote("../data/tune_history.csv") << "\n"
    << "set multiplot layout " << rows << "," << columns << " title "
    << Quote("mjls tune: the parameters of every evaluation within their bounds (blue dots: feasible, vermillion "
             "circles: infeasible); dashed: the chosen (best feasible) value")
    << "\nset key off\nset xlabel 'evaluation'\nset grid lc rgb '#dddddd'\nset xrange [0.5 : "
    << std::max<std::size_t>(history_size, 1) + 0.5 << "]\n";
  for (int k = 0; k < n; ++k) {
    const tuning::ParameterRange& p = problem.parameters[k];
    const std::string name = tuning::ToString(p.parameter);
    const bool chosen = result.found_feasible && k < static_cast<int>(result.best.x.size());
    g << (p.log_scale ? "set logscale y\n" : "unset logscale y\n") << Range("y", {p.lower, p.upper})
      << "set title " << Quote(name + (chosen ? " = " + Format(result.best.x[k], 6) : std::string(" (none chosen)")) +
                               (p.log_scale ? " (log axis)" : ""))
      << "\nset ylabel " << Quote(name) << "\nunset arrow\n";
    if (chosen)
      g << "set arrow from graph 0, first " << Format(result.best.x[k], 17) << " to graph 1, first "
        << Format(result.best.x[k], 17) << " nohead front dt 2 lw 2 lc 'black'\n";
    const int column = 5 + k;
    g << "plot data skip 1 using 1:($3 == 1 ? $" << column << " : NaN) with points pt 7 ps 0.6 lc rgb '" << kBlue
      << "', '' skip 1 using 1:($3 == 0 ? $" << column << " : NaN) with points pt 6 ps 0.6 lc rgb '" << kVermillion
      << "'\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

}  // namespace

FigureSet TuneFigures(const tuning::TuningProblem& problem, const std::vector<tuning::HistoryEntry>& history,
                      const tuning::TuneResult& result, FigureFormat format) {
  std::vector<double> values;
  FigureSet set;
  set.data.emplace_back("data/tune_history.csv",
                        HistoryCsv(problem, history, tuning::Maximized(problem.objective), &values));
  set.figures.push_back({"tune_convergence", ConvergenceScript(problem, result, values, format)});
  set.figures.push_back({"tune_parameters", ParametersScript(problem, result, history.size(), format)});
  return set;
}

}  // namespace mjls::report
