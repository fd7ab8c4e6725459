#pragma once

// The robustness study of the paper's Section 6: perturbed human-robot plants
// (eq. 23), gains designed on the nominal plant, the impedance closed loop
// (eqs. 16-18) on a K_v × B_v grid, and verdicts under both the paper's
// per-mode criterion (eq. 19) and mean-square stability.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/distribution.h"
#include "mjls/core/progress.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/stability.h"
#include "mjls/hri/human_distribution.h"
#include "mjls/hri/srpar.h"

namespace mjls::hri {

/// The fixed part of a study: the nominal plant and the gains designed on it.
struct RobustnessProblem {
  RobotParameters robot;
  /// Nominal human per mode (Table 1); one per mode of `transition`.
  std::vector<HumanParameters> nominal;
  /// Row-stochastic s×s transition matrix.
  Eigen::MatrixXd transition;
  double sample_time = 0.002;
  /// u = K_i x, one 1×4 gain per mode (designed on the nominal plant).
  std::vector<Eigen::MatrixXd> K;
};

/// Bounds on a study's size (RobustnessOptions::IsValid). Kept per-test radii
/// take 16 bytes a test: at most kMaxStoredTests (1.6 GB). Otherwise nothing is
/// stored per test and the bound is one of time, about four core-days on either
/// path: kMaxRadiiTests on the radii path (≈ 30 µs a test), kMaxVerdictTests on
/// the verdict path (≈ 3 µs a test).
inline constexpr double kMaxStoredTests = 1e8;
/// Grid points per plant: each keeps a GridPointSummary (48 bytes) and is
/// visited for every plant, so a grid is bounded on its own (48 MB).
inline constexpr double kMaxGridPoints = 1e6;
inline constexpr double kMaxRadiiTests = 1e10;
inline constexpr double kMaxVerdictTests = 1e11;

/// Options of a study, with the paper's Section 6 as defaults where it says.
struct RobustnessOptions {
  /// Perturbed plants; each plant perturbs every mode independently (eq. 23).
  int plants = 1000;
  HumanRelativeStd relative_std;
  /// A person's plant distribution (robustness.human_distribution): when not empty, the
  /// humans are drawn from it (HumanSampler) and relative_std is not used.
  HumanDistribution human_distribution;
  /// Inclusive linspace grids; n = 1 uses the lower end only.
  double K_v_min = 0.0, K_v_max = 100.0;
  double B_v_min = 0.0, B_v_max = 20.0;
  int grid_K = 21, grid_B = 21;
  double epsilon = 0.03;
  ReferenceConversion reference = ReferenceConversion::kForce;
  /// Plant p draws from PlantStream(seed, p): results do not depend on threads.
  std::uint64_t seed = 1;
  /// Each criterion: stable iff its radius < 1 − (tolerance + bound), unstable iff > 1 +
  /// (tolerance + bound), else undecided; per mode, a radius 1 by a structural z = 1 (K_v = 0 in
  /// the SRPAR model: a vector v with (A₁ − I)v = 0 and G_ω v = 0, so A v = v for every B_v) is
  /// stable and counted "structural" when the other eigenvalues are inside (core::AssessMatrix).
  double tolerance = core::kStabilityTolerance;
  /// Worker threads (≥ 1), per process.
  int threads = 1;
  /// Keep every test's radii (plants × grid points doubles, twice).
  bool keep_radii = true;
  /// Only verdicts (fractions and counts), by the eigenvalue-free verdict path
  /// of core::StabilityKernel; no radii (keep_radii is then ignored and the
  /// worst radii are NaN). The verdicts equal those of the radii path.
  bool verdicts_only = false;
  /// With verdicts_only: also the largest MSS radius over the grid points with
  /// K_v ≥ this bound, exactly the radii path's hri::WorstMssRadius (same bits),
  /// in RobustnessResult::worst_mss_radius_from_K_v. A test's radius is computed
  /// only when the verdict path cannot prove it below the largest so far. +∞: not computed.
  double worst_mss_radius_K_v_min = std::numeric_limits<double>::infinity();
  /// On the radii path without kept radii (keep_radii = false): also the
  /// histogram of every test's radii in this many bins (RobustnessResult::
  /// histogram, the same counts as RadiusHistogramOf kept radii) and the count
  /// of marginal mean-square radii, 1 − tolerance ≤ r_σ(𝒯) ≤ 1 + marginal_band
  /// (RobustnessResult::marginal_mss). An MSS radius is computed only where
  /// Lyapunov certificates cannot place it in one bin (near a bin edge), at a
  /// grid point's worst, or at the smallest radius. 0: no histogram. Not with a communicator.
  int histogram_bins = 0;
  double marginal_band = 1e-6;
  /// The processes the plants are split over (not owned; nullptr: this process
  /// computes every plant). Process r computes the plants
  /// core::BlockOf(plants, size, r) with `threads` threads; the tallies (and
  /// the radii, if keep_radii) are then combined so that every process returns
  /// the same result, bit-identical to a one-process study. Collective: every
  /// process calls RunRobustnessStudy with the same problem and options.
  core::Communicator* communicator = nullptr;
  /// Called with 1 as each of this process's plants is done (from the worker threads); empty: not reported. No effect on
  /// the result. It may throw to abandon the study: rethrown after the join (each worker stops at its next call).
  core::ProgressCallback progress;

