#include "matrix_checks.h"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace mjls::core::internal {
namespace {

double Scale(const Eigen::MatrixXd& M) { return std::max(1.0, M.cwiseAbs().maxCoeff()); }

double MinEigenvalue(const Eigen::MatrixXd& M) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (M + M.transpose()),
                                                     Eigen::EigenvaluesOnly);
  return eig.eigenvalues().minCoeff();
}

}  // namespace

std::string Shape(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

std::string OfMode(const std::string& field, int mode) {
  return field + " of mode " + std::to_string(mode + 1);
}

void CheckCount(std::size_t count, int modes, const std::string& field) {
  if (static_cast<int>(count) != modes)
    throw std::invalid_argument(field + ": expected one matrix per mode (" + std::to_string(modes) +
                                "), got " + std::to_string(count));
}

void CheckShapeAndFinite(const Eigen::MatrixXd& M, const std::string& what, Eigen::Index rows,
                         Eigen::Index cols) {
  if (M.rows() != rows || M.cols() != cols)
    throw std::invalid_argument(what + ": expected " + Shape(rows, cols) + ", got " +
                                Shape(M.rows(), M.cols()));
  if (!M.allFinite()) throw std::invalid_argument(what + ": expected finite entries");
}

void CheckSymmetric(const Eigen::MatrixXd& M, const std::string& what) {
  if ((M - M.transpose()).cwiseAbs().maxCoeff() > kSymmetryTolerance * Scale(M))
    throw std::invalid_argument(what + ": expected a symmetric matrix");
}

void CheckDefinite(const Eigen::MatrixXd& M, const std::string& what, Definiteness definiteness,
                   const std::string& note) {
  const std::string suffix = note.empty() ? "" : " (" + note + ")";
  if (definiteness == Definiteness::kSemidefinite) {
    if (!(MinEigenvalue(M) >= -kSemidefiniteTolerance * Scale(M)))
      throw std::invalid_argument(what + ": expected positive semidefinite" + suffix);
    return;
  }
  // Both tests: the eigenvalue for the meaning, the Cholesky factorization
  // because that is what the solvers then use.
  if (!(MinEigenvalue(M) > 0.0) || M.llt().info() != Eigen::Success)
    throw std::invalid_argument(what + ": expected positive definite" + suffix);
}

void CheckSymmetricMatrix(const Eigen::MatrixXd& M, const std::string& what, Eigen::Index n,
                          Definiteness definiteness, const std::string& note) {
  CheckShapeAndFinite(M, what, n, n);
  CheckSymmetric(M, what);
  CheckDefinite(M, what, definiteness, note);
}

}  // namespace mjls::core::internal
