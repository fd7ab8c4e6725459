// Identification of (J_h, C_h, K_h) per mode: equation-error start, Ceres
// output-error refinement, noise levels and covariance.
//
// All Ceres code of the library lives in this file (Ceres headers compile slowly).

#include "mjls/identification/identify.h"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <glog/logging.h>

#include "load_model.h"

namespace mjls::identification {
namespace {

constexpr double kZ95 = 1.959963984540054;  // two-sided 95% normal quantile
constexpr double kMadToSigma = 1.482602218505602;
constexpr double kEquationErrorWindow = 2.0;  // s, longest window of the integrated regression
constexpr int kNumParams = 3;
constexpr double kRankDeficientRcond = 1e-7;  // of the column-scaled Jacobian
const char* const kParamNames[kNumParams] = {"J_h", "C_h", "K_h"};

// The samples of one segment, with the input u = 𝒥 F_s − τ_h after outlier repair.
struct SegmentData {
  Segment segment;
  std::vector<double> t, u, phi, omega;
  std::vector<double> slope;  // node slopes of u (cubic interpolation), empty for linear
  bool has_omega = false;
  int replaced = 0;
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + mid));
  }
  return m;
}

// Spike repair (a Hampel filter on the local second difference): the residual
// of each sample against the line through its neighbours,
//   d_k = x_k − [x_{k−1} + (x_{k+1} − x_{k−1}) (t_k − t_{k−1})/(t_{k+1} − t_{k−1})],
// is small for a smooth signal (≈ h² ẍ/2) and equals the spike for an isolated
// outlier (its neighbours get −spike/2). A sample whose |d_k| exceeds `threshold`
// robust σ of d (1.4826·MAD over the segment) and is the largest of its three
// neighbours is replaced by that line. End samples use a doubled threshold.
int RepairSpikes(const std::vector<double>& t, std::vector<double>* x, double threshold,
                 int half_window) {
  (void)half_window;
  const int n = static_cast<int>(x->size());
  if (threshold <= 0.0 || n < 5) return 0;
  const std::vector<double>& v = *x;
  std::vector<double> d(n, 0.0);
  for (int k = 1; k + 1 < n; ++k) {
    const double s = (t[k] - t[k - 1]) / (t[k + 1] - t[k - 1]);
    d[k] = v[k] - (v[k - 1] + s * (v[k + 1] - v[k - 1]));
  }
  std::vector<double> abs_d(d.begin() + 1, d.end() - 1);
  for (double& a : abs_d) a = std::abs(a);
  double scale = 0.0;
  for (double a : v) scale = std::max(scale, std::abs(a));
  const double sigma = std::max(kMadToSigma * Median(abs_d), 1e-12 * (1.0 + scale));
  std::vector<double> repaired = v;
  int count = 0;
  for (int k = 1; k + 1 < n; ++k) {
    const double a = std::abs(d[k]);
    if (a > threshold * sigma && a >= std::abs(d[k - 1]) && a >= std::abs(d[k + 1])) {
      repaired[k] = v[k] - d[k];
      ++count;
    }
  }
  // End samples: against the line extrapolated from the next two.
  auto extrapolate = [&](int k, int a, int b) {
    return v[a] + (v[b] - v[a]) * (t[k] - t[a]) / (t[b] - t[a]);
  };
  const double e0 = v[0] - extrapolate(0, 1, 2);
  if (std::abs(e0) > 2.0 * threshold * sigma && std::abs(e0) > 2.0 * std::abs(d[1])) {
    repaired[0] = v[0] - e0;
    ++count;
  }
  const double e1 = v[n - 1] - extrapolate(n - 1, n - 2, n - 3);
  if (std::abs(e1) > 2.0 * threshold * sigma && std::abs(e1) > 2.0 * std::abs(d[n - 2])) {
    repaired[n - 1] = v[n - 1] - e1;
    ++count;
  }
  *x = repaired;
  return count;
}

SegmentData Prepare(const ExperimentLog& log, const Segment& segment, const RobotConstants& robot,
                    const IdentificationOptions& options) {
  SegmentData d;
  d.segment = segment;
  d.has_omega = log.has_omega_l;
  const auto b = log.t.begin() + segment.begin, e = log.t.begin() + segment.end;
  d.t.assign(b, e);
  d.phi.assign(log.phi_l.begin() + segment.begin, log.phi_l.begin() + segment.end);
  if (d.has_omega) {
    d.omega.assign(log.omega_l.begin() + segment.begin, log.omega_l.begin() + segment.end);
  }
  std::vector<double> force(log.F_s.begin() + segment.begin, log.F_s.begin() + segment.end);
  d.replaced =
      RepairSpikes(d.t, &force, options.hampel_threshold, options.hampel_half_window);
  d.u.resize(force.size());
  for (std::size_t k = 0; k < force.size(); ++k) {
    d.u[k] = robot.jacobian * force[k] - (log.has_tau_h ? log.tau_h[segment.begin + k] : 0.0);
  }
  if (options.interpolation == InputInterpolation::kCubic) d.slope = internal::CatmullRomSlopes(d.t, d.u);
  return d;
}

