#pragma once

// Shared test helpers: matrix comparison that prints the failing entry and both
// matrices (after Drake's CompareMatrices), and running the `mjls` binary.

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace mjls::test {

enum class Tolerance { kAbsolute, kRelative };

/// Passes when every |a_ij − b_ij| ≤ tol (kAbsolute) or ≤ tol·max_ij|b_ij| (kRelative).
inline ::testing::AssertionResult CompareMatrices(const Eigen::MatrixXd& a,
                                                  const Eigen::MatrixXd& b, double tol,
                                                  Tolerance kind = Tolerance::kAbsolute) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "size mismatch: " << a.rows() << "x" << a.cols()
                                         << " vs " << b.rows() << "x" << b.cols();
  }
  const double scale = kind == Tolerance::kRelative ? std::max(1e-300, b.cwiseAbs().maxCoeff()) : 1.0;
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      const double err = std::abs(a(r, c) - b(r, c));
      if (!(err <= tol * scale)) {
        std::ostringstream os;
        os.precision(17);
        os << "entry (" << r << ", " << c << ") differs: " << a(r, c) << " vs " << b(r, c)
           << " (|diff| = " << err << ", allowed " << tol * scale << ")\nfirst:\n"
           << a << "\nsecond:\n"
           << b;
        return ::testing::AssertionFailure() << os.str();
      }
    }
  }
  return ::testing::AssertionSuccess();
}

/// Expects fn() to throw std::invalid_argument whose message contains `text`.
template <typename Fn>
void ExpectInvalid(Fn&& fn, const std::string& text) {
  try {
    fn();
    ADD_FAILURE() << "expected std::invalid_argument containing '" << text << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

/// Result of running a command through the shell.
struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr, interleaved
};

/// Runs `command` with /bin/sh, capturing stdout+stderr.
inline CommandResult RunCommand(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  while (fgets(buffer, sizeof buffer, pipe) != nullptr) result.output += buffer;
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

#ifdef MJLS_BINARY
/// Runs the `mjls` binary under test with the given arguments.
inline CommandResult RunMjls(const std::string& args) {
  return RunCommand(std::string("'") + MJLS_BINARY + "' " + args);
}
#endif

}  // namespace mjls::test
