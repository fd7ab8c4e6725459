#include "identify_switching.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <unsupported/Eigen/MatrixFunctions>

#include "cli_support.h"

namespace mjls::apps {
namespace {

namespace id = mjls::identification;

std::string Format(double v, int precision = 6) {
  if (!std::isfinite(v)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", precision, v);
  return buffer;
}

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

constexpr const char* kNames[3] = {"J_h", "C_h", "K_h"};

nlohmann::json ErrorsJson(const std::vector<id::ModeEstimate>& modes) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : modes) {
    nlohmann::json std_error, ci;
    for (int a = 0; a < 3; ++a) {
      std_error[kNames[a]] = Number(m.std_error[a]);
      ci[kNames[a]] = nlohmann::json::array({Number(m.ci95[a][0]), Number(m.ci95[a][1])});
    }
    out.push_back({{"mode", m.mode}, {"std", std_error}, {"ci95", ci}});
  }
  return out;
}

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

void AddSwitchingJson(const SwitchingReport& report, nlohmann::json* json) {
  const id::SwitchingResult& r = report.result;
  const Eigen::Index s = r.transition.rows();
  const Eigen::MatrixXd rate = (r.transition - Eigen::MatrixXd::Identity(s, s)) / r.sample_time;
  (*json)["transition"] = {{"per_sample", ToJson(r.transition)},
                           {"sample_time_s", r.sample_time},
                           {"rate_per_s", ToJson(rate)}};
  nlohmann::json dwell = nlohmann::json::array();
  for (double d : r.dwell_time_s) dwell.push_back(Number(d));
  (*json)["dwell_time_s"] = dwell;
  (*json)["log_likelihood"] = r.log_likelihood;
  (*json)["hmm"] = {{"parameters", r.parameters},
                    {"samples", r.samples},
                    {"em_iterations", r.em_iterations},
                    {"ambiguous_fraction", r.ambiguous_fraction}};
  if (report.output_error.empty()) {
    (*json)["uncertainty"] = {{"std", "output_error"}, {"segmentation", "taken as known"}};
  } else {
    (*json)["uncertainty"] = {{"std", "bootstrap"},
                              {"segmentation", "re-estimated in every replicate"},
                              {"output_error", ErrorsJson(report.output_error)}};
  }
  if (!report.selection.empty()) {
    nlohmann::json table = nlohmann::json::array();
    for (const auto& row : report.selection) {
      table.push_back({{"modes", row.modes},
                       {"log_likelihood", row.log_likelihood},
                       {"parameters", row.parameters},
                       {"bic", row.bic}});
    }
    (*json)["model_selection"] = table;
  }
  if (report.bootstrap != nullptr) {
    const id::BootstrapResult& b = *report.bootstrap;
    (*json)["bootstrap"] = {
        {"replicates", b.replicates}, {"failed", b.failed}, {"label_accuracy", b.label_accuracy}};
  }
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
       << " /s, mean decoded dwell " << Format(r.dwell_time_s[i], 3) << " s\n";
  }
  if (!report.selection.empty()) {
    os << "\nmodes  log-likelihood  parameters           BIC\n";
    for (const auto& row : report.selection) {
      char line[128];
      std::snprintf(line, sizeof line, "%5d  %14.6g  %10d  %12.8g\n", row.modes, row.log_likelihood,
                    row.parameters, row.bic);
      os << line;
    }
    os << "smallest BIC: " << s << " mode(s)" << (s == 1 ? " (the log holds a single mode)" : "") << "\n";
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

std::string LabelsCsv(const std::vector<id::ExperimentLog>& logs, const id::SwitchingResult& result) {
  const bool several = logs.size() > 1;
  std::string out = several ? "log,t,mode,probability\n" : "t,mode,probability\n";
  char buffer[128];
  for (std::size_t i = 0; i < logs.size(); ++i) {
    for (std::size_t k = 0; k < logs[i].size(); ++k) {
      int n = several ? std::snprintf(buffer, sizeof buffer, "%zu,", i + 1) : 0;
      out.append(buffer, n);
      n = std::snprintf(buffer, sizeof buffer, "%.10g,%d,%.6g\n", logs[i].t[k], result.labels[i].mode[k],
                        result.labels[i].probability[k]);
      out.append(buffer, n);
    }
  }
  return out;
}

Eigen::MatrixXd ResampleTransition(const Eigen::MatrixXd& P, double h, double sample_time) {
  if (std::abs(sample_time - h) <= 1e-9 * h) return P;
  const Eigen::Index s = P.rows();
  Eigen::MatrixXd out = ((P - Eigen::MatrixXd::Identity(s, s)) * (sample_time / h)).exp();
  for (Eigen::Index i = 0; i < s; ++i) {
    out.row(i) = out.row(i).cwiseMax(0.0);
    out.row(i) /= out.row(i).sum();
  }
  return out;
}

}  // namespace mjls::apps
