#pragma once

// Shared test helpers: matrix comparison that prints the failing entry and both
// matrices (after Drake's CompareMatrices), running the `mjls` binary, and a
// fixture with a fresh directory per test.

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

// Built with AddressSanitizer (the sanitize preset): it reserves terabytes of
// address space, so a test cannot limit it (RLIMIT_AS, `ulimit -v`).
#if defined(__SANITIZE_ADDRESS__)
#define MJLS_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MJLS_TEST_ASAN 1
#endif
#endif

namespace mjls::test {

#ifdef MJLS_TEST_ASAN
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif

/// "ulimit -v <kilobytes>; " to prefix a shell command with, or "" under
/// AddressSanitizer (which cannot run under an address-space limit).
inline std::string AddressSpaceLimit(long kilobytes) {
  return kAddressSanitizer ? "" : "ulimit -v " + std::to_string(kilobytes) + "; ";
}

/// Bit for bit (NaN and the sign of zero included), not numerically equal.
inline bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
inline bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
inline bool SameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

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

/// A fixture with a fresh directory per test,
/// $TMPDIR/mjls_<prefix>_<pid>_<test name>, removed after the test.
class TempDirTest : public ::testing::Test {
 protected:
  explicit TempDirTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mjls_" + prefix_ + "_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  /// `name` inside the test's directory.
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  /// Writes `text` (bytes as given) to Path(name) and returns that path.
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name), std::ios::binary) << text;
    return Path(name);
  }

  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

#ifdef MJLS_BINARY
/// Runs the `mjls` binary under test with the given arguments.
inline CommandResult RunMjls(const std::string& args) {
  return RunCommand(std::string("'") + MJLS_BINARY + "' " + args);
}
#endif

}  // namespace mjls::test
