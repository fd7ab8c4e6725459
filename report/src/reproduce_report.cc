#include "mjls/report/reproduce.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>
#include <utility>

#include "mjls/io/json.h"
#include "mjls/report/report.h"

namespace mjls::report {
namespace {

using Markdown = std::ostringstream;

// The scoreboard and the warnings, right under the header.
void ScoreboardSection(Markdown& md, const ReproduceData& d, const hri::PublishedResults& paper) {
  const std::vector<ScoreRow> rows = Scoreboard(d, paper);
  md << "## Scoreboard\n\n"
     << "Every number the paper publishes, ours, and a verdict: **reproduced** (within the rounding of the printed "
        "digits; a stable fraction also within "
     << Format(d.diagnosis_options.sampling_sigmas)
     << " standard errors of the difference of two Monte-Carlo samples, ours and the paper's "
     << paper.plants_per_mode
     << " plants per mode), **not reproducible from the text** (it differs and depends on an input the paper does "
        "not give; the missing inputs are named) or **differs**. Fractions are per-mode, as the paper's eq. (19); "
        "the rows \"… gains on our robot\" test the same claims with the paper's own gains (section 4). "
        "**(S)** marks a fraction that rests on structural tests: per-mode radius 1 up to rounding by the "
        "structural z = 1 at K_v = 0 (marginal, stable under the paper's <= 1 only; how many in \"why\"); "
        "**reproduced, S only** marks a row that holds only because of them (counted not stable, it would not "
        "agree). A reproduced gain or metric shows its margin: ours − paper against half a unit of the last "
        "printed digit.\n\n"
     << "| published number | source | paper | ours | verdict | why |\n|---|---|---:|---:|---|---|\n";
  for (const ScoreRow& r : rows)
    md << "| " << r.number << " | " << r.source << " | " << r.paper << " | " << r.ours << " | **" << ToString(r.verdict)
       << (r.structural_only ? ", S only" : "") << "** | " << r.detail << " |\n";
  md << "\n" << ScoreboardSummary(rows) << ".\n\n";
  const std::vector<std::string> warnings = ReproduceWarnings(d);
  for (const auto& w : warnings) md << "- **Warning:** " << w << ".\n";
  if (!warnings.empty()) md << "\n";
}

// Exact agreement of an input we copied from the paper.
std::string Same(double ours, double paper, double rel = 1e-12) {
  return std::abs(ours - paper) <= rel * std::max(1.0, std::abs(paper)) ? "equal" : "DIFFERS";
}

std::string SameRange(const double ours[2], const double paper[2]) {
  return ours[0] == paper[0] && ours[1] == paper[1] ? "equal" : "DIFFERS";
}

const char* ConversionWhy(hri::ReferenceConversion r) {
  return r == hri::ReferenceConversion::kForce ? "F_d = tau_d / J (physically consistent)"
                                                : "F_d = tau_d (eq. 15 read literally: a torque used as a force)";
}

std::string List(const std::vector<double>& values, int digits) {
  std::string text;
  for (std::size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + Format(values[i], digits);
  return text;
}

void Header(Markdown& md, const ReproduceData& d) {
  md << "# mjls reproduce — report\n\n"
     << "Paper: *Complementary Stability of Markovian Systems: Series Elastic Actuators and Human-Robot "
        "Interaction* (Sections 5-6). Scenario: `"
     << d.scenario_name << "` (the effective values are in `scenario.yaml`; run times are in `timing.json`, "
        "so that two runs give the same report.md and results.json byte for byte).\n\n"
     << "Stability criteria, reported side by side everywhere: **per-mode** = max_i r_σ(A_i) ≤ 1 + tol (what the "
        "paper's eq. (19) computes); **mean-square (MSS)** = r_σ(𝒯) < 1 − tol (Costa, Fragoso & Marques 2005); tol = "
     << Format(d.scenario->robustness.tolerance, 3)
     << ". Neither implies the other for a Markov jump system; the paper's published fractions are per-mode.\n\n";
}

void InputRow(Markdown& md, const std::string& quantity, const char* source, double paper, double ours) {
  md << "| " << quantity << " | " << source << " | " << Format(paper) << " | " << Format(ours) << " | "
     << Same(ours, paper) << " |\n";
}

// Section 1: the paper's model, weights and study inputs next to the scenario's.
void InputsSection(Markdown& md, const hri::Scenario& sc, const hri::PublishedResults& paper) {
  md << "## 1. Inputs taken from the paper\n\n| quantity | source | paper | ours | |\n|---|---|---|---|---|\n";
  InputRow(md, "T_s [s]", "Section 5.2", paper.sample_time, sc.sample_time);
  for (std::size_t i = 0; i < paper.human_modes.size() && i < sc.human_modes.size(); ++i) {
    const std::string mode = ", mode " + std::to_string(i + 1);
    InputRow(md, "J_h" + mode, "Table 1", paper.human_modes[i].J_h, sc.human_modes[i].J_h);
    InputRow(md, "C_h" + mode, "Table 1", paper.human_modes[i].C_h, sc.human_modes[i].C_h);
    InputRow(md, "K_h" + mode, "Table 1", paper.human_modes[i].K_h, sc.human_modes[i].K_h);
  }
  for (Eigen::Index i = 0; i < std::min(paper.transition.rows(), sc.transition.rows()); ++i)
    for (Eigen::Index j = 0; j < std::min(paper.transition.cols(), sc.transition.cols()); ++j)
      InputRow(md, "p_" + std::to_string(i + 1) + std::to_string(j + 1), "Table 2", paper.transition(i, j),
               sc.transition(i, j));
  // Table 2 has one Q and R for both modes; a scenario's per-mode weights get a row per mode.
  for (std::size_t i = 0; i < sc.lqr.Q_diag.size(); ++i) {
    const std::string mode = sc.lqr.Q_diag.size() == 1 ? "" : " (mode " + std::to_string(i + 1) + ")";
    for (Eigen::Index k = 0; k < std::min(paper.Q_diag.size(), sc.lqr.Q_diag[i].size()); ++k)
      InputRow(md, "Q_" + std::to_string(k + 1) + std::to_string(k + 1) + mode, "Table 2", paper.Q_diag(k),
               sc.lqr.Q_diag[i](k));
  }
  for (std::size_t i = 0; i < sc.lqr.R.size(); ++i)
    InputRow(md, sc.lqr.R.size() == 1 ? "R" : "R (mode " + std::to_string(i + 1) + ")", "Table 2", paper.R, sc.lqr.R[i]);
  InputRow(md, "P_i(N) / I", "Table 2", paper.terminal, sc.lqr.terminal);
  md << "| plants per mode | Section 6 | " << paper.plants_per_mode << " | " << sc.robustness.plants_per_mode
     << " | " << Same(sc.robustness.plants_per_mode, paper.plants_per_mode) << " |\n";
  const hri::HumanRelativeStd& rs = sc.robustness.relative_std;
  InputRow(md, "relative std of J_h", "eq. (23)", paper.relative_std.J_h, rs.J_h);
  InputRow(md, "relative std of C_h", "eq. (23)", paper.relative_std.C_h, rs.C_h);
  InputRow(md, "relative std of K_h", "eq. (23)", paper.relative_std.K_h, rs.K_h);
  for (const auto& [name, p, o] : {std::tuple{"K_v", paper.K_v, sc.robustness.K_v},
                                    std::tuple{"B_v", paper.B_v, sc.robustness.B_v}})
    md << "| " << name << " range | Section 6 | [" << Format(p[0]) << ", " << Format(p[1]) << "] | ["
       << Format(o[0]) << ", " << Format(o[1]) << "] | " << SameRange(o, p) << " |\n";
  InputRow(md, "ε", "Section 6", paper.epsilon, sc.impedance.epsilon);
  md << "| K_v × B_v grid | not published | — | " << sc.robustness.grid[0] << " × " << sc.robustness.grid[1]
     << " (inclusive linspace) | our choice |\n";
  md << "| horizon N | not published | — | " << sc.lqr.horizon << " | our choice / calibrated |\n\n";
}

// One published gain table next to ours; a gain agrees when it is within the
// rounding of its printed digits.
void GainTable(Markdown& md, const char* title, const std::vector<std::vector<hri::PublishedNumber>>& published,
               const std::vector<Eigen::MatrixXd>& K, const std::string& note) {
  md << "### " << title << "\n\n"
     << "| mode | gain | paper | ours | ours − paper | within rounding |\n|---|---|---:|---:|---:|---|\n";
  const char* names[] = {"K1", "K2", "K3", "K_int"};
  int compared = 0, within = 0;
  for (std::size_t i = 0; i < K.size() && i < published.size(); ++i) {
    for (std::size_t c = 0; c < 4 && c < published[i].size(); ++c) {
      const hri::PublishedNumber& p = published[i][c];
      const double o = K[i](0, static_cast<Eigen::Index>(c));
      const bool agrees = p.WithinRounding(o);
      ++compared;
      within += agrees;
      md << "| " << i + 1 << " | " << names[c] << " | " << Format(p.value, 6) << " | " << Format(o, 6) << " | "
         << Format(o - p.value, 4) << " | " << (agrees ? "yes" : "no") << " |\n";
    }
  }
  md << "\nWithin the rounding of the published digits: " << within << " of " << compared << " gains. " << note
     << "\n\n";
}

// The structural effect of the uncertainty on the RR gains (hri::DiagnoseDesign).
void IntegralActionFinding(Markdown& md, const ReproduceData& d) {
  if (!d.diagnosis.rr_without_integral_action) return;
  md << "**Our RR-DMJLS gains have no integral action (|K_int| < "
     << Format(100.0 * d.diagnosis_options.integral_ratio) << " % of LQR's).** "
     << (d.diagnosis.uncertainty_spares_phi_l_and_x_int
             ? "The uncertainty's E_F has zero φ_l and x_int columns (the human parameters do not enter those "
               "columns of F), so the robust penalty drives E_F + E_B K → 0, i.e. K3 = K_int = 0. The paper's "
               "Table 5 (K_int = 80.98, 46.86) implies a Table 4 whose E_F has nonzero φ_l and x_int entries; "
               "in the μ → ∞ limit E_F,i = −E_B,i K_i(Table 5) reproduces Table 5 exactly."
             : "The robust penalty drives E_F + E_B K → 0.")
     << " This is why our RR robustness fractions and interaction test differ from the paper's.\n\n";
}

// Section 2: Tables 3 and 5 next to our gains, and how the recursions ended.
void GainsSection(Markdown& md, const ReproduceData& d, const hri::PublishedResults& paper) {
  const hri::Scenario& sc = *d.scenario;
  md << "## 2. Controller gains (u = K_i x, x = [Ḟ_s, F_s, φ_l, x_int])\n\n"
     << "The robot constants (Jutinico et al. 2017, Table I) are not in the paper; ours are documented in "
        "`scenario.yaml` (estimates, or fitted by `mjls calibrate` to Table 3). The published gains are rounded to "
        "two decimals (K_int of Table 3 to one); a gain is within rounding when it differs from the printed value "
        "by at most half a unit of its last digit.\n\n";
  GainTable(md, "LQR-DMJLS (Table 3)", paper.lqr_gains, d.design.lqr.K,
            "Differences come from the robot constants (Table I unavailable) and the unpublished horizon N (the φ_l "
            "gain K3 depends on N: structural marginal mode, Section 5 below).");
  GainTable(md, "RR-DMJLS (Table 5)", paper.rr_gains, d.design.rr.K,
            "Table 4 (H, E_F, E_B, μ) is unavailable: our uncertainty is " +
                std::string(sc.rr.derived ? "derived from the eq. (23) spread (DeriveSrparUncertainty — our method, not the paper's)"
                                          : "given explicitly in the scenario") +
                " with μ = " + Format(sc.rr.mu) + ", α = " + Format(sc.rr.alpha) +
                "; with one uncertainty row a large μ forces E_F + E_B K = 0, so these gains follow our bound, not "
                "Q and R.");
  IntegralActionFinding(md, d);
  md << "Recursions: LQR " << ToString(d.design.lqr.termination) << " after " << d.design.lqr.iterations
     << " steps (relative gain change of the last step " << Format(d.design.lqr.gain_change, 3) << "); RR "
     << ToString(d.design.rr.termination) << " after " << d.design.rr.iterations
     << " steps (min rcond " << Format(d.design.rr.min_rcond, 3) << ").\n\n";
}

// A study's worst radius with the digits that show its side of 1; within the tolerance of 1 (the
// structural z = 1 per mode at K_v = 0, radius 1 up to rounding) it says so instead of a side.
std::string WorstRadiusText(double radius, double tolerance) {
  if (std::abs(radius - 1.0) <= tolerance)
    return "1 up to rounding (" + Format(radius, 17) + ", within tol of 1: marginal)";
  return RadiusText(radius, 8);
}

void RobustnessRow(Markdown& md, const ReproduceData& d, int published_plants, const std::string& name, const hri::PublishedNumber& published,
                   const hri::RobustnessResult& r, const std::string& note) {
  const hri::FractionComparison c = hri::CompareFraction(r, core::StabilityCriterion::kPerMode, published,
                                                         published_plants, d.diagnosis_options);
  md << "| " << name << " | " << Percent(published.value) << " | " << Percent(r.per_mode_stable_fraction) << " | "
     << Format(100.0 * c.difference, 4) << " pp | " << Percent(r.mss_stable_fraction) << " | "
     << WorstRadiusText(r.worst_per_mode_radius, r.tolerance) << " | " << WorstRadiusText(r.worst_mss_radius, r.tolerance)
     << " | "
     << (c.agrees ? "reproduces (within rounding and " + Format(d.diagnosis_options.sampling_sigmas) +
                        " standard errors, " + Format(100.0 * d.diagnosis_options.sampling_sigmas * c.standard_error, 2) +
                        " pp)"
                  : note)
     << " |\n";
}

// The six rows of Figs. 3-4: both controllers, minimal and variable impedance, both conversions.
void RobustnessTable(Markdown& md, const ReproduceData& d, const hri::PublishedResults& paper) {
  const hri::Scenario& sc = *d.scenario;
  const std::string primary = ToString(sc.impedance.reference);
  const hri::ReferenceConversion other = OtherReference(sc.impedance.reference);
  md << "| controller, case | paper (per-mode) | ours per-mode | ours − paper | ours MSS | worst per-mode radius max_i r_σ(A_i) | worst MSS radius r_σ(𝒯) (\\|λ\\|² scale) | note |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---|\n";
  const std::string grid_note =
      "depends on the robot constants (Table I) and on the unpublished K_v × B_v grid (ours " +
      std::to_string(sc.robustness.grid[0]) + " × " + std::to_string(sc.robustness.grid[1]) + ")";
  RobustnessRow(md, d, paper.plants_per_mode, "LQR-DMJLS, minimal", paper.lqr_minimal_fraction, d.lqr.minimal,
                "per-mode radius is exactly 1 at K_v = 0 (marginal mode); the verdict hinges on the tolerance");
  RobustnessRow(md, d, paper.plants_per_mode, "LQR-DMJLS, variable (" + primary + ")", paper.lqr_variable_fraction, d.lqr.variable, grid_note);
  RobustnessRow(md, d, paper.plants_per_mode, "LQR-DMJLS, variable (" + std::string(ToString(other)) + ")", paper.lqr_variable_fraction,
                d.lqr.variable_other,
                other == hri::ReferenceConversion::kTorque
                    ? "torque reference: the impedance feedback is multiplied by 𝒥 = " + Format(sc.robot.jacobian) +
                          " relative to force (" + (sc.robot.jacobian < 1.0 ? "weaker" : "stronger") + " feedback); " +
                          grid_note
                    : grid_note);
  const bool rr_fails = d.diagnosis.rr_unstable_on_nominal;
  const std::string rr_note = rr_fails
      ? "our RR gains (from our uncertainty bound, not Table 4; Section 2) already fail on the nominal plant"
      : "our RR uncertainty and μ are not the paper's Table 4";
  RobustnessRow(md, d, paper.plants_per_mode, "RR-DMJLS, minimal", paper.rr_minimal_fraction, d.rr.minimal,
                rr_fails ? rr_note : "per-mode radius is exactly 1 at K_v = 0 (marginal mode)");
  RobustnessRow(md, d, paper.plants_per_mode, "RR-DMJLS, variable (" + primary + ")", paper.rr_variable_fraction, d.rr.variable,
                rr_note + "; " + grid_note);
  RobustnessRow(md, d, paper.plants_per_mode, "RR-DMJLS, variable (" + std::string(ToString(other)) + ")", paper.rr_variable_fraction,
                d.rr.variable_other, rr_note);
}

// Marginal mean-square radii and the tests on which the two criteria disagree.
void CriteriaCounts(Markdown& md, const ReproduceData& d) {
  auto marginal = [&](const hri::RobustnessResult& r) { return hri::CountMarginalMeanSquare(r, d.diagnosis_options); };
  md << "\nMean-square radii in [1 − tol, 1 + " << Format(d.diagnosis_options.marginal_band)
     << "] (marginal: the structural z = 1 mode, judged unstable by the strict MSS criterion): LQR minimal "
     << marginal(d.lqr.minimal) << ", LQR variable " << marginal(d.lqr.variable) << ", RR minimal "
     << marginal(d.rr.minimal) << ", RR variable " << marginal(d.rr.variable) << " tests.\n";
  md << "\nTests per-mode stable but not MSS / MSS but not per-mode stable: LQR variable " << d.lqr.variable.per_mode_only
     << " / " << d.lqr.variable.mss_only << "; RR variable " << d.rr.variable.per_mode_only << " / "
     << d.rr.variable.mss_only << "; LQR minimal " << d.lqr.minimal.per_mode_only << " / " << d.lqr.minimal.mss_only
     << "; RR minimal " << d.rr.minimal.per_mode_only << " / " << d.rr.minimal.mss_only << ".\n";
  // The three-valued verdicts (docs/numerics.md): how many per-mode stable tests are marginal at
  // the structural z = 1 (K_v = 0), and how many double precision cannot decide.
  md << "\nVerdicts (stable / marginal, structural z = 1 / unstable / undecided in double precision):\n\n";
  const std::pair<const char*, const hri::RobustnessResult*> studies[] = {
      {"LQR minimal", &d.lqr.minimal}, {"LQR variable", &d.lqr.variable},
      {"RR minimal", &d.rr.minimal}, {"RR variable", &d.rr.variable}};
  for (const auto& [name, r] : studies) md << "- " << name << ": " << DescribeVerdictCounts(*r) << ".\n";
  md << "\n";
}

// Where instability sits on the grid (the paper: "instability occurs for big values of B_v").
void StabilityByDamping(Markdown& md, const ReproduceData& d) {
  const hri::RobustnessResult& v = d.lqr.variable;
  md << "LQR-DMJLS, variable impedance (" << ToString(d.scenario->impedance.reference)
     << "): fraction of plants per-mode stable at each B_v (all K_v):\n\n| B_v |";
  for (int iB = 0; iB < v.grid_B; ++iB) md << " " << Format(v.B_v_values[iB], 3) << " |";
  md << "\n|---|";
  for (int iB = 0; iB < v.grid_B; ++iB) md << "---:|";
  md << "\n| stable |";
  for (double f : hri::PerModeStableFractionByB_v(v)) md << " " << Percent(f, 4) << " |";
  md << "\n\n";
}

// Section 3: the robustness studies of Section 6.
void RobustnessSection(Markdown& md, const ReproduceData& d, const hri::PublishedResults& paper) {
  const hri::Scenario& sc = *d.scenario;
  md << "## 3. Robustness (Section 6, Figs. 3-4)\n\n"
     << d.lqr.variable.plants << " perturbed plants (every mode perturbed independently, eq. 23, seed "
     << sc.robustness.seed << "); minimal impedance = 1 test per plant; variable impedance = "
     << d.lqr.variable.num_points() << " grid points per plant (" << d.lqr.variable.tests
     << " tests). Reference conversion of the main rows: **" << ToString(sc.impedance.reference) << "** ("
     << ConversionWhy(sc.impedance.reference) << ").\n\n";
  RobustnessTable(md, d, paper);
  CriteriaCounts(md, d);
  StabilityByDamping(md, d);
}

// The per-mode radii of a nominal loop as RadiusText: the side of 1, structural, Jordan or undecided.
std::string VerdictRadii(const std::vector<core::StabilityVerdict>& verdicts) {
  std::string text;
  for (std::size_t i = 0; i < verdicts.size(); ++i) {
    const core::StabilityVerdict& v = verdicts[i];
    text += (i ? ", " : "") + RadiusText(v);
  }
  return text;
}

// One row of section 4: a published table's gains on our nominal plant and in the study.
void PublishedGainsRow(Markdown& md, const std::string& name, const PublishedGainsStudies& s,
                       const hri::NominalClosedLoop& nominal, const hri::PublishedNumber& paper_minimal,
                       const hri::PublishedNumber& paper_variable) {
  md << "| " << name << " | " << VerdictRadii(nominal.mode_verdict) << " | " << RadiusText(nominal.mean_square) << " | "
     << Percent(s.minimal.per_mode_stable_fraction, 4) << " | " << Percent(s.minimal.mss_stable_fraction, 4) << " | "
     << Percent(s.variable.per_mode_stable_fraction, 4) << " | " << Percent(s.variable.mss_stable_fraction, 4) << " | "
     << Percent(paper_minimal.value) << " / " << Percent(paper_variable.value) << " |\n";
}

// Section 4: Tables 3 and 5 studied on the scenario's robot (the direct test of the paper's claims).
void PublishedGainsSection(Markdown& md, const ReproduceData& d, const hri::PublishedResults& paper) {
  const hri::Scenario& sc = *d.scenario;
  md << "## 4. The published gains on our robot\n\n";
  if (!d.published_applicable) {
    md << "Not run: the scenario has " << sc.transition.rows() << " modes, Tables 3 and 5 have "
       << paper.lqr_gains.size() << ".\n\n";
    return;
  }
  const hri::RobustnessResult& v = d.published_lqr.variable;
  md << "The paper publishes its gains but not its robot (Table I). Its claims (LQR-DMJLS stable in "
     << Percent(paper.lqr_minimal_fraction.value) << " / " << Percent(paper.lqr_variable_fraction.value)
     << " of the tests, RR-DMJLS in " << Percent(paper.rr_minimal_fraction.value) << " / "
     << Percent(paper.rr_variable_fraction.value)
     << ") are tested directly by the same study of the published gains, here on our robot: the same " << v.plants
     << " perturbed plants, " << v.grid_K << " × " << v.grid_B << " grid, " << ToString(sc.impedance.reference)
     << " reference; verdicts by the eigenvalue-free verdict path (`mjls analyze --gains paper-lqr|paper-rr "
        "--fractions-only` gives the same fractions).\n\n"
     << "| gains | nominal r_σ(F_i + B_iK_i) | nominal MSS radius r_σ(𝒯) (\\|λ\\|² scale) | minimal, per-mode | minimal, MSS | variable, "
        "per-mode | variable, MSS | paper (minimal / variable) |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
  PublishedGainsRow(md, "Table 3 (LQR-DMJLS)", d.published_lqr, d.published_nominal.lqr, paper.lqr_minimal_fraction,
                    paper.lqr_variable_fraction);
  PublishedGainsRow(md, "Table 5 (RR-DMJLS)", d.published_rr, d.published_nominal.rr, paper.rr_minimal_fraction,
                    paper.rr_variable_fraction);
  const double lqr = d.published_lqr.variable.per_mode_stable_fraction;
  const double rr = d.published_rr.variable.per_mode_stable_fraction;
  md << "\nOn our robot the Table 5 gains are per-mode stable in " << Percent(rr, 4)
     << " of the variable-impedance tests and the Table 3 gains in " << Percent(lqr, 4) << ": the paper's ordering "
     << "(RR-DMJLS more robust than LQR-DMJLS) " << (rr > lqr ? "holds" : "does not hold")
     << " here. With another robot the fractions change; the paper's robot constants are not in its text.\n\n";
}

// One metric of the four interaction runs; a diverged run says when.
void MetricRow(Markdown& md, const std::string& metric, const hri::PublishedNumber& paper,
               double hri::InteractionResult::*value, const ReproduceData& d, const std::string& note) {
  const double Ts = d.scenario->sample_time;
  const hri::InteractionResult& run = d.interaction;
  auto cell = [&](const hri::InteractionResult& r) { return MetricText(r.*value, r, Ts); };
  md << "| " << metric << " | " << Format(paper.value) << " | " << cell(run) << " | "
     << (run.finite ? Format(run.*value - paper.value, 4) : "—") << " | " << cell(d.interaction_other) << " | "
     << cell(d.interaction_lqr) << " | " << cell(d.interaction_lqr_other) << " | "
     << (run.finite && paper.WithinRounding(run.*value) ? "within rounding; " : "") << note << " |\n";
}

// Section 4: the interaction test of Section 6.1 and its metrics (eqs. 24-25).
void InteractionSection(Markdown& md, const ReproduceData& d, const hri::PublishedResults& paper) {
  const hri::Scenario& sc = *d.scenario;
  const auto& so = sc.simulation.options;
  const std::string primary = ToString(sc.impedance.reference);
  const std::string other = ToString(OtherReference(sc.impedance.reference));
  auto name = [](core::DesignMethod m) { return m == core::DesignMethod::kRobust ? "RR-DMJLS" : "LQR-DMJLS"; };
  md << "## 5. Interaction test (Section 6.1, Fig. 5)\n\n"
     << name(sc.simulation.controller) << " with K_v = " << Format(so.impedance.K_v)
     << ", B_v = " << Format(so.impedance.B_v) << " (paper: " << name(paper.interaction_controller)
     << ", K_v = " << Format(paper.interaction_K_v) << ", B_v = " << Format(paper.interaction_B_v)
     << "). Not in the paper, our choices (scenario `simulation:`): duration " << Format(so.duration)
     << " s, φ_d = " << Format(so.reference_amplitude) << " sin(2π·" << Format(so.reference_frequency)
     << " t) rad, τ_h = a_θ sin(2π·" << Format(so.human_frequency) << " t) N·m with a = [" << List(so.human_amplitude, 6)
     << "], modes drawn per 2 ms step from "
     << (so.mean_dwell.empty() ? std::string("the scenario's transition as it is")
                               : "the chain with the transition's jumps and mean dwell [" + List(so.mean_dwell, 6) +
                                     "] s (simulation.mean_dwell)")
     << " (seed " << so.seed << "), φ_m feedback "
     << (so.phi_m_feedback ? "on" : "off") << ". Mode occupancy"
     << (d.interaction_diagnosis.diverged
             ? " (over the " + Format(d.interaction_diagnosis.diverged_after, 4) + " s simulated before the run diverged, not the " +
                   Format(so.duration) + " s test)"
             : "")
     << ": ";
  for (std::size_t i = 0; i < d.interaction.mode_occupancy.size(); ++i)
    md << (i ? ", " : "") << "mode " << i + 1 << " " << Percent(d.interaction.mode_occupancy[i]);
  md << ".\n\n| metric (eqs. 24-25) | paper | ours (" << primary << ") | ours − paper | ours (" << other
     << ") | LQR-DMJLS (" << primary << ") | LQR-DMJLS (" << other << ") | note |\n|---|---:|---:|---:|---:|---:|---:|---|\n";
  const std::string sim_note = "reference trajectory, human torque and duration are not published (ours above)";
  MetricRow(md, "K_r [N m/rad]", paper.K_r, &hri::InteractionResult::K_r, d, sim_note);
  MetricRow(md, "B_r [N m s/rad]", paper.B_r, &hri::InteractionResult::B_r, d,
            sim_note + "; B_r is sensitive to the torque-tracking lag");
  const hri::InteractionDiagnosis& run = d.interaction_diagnosis;
  if (run.diverged)
    md << "\n**The primary interaction run diverged at t = " << Format(run.diverged_after, 3)
       << " s** (the closed loop is unstable with these gains); it has no K_r and B_r (null in results.json, "
          "with `diverged_at`).\n";
  auto rms = [&](const hri::InteractionResult& r) {
    return r.finite ? Format(r.torque_tracking_rms, 4) + " N·m" : MetricText(0.0, r, sc.sample_time);
  };
  md << "\nRMS torque tracking error τ_plat − τ_d: " << rms(d.interaction) << " (" << primary << "), "
     << rms(d.interaction_other) << " (" << other << ").\n\n";
}

// Section 5: uncontrollable modes and the nominal closed loops.
void StructureSection(Markdown& md, const ReproduceData& d) {
  md << "## 6. Structural facts\n\n";
  if (d.nominal.uncontrollable.empty()) {
    md << "No uncontrollable marginal eigenvalue found in the nominal (F_i, B_i) (PBH test).\n\n";
  } else {
    md << "Uncontrollable eigenvalues of the nominal model (PBH test; no gain can move them, so with K_v = B_v = 0 "
          "every closed loop has r_σ(A_i) = 1 exactly and the paper's \"≤ 1\" verdict is decided by the tolerance):\n\n";
    for (const auto& u : d.nominal.uncontrollable)
      md << "- mode " << u.mode + 1 << ": z = " << Format(u.eigenvalue.real(), 12)
         << (u.eigenvalue.imag() != 0.0 ? " + " + Format(u.eigenvalue.imag(), 6) + "i" : "") << " (rank margin "
         << Format(u.rank_margin, 3) << ")\n";
    md << "\n";
  }
  md << "Nominal closed loop without impedance: LQR r_σ(F_i + B_iK_i) = " << VerdictRadii(d.nominal.lqr.mode_verdict)
     << ", MSS radius r_σ(𝒯) (|λ|² scale) " << RadiusText(d.nominal.lqr.mean_square, 12) << "; RR r_σ = "
     << VerdictRadii(d.nominal.rr.mode_verdict) << ", MSS radius " << RadiusText(d.nominal.rr.mean_square, 12)
     << ".\n\n";
}

// Section 6: why the default reference conversion is `force`.
void ConversionSection(Markdown& md, const ReproduceData& d, const hri::PublishedResults& paper) {
  const bool force = d.scenario->impedance.reference == hri::ReferenceConversion::kForce;
  const double K_r_force = force ? d.interaction_lqr.K_r : d.interaction_lqr_other.K_r;
  const double K_r_torque = force ? d.interaction_lqr_other.K_r : d.interaction_lqr.K_r;
  const double fraction_force =
      force ? d.lqr.variable.per_mode_stable_fraction : d.lqr.variable_other.per_mode_stable_fraction;
  const double fraction_torque =
      force ? d.lqr.variable_other.per_mode_stable_fraction : d.lqr.variable.per_mode_stable_fraction;
  md << "## 7. Reference conversion: why `" << ToString(d.scenario->impedance.reference) << "` is the default\n\n"
     << "Eq. (15) feeds the impedance torque τ_d into the force loop as r = F_d. Read literally (`torque`) a torque "
        "[N·m] is used as a force [N]; `force` uses F_d = τ_d/𝒥, so that the platform torque 𝒥F_s tracks τ_d. "
        "Only `force` makes the interaction metrics mean what eqs. (24)-(25) say (K_r ≈ K_v): in the interaction "
        "test with LQR-DMJLS (independent of our RR uncertainty) K_r = "
     << Format(K_r_force, 5) << " with force versus " << Format(K_r_torque, 5) << " with torque (paper "
     << Format(paper.K_r.value) << " for K_v = " << Format(paper.interaction_K_v)
     << "). LQR-DMJLS variable-impedance per-mode stable fraction: force " << Percent(fraction_force) << ", torque "
     << Percent(fraction_torque) << " (paper " << Percent(paper.lqr_variable_fraction.value) << ").\n\n";
}

void UnknownAndFiles(Markdown& md, const hri::PublishedResults& paper, const std::vector<std::string>& figures) {
  md << "## 9. Not available in the paper's text\n\n";
  for (const auto& u : paper.unknown_here) md << "- " << u << "\n";
  md << "\n## Files\n\n- `results.json`, `scenario.yaml`, `data/*.csv` (figure data, full precision)\n";
  if (figures.empty()) {
    md << "- figures skipped (--no-figures)\n";
  } else {
    for (const auto& f : figures) md << "- `" << f << "`\n";
  }
}

// Fractions under both criteria and their sampling standard errors.
void FractionsJson(const hri::RobustnessResult& minimal, const hri::RobustnessResult& variable, nlohmann::json* r) {
  using core::StabilityCriterion;
  (*r)["minimal"] = minimal.per_mode_stable_fraction;
  (*r)["variable"] = variable.per_mode_stable_fraction;
  (*r)["mss_minimal"] = minimal.mss_stable_fraction;
  (*r)["mss_variable"] = variable.mss_stable_fraction;
  (*r)["standard_error"] = {
      {"minimal", hri::StableFractionStandardError(minimal, StabilityCriterion::kPerMode)},
      {"variable", hri::StableFractionStandardError(variable, StabilityCriterion::kPerMode)},
      {"mss_minimal", hri::StableFractionStandardError(minimal, StabilityCriterion::kMeanSquare)},
      {"mss_variable", hri::StableFractionStandardError(variable, StabilityCriterion::kMeanSquare)}};
}

nlohmann::json PublishedGainsJson(const ReproduceData& d) {
  if (!d.published_applicable) return nullptr;
  auto table = [](const PublishedGainsStudies& s, const hri::NominalClosedLoop& nominal) {
    nlohmann::json r;
    r["gains"] = GainsJson(s.K);
    FractionsJson(s.minimal, s.variable, &r);
    r["nominal_mode_radius"] = nominal.mode_radius;
    r["nominal_mss_radius"] = nominal.mss_radius;
    r["eigenvalue_fallbacks"] = s.minimal.fallbacks + s.variable.fallbacks;
    return r;
  };
  const hri::RobustnessResult& v = d.published_lqr.variable;
  return {{"lqr", table(d.published_lqr, d.published_nominal.lqr)},
          {"rr", table(d.published_rr, d.published_nominal.rr)},
          {"source", "Tables 3 (lqr) and 5 (rr) of the paper, on the scenario's robot"},
          {"reference", ToString(d.scenario->impedance.reference)},
          {"plants", v.plants},
          {"grid", {v.grid_K, v.grid_B}},
          {"path", "verdicts"}};
}

nlohmann::json ScoreboardJson(const ReproduceData& d, const hri::PublishedResults& paper) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ScoreRow& r : Scoreboard(d, paper))
    rows.push_back({{"number", r.number}, {"source", r.source}, {"paper", r.paper}, {"ours", r.ours},
                    {"verdict", ToString(r.verdict)}, {"detail", r.detail}, {"structural", r.structural},
                    {"structural_only", r.structural_only}});
  return rows;
}

// Seconds simulated before a run diverged; null when it did not.
nlohmann::json DivergedAt(const hri::InteractionResult& run, double sample_time) {
  if (run.finite) return nullptr;
  return hri::DiagnoseInteraction(run, sample_time).diverged_after;
}

nlohmann::json MetricsJson(const hri::InteractionResult& run, double sample_time) {
  return {{"K_r", run.K_r}, {"B_r", run.B_r}, {"diverged_at", DivergedAt(run, sample_time)}};
}

nlohmann::json StudiesJson(const ControllerStudies& s, const std::string& other) {
  nlohmann::json r;
  FractionsJson(s.minimal, s.variable, &r);
  r["variable_" + other] = s.variable_other.per_mode_stable_fraction;
  r["mss_variable_" + other] = s.variable_other.mss_stable_fraction;
  r["worst_radius"] = {{"minimal", s.minimal.worst_per_mode_radius},
                       {"variable", s.variable.worst_per_mode_radius},
                       {"mss_minimal", s.minimal.worst_mss_radius},
                       {"mss_variable", s.variable.worst_mss_radius}};
  r["details"] = {{"minimal", StudyJson(s.minimal, false)},
                  {"variable", StudyJson(s.variable, true)},
                  {"variable_" + other, StudyJson(s.variable_other, true)}};
  return r;
}

}  // namespace

