#pragma once

// The "tuned designs" of `mjls reproduce`: the shipped scenarios/srpar_tuned_lqr.yaml
// and srpar_tuned_rr.yaml (benchmarks/tuning_table.sh, `mjls tune`), designed and
// studied like the paper's designs, next to them.

#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "mjls/hri/performance.h"
#include "mjls/hri/scenario.h"

namespace mjls::report {

struct TunedDesign {
  core::DesignMethod method = core::DesignMethod::kLqr;
  std::string provenance;  ///< the file's first comment line (how it was tuned)
  /// The tuned file's plant equals the run's (robot, humans, chain, T_s); if not, why_not says so.
  bool applicable = false;
  std::string why_not;
  hri::DesignAssessment assessment;  ///< on the run's study settings, bandwidth against its LQR design
};

/// Both embedded tuned designs, studied with the run's `robustness:` settings;
/// bandwidth ratios against the run's LQR-DMJLS gains `reference_K`.
std::vector<TunedDesign> AssessTunedDesigns(const hri::Scenario& run, const std::vector<Eigen::MatrixXd>& reference_K,
                                            int threads);

/// The report section (Markdown) and the results.json entry.
std::string TunedDesignsMarkdown(const std::vector<TunedDesign>& tuned, double lqr_fraction, double rr_fraction);
nlohmann::json TunedDesignsJson(const std::vector<TunedDesign>& tuned);

}  // namespace mjls::report
