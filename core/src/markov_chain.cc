#include "mjls/core/markov_chain.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

namespace mjls::core {

MarkovChain::MarkovChain(Eigen::MatrixXd transition) : transition_(std::move(transition)) {
  const auto rows = transition_.rows();
  const auto cols = transition_.cols();
  if (rows == 0 || rows != cols) {
    std::ostringstream os;
    os << "transition: expected a non-empty square matrix, got " << rows << "x" << cols;
    throw std::invalid_argument(os.str());
  }
  for (Eigen::Index i = 0; i < rows; ++i) {
    double sum = 0.0;
    for (Eigen::Index j = 0; j < cols; ++j) {
      const double p = transition_(i, j);
      if (!std::isfinite(p) || p < 0.0 || p > 1.0) {
        std::ostringstream os;
        os << "transition: entry (" << i + 1 << ", " << j + 1 << ") = " << p
           << ", expected a probability in [0, 1]";
        throw std::invalid_argument(os.str());
      }
      sum += p;
    }
    // Rows sum to 1 within 1e-12 relative (the sum of s numbers in [0, 1]
    // carries round-off of order s·eps).
    if (std::abs(sum - 1.0) > 1e-12) {
      std::ostringstream os;
      os.precision(17);
      os << "transition: row " << i + 1 << " sums to " << sum
         << ", expected 1 (row-stochastic, within 1e-12)";
      throw std::invalid_argument(os.str());
    }
  }
}

Eigen::VectorXd MarkovChain::StationaryDistribution() const {
  const int s = num_modes();
  if (s == 1) return Eigen::VectorXd::Ones(1);
  // πᵀ(P − I) = 0 with Σπ = 1: replace one equation by the normalization and
  // solve in the least-squares sense (exact for an irreducible chain).
  Eigen::MatrixXd system(s + 1, s);
  system.topRows(s) = transition_.transpose() - Eigen::MatrixXd::Identity(s, s);
  system.row(s).setOnes();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(s + 1);
  rhs(s) = 1.0;
  Eigen::VectorXd pi = system.completeOrthogonalDecomposition().solve(rhs);
  pi = pi.cwiseMax(0.0);
  return pi / pi.sum();
}

}  // namespace mjls::core

namespace mjls::core {

Eigen::MatrixXd PerStepChain(const Eigen::MatrixXd& jumps, const Eigen::VectorXd& mean_dwell, double sample_time,
                             const std::string& where) {
  const MarkovChain chain(jumps);  // validates the rows
  const Eigen::Index s = jumps.rows();
  if (!(sample_time > 0.0 && std::isfinite(sample_time)))
    throw std::invalid_argument(where + ": the sample time must be a finite number > 0");
  if (mean_dwell.size() != s)
    throw std::invalid_argument(where + ": expected " + std::to_string(s) + " mean dwell times (one per mode), got " +
                                std::to_string(mean_dwell.size()));
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(s, s);
  for (Eigen::Index i = 0; i < s; ++i) {
    const double d = mean_dwell(i);
    if (!(d >= sample_time && std::isfinite(d))) {
      std::ostringstream os;
      os << where << ": mode " << i + 1 << ": expected a finite dwell >= the sample time " << sample_time
         << " s, got " << d;
      throw std::invalid_argument(os.str());
    }
    if (s == 1) {
      P(0, 0) = 1.0;
      break;
    }
    const double off = jumps.row(i).sum() - jumps(i, i);
    if (!(off > 0.0))
      throw std::invalid_argument(where + ": mode " + std::to_string(i + 1) +
                                  ": the transition gives it no other mode to jump to");
    const double leave = sample_time / d;
    for (Eigen::Index j = 0; j < s; ++j) P(i, j) = j == i ? 1.0 - leave : leave * jumps(i, j) / off;
  }
  return P;
}

Eigen::VectorXd MeanDwell(const MarkovChain& chain, double sample_time) {
  Eigen::VectorXd d(chain.num_modes());
  for (int i = 0; i < chain.num_modes(); ++i) {
    const double leave = 1.0 - chain.p(i, i);
    d(i) = leave > 0.0 ? sample_time / leave : std::numeric_limits<double>::infinity();
  }
  return d;
}

}  // namespace mjls::core
