// The problem file of `mjls design` and `mjls stability`: the forms MATLAB users
// type (a scalar or one shared Q/R, a continuous-time A, B with sample_time)
// against their expanded equivalents, the emitter's round trip, and the
// messages for a file of the wrong kind.

#include "mjls/io/problem_file.h"

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "mjls/core/riccati.h"
#include "file_formats.h"
#include "test_utils.h"

namespace mjls::apps {
namespace {

using test::CompareMatrices;
using test::ExpectInvalid;

core::DesignProblem Parse(const std::string& text) { return io::ParseDesignProblem(YAML::Load(text)); }

std::vector<Eigen::MatrixXd> LqrGains(const core::DesignProblem& p) {
  const core::RecursionResult r = core::SolveLqrRecursion(p.system, p.weights, p.terminal, p.recursion);
  EXPECT_TRUE(r.termination == core::Termination::kHorizonReached || r.converged()) << r.message;
  return r.K;
}

void ExpectSameGains(const core::DesignProblem& a, const core::DesignProblem& b, double tol) {
  const auto Ka = LqrGains(a), Kb = LqrGains(b);
  ASSERT_EQ(Ka.size(), Kb.size());
  for (std::size_t i = 0; i < Ka.size(); ++i) EXPECT_TRUE(CompareMatrices(Ka[i], Kb[i], tol)) << "mode " << i + 1;
}

const char* kExpanded = R"(transition: [[0.6, 0.4], [0.3, 0.7]]
modes:
  - {F: [[1.1, 0.2], [0.0, 0.9]], B: [[0.0], [1.0]], Q: [[2, 0], [0, 2]], R: [[0.5]]}
  - {F: [[0.8, 0.1], [0.3, 1.05]], B: [[1.0], [0.5]], Q: [[2, 0], [0, 2]], R: [[0.5]]}
horizon: 400
tolerance: 0
)";

// `Q: 2` at the top level is 2·I for every mode; `R: 0.5` likewise: the same
// matrices, so the same bits.
TEST(ProblemFileTest, SharedScalarWeightsEqualThePerModeLists) {
  const core::DesignProblem expanded = Parse(kExpanded);
  const core::DesignProblem shared = Parse(R"(transition: [[0.6, 0.4], [0.3, 0.7]]
Q: 2
R: 0.5
modes:
  - {F: [[1.1, 0.2], [0.0, 0.9]], B: [[0.0], [1.0]]}
  - {F: [[0.8, 0.1], [0.3, 1.05]], B: [[1.0], [0.5]]}
horizon: 400
tolerance: 0
)");
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(CompareMatrices(shared.weights.Q(i), expanded.weights.Q(i), 0.0));
    EXPECT_TRUE(CompareMatrices(shared.weights.R(i), expanded.weights.R(i), 0.0));
  }
  ExpectSameGains(shared, expanded, 0.0);
  // A shared matrix and a per-mode scalar are the same again.
  const core::DesignProblem mixed = Parse(R"(transition: [[0.6, 0.4], [0.3, 0.7]]
Q: [[2, 0], [0, 2]]
modes:
  - {F: [[1.1, 0.2], [0.0, 0.9]], B: [[0.0], [1.0]], R: 0.5}
  - {F: [[0.8, 0.1], [0.3, 1.05]], B: [[1.0], [0.5]], R: [[0.5]]}
horizon: 400
tolerance: 0
)");
  ExpectSameGains(mixed, expanded, 0.0);
}

