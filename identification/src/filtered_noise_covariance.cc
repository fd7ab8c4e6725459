// Noise on the logged force (or a white torque disturbance) reaches the
// residuals through the fitted dynamics G, so that, per segment, with the φ
// rows and (when ω_l is fitted) the ω rows stacked, r = (r_φ; r_ω),
//   r = G w + e,  G = (G_φ; ρ G_ω),  w ~ white (a),  e_c ~ white (b_c) on channel c,
//   Cov r = a G Gᵀ + Σ_c b_c D_c
// (whitened units, ρ = σ_φ/σ_ω the ratio of the rows' weights, D_c the rows of
// channel c; the response to noise before a segment's start is a free
// response, absorbed by the segment's own initial state). The first-order
// covariance of the estimate is then the sandwich
//   Σ = B⁻¹ M B⁻¹,  M = J̃ᵀ Cov(r) J̃ = a Σ_s V_sᵀ V_s + Σ_c b_c J̃_cᵀ J̃_c,  V_s = G_sᵀ J̃_s,
// J̃_s the segment's columns (θ and its own (φ₀, ω₀)). G_φ, G_ω are the impulse
// responses of input sample j on φ and ω samples (the fit's interpolation and
// RK4, time invariant on a uniform grid), so V_s is a correlation of J̃_s with them.
// The levels by the method of moments on sums Q = rᵀ S r (within segments):
// Σ r_φ,k², Σ r_φ,k r_φ,k+1 and, with ω rows, Σ r_ω,k², Σ r_ω,k r_ω,k+1,
// Σ r_φ,k r_ω,k (S symmetric). Their expectations under the model are exact
// despite the fit: with P = J̃ B⁻¹ J̃ᵀ the projection on the fitted directions,
// r = (I − P)(G w + e) and, for a noise covariance Λ (GGᵀ or D_c),
//   E rᵀSr = Σ_Λ level_Λ (tr SΛ − 2 tr B⁻¹J̃ᵀSΛJ̃ + tr B⁻¹J̃ᵀΛJ̃ B⁻¹J̃ᵀSJ̃),
// e.g. for Q0 = Σ r_φ² without ω rows a (tr GGᵀ − tr B⁻¹VᵀV) + b_φ (N − p).
// (The free initial states absorb the start of the noise response in every
// segment: residual autocovariances fitted to a γ(l) + b δ_l without this
// underestimated σ_w by 5–10 % on 1–3 s segments.) Lag 1 separates the white
// parts: the filtered noise is smooth from sample to sample, e is not; the
// φ–ω product sees only the filtered part. Without ω rows two moments give
// (a, b_φ) exactly; with them five moments (lag 1 as its difference from lag
// 0, each equation relative to its own value), give (a, b_φ, b_ω) by
// non-negative least squares. Without this, ω rows
// fell back to the Newey–West sandwich, whose intervals held the truth 80 %
// of the time on such logs (issue 27; docs/identification.md).
// Unlike a Newey–West estimate this uses the structure of the residuals
// instead of estimating their long-run covariance from a few segments, which
// underestimated it (README, "Coverage study").

#include "filtered_noise_covariance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "hac_covariance.h"
#include "load_model.h"
#include "robust_statistics.h"