  /// The minimal-impedance case: K_v = B_v = 0, a single grid point.
  static RobustnessOptions MinimalImpedance(const RobustnessOptions& base);

  bool IsValid(std::string* why) const;
  /// IsValid, and the perturbed humans a study keeps (3 numbers per mode and
  /// plant, gathered with int counts) fit for `modes` human modes, and the
  /// memory the study keeps (EstimatedStudyBytes) is at most what this process
  /// can be given (core::AvailableMemory): "plants: ... need about 6.4 GB ...".
  bool IsValidFor(int modes, std::string* why) const;
};

/// The memory a study of these options keeps for `modes` modes, in bytes: per plant its perturbed
/// humans (3 doubles a mode) and its two stable fractions, 24·s + 16 (64 for the paper's two
/// modes); per test 16 more when the radii are kept (keep_radii), 24 when binned (histogram_bins).
double EstimatedStudyBytes(const RobustnessOptions& options, int modes);
/// What EstimatedStudyBytes counts, in words, for a message.
std::string MemoryWhat(const RobustnessOptions& options, int modes);

/// Tests by three-valued verdict under one criterion (core::Verdict). `stable` and `structural`
/// are disjoint: `structural` counts the tests stable only because of a structural z = 1
/// ("marginal (structural z = 1)": the per-mode radius is 1 up to rounding, the other
/// eigenvalues are inside), per mode only; the paper's "≤ 1" holds for stable + structural.
struct VerdictCounts {
  long long stable = 0, structural = 0, unstable = 0, undecided = 0;
  VerdictCounts& operator+=(const VerdictCounts& o) {
    stable += o.stable, structural += o.structural, unstable += o.unstable, undecided += o.undecided;
    return *this;
  }
};

/// Per grid point: the worst radii over plants, the stable fractions and the verdict counts.
struct GridPointSummary {
  double K_v = 0.0;
  double B_v = 0.0;
  double worst_per_mode_radius = 0.0;
  double worst_mss_radius = 0.0;  ///< r_σ(𝒯), on the |λ|² scale
  double per_mode_stable_fraction = 0.0;
  double mss_stable_fraction = 0.0;
  /// The point's tests (one per plant) by verdict: each criterion's four counts sum to the plants,
  /// and the points' counts sum to RobustnessResult::per_mode_verdicts, mss_verdicts.
  VerdictCounts per_mode_verdicts, mss_verdicts;
};

/// Counts of radii in `bins` equal bins of width `width` with an edge at r = 1 (so that no bin
/// mixes radii below 1 with radii at or above it): bin b is [1 + (b − below)·width,
/// 1 + (b − below + 1)·width), the last one closed; lo = 1 − below·width ≤ the smallest and
/// hi = 1 + (bins − below)·width ≥ the largest finite radius of either criterion
/// (RadiusHistogramLayout). per_mode and mss are empty when no radius is finite.
struct RadiusHistogram {
  int bins = 0;
  double lo = 0.0, hi = 0.0;
  double width = 0.0;  ///< > 0
  int below = 0;       ///< bins below r = 1 (bin `below` starts at 1 exactly)
  std::vector<long long> per_mode, mss;
};

/// The bins (no counts) for finite radii in [min_radius, max_radius] (min ≤ max): width
/// = (max(max_radius, 1) − min(min_radius, 1)) / (bins − 1) (1e-12 / (bins − 1) when that span
/// is 0), below = ⌈(1 − min_radius)/width⌉ bins under 1, the rest above. bins ≥ 2 (with one bin,
/// width is the span and the bin may hold radii on both sides of 1).
RadiusHistogram RadiusHistogramLayout(double min_radius, double max_radius, int bins);

/// The bin of a finite radius x: below + ⌊(x − 1)/width⌋, clamped to [0, bins − 1]. Exact at the
/// edge 1: x < 1 gives a bin < below and x ≥ 1 a bin ≥ below (x − 1 is rounded toward its sign).
int RadiusBin(double x, const RadiusHistogram& layout);

/// Result of a study. Test t = plant · num_points + point, point = iK · grid_B + iB.
struct RobustnessResult {
  int plants = 0;
  int grid_K = 0, grid_B = 0;
  long long tests = 0;
  std::vector<double> K_v_values, B_v_values;
  /// Fractions of tests stable under each criterion (the paper's 100 % / 49.16 %); per mode,
  /// the structural (marginal) tests included.
  double per_mode_stable_fraction = 0.0;
  double mss_stable_fraction = 0.0;
  /// The tests by verdict: stable, marginal (structural z = 1, per mode), unstable, undecided.
  VerdictCounts per_mode_verdicts, mss_verdicts;
  /// Tests stable under one criterion and not the other.
  long long per_mode_only = 0;  ///< per-mode stable, not mean-square stable
  long long mss_only = 0;       ///< mean-square stable, not per-mode stable
  double worst_per_mode_radius = 0.0;
  double worst_mss_radius = 0.0;
  /// Tests whose closed loop is not finite (counted unstable).
  long long non_finite = 0;
  /// grid_K · grid_B entries, point = iK · grid_B + iB (Figs. 3-4 data).
  std::vector<GridPointSummary> grid;
  /// Per test (if keep_radii): max_i r_σ(A_i) and r_σ(𝒯).
  std::vector<double> per_mode_radius;
  std::vector<double> mss_radius;
  /// Per plant: the fraction of its grid points stable under each criterion
  /// (f_p; the study fraction is their mean). Plants are independent draws and
  /// the grid points of one plant are not: the sampling error of a study
  /// fraction is that of the mean of f_p (hri::StableFractionStandardError).
  std::vector<double> plant_per_mode_stable_fraction;
  std::vector<double> plant_mss_stable_fraction;
  /// Plants not mean-square stable (verdict unstable or undecided) at one grid point or more:
  /// those with plant_mss_stable_fraction < 1 (the failures of a certificate, hri::Certify).
  long long mss_failed_plants = 0;
  /// The perturbed humans, plants × modes (plant-major).
  std::vector<HumanParameters> humans;
  double tolerance = core::kStabilityTolerance;
  /// Worker threads used, summed over the processes of a distributed study.
  int threads = 1;
  /// False for a verdicts_only study: no radii (worst radii NaN, per-test empty).
  bool radii = true;
  /// Verdicts the verdict path left to the eigenvalues (near r_σ = 1).
  long long fallbacks = 0;
  /// A verdicts_only study's RobustnessOptions::worst_mss_radius_K_v_min and the
  /// largest MSS radius over its grid points with K_v at or above it (−∞: none).
  double worst_mss_radius_K_v_min = std::numeric_limits<double>::infinity();
  double worst_mss_radius_from_K_v = -std::numeric_limits<double>::infinity();
  /// Radii the bound above computed (the other tests were proved below it).
  long long bounded_radii = 0;
  /// With RobustnessOptions::histogram_bins > 0: the radii histogram, the
  /// marginal MSS count for marginal_band (−1: not computed), and the MSS
  /// radii computed (the other tests were binned by certificates).
  RadiusHistogram histogram;
  double marginal_band = 0.0;
  long long marginal_mss = -1;
  long long histogram_radii = 0;