// ---------------------------------------------------------------------------
// Equation error. Integrating the model twice from a window start t_w
// (τ = t − t_w, I₁ = ∫φ, I₂ = ∫I₁, U₂ = ∬u, trapezoidal):
//   J φ(t) + C I₁(t) + K I₂(t) − U₂(t) = J φ(t_w) + (J φ̇(t_w) + C φ(t_w)) τ = c₀ + c₁ τ,
// linear in (J, C, K) and the window's (c₀, c₁). No derivative of noisy data is
// needed. The per-window (c₀, c₁) are projected out (Frisch–Waugh).
struct EquationErrorFit {
  double J = 0.0, C = 0.0, K = 0.0;
  bool ok = false;
};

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
Eigen::MatrixXd ProjectOutAffine(const Eigen::MatrixXd& cols, Eigen::Matrix<double, 2, 4>* coef) {
  const Eigen::Index n = cols.rows();
  Eigen::MatrixXd basis(n, 2);
  basis.col(0).setOnes();
  basis.col(1) = cols.col(4);
  const auto qr = basis.colPivHouseholderQr();
  *coef = qr.solve(cols.leftCols(4));
  return cols.leftCols(4) - basis * *coef;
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

EquationErrorFit FitEquationError(const std::vector<SegmentData>& data) {
  EquationErrorFit fit;
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  Eigen::MatrixXd cols;
  Eigen::Matrix<double, 2, 4> coef;
  for (const Window& w : MakeWindows(data)) {
    if (w.end - w.begin < 6) continue;
    IntegratedColumns(data[w.seg], w, &cols);
    const Eigen::MatrixXd r = ProjectOutAffine(cols, &coef);
    AtA += r.leftCols(3).transpose() * r.leftCols(3);
    Atb += r.leftCols(3).transpose() * r.col(3);
  }
  // Column scaling before solving; the columns have very different units.
  const Eigen::Vector3d scale = AtA.diagonal().cwiseSqrt().cwiseMax(1e-300).cwiseInverse();
  const Eigen::Matrix3d S = scale.asDiagonal();
  const Eigen::Vector3d y = (S * AtA * S).ldlt().solve(S * Atb);
  const Eigen::Vector3d x = S * y;
  fit.J = x(0);
  fit.C = x(1);
  fit.K = x(2);
  fit.ok = x.allFinite();
  return fit;
}

// Initial state of each segment from the first window: φ₀ = c₀/J, ω₀ = (c₁ − C φ₀)/J,
// where (c₀, c₁) fit J φ + C I₁ + K I₂ − U₂ on that window.
void InitialStates(const std::vector<SegmentData>& data, double J, double C, double K,
                   std::vector<std::array<double, 2>>* x0) {
  x0->resize(data.size());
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
    (*x0)[s] = {phi0, (c(1) - C * phi0) / J};
    if (!std::isfinite((*x0)[s][0]) || !std::isfinite((*x0)[s][1])) (*x0)[s] = {data[s].phi[0], 0.0};
  }
}

// ---------------------------------------------------------------------------
// Output error. Parameter blocks: θ = (log J_h, log C_h, log K_h) shared by the
// mode's segments, and (φ₀, ω₀) per segment. Residuals (whitened):
//   e_k = (φ_sim(t_k) − φ_k)/σ_φ  and, when logged,  (ω_sim(t_k) − ω_k)/σ_ω.
// The robust loss ρ is applied per sample inside the cost function (a Ceres loss
// on the block would act on the whole segment at once): the returned residual is
//   ẽ = sign(e) √ρ(e²),  dẽ/de = ρ'(e²) e / ẽ,
// so Σ ẽ² = Σ ρ(e²) and Ceres' Gauss–Newton model matches the robust cost's gradient.
struct Weights {
  double inv_sigma_phi = 1.0;
  double inv_sigma_omega = 1.0;
  bool use_omega = false;
};

