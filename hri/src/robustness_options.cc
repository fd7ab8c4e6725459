// RobustnessOptions' validation and the memory a study keeps (robustness.h).

#include "mjls/hri/robustness.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "mjls/core/format.h"
#include "mjls/core/resource_bounds.h"

namespace mjls::hri {

RobustnessOptions RobustnessOptions::MinimalImpedance(const RobustnessOptions& base) {
  RobustnessOptions o = base;
  o.K_v_min = o.K_v_max = 0.0;
  o.B_v_min = o.B_v_max = 0.0;
  o.grid_K = o.grid_B = 1;
  return o;
}

bool RobustnessOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (plants < 1) return fail("plants: expected an integer >= 1, got " + std::to_string(plants));
  if (grid_K < 1 || grid_B < 1) return fail("grid: expected two integers >= 1");
  const double points = static_cast<double>(grid_K) * grid_B;
  if (points > kMaxGridPoints)
    return fail("grid: expected at most " + core::FormatNumber(kMaxGridPoints) + " points (grid_K x grid_B), got " +
                core::FormatNumber(points));
  for (double v : {K_v_min, K_v_max, B_v_min, B_v_max, epsilon})
    if (!std::isfinite(v)) return fail("K_v, B_v, epsilon: expected finite numbers");
  if (K_v_min > K_v_max) return fail("K_v: expected [lo, hi] with lo <= hi");
  if (B_v_min > B_v_max) return fail("B_v: expected [lo, hi] with lo <= hi");
  std::string spread;
  if (!relative_std.IsValid(&spread)) return fail("relative_std." + spread);
  // Kept radii bound the memory; otherwise only the time is at stake.
  const double tests = plants * points;
  const bool stored = (keep_radii || histogram_bins > 0) && !verdicts_only;
  const double cap = stored ? kMaxStoredTests : verdicts_only ? kMaxVerdictTests : kMaxRadiiTests;
  if (tests > cap)
    return fail("plants x grid: expected at most " + core::FormatNumber(cap) + " tests " +
                (stored ? "when every test's radii are kept or binned (16 or 24 bytes a test)"
                        : verdicts_only ? "on the verdict path (about four core-days)"
                                        : "on the radii path (about four core-days; the verdict path allows 1e11)") +
                ", got " + core::FormatNumber(tests));
  if (!(tolerance >= 0.0) || !(tolerance < 1.0)) return fail("tolerance: expected a number in [0, 1)");
  if (histogram_bins < 0) return fail("histogram_bins: expected an integer >= 0, got " + std::to_string(histogram_bins));
  if (!(marginal_band >= 0.0) || !std::isfinite(marginal_band))
    return fail("marginal_band: expected a finite number >= 0");
  if (threads < 1) return fail("threads: expected an integer >= 1, got " + std::to_string(threads));
  if (std::isnan(worst_mss_radius_K_v_min)) return fail("worst_mss_radius_K_v_min: expected a number or +inf, got NaN");
  return true;
}

bool RobustnessOptions::IsValidFor(int modes, std::string* why) const {
  if (!IsValid(why)) return false;
  if (!human_distribution.empty()) {
    try {
      human_distribution.Validate(modes);
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what(), prefix = "robustness.";
      if (why != nullptr) *why = message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
      return false;
    }
  }
  if (3.0 * plants * modes > 2e9) {
    if (why != nullptr)
      *why = "plants: expected at most " + core::FormatNumber(std::floor(2e9 / (3.0 * modes))) + " plants for " +
             std::to_string(modes) + " modes (the perturbed humans are kept), got " + std::to_string(plants);
    return false;
  }
  try {
    core::RequireMemory(EstimatedStudyBytes(*this, modes), "plants", MemoryWhat(*this, modes));
  } catch (const std::invalid_argument& e) {
    if (why != nullptr) *why = e.what();
    return false;
  }
  return true;
}

double EstimatedStudyBytes(const RobustnessOptions& o, int modes) {
  const double tests = static_cast<double>(o.plants) * o.grid_K * o.grid_B;
  const double per_test = o.verdicts_only ? 0.0 : o.keep_radii ? 16.0 : o.histogram_bins > 0 ? 24.0 : 0.0;
  return static_cast<double>(o.plants) * (24.0 * modes + 16.0) + per_test * tests;
}

std::string MemoryWhat(const RobustnessOptions& o, int modes) {
  const bool radii = !o.verdicts_only && (o.keep_radii || o.histogram_bins > 0);
  return std::to_string(o.plants) + " plants of " + std::to_string(modes) + " modes (" +
         core::FormatNumber(24.0 * modes + 16.0) + " bytes a plant: its perturbed humans and stable fractions" +
         (radii ? std::string(", and ") + (o.keep_radii ? "16" : "24") + " bytes a test of " +
                      core::FormatNumber(static_cast<double>(o.plants) * o.grid_K * o.grid_B) +
                      " for the radii kept or binned"
                : std::string()) +
         ")";
}

}  // namespace mjls::hri
