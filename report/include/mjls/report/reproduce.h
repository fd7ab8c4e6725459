#pragma once

// The paper reproduced end to end (`mjls reproduce`): the computation (Reproduce), its data
// files, report.md and results.json.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mjls/hri/design.h"
#include "mjls/hri/diagnosis.h"
#include "mjls/hri/interaction.h"
#include "mjls/hri/published.h"
#include "mjls/hri/robustness.h"
#include "mjls/hri/scenario.h"
#include "mjls/core/types.h"
#include "mjls/report/tuned_designs.h"

namespace mjls::report {

/// The robustness studies of one controller (Section 6).
struct ControllerStudies {
  hri::RobustnessResult minimal;         ///< K_v = B_v = 0
  hri::RobustnessResult variable;        ///< the grid, scenario's reference conversion
  hri::RobustnessResult variable_other;  ///< the grid, the other conversion
};

/// The published gains of one table (3 or 5) on the scenario's robot, by the
/// verdict path (fractions and counts, no radii).
struct PublishedGainsStudies {
  std::vector<Eigen::MatrixXd> K;
  hri::RobustnessResult minimal, variable;  ///< the scenario's reference conversion
};

/// Everything `mjls reproduce` computed.
struct ReproduceData {
  const hri::Scenario* scenario = nullptr;
  std::string scenario_name;
  hri::ScenarioDesign design;
  hri::NominalAnalysis nominal;  ///< PBH test and nominal closed-loop radii of both designs
  hri::DiagnosisOptions diagnosis_options;
  hri::DesignDiagnosis diagnosis;  ///< of `design` on `nominal`
  ControllerStudies lqr, rr;
  hri::InteractionResult interaction;        ///< scenario's reference conversion
  hri::InteractionResult interaction_other;  ///< the other conversion
  /// LQR-DMJLS in the same test, both conversions (the comparison of the
  /// conversions does not depend on the RR uncertainty, which is ours).
  hri::InteractionResult interaction_lqr, interaction_lqr_other;
  hri::InteractionDiagnosis interaction_diagnosis;  ///< of `interaction`
  std::vector<TunedDesign> tuned;  ///< the shipped tuned designs on this run's study
  /// Tables 3 and 5 on the scenario's robot; only when the scenario has as many
  /// modes as the tables (published_applicable).
  bool published_applicable = false;
  PublishedGainsStudies published_lqr, published_rr;
  hri::NominalAnalysis published_nominal;  ///< lqr = Table 3, rr = Table 5 on the nominal plant
  core::Outcome outcome;  ///< converged when every stage ran (a failing design throws)
};

/// How Reproduce runs (neither changes a number).
struct ReproduceOptions {
  int threads = 1;  ///< study threads, >= 1
  /// Called at the start of each stage with what it does ("RR-DMJLS: minimal impedance, 1000 plants").
  std::function<void(const std::string& what)> progress;
};

/// Bins of the radius histograms (data/*_histogram.csv).
inline constexpr int kHistogramBins = 60;

/// Everything `mjls reproduce` computes for `scenario` (validated; `scenario_name` is how the
/// report names it): both designs on the nominal plant and their diagnosis, the three studies
/// of each controller (minimal impedance, the grid with each reference conversion), the
/// interaction test, the shipped tuned designs and Tables 3 and 5 on the scenario's robot.
/// The result points at `scenario`, which must outlive it. Throws core::NumericalFailure when a
/// design diverges.
[[nodiscard]] ReproduceData Reproduce(const hri::Scenario& scenario, const std::string& scenario_name,
                                      const ReproduceOptions& options);

/// The data files of a reproduction (relative paths data/*.csv, also the figures' inputs): the
/// minimal case's per-plant radii, the grids, the radius histograms and the interaction runs.
std::vector<std::pair<std::string, std::string>> ReproduceDataFiles(const ReproduceData& data);

/// How a published number fares (the scoreboard that opens report.md).
enum class ScoreVerdict { kReproduced, kDiffers, kNotReproducible };
const char* ToString(ScoreVerdict verdict);

/// One published number next to ours.
struct ScoreRow {
  std::string number;  ///< e.g. "LQR K2, mode 1"
  std::string source;  ///< e.g. "Table 3"
  std::string paper;   ///< as printed (percentages in %)
  std::string ours;    ///< formatted, or "diverged at t = 1.17 s"
  ScoreVerdict verdict = ScoreVerdict::kReproduced;
  /// Why: "within rounding", the measured difference, the missing inputs.
  std::string detail;
  /// A per-mode fraction that counts tests marginal at a structural z = 1 (radius 1 up to
  /// rounding, stable under the paper's "≤ 1" only): how many, in `detail`; "ours" ends with " (S)".
  bool structural = false;
  /// Reproduced only because of those structural tests: counted not stable (the strict "< 1"),
  /// the fraction would not agree. The table's verdict reads "reproduced, structural z = 1 only".
  bool structural_only = false;
};

/// Every published number of `paper` (Tables 3 and 5, the four fractions, K_r,
/// B_r) with ours, and the four fractions again with the published gains on
/// our robot (when applicable), each with a verdict: reproduced (within the published rounding, and
/// for a fraction the sampling error of both samples), not reproducible from
/// the text (it differs and depends on an input the paper omits: Table I,
/// Table 4, N, the grid, the test trajectory) or differs.
std::vector<ScoreRow> Scoreboard(const ReproduceData& data, const hri::PublishedResults& paper);
/// The counts: "6 of 26 comparisons reproduced (2 of them only by the structural z = 1 mode),
/// 20 not reproducible from the text".
std::string ScoreboardSummary(const std::vector<ScoreRow>& rows);
/// What a reader must not miss: a design that does not stabilize its own nominal
/// plant, an interaction run that diverged (with when). Report, stderr and results.json.
std::vector<std::string> ReproduceWarnings(const ReproduceData& data);
/// How far inside (or outside) its bound a reproduced number is: "ours − paper = -0.00467 of
/// ±0.005", with the digits that show the difference's magnitude on its side of the bound.
std::string MarginText(double difference, double bound);
/// "diverged at t = 1.17 s" for a diverged run, else Format(value, digits).
std::string MetricText(double value, const hri::InteractionResult& run, double sample_time, int digits = 5);

/// The conversion that is not `reference` (the report's second column).
hri::ReferenceConversion OtherReference(hri::ReferenceConversion reference);

/// report.md: every published number of `paper` next to ours.
std::string ReproduceReportMarkdown(const ReproduceData& data, const hri::PublishedResults& paper,
                                    const std::vector<std::string>& figures);
/// results.json (schema in README.md); no run times (two runs give the same bytes).
nlohmann::json ReproduceResultsJson(const ReproduceData& data, const hri::PublishedResults& paper);

}  // namespace mjls::report
