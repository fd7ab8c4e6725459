// `mjls design` against an independent implementation of the same recursions
// on random problems (2–4 modes, 2–5 states, 1–3 inputs, open-loop unstable
// modes), both methods, 1e-8 relative. The reference below is written from the
// equations directly (explicit inverses, eq. (5) as printed, the whole RR block
// matrix inverted), sharing no code with mjls::core.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_utils.h"

namespace mjls {
namespace {

struct Mode {
  Eigen::MatrixXd F, B, Q, R, H, EF, EB;
};
struct Problem {
  Eigen::MatrixXd P;
  std::vector<Mode> modes;
  int horizon = 0;
  double mu = 0.0, alpha = 0.5;
};

// Eqs. (4)–(6), literally.
std::vector<Eigen::MatrixXd> ReferenceLqr(const Problem& p) {
  const int s = static_cast<int>(p.modes.size());
  const int n = static_cast<int>(p.modes[0].F.rows());
  std::vector<Eigen::MatrixXd> X(s, Eigen::MatrixXd::Identity(n, n)), K(s);
  for (int k = 0; k < p.horizon; ++k) {
    std::vector<Eigen::MatrixXd> next(s);
    for (int i = 0; i < s; ++i) {
      const Mode& m = p.modes[i];
      Eigen::MatrixXd Psi = Eigen::MatrixXd::Zero(n, n);
      for (int j = 0; j < s; ++j) Psi += X[j] * p.P(i, j);
      const Eigen::MatrixXd Sinv = (m.R + m.B.transpose() * Psi * m.B).inverse();
      next[i] = m.F.transpose() * (Psi - Psi * m.B * Sinv * m.B.transpose() * Psi) * m.F + m.Q;
      K[i] = -Sinv * m.B.transpose() * Psi * m.F;
    }
    X = next;
  }
  return K;
}

// Cerri & Terra's block system, with the full matrix inverted explicitly.
std::vector<Eigen::MatrixXd> ReferenceRobust(const Problem& p) {
  const int s = static_cast<int>(p.modes.size());
  const int n = static_cast<int>(p.modes[0].F.rows());
  const int m = static_cast<int>(p.modes[0].B.cols());
  std::vector<Eigen::MatrixXd> X(s, Eigen::MatrixXd::Identity(n, n)), K(s);
  for (int k = 0; k < p.horizon; ++k) {
    std::vector<Eigen::MatrixXd> next(s);
    for (int i = 0; i < s; ++i) {
      const Mode& md = p.modes[i];
      const int l = static_cast<int>(md.EF.rows());
      Eigen::MatrixXd Psi = Eigen::MatrixXd::Zero(n, n);
      for (int j = 0; j < s; ++j) Psi += X[j] * p.P(i, j);
      // λ = (1 + α)||μHᵀH||₂ (largest singular value).
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(p.mu * md.H.transpose() * md.H);
      const double lam = (1 + p.alpha) * svd.singularValues()(0);
      Eigen::MatrixXd Fh(n + l, n), Bh(n + l, m), Ih = Eigen::MatrixXd::Zero(n + l, n);
      Fh << md.F, md.EF;
      Bh << md.B, md.EB;
      Ih.topRows(n).setIdentity();
      Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n + l, n + l);
      W.topLeftCorner(n, n) = Eigen::MatrixXd::Identity(n, n) / p.mu - md.H * md.H.transpose() / lam;
      W.bottomRightCorner(l, l) = Eigen::MatrixXd::Identity(l, l) / lam;
      const int N = n + m + n + (n + l) + n + m;
      Eigen::MatrixXd M = Eigen::MatrixXd::Zero(N, N), rhs = Eigen::MatrixXd::Zero(N, n);
      const int r1 = 0, r2 = n, r3 = n + m, r4 = 2 * n + m, r5 = 3 * n + m + l, r6 = 4 * n + m + l;
      M.block(r1, r1, n, n) = Psi.inverse();
      M.block(r1, r5, n, n) = Eigen::MatrixXd::Identity(n, n);
      M.block(r2, r2, m, m) = md.R.inverse();
      M.block(r2, r6, m, m) = Eigen::MatrixXd::Identity(m, m);
      M.block(r3, r3, n, n) = md.Q.inverse();
      M.block(r4, r4, n + l, n + l) = W;
      M.block(r4, r5, n + l, n) = Ih;
      M.block(r4, r6, n + l, m) = -Bh;
      M.block(r5, r1, n, n) = Eigen::MatrixXd::Identity(n, n);
      M.block(r5, r4, n, n + l) = Ih.transpose();
      M.block(r6, r2, m, m) = Eigen::MatrixXd::Identity(m, m);
      M.block(r6, r4, m, n + l) = -Bh.transpose();
      rhs.block(r3, 0, n, n) = -Eigen::MatrixXd::Identity(n, n);
      rhs.block(r4, 0, n + l, n) = Fh;
      const Eigen::MatrixXd Xs = M.inverse() * rhs;
      K[i] = Xs.block(r6, 0, m, n);
      next[i] = -Xs.block(r3, 0, n, n) + Fh.transpose() * Xs.block(r4, 0, n + l, n);
    }
    X = next;
  }
  return K;
}

Problem RandomProblem(std::mt19937_64& rng, int s, int n, int m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random = [&](int r, int c) { return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return u(rng); })); };
  Problem p;
  p.P = random(s, s).cwiseAbs() + Eigen::MatrixXd::Constant(s, s, 0.05);
  for (int i = 0; i < s; ++i) p.P.row(i) /= p.P.row(i).sum();
  for (int i = 0; i < s; ++i) {
    Mode md;
    md.F = random(n, n);
    // Make mode 1 open-loop unstable: spectral radius 1.3.
    if (i == 0) md.F *= 1.3 / md.F.eigenvalues().cwiseAbs().maxCoeff();
    md.B = random(n, m);
    const Eigen::MatrixXd q = random(n, n);
    md.Q = q * q.transpose() + 0.2 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd r = random(m, m);
    md.R = r * r.transpose() + 0.5 * Eigen::MatrixXd::Identity(m, m);
    const int q_cols = 1 + static_cast<int>(rng() % 2), l = 1 + static_cast<int>(rng() % 2);
    md.H = random(n, q_cols);
    md.EF = 0.2 * random(l, n);
    md.EB = 0.2 * random(l, m);
    p.modes.push_back(md);
  }
  p.horizon = 150;
  p.mu = (rng() % 2) ? 1e2 : 1e4;
  return p;
}

