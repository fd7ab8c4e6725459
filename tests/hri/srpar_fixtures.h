#pragma once

// The paper's problem with our robot estimates, shared by tests and benchmarks:
// the robot of scenarios/srpar_paper.yaml (fixed here, so tests do not move
// when the scenario is edited), Table 1 humans and Table 2 chain.

#include <vector>

#include <Eigen/Dense>

#include "mjls/hri/scenario.h"
#include "mjls/hri/srpar.h"

namespace mjls::test {

/// Our plausible estimates for a ball-screw linear SEA ankle platform.
inline hri::RobotParameters EstimatedRobot() {
  hri::RobotParameters r;
  r.K_s = 2.0e5;
  r.jacobian = 0.1;
  r.J_plat = 0.05;
  r.C_plat = 0.5;
  r.J_m = 1.8e-5;
  r.C_m = 1.0e-5;
  r.J_p = 1.0e-6;
  r.C_p = 0.0;
  r.N_p = 1.0;
  r.rho = 1256.6;
  return r;
}

/// Paper Table 1: active (θ = 1) and passive (θ = 2) ankle.
inline std::vector<hri::HumanParameters> PaperHumans() {
  return {{0.08, 5.0, 200.0}, {0.02, 0.5, 20.0}};
}

/// Paper Table 2.
inline Eigen::MatrixXd PaperTransition() {
  Eigen::MatrixXd P(2, 2);
  P << 0.6, 0.4, 0.4, 0.6;
  return P;
}

/// The values of scenarios/srpar_paper.yaml (our robot estimates, Tables 1-2,
/// our RR choices, the Section 6 study), fixed here so tests do not move when
/// the file is edited. Validated.
inline hri::Scenario PaperScenario() {
  hri::Scenario sc;
  sc.sample_time = 0.002;
  sc.robot = EstimatedRobot();
  sc.human_modes = PaperHumans();
  sc.transition = PaperTransition();
  sc.lqr.Q_diag = {Eigen::Vector4d(1.0, 250.0, 1.0, 10.0e6)};
  sc.lqr.R = {0.5};
  sc.lqr.terminal = 1e10;
  sc.lqr.horizon = 2500;
  sc.rr.mu = 1e12;
  sc.rr.alpha = 0.5;
  sc.rr.derived = true;
  sc.impedance = {50.0, 1.0, 0.03, hri::ReferenceConversion::kForce};
  sc.robustness.seed = 20240601;
  sc.simulation.options.impedance = sc.impedance;
  sc.simulation.options.human_amplitude = {2.0, 0.0};
  sc.Validate();
  return sc;
}

}  // namespace mjls::test
