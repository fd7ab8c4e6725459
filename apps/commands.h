#pragma once

// Each subcommand of `mjls` registers itself on the application. Callbacks
// throw std::invalid_argument for bad input (exit 2) and NumericalFailure for a
// numerical failure after writing their output (exit 3); main() maps them.

#include <CLI/CLI.hpp>

namespace mjls::apps {

void RegisterDesignCommand(CLI::App& app);
void RegisterIdentifyCommand(CLI::App& app);
void RegisterSimulateCommand(CLI::App& app);
void RegisterAnalyzeCommand(CLI::App& app);
void RegisterReproduceCommand(CLI::App& app);
void RegisterCalibrateCommand(CLI::App& app);
void RegisterTuneCommand(CLI::App& app);
void RegisterStabilityCommand(CLI::App& app);
void RegisterExportCommand(CLI::App& app);

}  // namespace mjls::apps