hri::ReferenceConversion OtherReference(hri::ReferenceConversion reference) {
  return reference == hri::ReferenceConversion::kForce ? hri::ReferenceConversion::kTorque
                                                       : hri::ReferenceConversion::kForce;
}

std::string ReproduceReportMarkdown(const ReproduceData& d, const hri::PublishedResults& paper,
                                    const std::vector<std::string>& figures) {
  Markdown md;
  Header(md, d);
  ScoreboardSection(md, d, paper);
  InputsSection(md, *d.scenario, paper);
  GainsSection(md, d, paper);
  RobustnessSection(md, d, paper);
  PublishedGainsSection(md, d, paper);
  InteractionSection(md, d, paper);
  StructureSection(md, d);
  ConversionSection(md, d, paper);
  md << TunedDesignsMarkdown(d.tuned, d.lqr.variable.mss_stable_fraction, d.rr.variable.mss_stable_fraction);
  UnknownAndFiles(md, paper, figures);
  return md.str();
}

nlohmann::json ReproduceResultsJson(const ReproduceData& d, const hri::PublishedResults& paper) {
  const hri::Scenario& sc = *d.scenario;
  const hri::ReferenceConversion primary = sc.impedance.reference;
  const std::string other = ToString(OtherReference(primary));
  nlohmann::json j;
  j["lqr"] = {{"gains", GainsJson(d.design.lqr.K)},
              {"horizon", sc.lqr.horizon},
              {"termination", ToString(d.design.lqr.termination)},
              {"iterations", d.design.lqr.iterations}};
  nlohmann::json unc = nlohmann::json::array();
  for (const auto& u : d.design.uncertainty)
    unc.push_back({{"H", io::ToJson(u.H)}, {"E_F", io::ToJson(u.E_F)}, {"E_B", io::ToJson(u.E_B)}});
  j["rr"] = {{"gains", GainsJson(d.design.rr.K)},
             {"mu", sc.rr.mu},
             {"alpha", sc.rr.alpha},
             {"horizon", sc.lqr.horizon},
             {"uncertainty_source", sc.rr.derived ? "derived" : "explicit"},
             {"uncertainty", unc},
             {"termination", ToString(d.design.rr.termination)}};
  j["robustness"] = {{"lqr", StudiesJson(d.lqr, other)},
                     {"rr", StudiesJson(d.rr, other)},
                     {"reference", ToString(primary)},
                     {"criterion_of_fractions", "per_mode (paper eq. 19); mss_* = mean-square"},
                     {"tolerance", sc.robustness.tolerance},
                     {"seed", std::to_string(sc.robustness.seed)}};
  const double Ts = sc.sample_time;
  j["interaction"] = {{"K_r", d.interaction.K_r},
                      {"B_r", d.interaction.B_r},
                      {"diverged_at", DivergedAt(d.interaction, Ts)},
                      {"reference", ToString(primary)},
                      {"controller", ToString(sc.simulation.controller)},
                      {"torque_tracking_rms", d.interaction.torque_tracking_rms},
                      {"mode_occupancy", d.interaction.mode_occupancy},
                      {"finite", d.interaction.finite},
                      {other, MetricsJson(d.interaction_other, Ts)},
                      {"lqr", {{ToString(primary), MetricsJson(d.interaction_lqr, Ts)},
                               {other, MetricsJson(d.interaction_lqr_other, Ts)}}}};
  nlohmann::json unc_modes = nlohmann::json::array();
  for (const auto& u : d.nominal.uncontrollable)
    unc_modes.push_back({{"mode", u.mode + 1}, {"eigenvalue", u.eigenvalue.real()}, {"rank_margin", u.rank_margin}});
  j["uncontrollable_modes"] = unc_modes;
  j["tuned"] = TunedDesignsJson(d.tuned);
  j["published_gains"] = PublishedGainsJson(d);
  j["scoreboard"] = ScoreboardJson(d, paper);
  j["warnings"] = ReproduceWarnings(d);
  return j;
}

}  // namespace mjls::report
