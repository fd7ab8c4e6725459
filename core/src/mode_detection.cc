#include "mjls/core/mode_detection.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "matrix_checks.h"
#include "mjls/core/format.h"
#include "mjls/core/resource_bounds.h"

namespace mjls::core {
namespace {

using internal::Shape;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string PairName(int i, int l) { return "A_(" + std::to_string(i + 1) + "," + std::to_string(l + 1) + ")"; }

void CheckCross(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& cross) {
  const int s = chain.num_modes();
  if (cross.size() != static_cast<std::size_t>(s) * s)
    throw std::invalid_argument("cross closed loops: expected s^2 = " + std::to_string(s * s) +
                                " matrices A_(i,l) (one per true mode i and detected mode l), got " +
                                std::to_string(cross.size()));
  const Eigen::Index n = cross[0].rows();
  for (int i = 0; i < s; ++i)
    for (int l = 0; l < s; ++l) {
      const Eigen::MatrixXd& A = cross[i * s + l];
      if (A.rows() != n || A.cols() != n)
        throw std::invalid_argument(PairName(i, l) + ": expected " + Shape(n, n) + " (square, as A_(1,1)), got " +
                                    Shape(A.rows(), A.cols()));
    }
  CheckPairChainSize(s, static_cast<int>(n));
}

// The verdict at Ψ(e): the one function the scan and the bisection evaluate.
StabilityVerdict VerdictAt(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& cross, double e,
                           double tolerance) {
  return AssessWithDetector(chain, cross, SymmetricDetector(chain.num_modes(), e), tolerance);
}

}  // namespace

Eigen::MatrixXd CheckDetector(const Eigen::MatrixXd& Psi, int num_modes) {
  if (Psi.rows() != num_modes || Psi.cols() != num_modes)
    throw std::invalid_argument("detector: expected " + Shape(num_modes, num_modes) +
                                " (one row and column per mode), got " + Shape(Psi.rows(), Psi.cols()));
  Eigen::MatrixXd out = Psi;
  for (Eigen::Index j = 0; j < Psi.rows(); ++j) {
    double sum = 0.0;
    for (Eigen::Index l = 0; l < Psi.cols(); ++l) {
      const double psi = Psi(j, l);
      if (!std::isfinite(psi) || psi < 0.0 || psi > 1.0)
        throw std::invalid_argument("detector: entry (" + std::to_string(j + 1) + ", " + std::to_string(l + 1) +
                                    ") = " + FormatNumber(psi) + ", expected a probability in [0, 1]");
      sum += psi;
    }
    if (!(std::abs(sum - 1.0) <= kDetectorRowSumTolerance))
      throw std::invalid_argument("detector: row " + std::to_string(j + 1) + " sums to " + FormatNumber(sum, 12) +
                                  ", expected 1 (row-stochastic, within " + FormatNumber(kDetectorRowSumTolerance) +
                                  ")");
    out.row(j) /= sum;
  }
  return out;
}

double MaxSymmetricErrorRate(int num_modes) {
  return num_modes <= 1 ? 0.0 : static_cast<double>(num_modes - 1) / num_modes;
}

Eigen::MatrixXd SymmetricDetector(int num_modes, double error_rate) {
  if (num_modes < 1) throw std::invalid_argument("modes: expected at least 1, got " + std::to_string(num_modes));
  const double e_max = MaxSymmetricErrorRate(num_modes);
  if (!(error_rate >= 0.0 && error_rate <= e_max))
    throw std::invalid_argument("error rate: expected a number in [0, (s-1)/s] = [0, " + FormatNumber(e_max) +
                                "], got " + FormatNumber(error_rate));
  if (num_modes == 1) return Eigen::MatrixXd::Ones(1, 1);
  Eigen::MatrixXd Psi = Eigen::MatrixXd::Constant(num_modes, num_modes, error_rate / (num_modes - 1));
  Psi.diagonal().setConstant(1.0 - error_rate);
  return Psi;
}

std::vector<Eigen::MatrixXd> CrossClosedLoop(const JumpLinearSystem& system, const std::vector<Eigen::MatrixXd>& K) {
  ClosedLoop(system, K);  // checks the count and the shapes, naming the mode
  const int s = system.num_modes();
  std::vector<Eigen::MatrixXd> cross;
  cross.reserve(static_cast<std::size_t>(s) * s);
  for (int i = 0; i < s; ++i)
    for (int l = 0; l < s; ++l) cross.push_back(system.F(i) + system.B(i) * K[l]);
  return cross;
}

// The pair chain: θ̂_k is drawn from row θ_k of Ψ, independently of everything else, so
//   P[(θ_{k+1}, θ̂_{k+1}) = (j, m) | (θ_k, θ̂_k) = (i, l)] = p_ij ψ_jm   (no dependence on l),
// and x_{k+1} = A_(θ_k, θ̂_k) x_k. Only the states with ψ_jm > 0 can be entered.
void CheckPairChainSize(int modes, int states) {
  // The scan's Ψ(e) enters all s² pairs: its second-moment operator is of size s²·n².
  CheckSecondMomentSize(static_cast<long long>(modes) * modes, states, "detector", "pair modes (i, l)");
}

PairLoop BuildPairLoop(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& cross,
                       const Eigen::MatrixXd& Psi) {
  const int s = chain.num_modes();
  const Eigen::MatrixXd psi = CheckDetector(Psi, s);
  CheckCross(chain, cross);
  PairLoop loop;
  for (int i = 0; i < s; ++i)
    for (int l = 0; l < s; ++l)
      if (psi(i, l) > 0.0) {
        loop.modes.emplace_back(i, l);
        loop.A.push_back(cross[i * s + l]);
      }
  const Eigen::Index q = static_cast<Eigen::Index>(loop.modes.size());
  loop.transition.resize(q, q);
  for (Eigen::Index a = 0; a < q; ++a)
    for (Eigen::Index b = 0; b < q; ++b) {
      const int i = loop.modes[a].first, j = loop.modes[b].first, m = loop.modes[b].second;
      loop.transition(a, b) = chain.p(i, j) * psi(j, m);
    }
  return loop;
}

StabilityVerdict AssessWithDetector(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& cross,
                                    const Eigen::MatrixXd& Psi, double tolerance) {
  if (!(tolerance >= 0.0)) throw std::invalid_argument("tolerance: expected a number >= 0");
  const PairLoop loop = BuildPairLoop(chain, cross, Psi);
  return AssessMeanSquare(MarkovChain(loop.transition), loop.A, tolerance);
}

bool DetectionToleranceOptions::IsValid(std::string* why) const {
  const auto fail = [why](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  if (!(scan_points >= 1 && scan_points <= 1000000))
    return fail("scan_points: expected an integer in [1, 1000000], got " + std::to_string(scan_points));
  if (!(resolution > 0.0 && resolution < 1.0))
    return fail("resolution: expected a number in (0, 1), got " + FormatNumber(resolution));
  if (!(stability_tolerance >= 0.0 && stability_tolerance < 1.0))
    return fail("stability_tolerance: expected a number in [0, 1), got " + FormatNumber(stability_tolerance));
  return true;
}

// Scan e = 0, h, 2h, … (h = e_max/scan_points) for the first e that is not stable, then bisect the
// bracket [last stable, first not stable] on the verdict until it is `resolution` narrow. The scan
// points are computed as k·e_max/N (not by accumulating h), so e_max itself is scanned exactly.
DetectionTolerance FindDetectionTolerance(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& cross,
                                          const DetectionToleranceOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  CheckCross(chain, cross);
  const int s = chain.num_modes();
  const double tol = options.stability_tolerance;
  DetectionTolerance t;
  t.max_error_rate = MaxSymmetricErrorRate(s);
  t.resolution = options.resolution;
  t.scan_points = options.scan_points;
  int evaluations = 0;
  const auto verdict = [&](double e) {
    ++evaluations;
    return VerdictAt(chain, cross, e, tol);
  };
  t.at_error_rate = verdict(0.0);
  if (!t.at_error_rate.stable) {
    t.error_rate = kNaN;
    t.first_not_stable = 0.0;
    t.at_first_not_stable = t.at_error_rate;
    t.outcome = {Termination::kNotStabilizing,
                 evaluations,
                 std::string("not mean-square stable at e = 0 (perfect detection: ") +
                     ToString(t.at_error_rate.verdict) + "): no detection error is tolerated",
                 {}};
    return t;
  }
  double lo = 0.0, hi = kNaN;
  const int N = s == 1 ? 0 : options.scan_points;  // one mode: nothing to misdetect
  for (int k = 1; k <= N; ++k) {
    const double e = k == N ? t.max_error_rate : t.max_error_rate * k / N;
    StabilityVerdict v = verdict(e);
    if (!v.stable) {
      hi = e;
      t.at_first_not_stable = v;
      break;
    }
    lo = e;
    t.at_error_rate = v;
  }
  if (std::isnan(hi)) {
    t.error_rate = t.max_error_rate;
    t.first_not_stable = kNaN;
    t.outcome = {Termination::kConverged,
                 evaluations,
                 N == 0 ? std::string("one mode: nothing to misdetect")
                        : "stable at every scanned e up to (s-1)/s = " + FormatNumber(t.max_error_rate) + " (" +
                              std::to_string(N + 1) + " points)",
                 {}};
    return t;
  }
  while (hi - lo > options.resolution) {
    const double mid = lo + 0.5 * (hi - lo);
    if (mid <= lo || mid >= hi) break;  // the bracket is a few ulps wide
    StabilityVerdict v = verdict(mid);
    if (v.stable) {
      lo = mid;
      t.at_error_rate = v;
    } else {
      hi = mid;
      t.at_first_not_stable = v;
    }
  }
  t.error_rate = lo;
  t.first_not_stable = hi;
  t.outcome = {Termination::kConverged,
               evaluations,
               "first crossing from e = 0: stable at e = " + FormatNumber(lo, 9) + ", " +
                   ToString(t.at_first_not_stable.verdict) + " at e = " + FormatNumber(hi, 9) + " (scan of " +
                   std::to_string(N + 1) + " points, bisection to " + FormatNumber(options.resolution) + ")",
               {}};
  return t;
}

DetectorStability AssessDetector(const MarkovChain& chain, const std::vector<Eigen::MatrixXd>& cross,
                                 const Eigen::MatrixXd& Psi, const DetectionToleranceOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  DetectorStability d;
  const PairLoop loop = BuildPairLoop(chain, cross, Psi);
  d.Psi = CheckDetector(Psi, chain.num_modes());
  d.pair_modes = loop.modes;
  d.mean_square = AssessMeanSquare(MarkovChain(loop.transition), loop.A, options.stability_tolerance);
  d.tolerance = FindDetectionTolerance(chain, cross, options);
  return d;
}

}  // namespace mjls::core