class SegmentCost final : public ceres::CostFunction {
 public:
  SegmentCost(const SegmentData* data, const RobotConstants& robot, Weights weights,
              const ceres::LossFunction* loss, int substeps)
      : data_(data), robot_(robot), weights_(weights), loss_(loss), substeps_(substeps) {
    const int n = static_cast<int>(data->t.size());
    set_num_residuals(weights_.use_omega && data->has_omega ? 2 * n : n);
    mutable_parameter_block_sizes()->push_back(kNumParams);
    mutable_parameter_block_sizes()->push_back(2);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* theta = parameters[0];
    const double* x0 = parameters[1];
    if (jacobians == nullptr || (jacobians[0] == nullptr && jacobians[1] == nullptr)) {
      return Run<double>(theta, x0, residuals, nullptr);
    }
    return Run<ceres::Jet<double, 5>>(theta, x0, residuals, jacobians);
  }

 private:
  template <typename T>
  static double Value(const T& x) {
    if constexpr (std::is_same_v<T, double>) {
      return x;
    } else {
      return x.a;
    }
  }

  void Robustify(double e, double* r, double* slope) const {
    if (loss_ == nullptr) {
      *r = e;
      *slope = 1.0;
      return;
    }
    double rho[3];
    loss_->Evaluate(e * e, rho);
    const double root = std::sqrt(std::max(rho[0], 0.0));
    *r = e < 0 ? -root : root;
    *slope = root > 1e-150 ? rho[1] * e / *r : std::sqrt(rho[1]);
  }

  template <typename T>
  bool Run(const double* theta, const double* x0, double* residuals, double** jacobians) const {
    T p[kNumParams], s0[2];
    for (int j = 0; j < kNumParams; ++j) p[j] = T(theta[j]);
    s0[0] = T(x0[0]);
    s0[1] = T(x0[1]);
    if constexpr (!std::is_same_v<T, double>) {
      for (int j = 0; j < kNumParams; ++j) p[j].v[j] = 1.0;
      s0[0].v[3] = 1.0;
      s0[1].v[4] = 1.0;
    }
    using std::exp;
    const T J = robot_.J_plat + exp(p[0]);
    const T C = robot_.C_plat + exp(p[1]);
    const T K = exp(p[2]);
    const SegmentData& d = *data_;
    const int n = static_cast<int>(d.t.size());
    const bool omega = num_residuals() > n;
    T phi = s0[0], w = s0[1];
    for (int k = 0; k < n; ++k) {
      if (k > 0) {
        internal::Advance(J, C, K, internal::Interval(d.t, d.u, d.slope, k - 1), substeps_, &phi,
                          &w);
      }
      Emit<T>(k, phi, d.phi[k], weights_.inv_sigma_phi, residuals, jacobians);
      if (omega) Emit<T>(n + k, w, d.omega[k], weights_.inv_sigma_omega, residuals, jacobians);
    }
    for (int k = 0; k < num_residuals(); ++k) {
      if (!std::isfinite(residuals[k])) return false;
    }
    return true;
  }

  template <typename T>
  void Emit(int row, const T& simulated, double measured, double inv_sigma, double* residuals,
            double** jacobians) const {
    const double e = (Value(simulated) - measured) * inv_sigma;
    double slope = 1.0;
    Robustify(e, &residuals[row], &slope);
    if constexpr (!std::is_same_v<T, double>) {
      const double g = slope * inv_sigma;
      if (jacobians[0] != nullptr) {
        for (int j = 0; j < kNumParams; ++j) jacobians[0][row * kNumParams + j] = g * simulated.v[j];
      }
      if (jacobians[1] != nullptr) {
        jacobians[1][row * 2 + 0] = g * simulated.v[3];
        jacobians[1][row * 2 + 1] = g * simulated.v[4];
      }
    }
  }

  const SegmentData* data_;
  RobotConstants robot_;
  Weights weights_;
  const ceres::LossFunction* loss_;
  int substeps_;
};

std::unique_ptr<ceres::LossFunction> MakeLoss(RobustLoss kind, double scale) {
  switch (kind) {
    case RobustLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case RobustLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
    case RobustLoss::kNone:
      break;
  }
  return nullptr;
}

HumanParameters FromLog(const std::array<double, kNumParams>& theta) {
  return {std::exp(theta[0]), std::exp(theta[1]), std::exp(theta[2])};
}

// Robust noise level: σ from the MAD, then the RMS of the residuals within 4σ.
double NoiseLevel(const std::vector<double>& e) {
  if (e.empty()) return 0.0;
  const double med = Median(e);
  std::vector<double> dev(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) dev[k] = std::abs(e[k] - med);
  const double mad = kMadToSigma * Median(dev);
  double sum = 0.0;
  std::size_t count = 0;
  for (double v : e) {
    if (mad == 0.0 || std::abs(v) <= 4.0 * mad) {
      sum += v * v;
      ++count;
    }
  }
  return count > 0 ? std::sqrt(sum / count) : mad;
}

