#pragma once

// Shared by the identification tests: the robot constants of
// scenarios/identification_example.yaml, the human modes of the paper's
// Table 1 and its Table 2 chain.

#include <vector>

#include <Eigen/Dense>

#include "mjls/identification/synthetic.h"

namespace mjls::identification {

inline const RobotConstants kRobot{0.05, 0.5, 0.1};
inline const std::vector<HumanParameters> kHuman = {{0.08, 5.0, 200.0}, {0.02, 0.5, 20.0}};

inline Eigen::MatrixXd Chain() {
  Eigen::MatrixXd P(2, 2);
  P << 0.6, 0.4, 0.4, 0.6;
  return P;
}

}  // namespace mjls::identification
