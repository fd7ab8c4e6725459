#pragma once

#include <array>
#include <cstdint>
#include <optional>

// A certificate for one person (the scenario approach of Calafiore & Campi with
// an exact Clopper–Pearson bound): N plants drawn afresh from the person's
// distribution (HumanSampler), the designed gains' impedance loop on every point
// of a K_v × B_v grid; a plant fails when its mean-square verdict is not
// `stable` at one grid point or more (undecided counts as failure). With k
// failures, with confidence 1 − β the probability that a plant drawn from the
// distribution fails somewhere on the grid is at most
//   ε = Beta⁻¹(1 − β; k + 1, N − k)   (k = 0: 1 − β^{1/N}; k = N: 1).
// Equations: docs/certify.md.

#include <cstdint>
#include <string>

#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/types.h"
#include "mjls/hri/robustness.h"
#include "mjls/hri/scenario.h"

namespace mjls::hri {

/// The stream seed of a certificate with seed S: SplitMix64(S ⊕ 0x6365727469667921) ("certify!"),
/// so that a certificate's plants PlantStream(CertificateStreamSeed(S), p) are not those of the
/// study, the tuning or the RR derivation seeded with the same S (which use PlantStream(S, p)).
std::uint64_t CertificateStreamSeed(std::uint64_t seed);

struct CertifyOptions {
  /// The study: plants (N), the grid (the impedance region), reference, tolerance, the
  /// distribution (human_distribution, else relative_std), threads, progress. Its seed is the
  /// certificate's seed S (the plants use CertificateStreamSeed(S)); verdicts_only, keep_radii and
  /// histogram_bins are set by Certify (the eigenvalue-free verdict path, nothing kept per test).
  RobustnessOptions study;
  /// 1 − β, in (0, 1).
  double confidence = 0.99;

  bool IsValid(std::string* why) const;
};

struct CertifyResult {
  long long plants = 0;    ///< N
  long long failures = 0;  ///< k: plants not MSS-stable at some grid point
  double confidence = 0.0;
  double violation_bound = 1.0;  ///< ε (ClopperPearsonUpper)
  std::uint64_t seed = 0, stream_seed = 0;
  /// True when the plants came from a person's distribution (human_distribution), false for
  /// the generic relative_std spread (the statement says which).
  bool person_distribution = false;
  /// The study on the certificate's plants (verdict counts, per-plant fractions, humans).
  RobustnessResult study;
  /// kConverged once every plant is decided (iterations = N); warnings, e.g. the generic
  /// relative_std spread rather than a person's distribution.
  core::Outcome outcome;

  /// The certificate in plain words (one paragraph, the region and 1 − ε).
  std::string Statement() const;
};

/// The safe impedance region of a study (the person's "stiffest virtual impedance"): the largest
/// K_v,max on the study's grid such that at every point of [K_v,lo, K_v,max] × [B_v,lo, B_v,hi]
/// (the grid's B_v range, every column from the first) every plant of the study is mean-square
/// stable with a margin: its verdict stable (study.mss_stable_fraction 1) and √r_σ(𝒯) ≤ 1 − margin
/// (the |λ| scale: at a step T_s the second moment's envelope decays at least as e^{−2 margin t/T_s}).
/// Needs the radii path (finite worst radii per grid point).
struct SafeRegion {
  bool found = false;          ///< false: the first K_v column is not safe
  int K_points = 0;            ///< safe columns, from the grid's first K_v
  double K_v[2] = {0.0, 0.0};  ///< [K_v,lo, K_v,max] (found only)
  double B_v[2] = {0.0, 0.0};  ///< the grid's B_v range
  double margin = 0.0;
  /// max r_σ(𝒯) over the region's points (|λ|² scale; found only).
  double worst_mss_radius = 0.0;
  /// The first point beyond the region (or of the first column) that is not safe, and why; "" when
  /// the whole grid is safe.
  std::string limit;
};
/// Throws std::invalid_argument for a margin outside [0, 1) or a study without radii.
[[nodiscard]] SafeRegion SafeImpedanceRegion(const RobustnessResult& study, double margin);

/// Runs the study on the certificate's plants and bounds the violation probability.
/// Throws std::invalid_argument for invalid options or problem (as RunRobustnessStudy, and
/// "confidence: expected a number in (0, 1)").
[[nodiscard]] CertifyResult Certify(const RobustnessProblem& problem, const CertifyOptions& options);

/// A scenario's certificate as `mjls certify` and mjls.certify make it: the gains designed on its
/// nominal plant, with `safe_region` the region searched first (SafeImpedanceRegion on the study
/// of robustness.plants_per_mode plants, the seed's own stream), then Certify on that region.
struct ScenarioCertifyOptions {
  core::DesignMethod controller = core::DesignMethod::kLqr;
  /// The certificate's study (the region's grid, N, seed S, threads, progress) and confidence.
  CertifyOptions certify;
  bool safe_region = false;
  double margin = 1e-3;  ///< of the safe region, on the |λ| scale, in [0, 1)
  /// Called as each stage starts with what it does and its plants (0: no count); empty: none.
  std::function<void(const std::string& stage, long long plants)> stage;
};

struct ScenarioCertificate {
  std::vector<Eigen::MatrixXd> K;  ///< u = K x, designed on the nominal plant
  std::optional<SafeRegion> region;  ///< with safe_region
  long long search_plants = 0;       ///< the plants the region was searched on
  CertifyResult result;              ///< empty unless outcome succeeded
  /// kConverged; kNumericalFailure when the design diverged or no safe region exists (the message says which;
  /// nothing is certified then).
  core::Outcome outcome;
};

/// What a user asks of a certificate (`mjls certify`, mjls.certify), over the scenario's own
/// `robustness:` and design.
struct CertifyRequest {
  std::optional<core::DesignMethod> controller;  ///< unset: the scenario's `controller:`, else LQR-DMJLS
  std::optional<int> plants;                     ///< N; unset: kDefaultCertificatePlants
  double confidence = 0.99;                      ///< 1 − β, in (0, 1)
  std::optional<std::uint64_t> seed;             ///< S; unset: robustness.seed
  std::optional<std::array<double, 2>> K_v;      ///< the region's [lo, hi]; unset: robustness.K_v
  std::optional<std::array<double, 2>> B_v;      ///< unset: robustness.B_v
  std::optional<std::array<int, 2>> grid;        ///< (nK, nB); unset: robustness.grid
  bool safe_region = false;                      ///< search the stiffest safe region first (SafeImpedanceRegion)
  double margin = 1e-3;                          ///< of the safe region, on the |λ| scale, in [0, 1)
  int threads = 1;

  /// The checks that need no scenario (confidence, plants, margin, threads), so that a caller can
  /// make them before any computation; *why names the field ("margin: ..."). CertifyOptionsFor
  /// makes them too.
  bool IsValid(std::string* why) const;
};
inline constexpr int kDefaultCertificatePlants = 10000;

/// The certificate's options for `request` over *scenario, whose robustness region, grid and
/// seed it sets. Every check runs before any computation: throws std::invalid_argument naming
/// the request's field ("confidence: ...", "K_v: ...") or the scenario's ("robustness.grid: ...").
[[nodiscard]] ScenarioCertifyOptions CertifyOptionsFor(const CertifyRequest& request, Scenario* scenario);

/// Throws std::invalid_argument for an invalid scenario or options (as Certify, and "margin: ...").
[[nodiscard]] ScenarioCertificate CertifyScenario(const Scenario& scenario, const ScenarioCertifyOptions& options);

}  // namespace mjls::hri
