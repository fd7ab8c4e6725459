#pragma once

// The checks the Python module's argument converters make on shapes, sizes and values, without
// a Python type: convert.cc and core_functions.cc call them on the data they take from NumPy, and
// fuzz/python_arguments_fuzz.cc calls them on any bytes (libFuzzer cannot host the interpreter).
// Each throws std::invalid_argument naming the argument ("A[2]: expected 3x3 ...").

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/markov_chain.h"

namespace mjls::python {

/// A matrix from a C-contiguous float64 buffer of `shape` (`ndim` entries): 0-D is 1x1, 2-D is
/// rows x cols (zero rows or columns give an empty matrix); any other rank is refused
/// ("<where>: expected a 2-D matrix, got N dimensions").
Eigen::MatrixXd MatrixOfBuffer(const double* data, std::size_t ndim, const std::ptrdiff_t* shape,
                               const std::string& where);

/// mode_radii's, mss_radius's and stability's A: a non-empty list of square matrices of one size
/// (as A[1]), every entry finite (a NaN gave r = inf; the CLI's problem files refuse it).
void CheckSquareMatrices(const std::vector<Eigen::MatrixXd>& A, const std::string& where);
/// CheckSquareMatrices, and s·n² within core::CheckSecondMomentSize (the bound and message of
/// `mjls stability`): mss_radius, mss_stable and stability.
void CheckSecondMomentMatrices(const std::vector<Eigen::MatrixXd>& A, const std::string& where);
/// The transition matrix P of `modes` matrices: modes x modes, then core::MarkovChain's checks
/// (row-stochastic), the message prefixed with "P: ".
core::MarkovChain ChainOfTransition(std::size_t modes, const Eigen::MatrixXd& P);
/// stability(detector=...)'s A: s lists of s matrices A[i][l], each n x n as A[1][1] and finite.
/// Returns them flattened in core::CrossClosedLoop's order (i * s + l).
std::vector<Eigen::MatrixXd> CheckCrossMatrices(const std::vector<std::vector<Eigen::MatrixXd>>& rows,
                                               const std::string& where);

/// A log given as columns (identify/personalize's dict of t, mode, phi_l, F_s [, omega_l, tau_h])
/// as the CSV text identification::ParseLogCsv reads: a header of `names`, then one row per
/// sample, every value with 17 significant digits (exact). Columns of unequal lengths are refused
/// ("<where>: column F_s: expected 10 values (as many as t), got 9").
std::string LogColumnsCsv(const std::vector<std::string>& names, const std::vector<std::vector<double>>& columns,
                          const std::string& where);

}  // namespace mjls::python