TEST(ProblemFileTest, WeightErrorsNameTheKey) {
  const std::string modes = R"(
modes:
  - {F: [[1.1, 0.2], [0.0, 0.9]], B: [[0.0], [1.0]], Q: 1, R: 1}
  - {F: [[0.8, 0.1], [0.3, 1.05]], B: [[1.0], [0.5]], R: 1}
)";
  ExpectInvalid([&] { Parse("transition: [[0.6, 0.4], [0.3, 0.7]]\nQ: 2" + modes); },
                "modes[1].Q: given both here and at the top level");
  ExpectInvalid([&] { Parse("transition: [[0.6, 0.4], [0.3, 0.7]]" + modes); },
                "modes[2].Q: missing required key (or give one Q: for all modes at the top level)");
  ExpectInvalid([&] { Parse("transition: [[0.6, 0.4], [0.3, 0.7]]\nQ: [[1]]" + std::string(R"(
modes:
  - {F: [[1.1, 0.2], [0.0, 0.9]], B: [[0.0], [1.0]], R: 1}
  - {F: [[0.8, 0.1], [0.3, 1.05]], B: [[1.0], [0.5]], R: 1}
)")); },
                "expected 2x2");  // [[1]] is a 1x1 matrix, not 1·I
  ExpectInvalid([&] { Parse("transition: [[0.6, 0.4], [0.3, 0.7]]\nQ: -1" + std::string(R"(
modes:
  - {F: [[1.1, 0.2], [0.0, 0.9]], B: [[0.0], [1.0]], R: 1}
  - {F: [[0.8, 0.1], [0.3, 1.05]], B: [[1.0], [0.5]], R: 1}
)")); },
                "Q");
}

std::string Full(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// ZOH in closed form. Double integrator ẍ = u: F = [1 T; 0 1], G = [T²/2; T].
// Harmonic oscillator ẋ₁ = x₂, ẋ₂ = −x₁ + u: F = [cos T, sin T; −sin T, cos T],
// G = [1 − cos T; sin T].
TEST(ProblemFileTest, ContinuousTimeModesEqualTheirZeroOrderHold) {
  const double T = 0.1;
  const core::DesignProblem continuous = Parse(R"(transition: [[0.6, 0.4], [0.3, 0.7]]
sample_time: 0.1
Q: 1
R: 0.5
modes:
  - {A: [[0, 1], [0, 0]], B: [[0], [1]]}
  - {A: [[0, 1], [-1, 0]], B: [[0], [1]]}
horizon: 400
tolerance: 0
)");
  const double c = std::cos(T), s = std::sin(T);
  const core::DesignProblem discrete = Parse("transition: [[0.6, 0.4], [0.3, 0.7]]\nQ: 1\nR: 0.5\nmodes:\n"
                                       "  - {F: [[1, " + Full(T) + "], [0, 1]], B: [[" + Full(T * T / 2) + "], [" +
                                       Full(T) + "]]}\n  - {F: [[" + Full(c) + ", " + Full(s) + "], [" + Full(-s) +
                                       ", " + Full(c) + "]], B: [[" + Full(1 - c) + "], [" + Full(s) +
                                       "]]}\nhorizon: 400\ntolerance: 0\n");
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(CompareMatrices(continuous.system.F(i), discrete.system.F(i), 1e-15)) << "mode " << i + 1;
    EXPECT_TRUE(CompareMatrices(continuous.system.B(i), discrete.system.B(i), 1e-15)) << "mode " << i + 1;
  }
  ExpectSameGains(continuous, discrete, 1e-11);
}

TEST(ProblemFileTest, ContinuousTimeErrorsNameTheKey) {
  const std::string weights = "Q: 1\nR: 1\n";
  ExpectInvalid([&] { Parse("transition: [[1]]\n" + weights + "modes:\n  - {A: [[0]], B: [[1]]}\n"); },
                "modes[1].A: a continuous-time mode needs sample_time:");
  ExpectInvalid([&] { Parse("transition: [[1]]\nsample_time: 0.01\n" + weights + "modes:\n  - {F: [[1]], B: [[1]]}\n"); },
                "modes[1].F: with sample_time the modes are continuous-time: give A and B");
  ExpectInvalid([&] { Parse("transition: [[1]]\nsample_time: 0\n" + weights + "modes:\n  - {A: [[0]], B: [[1]]}\n"); },
                "sample_time: expected a finite number > 0");
  ExpectInvalid([&] { Parse("transition: [[1]]\nsample_time: 0.01\n" + weights + "modes:\n  - {A: [[0, 1]], B: [[1]]}\n"); },
                "modes[1]: A: expected a non-empty square matrix");
  ExpectInvalid([&] { Parse("transition: [[1]]\nsample_time: 0.01\n" + weights + "modes:\n  - {B: [[1]]}\n"); },
                "modes[1].A: missing required key");
}

// The emitter writes what the parser reads back to the same doubles.
TEST(ProblemFileTest, EmittedProblemReadsBackBitForBit) {
  const core::DesignProblem original = io::LoadDesignProblem(MJLS_SOURCE_DIR "/examples/two_mode_rr.yaml");
  const std::string text = io::EmitDesignProblem(original, {"a comment", ""});
  EXPECT_EQ(text.rfind("# a comment\n#\n", 0), 0u) << text;
  EXPECT_NE(text.find("\nQ: "), std::string::npos) << text;  // one shared Q
  const core::DesignProblem back = io::ParseDesignProblem(YAML::Load(text));
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(CompareMatrices(back.system.F(i), original.system.F(i), 0.0));
    EXPECT_TRUE(CompareMatrices(back.system.B(i), original.system.B(i), 0.0));
    EXPECT_TRUE(CompareMatrices(back.system.uncertainty(i).E_F, original.system.uncertainty(i).E_F, 0.0));
    EXPECT_TRUE(CompareMatrices(back.weights.Q(i), original.weights.Q(i), 0.0));
    EXPECT_TRUE(CompareMatrices(back.terminal[i], original.terminal[i], 0.0));
  }
  EXPECT_EQ(back.recursion.max_iterations, original.recursion.max_iterations);
  EXPECT_EQ(back.recursion.tolerance, original.recursion.tolerance);
  ASSERT_TRUE(back.robust.has_value());
  EXPECT_EQ(back.robust->mu, original.robust->mu);
  EXPECT_EQ(back.robust->alpha, original.robust->alpha);
}

// The general cost (issue 23): `S` per mode (MATLAB's N, 0 where absent) and `discount` at the top
// level give core::QuadraticWeights::General; the emitter writes them back bit for bit.
TEST(ProblemFileTest, CrossTermAndDiscountReadAndEmit) {
  const std::string text = R"(transition: [[0.6, 0.4], [0.3, 0.7]]
Q: 2
R: 0
discount: 0.95
modes:
  - {F: [[1.1, 0.2], [0.0, 0.9]], B: [[0.0], [1.0]], S: [[0.1], [0.2]]}
  - {F: [[0.8, 0.1], [0.3, 1.05]], B: [[1.0], [0.5]]}
horizon: 400
tolerance: 0
)";
  const core::DesignProblem p = Parse(text);
  EXPECT_FALSE(p.weights.is_standard());
  EXPECT_EQ(p.weights.discount(), 0.95);
  ASSERT_TRUE(p.weights.has_cross_term());
  EXPECT_TRUE(CompareMatrices(p.weights.S(0), (Eigen::MatrixXd(2, 1) << 0.1, 0.2).finished(), 0.0));
  EXPECT_TRUE(CompareMatrices(p.weights.S(1), Eigen::MatrixXd::Zero(2, 1), 0.0));
  const core::DesignProblem back = io::ParseDesignProblem(YAML::Load(io::EmitDesignProblem(p, {})));
  EXPECT_EQ(back.weights.discount(), 0.95);
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(CompareMatrices(back.weights.S(i), p.weights.S(i), 0.0));
  ExpectSameGains(p, back, 0.0);
  // Without S and discount, R = 0 is refused as before (the paper's weights).
  ExpectInvalid([&] { Parse(std::string(kExpanded).replace(std::string(kExpanded).find("R: [[0.5]]"), 10, "R: [[0]]")); },
                "R of mode 1: expected positive definite");
  ExpectInvalid([&] { Parse(std::string(text).replace(text.find("S: [[0.1], [0.2]]"), 17, "S: [[0.1, 0.2]]")); },
                "S of mode 1: expected 2x1, got 1x2");
  ExpectInvalid([&] { Parse(std::string(text).replace(text.find("0.95"), 4, "1.25")); },
                "discount: expected a number in (0, 1], got 1.25");
}

// A file given to the command that does not read it says what it is.
TEST(ProblemFileTest, FileOfTheOtherKindIsNamed) {
  const YAML::Node scenario = YAML::Load(DefaultScenarioText());
  ExpectInvalid([&] { io::ParseDesignProblem(scenario); }, "this is a scenario file");
  ExpectInvalid([&] { io::ParseProblemSystem(scenario); }, "mjls export --scenario FILE --problem OUT.yaml");
  const YAML::Node problem = YAML::LoadFile(MJLS_SOURCE_DIR "/examples/two_mode_rr.yaml");
  ExpectInvalid([&] { ParseScenario(problem); }, "this is a design problem file (transition:, modes:)");
  // A typo in a real problem file is still an unknown key.
  ExpectInvalid([&] { Parse(std::string(kExpanded) + "horizn: 3\n"); }, "horizn: unknown key");
}

// stability reads the system alone: no Q, R, horizon needed.
TEST(ProblemFileTest, SystemAloneNeedsNoWeights) {
  const core::JumpLinearSystem system = io::ParseProblemSystem(YAML::Load(R"(transition: [[1]]
modes:
  - {F: [[0.5, 1], [0, 0.2]], B: [[0], [1]]}
)"));
  EXPECT_EQ(system.num_states(), 2);
  ExpectInvalid([&] { Parse("transition: [[1]]\nmodes:\n  - {F: [[0.5]], B: [[1]]}\n"); }, "modes[1].Q: missing");
}

}  // namespace
}  // namespace mjls::apps
