#include "mjls/hri/robustness.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "mjls/core/batch_stability.h"
#include "mjls/core/format.h"
#include "mjls/core/parallel_for.h"
#include "mjls/core/row_family_stability.h"
#include "checks.h"
#include "radius_bins.h"
#include "robustness_tally.h"

namespace mjls::hri {

std::vector<double> Linspace(double lo, double hi, int n) {
  if (n < 1) throw std::invalid_argument("grid: expected an integer >= 1");
  std::vector<double> v(static_cast<std::size_t>(n));
  if (n == 1) {
    v[0] = lo;
    return v;
  }
  for (int k = 0; k < n; ++k) v[k] = lo + (hi - lo) * static_cast<double>(k) / (n - 1);
  v[n - 1] = hi;  // exact end point
  return v;
}

std::vector<HumanParameters> PerturbedPlant(const std::vector<HumanParameters>& nominal,
                                            const HumanRelativeStd& relative_std,
                                            std::uint64_t seed, std::uint64_t index) {
  return PerturbedPlant(HumanSampler(nominal, relative_std), seed, index);
}

namespace {

using internal::BinRecord;
using internal::Tally;

void CheckProblem(const RobustnessProblem& p) {
  p.robot.Validate();
  core::MarkovChain chain(p.transition);  // throws "transition: ..."
  if (static_cast<int>(p.nominal.size()) != chain.num_modes())
    throw std::invalid_argument("human_modes: expected one entry per mode of the transition matrix");
  for (std::size_t i = 0; i < p.nominal.size(); ++i)
    p.nominal[i].Validate(internal::ItemKey("human_modes", static_cast<int>(i)));
  if (p.K.size() != p.nominal.size())
    throw std::invalid_argument("K: expected one gain per mode");
  for (std::size_t i = 0; i < p.K.size(); ++i)
    if (p.K[i].rows() != 1 || p.K[i].cols() != 4 || !p.K[i].allFinite())
      throw std::invalid_argument("K of mode " + std::to_string(i + 1) + ": expected a finite 1x4 gain");
  if (!(p.sample_time > 0.0) || !std::isfinite(p.sample_time))
    throw std::invalid_argument("sample_time: expected a positive number");
}

// One thread's share of the plants, [begin, end).
struct Worker {
  const RobustnessProblem* problem;
  const RobustnessOptions* options;
  const HumanSampler* sampler;
  const std::vector<double>* K_v;
  const std::vector<double>* B_v;
  std::vector<HumanParameters>* humans;  // written at disjoint indices
  std::vector<double>* per_mode;         // per test, disjoint indices (empty unless keep_radii)
  std::vector<double>* mss;
  std::vector<double>* plant_pm;         // per plant, disjoint indices
  std::vector<double>* plant_ms;
  BinRecord* record;                     // per test, disjoint indices (a histogram study)

  // A plant's loops: A = A₁ − B_v·Gw − K_v·Gp per mode (see Run), and its
  // structural z = 1 per mode: `unit` when a vector v has (A₁ − I)v = 0 and
  // Gw v = 0 to rounding (so A v = v for every B_v; in the SRPAR model v spans
  // ker(F − I) ∩ ker K = span{e3, e4} ∩ ker K: the unit eigenvalue of F has two
  // eigenvectors and one input, PBH), `fixed_by_K_v` when also Gp v = 0 (then
  // for every K_v; otherwise at K_v = 0 only).
  template <typename MatN>
  struct PlantLoops {
    std::vector<MatN> A1, Gw, Gp;
    std::vector<char> unit, fixed_by_K_v;
    std::vector<Eigen::Matrix<double, MatN::RowsAtCompileTime, 1>> v;  // the unit eigenvector, where `unit`

    // A with each structural mode's unit eigenvalue deflated (A_i − v_i v_iᵀ: 1 becomes 0).
    void Deflate(const std::vector<MatN>& A, std::uint64_t mask, std::vector<MatN>* deflated) const {
      for (std::size_t i = 0; i < A.size(); ++i)
        (*deflated)[i] = core::StructuralMode(mask, static_cast<int>(i)) ? MatN(A[i] - v[i] * v[i].transpose()) : A[i];
    }

