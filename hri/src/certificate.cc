#include "mjls/hri/certificate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mjls/core/format.h"
#include "mjls/core/statistics.h"
#include "mjls/hri/design.h"
#include "study_messages.h"

namespace mjls::hri {

std::uint64_t CertificateStreamSeed(std::uint64_t seed) {
  // SplitMix64 (Steele, Lea & Flood 2014) of the salted seed: a bijection of the 64-bit seeds.
  std::uint64_t z = (seed ^ 0x6365727469667921ULL) + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

bool CertifyOptions::IsValid(std::string* why) const {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    if (why != nullptr) *why = "confidence: expected a number in (0, 1), got " + core::FormatNumber(confidence);
    return false;
  }
  return study.IsValid(why);
}

std::string CertifyResult::Statement() const {
  const std::string K = "[" + core::FormatNumber(study.K_v_values.front()) + ", " +
                        core::FormatNumber(study.K_v_values.back()) + "]";
  const std::string B = "[" + core::FormatNumber(study.B_v_values.front()) + ", " +
                        core::FormatNumber(study.B_v_values.back()) + "]";
  return "With confidence " + core::FormatNumber(100.0 * confidence, 6) +
         " %, a plant drawn from " +
         (person_distribution ? "this person's distribution" : "the generic relative_std spread around human_modes") +
         " is mean-square stable at every point of K_v in " + K +
         " x B_v in " + B + " (a " + std::to_string(study.grid_K) + " x " + std::to_string(study.grid_B) +
         " grid) with probability at least 1 - eps = " + core::FormatNumber(1.0 - violation_bound, 6) +
         " (eps = " + core::FormatNumber(violation_bound, 6) + ": exact Clopper-Pearson bound from " +
         std::to_string(failures) + " failing plants of " + std::to_string(plants) +
         " drawn afresh; a plant fails when one grid point is not proved MSS-stable, undecided included).";
}

SafeRegion SafeImpedanceRegion(const RobustnessResult& study, double margin) {
  if (!(margin >= 0.0 && margin < 1.0))
    throw std::invalid_argument("margin: expected a number in [0, 1), got " + core::FormatNumber(margin));
  if (!study.radii) throw std::invalid_argument("study: the safe region needs the radii path (verdicts_only false)");
  SafeRegion r;
  r.margin = margin;
  r.B_v[0] = study.B_v_values.front();
  r.B_v[1] = study.B_v_values.back();
  const double limit = (1.0 - margin) * (1.0 - margin);  // √r_σ(𝒯) ≤ 1 − margin, on the |λ|² scale
  for (int k = 0; k < study.grid_K && r.limit.empty(); ++k) {
    double worst = 0.0;
    for (int b = 0; b < study.grid_B; ++b) {
      const GridPointSummary& p = study.grid[static_cast<std::size_t>(k) * study.grid_B + b];
      const std::string where = "K_v = " + core::FormatNumber(p.K_v) + ", B_v = " + core::FormatNumber(p.B_v);
      if (p.mss_stable_fraction < 1.0) {
        r.limit = where + ": " + core::FormatNumber(100.0 * (1.0 - p.mss_stable_fraction), 6) +
                  " % of the plants not proved mean-square stable";
      } else if (!(p.worst_mss_radius <= limit)) {
        r.limit = where + ": worst sqrt(r(T)) " + core::FormatNumber(std::sqrt(p.worst_mss_radius), 10) + " > 1 - " +
                  core::FormatNumber(margin);
      }
      if (!r.limit.empty()) break;
      worst = std::max(worst, p.worst_mss_radius);
    }
    if (!r.limit.empty()) break;
    r.found = true;
    r.K_points = k + 1;
    r.K_v[0] = study.K_v_values.front();
    r.K_v[1] = study.K_v_values[k];
    r.worst_mss_radius = std::max(r.worst_mss_radius, worst);
  }
  return r;
}

CertifyResult Certify(const RobustnessProblem& problem, const CertifyOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why.rfind("confidence", 0) == 0 ? why : "robustness." + why);
  RobustnessOptions study = options.study;
  study.seed = CertificateStreamSeed(options.study.seed);
  study.verdicts_only = true;  // the eigenvalue-free verdicts; the radii path's verdicts are the same
  study.keep_radii = false;
  study.histogram_bins = 0;
  CertifyResult r;
  r.study = RunRobustnessStudy(problem, study);
  r.plants = r.study.plants;
  r.failures = r.study.mss_failed_plants;
  r.confidence = options.confidence;
  r.violation_bound = core::ClopperPearsonUpper(r.failures, r.plants, options.confidence);
  r.seed = options.study.seed;
  r.stream_seed = study.seed;
  r.person_distribution = !options.study.human_distribution.empty();
  r.outcome.termination = core::Termination::kConverged;
  r.outcome.iterations = static_cast<int>(r.plants);
  r.outcome.message = std::to_string(r.failures) + " of " + std::to_string(r.plants) +
                      " plants not MSS-stable somewhere on the grid; violation bound " +
                      core::FormatNumber(r.violation_bound, 6) + " at confidence " +
                      core::FormatNumber(options.confidence);
  if (options.study.human_distribution.empty())
    r.outcome.warnings.push_back(
        "no robustness.human_distribution: the plants are the generic relative_std spread around human_modes, "
        "not one person's distribution");
  if (r.failures == r.plants) r.outcome.warnings.push_back("every plant failed: the bound is 1 (nothing certified)");
  return r;
}

