// The `mjls` command line: one subcommand per job (see commands.h).

#include <algorithm>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>
#include <glog/logging.h>

#include "cli_support.h"
#include "commands.h"
#include "mjls/report/figures.h"  // ResourceFailure
#include "processes.h"
#ifdef MJLS_WITH_MPI
#include "mpi_session.h"
#endif

namespace {

// Under MPI, analyze and tune split their work over the processes; any other
// subcommand would only run N times over, writing the same files: refuse it.
void RefuseUndistributedCommands(CLI::App& app) {
  if (mjls::apps::Processes() == nullptr) return;
  for (CLI::App* cmd : app.get_subcommands({})) {
    const std::string name = cmd->get_name();
    if (name == "analyze" || name == "tune") continue;
    cmd->preparse_callback([name](std::size_t) {
      throw mjls::apps::BadInput(name + ": not split over MPI processes; run it without mpirun/srun "
                                 "(analyze and tune are)");
    });
  }
}

std::string Escape(const char* message) { return mjls::apps::EscapeControlCharacters(message); }

// Levenshtein distance, for "did you mean" on a misspelt subcommand.
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// CLI11's parse errors in the project's style: "mjls design: <what> (see
// `mjls design --help`)", naming the subcommand whose flags were wrong.
std::string ParseErrorLine(CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
    // CLI11 says only "A subcommand is required" for a misspelt one: name it, and the nearest.
    std::string nearest;
    std::size_t best = 3;  // at most two edits away
    for (const CLI::App* cmd : app.get_subcommands({})) {
      const std::size_t d = EditDistance(argv[1], cmd->get_name());
      if (d < best) best = d, nearest = cmd->get_name();
    }
    return "mjls: unknown subcommand '" + Escape(argv[1]) + "'" + (nearest.empty() ? "" : "; did you mean " + nearest + "?") +
           " (see `mjls --help`)";
  }
  std::string where = "mjls";
  for (const CLI::App* cmd : app.get_subcommands()) where += " " + cmd->get_name();
  std::string what = Escape(e.what());
  const std::string extras = "The following argument was not expected: ";
  const std::string extras_plural = "The following arguments were not expected: ";
  if (what.rfind(extras, 0) == 0) what = "unknown argument " + what.substr(extras.size());
  if (what.rfind(extras_plural, 0) == 0) what = "unknown arguments " + what.substr(extras_plural.size());
  if (what == "A subcommand is required") what = "a subcommand is required";
  return where + ": " + what + " (see `" + where + " --help`)";
}

// Parses the command line and runs one subcommand; returns the exit code after
// printing the one line of an error.
int RunCommandLine(int argc, char** argv) {
  CLI::App app{"mjls: Markov jump linear systems for human-robot interaction"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "mjls 0.1.0");
  mjls::apps::RegisterDesignCommand(app);
  mjls::apps::RegisterIdentifyCommand(app);
  mjls::apps::RegisterSimulateCommand(app);
  mjls::apps::RegisterAnalyzeCommand(app);
  mjls::apps::RegisterReproduceCommand(app);
  mjls::apps::RegisterCalibrateCommand(app);
  mjls::apps::RegisterTuneCommand(app);
  mjls::apps::RegisterStabilityCommand(app);
  mjls::apps::RegisterExportCommand(app);
  mjls::apps::RegisterCertifyCommand(app);
  mjls::apps::RegisterPersonalizeCommand(app);
  mjls::apps::RegisterBenchCommand(app);
  RefuseUndistributedCommands(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << ParseErrorLine(app, e, argc, argv) << "\n";
    return mjls::apps::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "mjls: error: " << Escape(e.what()) << "\n";
    return mjls::apps::kExitBadInput;
  } catch (const mjls::apps::NumericalFailure& e) {
    std::cerr << "mjls: numerical failure: " << Escape(e.what()) << "\n";
    return mjls::apps::kExitNumericalFailure;
  } catch (const mjls::report::ResourceFailure& e) {
    std::cerr << "mjls: resource failure: " << Escape(e.what()) << "\n";
    return mjls::apps::kExitNumericalFailure;
  } catch (const YAML::Exception& e) {
    std::cerr << "mjls: error: " << Escape(e.what()) << "\n";
    return mjls::apps::kExitBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that the file system refused (it names the path).
    std::cerr << "mjls: error: " << Escape(e.what()) << "\n";
    return mjls::apps::kExitBadInput;
  } catch (const std::system_error& e) {
    // std::thread could not start a thread (e.g. under an address-space limit).
    std::cerr << "mjls: resource failure: " << Escape(e.what()) << " (try fewer --threads)\n";
    return mjls::apps::kExitNumericalFailure;
  } catch (const std::bad_alloc&) {
    std::cerr << "mjls: resource failure: out of memory\n";
    return mjls::apps::kExitNumericalFailure;
  } catch (const std::exception& e) {
    std::cerr << "mjls: internal error: " << Escape(e.what()) << "\n";
    return 1;
  } catch (const mjls::apps::SilentExit& e) {
    return e.code;  // a process that does not report; rank 0 printed the error
  }
  return mjls::apps::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  // Ceres (identify, calibrate) logs through glog; its outcomes are reported in
  // the results the commands print, so glog stays quiet: FATAL only, which
  // aborts anyway. Set once, before any fit (the libraries leave glog alone).
  // No google::InitGoogleLogging: it would write log files.
  FLAGS_minloglevel = google::GLOG_FATAL;
  mjls::apps::InstallSignalCleanup();
#ifdef MJLS_WITH_MPI
  mjls::apps::MpiSession mpi(&argc, &argv);
  if (!mpi.launch_error().empty()) {
    std::cerr << "mjls: error: " << mpi.launch_error() << "\n";
    return mjls::apps::kExitBadInput;
  }
  mjls::apps::SetProcesses(mpi.world());
  const int code = RunCommandLine(argc, argv);
  // Bad input is refused by every process alike before any collective, a
  // failed output file is rank 0's last step, and the failures of a study or
  // of a rank-0-only step are agreed (OnReportingProcess): all those end every
  // process normally. An internal error may have struck this process alone
  // while the others wait for it in a collective: end them all.
  if (code == 1 && mpi.world() != nullptr) mpi.Abort(code);
  return code;
#else
  return RunCommandLine(argc, argv);
#endif
}