struct Residuals {
  std::vector<double> phi, omega;
  double phi_sum_sq = 0.0, phi_measured_var = 0.0;
  std::size_t count = 0;
};

Residuals ComputeResiduals(const std::vector<SegmentData>& data, const RobotConstants& robot,
                           const HumanParameters& human,
                           const std::vector<std::array<double, 2>>& x0, int substeps) {
  Residuals r;
  std::vector<double> phi, omega;
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t s = 0; s < data.size(); ++s) {
    const SegmentData& d = data[s];
    const int n = static_cast<int>(d.t.size());
    double p = x0[s][0], w = x0[s][1];
    const double J = robot.J_plat + human.J_h, C = robot.C_plat + human.C_h, K = human.K_h;
    for (int k = 0; k < n; ++k) {
      if (k > 0) internal::Advance(J, C, K, internal::Interval(d.t, d.u, d.slope, k - 1), substeps, &p, &w);
      r.phi.push_back(p - d.phi[k]);
      r.phi_sum_sq += (p - d.phi[k]) * (p - d.phi[k]);
      if (d.has_omega) r.omega.push_back(w - d.omega[k]);
      sum += d.phi[k];
      sum_sq += d.phi[k] * d.phi[k];
      ++r.count;
    }
  }
  if (r.count > 0) {
    const double mean = sum / r.count;
    r.phi_measured_var = std::max(0.0, sum_sq / r.count - mean * mean);
  }
  return r;
}

std::string Num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}


