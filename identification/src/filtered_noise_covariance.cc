// Noise on the logged force (or a white torque disturbance) reaches the φ_l
// residuals through the fitted dynamics G, so that, per segment,
//   r = G w + e,   w ~ white (a), e ~ white (b),   Cov r = a G Gᵀ + b I
// (whitened units; the response to noise before a segment's start is a free
// response, absorbed by the segment's own initial state). The first-order
// covariance of the estimate is then the sandwich
//   Σ = B⁻¹ M B⁻¹,  M = J̃ᵀ Cov(r) J̃ = a Σ_s V_sᵀ V_s + b B,  V_s = G_sᵀ J̃_s,
// J̃_s the segment's columns (θ and its own (φ₀, ω₀)). G is the impulse
// response of input sample j on φ samples (the fit's interpolation and RK4,
// time invariant on a uniform grid), so V_s is a correlation of J̃_s with it.
// a and b by the method of moments on the lag-0 and lag-1 sums of the
// residuals, Q0 = Σ r_k² and Q1 = Σ r_k r_{k+1} (within segments), whose
// expectations under the model are exact despite the fit: with P = J̃ B⁻¹ J̃ᵀ
// the projection on the fitted directions, r = (I − P)(G w + e) and
//   E Q0 = a (tr GGᵀ − tr B⁻¹VᵀV) + b (N − p),
//   E Q1 = a (tr S GGᵀ − 2 tr B⁻¹VᵀW + tr B⁻¹VᵀV B⁻¹JSJ) − b tr B⁻¹JSJ,
// S the symmetric lag-1 shift, W = Gᵀ S J̃, JSJ = J̃ᵀ S J̃. (The free initial
// states absorb the start of the noise response in every segment: residual
// autocovariances fitted to a γ(l) + b δ_l without this underestimated σ_w by
// 5–10 % on 1–3 s segments.) Lag 1 separates the white part: the filtered
// noise is smooth from sample to sample, e is not.
// Unlike a Newey–West estimate this uses the structure of the residuals
// instead of estimating their long-run covariance from a few segments, which
// underestimated it (README, "Coverage study").

#include "filtered_noise_covariance.h"

#include <algorithm>
#include <cmath>

#include "hac_covariance.h"
#include "load_model.h"
#include "robust_statistics.h"

namespace mjls::identification::internal {
namespace {

constexpr int kLocal = kSegmentColumns;

// g_l for l = −1, 0, 1, …: φ at sample j + l after a unit u at sample j (zero
// state before), with Catmull–Rom slopes when `cubic` (which reach one sample
// back); truncated where |g| stays below 1e-9 max|g|. g[i] holds lag i − 1.
std::vector<double> ImpulseResponse(double J, double C, double K, double h, int substeps, bool cubic,
                                    int max_length) {
  const int n = max_length + 3;
  std::vector<double> t(n), u(n, 0.0);
  for (int k = 0; k < n; ++k) t[k] = k * h;
  u[2] = 1.0;
  const std::vector<double> slope = cubic ? CatmullRomSlopes(t, u) : std::vector<double>();
  std::vector<double> g;
  double phi = 0.0, omega = 0.0, peak = 0.0;
  for (int k = 1; k < n; ++k) {
    Advance(J, C, K, Interval(t, u, slope, k - 1), substeps, &phi, &omega);
    g.push_back(phi);
    peak = std::max(peak, std::abs(phi));
  }
  std::size_t last = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (std::abs(g[i]) > 1e-9 * peak) last = i;
  }
  g.resize(last + 1);
  return g;
}

// The segment's rows of J̃ in its local columns (θ, then its own φ₀, ω₀).
Eigen::Matrix<double, Eigen::Dynamic, kLocal> LocalJacobian(const SparseJacobian& jacobian, int row0, int n,
                                                            int segment) {
  Eigen::Matrix<double, Eigen::Dynamic, kLocal> Js = Eigen::Matrix<double, Eigen::Dynamic, kLocal>::Zero(n, kLocal);
  for (int k = 0; k < n; ++k) {
    for (int a = jacobian.rows[row0 + k]; a < jacobian.rows[row0 + k + 1]; ++a) {
      const int local = SegmentColumn(jacobian.cols[a], segment);
      if (local >= 0) Js(k, local) = jacobian.values[a];
    }
  }
  return Js;
}

}  // namespace

