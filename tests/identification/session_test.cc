// identification::IdentifySession: the one entry point of `mjls identify` and
// mjls.identify. It must give exactly what its parts give (Identify and
// EstimateTransition on labels; IdentifySwitching, the bootstrap's errors and
// the distinguishability warnings without), and refuse inputs that do not go
// together, naming the option.

#include "mjls/identification/session.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "identification_fixtures.h"

namespace mjls::identification {
namespace {

ExperimentLog LabeledLog(std::uint64_t seed) {
  SyntheticLogOptions o = Segments();
  o.duration = 12.0;
  o.seed = seed;
  return SimulateLog(kRobot, kHuman, AlwaysSwitch(2), o);
}

std::string ErrorOf(const std::vector<ExperimentLog>& logs, const SessionOptions& options) {
  try {
    (void)IdentifySession(logs, kRobot, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void ExpectSameFit(const IdentificationResult& a, const IdentificationResult& b) {
  ASSERT_EQ(a.modes.size(), b.modes.size());
  for (std::size_t i = 0; i < a.modes.size(); ++i) {
    EXPECT_EQ(a.modes[i].estimate.J_h, b.modes[i].estimate.J_h);
    EXPECT_EQ(a.modes[i].estimate.C_h, b.modes[i].estimate.C_h);
    EXPECT_EQ(a.modes[i].estimate.K_h, b.modes[i].estimate.K_h);
    for (int p = 0; p < 3; ++p) EXPECT_EQ(a.modes[i].std_error[p], b.modes[i].std_error[p]);
  }
  EXPECT_EQ(a.warnings, b.warnings);
}

TEST(IdentifySession, OnLabelsIsTheFitAndTheChainOfTheLabels) {
  const std::vector<ExperimentLog> logs = {LabeledLog(3)};
  SessionOptions options;
  options.expected_modes = 2;
  std::vector<std::string> stages;
  options.stage = [&](const std::string& s) { stages.push_back(s); };
  const SessionResult r = IdentifySession(logs, kRobot, options);
  EXPECT_TRUE(r.labeled);
  IdentificationOptions fit;
  fit.num_modes = 2;
  ExpectSameFit(r.fit, Identify(logs, kRobot, fit));
  const TransitionEstimate chain = EstimateTransition(logs, 2, fit.gap_factor);
  EXPECT_EQ(r.chain.P, chain.P);
  EXPECT_EQ(r.chain.counts, chain.counts);
  EXPECT_EQ(r.failure, "");
  EXPECT_EQ(stages, std::vector<std::string>{"fitting J_h, C_h, K_h per mode"});
}

TEST(IdentifySession, LabelsAboveTheExpectedModesSetTheNumberWithAWarning) {
  SessionOptions options;
  options.expected_modes = 1;
  options.expected_source = "one.yaml";
  const SessionResult r = IdentifySession({LabeledLog(4)}, kRobot, options);
  ASSERT_EQ(r.fit.modes.size(), 2u);
  ASSERT_FALSE(r.fit.warnings.empty());
  EXPECT_NE(r.fit.warnings.back().find("labels go up to 2 but one.yaml has 1 human_modes"), std::string::npos)
      << r.fit.warnings.back();
  // Given explicitly, the number of modes is not overridden by the labels: mode 2's samples are refused.
  options.modes = 1;
  EXPECT_NE(ErrorOf({LabeledLog(4)}, options), "");
}

TEST(IdentifySession, DecodedIsTheHmmFitWithItsWarnings) {
  const ExperimentLog log = SimulateLog(kRobot, kHuman, AlwaysSwitch(2), Noisy(13, 20.0));
  SessionOptions options;
  options.modes = 2;
  options.ignore_mode_column = true;  // the synthetic log has labels
  const SessionResult r = IdentifySession({log}, kRobot, options);
  EXPECT_FALSE(r.labeled);
  SwitchingOptions switching;
  switching.num_modes = 2;
  IdentificationOptions fit;
  fit.num_modes = 2;
  const SwitchingResult direct = IdentifySwitching({log}, kRobot, fit, switching);
  ASSERT_EQ(r.fit.modes.size(), 2u);
  for (int m = 0; m < 2; ++m) EXPECT_EQ(r.fit.modes[m].estimate.K_h, direct.fit.modes[m].estimate.K_h);
  EXPECT_EQ(r.chain.P, direct.chain.P);
  EXPECT_EQ(r.switching.transition, direct.transition);
  // Without a bootstrap the errors take the segmentation as known, and a warning says so.
  bool warned = false;
  for (const auto& w : r.fit.warnings) warned = warned || w.find("segmentation as known") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_TRUE(r.output_error.empty());
  EXPECT_FALSE(r.bootstrap.has_value());
}

TEST(IdentifySession, RefusesInputsThatDoNotGoTogetherNamingTheOption) {
  const ExperimentLog labeled = LabeledLog(5);
  ExperimentLog unlabeled = labeled;
  unlabeled.has_mode = false;
  unlabeled.source = "b.csv";
  SessionOptions options;
  options.modes = kChooseModes;
  EXPECT_EQ(ErrorOf({labeled}, options).rfind("modes auto: the logs have a mode column", 0), 0u);
  options.modes = 0;
  options.bootstrap = 10;
  EXPECT_EQ(ErrorOf({labeled}, options).rfind("bootstrap: only for logs without a mode column", 0), 0u);
  options.bootstrap = 0;
  EXPECT_NE(ErrorOf({labeled, unlabeled}, options).find("b.csv: no 'mode' column, but"), std::string::npos);
  EXPECT_NE(ErrorOf({unlabeled}, options).find("give modes S (the number of modes) or modes auto"),
            std::string::npos);
  options.modes = kMaxSwitchingModes + 1;
  EXPECT_EQ(ErrorOf({unlabeled}, options).rfind("modes: at most 8 modes without a mode column", 0), 0u);
  options.modes = 2;
  options.bootstrap = 1;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_EQ(why, "bootstrap: expected 0 (none) or 2..10000 replicates, got 1");
  options.bootstrap = 0;
  options.modes = -2;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_EQ(why.rfind("modes: ", 0), 0u);
}

}  // namespace
}  // namespace mjls::identification