// The Newey–West covariance of the θ block (see FitMode). Rows of block s are
// φ_0..φ_{n−1} then (when present) ω_0..ω_{n−1}; columns are θ then the (φ₀, ω₀)
// of each segment in order.
Eigen::Matrix3d HacCovariance(const std::vector<SegmentData>& data,
                              const std::vector<double>& residuals, const ceres::CRSMatrix& crs,
                              const Eigen::MatrixXd& JtJ, bool omega_rows, double max_lag_seconds,
                              int* bandwidth) {
  const int p = crs.num_cols;
  // Scores g_k restricted to the 5 columns (θ, own x0) a segment touches.
  std::vector<std::vector<Eigen::Matrix<double, 5, 1>>> scores(data.size());
  std::vector<std::vector<double>> phi_res(data.size());
  int row = 0;
  for (std::size_t s = 0; s < data.size(); ++s) {
    const int n = static_cast<int>(data[s].t.size());
    scores[s].assign(n, Eigen::Matrix<double, 5, 1>::Zero());
    phi_res[s].resize(n);
    const int col0 = kNumParams + 2 * static_cast<int>(s);
    auto add = [&](int r, int k) {
      for (int a = crs.rows[r]; a < crs.rows[r + 1]; ++a) {
        const int c = crs.cols[a];
        const int local = c < kNumParams ? c : (c - col0 + kNumParams);
        if (local >= 0 && local < 5) scores[s][k](local) += crs.values[a] * residuals[r];
      }
    };
    for (int k = 0; k < n; ++k) {
      add(row + k, k);
      phi_res[s][k] = residuals[row + k];
    }
    row += n;
    if (omega_rows && data[s].has_omega) {
      for (int k = 0; k < n; ++k) add(row + k, k);
      row += n;
    }
  }
  // Bandwidth: 1.5 × the last lag at which the pooled φ-residual autocorrelation
  // is still above max(0.05, 3/√N), searched up to max_lag_seconds.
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
  for (const auto& r : phi_res) for (double v : r) r0 += v * v;
  const double threshold = std::max(0.05, 3.0 / std::sqrt(std::max<double>(1.0, total)));
  int last = 0;
  for (int l = 1; l <= max_lag && r0 > 0; ++l) {
    double acc = 0.0;
    for (const auto& r : phi_res) {
      for (std::size_t k = 0; k + l < r.size(); ++k) acc += r[k] * r[k + l];
    }
    if (std::abs(acc / r0) > threshold) last = l;
  }
  const int L = std::min(max_lag, static_cast<int>(std::ceil(1.5 * last)) + 1);
  *bandwidth = L;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(p, p);
  for (std::size_t s = 0; s < data.size(); ++s) {
    const int n = static_cast<int>(scores[s].size());
    const Eigen::Map<const Eigen::Matrix<double, 5, Eigen::Dynamic>> g(scores[s].data()->data(), 5, n);
    Eigen::Matrix<double, 5, 5> Ms = g * g.transpose();
    for (int l = 1; l <= std::min(L, n - 1); ++l) {
      const double w = 1.0 - static_cast<double>(l) / (L + 1);
      const Eigen::Matrix<double, 5, 5> G = g.leftCols(n - l) * g.rightCols(n - l).transpose();
      Ms += w * (G + G.transpose());
    }
    int idx[5] = {0, 1, 2, kNumParams + 2 * static_cast<int>(s), kNumParams + 2 * static_cast<int>(s) + 1};
    for (int a = 0; a < 5; ++a) {
      for (int b = 0; b < 5; ++b) M(idx[a], idx[b]) += Ms(a, b);
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(JtJ);
  const Eigen::VectorXd ev = eig.eigenvalues();
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(p);
  for (int a = 0; a < p; ++a) inv(a) = ev(a) > 1e-14 * ev.maxCoeff() ? 1.0 / ev(a) : 0.0;
  const Eigen::MatrixXd Binv = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  const Eigen::MatrixXd cov = Binv * M * Binv;
  return cov.topLeftCorner<3, 3>();
}

// Ceres logs through glog; its outcomes are reported in the result instead.
class QuietGlog {
 public:
  QuietGlog() : saved_(FLAGS_minloglevel) { FLAGS_minloglevel = google::GLOG_FATAL; }
  ~QuietGlog() { FLAGS_minloglevel = saved_; }
  QuietGlog(const QuietGlog&) = delete;
  QuietGlog& operator=(const QuietGlog&) = delete;

 private:
  int saved_;
};

ModeEstimate FitMode(int mode, const std::vector<SegmentData>& data, const RobotConstants& robot,
                     const IdentificationOptions& options, std::vector<std::string>* warnings) {
  const QuietGlog quiet;
  ModeEstimate est;
  est.mode = mode;
  est.segments = static_cast<int>(data.size());
  for (const auto& d : data) {
    est.samples += static_cast<int>(d.t.size());
    est.replaced_force_samples += d.replaced;
  }
  const std::string tag = "mode " + std::to_string(mode) + ": ";

  // 1. Equation-error start.
  const EquationErrorFit ee = FitEquationError(data);
  double J = ee.J, C = ee.C, K = ee.K;
  est.initial = {J - robot.J_plat, C - robot.C_plat, K};
  const double J_floor = 0.1 * robot.J_plat;
  if (!ee.ok || !(est.initial.K_h > 0)) {
    warnings->push_back(tag + "equation-error estimate of K_h is not positive (" +
                        Num(est.initial.K_h) + "); starting the output-error fit from a guess");
    K = ee.ok && std::abs(K) > 0 ? std::abs(K) : 1.0;
  }
  if (!ee.ok || !(est.initial.J_h > 0)) {
    warnings->push_back(tag + "equation-error estimate of J_h is not positive (" +
                        Num(est.initial.J_h) + "); starting the output-error fit from a guess");
    J = robot.J_plat + J_floor;
  }
  const double C_floor = std::max(0.1 * robot.C_plat, 0.05 * std::sqrt(K * J));
  if (!ee.ok || !(est.initial.C_h > 0)) {
    warnings->push_back(tag + "equation-error estimate of C_h is not positive (" +
                        Num(est.initial.C_h) + "); starting the output-error fit from a guess");
    C = robot.C_plat + C_floor;
  }
  std::array<double, kNumParams> theta = {std::log(J - robot.J_plat), std::log(C - robot.C_plat),
                                          std::log(K)};
  std::vector<std::array<double, 2>> x0;
  InitialStates(data, J, C, K, &x0);

  // 2. Output error: an unweighted φ-only round, then whitened rounds with the robust loss.
  Weights weights;
  bool any_omega = false;
  for (const auto& d : data) any_omega = any_omega || d.has_omega;
  ceres::Solver::Summary summary;
  std::unique_ptr<ceres::LossFunction> loss;
  double variance_factor = 1.0;
  std::unique_ptr<ceres::Problem> problem;
  for (int round = 0; round <= options.noise_rounds; ++round) {
    if (round > 0) loss = MakeLoss(options.loss, options.loss_scale);
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    problem = std::make_unique<ceres::Problem>(problem_options);
    problem->AddParameterBlock(theta.data(), kNumParams);
    for (std::size_t s = 0; s < data.size(); ++s) {
      problem->AddResidualBlock(
          new SegmentCost(&data[s], robot, weights, loss.get(), options.substeps), nullptr,
          theta.data(), x0[s].data());
    }
    // Keep log-parameters in a sane range (a factor e^±30 of 1 SI unit).
    for (int j = 0; j < kNumParams; ++j) {
      problem->SetParameterLowerBound(theta.data(), j, -30.0);
      problem->SetParameterUpperBound(theta.data(), j, 30.0);
    }
    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::DENSE_SCHUR;
    solver_options.max_num_iterations = options.max_iterations;
    solver_options.function_tolerance = 1e-12;
    solver_options.gradient_tolerance = 1e-14;
    solver_options.parameter_tolerance = 1e-12;
    solver_options.num_threads = options.num_threads;
    solver_options.logging_type = ceres::SILENT;
    if (std::getenv("MJLS_CHECK_GRADIENTS")) solver_options.check_gradients = true;
    ceres::Solve(solver_options, problem.get(), &summary);
    est.iterations += static_cast<int>(summary.iterations.size());

    // Re-estimate the noise levels from the residuals at the new solution.
    const Residuals r = ComputeResiduals(data, robot, FromLog(theta), x0, options.substeps);
    double rms_phi = std::sqrt(r.phi_measured_var);
    est.sigma_phi = std::max(NoiseLevel(r.phi), 1e-12 * (1.0 + rms_phi));
    weights.inv_sigma_phi = 1.0 / est.sigma_phi;
    if (any_omega) {
      est.sigma_omega = std::max(NoiseLevel(r.omega), 1e-12);
      weights.inv_sigma_omega = 1.0 / est.sigma_omega;
      weights.use_omega = true;
    }
    est.nrmse = r.phi_measured_var > 0 ? std::sqrt(r.phi_sum_sq / r.count / r.phi_measured_var)
                                       : std::numeric_limits<double>::quiet_NaN();
    const int dof = summary.num_residuals - summary.num_effective_parameters;
    variance_factor = dof > 0 ? 2.0 * summary.final_cost / dof : 1.0;
  }
  // The last round's problem was built with the weights estimated in the round
  // before; the covariance below uses it as solved.
  est.converged = summary.termination_type == ceres::CONVERGENCE;
  est.message = summary.message;
  est.estimate = FromLog(theta);
  if (!est.converged) {
    warnings->push_back(tag + "output-error fit did not converge (" + summary.message + ")");
  }

  // 3. Conditioning: reciprocal condition number of the column-scaled Jacobian.
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, &residuals, nullptr, &crs);
  const int p = crs.num_cols;
  Eigen::MatrixXd JtJ = Eigen::MatrixXd::Zero(p, p);
  for (int row = 0; row < crs.num_rows; ++row) {
    for (int a = crs.rows[row]; a < crs.rows[row + 1]; ++a) {
      for (int b = crs.rows[row]; b < crs.rows[row + 1]; ++b) {
        JtJ(crs.cols[a], crs.cols[b]) += crs.values[a] * crs.values[b];
      }
    }
  }
  {
    const Eigen::VectorXd d = JtJ.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd scaled = d.asDiagonal() * JtJ * d.asDiagonal();
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(scaled).eigenvalues();
    est.reciprocal_condition =
        ev.maxCoeff() > 0 ? std::sqrt(std::max(0.0, ev.minCoeff()) / ev.maxCoeff()) : 0.0;
    if (est.reciprocal_condition < options.ill_conditioned_rcond) {
      warnings->push_back(tag + "the problem is ill-conditioned (reciprocal condition number " +
                          Num(est.reciprocal_condition) + " of the scaled Jacobian)");
    }
  }

  // 4. Covariance of the log-parameters. ceres::Covariance gives (J̃ᵀJ̃)⁻¹ for the
  // whitened residuals and detects rank deficiency. White residuals would make
  // that, times the variance factor s² = Σẽ²/(m − p), the covariance. But F_s
  // noise enters through the dynamics, so the residuals are coloured (resonant);
  // the kHac model then uses the sandwich (Newey–West, Bartlett weights)
  //   Σ = B⁻¹ M B⁻¹,  B = J̃ᵀJ̃,  M = Σ_l w_l Σ_k (g_k g_{k+l}ᵀ + g_{k+l} g_kᵀ),
  // g_k = Σ_rows(k) J̃_rowᵀ ẽ_row the score of sample k, lags within a segment only,
  // bandwidth L from the residual autocorrelation.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto& row : est.covariance) row.fill(nan);
  est.std_error.fill(nan);
  for (auto& ci : est.ci95) ci = {nan, nan};
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  cov_options.null_space_rank = 0;
  cov_options.min_reciprocal_condition_number = 1e-14;
  cov_options.num_threads = options.num_threads;
  ceres::Covariance covariance(cov_options);
  std::vector<std::pair<const double*, const double*>> blocks = {{theta.data(), theta.data()}};
  // A scaled reciprocal condition number below √1e-14 means the normal matrix
  // is numerically singular: do not ask Ceres (which would log to stderr).
  est.covariance_ok = est.reciprocal_condition >= kRankDeficientRcond;
  if (est.covariance_ok) est.covariance_ok = covariance.Compute(blocks, problem.get());
  if (est.covariance_ok) {
    Eigen::Matrix3d cov_log;
    {
      double buffer[kNumParams * kNumParams];
      covariance.GetCovarianceBlock(theta.data(), theta.data(), buffer);
      cov_log = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(buffer) * variance_factor;
    }
    if (options.covariance == CovarianceModel::kHac) {
      cov_log = HacCovariance(data, residuals, crs, JtJ, weights.use_omega, options.max_hac_lag_seconds,
                              &est.hac_bandwidth);
    }
    const double value[kNumParams] = {est.estimate.J_h, est.estimate.C_h, est.estimate.K_h};
    for (int a = 0; a < kNumParams; ++a) {
      for (int b = 0; b < kNumParams; ++b) {
        est.covariance[a][b] = cov_log(a, b) * value[a] * value[b];
      }
      const double s_log = std::sqrt(std::max(0.0, cov_log(a, a)));
      est.std_error[a] = value[a] * s_log;
      // The interval is symmetric for log θ, so it stays positive.
      est.ci95[a] = {value[a] * std::exp(-kZ95 * s_log), value[a] * std::exp(kZ95 * s_log)};
      if (s_log > options.poorly_identified_rel_std) {
        warnings->push_back(tag + kParamNames[a] + " is poorly identified (relative standard error " +
                            Num(s_log) + "): the data hardly constrain it");
      }
    }
  } else {
    warnings->push_back(tag + "the covariance is rank deficient: at least one parameter is not "
                              "identifiable from these data (no standard errors reported)");
  }
  for (int j = 0; j < kNumParams; ++j) {
    if (theta[j] <= -29.0) {
      warnings->push_back(tag + kParamNames[j] + " went to zero: not identifiable from these data");
    }
  }
  if (est.replaced_force_samples > 0) {
    warnings->push_back(tag + std::to_string(est.replaced_force_samples) +
                        " F_s spike(s) replaced by interpolation before fitting");
  }
  return est;
}

}  // namespace

