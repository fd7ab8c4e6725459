// The load model shared by the synthetic-log generator and the fitter
// (identification/src/load_model.h), against closed forms that share nothing
// with it: an error in the model (a 1 % stiffness, a sign) would pass every
// generate-then-fit test, since both sides would carry it.

#include "load_model.h"

#include <cmath>
#include <complex>

#include <gtest/gtest.h>

namespace mjls::identification::internal {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The person and platform of the default scenario (identification_example.yaml), mode 1:
// J = 0.05 + 0.08, C = 0.5 + 5, K = 200: ζ ≈ 0.54, ω_n ≈ 39 rad/s.
constexpr double kJ = 0.13, kC = 5.5, kK = 200.0;

// Integrates J φ̈ + C φ̇ + K φ = u(t) over [0, T] with `substeps` RK4 steps per
// sample interval h, the input given exactly at the nodes (Catmull-Rom between).
template <typename Input>
void Integrate(Input u, double h, double T, int substeps, double* phi, double* omega) {
  const int n = static_cast<int>(std::llround(T / h));
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    // The input's own values and slopes at the nodes: a Hermite interval.
    const double du0 = (u(t + 1e-6) - u(t - 1e-6)) / 2e-6, du1 = (u(t + h + 1e-6) - u(t + h - 1e-6)) / 2e-6;
    const InputInterval in{u(t), u(t + h), du0, du1, h};
    Advance(kJ, kC, kK, in, substeps, phi, omega);
  }
}

// Free damped response (u = 0) from φ(0) = φ₀, ω(0) = 0: the underdamped closed form
// φ(t) = φ₀ e^{−ζω_n t} (cos ω_d t + ζω_n/ω_d sin ω_d t).
TEST(LoadModel, FreeResponseIsTheDampedOscillator) {
  const double wn = std::sqrt(kK / kJ), zeta = kC / (2.0 * std::sqrt(kK * kJ)), wd = wn * std::sqrt(1 - zeta * zeta);
  ASSERT_LT(zeta, 1.0);
  const double phi0 = 0.1, T = 0.3;  // about two periods
  double phi = phi0, omega = 0.0;
  Integrate([](double) { return 0.0; }, 0.002, T, 16, &phi, &omega);
  const double a = zeta * wn;
  const double exact = phi0 * std::exp(-a * T) * (std::cos(wd * T) + a / wd * std::sin(wd * T));
  const double exact_omega = -phi0 * std::exp(-a * T) * (wn * wn / wd) * std::sin(wd * T);
  // RK4 with 32 µs steps: error ~ (ω_n h)⁴, far below 1e-9 of the amplitude.
  EXPECT_NEAR(phi, exact, 1e-9 * phi0);
  EXPECT_NEAR(omega, exact_omega, 1e-8 * phi0 * wn);
}

// Steady sinusoidal response: u = sin Ωt gives φ = Im(G e^{iΩt}), G = 1/(K − JΩ² + iCΩ).
// Started on it, the trajectory stays on it (no transient to wait for).
TEST(LoadModel, SinusoidalResponseHasTheTransferFunctionsGain) {
  for (const double f : {0.5, 6.0, 12.0}) {
    const double W = 2 * kPi * f;
    const std::complex<double> G = 1.0 / std::complex<double>(kK - kJ * W * W, kC * W);
    const auto steady = [&](double t) { return std::imag(G * std::exp(std::complex<double>(0, W * t))); };
    const auto steady_rate = [&](double t) {
      return std::imag(G * std::complex<double>(0, W) * std::exp(std::complex<double>(0, W * t)));
    };
    double phi = steady(0.0), omega = steady_rate(0.0);
    const double T = 0.5;
    Integrate([&](double t) { return std::sin(W * t); }, 0.002, T, 16, &phi, &omega);
    // The input between nodes is a cubic Hermite interpolant: error ≤ max|u⁗| h⁴/384 = (Ωh)⁴/384
    // relative (1.3e-6 at 12 Hz); the dynamics pass it on through G. RK4's own error is far smaller.
    const double h = 0.002, interpolation = std::pow(W * h, 4) / 384.0;
    EXPECT_NEAR(phi, steady(T), (1e-9 + 2.0 * interpolation) * std::abs(G)) << f << " Hz";
    EXPECT_NEAR(omega, steady_rate(T), (1e-9 + 2.0 * interpolation) * std::abs(G) * W) << f << " Hz";
  }
}

// The input interval is the cubic Hermite interpolant: exact for cubics, its
// end values and slopes as given.
TEST(LoadModel, InputIntervalIsTheHermiteCubic) {
  const double h = 0.01;
  const auto p = [](double t) { return 2.0 - 3.0 * t + 40.0 * t * t - 900.0 * t * t * t; };
  const auto dp = [](double t) { return -3.0 + 80.0 * t - 2700.0 * t * t; };
  const double t0 = 0.003;
  const InputInterval in{p(t0), p(t0 + h), dp(t0), dp(t0 + h), h};
  for (const double s : {0.0, 0.25, 0.5, 0.9, 1.0}) EXPECT_NEAR(in.At(s), p(t0 + s * h), 1e-12) << s;
}

}  // namespace
}  // namespace mjls::identification::internal
