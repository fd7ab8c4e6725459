// Equation error. Integrating the model twice from a window start t_w
// (τ = t − t_w, I₁ = ∫φ, I₂ = ∫I₁, U₂ = ∬u, trapezoidal):
//   J φ(t) + C I₁(t) + K I₂(t) − U₂(t) = J φ(t_w) + (J φ̇(t_w) + C φ(t_w)) τ = c₀ + c₁ τ,
// linear in (J, C, K) and the window's (c₀, c₁). No derivative of noisy data is
// needed. The per-window (c₀, c₁) are projected out (Frisch–Waugh).

#include "equation_error.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace mjls::identification::internal {
namespace {

constexpr double kEquationErrorWindow = 2.0;  // s, longest window of the integrated regression

struct Window {
  std::size_t seg = 0, begin = 0, end = 0;
};

void IntegratedColumns(const SegmentData& d, const Window& w, Eigen::MatrixXd* cols) {
  const std::size_t n = w.end - w.begin;
  cols->resize(static_cast<Eigen::Index>(n), 5);  // φ, I₁, I₂, U₂, τ
  double I1 = 0, I2 = 0, U1 = 0, U2 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = w.begin + k;
    if (k > 0) {
      const double h = d.t[i] - d.t[i - 1];
      const double I1_prev = I1, U1_prev = U1;
      I1 += 0.5 * h * (d.phi[i] + d.phi[i - 1]);
      U1 += 0.5 * h * (d.u[i] + d.u[i - 1]);
      I2 += 0.5 * h * (I1 + I1_prev);
      U2 += 0.5 * h * (U1 + U1_prev);
    }
    (*cols)(k, 0) = d.phi[i];
    (*cols)(k, 1) = I1;
    (*cols)(k, 2) = I2;
    (*cols)(k, 3) = U2;
    (*cols)(k, 4) = d.t[i] - d.t[w.begin];
  }
}

// Removes from the first four columns their projection on span{1, τ}.
Eigen::MatrixXd ProjectOutAffine(const Eigen::MatrixXd& cols) {
  const Eigen::Index n = cols.rows();
  Eigen::MatrixXd basis(n, 2);
  basis.col(0).setOnes();
  basis.col(1) = cols.col(4);
  const auto qr = basis.colPivHouseholderQr();
  const Eigen::Matrix<double, 2, 4> coef = qr.solve(cols.leftCols(4));
  return cols.leftCols(4) - basis * coef;
}

std::vector<Window> MakeWindows(const std::vector<SegmentData>& data) {
  std::vector<Window> windows;
  for (std::size_t s = 0; s < data.size(); ++s) {
    const auto& t = data[s].t;
    std::size_t begin = 0;
    while (begin + 1 < t.size()) {
      std::size_t end = begin + 1;
      while (end < t.size() && t[end] - t[begin] <= kEquationErrorWindow) ++end;
      // Avoid a short tail window: merge it into this one.
      if (t.size() - end < 10) end = t.size();
      windows.push_back({s, begin, end});
      begin = end;
    }
  }
  return windows;
}

}  // namespace

EquationErrorFit FitEquationError(const std::vector<SegmentData>& data) {
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  Eigen::MatrixXd cols;
  for (const Window& w : MakeWindows(data)) {
    if (w.end - w.begin < 6) continue;
    IntegratedColumns(data[w.seg], w, &cols);
    const Eigen::MatrixXd r = ProjectOutAffine(cols);
    AtA += r.leftCols(3).transpose() * r.leftCols(3);
    Atb += r.leftCols(3).transpose() * r.col(3);
  }
  // Column scaling before solving; the columns have very different units.
  const Eigen::Vector3d scale = AtA.diagonal().cwiseSqrt().cwiseMax(1e-300).cwiseInverse();
  const Eigen::Matrix3d S = scale.asDiagonal();
  const Eigen::Vector3d y = (S * AtA * S).ldlt().solve(S * Atb);
  const Eigen::Vector3d x = S * y;
  EquationErrorFit fit;
  fit.J = x(0);
  fit.C = x(1);
  fit.K = x(2);
  fit.ok = x.allFinite();
  return fit;
}

// From the first window of each segment (at most 0.5 s): (c₀, c₁) fit
// J φ + C I₁ + K I₂ − U₂ there, and φ₀ = c₀/J, ω₀ = (c₁ − C φ₀)/J.
std::vector<std::array<double, 2>> InitialStates(const std::vector<SegmentData>& data, double J,
                                                 double C, double K) {
  std::vector<std::array<double, 2>> x0(data.size());
  Eigen::MatrixXd cols;
  for (std::size_t s = 0; s < data.size(); ++s) {
    const auto& t = data[s].t;
    Window w{s, 0, 1};
    while (w.end < t.size() && t[w.end] - t[0] <= std::min(kEquationErrorWindow, 0.5)) ++w.end;
    w.end = std::max<std::size_t>(w.end, std::min<std::size_t>(t.size(), 6));
    IntegratedColumns(data[s], w, &cols);
    const Eigen::Index n = cols.rows();
    Eigen::VectorXd e = J * cols.col(0) + C * cols.col(1) + K * cols.col(2) - cols.col(3);
    Eigen::MatrixXd basis(n, 2);
    basis.col(0).setOnes();
    basis.col(1) = cols.col(4);
    const Eigen::Vector2d c = basis.colPivHouseholderQr().solve(e);
    const double phi0 = c(0) / J;
    x0[s] = {phi0, (c(1) - C * phi0) / J};
    if (!std::isfinite(x0[s][0]) || !std::isfinite(x0[s][1])) x0[s] = {data[s].phi[0], 0.0};
  }
  return x0;
}

}  // namespace mjls::identification::internal