const char* ToString(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone:
      return "none";
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
  }
  return "unknown";
}

bool FromString(const std::string& name, RobustLoss* loss) {
  for (RobustLoss l : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    if (name == ToString(l)) {
      *loss = l;
      return true;
    }
  }
  return false;
}

const char* ToString(InputInterpolation interpolation) {
  return interpolation == InputInterpolation::kLinear ? "linear" : "cubic";
}

bool FromString(const std::string& name, InputInterpolation* interpolation) {
  if (name == "linear") {
    *interpolation = InputInterpolation::kLinear;
  } else if (name == "cubic") {
    *interpolation = InputInterpolation::kCubic;
  } else {
    return false;
  }
  return true;
}

const char* ToString(CovarianceModel model) {
  return model == CovarianceModel::kWhite ? "white" : "hac";
}

bool FromString(const std::string& name, CovarianceModel* model) {
  if (name == "white") {
    *model = CovarianceModel::kWhite;
  } else if (name == "hac") {
    *model = CovarianceModel::kHac;
  } else {
    return false;
  }
  return true;
}

bool RobotConstants::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (!(std::isfinite(J_plat) && J_plat > 0)) return fail("robot.J_plat: expected a positive number, got " + Num(J_plat));
  if (!(std::isfinite(C_plat) && C_plat >= 0)) return fail("robot.C_plat: expected a non-negative number, got " + Num(C_plat));
  if (!(std::isfinite(jacobian) && jacobian != 0)) return fail("robot.jacobian: expected a non-zero number, got " + Num(jacobian));
  return true;
}