  long long num_points() const { return static_cast<long long>(grid_K) * grid_B; }
};

/// Inclusive linspace: n = 1 gives {lo}; n ≥ 2 gives lo + (hi − lo)·k/(n − 1).
std::vector<double> Linspace(double lo, double hi, int n);

/// The perturbed humans of plant `index` (one per nominal mode, drawn in mode
/// order from PlantStream(seed, index)): PerturbedPlant(HumanSampler(nominal, relative_std), ...).
std::vector<HumanParameters> PerturbedPlant(const std::vector<HumanParameters>& nominal,
                                            const HumanRelativeStd& relative_std,
                                            std::uint64_t seed, std::uint64_t index);

/// The histogram of a study's radii in `bins` bins: the study's own
/// (RobustnessOptions::histogram_bins = bins) or that of its kept per-test
/// radii. Throws std::invalid_argument when it has neither (bins ≥ 1).
RadiusHistogram RadiusHistogramOf(const RobustnessResult& result, int bins);

/// The largest worst MSS radius over the grid points with K_v ≥ K_v_min
/// (−∞ when there is none; +∞ when a radius is not finite). A verdicts_only
/// study knows it only for its worst_mss_radius_K_v_min (−∞ otherwise, no radii).
double WorstMssRadius(const RobustnessResult& result, double K_v_min);

/// Runs the study. Throws std::invalid_argument for invalid options or an inconsistent problem (sizes, robot,
/// chain), on every process alike, before any collective operation. Bit-identical for any thread and process
/// count (except `threads`, the total used). Cost: plants × grid_K × grid_B tests, each a closed loop (s 4×4) decided
/// on the s·10-unknown second-moment operator (core::StabilityKernel); 2 doubles per test kept with keep_radii.
[[nodiscard]] RobustnessResult RunRobustnessStudy(const RobustnessProblem& problem,
                                                  const RobustnessOptions& options);

}  // namespace mjls::hri
