// Block-angular QR of the output-error Jacobian J̃. With the columns of segment
// s ordered (φ₀, ω₀, θ), a Householder QR of its rows gives
//   [ R_s  S_s ]    R_s 2 × 2, S_s 2 × 3,
//   [  0   T_s ]    T_s 3 × 3,
// and a QR of the stacked T_s gives R_θ. The R of the whole J̃ (all initial
// states first, θ last) has R_s, S_s in the rows of segment s and R_θ last, so
//   (J̃ᵀJ̃)⁻¹_θθ = R_θ⁻¹ R_θ⁻ᵀ,
//   (J̃ᵀJ̃)⁻¹_{x_s x_s} = R_s⁻¹ R_s⁻ᵀ + W_s W_sᵀ,   W_s = R_s⁻¹ S_s R_θ⁻¹.
// This is what ceres::Covariance (SPARSE_QR) computed before (its
// SuiteSparseQR orders the sparse initial-state columns first too; the θ
// blocks agree to ~1e-15 relative), without its copy of J̃ and its
// factorization, about 260 B per row of J̃.
//
// Rank test, both parts against tol (segment_qr.h). |R_jj| is the distance
// of column j from the span of the columns before it in this order (Heath's
// dead-column test, as SuiteSparseQR does it); d_j = 1/√((J̃ᵀJ̃)⁻¹_jj) is its
// distance from the span of all the others. d_j ≤ the distance from the span
// of any subset of them, so "some d_j ≤ tol" flags whatever a dead-column
// test flags in any column order: the test is at least as strict as
// SuiteSparseQR's, whichever fill-reducing order it picks.

#include "segment_qr.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mjls::identification::internal {
namespace {

constexpr int kLocal = 2 + kNumParams;  // (φ₀, ω₀) of the segment, then θ
constexpr int kChunkRows = 512;         // rows of J̃ held before they are folded into R

// R (N × N, upper triangular) with RᵀR = Σ aᵀa over the rows a added.
template <int N>
class RowQr {
 public:
  RowQr() : stack_(Eigen::MatrixXd::Zero(N + kChunkRows, N)) {}

  void Add(const Eigen::Matrix<double, 1, N>& row) {
    if (used_ == stack_.rows()) Fold();
    stack_.row(used_++) = row;
  }

  Eigen::Matrix<double, N, N> R() {
    Fold();
    return stack_.topRows(N);
  }

 private:
  // [R; rows] → its R, in the first N rows.
  void Fold() {
    if (used_ == N) return;
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(stack_.topRows(used_));
    const Eigen::Matrix<double, N, N> r = qr.matrixQR().topRows(N).template triangularView<Eigen::Upper>();
    stack_.setZero();
    stack_.topRows(N) = r;
    used_ = N;
  }

  Eigen::MatrixXd stack_;
  int used_ = N;
};

struct SegmentFactor {
  Eigen::Matrix2d R;
  Eigen::Matrix<double, 2, kNumParams> S;
};

// Folds segment s's rows [row, row + rows), times scale, into its factor and
// T_s into theta; *max_sq_norm receives the largest squared column norm so far.
SegmentFactor FactorSegment(const SparseJacobian& jacobian, double scale, int s, int row, int rows,
                            RowQr<kNumParams>* theta, Eigen::Matrix<double, 1, kNumParams>* theta_sq,
                            double* max_sq_norm) {
  const int col0 = kNumParams + 2 * s;
  RowQr<kLocal> qr;
  Eigen::Matrix<double, 1, kLocal> a, sq = Eigen::Matrix<double, 1, kLocal>::Zero();
  for (int r = row; r < row + rows; ++r) {
    a.setZero();
    for (int k = jacobian.rows[r]; k < jacobian.rows[r + 1]; ++k) {
      const int c = jacobian.cols[k];
      const int local = c < kNumParams ? 2 + c : c - col0;
      if (local >= 0 && local < kLocal) a(local) = scale * jacobian.values[k];
    }
    sq += a.cwiseAbs2();
    qr.Add(a);
  }
  *theta_sq += sq.tail<kNumParams>();
  *max_sq_norm = std::max({*max_sq_norm, sq(0), sq(1)});
  const Eigen::Matrix<double, kLocal, kLocal> R = qr.R();
  for (int i = 0; i < kNumParams; ++i) theta->Add(R.block<1, kNumParams>(2 + i, 2));
  return {R.topLeftCorner<2, 2>(), R.topRightCorner<2, kNumParams>()};
}

}  // namespace

