#include "figure_output.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "cli_support.h"
#include "mjls/core/parallel_for.h"

namespace mjls::apps {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// A temporary directory removed on scope exit.
class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string templ = std::string(base != nullptr && *base ? base : "/tmp") + "/mjls-figures-XXXXXX";
    std::vector<char> buffer(templ.begin(), templ.end());
    buffer.push_back('\0');
    if (mkdtemp(buffer.data()) == nullptr)
      throw BadInput("cannot create a temporary directory in " + templ.substr(0, templ.rfind('/')) + " (TMPDIR)");
    path_ = buffer.data();
    slot_ = RegisterTemporaryPath(path_, true);  // removed on SIGINT/SIGTERM too
    TemporaryPathCreated(slot_);
  }
  ~TempDir() {
    std::error_code ignored;
    if (!path_.empty()) std::filesystem::remove_all(path_, ignored);
    ReleaseTemporaryPath(slot_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int slot_ = -1;
};

void WriteLocal(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace

void CheckGnuplot(const std::string& alternative) {
  if (!report::GnuplotAvailable())
    throw BadInput("gnuplot was not found on PATH (install gnuplot-nox), " + alternative + "; nothing was written");
}

std::vector<std::pair<std::string, std::string>> RenderFigures(
    const std::vector<report::Figure>& all, report::FigureFormat format, int threads,
    std::vector<std::pair<std::string, std::string>>* files) {
  TempDir tmp;
  std::filesystem::create_directories(tmp.path() + "/data");
  std::filesystem::create_directories(tmp.path() + "/figures");
  for (const auto& [path, content] : *files)
    if (path.rfind("data/", 0) == 0) WriteLocal(tmp.path() + "/" + path, content);
  const std::string dir = tmp.path() + "/figures";
  for (const report::Figure& f : all) WriteLocal(dir + "/" + f.name + ".gp", f.script);
  core::ParallelFor(static_cast<int>(all.size()), threads, [&](int begin, int end, int) {
    for (int k = begin; k < end; ++k) report::RunGnuplot(dir, all[k].name + ".gp");
  });
  std::vector<std::pair<std::string, std::string>> figures;
  for (const report::Figure& f : all) {
    const std::string output = f.name + "." + report::ToString(format);
    figures.emplace_back("figures/" + output, ReadFile(dir + "/" + output));
    files->emplace_back("figures/" + f.name + ".gp", f.script);
  }
  return figures;
}

void WriteFigureDirectory(const std::string& dir, const report::FigureSet& set,
                          report::FigureFormat format, int threads) {
  std::vector<std::pair<std::string, std::string>> files = set.data;
  const auto rendered = RenderFigures(set.figures, format, threads, &files);
  files.insert(files.end(), rendered.begin(), rendered.end());
  WriteDirectoryAtomically(dir, files);
}

}  // namespace mjls::apps
