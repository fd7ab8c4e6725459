// libFuzzer: the checks of the Python module's argument converters (python/argument_checks.h),
// which libFuzzer reaches without an interpreter: convert.cc and core_functions.cc hand them the
// shapes and values NumPy gives, this harness hands them any bytes. The first byte picks
//   0: mss_radius/mss_stable/stability's A and P: a list of matrices (each a rank and a shape,
//      then float64 data) and P; accepted ones are square, finite, of one size, within s·n² ≤ 1024,
//      P row-stochastic, and their mean-square verdict is computed (core::Assess);
//   1: stability(detector=...)'s s lists of s matrices: accepted ones flatten to s² n x n;
//   2: identify's dict of log columns: LogColumnsCsv's text either is refused by
//      identification::ParseLogCsv or reads back to exactly the columns given (bit for bit).
// Anything refused must be std::invalid_argument; any other outcome is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "argument_checks.h"
#include "mjls/core/stability.h"
#include "mjls/identification/log.h"

namespace {

// The bytes as a stream of small integers and doubles (zeros once they run out).
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  unsigned Small(unsigned bound) { return at_ < size_ ? data_[at_++] % bound : 0; }
  double Double() {
    double v = 0.0;
    if (at_ + sizeof v <= size_) std::memcpy(&v, data_ + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_, at_ = 0;
};

// A NumPy array as ToMatrix sees it: rank 0..3, each extent 0..5, C-contiguous data.
Eigen::MatrixXd Matrix(Bytes* in, const std::string& where) {
  const std::size_t ndim = in->Small(4);
  std::ptrdiff_t shape[3] = {1, 1, 1};
  std::size_t count = 1;
  for (std::size_t k = 0; k < ndim; ++k) count *= static_cast<std::size_t>(shape[k] = in->Small(6));
  std::vector<double> data(std::max<std::size_t>(count, 1));
  for (double& v : data) v = in->Double();
  const Eigen::MatrixXd M = mjls::python::MatrixOfBuffer(data.data(), ndim, shape, where);
  if (ndim == 2 && (M.rows() != shape[0] || M.cols() != shape[1])) std::abort();
  if (ndim == 0 && (M.size() != 1 || std::memcmp(&M(0, 0), &data[0], sizeof(double)) != 0)) std::abort();
  return M;
}

std::vector<Eigen::MatrixXd> Matrices(Bytes* in, const std::string& where, unsigned max) {
  std::vector<Eigen::MatrixXd> out(in->Small(max + 1));
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Matrix(in, where + "[" + std::to_string(i + 1) + "]");
  return out;
}

void SecondMoment(Bytes* in) {
  const std::vector<Eigen::MatrixXd> A = Matrices(in, "A", 4);
  mjls::python::CheckSecondMomentMatrices(A, "A");
  const Eigen::Index n = A.front().rows();
  for (const auto& M : A)
    if (M.rows() != n || M.cols() != n || !M.allFinite()) std::abort();
  if (static_cast<long long>(A.size()) * n * n > 1024) std::abort();
  const mjls::core::MarkovChain chain = mjls::python::ChainOfTransition(A.size(), Matrix(in, "P"));
  if (chain.num_modes() != static_cast<int>(A.size())) std::abort();
  (void)mjls::core::Assess(chain, A, mjls::core::StabilityCriterion::kMeanSquare, 1e-9);
}

void Cross(Bytes* in) {
  std::vector<std::vector<Eigen::MatrixXd>> rows(in->Small(4));
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = Matrices(in, "A[" + std::to_string(i + 1) + "]", 3);
  const std::vector<Eigen::MatrixXd> cross = mjls::python::CheckCrossMatrices(rows, "A");
  if (cross.size() != rows.size() * rows.size()) std::abort();
  for (const auto& M : cross)
    if (M.rows() != cross[0].rows() || M.cols() != cross[0].rows() || !M.allFinite()) std::abort();
}

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

void LogColumns(Bytes* in) {
  static const char* const kNames[] = {"t", "mode", "phi_l", "F_s", "omega_l", "tau_h"};
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  const unsigned present = in->Small(64), rows = in->Small(12);
  for (unsigned c = 0; c < 6; ++c) {
    if (!(present & (1u << c))) continue;
    names.push_back(kNames[c]);
    columns.emplace_back(rows + (in->Small(8) == 0 ? 1 : 0));  // now and then one value too many
    for (std::size_t r = 0; r < columns.back().size(); ++r)
      columns.back()[r] = c == 1 ? 1 + in->Small(3) : c == 0 ? r * 0.002 + in->Small(2) * 1e-4 : in->Double();
  }
  const std::string csv = mjls::python::LogColumnsCsv(names, columns, "logs[1]");
  std::istringstream text(csv);
  mjls::identification::ExperimentLog log;
  try {
    log = mjls::identification::ParseLogCsv(text, "logs[1]", {}, /*mode_required=*/false);
  } catch (const std::invalid_argument&) {
    return;  // the reader's own refusal (NaN, t not increasing, a missing column, ...)
  }
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::vector<double>* read = names[c] == "t"       ? &log.t
                                      : names[c] == "phi_l" ? &log.phi_l
                                      : names[c] == "F_s"   ? &log.F_s
                                      : names[c] == "omega_l" ? &log.omega_l
                                      : names[c] == "tau_h" ? &log.tau_h
                                                            : nullptr;
    if (read == nullptr) continue;  // mode: integer labels, checked by the reader
    if (read->size() != columns[c].size()) std::abort();
    for (std::size_t r = 0; r < read->size(); ++r)
      if (!Same((*read)[r], columns[c][r])) std::abort();  // %.17g must read back exactly
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  try {
    switch (in.Small(3)) {
      case 0: SecondMoment(&in); break;
      case 1: Cross(&in); break;
      default: LogColumns(&in); break;
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
