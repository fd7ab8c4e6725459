#include "mjls/core/robust_regulator.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "matrix_checks.h"
#include "recursion_driver.h"

namespace mjls::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The per-mode constants of the block matrix: F̂, B̂, Î, W and the identity
// blocks do not change along the recursion; only Ψ⁻¹ does.
struct ModeBlocks {
  Eigen::MatrixXd F_hat, B_hat, I_hat, W, Q_inv, R_inv;
  double lambda = 0.0;
};

ModeBlocks MakeModeBlocks(const JumpLinearSystem& system, const QuadraticWeights& weights,
                          const RobustOptions& options, int i) {
  const Eigen::Index n = system.num_states();
  const ModeUncertainty& u = system.uncertainty(i);
  const double mu = options.mu;
  ModeBlocks b;
  b.Q_inv = weights.Q(i).llt().solve(Eigen::MatrixXd::Identity(n, n));
  b.R_inv = weights.R(i).llt().solve(
      Eigen::MatrixXd::Identity(system.num_inputs(), system.num_inputs()));
  // λ_i = (1 + α)||μ HᵀH||₂. Where H = 0 the penalty λ‖E_F x + E_B u‖² is
  // absent: drop the uncertainty rows (λ⁻¹ would be infinite).
  const double hth = (u.H.transpose() * u.H).operatorNorm();
  const bool has_rows = hth > 0.0;
  const Eigen::Index l = has_rows ? u.E_F.rows() : 0;
  b.lambda = !has_rows ? 0.0 : (std::isinf(mu) ? kInf : (1.0 + options.alpha) * mu * hth);
  b.F_hat.resize(n + l, n);
  b.B_hat.resize(n + l, system.num_inputs());
  b.I_hat = Eigen::MatrixXd::Zero(n + l, n);
  b.I_hat.topRows(n).setIdentity();
  b.F_hat.topRows(n) = system.F(i);
  b.B_hat.topRows(n) = system.B(i);
  if (has_rows) {
    b.F_hat.bottomRows(l) = u.E_F;
    b.B_hat.bottomRows(l) = u.E_B;
  }
  // W = blkdiag(μ⁻¹I − λ⁻¹HHᵀ, λ⁻¹I_l); the exact limit μ → ∞ gives W = 0.
  b.W = Eigen::MatrixXd::Zero(n + l, n + l);
  if (!std::isinf(mu)) {
    b.W.topLeftCorner(n, n) = Eigen::MatrixXd::Identity(n, n) / mu;
    if (has_rows) {
      b.W.topLeftCorner(n, n) -= u.H * u.H.transpose() / b.lambda;
      b.W.bottomRightCorner(l, l) = Eigen::MatrixXd::Identity(l, l) / b.lambda;
    }
  }
  return b;
}

// Solves the block system of DESIGN.md for one mode:
//   M = [Ψ⁻¹ 0 0 0 I 0; 0 R⁻¹ 0 0 0 I; 0 0 Q⁻¹ 0 0 0;
//        0 0 0 W Î −B̂; I 0 0 Îᵀ 0 0; 0 I 0 −B̂ᵀ 0 0],
//   rhs = [0; 0; −I; F̂; 0; 0],
// with block sizes n, m, n, n+l, n, m. Returns the reciprocal condition estimate.
double SolveModeBlocks(const ModeBlocks& b, const Eigen::MatrixXd& Psi, Eigen::MatrixXd* K,
                       Eigen::MatrixXd* L, Eigen::MatrixXd* P) {
  const Eigen::Index n = b.F_hat.cols();
  const Eigen::Index m = b.B_hat.cols();
  const Eigen::Index nl = b.F_hat.rows();
  const Eigen::Index o1 = 0, o2 = n, o3 = n + m, o4 = 2 * n + m, o5 = 3 * n + m + (nl - n),
                     o6 = o5 + n;
  const Eigen::Index size = o6 + m;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(size, size);
  Eigen::LLT<Eigen::MatrixXd> psi_llt(Psi);
  M.block(o1, o1, n, n) = psi_llt.solve(Eigen::MatrixXd::Identity(n, n));
  M.block(o1, o5, n, n).setIdentity();
  M.block(o2, o2, m, m) = b.R_inv;
  M.block(o2, o6, m, m).setIdentity();
  M.block(o3, o3, n, n) = b.Q_inv;
  M.block(o4, o4, nl, nl) = b.W;
  M.block(o4, o5, nl, n) = b.I_hat;
  M.block(o4, o6, nl, m) = -b.B_hat;
  M.block(o5, o1, n, n).setIdentity();
  M.block(o5, o4, n, nl) = b.I_hat.transpose();
  M.block(o6, o2, m, m).setIdentity();
  M.block(o6, o4, m, nl) = -b.B_hat.transpose();
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size, n);
  rhs.block(o3, 0, n, n) = -Eigen::MatrixXd::Identity(n, n);
  rhs.block(o4, 0, nl, n) = b.F_hat;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(M);
  const Eigen::MatrixXd X = lu.solve(rhs);
  *L = X.block(o5, 0, n, n);
  *K = X.block(o6, 0, m, n);
  const Eigen::MatrixXd next = -X.block(o3, 0, n, n) + b.F_hat.transpose() * X.block(o4, 0, nl, n);
  *P = 0.5 * (next + next.transpose());
  return lu.rcond();
}

}  // namespace

