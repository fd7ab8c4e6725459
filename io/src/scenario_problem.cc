#include "mjls/io/scenario_problem.h"

#include <vector>

#include "mjls/core/format.h"
#include "mjls/hri/design.h"
#include "mjls/io/problem_file.h"

namespace mjls::io {
namespace {

std::string Exact(double value) { return core::FormatNumber(value, 0); }

// The header of the file: where every number comes from and how to use it.
std::vector<std::string> Header(const hri::Scenario& sc, const std::string& name) {
  std::vector<std::string> lines = {
      "Design problem written by `mjls export` from the scenario " + name + ":",
      "its nominal DMJLS (SRPAR + human ankle, paper eqs. 20-22, ZOH with T_s = " + Exact(sc.sample_time) +
          " s, augmented",
      "with the force-error integrator). State x = [dF_s/dt, F_s, phi_l, x_int], input u = omega_m, u = K_i x.",
  };
  for (std::size_t i = 0; i < sc.human_modes.size(); ++i) {
    const hri::HumanParameters& h = sc.human_modes[i];
    lines.push_back("mode " + std::to_string(i + 1) + ": human J_h = " + Exact(h.J_h) + ", C_h = " + Exact(h.C_h) +
                    ", K_h = " + Exact(h.K_h));
  }
  lines.push_back("Q, R: lqr.Q_diag, lqr.R; terminal, horizon: lqr.terminal, lqr.horizon (tolerance 0: exactly");
  lines.push_back("`horizon` steps); H, E_F, E_B: rr.uncertainty (" +
                  std::string(sc.rr.derived ? "derived" : "given") + ", H scaled by rr.uncertainty_scale = " +
                  Exact(sc.rr.uncertainty_scale) + "); robust: rr.mu, rr.alpha.");
  lines.push_back("`mjls design THIS_FILE --method lqr` (or rr) gives the gains `mjls reproduce` designs, bit for bit.");
  lines.push_back("Numbers in shortest exact decimals (each reads back to the same double).");
  return lines;
}

}  // namespace

ScenarioProblem ExportScenarioProblem(const hri::Scenario& scenario, const std::string& name) {
  const hri::DesignInputs in = hri::ScenarioDesignInputs(scenario, true);
  ScenarioProblem out{{in.system, in.weights, in.terminal, in.robust.recursion, in.robust}, ""};
  out.text = EmitDesignProblem(out.problem, Header(scenario, name));
  return out;
}

}  // namespace mjls::io