    // Bit i: mode i has the structural z = 1 at this K_v.
    std::uint64_t StructuralMask(double kv) const {
      std::uint64_t mask = 0;
      for (std::size_t i = 0; i < unit.size() && i < 64; ++i)
        if (unit[i] && (kv == 0.0 || fixed_by_K_v[i])) mask |= std::uint64_t{1} << i;
      return mask;
    }
  };

  // Whether (A₁ − I)v = 0 and Gw v = 0 have a solution v ≠ 0 to rounding, and whether Gp v = 0 then.
  template <typename MatN, typename VecN>
  static void StructuralUnit(const MatN& A1, const MatN& Gw, const MatN& Gp, char* unit, char* fixed_by_K_v,
                             VecN* unit_vector) {
    const Eigen::Index n = A1.rows();
    Eigen::MatrixXd M(2 * n, n);
    M.topRows(n) = A1 - MatN::Identity(n, n);
    M.bottomRows(n) = Gw;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
    const double eps = std::numeric_limits<double>::epsilon();
    const double threshold = 16.0 * n * eps * std::max(1.0, M.norm() + 1.0);
    *unit = svd.singularValues()(n - 1) <= threshold;
    const Eigen::VectorXd v = svd.matrixV().col(n - 1);
    *fixed_by_K_v = *unit && (Gp * v).norm() <= 16.0 * n * eps * std::max(1.0, Gp.norm());
    *unit_vector = v;
  }

  // The perturbed humans of plant p (stored in *humans) and its loops.
  template <typename MatN>
  void BuildPlant(int p, PlantLoops<MatN>* loops) const {
    const int s = static_cast<int>(problem->nominal.size());
    const double c = options->reference == ReferenceConversion::kTorque ? 1.0 : 1.0 / problem->robot.jacobian;
    const std::vector<HumanParameters> h = PerturbedPlant(*sampler, options->seed, static_cast<std::uint64_t>(p));
    loops->A1.resize(s);
    loops->Gw.resize(s);
    loops->Gp.resize(s);
    loops->unit.assign(s, 0);
    loops->fixed_by_K_v.assign(s, 0);
    loops->v.resize(s);
    for (int i = 0; i < s; ++i) {
      (*humans)[static_cast<std::size_t>(p) * s + i] = h[i];
      const SrparDiscrete plant = BuildSrparDiscrete(problem->robot, h[i], problem->sample_time);
      const Eigen::MatrixXd& K = problem->K[i];
      const Eigen::MatrixXd z = plant.C2 + plant.D2 * K;  // 2×4: rows ω_l, φ_l
      loops->A1[i] = plant.F + plant.B * K;
      loops->Gw[i] = c * plant.B_r * z.row(0);
      loops->Gp[i] = c * plant.B_r * z.row(1);
      StructuralUnit(loops->A1[i], loops->Gw[i], loops->Gp[i], &loops->unit[i], &loops->fixed_by_K_v[i],
                     &loops->v[i]);
    }
  }

