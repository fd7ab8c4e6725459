#pragma once

// The figures of `mjls reproduce`: gnuplot scripts that run as shipped from
// OUT/figures (`cd OUT/figures && gnuplot fig3b_lqr_variable.gp`), reading the
// data from ../data/*.csv and writing the figure beside themselves, and the one
// way mjls runs gnuplot (no shell: an argument vector, posix_spawn).

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mjls/hri/study.h"
#include "mjls/report/reproduce.h"
#include "mjls/tuning/tune.h"

namespace mjls::report {

/// A resource or helper program that failed (gnuplot exiting non-zero on a figure script): not
/// a bug of mjls and not bad input; the CLI exits 3 and prints "mjls: resource failure: <message>".
class ResourceFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The file format of the figures: png (pngcairo), svg or pdf (pdfcairo; vector, for papers).
enum class FigureFormat { kPng, kSvg, kPdf };
const char* ToString(FigureFormat format);  // "png", "svg", "pdf" (also the file extension)
bool FromString(const std::string& name, FigureFormat* format);

/// One figure: its file name without extension and its gnuplot script.
struct Figure {
  std::string name;
  std::string script;
};

/// Figs. 3-5 of the paper, the other reference conversion and the radius
/// histograms, for the data files of `data` (named as reproduce writes them
/// under data/).
std::vector<Figure> ReproduceFigures(const ReproduceData& data, FigureFormat format);

struct RadiusColourScale;
/// The one colour scale of the report's heatmaps (figure_style.h): its limit is the largest
/// signed log over every radius they draw, so the same r has the same colour in each.
RadiusColourScale ReportRadiusScale(const ReproduceData& data, double band);

/// Figures with the data files their scripts read (relative paths data/*.csv; the scripts run
/// from figures/ and read ../data), as `mjls analyze --figures DIR` and `mjls tune --figures
/// DIR` write them.
struct FigureSet {
  std::vector<std::pair<std::string, std::string>> data;  ///< relative path, content
  std::vector<Figure> figures;
};

/// Per-plant radii of a minimal-impedance study (one grid point, per-test radii kept):
/// plant,per_mode_radius,mss_radius (mss on the |λ|² scale), 17 digits.
std::string PlantRadiiCsv(const hri::RobustnessResult& result);

/// The figure of one study (`design` names it in the title): the variable case as the heatmap
/// of Fig. 3(b) (worst radii on a diverging scale of this study's radii, stable plants per grid
/// point) from data/study_grid.csv, the minimal case as the per-plant radii of Fig. 3(a) from
/// data/study_plants.csv. Throws std::invalid_argument for a study without radii (the verdict
/// path) or a minimal study without its per-test radii (keep_radii).
FigureSet StudyFigures(const hri::ScenarioStudy& study, const std::string& design, FigureFormat format);

/// The figures of a tuning run: the objective of every evaluation and the best feasible value so
/// far against the evaluation number (infeasible designs marked), and each parameter's value per
/// evaluation within its bounds with the chosen (best) value marked, from data/tune_history.csv.
FigureSet TuneFigures(const tuning::TuningProblem& problem, const std::vector<tuning::HistoryEntry>& history,
                      const tuning::TuneResult& result, FigureFormat format);

/// True if `gnuplot --version` runs (gnuplot looked up on PATH).
bool GnuplotAvailable();
/// Runs `gnuplot script` with working directory `dir`, without a shell (the
/// arguments are passed as they are: no quoting, no expansion) and with stdin
/// from /dev/null. Throws ResourceFailure (exit 3, one line: the script, how
/// gnuplot ended and its first line of output) when it cannot be started or
/// exits non-zero.
void RunGnuplot(const std::string& dir, const std::string& script);

}  // namespace mjls::report
