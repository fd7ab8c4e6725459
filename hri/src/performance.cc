#include "mjls/hri/performance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mjls/core/format.h"
#include "mjls/core/stability.h"
#include "mjls/hri/design.h"

namespace mjls::hri {

bool ForceLoopOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (!(dc_frequency > 0.0) || !std::isfinite(dc_frequency))
    return fail("dc_frequency: expected a positive number, got " + core::FormatNumber(dc_frequency));
  if (!(dc_tolerance > 0.0) || !(dc_tolerance < 1.0))
    return fail("dc_tolerance: expected a number in (0, 1), got " + core::FormatNumber(dc_tolerance));
  if (scan_points < 2) return fail("scan_points: expected an integer >= 2");
  return true;
}

std::complex<double> ForceLoopResponse(const SrparDiscrete& plant, const Eigen::MatrixXd& K,
                                       double frequency_hz, double sample_time) {
  const Eigen::Index n = plant.F.rows();
  const Eigen::MatrixXcd A = (plant.F + plant.B * K).cast<std::complex<double>>();
  const std::complex<double> z = std::polar(1.0, 2.0 * M_PI * frequency_hz * sample_time);
  const Eigen::MatrixXcd M = z * Eigen::MatrixXcd::Identity(n, n) - A;
  const Eigen::VectorXcd v = M.partialPivLu().solve(plant.B_r.col(0).cast<std::complex<double>>());
  return v(1);  // C = [0 1 0 0]: F_s
}

ForceLoopPerformance AnalyzeForceLoop(const SrparDiscrete& plant, const Eigen::MatrixXd& K,
                                      double sample_time, const ForceLoopOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("force loop: " + why);
  ForceLoopPerformance p;
  p.radius = core::SpectralRadius(plant.F + plant.B * K);
  // The paper's model keeps an eigenvalue at z = 1 that no gain moves (φ_l and
  // the integrator share one input; DESIGN.md): unobservable in F_s, so the
  // response stays finite off z = 1. Beyond the verdict tolerance, no steady state.
  if (!(p.radius <= 1.0 + core::kStabilityTolerance)) return p;
  auto gain = [&](double f) { return std::abs(ForceLoopResponse(plant, K, f, sample_time)); };
  p.dc_gain = gain(options.dc_frequency);
  p.dc_tracking = std::abs(p.dc_gain - 1.0) <= options.dc_tolerance;
  const double level = p.dc_gain / std::sqrt(2.0);
  const double nyquist = 0.5 / sample_time;
  // First scan point below the level, then bisection in log frequency.
  const double ratio = std::log(nyquist / options.dc_frequency) / (options.scan_points - 1);
  double lo = options.dc_frequency;
  for (int k = 1; k < options.scan_points; ++k) {
    const double f = k == options.scan_points - 1 ? nyquist : options.dc_frequency * std::exp(ratio * k);
    if (gain(f) < level) {
      double hi = f;
      while (hi - lo > 1e-9 * hi) {
        const double mid = std::sqrt(lo * hi);
        (gain(mid) < level ? hi : lo) = mid;
      }
      p.f3db_hz = 0.5 * (lo + hi);
      return p;
    }
    lo = f;
  }
  p.f3db_hz = nyquist;
  p.bandwidth_at_nyquist = true;
  return p;
}

std::vector<ForceLoopPerformance> AnalyzeForceLoops(const Scenario& scenario,
                                                    const std::vector<Eigen::MatrixXd>& K,
                                                    const ForceLoopOptions& options) {
  if (static_cast<int>(K.size()) != scenario.num_modes())
    throw std::invalid_argument("K: expected one gain per mode, got " + std::to_string(K.size()));
  std::vector<ForceLoopPerformance> out;
  for (int i = 0; i < scenario.num_modes(); ++i) {
    if (K[i].rows() != 1 || K[i].cols() != 4 || !K[i].allFinite())
      throw std::invalid_argument("K of mode " + std::to_string(i + 1) + ": expected a finite 1x4 gain");
    const SrparDiscrete plant = BuildSrparDiscrete(scenario.robot, scenario.human_modes[i], scenario.sample_time);
    ForceLoopPerformance p = AnalyzeForceLoop(plant, K[i], scenario.sample_time, options);
    p.mode = i;
    out.push_back(p);
  }
  return out;
}

DesignAssessment AssessDesign(const Scenario& sc, core::DesignMethod method,
                              const std::vector<double>& reference_f3db, const RobustnessOptions& study,
                              double kv_min, const ForceLoopOptions& force_loop) {
  if (static_cast<int>(reference_f3db.size()) != sc.num_modes())
    throw std::invalid_argument("reference_f3db: expected one bandwidth per mode");
  DesignAssessment a;
  const ScenarioDesign d = DesignControllers(sc, method == core::DesignMethod::kRobust);
  const core::RecursionResult& r =
      method == core::DesignMethod::kRobust ? static_cast<const core::RecursionResult&>(d.rr) : d.lqr;
  if (r.termination == core::Termination::kDiverged) {
    a.message = "recursion diverged: " + r.message;
    return a;
  }
  for (const auto& K : r.K) {
    if (!K.allFinite()) {
      a.message = "non-finite gains";
      return a;
    }
  }
  a.design_ok = true;
  a.K = r.K;
  a.loops = AnalyzeForceLoops(sc, a.K, force_loop);
  for (int i = 0; i < sc.num_modes(); ++i) a.bandwidth_ratio.push_back(a.loops[i].f3db_hz / reference_f3db[i]);
  a.study = RunRobustnessStudy(StudyProblem(sc, a.K), study);
  int robust_points = 0;
  for (const GridPointSummary& g : a.study.grid) robust_points += g.mss_stable_fraction == 1.0;
  a.worst_radius = WorstMssRadius(a.study, kv_min);
  a.robust_region = static_cast<double>(robust_points) / a.study.num_points();
  return a;
}

}  // namespace mjls::hri