namespace mjls::identification::internal {
namespace {

constexpr int kLocal = kSegmentColumns;
using Local = Eigen::Matrix<double, Eigen::Dynamic, kLocal>;
constexpr int kMaxChannels = 2;  // φ, ω

// g[c][i], i = 0, 1, …: channel c (φ, ω) at sample j + i − 1 after a unit u at
// sample j (zero state before), with Catmull–Rom slopes when `cubic` (which
// reach one sample back); truncated where both stay below 1e-9 of their peak.
std::array<std::vector<double>, kMaxChannels> ImpulseResponse(double J, double C, double K, double h,
                                                              int substeps, bool cubic, int max_length) {
  const int n = max_length + 3;
  std::vector<double> t(n), u(n, 0.0);
  for (int k = 0; k < n; ++k) t[k] = k * h;
  u[2] = 1.0;
  const std::vector<double> slope = cubic ? CatmullRomSlopes(t, u) : std::vector<double>();
  std::array<std::vector<double>, kMaxChannels> g;
  double phi = 0.0, omega = 0.0, peak[kMaxChannels] = {0.0, 0.0};
  for (int k = 1; k < n; ++k) {
    Advance(J, C, K, Interval(t, u, slope, k - 1), substeps, &phi, &omega);
    g[0].push_back(phi);
    g[1].push_back(omega);
    peak[0] = std::max(peak[0], std::abs(phi));
    peak[1] = std::max(peak[1], std::abs(omega));
  }
  std::size_t last = 0;
  for (std::size_t i = 0; i < g[0].size(); ++i) {
    if (std::abs(g[0][i]) > 1e-9 * peak[0] || std::abs(g[1][i]) > 1e-9 * peak[1]) last = i;
  }
  for (auto& gc : g) gc.resize(last + 1);
  return g;
}

// The segment's rows of J̃ (φ rows, then ω rows) in its local columns (θ, then its own φ₀, ω₀).
Local LocalJacobian(const SparseJacobian& jacobian, int row0, int rows, int segment) {
  Local Js = Local::Zero(rows, kLocal);
  for (int k = 0; k < rows; ++k) {
    for (int a = jacobian.rows[row0 + k]; a < jacobian.rows[row0 + k + 1]; ++a) {
      const int local = SegmentColumn(jacobian.cols[a], segment);
      if (local >= 0) Js(k, local) = jacobian.values[a];
    }
  }
  return Js;
}

// Q = Σ_k r_{c1}(k) r_{c2}(k + lag) = rᵀ S r, S symmetric; row c·n + k holds channel c at sample k.
struct Moment {
  int c1, c2, lag;
};
constexpr Moment kMoments[] = {{0, 0, 0}, {0, 0, 1}, {1, 1, 0}, {1, 1, 1}, {0, 1, 0}};
constexpr int kMaxMoments = 5;

double MomentValue(const Moment& m, const double* r, int n) {
  double q = 0.0;
  for (int k = 0; k + m.lag < n; ++k) q += r[m.c1 * n + k] * r[m.c2 * n + k + m.lag];
  return q;
}

Local ApplyMoment(const Moment& m, const Local& X, int n) {
  Local Y = Local::Zero(X.rows(), kLocal);
  for (int k = 0; k + m.lag < n; ++k) {
    Y.row(m.c1 * n + k) += 0.5 * X.row(m.c2 * n + k + m.lag);
    Y.row(m.c2 * n + k + m.lag) += 0.5 * X.row(m.c1 * n + k);
  }
  return Y;
}

// The noise levels x ≥ 0 minimising |A x − q| (rows already scaled): the best
// least-squares fit over the subsets of free levels whose solution is ≥ 0.
Eigen::VectorXd NonNegativeLevels(const Eigen::MatrixXd& A, const Eigen::VectorXd& q) {
  const int u = static_cast<int>(A.cols());
  Eigen::VectorXd best = Eigen::VectorXd::Zero(u);
  double best_residual = std::numeric_limits<double>::infinity();
  for (int mask = 1; mask < (1 << u); ++mask) {
    std::vector<int> free;
    for (int j = 0; j < u; ++j) {
      if (mask & (1 << j)) free.push_back(j);
    }
    Eigen::MatrixXd As(A.rows(), free.size());
    for (std::size_t j = 0; j < free.size(); ++j) As.col(j) = A.col(free[j]);
    const Eigen::VectorXd xs = As.colPivHouseholderQr().solve(q);
    if (!xs.allFinite() || (xs.array() < 0).any()) continue;
    const double residual = (As * xs - q).squaredNorm();
    if (residual < best_residual) {
      best_residual = residual;
      best.setZero();
      for (std::size_t j = 0; j < free.size(); ++j) best(free[j]) = xs(j);
    }
  }
  return best;
}

}  // namespace

Eigen::Matrix3d FilteredNoiseCovariance(const std::vector<SegmentData>& data,
                                        const std::vector<double>& residuals,
                                        const SparseJacobian& jacobian, const Eigen::MatrixXd& normal,
                                        double J, double C, double K, int substeps, bool omega_rows,
                                        double omega_scale, FilteredNoiseLevels* levels) {
  std::vector<double> steps;
  std::size_t longest = 0;
  bool cubic = false, any_omega = false;
  for (const auto& d : data) {
    for (std::size_t k = 1; k < d.t.size(); ++k) steps.push_back(d.t[k] - d.t[k - 1]);
    longest = std::max(longest, d.t.size());
    cubic = cubic || !d.slope.empty();
    any_omega = any_omega || (omega_rows && d.has_omega);
  }
  const int channels = any_omega ? 2 : 1;
  const int num_moments = any_omega ? kMaxMoments : 2;
  std::array<std::vector<double>, kMaxChannels> g =
      ImpulseResponse(J, C, K, Median(steps), substeps, cubic, static_cast<int>(longest));
  for (double& v : g[1]) v *= omega_scale;  // in whitened ω units per whitened φ unit
  const int len = static_cast<int>(g[0].size());
  // Per moment, prefix sums over the impulse response: Σ_{i'<i} g_{c1}(i') g_{c2}(i' + lag).
  std::vector<std::vector<double>> prefix(num_moments);
  for (int m = 0; m < num_moments; ++m) {
    const Moment& mo = kMoments[m];
    prefix[m].assign(len + 1, 0.0);
    for (int i = 0; i < len; ++i) {
      prefix[m][i + 1] = prefix[m][i] + (i + mo.lag < len ? g[mo.c1][i] * g[mo.c2][i + mo.lag] : 0.0);
    }
  }
  // X ↦ Gᵀ X on a segment of n samples, X with n · (its channels) rows:
  // (GᵀX)(j, :) = Σ_c Σ_i g_c(i) X(c n + j + i − 1, :).
  auto filter = [&](const Local& X, int n, int seg_channels) {
    Local Y = Local::Zero(n, kLocal);
    for (int c = 0; c < seg_channels; ++c) {
      for (int j = 0; j < n; ++j) {
        for (int i = std::max(0, 1 - j); i < len && j + i - 1 < n; ++i) {
          Y.row(j) += g[c][i] * X.row(c * n + j + i - 1);
        }
      }
    }
    return Y;
  };
  // Y ↦ G Y: (G Y)(c n + k, :) = Σ_j g_c(k − j + 1) Y(j, :).
  auto apply = [&](const Local& Y, int n, int seg_channels) {
    Local X = Local::Zero(n * seg_channels, kLocal);
    for (int c = 0; c < seg_channels; ++c) {
      for (int j = 0; j < n; ++j) {
        for (int i = std::max(0, 1 - j); i < len && j + i - 1 < n; ++i) {
          X.row(c * n + j + i - 1) += g[c][i] * Y.row(j);
        }
      }
    }
    return X;
  };
  const int p = jacobian.num_cols;
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(p, p);
  Eigen::MatrixXd VV = zero;
  std::vector<Eigen::MatrixXd> JcJc(channels, zero), VW(num_moments, zero), JSJ(num_moments, zero);
  std::vector<std::vector<Eigen::MatrixXd>> JcSJ(channels, std::vector<Eigen::MatrixXd>(num_moments, zero));
  std::vector<double> trGSG(num_moments, 0.0), Q(num_moments, 0.0), sum_sq(channels, 0.0);
  std::vector<std::vector<double>> trSD(channels, std::vector<double>(num_moments, 0.0));
  int row = 0;  // the segment's first row
  for (std::size_t s = 0; s < data.size(); ++s) {
    const int seg = static_cast<int>(s);
    const int n = static_cast<int>(data[s].t.size());
    const int seg_channels = omega_rows && data[s].has_omega ? 2 : 1;
    const int rows = n * seg_channels;
    const Local Js = LocalJacobian(jacobian, row, rows, seg);
    const Local V = filter(Js, n, seg_channels);
    AddSegmentBlock(V.transpose() * V, seg, &VV);
    const Local GV = apply(V, n, seg_channels);  // G Gᵀ J̃, so that Vᵀ Gᵀ S J̃ = (G V)ᵀ S J̃
    for (int c = 0; c < seg_channels; ++c) {
      const auto Jc = Js.middleRows(c * n, n);
      AddSegmentBlock(Jc.transpose() * Jc, seg, &JcJc[c]);
      sum_sq[c] += Eigen::Map<const Eigen::VectorXd>(&residuals[row + c * n], n).squaredNorm();
    }
    for (int m = 0; m < num_moments; ++m) {
      const Moment& mo = kMoments[m];
      if (mo.c2 >= seg_channels) continue;  // a moment of ω rows this segment does not have
      const Local SJ = ApplyMoment(mo, Js, n);
      AddSegmentBlock(GV.transpose() * SJ, seg, &VW[m]);
      AddSegmentBlock(Js.transpose() * SJ, seg, &JSJ[m]);
      for (int c = 0; c < seg_channels; ++c) {
        AddSegmentBlock(Js.middleRows(c * n, n).transpose() * SJ.middleRows(c * n, n), seg, &JcSJ[c][m]);
        if (mo.c1 == c && mo.c2 == c && mo.lag == 0) trSD[c][m] += n;
      }
      // tr Gᵀ S G = Σ_j Σ_i g_{c1}(i) g_{c2}(i + lag) over 0 ≤ j + i − 1, j + i − 1 + lag < n.
      for (int j = 0; j < n; ++j) {
        const int first = std::max(0, 1 - j), end = std::min(len, n - j + 1 - mo.lag);
        if (end > first) trGSG[m] += prefix[m][end] - prefix[m][first];
      }
      Q[m] += MomentValue(mo, &residuals[row], n);
    }
    row += rows;
  }
  const Eigen::MatrixXd Binv = PseudoInverseNormal(normal);
  const Eigen::MatrixXd BVV = Binv * VV;
  // E Q_m = A(m, 0) a + Σ_c A(m, 1 + c) b_c.
  Eigen::MatrixXd A(num_moments, 1 + channels);
  Eigen::VectorXd q(num_moments);
  for (int m = 0; m < num_moments; ++m) {
    const Eigen::MatrixXd BJSJ = Binv * JSJ[m];
    A(m, 0) = trGSG[m] - 2.0 * (Binv * VW[m]).trace() + (BVV * BJSJ).trace();
    for (int c = 0; c < channels; ++c) {
      A(m, 1 + c) = trSD[c][m] - 2.0 * (Binv * JcSJ[c][m]).trace() + (Binv * JcJc[c] * BJSJ).trace();
    }
    q(m) = Q[m];
  }
  // Lag 0 and lag 1 of a channel are nearly equal where its filtered part dominates: their
  // difference Σ r_k² − Σ r_k r_{k+1} (½ Σ (r_{k+1} − r_k)² but for the ends) is the white part's
  // measure. Each equation then in relative terms (the φ·ω product by its channels' Σ r²), so
  // that no channel's scale decides; without ω rows the two equations are solved exactly.
  for (int c = 0; c < channels; ++c) {
    A.row(2 * c + 1) = A.row(2 * c) - A.row(2 * c + 1);
    q(2 * c + 1) = q(2 * c) - q(2 * c + 1);
  }
  for (int m = 0; m < num_moments; ++m) {
    const Moment& mo = kMoments[m];
    const double scale = mo.c1 == mo.c2 ? std::abs(q(m)) : std::sqrt(sum_sq[mo.c1] * sum_sq[mo.c2]);
    const double w = scale > 0 ? 1.0 / scale : 1.0;
    A.row(m) *= w;
    q(m) *= w;
  }
  const Eigen::VectorXd x = NonNegativeLevels(A, q);
  levels->input_var = x(0);
  levels->output_var = x(1);
  levels->omega_var = channels > 1 ? x(2) : 0.0;
  Eigen::MatrixXd M = x(0) * VV;
  for (int c = 0; c < channels; ++c) M += x(1 + c) * JcJc[c];
  return (Binv * M * Binv).topLeftCorner<3, 3>();
}

}  // namespace mjls::identification::internal