  template <int N, int S>
  void Run(int begin, int end, Tally* tally) const {
    using Kernel = core::StabilityKernel<N, S>;
    using MatN = typename Kernel::MatN;
    const int s = static_cast<int>(problem->nominal.size());
    const int nK = options->grid_K, nB = options->grid_B;
    const long long points = static_cast<long long>(nK) * nB;
    const bool verdicts = options->verdicts_only;
    const bool keep = options->keep_radii && !verdicts;
    Kernel kernel(problem->transition, 4, options->tolerance);
    // A plant's loops differ in their last (integrator) row only: with fixed
    // sizes, its grid is one family of core::RowFamilyKernel (the first
    // three rows of Gw and Gp are zero, so A's are A1's bit for bit).
    using VerdictKernel = std::conditional_t<Kernel::kFixed, core::RowFamilyKernel<N, S>, Kernel>;
    VerdictKernel verdict_kernel(problem->transition, 4, options->tolerance);
    const bool histogram = !keep && !verdicts && options->histogram_bins > 0;
    std::vector<MatN> A(s), deflated(s);
    // Per mode: A = F + B K + c B_r [−B_v −K_v](C2 + D2 K) = A₁ − c B_r (B_v z_ω + K_v z_φ),
    // with z_ω, z_φ the rows of C2 + D2 K. A₁ and the two rank-one terms are
    // computed once per plant; a grid point only combines them.
    PlantLoops<MatN> loops;
    const std::vector<MatN>&A1 = loops.A1, &Gw = loops.Gw, &Gp = loops.Gp;
    for (int p = begin; p < end; ++p) {
      BuildPlant(p, &loops);
      long long stable_pm = 0, stable_ms = 0;
      for (int iK = 0; iK < nK; ++iK) {
        for (int iB = 0; iB < nB; ++iB) {
          const double kv = (*K_v)[iK], bv = (*B_v)[iB];
          for (int i = 0; i < s; ++i) A[i] = A1[i] - bv * Gw[i] - kv * Gp[i];
          const long long point = iK * nB + iB;
          const std::uint64_t structural = loops.StructuralMask(kv);
          if (structural != 0) loops.Deflate(A, structural, &deflated);
          const std::vector<MatN>* unit = structural != 0 ? &deflated : nullptr;
          std::pair<bool, bool> stable;
          if (verdicts) {
            const typename Kernel::Verdicts v = verdict_kernel.Decide(A, structural, unit);
            stable = tally->AddVerdicts(point, v.per_mode, v.mean_square);
            if (kv >= options->worst_mss_radius_K_v_min)
              tally->BoundWorstMss(&kernel, A, v.mean_square, options->tolerance);
          } else if (histogram) {
            const double worst = kernel.PerModeRadius(A);
            const long long t = static_cast<long long>(p) * points + point;
            double rm;
            const core::TestVerdict ms =
                tally->MssForHistogram(&kernel, A, point, *options, &rm, &record->low[t], &record->high[t]);
            record->per_mode[t] = worst;
            if (std::isfinite(worst)) {
              tally->min_pm = std::min(tally->min_pm, worst);
              tally->max_pm = std::max(tally->max_pm, worst);
            }
            stable = tally->Add(point, worst, rm, kernel.PerModeVerdictOfRadius(A, worst, structural, unit), ms);
          } else if (!keep) {
            // Only the grid point's worst radii: r_σ(𝒯) where it may raise the worst so far.
            const double worst = kernel.PerModeRadius(A);
            double rm;
            const core::TestVerdict ms = kernel.MeanSquareVerdictAbove(A, tally->worst_ms[point], &rm);
            stable = tally->Add(point, worst, rm, kernel.PerModeVerdictOfRadius(A, worst, structural, unit), ms);
          } else {
            const double worst = kernel.PerModeRadius(A);
            const double rm = kernel.MeanSquareRadius(A);
            const core::TestVerdict pm = kernel.PerModeVerdictOfRadius(A, worst, structural, unit);
            stable = tally->Add(point, worst, rm, pm, kernel.MeanSquareVerdictOfRadius(A, rm));
            const long long t = static_cast<long long>(p) * points + point;
            (*per_mode)[t] = worst;
            (*mss)[t] = rm;
          }
          stable_pm += stable.first;
          stable_ms += stable.second;
        }
      }
      (*plant_pm)[p] = static_cast<double>(stable_pm) / static_cast<double>(points);
      (*plant_ms)[p] = static_cast<double>(stable_ms) / static_cast<double>(points);
      if (options->progress) options->progress(1);
    }
    tally->fallbacks += kernel.fallbacks() + verdict_kernel.fallbacks();
  }

