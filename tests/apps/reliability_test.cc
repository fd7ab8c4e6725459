// Reliability of the `mjls` binary (issue 11): outputs written atomically and
// as a set, special files written through, caps refused before allocating,
// numerical failure exit 3, bad input exit 2 with one line, signals during the
// write phase leave the old output intact. One end-to-end case per bug.

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <pthread.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "output_files.h"
#include "file_formats.h"
#include "test_utils.h"

namespace mjls::apps {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;
using test::RunCommand;
using test::RunMjls;

const std::string kProblem = std::string(MJLS_SOURCE_DIR) + "/examples/two_mode_rr.yaml";
const std::string kIdScenario = std::string(MJLS_SOURCE_DIR) + "/scenarios/identification_example.yaml";

class Reliability : public test::TempDirTest {
 protected:
  Reliability() : TempDirTest("reliability") {}
  // A 20 s two-mode log of the identification example as `name`.
  bool Simulate(const std::string& name) const {
    return RunMjls("simulate --scenario '" + kIdScenario + "' --log '" + Path(name) + "' --duration 20 --seed 3")
               .exit_code == 0;
  }
  // Every file below the test directory, relative ("a/b.csv").
  std::vector<std::string> Files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) out.push_back(e.path().lexically_relative(dir_).string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

int Lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::string Quote(const std::string& path) { return "'" + path + "'"; }

// ---- Bug 1: identify on F_s = 1e300 -----------------------------------------

// A simulated log with every F_s replaced by `value`.
std::string LogWithForce(const std::string& log, const std::string& value) {
  std::istringstream in(log);
  std::ostringstream out;
  std::string line;
  std::getline(in, line);
  out << line << "\n";  // header t,mode,phi_l,F_s...
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    cells[3] = value;
    for (std::size_t k = 0; k < cells.size(); ++k) out << (k ? "," : "") << cells[k];
    out << "\n";
  }
  return out.str();
}

TEST_F(Reliability, IdentifyOnHugeForceExitsThreeWithAReasonAndNoScenario) {
  ASSERT_TRUE(Simulate("a.csv"));
  const std::string log = Read(Path("a.csv"));
  ASSERT_TRUE(Contains(log.substr(0, log.find('\n')), "F_s")) << log.substr(0, 80);
  for (const std::string value : {"1e300", "1e160"}) {
    Write("big.csv", LogWithForce(log, value));
    const CommandResult r = RunMjls("identify " + Quote(Path("big.csv")) + " --scenario " + Quote(kIdScenario) +
                                    " --json " + Quote(Path("out.json")) + " --scenario-out " +
                                    Quote(Path("id.yaml")));
    EXPECT_EQ(r.exit_code, 3) << value << ": " << r.output;
    EXPECT_TRUE(Contains(r.output, "numerical failure: mode 1:")) << r.output;
    EXPECT_TRUE(Contains(r.output, "--scenario-out not written")) << r.output;
    EXPECT_FALSE(fs::exists(Path("id.yaml")));
  }
}

TEST_F(Reliability, IdentifyOnConstantInputExitsThreeAndWritesNoScenario) {
  ASSERT_TRUE(Simulate("a.csv"));
  Write("flat.csv", LogWithForce(Read(Path("a.csv")), "0"));
  const CommandResult r = RunMjls("identify " + Quote(Path("flat.csv")) + " --scenario " + Quote(kIdScenario) +
                                  " --scenario-out " + Quote(Path("id.yaml")));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_FALSE(fs::exists(Path("id.yaml")));
}

TEST_F(Reliability, TheSameLogTwiceIsRefused) {
  ASSERT_TRUE(Simulate("a.csv"));
  fs::create_symlink(Path("a.csv"), Path("b.csv"));
  const CommandResult r =
      RunMjls("identify " + Quote(Path("a.csv")) + " " + Quote(Path("b.csv")) + " --scenario " + Quote(kIdScenario));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Contains(r.output, "given twice")) << r.output;
}

// ---- Bug 2: devices, FIFOs and symlinks --------------------------------------