Eigen::Matrix3d FilteredNoiseCovariance(const std::vector<SegmentData>& data,
                                        const std::vector<double>& residuals,
                                        const SparseJacobian& jacobian, const Eigen::MatrixXd& normal,
                                        double J, double C, double K, int substeps,
                                        FilteredNoiseLevels* levels) {
  std::vector<double> steps;
  std::size_t longest = 0;
  bool cubic = false;
  for (const auto& d : data) {
    for (std::size_t k = 1; k < d.t.size(); ++k) steps.push_back(d.t[k] - d.t[k - 1]);
    longest = std::max(longest, d.t.size());
    cubic = cubic || !d.slope.empty();
  }
  const std::vector<double> g =
      ImpulseResponse(J, C, K, Median(steps), substeps, cubic, static_cast<int>(longest));
  const int len = static_cast<int>(g.size());
  // Prefix sums over the impulse response: Σ_{m<i} g_m² and Σ_{m<i} g_m g_{m+1}.
  std::vector<double> sum_gg(len + 1, 0.0), sum_gg1(len + 1, 0.0);
  for (int i = 0; i < len; ++i) {
    sum_gg[i + 1] = sum_gg[i] + g[i] * g[i];
    sum_gg1[i + 1] = sum_gg1[i] + (i + 1 < len ? g[i] * g[i + 1] : 0.0);
  }
  using Local = Eigen::Matrix<double, Eigen::Dynamic, kLocal>;
  // X ↦ Gᵀ X on a segment of n samples: (GᵀX)(j, :) = Σ_l g_l X(j + l, :), l = −1 … len − 2.
  auto filter = [&](const Local& X, int n) {
    Local Y = Local::Zero(n, kLocal);
    for (int j = 0; j < n; ++j) {
      for (int i = std::max(0, 1 - j); i < len && j + i - 1 < n; ++i) Y.row(j) += g[i] * X.row(j + i - 1);
    }
    return Y;
  };
  const int p = jacobian.num_cols;
  Eigen::MatrixXd VV = Eigen::MatrixXd::Zero(p, p), VW = VV, JSJ = VV;
  double tr_GG = 0.0, tr_SGG = 0.0, Q0 = 0.0, Q1 = 0.0;
  int row = 0;  // the segment's first row; at the end, the number of rows
  for (std::size_t s = 0; s < data.size(); ++s) {
    const int n = static_cast<int>(data[s].t.size());
    const Local Js = LocalJacobian(jacobian, row, n, static_cast<int>(s));
    Local SJ = Local::Zero(n, kLocal);  // S J̃, S = (shift up + shift down)/2
    SJ.topRows(n - 1) += 0.5 * Js.bottomRows(n - 1);
    SJ.bottomRows(n - 1) += 0.5 * Js.topRows(n - 1);
    const Local V = filter(Js, n), W = filter(SJ, n);
    AddSegmentBlock(V.transpose() * V, static_cast<int>(s), &VV);
    AddSegmentBlock(V.transpose() * W, static_cast<int>(s), &VW);
    AddSegmentBlock(Js.transpose() * SJ, static_cast<int>(s), &JSJ);
    // Column j of G holds g_{k−j} for the samples k of the segment.
    for (int j = 0; j < n; ++j) {
      const int first = std::max(0, 1 - j), end = std::min(len, n - j + 1);
      if (end > first) tr_GG += sum_gg[end] - sum_gg[first];
      if (end - 1 > first) tr_SGG += sum_gg1[end - 1] - sum_gg1[first];
    }
    for (int k = 0; k < n; ++k) {
      Q0 += residuals[row + k] * residuals[row + k];
      if (k + 1 < n) Q1 += residuals[row + k] * residuals[row + k + 1];
    }
    row += n;
  }
  const Eigen::MatrixXd Binv = PseudoInverseNormal(normal);
  const Eigen::MatrixXd BVV = Binv * VV, BJSJ = Binv * JSJ;
  const double A0 = tr_GG - BVV.trace(), B0 = row - std::min(p, row - 1);
  const double A1 = tr_SGG - 2.0 * (Binv * VW).trace() + (BVV * BJSJ).trace(), B1 = -BJSJ.trace();
  const double det = A0 * B1 - A1 * B0;
  double a = det != 0 ? (Q0 * B1 - Q1 * B0) / det : 0.0;
  double b = det != 0 ? (A0 * Q1 - A1 * Q0) / det : Q0 / B0;
  if (b < 0) {  // no white part
    b = 0.0;
    a = A0 > 0 ? Q0 / A0 : 0.0;
  }
  if (a < 0) {  // no filtered part: white residuals
    a = 0.0;
    b = Q0 / B0;
  }
  levels->input_var = a;
  levels->output_var = b;
  const Eigen::MatrixXd M = a * VV + b * normal;
  return (Binv * M * Binv).topLeftCorner<3, 3>();
}

}  // namespace mjls::identification::internal