  // The binning pass of a histogram study: the bins of the tests of plants
  // [begin, end) in *counts (bins on range.lo, range.hi). An MSS radius pass 1
  // did not compute is binned by certificates at the edges of the bins its
  // bracket spans (the previous test's bin first), else computed.
  template <int N, int S>
  void Bin(int begin, int end, const RadiusHistogram& range, const std::vector<double>& thresholds,
           RadiusHistogram* counts, long long* radii) const {
    using Kernel = core::StabilityKernel<N, S>;
    using MatN = typename Kernel::MatN;
    const int s = static_cast<int>(problem->nominal.size());
    const int nB = options->grid_B;
    const long long points = static_cast<long long>(options->grid_K) * nB;
    Kernel kernel(problem->transition, 4, options->tolerance);
    std::vector<MatN> A(s);
    PlantLoops<MatN> loops;
    auto bin = [&](double x) { return RadiusBin(x, range); };
    for (int p = begin; p < end; ++p) {
      bool built = false;
      int guess = 0;
      for (long long point = 0; point < points; ++point) {
        const long long t = static_cast<long long>(p) * points + point;
        if (std::isfinite(record->per_mode[t])) ++counts->per_mode[bin(record->per_mode[t])];
        const double low = record->low[t], high = record->high[t];
        if (!(low < high)) {  // computed in pass 1
          if (std::isfinite(low)) ++counts->mss[guess = bin(low)];
          continue;
        }
        int b = bin(low) == bin(high) ? bin(low) : -1;
        if (b < 0) {
          if (!built) BuildPlant(p, &loops);
          built = true;
          const double kv = (*K_v)[point / nB], bv = (*B_v)[point % nB];
          for (int i = 0; i < s; ++i) A[i] = loops.A1[i] - bv * loops.Gw[i] - kv * loops.Gp[i];
          kernel.PrepareMeanSquareBounds(A);  // a finite loop: pass 1 bracketed its radius
          b = internal::MssBinByCertificates(&kernel, thresholds, bin(low), bin(high), guess);
        }
        if (b < 0) {
          ++*radii;
          const double r = kernel.MeanSquareRadius(A);
          if (!std::isfinite(r)) continue;
          b = bin(r);
        }
        ++counts->mss[guess = b];
      }
    }
  }

  void DispatchBin(int begin, int end, const RadiusHistogram& range, const std::vector<double>& thresholds,
                   RadiusHistogram* counts, long long* radii) const {
    if (problem->nominal.size() == 2)
      Bin<4, 2>(begin, end, range, thresholds, counts, radii);
    else
      Bin<Eigen::Dynamic, Eigen::Dynamic>(begin, end, range, thresholds, counts, radii);
  }

