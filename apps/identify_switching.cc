#include "identify_switching.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "cli_support.h"
#include "identify_command.h"

namespace mjls::apps {
namespace {

namespace id = mjls::identification;

std::string Format(double v, int precision = 6) {
  if (!std::isfinite(v)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", precision, v);
  return buffer;
}

constexpr const char* kNames[3] = {"J_h", "C_h", "K_h"};

}  // namespace

void UseBootstrapErrors(SwitchingReport* report) {
  if (report->bootstrap == nullptr || report->bootstrap->replicates < 2) {
    if (report->result.fit.modes.size() < 2) return;  // one mode: no segmentation to estimate
    report->result.fit.warnings.push_back(
        "the per-mode std and 95 % intervals are the output-error fit's, which takes the decoded segmentation as "
        "known; " + std::string(report->bootstrap == nullptr ? "--bootstrap N (e.g. 200) gives ones that include its uncertainty"
                                                             : "fewer than 2 bootstrap replicates kept every mode"));
    return;
  }
  report->output_error = report->result.fit.modes;
  id::UseBootstrapUncertainty(*report->bootstrap, &report->result);
}

std::string SwitchingText(const SwitchingReport& report) {
  const id::SwitchingResult& r = report.result;
  std::ostringstream os;
  const Eigen::Index s = r.transition.rows();
  os << "modes decoded from the data (HMM, " << r.samples << " samples, log-likelihood "
     << Format(r.log_likelihood, 10) << ", " << r.em_iterations << " EM iterations); modes by increasing K_h\n";
  os << "transition per sample (h = " << Format(r.sample_time) << " s):\n";
  for (Eigen::Index i = 0; i < s; ++i) {
    os << "  ";
    for (Eigen::Index j = 0; j < s; ++j) os << " " << Format(r.transition(i, j), 8);
    os << "   mode " << i + 1 << ": leaves at " << Format((1.0 - r.transition(i, i)) / r.sample_time, 3)
       << " /s, mean dwell " << Format(r.chain.mean_dwell(i), 3) << " s [" << Format(r.chain.mean_dwell_lower(i), 3)
       << ", " << Format(r.chain.mean_dwell_upper(i), 3) << "], mean decoded run " << Format(r.dwell_time_s[i], 3)
       << " s\n";
  }
  if (r.short_runs > 0) {
    os << r.short_runs << " decoded run(s) shorter than the output-error fit's minimum (" << r.short_run_samples
       << " samples) are in the HMM, the labels and the chain but not in the J_h, C_h, K_h fit\n";
  }
  if (r.reseeds > 0) os << "EM re-seeded " << r.reseeds << " emptied mode(s) by splitting the worst-fitting one\n";
  if (!report.selection.empty()) {
    os << "\nmodes  log-likelihood  parameters           BIC\n";
    for (const auto& row : report.selection) {
      char line[128];
      std::snprintf(line, sizeof line, "%5d  %14.6g  %10d  %12.8g", row.modes, row.log_likelihood,
                    row.parameters, row.bic);
      os << line << (row.fitted ? "" : "  not fitted: " + row.reason) << "\n";
    }
    bool skipped = false;
    for (const auto& row : report.selection) skipped = skipped || !row.fitted;
    os << "smallest BIC: " << s << " mode(s)" << (s == 1 ? " (the log holds a single mode)" : "")
       << (skipped ? " among the candidates that could be fitted" : "") << "\n";
  }
  if (report.bootstrap != nullptr) {
    const id::BootstrapResult& b = *report.bootstrap;
    os << "\nparametric bootstrap (" << b.replicates << " replicates, " << b.failed
       << " failed; segmentation re-estimated in each)";
    if (report.output_error.empty()) {
      os << ": too few replicates; the std errors and 95% CIs below are the output-error fit's\n";
      return os.str();
    }
    os << ": the std errors and 95% CIs of the table below are its;\n"
       << "the output-error fit's (segmentation taken as known) were:\n";
    for (const auto& m : report.output_error) {
      os << "  mode " << m.mode << ":";
      for (int a = 0; a < 3; ++a) {
        os << " " << kNames[a] << " std " << Format(m.std_error[a], 3) << " [" << Format(m.ci95[a][0], 5) << ", "
           << Format(m.ci95[a][1], 5) << "]" << (a < 2 ? "," : "");
      }
      os << "\n";
    }
  }
  return os.str();
}

}  // namespace mjls::apps
