// `mjls reproduce [--scenario FILE] [--out DIR] [--quiet] [--threads T] [--no-figures]`:
// the project's main job. Designs LQR-DMJLS and RR-DMJLS on the nominal SRPAR
// plant, runs the robustness studies of Section 6 (both controllers, minimal
// and variable impedance, both reference conversions, both stability
// criteria), the interaction test of Section 6.1, and writes report.md,
// results.json, scenario.yaml, data/*.csv and figures/*.png into DIR.
//
// Order of work: every input is validated and gnuplot is located before
// anything is computed; all results and figures are produced in memory / a
// temporary directory; only then are the files written, each atomically.

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "commands.h"
#include "mjls/core/stability.h"
#include "report.h"
#include "report_reproduce.h"
#include "scenario_file.h"

namespace mjls::apps {
namespace {

struct ReproduceArgs {
  std::string scenario;
  std::string out = "reproduction";
  bool quiet = false;
  int threads = 0;
  bool no_figures = false;
};

class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), start_(std::chrono::steady_clock::now()) {}
  void operator()(const std::string& what) const {
    if (quiet_) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::cerr << "mjls reproduce [" << Format(s, 3) << " s] " << what << "\n";
  }
  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  bool quiet_;
  std::chrono::steady_clock::time_point start_;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// A temporary directory removed on scope exit.
class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string templ = std::string(base != nullptr && *base ? base : "/tmp") + "/mjls-reproduce-XXXXXX";
    std::vector<char> buffer(templ.begin(), templ.end());
    buffer.push_back('\0');
    if (mkdtemp(buffer.data()) == nullptr) throw std::runtime_error("cannot create a temporary directory");
    path_ = buffer.data();
  }
  ~TempDir() {
    std::error_code ignored;
    if (!path_.empty()) std::filesystem::remove_all(path_, ignored);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

void WriteLocal(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

// Per-plant radii of the minimal case (one grid point): plant,per_mode,mss.
std::string PlantRadiiCsv(const hri::RobustnessResult& r) {
  std::ostringstream os;
  os << "plant,per_mode_radius,mss_radius\n";
  const long long points = r.num_points();
  for (int p = 0; p < r.plants; ++p)
    os << p + 1 << "," << Format(r.per_mode_radius[p * points], 17) << "," << Format(r.mss_radius[p * points], 17)
       << "\n";
  return os.str();
}

// Dots mark grid points where every plant is stable, with the study's tolerance.
std::string HeatmapScript(const std::string& csv, const std::string& png, const std::string& title,
                          double tolerance) {
  std::ostringstream g;
  g.precision(17);
  g << "set terminal pngcairo size 1200,480 font ',10'\n"
    << "set output '" << png << "'\n"
    << "set datafile separator ','\n"
    << "set multiplot layout 1,2 title '" << title << "'\n"
    << "set xlabel 'K_v [N m/rad]'\nset ylabel 'B_v [N m s/rad]'\n"
    << "set cblabel 'worst radius over plants'\n"
    << "set palette defined (0 'dark-green', 0.5 'yellow', 1 'red')\n"
    << "set key off\nset autoscale fix\n"
    << "set title 'per-mode max_i r_{/Symbol s}(A_i) (paper eq. 19); dots: stable for every plant'\n"
    << "plot '" << csv << "' skip 1 using 1:2:3 with image, '' skip 1 using 1:(($3 <= 1 + " << tolerance << ") ? $2 : 1/0) with points pt 7 ps 0.4 lc 'black'\n"
    << "set title 'mean-square r_{/Symbol s}(T); dots: stable for every plant'\n"
    << "plot '" << csv << "' skip 1 using 1:2:4 with image, '' skip 1 using 1:(($4 < 1 - " << tolerance << ") ? $2 : 1/0) with points pt 7 ps 0.4 lc 'black'\n"
    << "unset multiplot\n";
  return g.str();
}

std::string PlantScatterScript(const std::string& csv, const std::string& png, const std::string& title) {
  std::ostringstream g;
  g << "set terminal pngcairo size 900,420 font ',10'\n"
    << "set output '" << png << "'\n"
    << "set datafile separator ','\n"
    << "set title '" << title << "'\n"
    << "set xlabel 'perturbed plant'\nset ylabel 'spectral radius'\n"
    << "set key bottom right\n"
    << "plot '" << csv << "' skip 1 using 1:2 with points pt 7 ps 0.4 title 'per-mode max_i r(A_i)', "
    << "'' skip 1 using 1:3 with points pt 7 ps 0.4 title 'mean-square r(T)', 1 with lines dt 2 lc 'black' title '1'\n";
  return g.str();
}

std::string HistogramScript(const std::vector<std::pair<std::string, std::string>>& panels, const std::string& png) {
  std::ostringstream g;
  g << "set terminal pngcairo size 1200,800 font ',10'\n"
    << "set output '" << png << "'\n"
    << "set datafile separator ','\n"
    << "set style fill transparent solid 0.5\n"
    << "set multiplot layout 2,2 title 'Distribution of spectral radii over all tests (plants x grid points)'\n"
    << "set xlabel 'spectral radius'\nset ylabel 'tests'\nset logscale y\nset yrange [0.8:*]\n";
  for (const auto& [csv, title] : panels) {
    g << "set title '" << title << "'\n"
      << "set arrow 1 from 1, graph 0 to 1, graph 1 nohead dt 2\n"
      << "plot '" << csv << "' skip 1 using (($1+$2)/2):($3 > 0 ? $3 : 1/0):($2-$1) with boxes title 'per-mode', "
      << "'' skip 1 using (($1+$2)/2):($4 > 0 ? $4 : 1/0):($2-$1) with boxes title 'mean-square'\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

std::string InteractionScript(const std::string& csv, const std::string& png, const std::string& title) {
  std::ostringstream g;
  g << "set terminal pngcairo size 1000,900 font ',10'\n"
    << "set output '" << png << "'\n"
    << "set datafile separator ','\n"
    << "set multiplot layout 4,1 title '" << title << "'\n"
    << "set key top right\nset xlabel ''\n"
    << "set ylabel 'torque [N m]'\n"
    << "plot '" << csv << "' skip 1 using 1:4 with lines lc 'red' title 'tau_d (impedance law)', '' skip 1 using 1:3 with lines lc 'blue' title 'tau_{plat}'\n"
    << "set ylabel 'phi_l [rad]'\n"
    << "plot '" << csv << "' skip 1 using 1:7 with lines lc 'red' title 'phi_d', '' skip 1 using 1:6 with lines lc 'blue' title 'phi_l'\n"
    << "set ylabel 'omega_l [rad/s]'\n"
    << "plot '" << csv << "' skip 1 using 1:9 with lines lc 'red' title 'omega_d', '' skip 1 using 1:8 with lines lc 'blue' title 'omega_l'\n"
    << "set ylabel 'mode'\nset xlabel 't [s]'\nset yrange [0.5:*]\nset ytics 1\n"
    << "plot '" << csv << "' skip 1 using 1:2 with steps lc 'blue' title 'theta (1 active, 2 passive)'\n"
    << "unset multiplot\n";
  return g.str();
}

void RunReproduce(const ReproduceArgs& args) {
  if (args.threads < 0) throw BadInput("--threads: expected an integer >= 1 (or 0: hardware concurrency)");
  if (args.out.empty()) throw BadInput("--out: expected a directory");
  if (std::filesystem::exists(args.out) && !std::filesystem::is_directory(args.out))
    throw BadInput("--out: " + args.out + " exists and is not a directory");
  const hri::Scenario sc = LoadScenario(args.scenario);
  const YAML::Node paper = YAML::Load(PaperResultsText());
  const bool figures = !args.no_figures;
  if (figures && !GnuplotAvailable())
    throw BadInput(
        "gnuplot was not found on PATH (install gnuplot-nox), or pass --no-figures to write the report and data "
        "without figures; nothing was written");
  const int threads = args.threads > 0 ? args.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Progress progress(args.quiet);

  ReproduceData data;
  data.scenario = &sc;
  data.scenario_name = args.scenario.empty() ? "scenarios/srpar_paper.yaml (embedded default)" : args.scenario;
  data.threads = threads;

  progress("designing LQR-DMJLS and RR-DMJLS on the nominal plant (N = " + std::to_string(sc.lqr.horizon) + ")");
  data.design = DesignOrFail(sc, true);
  {
    const core::JumpLinearSystem nominal = hri::NominalSystem(sc, false);
    data.uncontrollable = core::FindUncontrollableModes(nominal);
    for (const auto* K : {&data.design.lqr.K, &data.design.rr.K}) {
      const auto A = core::ClosedLoop(nominal, *K);
      data.nominal_radius.push_back(core::ModeSpectralRadii(A));
      data.nominal_mss_radius.push_back(core::MeanSquareRadius(nominal.chain(), A));
    }
  }

  const hri::ReferenceConversion primary = sc.impedance.reference;
  const hri::ReferenceConversion other =
      primary == hri::ReferenceConversion::kForce ? hri::ReferenceConversion::kTorque : hri::ReferenceConversion::kForce;
  for (int c = 0; c < 2; ++c) {
    const bool rr = c == 1;
    const char* name = rr ? "RR-DMJLS" : "LQR-DMJLS";
    hri::RobustnessProblem problem{sc.robot, sc.human_modes, sc.transition, sc.sample_time,
                                    rr ? data.design.rr.K : data.design.lqr.K};
    const hri::RobustnessOptions variable = hri::StudyOptions(sc, primary, threads);
    ControllerStudies& st = rr ? data.rr : data.lqr;
    progress(std::string(name) + ": minimal impedance, " + std::to_string(variable.plants) + " plants");
    st.minimal = hri::RunRobustnessStudy(problem, hri::RobustnessOptions::MinimalImpedance(variable));
    progress(std::string(name) + ": variable impedance (" + ToString(primary) + " reference), " +
             std::to_string(variable.plants) + " plants x " + std::to_string(variable.grid_K * variable.grid_B) +
             " grid points");
    st.variable = hri::RunRobustnessStudy(problem, variable);
    hri::RobustnessOptions alt = variable;
    alt.reference = other;
    alt.keep_radii = false;
    progress(std::string(name) + ": variable impedance (" + ToString(other) + " reference)");
    st.variable_other = hri::RunRobustnessStudy(problem, alt);
  }

  progress("interaction test (Section 6.1)");
  {
    const auto& K = sc.simulation.controller == core::DesignMethod::kRobust ? data.design.rr.K : data.design.lqr.K;
    data.interaction = hri::SimulateInteraction(sc.robot, sc.human_modes, sc.transition, sc.sample_time, K,
                                                 sc.simulation.options);
    hri::InteractionOptions alt = sc.simulation.options;
    alt.impedance.reference = other;
    data.interaction_other =
        hri::SimulateInteraction(sc.robot, sc.human_modes, sc.transition, sc.sample_time, K, alt);
    data.interaction_lqr = hri::SimulateInteraction(sc.robot, sc.human_modes, sc.transition, sc.sample_time,
                                                     data.design.lqr.K, sc.simulation.options);
    data.interaction_lqr_other =
        hri::SimulateInteraction(sc.robot, sc.human_modes, sc.transition, sc.sample_time, data.design.lqr.K, alt);
  }

  // Data files (also the figures' inputs).
  std::vector<std::pair<std::string, std::string>> files;  // relative path, content
  files.emplace_back("data/lqr_minimal_plants.csv", PlantRadiiCsv(data.lqr.minimal));
  files.emplace_back("data/rr_minimal_plants.csv", PlantRadiiCsv(data.rr.minimal));
  files.emplace_back("data/lqr_variable_grid.csv", StudyGridCsv(data.lqr.variable));
  files.emplace_back("data/rr_variable_grid.csv", StudyGridCsv(data.rr.variable));
  const std::string other_name = ToString(other);
  files.emplace_back("data/lqr_variable_" + other_name + "_grid.csv", StudyGridCsv(data.lqr.variable_other));
  files.emplace_back("data/rr_variable_" + other_name + "_grid.csv", StudyGridCsv(data.rr.variable_other));
  files.emplace_back("data/lqr_variable_histogram.csv", RadiusHistogramCsv(data.lqr.variable, 60));
  files.emplace_back("data/rr_variable_histogram.csv", RadiusHistogramCsv(data.rr.variable, 60));
  files.emplace_back("data/lqr_minimal_histogram.csv", RadiusHistogramCsv(data.lqr.minimal, 60));
  files.emplace_back("data/rr_minimal_histogram.csv", RadiusHistogramCsv(data.rr.minimal, 60));
  files.emplace_back("data/interaction.csv", InteractionCsv(data.interaction));
  files.emplace_back("data/interaction_lqr.csv", InteractionCsv(data.interaction_lqr));

  std::vector<std::pair<std::string, std::string>> pngs;  // relative path, bytes
  if (figures) {
    progress("figures (gnuplot)");
    TempDir tmp;
    for (const auto& [path, content] : files) {
      const std::string flat = path.substr(path.find('/') + 1);
      WriteLocal(tmp.path() + "/" + flat, content);
    }
    const std::string ref = ToString(primary);
    struct Plot {
      std::string png, script;
    };
    const std::vector<Plot> plots = {
        {"fig3a_lqr_minimal.png", PlantScatterScript("lqr_minimal_plants.csv", "fig3a_lqr_minimal.png",
                                                     "Fig. 3(a): LQR-DMJLS, minimal impedance (K_v = B_v = 0)")},
        {"fig3b_lqr_variable.png", HeatmapScript("lqr_variable_grid.csv", "fig3b_lqr_variable.png",
                                                 "Fig. 3(b): LQR-DMJLS, variable impedance, worst over plants (" + ref + " reference)",
                                                 sc.robustness.tolerance)},
        {"fig3b_lqr_variable_" + other_name + ".png",
         HeatmapScript("lqr_variable_" + other_name + "_grid.csv", "fig3b_lqr_variable_" + other_name + ".png",
                       "LQR-DMJLS, variable impedance, worst over plants (" + other_name + " reference)",
                       sc.robustness.tolerance)},
        {"fig4a_rr_minimal.png", PlantScatterScript("rr_minimal_plants.csv", "fig4a_rr_minimal.png",
                                                    "Fig. 4(a): RR-DMJLS, minimal impedance (K_v = B_v = 0)")},
        {"fig4b_rr_variable.png", HeatmapScript("rr_variable_grid.csv", "fig4b_rr_variable.png",
                                                "Fig. 4(b): RR-DMJLS, variable impedance, worst over plants (" + ref + " reference)",
                                                 sc.robustness.tolerance)},
        {"radius_histograms.png",
         HistogramScript({{"lqr_minimal_histogram.csv", "LQR-DMJLS, minimal impedance"},
                          {"lqr_variable_histogram.csv", "LQR-DMJLS, variable impedance"},
                          {"rr_minimal_histogram.csv", "RR-DMJLS, minimal impedance"},
                          {"rr_variable_histogram.csv", "RR-DMJLS, variable impedance"}},
                         "radius_histograms.png")},
        {"fig5_interaction.png",
         InteractionScript("interaction.csv", "fig5_interaction.png",
                           "Fig. 5: interaction test, " + std::string(ToString(sc.simulation.controller)) +
                               "-DMJLS, K_v = " + Format(sc.simulation.options.impedance.K_v) +
                               ", B_v = " + Format(sc.simulation.options.impedance.B_v))},
        {"fig5_interaction_lqr.png",
         InteractionScript("interaction_lqr.csv", "fig5_interaction_lqr.png",
                           "Interaction test with LQR-DMJLS (for comparison), K_v = " +
                               Format(sc.simulation.options.impedance.K_v) +
                               ", B_v = " + Format(sc.simulation.options.impedance.B_v))},
    };
    for (const auto& p : plots) {
      const std::string script = p.png.substr(0, p.png.size() - 4) + ".gp";
      WriteLocal(tmp.path() + "/" + script, p.script);
      RunGnuplot(tmp.path(), script);
      pngs.emplace_back("figures/" + p.png, ReadFile(tmp.path() + "/" + p.png));
      files.emplace_back("figures/" + script, p.script);
    }
    data.figures_written = true;
  }

  data.seconds = progress.Elapsed();
  const std::string report = ReproduceReportMarkdown(data, paper, [&] {
    std::vector<std::string> names;
    for (const auto& p : pngs) names.push_back(p.first);
    return names;
  }());
  const nlohmann::json results = ReproduceResultsJson(data);

  progress("writing " + args.out + "/");
  const std::string dir = args.out + "/";
  for (const auto& [path, content] : files) WriteFileAtomically(dir + path, content);
  for (const auto& [path, bytes] : pngs) WriteFileAtomically(dir + path, bytes);
  WriteFileAtomically(dir + "scenario.yaml", EmitScenario(sc));
  WriteFileAtomically(dir + "results.json", DumpJson(results));
  WriteFileAtomically(dir + "report.md", report);
  progress("done");
  if (!args.quiet) {
    std::cout << "mjls reproduce: wrote " << args.out << "/report.md, results.json, scenario.yaml"
              << (figures ? ", figures/*.png" : " (figures skipped: --no-figures)") << " in "
              << Format(progress.Elapsed(), 3) << " s\n";
    std::cout << "  LQR-DMJLS stable (per-mode / MSS): minimal " << Format(100 * data.lqr.minimal.per_mode_stable_fraction, 5)
              << " % / " << Format(100 * data.lqr.minimal.mss_stable_fraction, 5) << " %, variable "
              << Format(100 * data.lqr.variable.per_mode_stable_fraction, 5) << " % / "
              << Format(100 * data.lqr.variable.mss_stable_fraction, 5) << " %\n";
    std::cout << "  RR-DMJLS  stable (per-mode / MSS): minimal " << Format(100 * data.rr.minimal.per_mode_stable_fraction, 5)
              << " % / " << Format(100 * data.rr.minimal.mss_stable_fraction, 5) << " %, variable "
              << Format(100 * data.rr.variable.per_mode_stable_fraction, 5) << " % / "
              << Format(100 * data.rr.variable.mss_stable_fraction, 5) << " %\n";
    std::cout << "  interaction: K_r = " << Format(data.interaction.K_r, 5) << ", B_r = " << Format(data.interaction.B_r, 5)
              << "\n";
  }
}

}  // namespace

void RegisterReproduceCommand(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce", "Reproduce the paper end to end: gains, robustness studies, interaction test, report and figures");
  cmd->add_option("--scenario", args->scenario, "Scenario file (default: embedded scenarios/srpar_paper.yaml)");
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr, no summary on stdout");
  cmd->add_option("--threads", args->threads, "Worker threads (default: hardware concurrency)");
  cmd->add_flag("--no-figures", args->no_figures, "Skip the gnuplot figures (data files are still written)");
  cmd->callback([args] { RunReproduce(*args); });
}

}  // namespace mjls::apps
