#pragma once

// Shared by the identification tests: the robot constants of
// scenarios/identification_example.yaml, the human modes of the paper's
// Table 1 and its Table 2 chain, and the noisy switching logs of the
// unlabeled tests.

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "mjls/hri/srpar.h"
#include "mjls/identification/synthetic.h"

namespace mjls::identification {

/// A robot with only the load side set: all identification uses.
inline hri::RobotParameters LoadSideRobot(double J_plat, double C_plat, double jacobian) {
  hri::RobotParameters robot;
  robot.J_plat = J_plat;
  robot.C_plat = C_plat;
  robot.jacobian = jacobian;
  return robot;
}

inline const hri::RobotParameters kRobot = LoadSideRobot(0.05, 0.5, 0.1);
inline const std::vector<hri::HumanParameters> kHuman = {{0.08, 5.0, 200.0}, {0.02, 0.5, 20.0}};

// Always switch at the end of a dwell: a semi-Markov chain with mean dwell
// (segment_min + segment_max) / 2.
inline Eigen::MatrixXd AlwaysSwitch(int s) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Constant(s, s, 1.0 / (s - 1));
  P.diagonal().setZero();
  return P;
}

// Logs of dwell segments (uniform in [segment_min, segment_max]), the
// generator's readable time scale that the tests below were written for; the
// per-step chain is tested in synthetic_test.
inline SyntheticLogOptions Segments() {
  SyntheticLogOptions o;
  o.switching = ModeSwitching::kSegments;
  return o;
}

// A noisy log for the unlabeled tests: dwell 0.8-3 s, a 16384-count encoder,
// 1 N force noise, 0.5 % force spikes.
inline SyntheticLogOptions Noisy(std::uint64_t seed, double duration) {
  SyntheticLogOptions o = Segments();
  o.duration = duration;
  o.seed = seed;
  o.segment_min = 0.8;
  o.segment_max = 3.0;
  o.encoder_resolution = 2.0 * M_PI / 16384;
  o.force_noise = 1.0;
  o.outlier_rate = 0.005;
  return o;
}

inline Eigen::MatrixXd Chain() {
  Eigen::MatrixXd P(2, 2);
  P << 0.6, 0.4, 0.4, 0.6;
  return P;
}

}  // namespace mjls::identification