ScenarioCertificate CertifyScenario(const Scenario& sc, const ScenarioCertifyOptions& options) {
  if (!(options.margin >= 0.0 && options.margin < 1.0))
    throw std::invalid_argument("margin: expected a number in [0, 1) (on the |lambda| scale), got " +
                                core::FormatNumber(options.margin));
  const auto stage = [&](const std::string& what, long long plants) {
    if (options.stage) options.stage(what, plants);
  };
  ScenarioCertificate out;
  const bool robust = options.controller == core::DesignMethod::kRobust;
  stage("designing " + std::string(ToString(options.controller)) + "-DMJLS on the nominal plant", 0);
  const ScenarioDesign design = DesignControllers(sc, robust);
  const std::string diverged = DesignFailure(design, robust);
  if (!diverged.empty()) {
    out.outcome.termination = core::Termination::kNumericalFailure;
    out.outcome.message = diverged;
    return out;
  }
  out.K = robust ? design.rr.K : design.lqr.K;
  const RobustnessProblem problem = StudyProblem(sc, out.K);
  CertifyOptions certify = options.certify;
  if (options.safe_region) {
    RobustnessOptions search = certify.study;
    search.plants = sc.robustness.plants_per_mode;
    search.verdicts_only = false;
    search.keep_radii = false;
    search.histogram_bins = 0;
    stage("safe region: " + std::to_string(search.plants) + " plants x " +
              std::to_string(static_cast<long long>(search.grid_K) * search.grid_B) + " grid points",
          search.plants);
    out.search_plants = search.plants;
    out.region = SafeImpedanceRegion(RunRobustnessStudy(problem, search), options.margin);
    if (!out.region->found) {
      out.outcome.termination = core::Termination::kNumericalFailure;
      out.outcome.message = "no safe impedance region on this grid: " + out.region->limit;
      return out;
    }
    certify.study.grid_K = out.region->K_points;
    certify.study.K_v_max = out.region->K_v[1];
  }
  stage("certificate on " + std::to_string(certify.study.plants) + " plants x " +
            std::to_string(static_cast<long long>(certify.study.grid_K) * certify.study.grid_B) + " grid points",
        certify.study.plants);
  out.result = Certify(problem, certify);
  out.outcome = out.result.outcome;
  return out;
}

namespace {

void CheckRange(const std::optional<std::array<double, 2>>& range, const std::string& name, double out[2]) {
  if (!range) return;
  const auto& [lo, hi] = *range;
  if (!(lo >= 0.0) || !(lo <= hi) || !std::isfinite(hi))
    throw std::invalid_argument(name + ": expected lo <= hi with lo >= 0, both finite, got [" + core::FormatNumber(lo) +
                                ", " + core::FormatNumber(hi) + "]");
  out[0] = lo;
  out[1] = hi;
}

}  // namespace

bool CertifyRequest::IsValid(std::string* why) const {
  if (!(confidence > 0.0 && confidence < 1.0))
    return *why = "confidence: expected a number in (0, 1) (e.g. 0.99), got " + core::FormatNumber(confidence), false;
  if (plants && *plants < 1) return *why = "plants: expected an integer >= 1, got " + std::to_string(*plants), false;
  if (!(margin >= 0.0 && margin < 1.0))
    return *why = "margin: expected a number in [0, 1) (on the |lambda| scale), got " + core::FormatNumber(margin), false;
  if (threads < 1) return *why = "threads: expected an integer >= 1, got " + std::to_string(threads), false;
  return true;
}

ScenarioCertifyOptions CertifyOptionsFor(const CertifyRequest& request, Scenario* sc) {
  ScenarioCertifyOptions out;
  out.controller = request.controller.value_or(sc->controller.value_or(core::DesignMethod::kLqr));
  std::string why;
  if (!request.IsValid(&why)) throw std::invalid_argument(why);
  CheckRange(request.K_v, "K_v", sc->robustness.K_v);
  CheckRange(request.B_v, "B_v", sc->robustness.B_v);
  if (request.grid) {
    sc->robustness.grid[0] = (*request.grid)[0];
    sc->robustness.grid[1] = (*request.grid)[1];
  }
  out.safe_region = request.safe_region;
  out.margin = request.margin;
  CertifyOptions& options = out.certify;
  options.confidence = request.confidence;
  options.study = StudyOptions(*sc, sc->impedance.reference, request.threads);
  options.study.plants = request.plants.value_or(kDefaultCertificatePlants);
  options.study.seed = request.seed.value_or(sc->robustness.seed);
  options.study.verdicts_only = true;
  options.study.keep_radii = false;
  if (!options.study.IsValidFor(sc->num_modes(), &why))
    throw std::invalid_argument(internal::StudyFieldMessage(why, request.grid.has_value(), true));
  return out;
}

}  // namespace mjls::hri
