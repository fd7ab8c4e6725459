#include "mjls/core/batch_stability.h"

#include <stdexcept>
#include <string>

#include "mjls/core/parallel_for.h"

namespace mjls::core {
namespace {

void CheckLoops(const MarkovChain& chain, const std::vector<std::vector<Eigen::MatrixXd>>& loops) {
  const Eigen::Index n = loops.empty() || loops[0].empty() ? 0 : loops[0][0].rows();
  for (std::size_t b = 0; b < loops.size(); ++b) {
    if (static_cast<int>(loops[b].size()) != chain.num_modes())
      throw std::invalid_argument("loops[" + std::to_string(b) + "]: expected one matrix per mode (" +
                                  std::to_string(chain.num_modes()) + "), got " +
                                  std::to_string(loops[b].size()));
    for (const Eigen::MatrixXd& A : loops[b])
      if (A.rows() != n || A.cols() != n)
        throw std::invalid_argument("loops[" + std::to_string(b) +
                                    "]: expected square matrices of the size of loops[0][0]");
  }
}

template <int N, int S>
void AssessRange(const MarkovChain& chain, const std::vector<std::vector<Eigen::MatrixXd>>& loops,
                 const BatchStabilityOptions& options, int begin, int end, BatchStabilityResult* out,
                 long long* fallbacks, long long* non_finite) {
  using Kernel = StabilityKernel<N, S>;
  const int n = static_cast<int>(loops[0][0].rows());
  Kernel kernel(chain.transition(), n, options.tolerance);
  std::vector<typename Kernel::MatN> A(static_cast<std::size_t>(chain.num_modes()));
  for (int b = begin; b < end; ++b) {
    for (std::size_t i = 0; i < A.size(); ++i) A[i] = loops[b][i];
    TestVerdict pm, ms;
    if (options.radii) {
      const double rp = kernel.PerModeRadius(A), rm = kernel.MeanSquareRadius(A);
      out->per_mode_radius[b] = std::isnan(rp) ? std::numeric_limits<double>::infinity() : rp;
      out->mss_radius[b] = std::isnan(rm) ? std::numeric_limits<double>::infinity() : rm;
      pm = kernel.PerModeVerdictOfRadius(A, rp);
      ms = kernel.MeanSquareVerdictOfRadius(A, rm);
    } else {
      const typename Kernel::Verdicts v = kernel.Decide(A);
      pm = v.per_mode;
      ms = v.mean_square;
    }
    out->per_mode_stable[b] = pm.stable;
    out->mss_stable[b] = ms.stable;
    out->per_mode_verdict[b] = pm.verdict;
    out->mss_verdict[b] = ms.verdict;
    *non_finite += !pm.finite || !ms.finite;
  }
  *fallbacks += kernel.fallbacks();
}

}  // namespace

BatchStabilityResult AssessBatch(const MarkovChain& chain,
                                 const std::vector<std::vector<Eigen::MatrixXd>>& loops,
                                 const BatchStabilityOptions& options) {
  if (!(options.tolerance >= 0.0) || !(options.tolerance < 1.0))
    throw std::invalid_argument("tolerance: expected a number in [0, 1)");
  if (options.threads < 1) throw std::invalid_argument("threads: expected an integer >= 1");
  CheckLoops(chain, loops);
  BatchStabilityResult result;
  const int count = static_cast<int>(loops.size());
  result.per_mode_stable.assign(loops.size(), 0);
  result.mss_stable.assign(loops.size(), 0);
  result.per_mode_verdict.assign(loops.size(), Verdict::kUnstable);
  result.mss_verdict.assign(loops.size(), Verdict::kUnstable);
  if (options.radii) {
    result.per_mode_radius.assign(loops.size(), 0.0);
    result.mss_radius.assign(loops.size(), 0.0);
  }
  if (count == 0) return result;
  const int n = static_cast<int>(loops[0][0].rows());
  const int s = chain.num_modes();
  std::vector<long long> fallbacks(static_cast<std::size_t>(std::min(options.threads, count)), 0);
  std::vector<long long> non_finite(fallbacks.size(), 0);
  ParallelFor(count, options.threads, [&](int begin, int end, int chunk) {
    long long* f = &fallbacks[static_cast<std::size_t>(chunk)];
    long long* nf = &non_finite[static_cast<std::size_t>(chunk)];
    // Fixed-size kernels for two modes and small physical models (SRPAR:
    // n = 4); every other size takes the dynamic kernel. Each fixed size is
    // a full instantiation of Eigen's fixed-size solvers: keep the list short.
    const int key = s == 2 ? n : 0;
    switch (key) {
      case 2: return AssessRange<2, 2>(chain, loops, options, begin, end, &result, f, nf);
      case 3: return AssessRange<3, 2>(chain, loops, options, begin, end, &result, f, nf);
      case 4: return AssessRange<4, 2>(chain, loops, options, begin, end, &result, f, nf);
      default:
        return AssessRange<Eigen::Dynamic, Eigen::Dynamic>(chain, loops, options, begin, end, &result, f, nf);
    }
  });
  for (std::size_t c = 0; c < fallbacks.size(); ++c) {
    result.fallbacks += fallbacks[c];
    result.non_finite += non_finite[c];
  }
  return result;
}

}  // namespace mjls::core
