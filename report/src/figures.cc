#include "mjls/report/figures.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "mjls/report/figure_style.h"
#include "mjls/hri/diagnosis.h"
#include "mjls/report/report.h"

extern char** environ;

namespace mjls::report {

const char* ToString(FigureFormat format) {
  switch (format) {
    case FigureFormat::kPng: return "png";
    case FigureFormat::kSvg: return "svg";
    case FigureFormat::kPdf: return "pdf";
  }
  return "png";
}

bool FromString(const std::string& name, FigureFormat* format) {
  for (FigureFormat f : {FigureFormat::kPng, FigureFormat::kSvg, FigureFormat::kPdf})
    if (name == ToString(f)) {
      *format = f;
      return true;
    }
  return false;
}

namespace {

// Fig. 3(b)/4(b) data on the |λ| scale: the worst per-mode radius, or √ of the worst r_σ(𝒯).
double GridRadius(const hri::GridPointSummary& p, bool mean_square) {
  return mean_square ? std::sqrt(p.worst_mss_radius) : p.worst_per_mode_radius;
}

// −1 below 1 − band, +1 above 1 + band (or not finite), 0 marginal or undecided (masked).
int Side(double r, double band) {
  if (std::isnan(r)) return 0;
  return r < 1.0 - band ? -1 : r > 1.0 + band ? 1 : 0;
}

// The r = 1 boundary of a heatmap as cell edges (gnuplot segments: two points and a blank
// line): an edge between two neighbouring grid points whose radii are on opposite sides of
// 1, outside the masked band. No interpolation: a masked (structural or undecided) cell never
// draws a boundary, and the line is where the data change side, not where a spline does.
std::string OneBoundary(const hri::RobustnessResult& r, bool mean_square, double band) {
  const int nK = r.grid_K, nB = r.grid_B;
  auto side = [&](int iK, int iB) {
    return Side(GridRadius(r.grid[static_cast<std::size_t>(iK) * nB + iB], mean_square), band);
  };
  auto half = [](const std::vector<double>& v, int i) {
    if (v.size() < 2) return 0.5;
    return 0.5 * (i + 1 < static_cast<int>(v.size()) ? v[i + 1] - v[i] : v[i] - v[i - 1]);
  };
  std::ostringstream os;
  auto segment = [&](double x1, double y1, double x2, double y2) {
    os << Format(x1, 17) << " " << Format(y1, 17) << "\n" << Format(x2, 17) << " " << Format(y2, 17) << "\n\n";
  };
  const auto& K = r.K_v_values;
  const auto& B = r.B_v_values;
  for (int iK = 0; iK < nK; ++iK)
    for (int iB = 0; iB < nB; ++iB) {
      const double hB = half(B, iB), hK = half(K, iK);
      if (iK + 1 < nK && side(iK, iB) * side(iK + 1, iB) < 0)
        segment(K[iK] + hK, B[iB] - hB, K[iK] + hK, B[iB] + hB);
      if (iB + 1 < nB && side(iK, iB) * side(iK, iB + 1) < 0)
        segment(K[iK] - hK, B[iB] + hB, K[iK] + hK, B[iB] + hB);
    }
  return os.str();
}

// Inline data: `$name << EOD` … `EOD` (at least one point, else gnuplot plots nothing and warns).
std::string Block(const std::string& name, const std::string& rows) {
  return "$" + name + " << EOD\n" + (rows.empty() ? "NaN NaN\n" : rows) + "EOD\n";
}

// A note in the figure's red, under its title (e.g. "the design is unstable on its own
// nominal plant"); empty: none.
std::string Warning(const std::string& note, double y) {
  if (note.empty()) return "";
  return "set label 90 " + Quote(note) + " at screen 0.5, " + Format(y) +
         " center front font ',11' textcolor rgb '#b2182b'\n";
}

// Fig. 3(b)/4(b): 2 × 2 panels over the K_v × B_v grid. Top: the worst radii over the plants
// on the |λ| scale (per-mode max_i r_σ(A_i), mean-square √r_σ(𝒯)), on the report's one
// colour scale (RadiusColourScale), with grey over the cells |r − 1| ≤ band and the r = 1
// boundary between the cells; bottom: the stable fraction of plants per grid point.
std::string HeatmapScript(const std::string& name, FigureFormat format, const std::string& csv,
                          const std::string& title, const hri::RobustnessResult& study,
                          const RadiusColourScale& scale, const std::string& note) {
  std::ostringstream g;
  g << Preamble(name, format, 1200, 900) << "# The grid as a whitespace-separated table.\n"
    << "set table $grid\nplot " << Quote("../data/" + csv) << " skip 1 using 1:2:3:4:5:6 with table\nunset table\n"
    << "set datafile separator whitespace\n" << RadiusScaleGnuplot(scale)
    << "# The r = 1 boundaries: edges between grid points on opposite sides of 1 ± rband.\n"
    << Block("pm_one", OneBoundary(study, false, scale.band)) << Block("ms_one", OneBoundary(study, true, scale.band))
    << "set multiplot layout 2,2 margins 0.07,0.87,0.07,0.85 spacing 0.1,0.11 title "
    << Quote(title + "\nworst radius over the plants, |λ| scale (white: r = 1; black line: r = 1 between cells; grey: |r − 1| ≤ " +
             Format(scale.band) + ", marginal (structural z = 1) or undecided) and stable plants")
    << "\n" << Warning(note, 0.905)
    << "set xlabel 'K_v [N m/rad]'\nset ylabel 'B_v [N m s/rad]'\nset key off\nset autoscale fix\n"
    << "set title 'per-mode: max_i r_σ(A_i) (paper eq. 19)'\nunset colorbox\n"
    << "plot $grid using 1:2:(rs($3)) with image, $grid using 1:2:(158):(158):(158):(masked($3) == 1 ? 255 : 0) "
       "with rgbalpha, $pm_one using 1:2 with lines lw 2 lc 'black'\n"
    << "unset label 90\n"
    << "set title 'mean-square: √r_σ(T) (Costa et al. 2005; r_σ(T) is on the |λ|^2 scale)'\nset colorbox\n"
    << "set cblabel 'worst radius, |λ| scale: max_i r_σ(A_i) (left), √r_σ(T) (right)'\n"
    << "plot $grid using 1:2:(rs(sqrt($4))) with image, $grid using 1:2:(158):(158):(158):(masked(sqrt($4)) == 1 ? "
       "255 : 0) with rgbalpha, $ms_one using 1:2 with lines lw 2 lc 'black'\n"
    << kSequential << "set cbrange [0:100]\nset cbtics 0, 25, 100\n"
    << "set title 'plants per-mode stable'\nunset colorbox\n"
    << "plot $grid using 1:2:(100 * $5) with image\n"
    << "set title 'plants mean-square stable'\nset colorbox\nset cblabel 'stable plants [%]'\n"
    << "plot $grid using 1:2:(100 * $6) with image\n"
    << "unset multiplot\n";
  return g.str();
}

// "verdicts: per-mode 0 stable + 1000 marginal (structural z = 1), …" as two lines of smaller
// text (enhanced text: one size group per line).
std::string VerdictLine(const hri::RobustnessResult& r) {
  const hri::VerdictCounts& p = r.per_mode_verdicts;
  const hri::VerdictCounts& m = r.mss_verdicts;
  auto n = [](long long c) { return std::to_string(c); };
  return "{/*0.85 verdicts, per-mode: " + n(p.stable) + " stable + " + n(p.structural) +
         " marginal (structural z = 1), " + n(p.unstable) + " unstable, " + n(p.undecided) +
         " undecided}\n{/*0.85 mean-square: " + n(m.stable) + " stable, " + n(m.unstable) + " unstable, " +
         n(m.undecided) + " undecided}";
}

// Fig. 3(a)/4(a): the radii of every perturbed plant at K_v = B_v = 0, on the |λ| scale.
std::string PlantScatterScript(const std::string& name, FigureFormat format, const std::string& csv,
                               const std::string& title, const hri::RobustnessResult& study, const std::string& note) {
  std::ostringstream g;
  g << Preamble(name, format, 900, 540) << "data = " << Quote("../data/" + csv) << "\n"
    << "stats data skip 1 using (finite($2)) nooutput name 'PM'\n"
    << "stats data skip 1 using (finite(sqrt($3))) nooutput name 'MS'\n"
    << "lo = min(PM_min, MS_min); hi = max(PM_max, MS_max)\n"
    << RangeAroundOne("y") << "set xrange [0 : PM_records + 1]\n"
    << "set title " << Quote(title + "\n" + VerdictLine(study)) << (note.empty() ? "" : " offset 0,1.6") << "\n"
    << "set xlabel 'perturbed plant'\nset ylabel 'spectral radius, |λ| scale'\n"
    << "set key outside below center horizontal\nset bmargin 6\nset tmargin " << (note.empty() ? 5 : 7) << "\n"
    << (note.empty() ? "" : "set label 90 " + Quote(note) +
                                " at graph 0.5, graph 1.035 center front font ',10' textcolor rgb '#b2182b'\n")
    << "set arrow from graph 0, first 1 to graph 1, first 1 nohead front dt 2 lw 2 lc 'black'\n"
    << "plot data skip 1 using 1:(finite($2)) with points pt 7 ps 0.5 lc rgb '" << kBlue
    << "' title 'per-mode max_i r_σ(A_i)', '' skip 1 using 1:(finite(sqrt($3))) with points pt 6 ps 0.5 lc rgb '"
    << kVermillion << "' title 'mean-square √r_σ(T) (r_σ(T): |λ|^2 scale)', " << kOneKey << "\n";
  return g.str();
}

// One histogram panel: its data file, title and the study's verdict counts.
struct HistogramPanel {
  std::string csv, title;
  const hri::RobustnessResult* study;
};

// The distribution of the radii of all tests, one panel per study, on the |λ| scale: the bins
// have an edge at 1 (hri::RadiusHistogramLayout), the mean-square bars are the bins of r_σ(𝒯)
// at √ of their edges (√1 = 1: the edge stays at 1), and the overlap colour is in the key.
std::string HistogramScript(const std::string& name, FigureFormat format, const std::vector<HistogramPanel>& panels) {
  // The bars are drawn half transparent over white, per-mode first; the key shows the colours
  // as drawn: 0.5·blue + 0.5·white, 0.5·vermillion + 0.5·white, and where both have tests
  // 0.5·vermillion + 0.25·blue + 0.25·white.
  constexpr const char* kPerModeOnly = "#80b9d9";
  constexpr const char* kMssOnly = "#eaaf80";
  constexpr const char* kOverlap = "#aa8b6c";
  std::ostringstream g;
  g << Preamble(name, format, 1200, 940);
  // The ranges first: stats honours the axis ranges set later.
  for (std::size_t k = 0; k < panels.size(); ++k)
    g << "stats " << Quote("../data/" + panels[k].csv) << " skip 1 using ($3 > 0 ? $1 : NaN):($3 > 0 ? $2 : NaN) "
      << "nooutput name 'P" << k << "'\n"
      << "stats " << Quote("../data/" + panels[k].csv) << " skip 1 using ($4 > 0 ? sqrt($1) : NaN):"
      << "($4 > 0 ? sqrt($2) : NaN) nooutput name 'M" << k << "'\n";
  g << "set style fill transparent solid 0.5 noborder\n"
    << "set multiplot layout 2,2 margins 0.07,0.97,0.1,0.88 spacing 0.08,0.2 title "
    << Quote("Distribution of spectral radii over all tests (plants × grid points), |λ| scale: per-mode "
             "max_i r_σ(A_i), mean-square √r_σ(T)\nbins with an edge at r = 1 (no bin holds radii on both "
             "sides of 1); the verdicts of each study under its title")
    << "\nset xlabel 'spectral radius, |λ| scale'\nset ylabel 'tests'\nset logscale y\nset yrange [0.8:*]\n"
    << "set key outside below horizontal\n"
    << "set arrow 1 from first 1, graph 0 to first 1, graph 1 nohead front dt 2 lw 2 lc 'black'\n";
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const HistogramPanel& p = panels[k];
    g << "data = " << Quote("../data/" + p.csv) << "\n"
      << "lo = min(P" << k << "_min_x, M" << k << "_min_x); hi = max(P" << k << "_max_y, M" << k << "_max_y)\n"
      << RangeAroundOne("x") << "set title " << Quote(p.title + "\n" + VerdictLine(*p.study)) << "\n"
      << "plot data skip 1 using (($1 + $2) / 2):($3 > 0 ? $3 : 1/0):($2 - $1) with boxes lc rgb '" << kBlue
      << "' notitle, '' skip 1 using ((sqrt($1) + sqrt($2)) / 2):($4 > 0 ? $4 : 1/0):(sqrt($2) - sqrt($1)) "
         "with boxes lc rgb '"
      << kVermillion << "' notitle, NaN with boxes fill solid 1 lc rgb '" << kPerModeOnly
      << "' title 'per-mode', NaN with boxes fill solid 1 lc rgb '" << kMssOnly
      << "' title 'mean-square', NaN with boxes fill solid 1 lc rgb '" << kOverlap
      << "' title 'both (overlap)', " << kOneKey << "\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

// Fig. 5: the interaction test, four panels on one time axis. A run that diverged stops
// early: the time axis ends a little after it stopped, the stop is marked, and each panel's y
// axis spans twice the largest magnitude of its traces over the first half of the run (the
// last samples grow to |x| = 1e12 and leave the plot; the figure says so).
std::string InteractionScript(const std::string& name, FigureFormat format, const std::string& csv,
                              const std::string& title, double duration, int modes,
                              const hri::InteractionResult& result, const hri::InteractionDiagnosis& run) {
  std::ostringstream g;
  std::string heading = title;
  const long long half = static_cast<long long>(result.time.size()) / 2;
  const double half_time = half > 0 ? result.time[static_cast<std::size_t>(half - 1)] : 0.0;
  const double shown = run.diverged ? std::min(duration, 1.25 * run.diverged_after) : duration;
  if (run.diverged)
    heading += "\nthe run diverged at t = " + Format(run.diverged_after, 4) + " s of the " + Format(duration) +
               " s test (closed loop unstable; the state reached |x| > 1e12)\ny axes: ±2 × the largest value of "
               "their traces over t ≤ " + Format(half_time, 4) + " s (half the run); later samples leave the plot";
  g << Preamble(name, format, 1100, 980) << "data = " << Quote("../data/" + csv) << "\n";
  // The ranges first: stats honours the axis ranges set later.
  const std::vector<std::vector<int>> panels = {{3, 4, 5}, {6, 7}, {8, 9}};
  if (run.diverged)
    for (std::size_t k = 0; k < panels.size(); ++k) {
      g << "a" << k << " = 0\n";
      for (int c : panels[k])
        g << "stats data skip 1 every ::0::" << half - 1 << " using " << c << " nooutput name 'C" << c << "'\n"
          << "a" << k << " = max(a" << k << ", 2 * max(abs(C" << c << "_min), abs(C" << c << "_max)))\n";
      g << "a" << k << " = a" << k << " > 0 ? a" << k << " : 1\n";
    }
  g << "set multiplot layout 4,1 margins 0.09,0.78,0.07," << (run.diverged ? "0.88" : "0.9")
    << " spacing 0,0.025 title " << Quote(heading) << "\n"
    << "set xrange [0:" << Format(shown, 10) << "]\nset format x ''\nunset xlabel\n"
    << "set key outside right top vertical\nset grid xtics ytics lc rgb '#dddddd'\n";
  if (run.diverged)
    g << "set arrow 1 from first " << Format(run.diverged_after, 10) << ", graph 0 to first "
      << Format(run.diverged_after, 10) << ", graph 1 nohead front dt 3 lw 1.5 lc 'black'\n";
  auto clip = [&](std::size_t k) {
    if (run.diverged) g << "set yrange [-a" << k << ":a" << k << "]\n";
  };
  auto line = [](int c, const char* colour, const std::string& label) {
    return "skip 1 using 1:" + std::to_string(c) + " with lines lw 1.5 lc rgb '" + colour + "' title " + Quote(label);
  };
  g << "set ylabel 'torque [N m]'\n";
  clip(0);
  g << "plot data " << line(4, kVermillion, "τ_d (impedance law)") << ", '' " << line(3, kBlue, "τ_{plat} (platform)")
    << ", '' " << line(5, kGreen, "τ_h (human)") << "\n"
    << "set ylabel 'angle [rad]'\n";
  clip(1);
  g << "plot data " << line(7, kVermillion, "φ_d (reference)") << ", '' " << line(6, kBlue, "φ_l (link)")
    << "\nset ylabel 'velocity [rad/s]'\n";
  clip(2);
  g << "plot data " << line(9, kVermillion, "ω_d (reference)") << ", '' " << line(8, kBlue, "ω_l (link)")
    << "\nset format x '%g'\nset xlabel 't [s]'\nset ylabel 'mode θ'\nset yrange [0.5:" << modes << ".5]\n"
    << "set ytics 1\nplot data skip 1 using 1:2 with steps lw 1.5 lc rgb '" << kBlue
    << "' title 'θ (1 active, 2 passive)'\nunset multiplot\n";
  return g.str();
}

const char* ControllerName(core::DesignMethod m) { return m == core::DesignMethod::kRobust ? "RR-DMJLS" : "LQR-DMJLS"; }

// "the design is unstable on its own nominal plant (K_v = B_v = 0): ..." when it is; else "".
std::string NominalNote(const hri::NominalClosedLoop& loop) {
  if (loop.mode_radius.empty()) return "";
  double worst = 0.0;
  bool per_mode = true;
  for (std::size_t i = 0; i < loop.mode_verdict.size(); ++i) {
    per_mode = per_mode && loop.mode_verdict[i].stable;
    worst = std::max(worst, loop.mode_radius[i]);
  }
  if (per_mode && loop.mean_square.stable) return "";
  return std::string("The design is unstable on its own nominal plant (K_v = B_v = 0): ") +
         (per_mode ? "per-mode stable" : "max_i r_σ(A_i) = " + RadiusText(worst)) + ", √r_σ(T) = " +
         RadiusText(std::sqrt(loop.mss_radius)) + " (" + core::ToString(loop.mean_square.verdict) + ")";
}

}  // namespace

RadiusColourScale ReportRadiusScale(const ReproduceData& data, double band) {
  std::vector<double> radii;
  for (const hri::RobustnessResult* r : {&data.lqr.variable, &data.lqr.variable_other, &data.rr.variable})
    for (const auto& p : r->grid) {
      radii.push_back(GridRadius(p, false));
      radii.push_back(GridRadius(p, true));
    }
  return RadiusScaleFor(radii, band);
}

std::vector<Figure> ReproduceFigures(const ReproduceData& data, FigureFormat format) {
  const hri::Scenario& sc = *data.scenario;
  const std::string ref = ToString(sc.impedance.reference);
  const std::string other = ToString(OtherReference(sc.impedance.reference));
  const auto& so = sc.simulation.options;
  const std::string impedance = "K_v = " + Format(so.impedance.K_v) + ", B_v = " + Format(so.impedance.B_v);
  const int modes = static_cast<int>(sc.human_modes.size());
  const RadiusColourScale scale = ReportRadiusScale(data, data.diagnosis_options.marginal_band);
  const std::string lqr_note = NominalNote(data.nominal.lqr), rr_note = NominalNote(data.nominal.rr);
  auto figure = [](std::string name, std::string script) { return Figure{std::move(name), std::move(script)}; };
  auto conversion = [](hri::ReferenceConversion r) {
    return r == hri::ReferenceConversion::kForce ? std::string("force reference F_d = τ_d/𝒥")
                                                 : std::string("torque reference F_d = τ_d (eq. 15 read literally)");
  };
  const std::string primary = conversion(sc.impedance.reference);
  return {
      figure("fig3a_lqr_minimal",
             PlantScatterScript("fig3a_lqr_minimal", format, "lqr_minimal_plants.csv",
                                "Fig. 3(a): LQR-DMJLS, minimal impedance (K_v = B_v = 0), every perturbed plant",
                                data.lqr.minimal, lqr_note)),
      figure("fig3b_lqr_variable",
             HeatmapScript("fig3b_lqr_variable", format, "lqr_variable_grid.csv",
                           "Fig. 3(b): LQR-DMJLS, variable impedance (" + ref + " reference)", data.lqr.variable,
                           scale, lqr_note)),
      figure("fig3b_lqr_variable_" + other,
             HeatmapScript("fig3b_lqr_variable_" + other, format, "lqr_variable_" + other + "_grid.csv",
                           "LQR-DMJLS, variable impedance (" + other + " reference)", data.lqr.variable_other, scale,
                           lqr_note)),
      figure("fig4a_rr_minimal",
             PlantScatterScript("fig4a_rr_minimal", format, "rr_minimal_plants.csv",
                                "Fig. 4(a): RR-DMJLS, minimal impedance (K_v = B_v = 0), every perturbed plant",
                                data.rr.minimal, rr_note)),
      figure("fig4b_rr_variable",
             HeatmapScript("fig4b_rr_variable", format, "rr_variable_grid.csv",
                           "Fig. 4(b): RR-DMJLS, variable impedance (" + ref + " reference)", data.rr.variable, scale,
                           rr_note)),
      figure("radius_histograms",
             HistogramScript("radius_histograms", format,
                             {{"lqr_minimal_histogram.csv", "LQR-DMJLS, minimal impedance", &data.lqr.minimal},
                              {"lqr_variable_histogram.csv", "LQR-DMJLS, variable impedance", &data.lqr.variable},
                              {"rr_minimal_histogram.csv", "RR-DMJLS, minimal impedance", &data.rr.minimal},
                              {"rr_variable_histogram.csv", "RR-DMJLS, variable impedance", &data.rr.variable}})),
      figure("fig5_interaction",
             InteractionScript("fig5_interaction", format, "interaction.csv",
                               "Fig. 5: interaction test, " + std::string(ControllerName(sc.simulation.controller)) +
                                   ", " + impedance + ", " + primary,
                               so.duration, modes, data.interaction, data.interaction_diagnosis)),
      figure("fig5_interaction_lqr",
             InteractionScript("fig5_interaction_lqr", format, "interaction_lqr.csv",
                               "Interaction test with LQR-DMJLS (for comparison), " + impedance + ", " + primary,
                               so.duration, modes, data.interaction_lqr,
                               hri::DiagnoseInteraction(data.interaction_lqr, sc.sample_time))),
  };
}

std::string PlantRadiiCsv(const hri::RobustnessResult& r) {
  std::ostringstream os;
  os << "plant,per_mode_radius,mss_radius\n";
  const long long points = r.num_points();
  for (int p = 0; p < r.plants; ++p)
    os << p + 1 << "," << Format(r.per_mode_radius[p * points], 17) << "," << Format(r.mss_radius[p * points], 17)
       << "\n";
  return os.str();
}

FigureSet StudyFigures(const hri::ScenarioStudy& study, const std::string& design, FigureFormat format) {
  const hri::RobustnessResult& r = study.result;
  if (!r.radii)
    throw std::invalid_argument("figures: the study has no radii (the verdict path, fractions_only): "
                                "expected a study with radii");
  const std::string what = design + ", " + std::to_string(r.plants) + " perturbed plants, seed " +
                           std::to_string(study.seed);
  FigureSet set;
  if (study.study_case == hri::StudyCase::kMinimal) {
    if (r.per_mode_radius.empty())
      throw std::invalid_argument("figures: the minimal study kept no per-plant radii: expected keep_radii");
    set.data.emplace_back("data/study_plants.csv", PlantRadiiCsv(r));
    set.figures.push_back({"study_plants", PlantScatterScript("study_plants", format, "study_plants.csv",
                                                              what + ", minimal impedance (K_v = B_v = 0)", r, "")});
    return set;
  }
  std::vector<double> radii;
  for (const auto& p : r.grid) {
    radii.push_back(GridRadius(p, false));
    radii.push_back(GridRadius(p, true));
  }
  const RadiusColourScale scale = RadiusScaleFor(radii, hri::DiagnosisOptions{}.marginal_band);
  set.data.emplace_back("data/study_grid.csv", StudyGridCsv(r));
  set.figures.push_back({"study_grid", HeatmapScript("study_grid", format, "study_grid.csv",
                                                     what + ", variable impedance (" + ToString(study.reference) +
                                                         " reference)",
                                                     r, scale, "")});
  return set;
}

namespace {

struct ChildResult {
  int status = -1;     ///< waitpid status
  std::string output;  ///< stdout and stderr
};

// Runs args[0] (looked up on PATH) with the arguments as given, no shell, in
// `dir`, stdin from /dev/null, stdout and stderr captured. Throws
// ResourceFailure when it cannot be started.
ChildResult RunProgram(const std::vector<std::string>& args, const std::string& dir) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw ResourceFailure(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
  if (!dir.empty()) posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    throw ResourceFailure("cannot run " + args[0] + ": " + std::strerror(rc));
  }
  ChildResult result;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n > 0) result.output.append(buffer, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR) break;
  }
  ::close(fds[0]);
  while (::waitpid(pid, &result.status, 0) < 0 && errno == EINTR) {
  }
  return result;
}

bool ExitedZero(int status) { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

}  // namespace

bool GnuplotAvailable() {
  try {
    return ExitedZero(RunProgram({"gnuplot", "--version"}, "").status);
  } catch (const std::runtime_error&) {
    return false;
  }
}

void RunGnuplot(const std::string& dir, const std::string& script) {
  const ChildResult r = RunProgram({"gnuplot", script}, dir);
  if (ExitedZero(r.status)) return;
  // One line: how gnuplot ended and the first line it printed (its error names the script's line).
  const std::string how = WIFEXITED(r.status)   ? "exit status " + std::to_string(WEXITSTATUS(r.status))
                          : WIFSIGNALED(r.status) ? "signal " + std::to_string(WTERMSIG(r.status))
                                                  : "status " + std::to_string(r.status);
  std::string first;
  std::istringstream lines(r.output);
  while (first.empty() && std::getline(lines, first)) first.erase(0, first.find_first_not_of(" \t\r"));
  throw ResourceFailure("gnuplot failed on figures/" + script + " (" + how + (first.empty() ? "" : ": " + first) +
                        "); check the gnuplot installation, or pass --no-figures");
}

}  // namespace mjls::report
