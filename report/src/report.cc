#include "mjls/report/report.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "mjls/core/format.h"
#include "mjls/hri/srpar.h"

namespace mjls::report {

std::string Format(double value, int digits) {
  // printf spells a NaN with its sign bit set "-nan"; a NaN has no sign to report.
  if (std::isnan(value)) return "nan";
  return core::FormatNumber(value, digits);
}

std::string Percent(double fraction, int digits) { return Format(100.0 * fraction, digits) + " %"; }

namespace {
std::string Full(double v) { return Format(v, 17); }
}  // namespace

std::string DescribeVerdictCounts(const hri::RobustnessResult& r) {
  const hri::VerdictCounts& p = r.per_mode_verdicts;
  const hri::VerdictCounts& m = r.mss_verdicts;
  return "per-mode " + std::to_string(p.stable) + " stable + " + std::to_string(p.structural) +
         " marginal (structural z = 1), " + std::to_string(p.unstable) + " unstable, " + std::to_string(p.undecided) +
         " undecided; mean-square " + std::to_string(m.stable) + " stable, " + std::to_string(m.unstable) +
         " unstable, " + std::to_string(m.undecided) + " undecided";
}

std::string DescribeVerdict(const core::StabilityVerdict& v) {
  if (v.verdict == core::Verdict::kUndecided)
    return "undecided (radius " + Format(v.radius, 17) + " within " + Format(v.tolerance + v.radius_bound, 3) +
           " of 1: tolerance " + Format(v.tolerance) + " + error bound " + Format(v.radius_bound, 3) + ")";
  std::string text = v.structural ? "marginal (structural z = 1), stable under <= 1"
                     : v.verdict == core::Verdict::kStable ? "stable"
                                                          : "NOT stable (unstable)";
  if (v.jordan_at_one) text += ": a Jordan block at z = 1";
  return text;
}

std::string RadiusText(double radius, int min_digits) {
  // %.{d}g rounds by at most half a unit of the last digit (≤ 0.5·10^(1−d) near 1): with
  // |r − 1| ≥ 10^(2−d) the printed number is at least 9.5 units from 1, on the radius's side.
  int digits = min_digits;
  const double distance = std::abs(radius - 1.0);
  while (digits < 17 && std::isfinite(radius) && distance > 0.0 && distance < std::pow(10.0, 2 - digits)) ++digits;
  return Format(radius, digits);
}

std::string RadiusText(const core::StabilityVerdict& v, int min_digits) {
  if (v.verdict == core::Verdict::kUndecided)
    return "undecided (" + RadiusText(v.radius, min_digits) + " ± " + Format(v.tolerance + v.radius_bound, 2) + ")";
  if (v.structural) return "1 (structural z = 1; computed " + Format(v.radius, 17) + ")";
  if (v.jordan_at_one) return RadiusText(v.radius, min_digits) + " (a Jordan block at z = 1)";
  return RadiusText(v.radius, min_digits);
}

std::string FormatRadius(const core::StabilityVerdict& v) {
  // Enough digits to show the radius's side of 1 (up to 17), and its error bound.
  return RadiusText(v.radius, 10) + " +/- " + Format(v.radius_bound, 2);
}

std::string SquareScaleNote(double mss_radius) {
  return "(|lambda|^2 scale; sqrt = " + RadiusText(std::sqrt(mss_radius), 10) + ")";
}

std::string StudyGridCsv(const hri::RobustnessResult& r) {
  std::ostringstream os;
  // The columns of before issue 23 keep their places; the |λ|-scale worst MSS radius and the
  // point's verdict counts follow them.
  os << "K_v,B_v," << (r.radii ? "worst_per_mode_radius,worst_mss_radius," : "")
     << "per_mode_stable_fraction,mss_stable_fraction," << (r.radii ? "worst_mss_radius_sqrt," : "")
     << "per_mode_stable,per_mode_structural,per_mode_unstable,per_mode_undecided,mss_stable,mss_unstable,"
        "mss_undecided\n";
  for (const auto& p : r.grid) {
    os << Full(p.K_v) << "," << Full(p.B_v) << ",";
    if (r.radii) os << Full(p.worst_per_mode_radius) << "," << Full(p.worst_mss_radius) << ",";
    os << Full(p.per_mode_stable_fraction) << "," << Full(p.mss_stable_fraction) << ",";
    if (r.radii) os << Full(std::sqrt(p.worst_mss_radius)) << ",";
    const hri::VerdictCounts &pm = p.per_mode_verdicts, &ms = p.mss_verdicts;
    os << pm.stable << "," << pm.structural << "," << pm.unstable << "," << pm.undecided << "," << ms.stable << ","
       << ms.unstable << "," << ms.undecided << "\n";
  }
  return os.str();
}

std::string RadiusHistogramCsv(const hri::RobustnessResult& r, int bins) {
  std::ostringstream os;
  os << "lo,hi,count_per_mode,count_mss\n";
  if (bins < 1) return os.str();
  const hri::RadiusHistogram h = hri::RadiusHistogramOf(r, bins);
  if (h.per_mode.empty()) return os.str();  // no finite radius
  // Edges 1 + k·width: the edge at r = 1 is printed as 1 exactly (k = 0), no bin straddles it.
  auto edge = [&](int b) { return 1.0 + (b - h.below) * h.width; };
  for (int b = 0; b < bins; ++b)
    os << Full(edge(b)) << "," << Full(edge(b + 1)) << "," << h.per_mode[b] << "," << h.mss[b] << "\n";
  return os.str();
}

std::string InteractionCsv(const hri::InteractionResult& r) {
  std::ostringstream os;
  os << "t,mode,tau_plat,tau_d,tau_h,phi_l,phi_d,omega_l,omega_d,u\n";
  for (std::size_t k = 0; k < r.time.size(); ++k)
    os << Format(r.time[k], 10) << "," << r.mode[k] + 1 << "," << Full(r.tau_plat[k]) << "," << Full(r.tau_d[k])
       << "," << Full(r.tau_h[k]) << "," << Full(r.phi_l[k]) << "," << Full(r.phi_d[k]) << ","
       << Full(r.omega_l[k]) << "," << Full(r.omega_d[k]) << "," << Full(r.u[k]) << "\n";
  return os.str();
}

}  // namespace mjls::report
