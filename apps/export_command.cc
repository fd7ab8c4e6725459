// `mjls export [--scenario FILE] --problem OUT.yaml`: a scenario's design
// problem (nominal F_i, B_i, Q, R, the RR uncertainty, P_i(N), N, μ, α) as a
// problem file of `mjls design`, for a cross-check with other code (e.g. MATLAB).

#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "commands.h"
#include "mjls/hri/design.h"
#include "mjls/io/problem_file.h"
#include "report.h"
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

// The header of the file: where every number comes from and how to use it.
std::vector<std::string> Header(const hri::Scenario& sc, const std::string& name) {
  std::vector<std::string> lines = {
      "Design problem written by `mjls export` from the scenario " + name + ":",
      "its nominal DMJLS (SRPAR + human ankle, paper eqs. 20-22, ZOH with T_s = " + Format(sc.sample_time, 0) +
          " s, augmented",
      "with the force-error integrator). State x = [dF_s/dt, F_s, phi_l, x_int], input u = omega_m, u = K_i x.",
  };
  for (std::size_t i = 0; i < sc.human_modes.size(); ++i) {
    const hri::HumanParameters& h = sc.human_modes[i];
    lines.push_back("mode " + std::to_string(i + 1) + ": human J_h = " + Format(h.J_h, 0) + ", C_h = " +
                    Format(h.C_h, 0) + ", K_h = " + Format(h.K_h, 0));
  }
  lines.push_back("Q, R: lqr.Q_diag, lqr.R; terminal, horizon: lqr.terminal, lqr.horizon (tolerance 0: exactly");
  lines.push_back("`horizon` steps); H, E_F, E_B: rr.uncertainty (" +
                  std::string(sc.rr.derived ? "derived" : "given") + ", H scaled by rr.uncertainty_scale = " +
                  Format(sc.rr.uncertainty_scale, 0) + "); robust: rr.mu, rr.alpha.");
  lines.push_back("`mjls design THIS_FILE --method lqr` (or rr) gives the gains `mjls reproduce` designs, bit for bit.");
  lines.push_back("Numbers in shortest exact decimals (each reads back to the same double).");
  return lines;
}

void RunExport(const ExportArgs& args) {
  CheckOutputPaths({{"--problem", args.problem}}, {args.scenario});
  const hri::Scenario sc = LoadScenario(args.scenario);
  const hri::DesignInputs in = hri::ScenarioDesignInputs(sc, true);
  const core::DesignProblem problem{in.system, in.weights, in.terminal, in.robust.recursion, in.robust};
  const std::string name = ScenarioName(args.scenario);
  WriteFileAtomically(args.problem, io::EmitDesignProblem(problem, Header(sc, name)));
  if (args.quiet) return;
  std::cout << "mjls export: wrote " << args.problem << " (" << in.system.num_modes() << " modes, "
            << in.system.num_states() << " states, " << in.system.num_inputs() << " input) from " << name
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
