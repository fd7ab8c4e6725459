// `mjls export [--scenario FILE] --problem OUT.yaml`: a scenario's design
// problem (nominal F_i, B_i, Q, R, the RR uncertainty, P_i(N), N, μ, α) as a
// problem file of `mjls design`, for a cross-check with other code (e.g. MATLAB).

#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "commands.h"
#include "mjls/io/scenario_problem.h"
#include "file_formats.h"

namespace mjls::apps {
namespace {

struct ExportArgs {
  std::string scenario;
  std::string problem;
  bool quiet = false;
};

std::string ScenarioName(const std::string& path) {
  return path.empty() ? "scenarios/srpar_paper.yaml (embedded)" : path;
}

void RunExport(const ExportArgs& args) {
  CheckOutputPaths({{"--problem", args.problem}}, {args.scenario});
  const hri::Scenario sc = LoadScenario(args.scenario);
  const std::string name = ScenarioName(args.scenario);
  const io::ScenarioProblem exported = io::ExportScenarioProblem(sc, name);
  const core::JumpLinearSystem& system = exported.problem.system;
  WriteFileAtomically(args.problem, exported.text);
  if (args.quiet) return;
  std::cout << "mjls export: wrote " << args.problem << " (" << system.num_modes() << " modes, "
            << system.num_states() << " states, " << system.num_inputs() << " input) from " << name
            << "; `mjls design " << args.problem << " --method lqr|rr` designs its gains\n";
}

}  // namespace

void RegisterExportCommand(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write a scenario's design problem (nominal F_i, B_i, Q, R, RR uncertainty, P_i(N), horizon, mu, alpha) as "
      "a problem file of `mjls design`, e.g. to cross-check the gains with your own code");
  cmd->add_option("--scenario", args->scenario, "Scenario file (default: embedded scenarios/srpar_paper.yaml)");
  cmd->add_option("--problem", args->problem, "Problem file (YAML) to write")->required();
  cmd->add_flag("--quiet", args->quiet, "No summary on stdout (errors only)");
  cmd->callback([args] { RunExport(*args); });
}

}  // namespace mjls::apps