bool ThetaInverseNormal(const std::vector<SegmentData>& data, const SparseJacobian& jacobian,
                        bool omega_rows, Eigen::Matrix3d* block) {
  // J̃ times a power of two that brings its largest entry to [1, 2): exact, and
  // neither the QR nor (J̃ᵀJ̃)⁻¹ of a rank that passes the test over- or underflows.
  double max_abs = 0.0;
  for (double v : jacobian.values) max_abs = std::max(max_abs, std::abs(v));
  if (!(max_abs > 0.0) || !std::isfinite(max_abs)) return false;
  const int exponent = std::ilogb(max_abs);
  const double scale = std::ldexp(1.0, -exponent);
  RowQr<kNumParams> theta_qr;
  Eigen::Matrix<double, 1, kNumParams> theta_sq = Eigen::Matrix<double, 1, kNumParams>::Zero();
  double max_sq_norm = 0.0;
  std::vector<SegmentFactor> factors;
  factors.reserve(data.size());
  int row = 0;
  for (std::size_t s = 0; s < data.size(); ++s) {
    const int n = static_cast<int>(data[s].t.size());
    const int rows = omega_rows && data[s].has_omega ? 2 * n : n;
    factors.push_back(
        FactorSegment(jacobian, scale, static_cast<int>(s), row, rows, &theta_qr, &theta_sq, &max_sq_norm));
    row += rows;
  }
  max_sq_norm = std::max(max_sq_norm, theta_sq.maxCoeff());
  const double tol = 20.0 * (static_cast<double>(jacobian.num_rows) + jacobian.num_cols) *
                     std::numeric_limits<double>::epsilon() * std::sqrt(max_sq_norm);
  // !(d > tol) also catches NaN.
  auto dead = [tol](double d) { return !(std::abs(d) > tol); };

  const Eigen::Matrix3d R_theta = theta_qr.R();
  for (const auto& f : factors) {
    if (dead(f.R(0, 0)) || dead(f.R(1, 1))) return false;
  }
  for (int i = 0; i < kNumParams; ++i) {
    if (dead(R_theta(i, i))) return false;
  }
  const Eigen::Matrix3d R_theta_inv =
      R_theta.triangularView<Eigen::Upper>().solve(Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d cov = R_theta_inv * R_theta_inv.transpose();
  for (int i = 0; i < kNumParams; ++i) {
    if (dead(1.0 / std::sqrt(cov(i, i)))) return false;
  }
  for (const auto& f : factors) {
    const Eigen::Matrix2d R_inv = f.R.triangularView<Eigen::Upper>().solve(Eigen::Matrix2d::Identity());
    const Eigen::Matrix<double, 2, kNumParams> W = R_inv * f.S * R_theta_inv;
    const Eigen::Vector2d diag = R_inv.rowwise().squaredNorm() + W.rowwise().squaredNorm();
    if (dead(1.0 / std::sqrt(diag(0))) || dead(1.0 / std::sqrt(diag(1)))) return false;
  }
  // (J̃ᵀJ̃)⁻¹ = scale² times that of the scaled J̃.
  *block = cov.unaryExpr([exponent](double v) { return std::ldexp(v, -2 * exponent); });
  return true;
}

}  // namespace mjls::identification::internal