  void Dispatch(int begin, int end, Tally* tally) const {
    if (problem->nominal.size() == 2)
      Run<4, 2>(begin, end, tally);
    else
      Run<Eigen::Dynamic, Eigen::Dynamic>(begin, end, tally);
  }
};

}  // namespace

double WorstMssRadius(const RobustnessResult& result, double K_v_min) {
  if (!result.radii && K_v_min == result.worst_mss_radius_K_v_min) return result.worst_mss_radius_from_K_v;
  double worst = -std::numeric_limits<double>::infinity();
  for (const GridPointSummary& g : result.grid)
    if (g.K_v >= K_v_min) worst = std::max(worst, g.worst_mss_radius);
  return worst;
}

namespace {

// A distributed study: every process computed its block of plants; combine the
// tallies (integer sums and maxima: exact, so the same as one process merging
// its chunks) and the worker threads used.
void AllReduce(core::Communicator* comm, Tally* t, int* threads) {
  const std::size_t points = t->grid_pm.size();
  std::vector<long long> counts(t->grid_pm);
  counts.insert(counts.end(), t->grid_ms.begin(), t->grid_ms.end());
  counts.insert(counts.end(), {t->per_mode_only, t->mss_only, t->non_finite, t->fallbacks, *threads, t->bounded_radii});
  for (const auto* per_point : {&t->point_pm, &t->point_ms})
    for (const VerdictCounts& c : *per_point)
      counts.insert(counts.end(), {c.stable, c.structural, c.unstable, c.undecided});
  comm->AllReduceSum(&counts);
  std::copy(counts.begin(), counts.begin() + points, t->grid_pm.begin());
  std::copy(counts.begin() + points, counts.begin() + 2 * points, t->grid_ms.begin());
  t->per_mode_only = counts[2 * points];
  t->mss_only = counts[2 * points + 1];
  t->non_finite = counts[2 * points + 2];
  t->fallbacks = counts[2 * points + 3];
  *threads = static_cast<int>(counts[2 * points + 4]);
  t->bounded_radii = counts[2 * points + 5];
  std::size_t k = 2 * points + 6;
  for (auto* per_point : {&t->point_pm, &t->point_ms}) {
    for (VerdictCounts& c : *per_point) {
      c.stable = counts[k++];
      c.structural = counts[k++];
      c.unstable = counts[k++];
      c.undecided = counts[k++];
    }
  }
  // Worst radii are finite or +∞ (Tally::Worse maps NaN to +∞), never NaN.
  std::vector<double> worst(t->worst_pm);
  worst.insert(worst.end(), t->worst_ms.begin(), t->worst_ms.end());
  worst.push_back(t->worst_bounded);
  comm->AllReduceMax(&worst);
  std::copy(worst.begin(), worst.begin() + points, t->worst_pm.begin());
  std::copy(worst.begin() + points, worst.begin() + 2 * points, t->worst_ms.begin());
  t->worst_bounded = worst.back();
}

// The per-test radii of the other processes' plants (plant-major, so each
// process's tests are one block), copied bit for bit.
void AllGatherRadii(core::Communicator* comm, int plants, long long points, RobustnessResult* r) {
  std::vector<int> counts(static_cast<std::size_t>(comm->size()));
  for (int k = 0; k < comm->size(); ++k) {
    const core::Block b = core::BlockOf(plants, comm->size(), k);
    counts[k] = static_cast<int>((b.end - b.begin) * points);  // ≤ kMaxStoredTests (IsValid)
  }
  comm->AllGather(&r->per_mode_radius, counts);
  comm->AllGather(&r->mss_radius, counts);
}

// The per-plant stable fractions of the other processes' plants, copied bit for bit.
void AllGatherPlantFractions(core::Communicator* comm, int plants, RobustnessResult* r) {
  std::vector<int> counts(static_cast<std::size_t>(comm->size()));
  for (int k = 0; k < comm->size(); ++k) {
    const core::Block b = core::BlockOf(plants, comm->size(), k);
    counts[k] = b.end - b.begin;
  }
  comm->AllGather(&r->plant_per_mode_stable_fraction, counts);
  comm->AllGather(&r->plant_mss_stable_fraction, counts);
}

// The perturbed humans of the other processes' plants, gathered (3 doubles
// per mode and plant, copied bit for bit) rather than drawn again: seeding a
// plant's stream costs ~10 µs, 10 s per rank for 10⁶ plants, while the whole
// table is 48 MB for 10⁶ two-mode plants, one message.
void AllGatherHumans(core::Communicator* comm, int plants, std::vector<HumanParameters>* humans) {
  const std::size_t per_plant = 3 * humans->size() / static_cast<std::size_t>(plants);
  std::vector<int> counts(static_cast<std::size_t>(comm->size()));
  for (int k = 0; k < comm->size(); ++k) {
    const core::Block b = core::BlockOf(plants, comm->size(), k);
    counts[k] = static_cast<int>((b.end - b.begin) * per_plant);  // plants·modes·3 ≤ 2e9 (RunRobustnessStudy)
  }
  std::vector<double> packed(3 * humans->size());
  for (std::size_t k = 0; k < humans->size(); ++k) {
    packed[3 * k] = (*humans)[k].J_h;
    packed[3 * k + 1] = (*humans)[k].C_h;
    packed[3 * k + 2] = (*humans)[k].K_h;
  }
  comm->AllGather(&packed, counts);
  for (std::size_t k = 0; k < humans->size(); ++k)
    (*humans)[k] = {packed[3 * k], packed[3 * k + 1], packed[3 * k + 2]};
}

// The histogram of a histogram study (pass 2, RobustnessOptions::histogram_bins):
// its range is that of the finite radii of pass 1, exact (the smallest and the
// largest radius were computed), and every test is binned as its radius would be.
void BinTests(const Worker& worker, const RobustnessOptions& options, const Tally& total, RobustnessResult* result) {
  RadiusHistogram& h = result->histogram;
  h.bins = options.histogram_bins;
  result->marginal_band = options.marginal_band;
  result->marginal_mss = total.marginal;
  result->histogram_radii = total.histogram_radii;
  const double lo = std::min(total.min_pm, total.min_ms), hi = std::max(total.max_pm, total.max_ms);
  if (!(lo <= hi)) return;  // no finite radius: no bins
  h = RadiusHistogramLayout(lo, hi, options.histogram_bins);
  const std::vector<double> thresholds = internal::BinThresholds(h);
  RadiusHistogram zero = h;
  zero.per_mode.assign(static_cast<std::size_t>(h.bins), 0);
  zero.mss = zero.per_mode;
  const int max_chunks = std::max(1, std::min(options.threads, options.plants));
  std::vector<RadiusHistogram> counts(static_cast<std::size_t>(max_chunks), zero);
  std::vector<long long> radii(static_cast<std::size_t>(max_chunks), 0);
  core::ParallelFor(options.plants, options.threads, [&](int begin, int end, int chunk) {
    worker.DispatchBin(begin, end, h, thresholds, &counts[chunk], &radii[chunk]);
  });
  h = zero;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    for (int b = 0; b < h.bins; ++b) {
      h.per_mode[b] += counts[k].per_mode[b];
      h.mss[b] += counts[k].mss[b];
    }
    result->histogram_radii += radii[k];
  }
}

// Fractions and per-grid-point summaries from the total tally.
void Summarize(const RobustnessOptions& options, const Tally& total, RobustnessResult* result) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const long long points = result->num_points();
  result->grid.resize(static_cast<std::size_t>(points));
  result->per_mode_verdicts = result->mss_verdicts = VerdictCounts();
  long long stable_pm = 0, stable_ms = 0;
  for (int iK = 0; iK < options.grid_K; ++iK) {
    for (int iB = 0; iB < options.grid_B; ++iB) {
      const long long point = iK * options.grid_B + iB;
      GridPointSummary& g = result->grid[point];
      g.K_v = result->K_v_values[iK];
      g.B_v = result->B_v_values[iB];
      g.worst_per_mode_radius = result->radii ? total.worst_pm[point] : kNaN;
      g.worst_mss_radius = result->radii ? total.worst_ms[point] : kNaN;
      g.per_mode_stable_fraction = static_cast<double>(total.grid_pm[point]) / options.plants;
      g.mss_stable_fraction = static_cast<double>(total.grid_ms[point]) / options.plants;
      g.per_mode_verdicts = total.point_pm[point];
      g.mss_verdicts = total.point_ms[point];
      result->per_mode_verdicts += g.per_mode_verdicts;
      result->mss_verdicts += g.mss_verdicts;
      stable_pm += total.grid_pm[point];
      stable_ms += total.grid_ms[point];
      result->worst_per_mode_radius = Tally::Worse(result->worst_per_mode_radius, g.worst_per_mode_radius);
      result->worst_mss_radius = Tally::Worse(result->worst_mss_radius, g.worst_mss_radius);
    }
  }
  result->per_mode_only = total.per_mode_only;
  result->mss_only = total.mss_only;
  // A plant fails when one of its grid points is not MSS-stable: stable_ms / points < 1 exactly.
  result->mss_failed_plants = std::count_if(result->plant_mss_stable_fraction.begin(),
                                            result->plant_mss_stable_fraction.end(), [](double f) { return f < 1.0; });
  result->non_finite = total.non_finite;
  result->fallbacks = total.fallbacks;
  if (!result->radii && options.worst_mss_radius_K_v_min < std::numeric_limits<double>::infinity()) {
    result->worst_mss_radius_K_v_min = options.worst_mss_radius_K_v_min;
    result->worst_mss_radius_from_K_v = total.worst_bounded;
    result->bounded_radii = total.bounded_radii;
  }
  if (!result->radii) result->worst_per_mode_radius = result->worst_mss_radius = kNaN;
  const double tests = static_cast<double>(result->tests);
  result->per_mode_stable_fraction = static_cast<double>(stable_pm) / tests;
  result->mss_stable_fraction = static_cast<double>(stable_ms) / tests;
}

}  // namespace