bool IdentificationOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (num_modes < 0) return fail("num_modes: expected >= 0, got " + std::to_string(num_modes));
  if (!(gap_factor > 1.0)) return fail("gap_factor: expected > 1, got " + Num(gap_factor));
  if (min_segment_samples < 6) return fail("min_segment_samples: expected >= 6");
  if (min_mode_samples < 10) return fail("min_mode_samples: expected >= 10");
  if (substeps < 1 || substeps > 1000) return fail("substeps: expected 1..1000");
  if (!(loss_scale > 0)) return fail("loss_scale: expected > 0");
  if (!(hampel_threshold >= 0)) return fail("hampel_threshold: expected >= 0");
  if (hampel_half_window < 1) return fail("hampel_half_window: expected >= 1");
  if (noise_rounds < 1) return fail("noise_rounds: expected >= 1");
  if (max_iterations < 1) return fail("max_iterations: expected >= 1");
  if (num_threads < 1) return fail("num_threads: expected >= 1");
  if (!(max_hac_lag_seconds > 0)) return fail("max_hac_lag_seconds: expected > 0");
  return true;
}

int ValidateLogs(const std::vector<ExperimentLog>& logs, const IdentificationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("identification options: " + why);
  if (logs.empty()) throw std::invalid_argument("no log given");
  int s = options.num_modes;
  for (const auto& log : logs) {
    if (log.size() == 0) throw std::invalid_argument(log.source + ": empty log");
    if (options.num_modes == 0) s = std::max(s, *std::max_element(log.mode.begin(), log.mode.end()));
  }
  for (const auto& log : logs) {
    for (std::size_t k = 0; k < log.size(); ++k) {
      if (log.mode[k] < 1 || log.mode[k] > s) {
        throw std::invalid_argument(log.source + ":" + std::to_string(log.line[k]) +
                                    ": column 'mode': label " + std::to_string(log.mode[k]) +
                                    " outside 1.." + std::to_string(s));
      }
    }
  }
  std::vector<int> samples(s + 1, 0), segments(s + 1, 0);
  for (std::size_t i = 0; i < logs.size(); ++i) {
    for (const Segment& seg : SplitSegments(logs[i], static_cast<int>(i), options.gap_factor)) {
      if (static_cast<int>(seg.size()) < options.min_segment_samples) continue;
      samples[seg.mode] += static_cast<int>(seg.size());
      ++segments[seg.mode];
    }
  }
  for (int m = 1; m <= s; ++m) {
    if (samples[m] < options.min_mode_samples) {
      std::string files;
      for (const auto& log : logs) files += (files.empty() ? "" : ", ") + log.source;
      throw std::invalid_argument(
          files + ": column 'mode': too little data to identify mode " + std::to_string(m) + " (" +
          std::to_string(samples[m]) + " samples in " + std::to_string(segments[m]) +
          " segment(s) of at least " + std::to_string(options.min_segment_samples) +
          " samples; need at least " + std::to_string(options.min_mode_samples) + ")");
    }
  }
  return s;
}

