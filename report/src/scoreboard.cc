// The scoreboard that opens report.md: every published number, ours, and a
// verdict; and the warnings a reader must not miss.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mjls/core/stability.h"
#include "mjls/hri/diagnosis.h"
#include "mjls/report/report.h"
#include "mjls/report/reproduce.h"

namespace mjls::report {
namespace {

// The inputs the paper's text omits (DESIGN.md), as the scoreboard names them.
const char* kRobot = "Table I (robot constants)";
const char* kTable4 = "Table 4 (RR uncertainty and μ)";
const char* kHorizon = "N (horizon)";
const char* kGrid = "the K_v × B_v grid";
const char* kTrajectory = "the test's φ_d, τ_h and duration";

// A published number with the digits it was printed with ("−5.60", "147.0");
// `percent`: a fraction printed as a percentage (0.4916 → "49.16 %").
std::string Printed(const hri::PublishedNumber& p, bool percent = false) {
  const double scale = percent ? 100.0 : 1.0;
  const int decimals = std::max(0, static_cast<int>(std::lround(-std::log10(2.0 * p.half_unit * scale))));
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, p.value * scale);
  return std::string(text) + (percent ? " %" : "");
}

std::string Needs(const std::vector<const char*>& missing) {
  std::string text = "needs ";
  for (std::size_t k = 0; k < missing.size(); ++k)
    text += (k == 0 ? "" : k + 1 == missing.size() ? " and " : ", ") + std::string(missing[k]);
  return text;
}

// A number that differs: not reproducible when it depends on an input the text omits.
ScoreRow Differing(ScoreRow row, const std::string& difference, const std::vector<const char*>& missing) {
  row.verdict = missing.empty() ? ScoreVerdict::kDiffers : ScoreVerdict::kNotReproducible;
  row.detail = missing.empty() ? difference : Needs(missing) + "; " + difference;
  return row;
}

void GainRows(const char* controller, const char* table, const std::vector<std::vector<hri::PublishedNumber>>& published,
              const std::vector<Eigen::MatrixXd>& K, const std::vector<const char*>& missing,
              std::vector<ScoreRow>* rows) {
  const char* names[] = {"K1", "K2", "K3", "K_int"};
  for (std::size_t i = 0; i < published.size() && i < K.size(); ++i) {
    for (std::size_t c = 0; c < published[i].size() && c < 4; ++c) {
      const hri::PublishedNumber& p = published[i][c];
      const double ours = K[i](0, static_cast<Eigen::Index>(c));
      ScoreRow row{std::string(controller) + " " + names[c] + ", mode " + std::to_string(i + 1), table,
                   Printed(p), Format(ours, 5), ScoreVerdict::kReproduced,
                   "within rounding: " + MarginText(ours - p.value, p.half_unit)};
      rows->push_back(p.WithinRounding(ours) ? row : Differing(row, "ours − paper = " + Format(ours - p.value, 3),
                                                               missing));
    }
  }
}

void FractionRow(const std::string& number, const hri::PublishedNumber& published, int published_plants,
                 const hri::RobustnessResult& ours, const std::vector<const char*>& missing, const ReproduceData& d,
                 std::vector<ScoreRow>* rows) {
  const hri::FractionComparison c = hri::CompareFraction(ours, core::StabilityCriterion::kPerMode, published,
                                                         published_plants, d.diagnosis_options);
  const std::string difference = "ours − paper = " + Format(100.0 * c.difference, 3) + " pp";
  const std::string sampling = Format(d.diagnosis_options.sampling_sigmas) + " standard errors: " +
                               Format(100.0 * d.diagnosis_options.sampling_sigmas * c.standard_error, 2) + " pp";
  ScoreRow row{number, "Section 6", Printed(published, true), Percent(c.ours, 4), ScoreVerdict::kReproduced,
               difference + ", within rounding and sampling error (" + sampling + ")"};
  if (!c.agrees) row = Differing(row, difference + " (" + sampling + ")", missing);
  const hri::VerdictCounts& v = ours.per_mode_verdicts;
  if (v.structural > 0) {
    row.structural = true;
    row.ours += " (S)";
    row.detail += "; (S): " + std::to_string(v.structural) + " of its " + std::to_string(v.stable + v.structural) +
                  " per-mode stable tests are marginal (structural z = 1: radius 1 up to rounding, stable under "
                  "the paper's <= 1 only)";
  }
  // Reproduced only by the structural tests: with them counted not stable (the strict "< 1"), the
  // same rounding and sampling band (c.standard_error, of the fraction with them) rejects it.
  if (row.verdict == ScoreVerdict::kReproduced && v.structural > 0 && ours.tests > 0) {
    const double strict = static_cast<double>(v.stable) / static_cast<double>(ours.tests);
    const double band = published.half_unit * (1.0 + 1e-12) + d.diagnosis_options.sampling_sigmas * c.standard_error;
    if (std::abs(strict - published.value) > band) {
      row.structural_only = true;
      row.detail += "; holds only by them: counted not stable, ours would be " + Percent(strict, 4) +
                    " (ours − paper = " + Format(100.0 * (strict - published.value), 3) + " pp)";
    }
  }
  if (v.undecided > 0) row.detail += "; " + std::to_string(v.undecided) + " tests undecided in double precision";
  rows->push_back(row);
}

void MetricRow(const std::string& number, const hri::PublishedNumber& published, double ours,
               const hri::InteractionResult& run, const ReproduceData& d, std::vector<ScoreRow>* rows) {
  const double Ts = d.scenario->sample_time;
  const std::vector<const char*> missing = {kRobot, kTable4, kHorizon, kTrajectory};
  ScoreRow row{number, "Section 6.1", Printed(published), MetricText(ours, run, Ts),
               ScoreVerdict::kReproduced, "within rounding: " + MarginText(ours - published.value, published.half_unit)};
  if (!run.finite) {
    row.verdict = ScoreVerdict::kNotReproducible;
    row.detail = Needs(missing) + "; our run diverged (no metric)";
  } else if (!published.WithinRounding(ours)) {
    row = Differing(row, "ours − paper = " + Format(ours - published.value, 3), missing);
  }
  rows->push_back(row);
}

// "mode 2 r_σ = 1.194, unstable" for every mode of `loop` that is not per-mode stable.
std::string UnstableModes(const hri::NominalClosedLoop& loop) {
  std::string text;
  for (std::size_t i = 0; i < loop.mode_verdict.size(); ++i)
    if (!loop.mode_verdict[i].stable)
      text += (text.empty() ? "" : ", ") + std::string("mode ") + std::to_string(i + 1) + " r_σ(F_" +
              std::to_string(i + 1) + " + B_" + std::to_string(i + 1) + "K_" + std::to_string(i + 1) +
              ") = " + RadiusText(loop.mode_verdict[i]) + ", " + core::ToString(loop.mode_verdict[i].verdict);
  return text;
}

void NominalWarning(const std::string& name, const hri::NominalClosedLoop& loop, std::vector<std::string>* warnings) {
  if (loop.mode_radius.empty()) return;
  const std::string modes = UnstableModes(loop);
  if (!modes.empty()) {
    warnings->push_back(name + " does not stabilize its own nominal plant: " + modes);
  } else if (!loop.mean_square.stable) {
    warnings->push_back(name + " is not mean-square stable on its own nominal plant: r_σ(𝒯) = " +
                        RadiusText(loop.mean_square, 6) + " (|λ|² scale)");
  }
}

void DivergedWarning(const std::string& name, const hri::InteractionResult& run, double sample_time,
                     std::vector<std::string>* warnings) {
  if (run.finite) return;
  warnings->push_back("the interaction test with " + name + " " + MetricText(0.0, run, sample_time) +
                      " (K_r and B_r are null in results.json)");
}

}  // namespace

