#pragma once

// The cross-check case of docs/DESIGN.md (n = 3, m = 1, two modes), shared by
// the RR tests and the core benchmarks. Q = I, R = 0.5, P = [0.6 0.4; 0.4 0.6],
// H = e3, E_F = [0 0 0.05], E_B = 0.1.

#include <Eigen/Dense>

#include "mjls/core/jump_linear_system.h"

namespace mjls::test {

inline core::JumpLinearSystem CrossCheckSystem() {
  Eigen::MatrixXd P(2, 2);
  P << 0.6, 0.4, 0.4, 0.6;
  Eigen::MatrixXd F1(3, 3), F2(3, 3), B1(3, 1), B2(3, 1);
  F1 << 0.9, 0.1, 0, 0, 0.8, 0.2, 0.1, 0, 1.01;
  F2 << 1.02, 0, 0.1, 0.1, 0.7, 0, 0, 0.2, 0.95;
  B1 << 0, 0.5, 1;
  B2 << 0.3, 0, 1;
  const core::ModeUncertainty u{Eigen::Vector3d(0, 0, 1), Eigen::RowVector3d(0, 0, 0.05),
                                Eigen::MatrixXd::Constant(1, 1, 0.1)};
  return core::JumpLinearSystem(core::MarkovChain(P), {F1, F2}, {B1, B2}, {u, u});
}

inline core::QuadraticWeights CrossCheckWeights() {
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 0.5);
  return core::QuadraticWeights({Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(3, 3)}, {R, R});
}

}  // namespace mjls::test
