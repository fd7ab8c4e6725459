// The size bounds of input files, of `mjls stability` and of a study's plants (issue 26;
// docs/reliability.md, "Caps"): a file above its bound is refused with one line naming the limit, before it is
// read (a regular file, by its size: the big files here are sparse, so a read would take
// seconds and memory) or once the limit is read (a device: /dev/zero).

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "test_utils.h"

namespace {

namespace fs = std::filesystem;
using mjls::test::RunMjls;
using Clock = std::chrono::steady_clock;

const std::string kScenario = std::string(MJLS_SOURCE_DIR) + "/scenarios/identification_example.yaml";
constexpr std::uintmax_t kYamlLimit = std::uintmax_t{16} << 20;  // io::kMaxYamlFileBytes
constexpr std::uintmax_t kDataLimit = std::uintmax_t{1} << 30;   // io::kMaxDataFileBytes
// Before the bound, `design /dev/zero` read 2 GB for 11 s; a refusal takes milliseconds
// (seconds on a loaded machine).
constexpr double kQuickSeconds = 5.0;

class InputBounds : public mjls::test::TempDirTest {
 protected:
  InputBounds() : TempDirTest("bounds") {}
  std::string Sparse(const std::string& name, std::uintmax_t size) const {
    std::ofstream(Path(name)) << "";
    fs::resize_file(Path(name), size);
    return Path(name);
  }
  // Exit 2, one line holding `text`, no output, within kQuickSeconds.
  void ExpectRefused(const std::string& args, const std::string& text) const {
    const auto start = Clock::now();
    const auto r = RunMjls(args + " --json " + Path("out.json"));
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(text), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_LT(seconds, kQuickSeconds) << args;
    EXPECT_FALSE(fs::exists(Path("out.json"))) << args;
  }
};

TEST_F(InputBounds, YamlFilesAboveTheirBoundAreRefused) {
  const std::string limit = "larger than the limit of mjls for a YAML file, 16777216 bytes (16 MiB)";
  ExpectRefused("design /dev/zero", "/dev/zero: " + limit);
  ExpectRefused("design " + Sparse("big.yaml", 50000000), "big.yaml: " + limit);
  ExpectRefused("analyze --scenario " + Sparse("s.yaml", kYamlLimit + 1), "s.yaml: " + limit);
  // At the bound the file is read (and refused by YAML's rules, not by its size).
  const auto at = RunMjls("design " + Sparse("at.yaml", kYamlLimit));
  EXPECT_EQ(at.exit_code, 2) << at.output;
  EXPECT_EQ(at.output.find("larger than the limit"), std::string::npos) << at.output;
}

TEST_F(InputBounds, LogsAndHistoriesAboveTheirBoundAreRefusedUnread) {
  const std::string limit = ", 1073741824 bytes (1024 MiB)";
  ExpectRefused("identify " + Sparse("big.csv", kDataLimit + 1) + " --scenario " + kScenario,
                "big.csv: larger than the limit of mjls for a log file" + limit);
  ExpectRefused("identify " + Sparse("big.mat", kDataLimit + 1) + " --scenario " + kScenario,
                "big.mat: larger than the limit of mjls for a MAT log" + limit);
  ExpectRefused("tune --plants 2 --max-evals 2 --quiet --out " + Path("t.yaml") + " --resume " +
                    Sparse("h.csv", kDataLimit + 1),
                "--resume " + Path("h.csv") + ": larger than the limit of mjls for a tune history" + limit);
  EXPECT_FALSE(fs::exists(Path("t.yaml")));
}

// `mjls stability` forms the s·n² × s·n² second-moment operator: s·n² ≤ 1024
// (2 modes of 24 states took 36 s on a loaded 2-core machine, 32 states 203 s).
TEST_F(InputBounds, StabilityRefusesASecondMomentOperatorAboveItsBound) {
  const auto problem = [&](int n) {
    std::string rows;
    for (int r = 0; r < n; ++r) {
      rows += r ? ", [" : "[";
      for (int k = 0; k < n; ++k) rows += std::string(k ? ", " : "") + (r == k ? "0.5" : "0");
      rows += "]";
    }
    return Write("p" + std::to_string(n) + ".yaml",
                 "transition: [[0.6, 0.4], [0.4, 0.6]]\nmodes:\n  - {F: [" + rows + "]}\n  - {F: [" + rows + "]}\n");
  };
  ExpectRefused("stability " + problem(23), "2 modes of 23 states give a second-moment operator of size "
                                            "s*n^2 = 1058, more than the limit of mjls, 1024");
  const auto small = RunMjls("stability " + problem(4) + " --quiet --json " + Path("ok.json"));
  EXPECT_EQ(small.exit_code, 0) << small.output;
}

// With --detector the scan enters all s² pairs (i, l): s²·n² ≤ 1024, by the same check and
// message, before anything is computed (4 modes of 9 states pass the problem's s·n² = 324 but
// give 4²·81 = 1296; the scan of about 50 verdicts on the 16-mode pair chain ran before).
TEST_F(InputBounds, StabilityWithADetectorRefusesAPairChainAboveTheBound) {
  std::string rows;
  for (int r = 0; r < 9; ++r) {
    rows += r ? ", [" : "[";
    for (int k = 0; k < 9; ++k) rows += std::string(k ? ", " : "") + (r == k ? "0.5" : "0");
    rows += "]";
  }
  std::string modes;
  for (int i = 0; i < 4; ++i) modes += "  - {F: [" + rows + "]}\n";
  const std::string p = Write("p.yaml", "transition: [[0.7, 0.1, 0.1, 0.1], [0.1, 0.7, 0.1, 0.1], [0.1, 0.1, 0.7, "
                                        "0.1], [0.1, 0.1, 0.1, 0.7]]\nmodes:\n" + modes);
  const std::string psi = Write("psi.yaml", "detector: [[0.7, 0.1, 0.1, 0.1], [0.1, 0.7, 0.1, 0.1], [0.1, 0.1, 0.7, "
                                            "0.1], [0.1, 0.1, 0.1, 0.7]]\n");
  ExpectRefused("stability " + p + " --detector " + psi,
                "psi.yaml: detector: 16 pair modes (i, l) of 9 states give a second-moment operator of size "
                "s*n^2 = 1296, more than the limit of mjls, 1024");
}

// A binary file given as a CSV log is refused on its first 64 kB block: /dev/zero was read up to
// the 1 GiB bound (then "larger than the limit"), a 1000 MB file of zeros read as one line of
// 1000 MB (out of memory under a 1.5 GB address-space limit).
TEST_F(InputBounds, ABinaryLogIsRefusedOnItsFirstBlock) {
  ExpectRefused("identify /dev/zero --scenario " + kScenario, "/dev/zero:1: a NUL byte (a binary file");
  if (mjls::test::kAddressSanitizer) GTEST_SKIP() << "the address-space limit does not apply under ASan";
  const std::string big = Sparse("zeros.csv", 1000000000);
  const auto start = Clock::now();
  const auto r = mjls::test::RunCommand(mjls::test::AddressSpaceLimit(1500000) + "'" + MJLS_BINARY + "' identify " +
                                        big + " --scenario " + kScenario + " --json " + Path("out.json"));
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), kQuickSeconds);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("zeros.csv:1: a NUL byte (a binary file, not a text CSV log)"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(Path("out.json")));
}

