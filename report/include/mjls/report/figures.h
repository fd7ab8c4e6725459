#pragma once

// The figures of `mjls reproduce`: gnuplot scripts that run as shipped from
// OUT/figures (`cd OUT/figures && gnuplot fig3b_lqr_variable.gp`), reading the
// data from ../data/*.csv and writing the figure beside themselves, and the one
// way mjls runs gnuplot (no shell: an argument vector, posix_spawn).

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mjls/report/reproduce.h"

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

/// True if `gnuplot --version` runs (gnuplot looked up on PATH).
bool GnuplotAvailable();
/// Runs `gnuplot script` with working directory `dir`, without a shell (the
/// arguments are passed as they are: no quoting, no expansion) and with stdin
/// from /dev/null. Throws ResourceFailure (exit 3, one line: the script, how
/// gnuplot ended and its first line of output) when it cannot be started or
/// exits non-zero.
void RunGnuplot(const std::string& dir, const std::string& script);

}  // namespace mjls::report
