#include "mjls/core/discretization.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

namespace mjls::core {

DiscretePair ZeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                           double sample_time) {
  const auto n = A.rows();
  if (n == 0 || A.cols() != n) throw std::invalid_argument("A: expected a non-empty square matrix");
  if (B.rows() != n) {
    std::ostringstream os;
    os << "B: expected " << n << " rows like A, got " << B.rows();
    throw std::invalid_argument(os.str());
  }
  if (!A.allFinite() || !B.allFinite())
    throw std::invalid_argument("A, B: expected finite entries");
  if (!(sample_time > 0.0) || !std::isfinite(sample_time))
    throw std::invalid_argument("sample_time: expected a positive finite number");
  const auto m = B.cols();
  // exp([A B; 0 0]·T) = [e^{AT}  ∫₀ᵀ e^{Aτ}dτ B; 0 I].
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = A * sample_time;
  augmented.topRightCorner(n, m) = B * sample_time;
  const Eigen::MatrixXd exponential = augmented.exp();
  return {exponential.topLeftCorner(n, n), exponential.topRightCorner(n, m)};
}

}  // namespace mjls::core