// A study keeps 64 bytes a plant (two modes): a plant count whose estimate exceeds what the
// process can be given (here a 2 GB address-space limit) is refused before anything is
// allocated, naming the flag, the estimate and the limit. Before, analyze and tune allocated
// until std::bad_alloc ("out of memory"), tune's --validate-plants only after the whole search.
TEST_F(InputBounds, APlantCountBeyondTheMemoryIsRefusedBeforeAllocating) {
  if (mjls::test::kAddressSanitizer) GTEST_SKIP() << "the address-space limit does not apply under ASan";
  const std::string limited = mjls::test::AddressSpaceLimit(2000000) + "'" + MJLS_BINARY + "' ";
  const std::string estimate = "100000000 plants of 2 modes (64 bytes a plant: its perturbed humans and stable "
                               "fractions) need about 6.4 GB of memory, more than the 2.0 GB this process can be "
                               "given (RLIMIT_AS (ulimit -v))";
  const std::string tune = "tune --quiet --max-evals 2 --out " + Path("t.yaml") + " --json " + Path("t.json");
  const struct {
    std::string args, text;
  } cases[] = {
      {"analyze --quiet --grid 1,1 --fractions-only --plants 100000000 --json " + Path("t.json"), "--plants: " + estimate},
      {tune + " --plants 100000000 --validate-plants 0", "--plants: " + estimate},
      {tune + " --plants 2 --validate-plants 100000000", "--validate-plants: " + estimate},
  };
  for (const auto& c : cases) {
    const auto start = Clock::now();
    const auto r = mjls::test::RunCommand(limited + c.args);
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), kQuickSeconds) << c.args;
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.text), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(Path("t.yaml")) || fs::exists(Path("t.json"))) << c.args;
  }
}

}  // namespace
