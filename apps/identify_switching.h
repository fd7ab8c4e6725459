#pragma once

// The outputs of `mjls identify` on logs without a mode column
// (identification/switching.h): JSON fields, text, the labels CSV and the
// transition matrix for a scenario.

#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "mjls/identification/log.h"
#include "mjls/identification/switching.h"

namespace mjls::apps {

/// What an unlabeled identification produced beyond the per-mode fit.
struct SwitchingReport {
  identification::SwitchingResult result;
  std::vector<identification::ModeCount> selection;   ///< empty unless --modes auto
  const identification::BootstrapResult* bootstrap = nullptr;  ///< null without --bootstrap
  /// The output-error (segmentation taken as known) estimates whose errors
  /// UseBootstrapErrors replaced; empty otherwise.
  std::vector<identification::ModeEstimate> output_error;
};

/// With a bootstrap, makes the per-mode std, ci95 and covariance the
/// bootstrap's (segmentation re-estimated) and keeps the output-error ones in
/// report->output_error; without one and with two modes or more, adds a
/// warning that the per-mode errors take the decoded segmentation as known.
void UseBootstrapErrors(SwitchingReport* report);

/// "transition", "dwell_time_s", "log_likelihood", "hmm", "uncertainty" (what
/// the per-mode std and ci95 are) and, when present, "model_selection" and
/// "bootstrap", added to `json`.
void AddSwitchingJson(const SwitchingReport& report, nlohmann::json* json);

/// The text after the per-mode table: chain, dwell times, BIC table, bootstrap.
std::string SwitchingText(const SwitchingReport& report);

/// `t,mode,probability` per sample (a leading `log` column, 1-based, when
/// there are several logs).
std::string LabelsCsv(const std::vector<identification::ExperimentLog>& logs,
                      const identification::SwitchingResult& result);

/// The per-sample chain P (step h) at the step `sample_time`: P itself when
/// the steps agree to 1e-9, else exp((P − I) · sample_time / h), i.e. the
/// continuous-time generator (P − I)/h sampled at the new step.
Eigen::MatrixXd ResampleTransition(const Eigen::MatrixXd& P, double h, double sample_time);

}  // namespace mjls::apps
