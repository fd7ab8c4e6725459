#pragma once

// The spectral radius of a real square matrix from its eigenvalues only: the
// radii path of core::StabilityKernel and core::SpectralRadius. Bit for bit
// what Eigen's EigenSolver(A, false) gives for max |λ|, at a fraction of its
// cost (the SRPAR second-moment operator, 20×20: about half).
//
// The same algorithm (Eigen 3.4's RealSchur: Hessenberg reduction, Francis
// double-shift QR with Eigen's shifts and deflation tests, eigenvalues read
// off the quasi-triangular T as EigenSolver reads them) in the same floating-
// point operations, minus the work that cannot change an eigenvalue:
// - the reflections on the left stop at the active window's last column (the
//   columns right of it hold converged blocks, never read again);
// - the 2×2 rotations of converged real pairs touch the pair's block only;
// - the eigenvalues are read as each block converges, without forming T.
// The reflections on the right keep every row above the window: Eigen's
// deflation test is relative to the current diagonal, so a split that
// passed once can be undone later and those rows rejoin the window.
// `tests/core/spectral_radius_test` checks bit equality against
// EigenSolver on random, defective, clustered and graded matrices and on
// SRPAR loops.

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace mjls::core {

/// max |λ| over the eigenvalues of a real square matrix, reusing its
/// workspace (`N` fixed: no heap allocation). Not thread-safe: one per thread.
template <int N>
class SpectralRadiusSolver {
 public:
  using Mat = Eigen::Matrix<double, N, N>;

  /// r_σ(A) for finite A; NaN where EigenSolver reports a failure (no
  /// convergence in 40·n iterations, or a non-finite eigenvalue).
  double Compute(const Mat& A) {
    const double scale = A.cwiseAbs().maxCoeff();
    if (scale < std::numeric_limits<double>::min()) return 0.0;
    hessenberg_.compute(A / scale);
    T_ = hessenberg_.matrixH();
    return FromHessenberg(scale);
  }

 private:
  static constexpr double kEps = std::numeric_limits<double>::epsilon();
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  double& t(Eigen::Index r, Eigen::Index c) { return T_(r, c); }

  // RealSchur::computeFromHessenberg, eigenvalues only.
  double FromHessenberg(double scale) {
    const int n = static_cast<int>(T_.rows());
    double norm = 0.0;  // the L1 norm of T, summed as Eigen sums it
    for (int j = 0; j < n; ++j) norm += T_.col(j).segment(0, std::min(n, j + 2)).cwiseAbs().sum();
    if (norm == 0.0) return 0.0;
    const double negligible = std::max(norm * kEps * kEps, std::numeric_limits<double>::min());
    const int max_iterations = 40 * n;
    int iu = n - 1, iter = 0, total = 0;
    double exshift = 0.0, radius = 0.0;
    while (iu >= 0) {
      const int il = SmallSubdiagonal(iu, negligible);
      if (il == iu) {  // one real root
        const double lambda = (t(iu, iu) + exshift) * scale;
        if (!std::isfinite(lambda)) return kNaN;
        radius = std::max(radius, std::abs(lambda));
        iu -= 1;
        iter = 0;
      } else if (il == iu - 1) {  // two roots
        const double r = SplitOffTwoRows(iu, exshift, scale);
        if (!std::isfinite(r)) return kNaN;
        radius = std::max(radius, r);
        iu -= 2;
        iter = 0;
      } else {
        double shift[3];
        ComputeShift(iu, iter, &exshift, shift);
        ++iter;
        if (++total > max_iterations) return kNaN;
        FrancisStep(il, iu, shift);
      }
    }
    return radius;
  }

  int SmallSubdiagonal(int iu, double negligible) {
    int res = iu;
    while (res > 0) {
      const double s = std::max((std::abs(t(res - 1, res - 1)) + std::abs(t(res, res))) * kEps, negligible);
      if (std::abs(t(res, res - 1)) <= s) break;
      --res;
    }
    return res;
  }

  // The larger modulus of the 2×2 block at rows iu−1, iu (NaN if not finite).
  double SplitOffTwoRows(int iu, double exshift, double scale) {
    const double p = 0.5 * (t(iu - 1, iu - 1) - t(iu, iu));
    const double q = p * p + t(iu, iu - 1) * t(iu - 1, iu);
    t(iu, iu) += exshift;
    t(iu - 1, iu - 1) += exshift;
    if (q >= 0.0) {  // two real roots: rotate the block upper triangular
      const double z = std::sqrt(std::abs(q));
      Eigen::JacobiRotation<double> rot;
      rot.makeGivens(p >= 0.0 ? p + z : p - z, t(iu, iu - 1));
      // Rows (left, rot.adjoint()) then columns (right, rot.transpose()):
      // both rotate x, y to c·x − s·y, c·y + s·x.
      const double c = rot.c(), s = rot.s();
      for (int j = iu - 1; j <= iu; ++j) Rotate(c, s, &t(iu - 1, j), &t(iu, j));
      for (int i = iu - 1; i <= iu; ++i) Rotate(c, s, &t(i, iu - 1), &t(i, iu));
      const double a = t(iu - 1, iu - 1) * scale, d = t(iu, iu) * scale;
      if (!std::isfinite(a) || !std::isfinite(d)) return kNaN;
      return std::max(std::abs(a), std::abs(d));
    }
    // A complex pair, read from the scaled block as EigenSolver reads it.
    const double a = t(iu - 1, iu - 1) * scale, b = t(iu - 1, iu) * scale;
    const double c = t(iu, iu - 1) * scale, d = t(iu, iu) * scale;
    const double half = 0.5 * (a - d);
    const double maxval = std::max(std::abs(half), std::max(std::abs(c), std::abs(b)));
    const double t0 = c / maxval, t1 = b / maxval, p0 = half / maxval;
    const double imag = maxval * std::sqrt(std::abs(p0 * p0 + t0 * t1));
    const std::complex<double> lambda(d + half, imag);
    if (!std::isfinite(lambda.real()) || !std::isfinite(lambda.imag())) return kNaN;
    return std::abs(lambda);
  }

  static void Rotate(double c, double s, double* x, double* y) {
    const double xi = *x, yi = *y;
    *x = c * xi + (-s) * yi;
    *y = s * xi + c * yi;
  }

  // Wilkinson's and MATLAB's exceptional shifts at iterations 10 and 30.
  void ComputeShift(int iu, int iter, double* exshift, double* shift) {
    shift[0] = t(iu, iu);
    shift[1] = t(iu - 1, iu - 1);
    shift[2] = t(iu, iu - 1) * t(iu - 1, iu);
    if (iter == 10) {
      *exshift += shift[0];
      for (int i = 0; i <= iu; ++i) t(i, i) -= shift[0];
      const double s = std::abs(t(iu, iu - 1)) + std::abs(t(iu - 1, iu - 2));
      shift[0] = 0.75 * s;
      shift[1] = 0.75 * s;
      shift[2] = -0.4375 * s * s;
    }
    if (iter == 30) {
      double s = (shift[1] - shift[0]) / 2.0;
      s = s * s + shift[2];
      if (s > 0.0) {
        s = std::sqrt(s);
        if (shift[1] < shift[0]) s = -s;
        s = s + (shift[1] - shift[0]) / 2.0;
        s = shift[0] - shift[2] / s;
        *exshift += s;
        for (int i = 0; i <= iu; ++i) t(i, i) -= s;
        shift[0] = shift[1] = shift[2] = 0.964;
      }
    }
  }

  // Where the implicit double shift starts (RealSchur::initFrancisQRStep).
  int FirstHouseholderVector(int il, int iu, const double* shift, Eigen::Vector3d* v) {
    int im = iu - 2;
    for (; im >= il; --im) {
      const double Tmm = t(im, im);
      const double r = shift[0] - Tmm;
      const double s = shift[1] - Tmm;
      (*v)(0) = (r * s - shift[2]) / t(im + 1, im) + t(im, im + 1);
      (*v)(1) = t(im + 1, im + 1) - Tmm - r - s;
      (*v)(2) = t(im + 2, im + 1);
      if (im == il) break;
      const double lhs = t(im, im - 1) * (std::abs((*v)(1)) + std::abs((*v)(2)));
      const double rhs = (*v)(0) * (std::abs(t(im - 1, im - 1)) + std::abs(Tmm) + std::abs(t(im + 1, im + 1)));
      if (std::abs(lhs) < kEps * rhs) break;
    }
    return im;
  }

  // The reflection I − τ v vᵀ, v = (1, e), on rows k, k+1[, k+2] from the
  // left (columns k..iu) and on columns k, k+1[, k+2] from the right (rows
  // 0..last): applyHouseholderOnTheLeft/Right's operations per entry.
  template <int L>
  void Reflect(int k, int iu, int last, const double* e, double tau) {
    double te[L];
    for (int l = 0; l < L; ++l) te[l] = tau * e[l];
    for (int j = k; j <= iu; ++j) {
      double w = e[0] * t(k + 1, j);
      for (int l = 1; l < L; ++l) w += e[l] * t(k + 1 + l, j);
      w += t(k, j);
      t(k, j) -= tau * w;
      for (int l = 0; l < L; ++l) t(k + 1 + l, j) -= w * te[l];
    }
    for (int i = 0; i <= last; ++i) {
      double w = t(i, k + 1) * e[0];
      for (int l = 1; l < L; ++l) w += t(i, k + 1 + l) * e[l];
      w += t(i, k);
      const double tw = tau * w;
      t(i, k) -= tw;
      for (int l = 0; l < L; ++l) t(i, k + 1 + l) -= e[l] * tw;
    }
  }

  // One Francis double-shift step on the window il..iu (RealSchur::performFrancisQRStep).
  void FrancisStep(int il, int iu, const double* shift) {
    Eigen::Vector3d first;
    const int im = FirstHouseholderVector(il, iu, shift, &first);
    for (int k = im; k <= iu - 2; ++k) {
      const Eigen::Vector3d v = k == im ? first : Eigen::Vector3d(t(k, k - 1), t(k + 1, k - 1), t(k + 2, k - 1));
      double tau, beta;
      Eigen::Vector2d e;
      v.makeHouseholder(e, tau, beta);
      if (beta == 0.0) continue;
      if (k == im && k > il)
        t(k, k - 1) = -t(k, k - 1);
      else if (k != im)
        t(k, k - 1) = beta;
      if (tau != 0.0) Reflect<2>(k, iu, std::min(iu, k + 3), e.data(), tau);
    }
    const Eigen::Vector2d v(t(iu - 1, iu - 2), t(iu, iu - 2));
    double tau, beta;
    Eigen::Matrix<double, 1, 1> e;
    v.makeHouseholder(e, tau, beta);
    if (beta != 0.0) {
      t(iu - 1, iu - 2) = beta;
      if (tau != 0.0) Reflect<1>(iu - 1, iu, iu, e.data(), tau);
    }
    for (int i = im + 2; i <= iu; ++i) {  // round-off below the subdiagonal
      t(i, i - 2) = 0.0;
      if (i > im + 2) t(i, i - 3) = 0.0;
    }
  }

  Eigen::HessenbergDecomposition<Mat> hessenberg_;
  Mat T_;
};

}  // namespace mjls::core
