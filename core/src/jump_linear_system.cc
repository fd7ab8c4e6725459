#include "mjls/core/jump_linear_system.h"

#include <stdexcept>

#include "matrix_checks.h"
#include "mjls/core/format.h"

namespace mjls::core {
namespace {

using internal::CheckCount;
using internal::Definiteness;
using internal::OfMode;
using internal::Shape;

// Throws unless M is rows×cols with finite entries. `mode` is 0-based.
void CheckMatrix(const Eigen::MatrixXd& M, const char* field, int mode, Eigen::Index rows,
                 Eigen::Index cols) {
  internal::CheckShapeAndFinite(M, OfMode(field, mode), rows, cols);
}

}  // namespace

JumpLinearSystem::JumpLinearSystem(MarkovChain chain, std::vector<Eigen::MatrixXd> F,
                                   std::vector<Eigen::MatrixXd> B,
                                   std::vector<ModeUncertainty> uncertainty)
    : chain_(std::move(chain)),
      F_(std::move(F)),
      B_(std::move(B)),
      uncertainty_(std::move(uncertainty)) {
  const int s = chain_.num_modes();
  CheckCount(F_.size(), s, "F");
  CheckCount(B_.size(), s, "B");
  const Eigen::Index n = F_[0].rows();
  const Eigen::Index m = B_[0].cols();
  if (n == 0) throw std::invalid_argument("F of mode 1: expected at least one state");
  if (m == 0) throw std::invalid_argument("B of mode 1: expected at least one input");
  for (int i = 0; i < s; ++i) {
    CheckMatrix(F_[i], "F", i, n, n);
    CheckMatrix(B_[i], "B", i, n, m);
  }
  if (uncertainty_.empty()) return;
  CheckCount(uncertainty_.size(), s, "uncertainty");
  for (int i = 0; i < s; ++i) {
    const ModeUncertainty& u = uncertainty_[i];
    const Eigen::Index q = u.H.cols();
    const Eigen::Index l = u.E_F.rows();
    if (q == 0) throw std::invalid_argument("H of mode " + std::to_string(i + 1) +
                                            ": expected n x q with q >= 1, got " +
                                            Shape(u.H.rows(), u.H.cols()));
    if (l == 0) throw std::invalid_argument("E_F of mode " + std::to_string(i + 1) +
                                            ": expected l x n with l >= 1, got " +
                                            Shape(u.E_F.rows(), u.E_F.cols()));
    CheckMatrix(u.H, "H", i, n, q);
    CheckMatrix(u.E_F, "E_F", i, l, n);
    CheckMatrix(u.E_B, "E_B", i, l, m);
  }
}

const ModeUncertainty& JumpLinearSystem::uncertainty(int i) const {
  if (uncertainty_.empty())
    throw std::invalid_argument("uncertainty: the system has no H, E_F, E_B matrices");
  return uncertainty_.at(i);
}

QuadraticWeights::QuadraticWeights(std::vector<Eigen::MatrixXd> Q, std::vector<Eigen::MatrixXd> R)
    : Q_(std::move(Q)), R_(std::move(R)) {
  if (Q_.empty()) throw std::invalid_argument("Q: expected one matrix per mode, got none");
  CheckCount(R_.size(), static_cast<int>(Q_.size()), "R");
  const Eigen::Index n = Q_[0].rows();
  const Eigen::Index m = R_[0].rows();
  for (int i = 0; i < num_modes(); ++i) {
    internal::CheckSymmetricMatrix(Q_[i], OfMode("Q", i), n, Definiteness::kSemidefinite);
    internal::CheckSymmetricMatrix(R_[i], OfMode("R", i), m, Definiteness::kDefinite);
  }
}

QuadraticWeights QuadraticWeights::General(std::vector<Eigen::MatrixXd> Q, std::vector<Eigen::MatrixXd> R,
                                           std::vector<Eigen::MatrixXd> S, double discount) {
  QuadraticWeights w;
  w.Q_ = std::move(Q);
  w.R_ = std::move(R);
  w.S_ = std::move(S);
  w.discount_ = discount;
  if (w.Q_.empty()) throw std::invalid_argument("Q: expected one matrix per mode, got none");
  const int s = w.num_modes();
  CheckCount(w.R_.size(), s, "R");
  if (!w.S_.empty()) CheckCount(w.S_.size(), s, "S");
  const Eigen::Index n = w.Q_[0].rows();
  const Eigen::Index m = w.R_[0].rows();
  if (n == 0) throw std::invalid_argument("Q of mode 1: expected at least one state");
  if (m == 0) throw std::invalid_argument("R of mode 1: expected at least one input");
  for (int i = 0; i < s; ++i) {
    internal::CheckShapeAndFinite(w.Q_[i], OfMode("Q", i), n, n);
    internal::CheckSymmetric(w.Q_[i], OfMode("Q", i));
    internal::CheckShapeAndFinite(w.R_[i], OfMode("R", i), m, m);
    internal::CheckSymmetric(w.R_[i], OfMode("R", i));
    if (!w.S_.empty()) CheckMatrix(w.S_[i], "S", i, n, m);
  }
  if (!(discount > 0.0 && discount <= 1.0))
    throw std::invalid_argument("discount: expected a number in (0, 1], got " + FormatNumber(discount));
  // A zero cross term is no cross term: the same arithmetic as the paper's weights.
  bool all_zero = true;
  for (const auto& Si : w.S_) all_zero = all_zero && Si.isZero(0.0);
  if (all_zero) w.S_.clear();
  w.standard_ = w.S_.empty() && discount == 1.0;
  for (int i = 0; i < s && w.standard_; ++i) {
    try {
      internal::CheckDefinite(w.Q_[i], "Q", Definiteness::kSemidefinite);
      internal::CheckDefinite(w.R_[i], "R", Definiteness::kDefinite);
    } catch (const std::invalid_argument&) {
      w.standard_ = false;
    }
  }
  return w;
}

const Eigen::MatrixXd& QuadraticWeights::S(int i) const {
  static const Eigen::MatrixXd kNone;
  return S_.empty() ? kNone : S_.at(i);
}

void QuadraticWeights::CheckCompatible(const JumpLinearSystem& system) const {
  CheckCount(Q_.size(), system.num_modes(), "Q");
  for (int i = 0; i < num_modes(); ++i) {
    CheckMatrix(Q_[i], "Q", i, system.num_states(), system.num_states());
    CheckMatrix(R_[i], "R", i, system.num_inputs(), system.num_inputs());
    if (!S_.empty()) CheckMatrix(S_[i], "S", i, system.num_states(), system.num_inputs());
  }
}

void QuadraticWeights::CheckStandard(const std::string& who) const {
  if (!S_.empty()) throw std::invalid_argument("S: " + who + " supports no cross term (S must be 0)");
  if (discount_ != 1.0)
    throw std::invalid_argument("discount: " + who + " supports no discount (expected 1, got " +
                                FormatNumber(discount_) + ")");
  for (int i = 0; i < num_modes(); ++i) {
    internal::CheckDefinite(Q_[i], OfMode("Q", i), Definiteness::kSemidefinite, who + " needs it");
    internal::CheckDefinite(R_[i], OfMode("R", i), Definiteness::kDefinite, who + " needs it");
  }
}

void QuadraticWeights::CheckQPositiveDefinite() const {
  for (int i = 0; i < num_modes(); ++i)
    internal::CheckDefinite(Q_[i], OfMode("Q", i), Definiteness::kDefinite,
                            "the robust regulator uses Q⁻¹");
}

std::vector<Eigen::MatrixXd> ClosedLoop(const JumpLinearSystem& system,
                                        const std::vector<Eigen::MatrixXd>& K) {
  CheckCount(K.size(), system.num_modes(), "K");
  std::vector<Eigen::MatrixXd> A(K.size());
  for (int i = 0; i < system.num_modes(); ++i) {
    CheckMatrix(K[i], "K", i, system.num_inputs(), system.num_states());
    A[i] = system.F(i) + system.B(i) * K[i];
  }
  return A;
}

}  // namespace mjls::core
