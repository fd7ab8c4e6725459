#include "argument_checks.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mjls/core/resource_bounds.h"
#include "mjls/io/yaml_fields.h"

namespace mjls::python {
namespace {

std::string Shape(Eigen::Index rows, Eigen::Index cols) { return std::to_string(rows) + "x" + std::to_string(cols); }

}  // namespace

Eigen::MatrixXd MatrixOfBuffer(const double* data, std::size_t ndim, const std::ptrdiff_t* shape,
                               const std::string& where) {
  if (ndim == 0) return Eigen::MatrixXd::Constant(1, 1, *data);
  if (ndim != 2)
    throw std::invalid_argument(where + ": expected a 2-D matrix, got " + std::to_string(ndim) + " dimensions");
  if (shape[0] < 0 || shape[1] < 0) throw std::invalid_argument(where + ": expected a 2-D matrix");
  Eigen::MatrixXd M(shape[0], shape[1]);
  for (std::ptrdiff_t r = 0; r < shape[0]; ++r)
    for (std::ptrdiff_t c = 0; c < shape[1]; ++c) M(r, c) = data[r * shape[1] + c];
  return M;
}

void CheckSquareMatrices(const std::vector<Eigen::MatrixXd>& A, const std::string& where) {
  if (A.empty()) throw std::invalid_argument(where + ": expected a non-empty list of matrices, one per mode");
  const Eigen::Index n = A.front().rows();
  for (std::size_t i = 0; i < A.size(); ++i)
    if (A[i].rows() != n || A[i].cols() != n)
      throw std::invalid_argument(io::ItemKey(where, i) + ": expected " + Shape(n, n) + " (square, as " +
                                  io::ItemKey(where, 0) + "), got " + Shape(A[i].rows(), A[i].cols()));
  for (std::size_t i = 0; i < A.size(); ++i)
    if (!A[i].allFinite()) throw std::invalid_argument(io::ItemKey(where, i) + ": expected finite numbers");
}

void CheckSecondMomentMatrices(const std::vector<Eigen::MatrixXd>& A, const std::string& where) {
  CheckSquareMatrices(A, where);
  core::CheckSecondMomentSize(static_cast<long long>(A.size()), A.front().rows(), where);
}

core::MarkovChain ChainOfTransition(std::size_t modes, const Eigen::MatrixXd& P) {
  if (P.rows() != static_cast<Eigen::Index>(modes) || P.cols() != P.rows())
    throw std::invalid_argument("P: expected " + Shape(modes, modes) + " (one row and column per matrix of A), got " +
                                Shape(P.rows(), P.cols()));
  return io::WithContext("P", [&] { return core::MarkovChain(P); });
}

std::vector<Eigen::MatrixXd> CheckCrossMatrices(const std::vector<std::vector<Eigen::MatrixXd>>& rows,
                                               const std::string& where) {
  const std::size_t s = rows.size();
  if (s == 0)
    throw std::invalid_argument(where + ": with detector, expected s lists of s matrices A[i][l] = F_i + B_i K_l "
                                        "(true mode i, gain of detected mode l)");
  std::vector<Eigen::MatrixXd> cross;
  for (std::size_t i = 0; i < s; ++i) {
    if (rows[i].size() != s)
      throw std::invalid_argument(io::ItemKey(where, i) + ": with detector, expected " + std::to_string(s) +
                                  " matrices (one per detected mode), got " + std::to_string(rows[i].size()));
    cross.insert(cross.end(), rows[i].begin(), rows[i].end());
  }
  const Eigen::Index n = cross[0].rows();
  for (std::size_t k = 0; k < cross.size(); ++k) {
    const std::string name = where + "[" + std::to_string(k / s + 1) + "][" + std::to_string(k % s + 1) + "]";
    if (cross[k].rows() != n || cross[k].cols() != n)
      throw std::invalid_argument(name + ": expected " + Shape(n, n) + " (square, as " + where + "[1][1]), got " +
                                  Shape(cross[k].rows(), cross[k].cols()));
    if (!cross[k].allFinite()) throw std::invalid_argument(name + ": expected finite numbers");
  }
  return cross;
}

std::string LogColumnsCsv(const std::vector<std::string>& names, const std::vector<std::vector<double>>& columns,
                          const std::string& where) {
  if (names.size() != columns.size()) throw std::invalid_argument(where + ": expected one name per column");
  for (std::size_t c = 1; c < columns.size(); ++c)
    if (columns[c].size() != columns[0].size())
      throw std::invalid_argument(where + ": column " + names[c] + ": expected " + std::to_string(columns[0].size()) +
                                  " values (as many as " + names[0] + "), got " + std::to_string(columns[c].size()));
  std::string csv;
  for (std::size_t c = 0; c < names.size(); ++c) csv += (c ? "," : "") + names[c];
  csv += "\n";
  char buffer[32];
  const std::size_t rows = columns.empty() ? 0 : columns[0].size();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      std::snprintf(buffer, sizeof buffer, "%.17g", columns[c][r]);
      csv += (c ? "," : "") + std::string(buffer);
    }
    csv += "\n";
  }
  return csv;
}

}  // namespace mjls::python
