#pragma once

// Shared by the identification tests: the robot constants of
// scenarios/identification_example.yaml, the human modes of the paper's
// Table 1 and its Table 2 chain.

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

inline Eigen::MatrixXd Chain() {
  Eigen::MatrixXd P(2, 2);
  P << 0.6, 0.4, 0.4, 0.6;
  return P;
}

}  // namespace mjls::identification