void EmitMatrix(std::ostream& os, const Eigen::MatrixXd& M) {
  os << "[";
  for (int r = 0; r < M.rows(); ++r) {
    os << (r ? ", " : "") << "[";
    for (int c = 0; c < M.cols(); ++c) os << (c ? ", " : "") << M(r, c);
    os << "]";
  }
  os << "]";
}

std::string ToYaml(const Problem& p) {
  std::ostringstream os;
  os.precision(17);
  os << "transition: ";
  EmitMatrix(os, p.P);
  os << "\nmodes:\n";
  for (const Mode& m : p.modes) {
    os << "  - F: ";
    EmitMatrix(os, m.F);
    os << "\n    B: ";
    EmitMatrix(os, m.B);
    os << "\n    Q: ";
    EmitMatrix(os, m.Q);
    os << "\n    R: ";
    EmitMatrix(os, m.R);
    os << "\n    H: ";
    EmitMatrix(os, m.H);
    os << "\n    E_F: ";
    EmitMatrix(os, m.EF);
    os << "\n    E_B: ";
    EmitMatrix(os, m.EB);
    os << "\n";
  }
  os << "terminal: 1.0\nhorizon: " << p.horizon << "\ntolerance: 0\nrobust: {mu: " << p.mu
     << ", alpha: " << p.alpha << "}\n";
  return os.str();
}

double MaxRelativeError(const Eigen::MatrixXd& ours, const Eigen::MatrixXd& ref) {
  return (ours - ref).cwiseAbs().maxCoeff() / std::max(1e-12, ref.cwiseAbs().maxCoeff());
}

Eigen::MatrixXd FromJson(const nlohmann::json& rows) {
  Eigen::MatrixXd M(rows.size(), rows[0].size());
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c) M(r, c) = rows[r][c].get<double>();
  return M;
}

constexpr double kAgreement = 1e-8;

class DesignCrossCheckTest : public test::TempDirTest {
 protected:
  DesignCrossCheckTest() : TempDirTest("cross_check") {}
};

TEST_F(DesignCrossCheckTest, AgreesWithIndependentImplementation) {
  std::mt19937_64 rng(20261214);
  int compared = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int s = 2 + trial % 3, n = 2 + trial % 4, m = 1 + (trial / 4) % 3;
    const Problem p = RandomProblem(rng, s, n, std::min(m, n));
    const std::string yaml = Path("p" + std::to_string(trial) + ".yaml");
    std::ofstream(yaml) << ToYaml(p);
    for (const std::string method : {"lqr", "rr"}) {
      const std::string json = Path("o" + std::to_string(trial) + method + ".json");
      const auto r = test::RunMjls("design " + yaml + " --method " + method + " --json " + json);
      // 0 (stabilizing) or 3 (finite-horizon gains that do not stabilize): both write the gains.
      ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.output;
      std::ifstream in(json);
      const nlohmann::json j = nlohmann::json::parse(in);
      const auto ref = method == "lqr" ? ReferenceLqr(p) : ReferenceRobust(p);
      for (int i = 0; i < s; ++i) {
        const Eigen::MatrixXd K = FromJson(j["modes"][i]["K"]);
        EXPECT_LT(MaxRelativeError(K, ref[i]), kAgreement)
            << method << " trial " << trial << " mode " << i << "\nours\n" << K << "\nreference\n" << ref[i];
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 24);
}

}  // namespace
}  // namespace mjls
