// F_s noise enters through the dynamics, so the output residuals are coloured
// (resonant) and (J̃ᵀJ̃)⁻¹ s² understates the covariance. The Newey–West
// sandwich with Bartlett weights allows for that:
//   Σ = B⁻¹ M B⁻¹,  B = J̃ᵀJ̃,  M = Σ_l w_l Σ_k (g_k g_{k+l}ᵀ + g_{k+l} g_kᵀ),
//   w_0 = 1/2 (so the l = 0 term is Σ_k g_k g_kᵀ), w_l = 1 − l/(L + 1),
// g_k = Σ_rows(k) J̃_rowᵀ ẽ_row the score of sample k, lags within a segment only,
// bandwidth L from the residual autocorrelation.

#include "hac_covariance.h"

#include <algorithm>
#include <cmath>

namespace mjls::identification::internal {
namespace {

constexpr int kLocal = kSegmentColumns;
using Score = Eigen::Matrix<double, kLocal, 1>;

struct SegmentScores {
  std::vector<std::vector<Score>> g;         // per segment, per sample
  std::vector<std::vector<double>> phi_res;  // per segment, the φ residuals
};

SegmentScores Scores(const std::vector<SegmentData>& data, const std::vector<double>& residuals,
                     const SparseJacobian& jacobian, bool omega_rows) {
  SegmentScores out;
  out.g.resize(data.size());
  out.phi_res.resize(data.size());
  int row = 0;
  for (std::size_t s = 0; s < data.size(); ++s) {
    const int n = static_cast<int>(data[s].t.size());
    auto& scores = out.g[s];
    scores.assign(n, Score::Zero());
    out.phi_res[s].resize(n);
    auto add = [&](int r, int k) {
      for (int a = jacobian.rows[r]; a < jacobian.rows[r + 1]; ++a) {
        const int local = SegmentColumn(jacobian.cols[a], static_cast<int>(s));
        if (local >= 0) scores[k](local) += jacobian.values[a] * residuals[r];
      }
    };
    for (int k = 0; k < n; ++k) {
      add(row + k, k);
      out.phi_res[s][k] = residuals[row + k];
    }
    row += n;
    if (omega_rows && data[s].has_omega) {
      for (int k = 0; k < n; ++k) add(row + k, k);
      row += n;
    }
  }
  return out;
}

// 1.5 × the last lag at which the pooled φ-residual autocorrelation is still
// above max(0.05, 3/√N), searched up to max_lag_seconds (and half the longest segment).
int Bandwidth(const std::vector<SegmentData>& data, const std::vector<std::vector<double>>& phi_res,
              double max_lag_seconds) {
  double dt = 0.0;
  std::size_t total = 0;
  for (const auto& d : data) {
    if (d.t.size() > 1) dt += (d.t.back() - d.t.front()) / (d.t.size() - 1) * d.t.size();
    total += d.t.size();
  }
  dt /= std::max<std::size_t>(total, 1);
  int max_lag = dt > 0 ? static_cast<int>(max_lag_seconds / dt) : 1;
  std::size_t longest = 0;
  for (const auto& d : data) longest = std::max(longest, d.t.size());
  max_lag = std::max(1, std::min<int>(max_lag, static_cast<int>(longest / 2)));
  double r0 = 0.0;
  for (const auto& r : phi_res) {
    for (double v : r) r0 += v * v;
  }
  const double threshold = std::max(0.05, 3.0 / std::sqrt(std::max<double>(1.0, total)));
  int last = 0;
  for (int l = 1; l <= max_lag && r0 > 0; ++l) {
    double acc = 0.0;
    for (const auto& r : phi_res) {
      for (std::size_t k = 0; k + l < r.size(); ++k) acc += r[k] * r[k + l];
    }
    if (std::abs(acc / r0) > threshold) last = l;
  }
  return std::min(max_lag, static_cast<int>(std::ceil(1.5 * last)) + 1);
}

// M of the sandwich, over all parameters.
Eigen::MatrixXd Meat(const std::vector<std::vector<Score>>& scores, int num_cols, int L) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(num_cols, num_cols);
  for (std::size_t s = 0; s < scores.size(); ++s) {
    const int n = static_cast<int>(scores[s].size());
    const Eigen::Map<const Eigen::Matrix<double, kLocal, Eigen::Dynamic>> g(
        scores[s].data()->data(), kLocal, n);
    SegmentBlock Ms = g * g.transpose();
    for (int l = 1; l <= std::min(L, n - 1); ++l) {
      const double w = 1.0 - static_cast<double>(l) / (L + 1);
      const Eigen::Matrix<double, kLocal, kLocal> G =
          g.leftCols(n - l) * g.rightCols(n - l).transpose();
      Ms += w * (G + G.transpose());
    }
    AddSegmentBlock(Ms, static_cast<int>(s), &M);
  }
  return M;
}

}  // namespace

Eigen::MatrixXd PseudoInverseNormal(const Eigen::MatrixXd& normal) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(normal);
  const Eigen::VectorXd ev = eig.eigenvalues();
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(ev.size());
  for (Eigen::Index a = 0; a < ev.size(); ++a) inv(a) = ev(a) > 1e-14 * ev.maxCoeff() ? 1.0 / ev(a) : 0.0;
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

Eigen::Matrix3d HacCovariance(const std::vector<SegmentData>& data,
                              const std::vector<double>& residuals,
                              const SparseJacobian& jacobian, const Eigen::MatrixXd& normal,
                              bool omega_rows, double max_lag_seconds, int* bandwidth) {
  const int p = jacobian.num_cols;
  const SegmentScores scores = Scores(data, residuals, jacobian, omega_rows);
  const int L = Bandwidth(data, scores.phi_res, max_lag_seconds);
  *bandwidth = L;
  const Eigen::MatrixXd M = Meat(scores.g, p, L);
  const Eigen::MatrixXd Binv = PseudoInverseNormal(normal);
  const Eigen::MatrixXd cov = Binv * M * Binv;
  return cov.topLeftCorner<3, 3>();
}

}  // namespace mjls::identification::internal
