#include "mjls/hri/scenario.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "mjls/core/format.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/riccati.h"
#include "mjls/hri/robustness.h"
#include "checks.h"

namespace mjls::hri {
namespace {

[[noreturn]] void Fail(const std::string& key, const std::string& expected) {
  throw std::invalid_argument(key + ": " + expected);
}
using internal::RequireFinite;
using internal::RequireNonNegative;
using internal::RequirePositive;

void RequireRange(const double range[2], const std::string& key) {
  RequireNonNegative(range[0], key + "[0]");
  RequireNonNegative(range[1], key + "[1]");
  if (range[0] > range[1]) Fail(key, "expected [lo, hi] with lo <= hi");
}

void ValidateLqr(const LqrScenario& lqr, std::size_t s) {
  const std::string modes = std::to_string(s) + " mode" + (s == 1 ? "" : "s");
  if (lqr.Q_diag.size() != 1 && lqr.Q_diag.size() != s)
    Fail("lqr.Q_diag", "expected 4 numbers for every mode, or one such list per mode (" + modes + "), got " +
                           std::to_string(lqr.Q_diag.size()) + " lists");
  for (std::size_t i = 0; i < lqr.Q_diag.size(); ++i) {
    const std::string key = lqr.Q_diag.size() == 1 ? "lqr.Q_diag" : internal::ItemKey("lqr.Q_diag", static_cast<int>(i));
    const Eigen::VectorXd& q = lqr.Q_diag[i];
    if (q.size() != 4) Fail(key, "expected 4 numbers (one per state of x)");
    for (int k = 0; k < 4; ++k)
      if (!(q(k) >= 0.0) || !std::isfinite(q(k))) Fail(internal::ItemKey(key, k), "expected a number >= 0");
  }
  if (lqr.R.size() != 1 && lqr.R.size() != s)
    Fail("lqr.R", "expected a number for every mode, or one per mode (" + modes + "), got " +
                      std::to_string(lqr.R.size()));
  for (std::size_t i = 0; i < lqr.R.size(); ++i)
    RequirePositive(lqr.R[i], lqr.R.size() == 1 ? std::string("lqr.R") : internal::ItemKey("lqr.R", static_cast<int>(i)));
  RequirePositive(lqr.terminal, "lqr.terminal");
  if (lqr.horizon < 1 || lqr.horizon > core::kMaxRecursionSteps)
    Fail("lqr.horizon", "expected an integer in 1.." + std::to_string(core::kMaxRecursionSteps));
}

void ValidateRr(const RrScenario& rr, int s) {
  if (!(rr.mu > 0.0)) Fail("rr.mu", "expected a positive number or .inf, got " + core::FormatNumber(rr.mu));
  RequirePositive(rr.alpha, "rr.alpha");
  RequireNonNegative(rr.uncertainty_scale, "rr.uncertainty_scale");
  if (rr.derived) {
    std::string why;
    if (rr.has_bound && !rr.bound.IsValid(&why)) throw std::invalid_argument("rr.bound." + why);
    return;
  }
  if (rr.has_bound) Fail("rr.bound", "only meaningful with `uncertainty: derived`");
  if (static_cast<int>(rr.matrices.size()) != s)
    Fail("rr.uncertainty", "expected `derived` or a list of " + std::to_string(s) + " per-mode {H, E_F, E_B}");
  for (int i = 0; i < s; ++i) {
    const std::string w = internal::ItemKey("rr.uncertainty", i);
    const core::ModeUncertainty& m = rr.matrices[i];
    if (m.H.rows() != 4) Fail(w + ".H", "expected 4 rows (n x q)");
    if (m.E_F.cols() != 4) Fail(w + ".E_F", "expected 4 columns (l x n)");
    if (m.E_B.cols() != 1 || m.E_B.rows() != m.E_F.rows())
      Fail(w + ".E_B", "expected " + std::to_string(m.E_F.rows()) + "x1 (l x m)");
    if (!m.H.allFinite() || !m.E_F.allFinite() || !m.E_B.allFinite())
      Fail(w, "expected finite matrices");
  }
}

void ValidateRobustness(const RobustnessScenario& r, int s) {
  if (r.plants_per_mode < 1) Fail("robustness.plants_per_mode", "expected an integer >= 1");
  std::string why;
  if (!r.relative_std.IsValid(&why)) throw std::invalid_argument("robustness.relative_std." + why);
  if (!r.human_distribution.empty()) r.human_distribution.Validate(s);
  RequireRange(r.K_v, "robustness.K_v");
  RequireRange(r.B_v, "robustness.B_v");
  if (r.grid[0] < 1 || r.grid[1] < 1) Fail("robustness.grid", "expected two integers >= 1");
  if (static_cast<double>(r.grid[0]) * r.grid[1] > kMaxGridPoints)
    Fail("robustness.grid", "expected at most " + core::FormatNumber(kMaxGridPoints) + " points (nK x nB), got " +
                                core::FormatNumber(static_cast<double>(r.grid[0]) * r.grid[1]));
  const double tests = static_cast<double>(r.plants_per_mode) * r.grid[0] * r.grid[1];
  // The largest study any path runs (the verdict path's time bound); the
  // study itself bounds its path (RobustnessOptions::IsValid).
  if (tests > kMaxVerdictTests)
    Fail("robustness", "plants_per_mode x grid = " + core::FormatNumber(tests) + " tests, expected at most " +
                           core::FormatNumber(kMaxVerdictTests));
  if (!(r.tolerance >= 0.0) || !(r.tolerance < 1.0))
    Fail("robustness.tolerance", "expected a number in [0, 1)");
}

// What InteractionOptions::IsValid does not check: the scenario's own rules
// (non-negative impedance, a bounded run) and agreement with the chain.
void ValidateSimulation(const SimulationScenario& sim, double sample_time, int s) {
  const InteractionOptions& o = sim.options;
  RequireNonNegative(o.impedance.K_v, "simulation.K_v");
  RequireNonNegative(o.impedance.B_v, "simulation.B_v");
  if (o.initial_mode < 0 || o.initial_mode >= s)
    Fail("simulation.initial_mode", "expected a mode between 1 and " + std::to_string(s));
  if (static_cast<int>(o.human_amplitude.size()) != s)
    Fail("simulation.human_torque.amplitude", "expected " + std::to_string(s) + " numbers (one per mode)");
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("simulation." + why);
  if (o.duration / sample_time > 5e7) Fail("simulation.duration", "expected at most 5e7 samples");
}

}  // namespace

void Scenario::Validate() const {
  RequirePositive(sample_time, "sample_time");
  robot.Validate();  // "robot.J_plat: expected a positive number, got ..."
  const core::MarkovChain chain(transition);  // "transition: row 1 sums to ..."
  const int s = chain.num_modes();
  if (num_modes() != s)
    Fail("human_modes", "expected a list of " + std::to_string(s) +
                            " {J_h, C_h, K_h} (one per row of transition)");
  for (int i = 0; i < s; ++i) human_modes[i].Validate(internal::ItemKey("human_modes", i));
  ValidateLqr(lqr, static_cast<std::size_t>(s));
  ValidateRr(rr, s);
  RequireNonNegative(impedance.K_v, "impedance.K_v");
  RequireNonNegative(impedance.B_v, "impedance.B_v");
  RequireFinite(impedance.epsilon, "impedance.epsilon");
  ValidateRobustness(robustness, s);
  ValidateSimulation(simulation, sample_time, s);
  (void)InteractionChain(transition, simulation.options, sample_time);  // mean_dwell: sizes, >= sample_time, a jump
}

}  // namespace mjls::hri
