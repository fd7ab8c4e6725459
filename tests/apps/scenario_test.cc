// Tests of io/include/mjls/io/scenario_file.h and io/include/mjls/io/paper_results_file.h: the embedded default, validation errors naming
// the key, and the effective-scenario round trip.

#include "file_formats.h"

#include <gtest/gtest.h>

#include "test_utils.h"

namespace mjls::apps {
namespace {

YAML::Node Default() { return YAML::Load(DefaultScenarioText()); }

// Expects ParseScenario to throw std::invalid_argument whose message contains `text`.
void ExpectRejected(const YAML::Node& root, const std::string& text) {
  try {
    (void)ParseScenario(root);
    ADD_FAILURE() << "accepted; expected an error containing '" << text << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(ScenarioFile, EmbeddedDefaultHasThePaperInputs) {
  const hri::Scenario sc = LoadScenario("");
  EXPECT_EQ(sc.sample_time, 0.002);
  ASSERT_EQ(sc.human_modes.size(), 2u);
  EXPECT_EQ(sc.human_modes[0].K_h, 200.0);
  EXPECT_EQ(sc.human_modes[1].J_h, 0.02);
  EXPECT_EQ(sc.transition(0, 1), 0.4);
  ASSERT_EQ(sc.lqr.Q_diag.size(), 1u);
  EXPECT_EQ(sc.lqr.Q_diag[0](3), 1e7);
  EXPECT_EQ(sc.robustness.plants_per_mode, 1000);
  EXPECT_EQ(sc.robustness.relative_std.J_h, 0.08);
  EXPECT_EQ(sc.impedance.epsilon, 0.03);
  EXPECT_EQ(sc.impedance.reference, hri::ReferenceConversion::kForce);
  EXPECT_EQ(sc.simulation.options.impedance.K_v, 50.0);
  EXPECT_EQ(sc.simulation.controller, core::DesignMethod::kRobust);
  EXPECT_FALSE(PaperResultsText().empty());
  EXPECT_EQ(PaperResults().lqr_variable_fraction.value, 0.4916);
}

TEST(ScenarioFile, EmitRoundTripsAtFullPrecision) {
  YAML::Node root = Default();
  root["robot"]["K_s"] = 123456.78901234567;
  root["rr"]["uncertainty"] = YAML::Load("[{H: [[1], [0], [0], [0]], E_F: [[0.1, 0.2, 0, 0]], E_B: [[0.3]]},"
                                         " {H: [[0.5], [0], [0], [0]], E_F: [[0, 0.1, 0, 0]], E_B: [[1e-7]]}]");
  const hri::Scenario a = ParseScenario(root);
  const hri::Scenario b = ParseScenario(YAML::Load(EmitScenario(a)));
  EXPECT_EQ(b.robot.K_s, 123456.78901234567);
  EXPECT_EQ(b.lqr.horizon, a.lqr.horizon);
  EXPECT_EQ(b.robustness.seed, a.robustness.seed);
  EXPECT_EQ(b.robustness.grid[0], a.robustness.grid[0]);
  ASSERT_FALSE(b.rr.derived);
  EXPECT_EQ(b.rr.matrices[1].E_B(0, 0), 1e-7);
  EXPECT_EQ(b.simulation.options.human_amplitude, a.simulation.options.human_amplitude);
  EXPECT_EQ(b.simulation.options.initial_mode, a.simulation.options.initial_mode);
  EXPECT_EQ(EmitScenario(b), EmitScenario(a));
  // Shortest exact decimals, not %.17g noise.
  const std::string text = EmitScenario(ParseScenario(Default()));
  EXPECT_NE(text.find("epsilon: 0.03\n"), std::string::npos) << text;
  EXPECT_NE(text.find("transition: [[0.6, 0.4], [0.4, 0.6]]"), std::string::npos) << text;
  YAML::Node with_bound = Default();
  with_bound["rr"]["bound"] = YAML::Load("{rank_H: 2, rank_E: 3, coverage: 0.99}");
  const hri::Scenario c = ParseScenario(with_bound);
  const hri::Scenario d = ParseScenario(YAML::Load(EmitScenario(c)));
  EXPECT_TRUE(d.rr.has_bound);
  EXPECT_EQ(d.rr.bound.rank_E, 3);
  EXPECT_EQ(d.rr.bound.coverage, 0.99);
}

TEST(ScenarioFile, ErrorsNameTheKey) {
  YAML::Node r = Default();
  r["robot"].remove("J_plat");
  ExpectRejected(r, "robot.J_plat: missing required key");
  r = Default();
  r["robot"]["J_plat"] = -0.05;
  ExpectRejected(r, "robot.J_plat: expected a positive number");
  r = Default();
  r["transition"] = YAML::Load("[[0.6, 0.5], [0.4, 0.6]]");
  ExpectRejected(r, "transition");
  r = Default();
  r["robustness"]["grid"] = YAML::Load("[]");
  ExpectRejected(r, "robustness.grid: expected two integers >= 1");
  r = Default();
  r["robustness"]["grid"] = YAML::Load("[11, 0]");
  ExpectRejected(r, "robustness.grid: expected two integers >= 1");
  r = Default();
  r["robustness"]["grid"] = YAML::Load("[11, 2.5]");
  ExpectRejected(r, "robustness.grid: expected two integers >= 1");
  r = Default();
  r["impedance"]["reference"] = "newton";
  ExpectRejected(r, "impedance.reference: expected torque or force");
  r = Default();
  r["human_modes"][1]["J_h"] = 0.0;
  ExpectRejected(r, "human_modes[2].J_h");
  r = Default();
  r["robustness"]["B_v"] = YAML::Load("[20, 0]");
  ExpectRejected(r, "robustness.B_v");
  r = Default();
  r["lqr"]["horizon"] = 0;
  ExpectRejected(r, "lqr.horizon");
  r = Default();
  r["rr"]["uncertainty"] = "guessed";
  ExpectRejected(r, "rr.uncertainty");
  r = Default();
  r["rr"]["bound"] = YAML::Load("{rank_E: 0}");
  ExpectRejected(r, "rr.bound");
  r = Default();
  r["rr"]["bound"] = YAML::Load("{rank_Q: 1}");
  ExpectRejected(r, "rr.bound.rank_Q: unknown key");
  r = Default();
  r["robustness"]["grd"] = 3;
  ExpectRejected(r, "robustness.grd: unknown key");
}

TEST(ScenarioFile, RobotOnlyFileIsEnoughForTheRobotLoader) {
  const YAML::Node root = YAML::Load(
      "robot: {K_s: 1.0e5, jacobian: 0.1, J_plat: 0.05, C_plat: 0.5, J_m: 1.0e-5, C_m: 0.0, J_p: 1.0e-6, C_p: 0.0,"
      " N_p: 1.0, rho: 1000.0}\n");
  const hri::RobotParameters r = ParseRobot(root["robot"]);
  EXPECT_EQ(r.rho, 1000.0);
  EXPECT_THROW((void)ParseScenario(root), std::invalid_argument);  // the full loader needs the rest
  EXPECT_GT(LoadScenarioRobot("").K_s, 0.0);
}

// The embedded reference/paper_results.yaml keeps each number's printed
// precision (Table 3's "-5.60" is 2 decimals, "239.8" one).
TEST(PaperResultsFile, EmbeddedTablesKeepTheirPrintedPrecision) {
  const hri::PublishedResults& p = PaperResults();
  ASSERT_EQ(p.lqr_gains.size(), 2u);
  ASSERT_EQ(p.lqr_gains[0].size(), 4u);
  EXPECT_DOUBLE_EQ(p.lqr_gains[0][1].value, -5.60);
  EXPECT_DOUBLE_EQ(p.lqr_gains[0][1].half_unit, 0.005);
  EXPECT_DOUBLE_EQ(p.lqr_gains[0][3].half_unit, 0.05);
  EXPECT_DOUBLE_EQ(p.rr_gains[1][3].value, 46.86);
  EXPECT_DOUBLE_EQ(p.lqr_variable_fraction.value, 0.4916);
  EXPECT_DOUBLE_EQ(p.lqr_variable_fraction.half_unit, 0.00005);
  EXPECT_DOUBLE_EQ(p.K_r.value, 49.47);
  EXPECT_EQ(p.human_modes.size(), 2u);
  EXPECT_DOUBLE_EQ(p.human_modes[1].K_h, 20.0);
  EXPECT_EQ(p.interaction_controller, core::DesignMethod::kRobust);
}

TEST(PaperResultsFile, ErrorsNameTheKey) {
  YAML::Node root = YAML::Load(PaperResultsText());
  root["lqr_gains"][0][2] = "x0.3";
  try {
    (void)ParsePaperResults(root);
    ADD_FAILURE() << "accepted a non-number";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lqr_gains[1][3]"), std::string::npos) << e.what();
  }
}


// Reordering modes moves every per-mode key with its mode (identify renumbers
// decoded modes by K_h; the human torque used to stay with the old number).
TEST(ScenarioModes, PermutingModesMovesEveryPerModeKeyTogether) {
  YAML::Node sc = Default();
  sc["transition"] = YAML::Load("[[0.9, 0.1], [0.3, 0.7]]");
  sc["simulation"]["initial_mode"] = 1;
  sc["simulation"]["human_torque"]["amplitude"] = YAML::Load("[2.0, 0.5]");
  sc["rr"]["uncertainty"] = YAML::Load(
      "[{H: [[0], [0], [0], [1]], E_F: [[1, 0, 0, 0]], E_B: [[0.1]]}, "
      "{H: [[0], [0], [0], [2]], E_F: [[2, 0, 0, 0]], E_B: [[0.2]]}]");
  sc["lqr"]["Q_diag"] = YAML::Load("[[1, 250, 1, 1e7], [2, 500, 3, 2e7]]");
  sc["lqr"]["R"] = YAML::Load("[0.5, 0.25]");
  const hri::Scenario before = ParseScenario(sc);
  const hri::Scenario after = ParseScenario(PermuteScenarioModes(sc, {1, 0}));
  for (int k = 0; k < 2; ++k) {
    const int old = 1 - k;
    EXPECT_EQ(after.human_modes[k].K_h, before.human_modes[old].K_h);
    EXPECT_EQ(after.simulation.options.human_amplitude[k], before.simulation.options.human_amplitude[old]);
    EXPECT_EQ(after.rr.matrices[k].E_B(0, 0), before.rr.matrices[old].E_B(0, 0));
    EXPECT_EQ(after.lqr.Q_diag[k], before.lqr.Q_diag[old]);
    EXPECT_EQ(after.lqr.R[k], before.lqr.R[old]);
    for (int j = 0; j < 2; ++j) EXPECT_EQ(after.transition(k, j), before.transition(old, 1 - j));
  }
  EXPECT_EQ(after.simulation.options.initial_mode, 1);  // 0-based: the old mode 1 is now mode 2
  // The identity leaves the file as it was.
  EXPECT_EQ(EmitScenario(ParseScenario(PermuteScenarioModes(sc, {0, 1}))), EmitScenario(before));
  // With another number of modes the per-mode keys go, and say so.
  std::vector<std::string> dropped;
  const YAML::Node without = DropPerModeScenarioKeys(sc, &dropped);
  EXPECT_EQ(dropped, (std::vector<std::string>{"rr.uncertainty", "lqr.Q_diag (mode 1's kept for every mode)",
                                               "lqr.R (mode 1's kept for every mode)", "simulation.initial_mode",
                                               "simulation.human_torque.amplitude"}));
  EXPECT_FALSE(without["simulation"]["initial_mode"]);
  EXPECT_EQ(without["lqr"]["Q_diag"].size(), 4u);
  EXPECT_EQ(without["lqr"]["R"].as<double>(), 0.5);
  EXPECT_TRUE(sc["simulation"]["initial_mode"]);  // the input is not changed
  // Four modes: one Q_diag for every mode has four entries too, and stays as it is.
  const YAML::Node four = YAML::Load("{human_modes: [{K_h: 1}, {K_h: 2}, {K_h: 3}, {K_h: 4}], "
                                     "lqr: {Q_diag: [1, 2, 3, 4], R: [1, 2, 3, 4]}, "
                                     "robustness: {human_distribution: [{mean: 1}, {mean: 2}, {mean: 3}, {mean: 4}]}}");
  const YAML::Node reversed = PermuteScenarioModes(four, {3, 2, 1, 0});
  EXPECT_EQ(reversed["robustness"]["human_distribution"][0]["mean"].as<double>(), 4.0);
  dropped.clear();
  EXPECT_FALSE(DropPerModeScenarioKeys(four, &dropped)["robustness"]["human_distribution"]);
  EXPECT_EQ(reversed["lqr"]["Q_diag"][0].as<double>(), 1.0);
  EXPECT_EQ(reversed["lqr"]["R"][0].as<double>(), 4.0);
}

// lqr.Q_diag and lqr.R per mode (MJLS weights Q_i, R_i): read, validated against the modes, written back in the
// form they were given, and designed with (hri::Weights).
TEST(ScenarioFile, WeightsPerModeAreReadWrittenAndDesignedWith) {
  YAML::Node root = Default();
  root["lqr"]["Q_diag"] = YAML::Load("[[1, 250, 1, 1e7], [1, 250, 1, 1e5]]");
  root["lqr"]["R"] = YAML::Load("[0.5, 2]");
  const hri::Scenario sc = ParseScenario(root);
  ASSERT_EQ(sc.lqr.Q_diag.size(), 2u);
  EXPECT_EQ(sc.lqr.ModeQDiag(1)(3), 1e5);
  EXPECT_EQ(sc.lqr.ModeR(1), 2.0);
  const std::string text = EmitScenario(sc);
  EXPECT_NE(text.find("Q_diag:\n    - [1, 250, 1, 10000000]\n    - [1, 250, 1, 100000]"), std::string::npos) << text;
  EXPECT_EQ(EmitScenario(ParseScenario(YAML::Load(text))), text);
  const core::QuadraticWeights w = hri::Weights(sc);
  EXPECT_EQ(w.Q(1)(3, 3), 1e5);
  EXPECT_EQ(w.Q(0)(3, 3), 1e7);
  EXPECT_EQ(w.R(1)(0, 0), 2.0);
  // Mode 2's own weights change mode 2's gain; the same weights in both forms give the same gains.
  const hri::Scenario shared = LoadScenario("");
  hri::Scenario same = shared;
  same.lqr.Q_diag = {shared.lqr.Q_diag[0], shared.lqr.Q_diag[0]};
  same.lqr.R = {shared.lqr.R[0], shared.lqr.R[0]};
  const auto gains = [](const hri::Scenario& s) { return hri::DesignControllers(s, false).lqr.K; };
  EXPECT_EQ(gains(same), gains(shared));
  EXPECT_NE(gains(sc)[1], gains(shared)[1]);

  root["lqr"]["Q_diag"] = YAML::Load("[[1, 250, 1, 1e7], [1, 250, 1, 1e5], [1, 1, 1, 1]]");
  ExpectRejected(root, "lqr.Q_diag: expected 4 numbers for every mode, or one such list per mode (2 modes), got 3");
  root["lqr"]["Q_diag"] = YAML::Load("[[1, 250, 1, 1e7], [1, 250, -1, 1e5]]");
  ExpectRejected(root, "lqr.Q_diag[2][3]: expected a number >= 0");
  root["lqr"]["Q_diag"] = YAML::Load("[1, 250, 1, 1e7]");
  root["lqr"]["R"] = YAML::Load("[0.5, 0]");
  ExpectRejected(root, "lqr.R[2]: expected a positive");
  root["lqr"]["R"] = YAML::Load("[0.5, 1, 2]");
  ExpectRejected(root, "lqr.R: expected a number for every mode, or one per mode (2 modes), got 3");
  root["lqr"]["R"] = YAML::Load("[0.5]");  // a list of one: that R in every mode
  EXPECT_EQ(ParseScenario(root).lqr.ModeR(1), 0.5);
}

// scenarios/person_example.yaml: a person's distribution in place of relative_std.
YAML::Node Person() { return YAML::LoadFile(std::string(MJLS_SOURCE_DIR) + "/scenarios/person_example.yaml"); }

TEST(ScenarioFile, HumanDistributionIsReadAndRoundTrips) {
  const hri::Scenario a = ParseScenario(Person());
  const hri::HumanDistribution& d = a.robustness.human_distribution;
  ASSERT_EQ(d.modes.size(), 2u);
  EXPECT_EQ(d.modes[1].mean.K_h, 20.0);
  EXPECT_EQ(d.modes[0].log_covariance(0, 2), 0.0025);
  EXPECT_EQ(d.modes[1].log_covariance(2, 1), -0.015);
  EXPECT_EQ(d.inflation, 1.5);
  EXPECT_EQ(d.session_relative_std.C_h, 0.05);
  const std::string text = EmitScenario(a);
  EXPECT_EQ(text.find("relative_std: {J_h: 0.08"), std::string::npos) << text;  // one form, not both
  const hri::Scenario b = ParseScenario(YAML::Load(text));
  ASSERT_EQ(b.robustness.human_distribution.modes.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(b.robustness.human_distribution.modes[i].log_covariance, d.modes[i].log_covariance);
    EXPECT_EQ(b.robustness.human_distribution.modes[i].mean.C_h, d.modes[i].mean.C_h);
  }
  EXPECT_EQ(b.robustness.human_distribution.inflation, 1.5);
  EXPECT_EQ(b.robustness.human_distribution.session_relative_std.J_h, 0.02);
  EXPECT_EQ(EmitScenario(b), text);
  // Without the optional keys: κ = 1, no session spread.
  YAML::Node plain = Person();
  plain["robustness"].remove("inflation");
  plain["robustness"].remove("session_relative_std");
  const hri::Scenario c = ParseScenario(plain);
  EXPECT_EQ(c.robustness.human_distribution.inflation, 1.0);
  EXPECT_EQ(c.robustness.human_distribution.session_relative_std.K_h, 0.0);
}

TEST(ScenarioFile, HumanDistributionErrorsNameTheField) {
  YAML::Node r = Person();
  r["robustness"]["relative_std"] = YAML::Load("{J_h: 0.08, C_h: 0.2, K_h: 0.2}");
  ExpectRejected(r, "robustness: expected relative_std or human_distribution, not both");
  r = Default();
  r["robustness"]["inflation"] = 2.0;
  ExpectRejected(r, "robustness.inflation: only with robustness.human_distribution");
  r = Person();
  r["robustness"]["human_distribution"].remove(1);
  ExpectRejected(r, "robustness.human_distribution: expected one entry per mode (2 modes");
  r = Person();
  r["robustness"]["human_distribution"][1]["mean"]["J_h"] = -0.02;
  ExpectRejected(r, "robustness.human_distribution[2].mean.J_h: expected a positive number");
  r = Person();
  r["robustness"]["human_distribution"][0]["mean"].remove("K_h");
  ExpectRejected(r, "robustness.human_distribution[1].mean.K_h: missing required key");
  r = Person();
  r["robustness"]["human_distribution"][0]["log_covariance"] = YAML::Load("[[0.01, 0], [0, 0.01]]");
  ExpectRejected(r, "robustness.human_distribution[1].log_covariance: expected a 3x3 matrix");
  r = Person();
  r["robustness"]["human_distribution"][1]["log_covariance"][0][1] = 0.001;
  ExpectRejected(r, "robustness.human_distribution[2].log_covariance: expected a symmetric 3x3 matrix");
  r = Person();
  r["robustness"]["human_distribution"][1]["log_covariance"] =
      YAML::Load("[[0.01, 0.02, 0], [0.02, 0.01, 0], [0, 0, 0.01]]");  // correlation 2
  ExpectRejected(r, "robustness.human_distribution[2].log_covariance: expected a positive semidefinite matrix");
  r = Person();
  r["robustness"]["human_distribution"][0]["spread"] = 1;
  ExpectRejected(r, "robustness.human_distribution[1]");
  r = Person();
  r["robustness"]["inflation"] = -1;
  ExpectRejected(r, "robustness.inflation: expected a finite number >= 0");
  r = Person();
  r["robustness"]["session_relative_std"]["C_h"] = -0.1;
  ExpectRejected(r, "robustness.session_relative_std.C_h");
  r = Person();
  r["robustness"]["human_distribution"] = 3;
  ExpectRejected(r, "robustness.human_distribution: expected a list of {mean");
}

}  // namespace
}  // namespace mjls::apps
