#pragma once

// The load side model, private to the library:
//   J φ̈ + C φ̇ + K φ = u(t),  J = J_plat + J_h, C = C_plat + C_h, K = K_h,
//   u = 𝒥 F_s − τ_h.
// State (φ, ω). Templated on the scalar so that Ceres Jets flow through it.

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "mjls/core/format.h"
#include "mjls/hri/srpar.h"

namespace mjls::identification::internal {

/// The load side of the robot, the only part identification uses: throws
/// std::invalid_argument naming the scenario key unless J_plat > 0, C_plat ≥ 0
/// and jacobian ≠ 0, all finite.
inline void ValidateLoadSide(const hri::RobotParameters& robot) {
  auto fail = [](const char* key, const char* expected, double value) {
    throw std::invalid_argument(std::string(key) + ": expected " + expected + ", got " +
                                core::FormatNumber(value, 4));
  };
  if (!(std::isfinite(robot.J_plat) && robot.J_plat > 0)) {
    fail("robot.J_plat", "a positive number", robot.J_plat);
  }
  if (!(std::isfinite(robot.C_plat) && robot.C_plat >= 0)) {
    fail("robot.C_plat", "a non-negative number", robot.C_plat);
  }
  if (!(std::isfinite(robot.jacobian) && robot.jacobian != 0)) {
    fail("robot.jacobian", "a non-zero number", robot.jacobian);
  }
}

/// The input over one sample interval [t_k, t_k + h] as a cubic Hermite
/// polynomial in s = (t − t_k)/h from the end values (ua, ub) and end slopes
/// (ma, mb, in units per second). With ma = mb = (ub − ua)/h it is linear.
struct InputInterval {
  double ua = 0, ub = 0, ma = 0, mb = 0, h = 0;
  double At(double s) const {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * ua + (s3 - 2 * s2 + s) * h * ma + (-2 * s3 + 3 * s2) * ub +
           (s3 - s2) * h * mb;
  }
};

/// One classical RK4 step of length h with input values at the start, middle and end.
template <typename T>
inline void Rk4Step(const T& J, const T& C, const T& K, double u0, double u_mid, double u1,
                    double h, T* phi, T* omega) {
  const T inv_J = T(1.0) / J;
  auto acc = [&](const T& p, const T& w, double u) { return (u - C * w - K * p) * inv_J; };
  const T k1p = *omega;
  const T k1w = acc(*phi, *omega, u0);
  const T p2 = *phi + 0.5 * h * k1p, w2 = *omega + 0.5 * h * k1w;
  const T k2p = w2;
  const T k2w = acc(p2, w2, u_mid);
  const T p3 = *phi + 0.5 * h * k2p, w3 = *omega + 0.5 * h * k2w;
  const T k3p = w3;
  const T k3w = acc(p3, w3, u_mid);
  const T p4 = *phi + h * k3p, w4 = *omega + h * k3w;
  const T k4p = w4;
  const T k4w = acc(p4, w4, u1);
  *phi = *phi + (h / 6.0) * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
  *omega = *omega + (h / 6.0) * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
}

/// Advances over one sample interval with `substeps` RK4 steps.
template <typename T>
inline void Advance(const T& J, const T& C, const T& K, const InputInterval& in, int substeps,
                    T* phi, T* omega) {
  const double h = in.h / substeps;
  for (int j = 0; j < substeps; ++j) {
    const double s0 = static_cast<double>(j) / substeps;
    const double s1 = static_cast<double>(j + 1) / substeps;
    Rk4Step(J, C, K, in.At(s0), in.At(0.5 * (s0 + s1)), in.At(s1), h, phi, omega);
  }
}

/// Node slopes of sampled u(t) for the interpolation: Catmull–Rom (central
/// differences, one-sided at the ends) when `cubic`, else none (linear).
/// Interval k is then {u_k, u_{k+1}, m_k, m_{k+1}} (cubic) or chords (linear).
inline InputInterval Interval(const std::vector<double>& t, const std::vector<double>& u,
                              const std::vector<double>& slope, std::size_t k) {
  InputInterval in;
  in.ua = u[k];
  in.ub = u[k + 1];
  in.h = t[k + 1] - t[k];
  if (slope.empty()) {
    in.ma = in.mb = (in.ub - in.ua) / in.h;
  } else {
    in.ma = slope[k];
    in.mb = slope[k + 1];
  }
  return in;
}

inline std::vector<double> CatmullRomSlopes(const std::vector<double>& t,
                                            const std::vector<double>& u) {
  const std::size_t n = t.size();
  std::vector<double> m(n, 0.0);
  if (n < 2) return m;
  for (std::size_t k = 1; k + 1 < n; ++k) m[k] = (u[k + 1] - u[k - 1]) / (t[k + 1] - t[k - 1]);
  m[0] = (u[1] - u[0]) / (t[1] - t[0]);
  m[n - 1] = (u[n - 1] - u[n - 2]) / (t[n - 1] - t[n - 2]);
  return m;
}

}  // namespace mjls::identification::internal
