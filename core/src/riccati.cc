#include "mjls/core/riccati.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "mjls/core/stability.h"
#include "recursion_driver.h"

namespace mjls::core {
namespace {

void CheckTerminal(const JumpLinearSystem& system, const std::vector<Eigen::MatrixXd>& terminal) {
  if (static_cast<int>(terminal.size()) != system.num_modes())
    throw std::invalid_argument("terminal: expected one matrix per mode (" +
                                std::to_string(system.num_modes()) + "), got " +
                                std::to_string(terminal.size()));
  const Eigen::Index n = system.num_states();
  for (int i = 0; i < system.num_modes(); ++i) {
    const Eigen::MatrixXd& P = terminal[i];
    const std::string where = "terminal of mode " + std::to_string(i + 1);
    if (P.rows() != n || P.cols() != n)
      throw std::invalid_argument(where + ": expected " + std::to_string(n) + "x" +
                                  std::to_string(n));
    if (!P.allFinite()) throw std::invalid_argument(where + ": expected finite entries");
    const double scale = std::max(1.0, P.cwiseAbs().maxCoeff());
    if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-10 * scale)
      throw std::invalid_argument(where + ": expected a symmetric matrix");
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(P, Eigen::EigenvaluesOnly);
    if (eig.eigenvalues().minCoeff() < -1e-12 * scale)
      throw std::invalid_argument(where + ": expected positive semidefinite");
  }
}

// One LQR-DMJLS step for mode i from Ψ_i, in the Joseph form
// P_i = (F+BK)ᵀΨ(F+BK) + KᵀRK + Q, algebraically equal to eq. (5) at the
// optimal K and free of the cancellation in FᵀΨF − FᵀΨB S⁻¹ BᵀΨF when Ψ is
// large (P(N) = 10¹⁰ I in the paper).
void LqrModeStep(const Eigen::MatrixXd& F, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                 const Eigen::MatrixXd& R, const Eigen::MatrixXd& Psi, Eigen::MatrixXd* K,
                 Eigen::MatrixXd* P) {
  const Eigen::MatrixXd PsiB = Psi * B;
  const Eigen::MatrixXd S = R + B.transpose() * PsiB;
  *K = -S.llt().solve(PsiB.transpose() * F);
  const Eigen::MatrixXd A = F + B * (*K);
  Eigen::MatrixXd next = A.transpose() * Psi * A + K->transpose() * R * (*K) + Q;
  *P = 0.5 * (next + next.transpose());
}

internal::BackwardStep MakeLqrStep(const JumpLinearSystem& system,
                                   const QuadraticWeights& weights) {
  return [&system, &weights](const std::vector<Eigen::MatrixXd>& P_next,
                             std::vector<Eigen::MatrixXd>* K, std::vector<Eigen::MatrixXd>* P) {
    const int s = system.num_modes();
    K->resize(s);
    P->resize(s);
    for (int i = 0; i < s; ++i) {
      const Eigen::MatrixXd Psi = internal::CoupledCost(system.chain(), P_next, i);
      LqrModeStep(system.F(i), system.B(i), weights.Q(i), weights.R(i), Psi, &(*K)[i], &(*P)[i]);
    }
  };
}

}  // namespace

bool RecursionOptions::IsValid(std::string* why) const {
  if (max_iterations < 1) {
    *why = "horizon: expected at least 1 step, got " + std::to_string(max_iterations);
    return false;
  }
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) {
    *why = "tolerance: expected a finite number >= 0";
    return false;
  }
  if (!(divergence_bound > 0.0)) {
    *why = "divergence_bound: expected a positive number";
    return false;
  }
  return true;
}

bool CoupledRiccatiOptions::IsValid(std::string* why) const {
  if (max_iterations < 1 || max_warmup_iterations < 1) {
    *why = "max_iterations: expected at least 1";
    return false;
  }
  if (!(tolerance > 0.0)) {
    *why = "tolerance: expected a positive number";
    return false;
  }
  if (!(stability_tolerance >= 0.0)) {
    *why = "stability_tolerance: expected a number >= 0";
    return false;
  }
  return true;
}

std::vector<Eigen::MatrixXd> ScaledIdentityTerminal(const JumpLinearSystem& system,
                                                    double scale) {
  return std::vector<Eigen::MatrixXd>(
      system.num_modes(), scale * Eigen::MatrixXd::Identity(system.num_states(), system.num_states()));
}

RecursionResult SolveLqrRecursion(const JumpLinearSystem& system, const QuadraticWeights& weights,
                                  const std::vector<Eigen::MatrixXd>& terminal,
                                  const RecursionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  weights.CheckCompatible(system);
  CheckTerminal(system, terminal);
  RecursionResult result;
  internal::RunBackwardRecursion(MakeLqrStep(system, weights), terminal, options, &result);
  return result;
}

double LqrRiccatiResidual(const JumpLinearSystem& system, const QuadraticWeights& weights,
                          const std::vector<Eigen::MatrixXd>& P) {
  return internal::FixedPointResidual(MakeLqrStep(system, weights), P);
}