const char* ToString(ScoreVerdict verdict) {
  switch (verdict) {
    case ScoreVerdict::kReproduced: return "reproduced";
    case ScoreVerdict::kDiffers: return "differs";
    case ScoreVerdict::kNotReproducible: return "not reproducible from the text";
  }
  return "?";
}

std::string MarginText(double difference, double bound) {
  // The digits of |difference| grow until its printed value is on its side of the bound.
  const double a = std::abs(difference);
  int digits = 3;
  auto printed = [&](int k) { return std::stod(Format(a, k)); };
  while (digits < 17 && (a < bound ? printed(digits) >= bound : a > bound ? printed(digits) <= bound : false))
    ++digits;
  return "ours − paper = " + std::string(difference < 0 ? "-" : "") + Format(a, digits) + " of ±" + Format(bound);
}

std::string MetricText(double value, const hri::InteractionResult& run, double sample_time, int digits) {
  if (run.finite) return Format(value, digits);
  return "diverged at t = " + Format(hri::DiagnoseInteraction(run, sample_time).diverged_after, 3) + " s";
}

std::vector<ScoreRow> Scoreboard(const ReproduceData& d, const hri::PublishedResults& paper) {
  std::vector<ScoreRow> rows;
  GainRows("LQR", "Table 3", paper.lqr_gains, d.design.lqr.K, {kRobot, kHorizon}, &rows);
  GainRows("RR", "Table 5", paper.rr_gains, d.design.rr.K, {kRobot, kTable4, kHorizon}, &rows);
  const int n = paper.plants_per_mode;
  FractionRow("LQR stable fraction, minimal impedance", paper.lqr_minimal_fraction, n, d.lqr.minimal,
              {kRobot, kHorizon}, d, &rows);
  FractionRow("LQR stable fraction, variable impedance", paper.lqr_variable_fraction, n, d.lqr.variable,
              {kRobot, kHorizon, kGrid}, d, &rows);
  FractionRow("RR stable fraction, minimal impedance", paper.rr_minimal_fraction, n, d.rr.minimal,
              {kRobot, kTable4, kHorizon}, d, &rows);
  FractionRow("RR stable fraction, variable impedance", paper.rr_variable_fraction, n, d.rr.variable,
              {kRobot, kTable4, kHorizon, kGrid}, d, &rows);
  // The same claims tested with the paper's own gains (report section 4): only the robot is ours.
  if (d.published_applicable) {
    FractionRow("LQR stable fraction, minimal, Table 3 gains on our robot", paper.lqr_minimal_fraction, n,
                d.published_lqr.minimal, {kRobot}, d, &rows);
    FractionRow("LQR stable fraction, variable, Table 3 gains on our robot", paper.lqr_variable_fraction, n,
                d.published_lqr.variable, {kRobot, kGrid}, d, &rows);
    FractionRow("RR stable fraction, minimal, Table 5 gains on our robot", paper.rr_minimal_fraction, n,
                d.published_rr.minimal, {kRobot}, d, &rows);
    FractionRow("RR stable fraction, variable, Table 5 gains on our robot", paper.rr_variable_fraction, n,
                d.published_rr.variable, {kRobot, kGrid}, d, &rows);
  }
  MetricRow("K_r [N m/rad]", paper.K_r, d.interaction.K_r, d.interaction, d, &rows);
  MetricRow("B_r [N m s/rad]", paper.B_r, d.interaction.B_r, d.interaction, d, &rows);
  return rows;
}

