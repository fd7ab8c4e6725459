#include "figures.h"

#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_support.h"
#include "mjls/hri/diagnosis.h"
#include "report.h"

extern char** environ;

namespace mjls::apps {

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

// Colour-blind-safe colours: Okabe & Ito (2008) for lines and points,
// ColorBrewer RdBu (diverging, reversed: blue stable, red unstable) for radii,
// viridis (sequential) for fractions.
constexpr const char* kBlue = "#0072b2";
constexpr const char* kVermillion = "#d55e00";
constexpr const char* kGreen = "#009e73";
// ColorBrewer RdBu (5 classes: #2166ac #67a9cf #f7f7f7 #ef8a62 #b2182b) at t = -1 .. 1.
constexpr const char* kDiverging =
    "set palette functions ch(t(gray), 0.129, 0.404, 0.969, 0.937, 0.698), "
    "ch(t(gray), 0.400, 0.663, 0.969, 0.541, 0.094), ch(t(gray), 0.675, 0.812, 0.969, 0.384, 0.169)\n";
constexpr const char* kSequential =
    "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')\n";

// A gnuplot double-quoted string: backslash, quote and newline escaped.
std::string Quote(const std::string& text) {
  std::string q = "\"";
  for (char c : text) q += c == '\n' ? std::string("\\n") : c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

// The opening lines of every script: terminal, output beside the script, UTF-8
// text, CSV input, and the two helpers the scripts use.
std::string Preamble(const std::string& name, FigureFormat format, int width, int height) {
  std::ostringstream g;
  g << "# " << name << "." << ToString(format) << " — run from this folder: gnuplot " << name
    << ".gp (reads ../data/*.csv)\n";
  switch (format) {
    case FigureFormat::kPng:
      g << "set terminal pngcairo size " << width << "," << height << " enhanced font 'DejaVu Sans,10'\n";
      break;
    case FigureFormat::kSvg:
      g << "set terminal svg size " << width << "," << height
        << " dynamic enhanced font 'DejaVu Sans,10' background rgb 'white'\n";
      break;
    case FigureFormat::kPdf:  // the same layout at 185 px per inch: 1200 px = 6.5 in, a paper's text width
      g << "set terminal pdfcairo size " << Format(width / 185.0, 3) << "in," << Format(height / 185.0, 3)
        << "in enhanced font 'DejaVu Sans,7'\n";
      break;
  }
  g << "set output " << Quote(name + "." + ToString(format)) << "\n"
    << "set encoding utf8\nset datafile separator ','\n"
    << "max(a, b) = a > b ? a : b\nmin(a, b) = a < b ? a : b\n"
    << "finite(x) = abs(x) < 1e300 ? x : NaN  # inf and nan are not plotted\n";
  return g.str();
}

// A y (or x) range [lo, hi] that includes 1 and is at least 0.002 wide, so that
// nearly equal radii do not give an axis of repeated tick labels.
std::string RangeAroundOne(const std::string& axis) {
  return "lo = min(lo, 1); hi = max(hi, 1)\n"
         "if (hi - lo < 0.002) { mid = (hi + lo) / 2; lo = mid - 0.001; hi = mid + 0.001 }\n"
         "pad = 0.05 * (hi - lo)\n"
         "set " + axis + "range [lo - pad : hi + pad]\n";
}

// The r = 1 reference: a dashed black line drawn above the data (marginal
// data sit exactly on it), with a key entry.
constexpr const char* kOneKey = "NaN with lines dt 2 lw 2 lc 'black' title 'r = 1'";

// Fig. 3(b)/4(b): 2 × 2 panels over the K_v × B_v grid. Top: the worst radii
// over the plants, per-mode and mean-square, on one diverging colour scale
// centred on r = 1 (white) with the r = 1 contour; bottom: the stable fraction
// of plants per grid point under each criterion.
std::string HeatmapScript(const std::string& name, FigureFormat format, const std::string& csv,
                          const std::string& title, int grid_K, int grid_B) {
  std::ostringstream g;
  g << Preamble(name, format, 1200, 900) << "# The grid as a whitespace-separated table (what the contours are written as).\n"
    << "set table $grid\nplot " << Quote("../data/" + csv) << " skip 1 using 1:2:3:4:5:6 with table\nunset table\n"
    << "set datafile separator whitespace\n"
    << "# One colour scale for both radius panels: [L, H] spans both and 1, at least 1 ± 0.001;\n"
    << "# the diverging palette is centred on r = 1 (white) with the same colour per distance on both sides.\n"
    << "stats $grid using (finite($3)) nooutput name 'PM'\n"
    << "stats $grid using (finite($4)) nooutput name 'MS'\n"
    << "L = min(min(PM_min, MS_min), 0.999); H = max(max(PM_max, MS_max), 1.001)\n"
    << "d = max(1 - L, H - 1)\n"
    << "t(gray) = (L + gray * (H - L) - 1) / d  # -1 .. 1, 0 at r = 1\n"
    << "lerp(a, b, u) = a + (b - a) * u\n"
    << "ch(t, c0, c1, c2, c3, c4) = t < -0.5 ? lerp(c0, c1, 2 * (t + 1)) : t < 0 ? lerp(c1, c2, 2 * (t + 0.5)) : "
       "t < 0.5 ? lerp(c2, c3, 2 * t) : lerp(c3, c4, 2 * (t - 0.5))\n"
    << "# The r = 1 contours (the grid interpolated by thin-plate splines through the points).\n"
    << "set dgrid3d " << grid_B << "," << grid_K << " splines\n"
    << "set contour base\nset cntrparam levels discrete 1\nunset surface\n"
    << "set table $pm_one\nsplot $grid using 1:2:3\nunset table\n"
    << "set table $ms_one\nsplot $grid using 1:2:4\nunset table\n"
    << "unset dgrid3d\nunset contour\nset surface\n"
    << "set multiplot layout 2,2 margins 0.07,0.87,0.07,0.87 spacing 0.1,0.11 title "
    << Quote(title + "\nworst radius over the plants (white: r = 1; black line: r = 1 contour) and stable plants") << "\n"
    << "set xlabel 'K_v [N m/rad]'\nset ylabel 'B_v [N m s/rad]'\nset key off\nset autoscale fix\n"
    << kDiverging << "set cbrange [L:H]\n"
    << "set title 'per-mode: max_i r_σ(A_i) (paper eq. 19)'\nunset colorbox\n"
    << "plot $grid using 1:2:3 with image, $pm_one using 1:2 with lines lw 2 lc 'black'\n"
    << "set title 'mean-square: r_σ(T) (Costa et al. 2005)'\nset colorbox\nset cblabel 'worst spectral radius'\n"
    << "plot $grid using 1:2:4 with image, $ms_one using 1:2 with lines lw 2 lc 'black'\n"
    << kSequential << "set cbrange [0:100]\nset cbtics 0, 25, 100\n"
    << "set title 'plants per-mode stable'\nunset colorbox\n"
    << "plot $grid using 1:2:(100 * $5) with image\n"
    << "set title 'plants mean-square stable'\nset colorbox\nset cblabel 'stable plants [%]'\n"
    << "plot $grid using 1:2:(100 * $6) with image\n"
    << "unset multiplot\n";
  return g.str();
}

// Fig. 3(a)/4(a): the radii of every perturbed plant at K_v = B_v = 0.
std::string PlantScatterScript(const std::string& name, FigureFormat format, const std::string& csv,
                               const std::string& title) {
  std::ostringstream g;
  g << Preamble(name, format, 900, 480) << "data = " << Quote("../data/" + csv) << "\n"
    << "stats data skip 1 using (finite($2)) nooutput name 'PM'\n"
    << "stats data skip 1 using (finite($3)) nooutput name 'MS'\n"
    << "lo = min(PM_min, MS_min); hi = max(PM_max, MS_max)\n"
    << RangeAroundOne("y") << "set xrange [0 : PM_records + 1]\n"
    << "set title " << Quote(title) << "\n"
    << "set xlabel 'perturbed plant'\nset ylabel 'spectral radius'\n"
    << "set key outside top center horizontal\n"
    << "set arrow from graph 0, first 1 to graph 1, first 1 nohead front dt 2 lw 2 lc 'black'\n"
    << "plot data skip 1 using 1:(finite($2)) with points pt 7 ps 0.5 lc rgb '" << kBlue
    << "' title 'per-mode max_i r_σ(A_i)', '' skip 1 using 1:(finite($3)) with points pt 6 ps 0.5 lc rgb '"
    << kVermillion << "' title 'mean-square r_σ(T)', " << kOneKey << "\n";
  return g.str();
}

// The distribution of the radii of all tests, one panel per study.
std::string HistogramScript(const std::string& name, FigureFormat format,
                            const std::vector<std::pair<std::string, std::string>>& panels) {
  std::ostringstream g;
  g << Preamble(name, format, 1200, 860);
  // The ranges first: stats honours the axis ranges set later.
  for (std::size_t k = 0; k < panels.size(); ++k)
    g << "stats " << Quote("../data/" + panels[k].first) << " skip 1 using 1:2 nooutput name 'H" << k << "'\n";
  g << "set style fill transparent solid 0.5 noborder\n"
    << "set multiplot layout 2,2 margins 0.07,0.97,0.1,0.9 spacing 0.08,0.16 title "
    << Quote("Distribution of spectral radii over all tests (plants × grid points)") << "\n"
    << "set xlabel 'spectral radius'\nset ylabel 'tests'\nset logscale y\nset yrange [0.8:*]\n"
    << "set key outside below horizontal\n"
    << "set arrow 1 from first 1, graph 0 to first 1, graph 1 nohead front dt 2 lw 2 lc 'black'\n";
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const auto& [csv, title] = panels[k];
    g << "data = " << Quote("../data/" + csv) << "\n"
      << "lo = H" << k << "_min_x; hi = H" << k << "_max_y\n"
      << RangeAroundOne("x") << "set title " << Quote(title) << "\n"
      << "plot data skip 1 using (($1 + $2) / 2):($3 > 0 ? $3 : 1/0):($2 - $1) with boxes lc rgb '" << kBlue
      << "' title 'per-mode', '' skip 1 using (($1 + $2) / 2):($4 > 0 ? $4 : 1/0):($2 - $1) with boxes lc rgb '"
      << kVermillion << "' title 'mean-square', " << kOneKey << "\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

// Fig. 5: the interaction test, four panels on one time axis [0, duration]. A
// run that diverged stops early: it is marked, and the y axes are clipped to
// twice the range of the bounded inputs (τ_h, φ_d, ω_d).
std::string InteractionScript(const std::string& name, FigureFormat format, const std::string& csv,
                              const std::string& title, double duration, int modes,
                              const hri::InteractionDiagnosis& run) {
  std::ostringstream g;
  std::string heading = title;
  if (run.diverged)
    heading += "\nthe run diverged at t = " + Format(run.diverged_after, 4) +
               " s (closed loop unstable); y axes clipped to twice the range of τ_h, φ_d, ω_d";
  g << Preamble(name, format, 1100, 960) << "data = " << Quote("../data/" + csv) << "\n";
  // The clipping ranges first: stats honours the axis ranges set later.
  if (run.diverged)
    for (int c : {5, 7, 9})
      g << "stats data skip 1 using " << c << " nooutput name 'C" << c << "'\n"
        << "a" << c << " = 2 * max(abs(C" << c << "_min), abs(C" << c << "_max)); a" << c << " = a" << c
        << " > 0 ? a" << c << " : 1\n";
  g << "set multiplot layout 4,1 margins 0.09,0.78,0.07,0.9 spacing 0,0.025 title " << Quote(heading) << "\n"
    << "set xrange [0:" << Format(duration, 10) << "]\nset format x ''\nunset xlabel\n"
    << "set key outside right top vertical\nset grid xtics ytics lc rgb '#dddddd'\n";
  if (run.diverged)
    g << "set arrow 1 from first " << Format(run.diverged_after, 10) << ", graph 0 to first "
      << Format(run.diverged_after, 10) << ", graph 1 nohead front dt 3 lw 1.5 lc 'black'\n";
  // Clip a panel to twice the largest magnitude of column `c` (a bounded input).
  auto clip = [&](int c) {
    if (run.diverged) g << "set yrange [-a" << c << ":a" << c << "]\n";
  };
  auto line = [](int c, const char* colour, const std::string& label) {
    return "skip 1 using 1:" + std::to_string(c) + " with lines lw 1.5 lc rgb '" + colour + "' title " + Quote(label);
  };
  g << "set ylabel 'torque [N m]'\n";
  clip(5);
  g << "plot data " << line(4, kVermillion, "τ_d (impedance law)") << ", '' " << line(3, kBlue, "τ_{plat} (platform)")
    << ", '' " << line(5, kGreen, "τ_h (human)") << "\n"
    << "set ylabel 'angle [rad]'\n";
  clip(7);
  g << "plot data " << line(7, kVermillion, "φ_d (reference)") << ", '' " << line(6, kBlue, "φ_l (link)")
    << "\nset ylabel 'velocity [rad/s]'\n";
  clip(9);
  g << "plot data " << line(9, kVermillion, "ω_d (reference)") << ", '' " << line(8, kBlue, "ω_l (link)")
    << "\nset format x '%g'\nset xlabel 't [s]'\nset ylabel 'mode θ'\nset yrange [0.5:" << modes << ".5]\n"
    << "set ytics 1\nplot data skip 1 using 1:2 with steps lw 1.5 lc rgb '" << kBlue
    << "' title 'θ (1 active, 2 passive)'\nunset multiplot\n";
  return g.str();
}

}  // namespace

std::vector<Figure> ReproduceFigures(const ReproduceData& data, FigureFormat format) {
  const hri::Scenario& sc = *data.scenario;
  const std::string ref = ToString(sc.impedance.reference);
  const std::string other = ToString(OtherReference(sc.impedance.reference));
  const int nK = sc.robustness.grid[0], nB = sc.robustness.grid[1];
  const auto& so = sc.simulation.options;
  const std::string impedance = "K_v = " + Format(so.impedance.K_v) + ", B_v = " + Format(so.impedance.B_v);
  const int modes = static_cast<int>(sc.human_modes.size());
  auto figure = [](std::string name, std::string script) { return Figure{std::move(name), std::move(script)}; };
  return {
      figure("fig3a_lqr_minimal",
             PlantScatterScript("fig3a_lqr_minimal", format, "lqr_minimal_plants.csv",
                                "Fig. 3(a): LQR-DMJLS, minimal impedance (K_v = B_v = 0), every perturbed plant")),
      figure("fig3b_lqr_variable",
             HeatmapScript("fig3b_lqr_variable", format, "lqr_variable_grid.csv",
                           "Fig. 3(b): LQR-DMJLS, variable impedance (" + ref + " reference)", nK, nB)),
      figure("fig3b_lqr_variable_" + other,
             HeatmapScript("fig3b_lqr_variable_" + other, format, "lqr_variable_" + other + "_grid.csv",
                           "LQR-DMJLS, variable impedance (" + other + " reference)", nK, nB)),
      figure("fig4a_rr_minimal",
             PlantScatterScript("fig4a_rr_minimal", format, "rr_minimal_plants.csv",
                                "Fig. 4(a): RR-DMJLS, minimal impedance (K_v = B_v = 0), every perturbed plant")),
      figure("fig4b_rr_variable",
             HeatmapScript("fig4b_rr_variable", format, "rr_variable_grid.csv",
                           "Fig. 4(b): RR-DMJLS, variable impedance (" + ref + " reference)", nK, nB)),
      figure("radius_histograms", HistogramScript("radius_histograms", format,
                                                  {{"lqr_minimal_histogram.csv", "LQR-DMJLS, minimal impedance"},
                                                   {"lqr_variable_histogram.csv", "LQR-DMJLS, variable impedance"},
                                                   {"rr_minimal_histogram.csv", "RR-DMJLS, minimal impedance"},
                                                   {"rr_variable_histogram.csv", "RR-DMJLS, variable impedance"}})),
      figure("fig5_interaction",
             InteractionScript("fig5_interaction", format, "interaction.csv",
                               "Fig. 5: interaction test, " + std::string(ToString(sc.simulation.controller)) +
                                   "-DMJLS, " + impedance,
                               so.duration, modes, data.interaction_diagnosis)),
      figure("fig5_interaction_lqr",
             InteractionScript("fig5_interaction_lqr", format, "interaction_lqr.csv",
                               "Interaction test with LQR-DMJLS (for comparison), " + impedance, so.duration, modes,
                               hri::DiagnoseInteraction(data.interaction_lqr, sc.sample_time))),
  };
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

}  // namespace mjls::apps