IdentificationResult Identify(const std::vector<ExperimentLog>& logs, const RobotConstants& robot,
                              const IdentificationOptions& options) {
  std::string why;
  if (!robot.IsValid(&why)) throw std::invalid_argument(why);
  const int s = ValidateLogs(logs, options);

  IdentificationResult result;
  std::vector<std::vector<SegmentData>> per_mode(s + 1);
  for (std::size_t i = 0; i < logs.size(); ++i) {
    int dropped = 0;
    for (const Segment& seg : SplitSegments(logs[i], static_cast<int>(i), options.gap_factor)) {
      if (static_cast<int>(seg.size()) < options.min_segment_samples) {
        ++dropped;
        continue;
      }
      per_mode[seg.mode].push_back(Prepare(logs[i], seg, robot, options));
    }
    if (dropped > 0) {
      result.warnings.push_back(logs[i].source + ": " + std::to_string(dropped) +
                                " segment(s) shorter than " +
                                std::to_string(options.min_segment_samples) +
                                " samples ignored");
    }
  }
  for (int m = 1; m <= s; ++m) {
    result.modes.push_back(FitMode(m, per_mode[m], robot, options, &result.warnings));
  }
  return result;
}

void SimulateSegment(const ExperimentLog& log, const Segment& segment, const RobotConstants& robot,
                     const HumanParameters& human, double phi0, double omega0,
                     const IdentificationOptions& options, std::vector<double>* phi,
                     std::vector<double>* omega) {
  const SegmentData d = Prepare(log, segment, robot, options);
  phi->clear();
  omega->clear();
  const double J = robot.J_plat + human.J_h, C = robot.C_plat + human.C_h, K = human.K_h;
  double p = phi0, w = omega0;
  for (std::size_t k = 0; k < d.t.size(); ++k) {
    if (k > 0) {
      internal::Advance(J, C, K, internal::Interval(d.t, d.u, d.slope, k - 1), options.substeps,
                        &p, &w);
    }
    phi->push_back(p);
    omega->push_back(w);
  }
}

}  // namespace mjls::identification