std::vector<Eigen::MatrixXd> SolveCoupledLyapunov(const MarkovChain& chain,
                                                  const std::vector<Eigen::MatrixXd>& A,
                                                  const std::vector<Eigen::MatrixXd>& W) {
  const int s = chain.num_modes();
  const Eigen::Index n = A[0].rows();
  const Eigen::Index n2 = n * n;
  // vec(A_iᵀ P_j A_i) = (A_iᵀ ⊗ A_iᵀ) vec(P_j): block (i, j) of the operator
  // is p_ij (A_iᵀ ⊗ A_iᵀ); solve (I − 𝓛) vec(P) = vec(W).
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(s * n2, s * n2);
  Eigen::VectorXd rhs(s * n2);
  for (int i = 0; i < s; ++i) {
    const Eigen::MatrixXd At = A[i].transpose();
    Eigen::MatrixXd kron(n2, n2);
    for (Eigen::Index r = 0; r < n; ++r)
      for (Eigen::Index c = 0; c < n; ++c) kron.block(r * n, c * n, n, n) = At(r, c) * At;
    for (int j = 0; j < s; ++j) M.block(i * n2, j * n2, n2, n2) -= chain.p(i, j) * kron;
    rhs.segment(i * n2, n2) = Eigen::Map<const Eigen::VectorXd>(W[i].data(), n2);
  }
  const Eigen::VectorXd x = M.partialPivLu().solve(rhs);
  std::vector<Eigen::MatrixXd> P(s);
  for (int i = 0; i < s; ++i) {
    P[i] = Eigen::Map<const Eigen::MatrixXd>(x.data() + i * n2, n, n);
    P[i] = 0.5 * (P[i] + P[i].transpose()).eval();
  }
  return P;
}

CoupledRiccatiResult SolveCoupledRiccati(const JumpLinearSystem& system,
                                         const QuadraticWeights& weights,
                                         const CoupledRiccatiOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  weights.CheckCompatible(system);
  const int s = system.num_modes();
  const internal::BackwardStep step = MakeLqrStep(system, weights);
  CoupledRiccatiResult result;

  // Warm-up: value iteration from P = Q until the gains stabilize in the mean
  // square sense (they do for a stabilizable, detectable problem).
  std::vector<Eigen::MatrixXd> P(s), K;
  for (int i = 0; i < s; ++i) P[i] = weights.Q(i);
  bool stabilizing = false;
  for (int k = 0; k < options.max_warmup_iterations; ++k) {
    std::vector<Eigen::MatrixXd> P_new;
    step(P, &K, &P_new);
    result.warmup_iterations = k + 1;
    P = std::move(P_new);
    bool finite = true;
    for (int i = 0; i < s; ++i) finite = finite && P[i].allFinite() && K[i].allFinite();
    if (!finite) break;
    // Checking is an eigenvalue problem of size s·n(n+1)/2: every step early
    // on, then every 10th.
    if (k < 50 || k % 10 == 0) {
      const double radius = MeanSquareRadius(system.chain(), ClosedLoop(system, K));
      if (radius < 1.0 - options.stability_tolerance) {
        stabilizing = true;
        break;
      }
    }
  }
  if (!stabilizing) {
    result.termination = Termination::kNotStabilizing;
    result.message = "no mean-square stabilizing gain found by " +
                     std::to_string(result.warmup_iterations) +
                     " value-iteration steps: the system may not be stabilizable";
    result.K = K;
    result.P = P;
    result.mss_radius = K.empty() ? std::numeric_limits<double>::infinity()
                                  : MeanSquareRadius(system.chain(), ClosedLoop(system, K));
    result.residual = internal::FixedPointResidual(step, P);
    return result;
  }

  // Newton–Kleinman: each step one coupled Lyapunov solve.
  for (int k = 0; k < options.max_iterations; ++k) {
    const std::vector<Eigen::MatrixXd> A = ClosedLoop(system, K);
    std::vector<Eigen::MatrixXd> W(s);
    for (int i = 0; i < s; ++i) W[i] = weights.Q(i) + K[i].transpose() * weights.R(i) * K[i];
    std::vector<Eigen::MatrixXd> P_new = SolveCoupledLyapunov(system.chain(), A, W);
    result.iterations = k + 1;
    const double change = internal::MaxRelativeChange(P_new, P);
    P = std::move(P_new);
    std::vector<Eigen::MatrixXd> unused;
    step(P, &K, &unused);  // K ← −S⁻¹BᵀΨF at the new P
    if (change < options.tolerance) {
      result.termination = Termination::kConverged;
      break;
    }
  }
  result.K = K;
  result.P = P;
  result.residual = internal::FixedPointResidual(step, P);
  result.mss_radius = MeanSquareRadius(system.chain(), ClosedLoop(system, K));
  result.stabilizing = result.mss_radius < 1.0 - options.stability_tolerance;
  if (result.termination == Termination::kConverged && !result.stabilizing)
    result.termination = Termination::kNotStabilizing;
  result.message = std::string(ToString(result.termination)) + " after " +
                   std::to_string(result.iterations) + " Newton steps (" +
                   std::to_string(result.warmup_iterations) + " warm-up steps)";
  return result;
}

}  // namespace mjls::core