std::string ScoreboardSummary(const std::vector<ScoreRow>& rows) {
  auto count = [&](ScoreVerdict v) {
    return std::count_if(rows.begin(), rows.end(), [v](const ScoreRow& r) { return r.verdict == v; });
  };
  const auto structural_only =
      std::count_if(rows.begin(), rows.end(), [](const ScoreRow& r) { return r.structural_only; });
  std::string text = std::to_string(count(ScoreVerdict::kReproduced)) + " of " + std::to_string(rows.size()) +
                     " comparisons reproduced" +
                     (structural_only > 0 ? " (" + std::to_string(structural_only) +
                                                " of them only by the structural z = 1 mode, marked **S only**)"
                                          : "") +
                     ", " + std::to_string(count(ScoreVerdict::kNotReproducible)) + " not reproducible from the text";
  if (const auto differs = count(ScoreVerdict::kDiffers)) text += ", " + std::to_string(differs) + " differ";
  return text;
}

std::vector<std::string> ReproduceWarnings(const ReproduceData& d) {
  const hri::Scenario& sc = *d.scenario;
  std::vector<std::string> warnings;
  NominalWarning("LQR-DMJLS (our design)", d.nominal.lqr, &warnings);
  NominalWarning("RR-DMJLS (our design)", d.nominal.rr, &warnings);
  const std::string primary = ToString(sc.impedance.reference);
  const std::string other = ToString(OtherReference(sc.impedance.reference));
  const std::string controller = sc.simulation.controller == core::DesignMethod::kRobust ? "RR-DMJLS" : "LQR-DMJLS";
  DivergedWarning(controller + " (" + primary + " reference)", d.interaction, sc.sample_time, &warnings);
  DivergedWarning(controller + " (" + other + " reference)", d.interaction_other, sc.sample_time, &warnings);
  DivergedWarning("LQR-DMJLS (" + primary + " reference)", d.interaction_lqr, sc.sample_time, &warnings);
  DivergedWarning("LQR-DMJLS (" + other + " reference)", d.interaction_lqr_other, sc.sample_time, &warnings);
  return warnings;
}

}  // namespace mjls::report
