#include "report_reproduce.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cli_support.h"
#include "report.h"

namespace mjls::apps {
namespace {

std::string Pct(double f) { return Format(100.0 * f, 5) + " %"; }

// Relative difference (ours − paper)/|paper|, as text.
std::string RelDiff(double ours, double paper) {
  if (paper == 0.0) return ours == 0.0 ? "0" : "n/a";
  return Format(100.0 * (ours - paper) / std::abs(paper), 3) + " %";
}

std::string Same(double ours, double paper, double rel = 1e-12) {
  return std::abs(ours - paper) <= rel * std::max(1.0, std::abs(paper)) ? "equal" : "DIFFERS";
}

const char* ConversionWhy(hri::ReferenceConversion r) {
  return r == hri::ReferenceConversion::kForce ? "F_d = tau_d / J (physically consistent)"
                                                : "F_d = tau_d (eq. 15 read literally: a torque used as a force)";
}

void GainTable(std::ostringstream& md, const char* title, const YAML::Node& published,
               const std::vector<Eigen::MatrixXd>& K, const std::string& note) {
  md << "### " << title << "\n\n"
     << "| mode | gain | paper | ours | ours − paper | relative |\n|---|---|---:|---:|---:|---:|\n";
  const char* names[] = {"K1", "K2", "K3", "K_int"};
  double worst = 0.0;
  for (std::size_t i = 0; i < K.size() && i < published.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      const double p = published[i][c].as<double>();
      const double o = K[i](0, c);
      worst = std::max(worst, std::abs(o - p) / std::max(std::abs(p), 1e-300));
      md << "| " << i + 1 << " | " << names[c] << " | " << Format(p, 6) << " | " << Format(o, 6) << " | "
         << Format(o - p, 4) << " | " << RelDiff(o, p) << " |\n";
    }
  }
  md << "\nLargest relative difference: " << Format(100.0 * worst, 3) << " %. " << note << "\n\n";
}

}  // namespace