TEST_F(Reliability, JsonOntoAFifoIsWrittenThroughAndTheFifoStays) {
  const std::string fifo = Path("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const CommandResult r = RunCommand("cat " + Quote(fifo) + " > " + Quote(Path("got")) + " & '" MJLS_BINARY
                                     "' design " + Quote(kProblem) + " --method rr --json " + Quote(fifo) +
                                     "; code=$?; wait; exit $code");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_TRUE(Contains(Read(Path("got")), "\"mss_spectral_radius\"")) << Read(Path("got"));
  EXPECT_EQ(Files(), (std::vector<std::string>{"got", "pipe"}));
}

TEST_F(Reliability, JsonOntoADeviceNodeIsWrittenThroughAndTheDeviceStays) {
  if (::geteuid() != 0) GTEST_SKIP() << "mknod needs root";
  const std::string null = Path("null");
  ASSERT_EQ(::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);  // a /dev/null
  const CommandResult r = RunMjls("design " + Quote(kProblem) + " --method rr --json " + Quote(null));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::is_character_file(null)) << "the device was replaced";
  EXPECT_EQ(Files(), (std::vector<std::string>{"null"}));
}

TEST_F(Reliability, JsonOntoASymlinkReplacesItsTargetAtomically) {
  fs::create_directories(Path("real"));
  Write("real/design.json", "old");
  fs::create_symlink(Path("real/design.json"), Path("link.json"));
  const CommandResult r = RunMjls("design " + Quote(kProblem) + " --method rr --json " + Quote(Path("link.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::is_symlink(Path("link.json")));
  EXPECT_TRUE(Contains(Read(Path("real/design.json")), "\"mss_spectral_radius\""));
  EXPECT_EQ(Files(), (std::vector<std::string>{"link.json", "real", "real/design.json"}));
}

// A dangling symlink: its target is created, the link stays (it was replaced by a file).
TEST_F(Reliability, JsonOntoADanglingSymlinkCreatesItsTarget) {
  fs::create_directories(Path("real"));
  fs::create_symlink("real/design.json", Path("link.json"));
  const CommandResult r = RunMjls("design " + Quote(kProblem) + " --method rr --json " + Quote(Path("link.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::is_symlink(Path("link.json")));
  EXPECT_TRUE(Contains(Read(Path("real/design.json")), "\"mss_spectral_radius\""));
  EXPECT_EQ(Files(), (std::vector<std::string>{"link.json", "real", "real/design.json"}));
}

// ---- Bug 3: outputs as a set --------------------------------------------------

// A second output whose directory cannot be written (under a regular file, so
// also as root): exit 2 naming the flag, before computing, and no first output.
TEST_F(Reliability, AnUnwritableSecondOutputLeavesNoFirstOutput) {
  Write("file", "x");
  const std::string bad = Path("file") + "/out";
  const std::vector<std::string> commands = {
      "analyze --plants 2 --grid 2,2 --json " + Quote(Path("a.json")) + " --csv " + Quote(bad + ".csv"),
      "calibrate --no-fit --json " + Quote(Path("a.json")) + " --scenario-out " + Quote(bad + ".yaml"),
      "identify " + Quote(Path("missing.csv")) + " --scenario " + Quote(kIdScenario) + " --json " +
          Quote(Path("a.json")) + " --scenario-out " + Quote(bad + ".yaml"),
      "tune --out " + Quote(Path("a.yaml")) + " --json " + Quote(bad + ".json"),
  };
  for (const auto& c : commands) {
    const CommandResult r = RunMjls(c);
    EXPECT_EQ(r.exit_code, 2) << c << "\n" << r.output;
    EXPECT_TRUE(Contains(r.output, bad)) << r.output;
    EXPECT_EQ(Lines(r.output), 1) << r.output;
    EXPECT_EQ(Files(), (std::vector<std::string>{"file"})) << c;
  }
}

TEST_F(Reliability, AReadOnlyDirectoryForTheSecondOutputLeavesNoFirstOutput) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes read-only directories";
  fs::create_directories(Path("ro"));
  fs::permissions(Path("ro"), fs::perms::owner_read | fs::perms::owner_exec);
  const CommandResult r = RunMjls("analyze --plants 2 --grid 2,2 --json " + Quote(Path("a.json")) + " --csv " +
                                  Quote(Path("ro/a.csv")));
  fs::permissions(Path("ro"), fs::perms::owner_all);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(Path("a.json")));
}

// The small scenario of reproduce_command_test, written to `path`.
void WriteSmallScenario(const std::string& path, int plants) {
  YAML::Node root = YAML::Load(DefaultScenarioText());
  root["robustness"]["plants_per_mode"] = plants;
  root["robustness"]["grid"] = YAML::Load("[2, 2]");
  root["simulation"]["duration"] = 0.5;
  root["lqr"]["horizon"] = 1500;
  YAML::Emitter out;
  out << root;
  std::ofstream(path) << out.c_str() << "\n";
}

// SIGTERM while reproduce writes (each file slowed by 150 ms) over an earlier
// run: the old directory is intact, and no staging directory, temporary file
// or $TMPDIR/mjls-reproduce-* is left.
TEST_F(Reliability, SigtermDuringReproducesWritePhaseLeavesTheOldOutput) {
  WriteSmallScenario(Path("s1.yaml"), 4);
  WriteSmallScenario(Path("s2.yaml"), 5);
  fs::create_directories(Path("tmp"));
  const std::string out = Path("out");
  const std::string base = "reproduce --quiet --no-figures --threads 2 --out " + Quote(out) + " --scenario ";
  ASSERT_EQ(RunMjls(base + Quote(Path("s1.yaml"))).exit_code, 0);
  const std::string old_results = Read(out + "/results.json");
  ASSERT_FALSE(old_results.empty());

  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string command = "exec env MJLS_TEST_WRITE_DELAY_MS=150 TMPDIR=" + Quote(Path("tmp")) + " '" +
                                MJLS_BINARY + "' " + base + Quote(Path("s2.yaml")) + " >/dev/null 2>&1";
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const fs::path staging = dir_ / (".out.staging." + std::to_string(child));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(staging) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(staging)) << "the write phase never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(400));  // a few files staged
  ASSERT_EQ(::kill(child, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  EXPECT_EQ(Read(out + "/results.json"), old_results);
  for (const auto& f : Files()) {
    EXPECT_FALSE(Contains(f, ".staging.")) << f;
    EXPECT_FALSE(Contains(f, ".tmp.")) << f;
    EXPECT_FALSE(Contains(f, "mjls-reproduce-")) << f;
  }
  // A finished second run replaces the set: none of the old files stay beside the new.
  ASSERT_EQ(RunMjls(base + Quote(Path("s2.yaml"))).exit_code, 0);
  EXPECT_NE(Read(out + "/results.json"), old_results);
}

TEST_F(Reliability, ReproduceRefusesADirectoryOfOtherFiles) {
  Write("notes.txt", "mine");
  const CommandResult r = RunMjls("reproduce --quiet --no-figures --out " + Quote(dir_.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Contains(r.output, "no results.json")) << r.output;
  EXPECT_EQ(Files(), (std::vector<std::string>{"notes.txt"}));
}

// ---- Bug 4: threads -------------------------------------------------------------

TEST_F(Reliability, ThreadsAboveTheHardwareAreCappedWithAWarning) {
  // 10000 threads under a 4 GB address space aborted before the cap.
  const CommandResult r = RunCommand(test::AddressSpaceLimit(4000000) + "'" MJLS_BINARY
                                     "' analyze --plants 2 --grid 2,2 --threads 10000");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.output, "warning: --threads 10000 is above the")) << r.output;
  for (const std::string c : {"analyze --threads -1", "identify x.csv --threads -2", "reproduce --threads -1",
                              "analyze --threads 0", "calibrate --no-fit --threads 0"}) {
    const CommandResult bad = RunMjls(c);
    EXPECT_EQ(bad.exit_code, 2) << c << ": " << bad.output;
    EXPECT_TRUE(Contains(bad.output, "--threads")) << bad.output;
  }
}

// A thread that cannot be created: the default thread stack is the stack
// limit (glibc), so 3 GB stacks under a 4 GB address space leave room for one
// thread only. Exit 3 with the reason, not SIGABRT.
TEST_F(Reliability, AThreadThatCannotBeStartedExitsThreeWithTheReason) {
  if (test::kAddressSanitizer) GTEST_SKIP() << "AddressSanitizer cannot run under an address-space limit";
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "--threads 2 is capped at 1 thread here";
  const CommandResult r = RunCommand("ulimit -s 3000000; ulimit -v 4000000; '" MJLS_BINARY
                                     "' analyze --quiet --plants 2 --grid 2,2 --threads 2");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(Contains(r.output, "mjls: resource failure: ")) << r.output;
  EXPECT_TRUE(Contains(r.output, "(try fewer --threads)")) << r.output;
  EXPECT_EQ(Lines(r.output), 1) << r.output;
}

// ---- Bug 6: caps ------------------------------------------------------------------

TEST_F(Reliability, SizeLikeInputsAreCappedBeforeAllocating) {
  const std::string sim = "simulate --scenario " + Quote(kIdScenario) + " --log " + Quote(Path("l.csv")) + " ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"identify " + Quote(kProblem) + " --modes 2000000000", "num_modes"},
      {sim + "--gaps 1000000000", "gaps"},
      {sim + "--duration 1e12", "above the cap"},
      {sim + "--sample-rate 1e12", "above the cap"},
  };
  for (const auto& [c, text] : cases) {
    const CommandResult r = RunCommand(test::AddressSpaceLimit(2000000) + "timeout 60 '" MJLS_BINARY "' " + c);
    EXPECT_EQ(r.exit_code, 2) << c << ": " << r.output;
    EXPECT_TRUE(Contains(r.output, text)) << c << ": " << r.output;
    EXPECT_EQ(Lines(r.output), 1) << r.output;
  }
  EXPECT_FALSE(fs::exists(Path("l.csv")));
  // A seed's bound in digits a reader can check (CLI11's check printed a 309-digit one).
  const CommandResult seed = RunMjls(sim + "--seed -1");
  EXPECT_TRUE(Contains(seed.output, "--seed: expected an integer from 0 to 18446744073709551615, got -1")) << seed.output;
}

// analyze's grid and study bounds (RobustnessOptions::IsValid) name what the
// user set: the flag if given, else the scenario's field; refused before the
// design runs, with nothing written.
TEST_F(Reliability, AnalyzeBoundsNameTheFlagOrTheScenarioField) {
  std::string scenario = Read(std::string(MJLS_SOURCE_DIR) + "/scenarios/srpar_paper.yaml");
  const std::string paper = scenario;
  scenario.replace(scenario.find("plants_per_mode: 1000 "), 22, "plants_per_mode: 200000000 ");
  const std::string many_path = Write("many.yaml", scenario), many = Quote(many_path);
  scenario = paper;
  scenario.replace(scenario.find("grid: [11, 11]"), 14, "grid: [1001, 1000]");
  const std::string wide = Write("wide.yaml", scenario);
  const std::string radii = ": expected at most 1e+10 tests on the radii path (about four core-days; the verdict path "
                            "allows 1e11), got ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--grid 1001,1000", "--grid: expected at most 1e+06 points (grid_K x grid_B), got 1.001e+06"},
      {"--grid 100000,100000 --gains paper-lqr", "--grid: expected at most 1e+06 points (grid_K x grid_B), got 1e+10"},
      {"--scenario " + Quote(wide), wide + ": robustness.grid: expected at most 1e+06 points (nK x nB), got 1.001e+06"},
      {"--plants 200000000", "--plants x robustness.grid" + radii + "2.42e+10"},
      {"--plants 2000000000 --fractions-only",
       "--plants x robustness.grid: expected at most 1e+11 tests on the verdict path (about four core-days), got 2.42e+11"},
      {"--plants 20000 --grid 1000,1000", "--plants x --grid" + radii + "2e+10"},
      {"--plants 400000000 --grid 1,1",
       "--plants: expected at most 333333333 plants for 2 modes (the perturbed humans are kept), got 400000000"},
      {"--scenario " + many, many_path + ": robustness.plants_per_mode x robustness.grid" + radii + "2.42e+10"},
      {"--scenario " + many + " --grid 10,10", many_path + ": robustness.plants_per_mode x --grid" + radii + "2e+10"},
  };
  for (const auto& [flags, text] : cases) {
    const CommandResult r = RunMjls("analyze " + flags + " --json " + Quote(Path("a.json")));
    EXPECT_EQ(r.exit_code, 2) << flags << ": " << r.output;
    EXPECT_EQ(r.output, "mjls: error: " + text + "\n") << flags;
    EXPECT_FALSE(fs::exists(Path("a.json"))) << flags;
  }
}

TEST_F(Reliability, FileCapsAndAliasBombsExitTwo) {
  std::string problem = Read(kProblem);
  problem.replace(problem.find("horizon: 2000"), 13, "horizon: 2e9");
  const CommandResult h = RunMjls("design " + Quote(Write("h.yaml", problem)));
  EXPECT_EQ(h.exit_code, 2) << h.output;
  EXPECT_TRUE(Contains(h.output, "horizon:")) << h.output;

  YAML::Node scenario = YAML::Load(DefaultScenarioText());
  scenario["rr"]["bound"]["samples"] = 2000000000;
  YAML::Emitter e;
  e << scenario;
  const CommandResult b = RunMjls("analyze --scenario " + Quote(Write("b.yaml", e.c_str())));
  EXPECT_EQ(b.exit_code, 2) << b.output;
  EXPECT_TRUE(Contains(b.output, "rr.bound.samples")) << b.output;

  // Nine levels of ten aliases each: 1e9 nodes from a file of a few hundred bytes.
  std::string bomb = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int k = 1; k <= 9; ++k) {
    const std::string p = "*a" + std::to_string(k - 1);
    bomb += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [" + p;
    for (int j = 1; j < 10; ++j) bomb += ", " + p;
    bomb += "]\n";
  }
  const CommandResult a = RunCommand("timeout 60 '" MJLS_BINARY "' design " + Quote(Write("bomb.yaml", bomb)));
  EXPECT_EQ(a.exit_code, 2) << a.output;
  EXPECT_TRUE(Contains(a.output, "anchors and aliases")) << a.output;
}

// A self-referential alias is a cycle in yaml-cpp's node graph: the node
// count recursed through it until the stack overflowed (exit 139). Every
// reader goes through LoadYamlText; design and analyze stand for them.
TEST_F(Reliability, SelfReferentialAliasExitsTwo) {
  const std::string cycle = Write("cycle.yaml", "transition: &a [*a]\n");
  for (const std::string command : {"design " + Quote(cycle), "analyze --fractions-only --scenario " + Quote(cycle)}) {
    const CommandResult r = RunMjls(command);
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.output;
    EXPECT_TRUE(Contains(r.output, "refers to itself")) << r.output;
  }
  std::string deep = "x: ";
  for (int k = 0; k < 100; ++k) deep += "[";
  for (int k = 0; k < 100; ++k) deep += "]";
  const CommandResult d = RunMjls("design " + Quote(Write("deep.yaml", deep + "\n")));
  EXPECT_EQ(d.exit_code, 2) << d.output;
  EXPECT_TRUE(Contains(d.output, "nested deeper than 64 levels")) << d.output;
}

// ---- Bug 7: silent wrong output ------------------------------------------------------

TEST_F(Reliability, NonFiniteExcitationIsRefused) {
  for (const std::string v : {"inf", "nan", "1e400"}) {
    const CommandResult r = RunMjls("simulate --scenario " + Quote(kIdScenario) + " --log " + Quote(Path("l.csv")) +
                                    " --excitation " + v);
    EXPECT_EQ(r.exit_code, 2) << v << ": " << r.output;
    EXPECT_FALSE(fs::exists(Path("l.csv")));
  }
}

TEST_F(Reliability, ANonSymmetricTerminalIsRefusedByBothMethods) {
  std::string problem = Read(kProblem);
  problem.replace(problem.find("terminal: 1.0e10"), 16,
                  "terminal: [[[1, 2, 0], [0, 1, 0], [0, 0, 1]], [[1, 0, 0], [0, 1, 0], [0, 0, 1]]]");
  const std::string path = Write("p.yaml", problem);
  for (const std::string method : {"lqr", "rr"}) {
    const CommandResult r = RunMjls("design " + Quote(path) + " --method " + method + " --json " + Quote(Path("d.json")));
    EXPECT_EQ(r.exit_code, 2) << method << ": " << r.output;
    EXPECT_TRUE(Contains(r.output, "symmetric")) << r.output;
    EXPECT_FALSE(fs::exists(Path("d.json")));
  }
}

// ---- Signals with worker threads ---------------------------------------------------

// SIGTERM handled on a worker thread while four threads stage outputs over
// old ones (each file slowed by 150 ms): the handler removes every thread's
// temporaries, the old outputs stay as they were.
TEST_F(Reliability, SigtermWhileThreadsWriteRemovesEveryTemporary) {
  constexpr int kThreads = 4, kFiles = 4;
  const auto name = [](int t, int f) { return "out" + std::to_string(t) + "_" + std::to_string(f) + ".txt"; };
  for (int t = 0; t < kThreads; ++t)
    for (int f = 0; f < kFiles; ++f) Write(name(t, f), "old");
  const std::vector<std::string> before = Files();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::setenv("MJLS_TEST_WRITE_DELAY_MS", "150", 1);
    InstallSignalCleanup();
    sigset_t term;
    sigemptyset(&term);
    sigaddset(&term, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &term, nullptr);  // the main thread never takes it: a writer does
    std::vector<std::thread> writers;
    for (int t = 0; t < kThreads; ++t)
      writers.emplace_back([&, t] {
        pthread_sigmask(SIG_UNBLOCK, &term, nullptr);
        std::vector<std::pair<std::string, std::string>> files;
        for (int f = 0; f < kFiles; ++f) files.emplace_back(Path(name(t, f)), "new");
        WriteFilesAtomically(files);
      });
    for (auto& w : writers) w.join();
    ::_exit(0);  // not reached when the signal came in time
  }
  const auto staged = [&] {
    for (const auto& f : Files())
      if (Contains(f, ".tmp.")) return true;
    return false;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!staged() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(staged()) << "the write phase never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // a few files staged by each thread
  ASSERT_EQ(::kill(child, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  EXPECT_EQ(Files(), before);  // no temporary left
  for (int t = 0; t < kThreads; ++t)
    for (int f = 0; f < kFiles; ++f) EXPECT_EQ(Read(Path(name(t, f))), "old") << name(t, f);
}

// ---- Degraded behaviours ---------------------------------------------------------------

TEST_F(Reliability, AnOutputEqualToAnInputOrToAnotherOutputIsRefused) {
  const std::string copy = Write("p.yaml", Read(kProblem));
  const CommandResult same = RunMjls("design " + Quote(copy) + " --json " + Quote(copy));
  EXPECT_EQ(same.exit_code, 2) << same.output;
  EXPECT_TRUE(Contains(same.output, "same file as input")) << same.output;
  EXPECT_EQ(Read(copy), Read(kProblem));
  const CommandResult two =
      RunMjls("analyze --plants 2 --grid 2,2 --json " + Quote(Path("x")) + " --csv " + Quote(Path("./x")));
  EXPECT_EQ(two.exit_code, 2) << two.output;
  EXPECT_TRUE(Contains(two.output, "--csv")) << two.output;
  EXPECT_FALSE(fs::exists(Path("x")));
}

TEST_F(Reliability, ZeroNegativeAndNanFlagsAreRefused) {
  const std::string sim = "simulate --scenario " + Quote(kIdScenario) + " --log " + Quote(Path("l.csv")) + " ";
  for (const std::string& c : {std::string("analyze --plants 0"), std::string("analyze --plants -3"),
                              sim + "--sample-rate -5", sim + "--sample-rate nan", sim + "--sample-rate 0",
                              sim + "--seed -1", std::string("calibrate --no-fit --horizon 0")}) {
    const CommandResult r = RunMjls(c);
    EXPECT_EQ(r.exit_code, 2) << c << ": " << r.output;
    EXPECT_EQ(Lines(r.output), 1) << r.output;
  }
  EXPECT_FALSE(fs::exists(Path("l.csv")));
}

TEST_F(Reliability, InputFileMessages) {
  fs::create_directories(Path("d"));
  const CommandResult dir = RunMjls("design " + Quote(Path("d")));
  EXPECT_EQ(dir.exit_code, 2) << dir.output;
  EXPECT_TRUE(Contains(dir.output, "is a directory")) << dir.output;
  const CommandResult two = RunMjls("design " + Quote(Write("two.yaml", Read(kProblem) + "---\na: 1\n")));
  EXPECT_EQ(two.exit_code, 2) << two.output;
  EXPECT_TRUE(Contains(two.output, "one YAML document")) << two.output;
  // The fuzzer's finding (fuzz/findings/fuzz_problem_file/problem_file_timeout.yaml): yaml-cpp's
  // LoadAll never returned on this text; `timeout` turns a hang into exit 124.
  const CommandResult flow =
      RunCommand("timeout 20 '" + std::string(MJLS_BINARY) + "' design " + Quote(Write("flow.yaml", ", [1]]\na: 1\n")));
  EXPECT_EQ(flow.exit_code, 2) << flow.output;
  EXPECT_TRUE(Contains(flow.output, "one YAML document")) << flow.output;
  // A key that is not a name (a sequence) is named by its line, with the file.
  const std::string problem_text = Read(kProblem);
  const CommandResult key = RunMjls("design " + Quote(Write("key.yaml", problem_text + "[1, 2]: 3\n")));
  EXPECT_EQ(key.exit_code, 2) << key.output;
  EXPECT_EQ(Lines(key.output), 1) << key.output;
  EXPECT_TRUE(Contains(key.output, "key.yaml: line " +
                                       std::to_string(std::count(problem_text.begin(), problem_text.end(), '\n') + 1) +
                                       ": expected a key name, got a sequence"))
      << key.output;
  // A subnormal number is a number; one beyond a double's range is not.
  std::string problem = Read(kProblem);
  problem.replace(problem.find("E_B: [[0.1]]"), 12, "E_B: [[1e-310]]");
  EXPECT_EQ(RunMjls("design " + Quote(Write("sub.yaml", problem)) + " --method rr").exit_code, 0);
  problem.replace(problem.find("E_B: [[1e-310]]"), 15, "E_B: [[1e400]]");
  const CommandResult big = RunMjls("design " + Quote(Write("big.yaml", problem)) + " --method rr");
  EXPECT_EQ(big.exit_code, 2) << big.output;
  EXPECT_TRUE(Contains(big.output, "modes[1].E_B[1][1]: 1e400 is beyond the range of a double")) << big.output;
  // A CSV log: a UTF-8 BOM is accepted, a NUL byte refused with its line.
  ASSERT_TRUE(Simulate("a.csv"));
  const std::string log = Read(Path("a.csv"));
  const std::string id = "identify --scenario " + Quote(kIdScenario) + " ";
  const CommandResult bom = RunMjls(id + Quote(Write("bom.csv", "\xEF\xBB\xBF" + log)));
  EXPECT_EQ(bom.exit_code, 0) << bom.output;
  std::string nul = log;
  nul.insert(nul.find('\n', nul.find('\n') + 1) + 3, 1, '\0');  // on line 3
  const CommandResult n = RunMjls(id + Quote(Write("nul.csv", nul)));
  EXPECT_EQ(n.exit_code, 2) << n.output;
  EXPECT_TRUE(Contains(n.output, "nul.csv:3: a NUL byte")) << n.output;
  // A misspelt subcommand is named (CLI11 says only that one is required).
  const CommandResult sub = RunMjls("desgin " + Quote(kProblem));
  EXPECT_EQ(sub.exit_code, 2) << sub.output;
  EXPECT_TRUE(Contains(sub.output, "unknown subcommand 'desgin'")) << sub.output;
  // A control character in an echoed value stays escaped: one line.
  const CommandResult ctl = RunMjls("design " + Quote(kProblem) + " --method \"$(printf 'rr\\nx\\033')\"");
  EXPECT_EQ(ctl.exit_code, 2) << ctl.output;
  EXPECT_EQ(Lines(ctl.output), 1) << ctl.output;
}

}  // namespace
}  // namespace mjls::apps
