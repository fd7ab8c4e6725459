#include "mjls/core/markov_chain.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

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
