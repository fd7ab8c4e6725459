// The `mjls` command line: one subcommand per job (see commands.h).

#include <exception>
#include <iostream>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <glog/logging.h>

#include "cli_support.h"
#include "commands.h"

int main(int argc, char** argv) {
  // Ceres (identify, calibrate) logs through glog; its outcomes are reported in
  // the results the commands print, so glog stays quiet: FATAL only, which
  // aborts anyway. Set once, before any fit (the libraries leave glog alone).
  // No google::InitGoogleLogging: it would write log files.
  FLAGS_minloglevel = google::GLOG_FATAL;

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

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "mjls: " << e.what() << " (see mjls --help)\n";
    return mjls::apps::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "mjls: error: " << e.what() << "\n";
    return mjls::apps::kExitBadInput;
  } catch (const mjls::apps::NumericalFailure& e) {
    std::cerr << "mjls: numerical failure: " << e.what() << "\n";
    return mjls::apps::kExitNumericalFailure;
  } catch (const YAML::Exception& e) {
    std::cerr << "mjls: error: " << e.what() << "\n";
    return mjls::apps::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "mjls: internal error: " << e.what() << "\n";
    return 1;
  }
  return mjls::apps::kExitOk;
}
