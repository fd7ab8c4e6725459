#include "identify_switching.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <unsupported/Eigen/MatrixFunctions>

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

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

constexpr const char* kNames[3] = {"J_h", "C_h", "K_h"};

nlohmann::json ErrorsJson(const std::vector<id::ModeEstimate>& modes) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : modes) {
    nlohmann::json j = {{"mode", m.mode}};
    AddUncertaintyJson(m, &j);
    out.push_back(j);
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
  const id::TransitionEstimate& c = r.chain;
  (*json)["transition"] = {{"per_sample", ToJson(r.transition)},
                           {"sample_time_s", r.sample_time},
                           {"rate_per_s", ToJson(rate)},
                           {"ci95_lower", ToJson(c.lower)},
                           {"ci95_upper", ToJson(c.upper)},
                           {"counts", ToJson(c.counts)},
                           {"estimate", "from the HMM: expected one-step transition counts, 95 % Wilson intervals"}};
  // dwell_time_s as on the labeled path: the chain's mean dwell T_s/(1 − p_ii).
  nlohmann::json dwell = nlohmann::json::array(), interval = nlohmann::json::array(), runs = nlohmann::json::array();
  for (Eigen::Index i = 0; i < s; ++i) {
    dwell.push_back(Number(c.mean_dwell(i)));
    interval.push_back({Number(c.mean_dwell_lower(i)), Number(c.mean_dwell_upper(i))});
  }
  for (double d : r.dwell_time_s) runs.push_back(Number(d));
  (*json)["dwell_time_s"] = dwell;
  (*json)["dwell_time_s_ci95"] = interval;
  (*json)["decoded_run_s"] = runs;
  (*json)["log_likelihood"] = r.log_likelihood;
  (*json)["hmm"] = {{"parameters", r.parameters},
                    {"samples", r.samples},
                    {"em_iterations", r.em_iterations},
                    {"reseeds", r.reseeds},
                    {"ambiguous_fraction", r.ambiguous_fraction},
                    {"short_runs", r.short_runs},
                    {"short_run_samples", r.short_run_samples}};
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
                       {"bic", row.bic},
                       {"status", row.fitted ? "fitted" : "not_fitted"},
                       {"reason", row.reason}});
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