std::string ReproduceReportMarkdown(const ReproduceData& d, const YAML::Node& paper,
                                    const std::vector<std::string>& figures) {
  const hri::Scenario& sc = *d.scenario;
  const hri::ReferenceConversion primary = sc.impedance.reference;
  const hri::ReferenceConversion other =
      primary == hri::ReferenceConversion::kForce ? hri::ReferenceConversion::kTorque : hri::ReferenceConversion::kForce;
  std::ostringstream md;
  md << "# mjls reproduce — report\n\n"
     << "Paper: *Complementary Stability of Markovian Systems: Series Elastic Actuators and Human-Robot "
        "Interaction* (Sections 5-6). Scenario: `"
     << d.scenario_name << "` (the effective values are in `scenario.yaml`). " << d.threads
     << " threads; computed in " << Format(d.seconds, 3) << " s.\n\n"
     << "Stability criteria, reported side by side everywhere: **per-mode** = max_i r_σ(A_i) ≤ 1 + tol (what the "
        "paper's eq. (19) computes); **mean-square (MSS)** = r_σ(𝒯) < 1 − tol (Costa, Fragoso & Marques 2005); tol = "
     << Format(sc.robustness.tolerance, 3)
     << ". Neither implies the other for a Markov jump system; the paper's published fractions are per-mode.\n\n";

  // --- Inputs.
  md << "## 1. Inputs taken from the paper\n\n| quantity | source | paper | ours | |\n|---|---|---|---|---|\n";
  md << "| T_s [s] | Section 5.2 | " << Format(paper["sample_time_s"].as<double>()) << " | " << Format(sc.sample_time)
     << " | " << Same(sc.sample_time, paper["sample_time_s"].as<double>()) << " |\n";
  const char* hn[] = {"J_h", "C_h", "K_h"};
  for (std::size_t i = 0; i < paper["human_modes"].size() && i < sc.human_modes.size(); ++i) {
    const double ours[] = {sc.human_modes[i].J_h, sc.human_modes[i].C_h, sc.human_modes[i].K_h};
    for (int k = 0; k < 3; ++k) {
      const double p = paper["human_modes"][i][hn[k]].as<double>();
      md << "| " << hn[k] << ", mode " << i + 1 << " | Table 1 | " << Format(p) << " | " << Format(ours[k]) << " | "
         << Same(ours[k], p) << " |\n";
    }
  }
  for (int i = 0; i < 2 && i < sc.transition.rows(); ++i)
    for (int j = 0; j < 2 && j < sc.transition.cols(); ++j) {
      const double p = paper["transition"][i][j].as<double>();
      md << "| p_" << i + 1 << j + 1 << " | Table 2 | " << Format(p) << " | " << Format(sc.transition(i, j)) << " | "
         << Same(sc.transition(i, j), p) << " |\n";
    }
  for (int k = 0; k < 4; ++k) {
    const double p = paper["lqr_design"]["Q_diag"][k].as<double>();
    md << "| Q_" << k + 1 << k + 1 << " | Table 2 | " << Format(p) << " | " << Format(sc.lqr.Q_diag(k)) << " | "
       << Same(sc.lqr.Q_diag(k), p) << " |\n";
  }
  md << "| R | Table 2 | " << Format(paper["lqr_design"]["R"].as<double>()) << " | " << Format(sc.lqr.R) << " | "
     << Same(sc.lqr.R, paper["lqr_design"]["R"].as<double>()) << " |\n";
  md << "| P_i(N) / I | Table 2 | " << Format(paper["lqr_design"]["terminal_P"].as<double>()) << " | "
     << Format(sc.lqr.terminal) << " | " << Same(sc.lqr.terminal, paper["lqr_design"]["terminal_P"].as<double>())
     << " |\n";
  const YAML::Node rob = paper["robustness"];
  md << "| plants per mode | Section 6 | " << rob["plants_per_mode"].as<int>() << " | " << sc.robustness.plants_per_mode
     << " | " << Same(sc.robustness.plants_per_mode, rob["plants_per_mode"].as<double>()) << " |\n";
  const double rs[] = {sc.robustness.relative_std.J_h, sc.robustness.relative_std.C_h, sc.robustness.relative_std.K_h};
  for (int k = 0; k < 3; ++k) {
    const double p = rob["relative_std"][hn[k]].as<double>();
    md << "| relative std of " << hn[k] << " | eq. (23) | " << Format(p) << " | " << Format(rs[k]) << " | "
       << Same(rs[k], p) << " |\n";
  }
  const YAML::Node vi = rob["variable_impedance"];
  md << "| K_v range | Section 6 | [" << vi["K_v"][0].as<double>() << ", " << vi["K_v"][1].as<double>() << "] | ["
     << sc.robustness.K_v[0] << ", " << sc.robustness.K_v[1] << "] | "
     << (sc.robustness.K_v[0] == vi["K_v"][0].as<double>() && sc.robustness.K_v[1] == vi["K_v"][1].as<double>() ? "equal" : "DIFFERS")
     << " |\n";
  md << "| B_v range | Section 6 | [" << vi["B_v"][0].as<double>() << ", " << vi["B_v"][1].as<double>() << "] | ["
     << sc.robustness.B_v[0] << ", " << sc.robustness.B_v[1] << "] | "
     << (sc.robustness.B_v[0] == vi["B_v"][0].as<double>() && sc.robustness.B_v[1] == vi["B_v"][1].as<double>() ? "equal" : "DIFFERS")
     << " |\n";
  md << "| ε | Section 6 | " << Format(vi["epsilon"].as<double>()) << " | " << Format(sc.impedance.epsilon) << " | "
     << Same(sc.impedance.epsilon, vi["epsilon"].as<double>()) << " |\n";
  md << "| K_v × B_v grid | not published | — | " << sc.robustness.grid[0] << " × " << sc.robustness.grid[1]
     << " (inclusive linspace) | our choice |\n";
  md << "| horizon N | not published | — | " << sc.lqr.horizon << " | our choice / calibrated |\n\n";

  // --- Gains.
  md << "## 2. Controller gains (u = K_i x, x = [Ḟ_s, F_s, φ_l, x_int])\n\n"
     << "The robot constants (Jutinico et al. 2017, Table I) are not in the paper; ours are documented in "
        "`scenario.yaml` (estimates, or fitted by `mjls calibrate` to Table 3). The published gains are rounded to "
        "two decimals.\n\n";
  GainTable(md, "LQR-DMJLS (Table 3)", paper["lqr_gains"], d.design.lqr.K,
            "Differences come from the robot constants (Table I unavailable) and the unpublished horizon N (the φ_l "
            "gain K3 depends on N: structural marginal mode, Section 5 below).");
  GainTable(md, "RR-DMJLS (Table 5)", paper["rr_gains"], d.design.rr.K,
            "Table 4 (H, E_F, E_B, μ) is unavailable: our uncertainty is " +
                std::string(sc.rr.derived ? "derived from the eq. (23) spread (DeriveSrparUncertainty — our method, not the paper's)"
                                          : "given explicitly in the scenario") +
                " with μ = " + Format(sc.rr.mu) + ", α = " + Format(sc.rr.alpha) +
                "; with one uncertainty row a large μ forces E_F + E_B K = 0, so these gains follow our bound, not "
                "Q and R.");
  {
    // Diagnose the structural effect of the uncertainty on the RR gains.
    bool no_integral = true;
    for (std::size_t i = 0; i < d.design.rr.K.size(); ++i)
      no_integral = no_integral && std::abs(d.design.rr.K[i](0, 3)) < 1e-3 * std::abs(d.design.lqr.K[i](0, 3));
    bool zero_columns = !d.design.uncertainty.empty();
    for (const auto& u : d.design.uncertainty)
      zero_columns = zero_columns && u.E_F.col(2).isZero(1e-12 * std::max(1.0, u.E_F.norm())) &&
                     u.E_F.col(3).isZero(1e-12 * std::max(1.0, u.E_F.norm()));
    if (no_integral)
      md << "**Our RR-DMJLS gains have no integral action (|K_int| < 0.1 % of LQR's).** "
         << (zero_columns
                 ? "The uncertainty's E_F has zero φ_l and x_int columns (the human parameters do not enter those "
                   "columns of F), so the robust penalty drives E_F + E_B K → 0, i.e. K3 = K_int = 0. The paper's "
                   "Table 5 (K_int = 80.98, 46.86) implies a Table 4 whose E_F has nonzero φ_l and x_int entries; "
                   "in the μ → ∞ limit E_F,i = −E_B,i K_i(Table 5) reproduces Table 5 exactly."
                 : "The robust penalty drives E_F + E_B K → 0.")
         << " This is why our RR robustness fractions and interaction test differ from the paper's.\n\n";
  }
  md << "Recursions: LQR " << ToString(d.design.lqr.termination) << " after " << d.design.lqr.iterations
     << " steps (relative gain change of the last step " << Format(d.design.lqr.gain_change, 3) << "); RR "
     << ToString(d.design.rr.termination) << " after " << d.design.rr.iterations
     << " steps (min rcond " << Format(d.design.rr.min_rcond, 3) << ").\n\n";

  // --- Robustness.
  const YAML::Node sf = rob["stable_fraction"];
  md << "## 3. Robustness (Section 6, Figs. 3-4)\n\n"
     << d.lqr.variable.plants << " perturbed plants (every mode perturbed independently, eq. 23, seed "
     << sc.robustness.seed << "); minimal impedance = 1 test per plant; variable impedance = "
     << d.lqr.variable.num_points() << " grid points per plant (" << d.lqr.variable.tests
     << " tests). Reference conversion of the main rows: **" << ToString(primary) << "** ("
     << ConversionWhy(primary) << ").\n\n"
     << "| controller, case | paper (per-mode) | ours per-mode | ours − paper | ours MSS | worst per-mode radius | worst MSS radius | note |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---|\n";
  auto row = [&](const std::string& name, double published, const hri::RobustnessResult& r, const std::string& note) {
    const double diff = r.per_mode_stable_fraction - published;
    md << "| " << name << " | " << Pct(published) << " | " << Pct(r.per_mode_stable_fraction) << " | "
       << Format(100.0 * diff, 4) << " pp | " << Pct(r.mss_stable_fraction) << " | "
       << Format(r.worst_per_mode_radius, 8) << " | " << Format(r.worst_mss_radius, 8) << " | "
       << (std::abs(diff) <= 0.005 ? "reproduces (within 0.5 pp)" : note) << " |\n";
  };
  const std::string grid_note =
      "depends on the robot constants (Table I) and on the unpublished K_v × B_v grid (ours " +
      std::to_string(sc.robustness.grid[0]) + " × " + std::to_string(sc.robustness.grid[1]) + ")";
  row("LQR-DMJLS, minimal", sf["lqr_minimal_impedance"].as<double>(), d.lqr.minimal,
      "per-mode radius is exactly 1 at K_v = 0 (marginal mode); the verdict hinges on the tolerance");
  row("LQR-DMJLS, variable (" + std::string(ToString(primary)) + ")", sf["lqr_variable_impedance"].as<double>(),
      d.lqr.variable, grid_note);
  row("LQR-DMJLS, variable (" + std::string(ToString(other)) + ")", sf["lqr_variable_impedance"].as<double>(),
      d.lqr.variable_other,
      other == hri::ReferenceConversion::kTorque
          ? "torque reference: the impedance feedback is multiplied by 𝒥 = " + Format(sc.robot.jacobian) +
                " relative to force (" + (sc.robot.jacobian < 1.0 ? "weaker" : "stronger") + " feedback); " + grid_note
          : grid_note);
  const bool rr_unstable_nominal =
      !d.nominal_radius[1].empty() &&
      !core::Assess(*std::max_element(d.nominal_radius[1].begin(), d.nominal_radius[1].end()),
                    core::StabilityCriterion::kPerMode, sc.robustness.tolerance)
           .stable;
  const std::string rr_note = rr_unstable_nominal
      ? "our RR gains (from our uncertainty bound, not Table 4; Section 2) already fail on the nominal plant"
      : "our RR uncertainty and μ are not the paper's Table 4";
  row("RR-DMJLS, minimal", sf["rr_minimal_impedance"].as<double>(), d.rr.minimal,
      rr_unstable_nominal ? rr_note : "per-mode radius is exactly 1 at K_v = 0 (marginal mode)");
  row("RR-DMJLS, variable (" + std::string(ToString(primary)) + ")", sf["rr_variable_impedance"].as<double>(),
      d.rr.variable, rr_note + "; " + grid_note);
  row("RR-DMJLS, variable (" + std::string(ToString(other)) + ")", sf["rr_variable_impedance"].as<double>(),
      d.rr.variable_other, rr_note);
  {
    // Mean-square radii within 1e-6 of 1 from below: marginal loops that the
    // strict "< 1 − tol" verdict calls unstable (the structural mode, DESIGN.md).
    auto marginal = [&](const hri::RobustnessResult& r) {
      long long n = 0;
      for (double x : r.mss_radius) n += x >= 1.0 - r.tolerance && x <= 1.0 + 1e-6;
      return n;
    };
    md << "\nMean-square radii in [1 − tol, 1 + 1e-6] (marginal: the structural z = 1 mode, judged unstable by the "
          "strict MSS criterion): LQR minimal "
       << marginal(d.lqr.minimal) << ", LQR variable " << marginal(d.lqr.variable) << ", RR minimal "
       << marginal(d.rr.minimal) << ", RR variable " << marginal(d.rr.variable) << " tests.\n";
  }
  md << "\nTests per-mode stable but not MSS / MSS but not per-mode stable: LQR variable " << d.lqr.variable.per_mode_only
     << " / " << d.lqr.variable.mss_only << "; RR variable " << d.rr.variable.per_mode_only << " / "
     << d.rr.variable.mss_only << "; LQR minimal " << d.lqr.minimal.per_mode_only << " / " << d.lqr.minimal.mss_only
     << "; RR minimal " << d.rr.minimal.per_mode_only << " / " << d.rr.minimal.mss_only << ".\n\n";
  // Where instability sits on the grid (the paper: "instability occurs for big values of B_v").
  {
    const auto& g = d.lqr.variable.grid;
    const int nB = d.lqr.variable.grid_B;
    md << "LQR-DMJLS, variable impedance (" << ToString(primary)
       << "): fraction of plants per-mode stable at each B_v (all K_v):\n\n| B_v |";
    for (int iB = 0; iB < nB; ++iB) md << " " << Format(d.lqr.variable.B_v_values[iB], 3) << " |";
    md << "\n|---|";
    for (int iB = 0; iB < nB; ++iB) md << "---:|";
    md << "\n| stable |";
    for (int iB = 0; iB < nB; ++iB) {
      double f = 0.0;
      for (int iK = 0; iK < d.lqr.variable.grid_K; ++iK) f += g[iK * nB + iB].per_mode_stable_fraction;
      md << " " << Format(100.0 * f / d.lqr.variable.grid_K, 4) << " % |";
    }
    md << "\n\n";
  }

  // --- Interaction.
  const YAML::Node it = paper["interaction_test"];
  const auto& so = sc.simulation.options;
  md << "## 4. Interaction test (Section 6.1, Fig. 5)\n\n"
     << ToString(sc.simulation.controller) << "-DMJLS with K_v = " << Format(so.impedance.K_v)
     << ", B_v = " << Format(so.impedance.B_v) << " (paper: " << it["controller"].as<std::string>()
     << ", K_v = " << it["K_v"].as<double>() << ", B_v = " << it["B_v"].as<double>()
     << "). Not in the paper, our choices (scenario `simulation:`): duration " << Format(so.duration)
     << " s, φ_d = " << Format(so.reference_amplitude) << " sin(2π·" << Format(so.reference_frequency)
     << " t) rad, τ_h = a_θ sin(2π·" << Format(so.human_frequency) << " t) N·m with a = [";
  for (std::size_t i = 0; i < so.human_amplitude.size(); ++i) md << (i ? ", " : "") << Format(so.human_amplitude[i]);
  md << "], one chain transition every " << Format(so.mode_period) << " s (seed " << so.seed << "), φ_m feedback "
     << (so.phi_m_feedback ? "on" : "off") << ". Mode occupancy: ";
  for (std::size_t i = 0; i < d.interaction.mode_occupancy.size(); ++i)
    md << (i ? ", " : "") << "mode " << i + 1 << " " << Pct(d.interaction.mode_occupancy[i]);
  md << ".\n\n| metric (eqs. 24-25) | paper | ours (" << ToString(primary) << ") | ours − paper | ours ("
     << ToString(other) << ") | LQR-DMJLS (" << ToString(primary) << ") | LQR-DMJLS ("
     << ToString(other) << ") | note |\n|---|---:|---:|---:|---:|---:|---:|---|\n";
  const std::string sim_note = "reference trajectory, human torque and duration are not published (ours above)";
  md << "| K_r [N m/rad] | " << Format(it["K_r"].as<double>()) << " | " << Format(d.interaction.K_r, 5) << " | "
     << Format(d.interaction.K_r - it["K_r"].as<double>(), 4) << " | " << Format(d.interaction_other.K_r, 5) << " | "
     << Format(d.interaction_lqr.K_r, 5) << " | " << Format(d.interaction_lqr_other.K_r, 5) << " | "
     << sim_note << " |\n";
  md << "| B_r [N m s/rad] | " << Format(it["B_r"].as<double>()) << " | " << Format(d.interaction.B_r, 5) << " | "
     << Format(d.interaction.B_r - it["B_r"].as<double>(), 4) << " | " << Format(d.interaction_other.B_r, 5) << " | "
     << Format(d.interaction_lqr.B_r, 5) << " | " << Format(d.interaction_lqr_other.B_r, 5) << " | "
     << sim_note << "; B_r is sensitive to the torque-tracking lag |\n";
  if (!d.interaction.finite)
    md << "\n**The primary interaction run diverged** after " << Format(d.interaction.time.size() * sc.sample_time, 4)
       << " s (the closed loop is unstable with these gains); K_r and B_r are not meaningful (null in results.json).\n";
  md << "\nRMS torque tracking error τ_plat − τ_d: " << Format(d.interaction.torque_tracking_rms, 4) << " N·m ("
     << ToString(primary) << "), " << Format(d.interaction_other.torque_tracking_rms, 4) << " N·m ("
     << ToString(other) << ")" << (d.interaction.finite ? "" : "; the primary run diverged") << ".\n\n";

  // --- Structure.
  md << "## 5. Structural facts\n\n";
  if (d.uncontrollable.empty()) {
    md << "No uncontrollable marginal eigenvalue found in the nominal (F_i, B_i) (PBH test).\n\n";
  } else {
    md << "Uncontrollable eigenvalues of the nominal model (PBH test; no gain can move them, so with K_v = B_v = 0 "
          "every closed loop has r_σ(A_i) = 1 exactly and the paper's \"≤ 1\" verdict is decided by the tolerance):\n\n";
    for (const auto& u : d.uncontrollable)
      md << "- mode " << u.mode + 1 << ": z = " << Format(u.eigenvalue.real(), 12)
         << (u.eigenvalue.imag() != 0.0 ? " + " + Format(u.eigenvalue.imag(), 6) + "i" : "") << " (rank margin "
         << Format(u.rank_margin, 3) << ")\n";
    md << "\n";
  }
  md << "Nominal closed loop without impedance: LQR r_σ(F_i + B_iK_i) = ";
  for (std::size_t i = 0; i < d.nominal_radius[0].size(); ++i) md << (i ? ", " : "") << Format(d.nominal_radius[0][i], 12);
  md << ", MSS radius " << Format(d.nominal_mss_radius[0], 12) << "; RR r_σ = ";
  for (std::size_t i = 0; i < d.nominal_radius[1].size(); ++i) md << (i ? ", " : "") << Format(d.nominal_radius[1][i], 12);
  md << ", MSS radius " << Format(d.nominal_mss_radius[1], 12) << ".\n\n";

  md << "## 6. Reference conversion: why `" << ToString(primary) << "` is the default\n\n"
     << "Eq. (15) feeds the impedance torque τ_d into the force loop as r = F_d. Read literally (`torque`) a torque "
        "[N·m] is used as a force [N]; `force` uses F_d = τ_d/𝒥, so that the platform torque 𝒥F_s tracks τ_d. "
        "Only `force` makes the interaction metrics mean what eqs. (24)-(25) say (K_r ≈ K_v): in the interaction "
        "test with LQR-DMJLS (independent of our RR uncertainty) K_r = "
     << Format(primary == hri::ReferenceConversion::kForce ? d.interaction_lqr.K_r : d.interaction_lqr_other.K_r, 5)
     << " with force versus " << Format(primary == hri::ReferenceConversion::kForce ? d.interaction_lqr_other.K_r : d.interaction_lqr.K_r, 5)
     << " with torque (paper " << Format(paper["interaction_test"]["K_r"].as<double>()) << " for K_v = "
     << Format(paper["interaction_test"]["K_v"].as<double>()) << "). LQR-DMJLS variable-impedance per-mode stable fraction: force "
     << Pct(primary == hri::ReferenceConversion::kForce ? d.lqr.variable.per_mode_stable_fraction : d.lqr.variable_other.per_mode_stable_fraction)
     << ", torque "
     << Pct(primary == hri::ReferenceConversion::kForce ? d.lqr.variable_other.per_mode_stable_fraction : d.lqr.variable.per_mode_stable_fraction)
     << " (paper " << Pct(paper["robustness"]["stable_fraction"]["lqr_variable_impedance"].as<double>()) << ").\n\n";

  md << "## 7. Not available in the paper's text\n\n";
  for (const auto& u : paper["unknown_here"]) md << "- " << u.as<std::string>() << "\n";
  md << "\n## Files\n\n- `results.json`, `scenario.yaml`, `data/*.csv` (figure data, full precision)\n";
  if (figures.empty()) {
    md << "- figures skipped (--no-figures)\n";
  } else {
    for (const auto& f : figures) md << "- `" << f << "`\n";
  }
  return md.str();
}

