#pragma once

// Figures as a command writes them (reproduce, analyze --figures, tune --figures): the
// scripts of mjls::report (figures.h) run by gnuplot in a temporary copy of the output's
// layout (data/*.csv, figures/*.gp run from figures/, as shipped), the results then staged
// with the other files of the output directory.

#include <string>
#include <utility>
#include <vector>

#include "mjls/report/figures.h"

namespace mjls::apps {

/// BadInput naming the way out (`alternative`, e.g. "or pass --no-figures ...") unless gnuplot
/// runs; checked before anything is computed.
void CheckGnuplot(const std::string& alternative);

/// Runs gnuplot on `figures` in a temporary directory holding the data files of `files`
/// (relative paths data/...): returns the rendered figures (figures/NAME.FORMAT) and appends
/// the scripts (figures/NAME.gp) to `files`. The gnuplot processes run `threads` at a time;
/// the first failure in script order is reported (report::ResourceFailure).
std::vector<std::pair<std::string, std::string>> RenderFigures(
    const std::vector<report::Figure>& figures, report::FigureFormat format, int threads,
    std::vector<std::pair<std::string, std::string>>* files);

/// A command's --figures DIR: the set's data files, scripts and rendered figures, written as
/// one directory (WriteDirectoryAtomically; check it first with CheckOutputDirectory(flag, DIR,
/// "figures")).
void WriteFigureDirectory(const std::string& dir, const report::FigureSet& set,
                          report::FigureFormat format, int threads);

}  // namespace mjls::apps