bool RobustOptions::IsValid(std::string* why) const {
  if (!(mu > 0.0)) {
    if (why != nullptr) *why = "mu: expected a positive number or .inf";
    return false;
  }
  if (!(alpha > 0.0) || !std::isfinite(alpha)) {
    if (why != nullptr) *why = "alpha: expected a positive finite number";
    return false;
  }
  return recursion.IsValid(why);
}

RobustResult SolveRobustRecursion(const JumpLinearSystem& system, const QuadraticWeights& weights,
                                  const std::vector<Eigen::MatrixXd>& terminal,
                                  const RobustOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  if (!system.has_uncertainty())
    throw std::invalid_argument(
        "modes: the robust regulator needs H, E_F and E_B for every mode");
  weights.CheckCompatible(system);
  weights.CheckQPositiveDefinite();
  const int s = system.num_modes();
  internal::CheckCount(terminal.size(), s, "terminal");
  for (int i = 0; i < s; ++i)
    internal::CheckSymmetricMatrix(terminal[i], internal::OfMode("terminal", i), system.num_states(),
                                   internal::Definiteness::kDefinite, "the robust regulator uses Ψ⁻¹");

  std::vector<ModeBlocks> blocks;
  for (int i = 0; i < s; ++i) blocks.push_back(MakeModeBlocks(system, weights, options, i));

  RobustResult result;
  // L of the latest step and of the one before: the driver's last call is the
  // residual evaluation, so the returned gains come with L_previous.
  std::vector<Eigen::MatrixXd> L_latest(s), L_previous(s);
  double min_rcond = 1.0;
  const internal::BackwardStep step = [&](const std::vector<Eigen::MatrixXd>& P_next,
                                          std::vector<Eigen::MatrixXd>* K,
                                          std::vector<Eigen::MatrixXd>* P) {
    K->resize(s);
    P->resize(s);
    std::swap(L_previous, L_latest);
    for (int i = 0; i < s; ++i) {
      const Eigen::MatrixXd Psi = internal::CoupledCost(system.chain(), P_next, i);
      min_rcond =
          std::min(min_rcond, SolveModeBlocks(blocks[i], Psi, &(*K)[i], &L_latest[i], &(*P)[i]));
    }
  };
  internal::RunBackwardRecursion(step, terminal, options.recursion, &result);
  if (!result.K.empty()) result.L = L_previous;
  result.min_rcond = min_rcond;
  for (const auto& b : blocks) result.lambda.push_back(b.lambda);
  if (min_rcond < options.rcond_warning) {
    std::ostringstream os;
    os << "robust regulator: block matrix ill-conditioned (estimated reciprocal condition "
       << min_rcond << " < " << options.rcond_warning << "); gains may be inaccurate";
    result.warnings.push_back(os.str());
  }
  return result;
}

}  // namespace mjls::core