nlohmann::json ReproduceResultsJson(const ReproduceData& d) {
  const hri::Scenario& sc = *d.scenario;
  const hri::ReferenceConversion primary = sc.impedance.reference;
  const std::string other =
      ToString(primary == hri::ReferenceConversion::kForce ? hri::ReferenceConversion::kTorque
                                                                  : hri::ReferenceConversion::kForce);
  nlohmann::json j;
  j["lqr"] = {{"gains", GainsJson(d.design.lqr.K)},
              {"horizon", sc.lqr.horizon},
              {"termination", ToString(d.design.lqr.termination)},
              {"iterations", d.design.lqr.iterations}};
  nlohmann::json unc = nlohmann::json::array();
  for (const auto& u : d.design.uncertainty)
    unc.push_back({{"H", ToJson(u.H)}, {"E_F", ToJson(u.E_F)}, {"E_B", ToJson(u.E_B)}});
  j["rr"] = {{"gains", GainsJson(d.design.rr.K)},
             {"mu", sc.rr.mu},
             {"alpha", sc.rr.alpha},
             {"horizon", sc.lqr.horizon},
             {"uncertainty_source", sc.rr.derived ? "derived" : "explicit"},
             {"uncertainty", unc},
             {"termination", ToString(d.design.rr.termination)}};
  auto studies = [&](const ControllerStudies& s) {
    nlohmann::json r;
    r["minimal"] = s.minimal.per_mode_stable_fraction;
    r["variable"] = s.variable.per_mode_stable_fraction;
    r["mss_minimal"] = s.minimal.mss_stable_fraction;
    r["mss_variable"] = s.variable.mss_stable_fraction;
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
  };
  j["robustness"] = {{"lqr", studies(d.lqr)},
                     {"rr", studies(d.rr)},
                     {"reference", ToString(primary)},
                     {"criterion_of_fractions", "per_mode (paper eq. 19); mss_* = mean-square"},
                     {"tolerance", sc.robustness.tolerance},
                     {"seed", std::to_string(sc.robustness.seed)}};
  j["interaction"] = {{"K_r", d.interaction.K_r},
                      {"B_r", d.interaction.B_r},
                      {"reference", ToString(primary)},
                      {"controller", ToString(sc.simulation.controller)},
                      {"torque_tracking_rms", d.interaction.torque_tracking_rms},
                      {"mode_occupancy", d.interaction.mode_occupancy},
                      {"finite", d.interaction.finite},
                      {other, {{"K_r", d.interaction_other.K_r}, {"B_r", d.interaction_other.B_r}}},
                      {"lqr", {{ToString(primary), {{"K_r", d.interaction_lqr.K_r}, {"B_r", d.interaction_lqr.B_r}}},
                               {other, {{"K_r", d.interaction_lqr_other.K_r}, {"B_r", d.interaction_lqr_other.B_r}}}}}};
  nlohmann::json unc_modes = nlohmann::json::array();
  for (const auto& u : d.uncontrollable)
    unc_modes.push_back({{"mode", u.mode + 1}, {"eigenvalue", u.eigenvalue.real()}, {"rank_margin", u.rank_margin}});
  j["uncontrollable_modes"] = unc_modes;
  j["seconds"] = d.seconds;
  j["threads"] = d.threads;
  return j;
}

}  // namespace mjls::apps