RobustnessResult RunRobustnessStudy(const RobustnessProblem& problem,
                                    const RobustnessOptions& options) {
  const int s = static_cast<int>(problem.nominal.size());
  std::string why;
  if (!options.IsValidFor(s, &why)) throw std::invalid_argument("robustness." + why);
  CheckProblem(problem);
  core::Communicator* comm = options.communicator;
  const bool histogram = options.histogram_bins > 0 && !options.keep_radii && !options.verdicts_only;
  if (histogram && comm != nullptr)
    throw std::invalid_argument("robustness.histogram_bins: expected 0 in a distributed study (not supported)");

  RobustnessResult result;
  result.plants = options.plants;
  result.grid_K = options.grid_K;
  result.grid_B = options.grid_B;
  result.K_v_values = Linspace(options.K_v_min, options.K_v_max, options.grid_K);
  result.B_v_values = Linspace(options.B_v_min, options.B_v_max, options.grid_B);
  result.tolerance = options.tolerance;
  const long long points = result.num_points();
  result.tests = points * options.plants;
  result.humans.resize(static_cast<std::size_t>(options.plants) * s);
  result.plant_per_mode_stable_fraction.resize(static_cast<std::size_t>(options.plants));
  result.plant_mss_stable_fraction.resize(static_cast<std::size_t>(options.plants));
  result.radii = !options.verdicts_only;
  if (options.keep_radii && result.radii) {
    result.per_mode_radius.resize(static_cast<std::size_t>(result.tests));
    result.mss_radius.resize(static_cast<std::size_t>(result.tests));
  }

  BinRecord record;
  if (histogram)
    for (auto* v : {&record.per_mode, &record.low, &record.high}) v->resize(static_cast<std::size_t>(result.tests));

  // This process's plants: all of them, or its block of a distributed study.
  const core::Block mine =
      comm == nullptr ? core::Block{0, options.plants} : core::BlockOf(options.plants, comm->size(), comm->rank());
  const int count = mine.end - mine.begin;

  // Static contiguous split of the plants; every test writes its own slot and
  // the tallies are integer counts and maxima, so the result is bit-identical
  // for any thread count. An exception in a worker (e.g. a perturbed plant
  // that fails validation) is rethrown here after the join; in a distributed
  // study on every process, so that none is left waiting in a collective.
  const int max_chunks = std::max(1, std::min(options.threads, count));
  std::vector<Tally> tallies(static_cast<std::size_t>(max_chunks), Tally(points));
  const HumanSampler sampler(problem.nominal, options.relative_std, options.human_distribution);
  Worker worker{&problem, &options, &sampler, &result.K_v_values, &result.B_v_values,
                &result.humans, &result.per_mode_radius, &result.mss_radius,
                &result.plant_per_mode_stable_fraction, &result.plant_mss_stable_fraction, &record};
  std::exception_ptr error;
  try {
    result.threads = core::ParallelFor(count, options.threads, [&](int begin, int end, int chunk) {
      worker.Dispatch(mine.begin + begin, mine.begin + end, &tallies[static_cast<std::size_t>(chunk)]);
    });
  } catch (...) {
    if (comm == nullptr) throw;
    error = std::current_exception();
  }
  Tally total(points);
  for (const Tally& t : tallies) total.Merge(t);

  if (comm != nullptr) {
    std::vector<long long> failed{error ? 1 : 0};
    comm->AllReduceSum(&failed);
    if (error) std::rethrow_exception(error);
    if (failed[0] > 0) throw std::runtime_error("robustness: the study failed on another process");
    AllReduce(comm, &total, &result.threads);
    if (options.keep_radii && result.radii) AllGatherRadii(comm, options.plants, points, &result);
    AllGatherHumans(comm, options.plants, &result.humans);
    AllGatherPlantFractions(comm, options.plants, &result);
  }
  Summarize(options, total, &result);
  if (histogram) BinTests(worker, options, total, &result);
  return result;
}

}  // namespace mjls::hri
