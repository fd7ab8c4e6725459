// Identification of the human ankle impedance (J_h, C_h, K_h) per mode from a
// simulated log: the paper's two human modes (Table 1) and chain (Table 2) on
// the load side of an ankle platform, 30 s at 500 Hz with a 16384-count encoder,
// 1 N of force-sensor noise and 0.5 % force spikes.
//
// Prints each estimate with its standard error next to the truth. Exits 1 when
// an estimate is off by more than 5 % or a fit did not converge.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/markov_chain.h"
#include "mjls/identification.h"

namespace {

namespace hri = mjls::hri;
namespace id = mjls::identification;

constexpr double kRelativeTolerance = 0.05;

bool Report(const char* name, double estimate, double std_error, double truth) {
  const double relative_error = std::abs(estimate / truth - 1.0);
  std::printf("  %s = %-10.5g ± %-9.2g (truth %-6g, error %5.2f %%)\n", name, estimate, std_error,
              truth, 100.0 * relative_error);
  return relative_error < kRelativeTolerance;
}

}  // namespace

int main() {
  // Identification uses only the load side of the robot: J_plat [kg·m²],
  // C_plat [N·m·s/rad] and the lever arm 𝒥 [m] (τ = 𝒥 F_s).
  hri::RobotParameters robot;
  robot.J_plat = 0.05;
  robot.C_plat = 0.5;
  robot.jacobian = 0.1;
  const std::vector<hri::HumanParameters> truth = {{0.08, 5.0, 200.0},   // active
                                                   {0.02, 0.5, 20.0}};   // passive
  // `transition` is the chain per sample step (2 ms here). The paper's
  // [0.6 0.4; 0.4 0.6] per step switches every few milliseconds; a person stays
  // in a mode for seconds: the chain with its jumps and a mean dwell of 2 s.
  Eigen::MatrixXd jumps(2, 2);
  jumps << 0.6, 0.4,
           0.4, 0.6;
  const Eigen::MatrixXd transition = mjls::core::PerStepChain(jumps, Eigen::Vector2d(2.0, 2.0), 0.002);

  id::SyntheticLogOptions log_options;
  log_options.duration = 30.0;                               // s
  log_options.seed = 7;
  log_options.encoder_resolution = 2.0 * M_PI / 16384.0;     // rad per count
  log_options.force_noise = 1.0;                             // N
  log_options.outlier_rate = 0.005;
  const id::ExperimentLog log = id::SimulateLog(robot, truth, transition, log_options);
  std::printf("simulated log: %zu samples of t, mode, phi_l, F_s\n", log.size());

  // Defaults: equation-error start, output-error fit with a Huber loss, spike
  // repair and HAC standard errors. Bad input throws std::invalid_argument.
  const id::IdentificationResult result = id::Identify({log}, robot);
  bool ok = result.modes.size() == truth.size();
  for (const id::ModeEstimate& m : result.modes) {
    const hri::HumanParameters& t = truth[m.mode - 1];
    std::printf("mode %d: %d samples in %d segments, %s, NRMSE %.3g\n", m.mode, m.samples,
                m.segments, m.converged ? "converged" : "NOT converged", m.nrmse);
    ok &= m.converged;
    ok &= Report("J_h [kg·m²]    ", m.estimate.J_h, m.std_error[0], t.J_h);
    ok &= Report("C_h [N·m·s/rad]", m.estimate.C_h, m.std_error[1], t.C_h);
    ok &= Report("K_h [N·m/rad]  ", m.estimate.K_h, m.std_error[2], t.K_h);
  }
  for (const std::string& warning : result.warnings) std::printf("warning: %s\n", warning.c_str());
  if (!ok) std::fprintf(stderr, "identify_simulated: check failed\n");
  return ok ? 0 : 1;
}
