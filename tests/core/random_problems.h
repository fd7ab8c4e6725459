#pragma once

// Random problems shared by the core tests. The order of the draws is part of
// each helper: changing it changes the sample every test using it sees.

#include <random>
#include <vector>

#include <Eigen/Dense>

#include "mjls/core/jump_linear_system.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/riccati.h"

namespace mjls::test {

/// A random s-state chain with every probability at least 0.05 before the
/// rows are normalized.
inline core::MarkovChain RandomChain(int s, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.05, 1.0);
  Eigen::MatrixXd P(s, s);
  for (int i = 0; i < s; ++i) {
    for (int j = 0; j < s; ++j) P(i, j) = u(*rng);
    P.row(i) /= P.row(i).sum();
  }
  return core::MarkovChain(P);
}

struct RandomControlProblem {
  core::JumpLinearSystem system;
  core::QuadraticWeights weights;
};

/// How RandomProblem draws F_i, Q_i and R_i.
struct RandomProblemShape {
  double f_scale = 1.2;       // F_i = f_scale · U(−1, 1): open-loop unstable modes
  bool singular_q = false;    // Q_i = q qᵀ with q n×(n−1) (a zero direction), else q qᵀ + 0.1 I
  double r_shift = 0.5;       // R_i = r rᵀ + r_shift · I
};

/// A random s-mode problem with n states and m inputs.
inline RandomControlProblem RandomProblem(int s, int n, int m, std::mt19937_64& rng,
                                          const RandomProblemShape& shape = {}) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random = [&](int r, int c) { return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return u(rng); })); };
  Eigen::MatrixXd P = random(s, s).cwiseAbs() + Eigen::MatrixXd::Constant(s, s, 0.05);
  for (int i = 0; i < s; ++i) P.row(i) /= P.row(i).sum();
  std::vector<Eigen::MatrixXd> F, B, Q, R;
  for (int i = 0; i < s; ++i) {
    F.push_back(shape.f_scale * random(n, n));
    B.push_back(random(n, m));
    if (shape.singular_q) {
      const Eigen::MatrixXd q = random(n, n - 1);
      Q.push_back(q * q.transpose());
    } else {
      const Eigen::MatrixXd q = random(n, n);
      Q.push_back(q * q.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n));
    }
    const Eigen::MatrixXd r = random(m, m);
    R.push_back(r * r.transpose() + shape.r_shift * Eigen::MatrixXd::Identity(m, m));
  }
  return {core::JumpLinearSystem(core::MarkovChain(P), F, B), core::QuadraticWeights(Q, R)};
}

}  // namespace mjls::test
