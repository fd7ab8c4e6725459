// The computation of `mjls reproduce` (apps/reproduce_command.cc: flags, progress, figures'
// staging, output): designs LQR-DMJLS and RR-DMJLS on the nominal SRPAR plant, runs the
// robustness studies of Section 6 (both controllers, minimal and variable impedance, both
// reference conversions, both stability criteria), the published gains (Tables 3 and 5) on the
// same robot, the interaction test of Section 6.1 and the shipped tuned designs. Each stage
// below is one call into mjls::hri; the findings the report explains come from hri/diagnosis.h.

#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mjls/hri/diagnosis.h"
#include "mjls/io/gains_file.h"
#include "mjls/report/figures.h"
#include "mjls/report/report.h"
#include "mjls/report/reproduce.h"

namespace mjls::report {
namespace {

void Say(const std::function<void(const std::string&)>& progress, const std::string& what) {
  if (progress) progress(what);
}




// Both designs on the nominal plant, its structure, and what the RR gains show.
void DesignStage(const hri::Scenario& sc, ReproduceData* data) {
  data->design = hri::DesignControllersOrThrow(sc, true);
  data->nominal = hri::AnalyzeNominal(sc, data->design);
  data->diagnosis = hri::DiagnoseDesign(data->design, data->nominal, sc.robustness.tolerance, data->diagnosis_options);
}

// The three studies of one controller: minimal impedance, the grid with the
// scenario's reference conversion, and the grid with the other one.
ControllerStudies StudyStage(const hri::Scenario& sc, const std::vector<Eigen::MatrixXd>& K, const std::string& name,
                             int threads,
                             const std::function<void(const std::string&)>& progress) {
  const hri::ReferenceConversion primary = sc.impedance.reference;
  const hri::ReferenceConversion other = OtherReference(primary);
  const hri::RobustnessProblem problem = hri::StudyProblem(sc, K);
  const hri::RobustnessOptions variable = hri::StudyOptions(sc, primary, threads);
  // The grid with the scenario's reference: its radii only as the report uses
  // them (histogram, marginal count, worst radii), not every test's.
  hri::RobustnessOptions binned = variable;
  binned.keep_radii = false;
  binned.histogram_bins = kHistogramBins;
  binned.marginal_band = hri::DiagnosisOptions{}.marginal_band;
  ControllerStudies st;
  Say(progress, name + ": minimal impedance, " + std::to_string(variable.plants) + " plants");
  st.minimal = hri::RunRobustnessStudy(problem, hri::RobustnessOptions::MinimalImpedance(variable));
  Say(progress, name + ": variable impedance (" + ToString(primary) + " reference), " + std::to_string(variable.plants) +
           " plants x " + std::to_string(static_cast<long long>(variable.grid_K) * variable.grid_B) + " grid points");
  st.variable = hri::RunRobustnessStudy(problem, binned);
  hri::RobustnessOptions alt = variable;
  alt.reference = other;
  alt.keep_radii = false;
  Say(progress, name + ": variable impedance (" + ToString(other) + " reference)");
  st.variable_other = hri::RunRobustnessStudy(problem, alt);
  return st;
}

// Tables 3 and 5 on the scenario's robot, both cases, by the verdict path.
void PublishedGainsStage(const hri::Scenario& sc, int threads, ReproduceData* data) {
  hri::ScenarioDesign tables;
  tables.lqr.K = io::PublishedGains(core::DesignMethod::kLqr);
  tables.rr.K = io::PublishedGains(core::DesignMethod::kRobust);
  const auto modes = static_cast<std::size_t>(sc.transition.rows());
  data->published_applicable = tables.lqr.K.size() == modes && tables.rr.K.size() == modes;
  if (!data->published_applicable) return;
  data->published_nominal = hri::AnalyzeNominal(sc, tables);
  hri::RobustnessOptions variable = hri::StudyOptions(sc, sc.impedance.reference, threads);
  variable.verdicts_only = true;
  for (auto [study, K] : {std::pair{&data->published_lqr, &tables.lqr.K}, std::pair{&data->published_rr, &tables.rr.K}}) {
    study->K = *K;
    const hri::RobustnessProblem problem = hri::StudyProblem(sc, *K);
    study->minimal = hri::RunRobustnessStudy(problem, hri::RobustnessOptions::MinimalImpedance(variable));
    study->variable = hri::RunRobustnessStudy(problem, variable);
  }
}

// The interaction test with the scenario's controller and with LQR-DMJLS, both conversions.
void InteractionStage(const hri::Scenario& sc, ReproduceData* data) {
  const auto& K = sc.simulation.controller == core::DesignMethod::kRobust ? data->design.rr.K : data->design.lqr.K;
  const auto& lqr = data->design.lqr.K;
  hri::InteractionOptions alt = sc.simulation.options;
  alt.impedance.reference = OtherReference(sc.impedance.reference);
  auto run = [&](const std::vector<Eigen::MatrixXd>& gains, const hri::InteractionOptions& options) {
    return hri::SimulateInteraction(sc.robot, sc.human_modes, sc.transition, sc.sample_time, gains, options);
  };
  data->interaction = run(K, sc.simulation.options);
  data->interaction_other = run(K, alt);
  data->interaction_lqr = run(lqr, sc.simulation.options);
  data->interaction_lqr_other = run(lqr, alt);
  data->interaction_diagnosis = hri::DiagnoseInteraction(data->interaction, sc.sample_time);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> ReproduceDataFiles(const ReproduceData& data) {
  const std::string other = ToString(OtherReference(data.scenario->impedance.reference));
  return {
      {"data/lqr_minimal_plants.csv", PlantRadiiCsv(data.lqr.minimal)},
      {"data/rr_minimal_plants.csv", PlantRadiiCsv(data.rr.minimal)},
      {"data/lqr_variable_grid.csv", StudyGridCsv(data.lqr.variable)},
      {"data/rr_variable_grid.csv", StudyGridCsv(data.rr.variable)},
      {"data/lqr_variable_" + other + "_grid.csv", StudyGridCsv(data.lqr.variable_other)},
      {"data/rr_variable_" + other + "_grid.csv", StudyGridCsv(data.rr.variable_other)},
      {"data/lqr_variable_histogram.csv", RadiusHistogramCsv(data.lqr.variable, kHistogramBins)},
      {"data/rr_variable_histogram.csv", RadiusHistogramCsv(data.rr.variable, kHistogramBins)},
      {"data/lqr_minimal_histogram.csv", RadiusHistogramCsv(data.lqr.minimal, kHistogramBins)},
      {"data/rr_minimal_histogram.csv", RadiusHistogramCsv(data.rr.minimal, kHistogramBins)},
      {"data/interaction.csv", InteractionCsv(data.interaction)},
      {"data/interaction_lqr.csv", InteractionCsv(data.interaction_lqr)},
  };
}


ReproduceData Reproduce(const hri::Scenario& sc, const std::string& scenario_name, const ReproduceOptions& options) {
  const int threads = options.threads;
  const auto& progress = options.progress;
  ReproduceData data;
  data.scenario = &sc;
  data.scenario_name = scenario_name;
  Say(progress, "designing LQR-DMJLS and RR-DMJLS on the nominal plant (N = " + std::to_string(sc.lqr.horizon) + ")");
  DesignStage(sc, &data);
  data.lqr = StudyStage(sc, data.design.lqr.K, "LQR-DMJLS", threads, progress);
  data.rr = StudyStage(sc, data.design.rr.K, "RR-DMJLS", threads, progress);
  Say(progress, "interaction test (Section 6.1)");
  InteractionStage(sc, &data);
  Say(progress, "tuned designs (scenarios/srpar_tuned_*.yaml)");
  data.tuned = AssessTunedDesigns(sc, data.design.lqr.K, threads);
  Say(progress, "the published gains (Tables 3 and 5) on our robot");
  PublishedGainsStage(sc, threads, &data);
  data.outcome.termination = core::Termination::kConverged;
  data.outcome.message = "designs, studies, interaction test, tuned designs and published gains computed";
  return data;
}

}  // namespace mjls::report
