#pragma once

// A log simulator for the coverage studies that shares nothing with the
// library's (identification/src/synthetic.cc, load_model.h): the plant
//   (J_plat + J_h,θ) φ̈ + (C_plat + C_h,θ) φ̇ + K_h,θ φ = 𝒥 F(t) − τ_h(t)
// is integrated by classical RK4 on a grid of `substeps` steps per sample
// interval with F(t) and τ_h(t) evaluated as continuous functions (sums of
// sines) at every stage, not interpolated from samples. The mode changes at a
// sample instant; the state (φ, ω) is continuous across it. The sensors:
//   φ_l: truth + white noise, then rounded to an encoder count (2π/counts);
//   ω_l: truth + white noise (when logged);
//   F_s: truth + white noise + rare outliers of ±outlier_magnitude;
//   τ_h: logged as it is (a voluntary torque the person exerts).
// A gap drops the samples of an interval while the plant runs on.

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "mjls/hri/srpar.h"
#include "mjls/identification/log.h"

namespace mjls::identification::testing {

struct IndependentLogSpec {
  double J_plat = 0.045, C_plat = 0.35, jacobian = 0.085;  // another robot than the other tests'
  std::vector<hri::HumanParameters> modes = {{0.045, 2.2, 110.0}, {0.018, 0.7, 30.0}};
  double duration = 20.0;     // s
  double rate = 500.0;        // Hz
  double segment_min = 1.0, segment_max = 3.0;  // s, dwell of each visit (modes alternate)
  double phi_amplitude = 0.1; // rad, rough size of φ per mode (sets the force per mode)
  int encoder_counts = 0;     // 0: no quantisation
  double phi_noise = 0.0;     // rad, white, before quantisation
  bool log_omega = false;
  double omega_noise = 0.0;   // rad/s
  double force_noise = 0.0;   // N
  double outlier_rate = 0.0;  // fraction of F_s samples
  double outlier_magnitude = 40.0;  // N, sign random
  double gap_duration = 0.0;  // s, one gap starting at 45 % of the duration
  double tau_amplitude = 0.0; // N·m, voluntary torque (logged)
  int substeps = 20;          // RK4 steps per sample interval
  std::uint64_t seed = 1;
};

/// A sum of sines with log-spaced frequencies in [f_lo, f_hi], random phases, unit RMS.
class Multisine {
 public:
  Multisine(double f_lo, double f_hi, int n, std::mt19937_64* rng) {
    std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
    for (int i = 0; i < n; ++i) {
      const double f = f_lo * std::pow(f_hi / f_lo, n > 1 ? static_cast<double>(i) / (n - 1) : 0.0);
      omega_.push_back(2.0 * M_PI * f);
      phase_.push_back(phase(*rng));
    }
    amplitude_ = std::sqrt(2.0 / n);
  }
  double operator()(double t) const {
    double s = 0.0;
    for (std::size_t i = 0; i < omega_.size(); ++i) s += std::sin(omega_[i] * t + phase_[i]);
    return amplitude_ * s;
  }

 private:
  std::vector<double> omega_, phase_;
  double amplitude_ = 1.0;
};

struct IndependentLog {
  ExperimentLog log;
  std::vector<hri::HumanParameters> truth;
};

inline IndependentLog SimulateIndependentLog(const IndependentLogSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  const Multisine force_shape(0.2, 12.0, 15, &rng);
  const Multisine tau_shape(0.3, 2.0, 4, &rng);
  const int s = static_cast<int>(spec.modes.size());
  const double h = 1.0 / spec.rate;
  const int n = static_cast<int>(std::lround(spec.duration * spec.rate));

  // Mode of every sample: visits of uniform dwell, modes in turn from a random first one.
  std::vector<int> mode(n);
  std::uniform_real_distribution<double> dwell(spec.segment_min, spec.segment_max);
  int current = std::uniform_int_distribution<int>(0, s - 1)(rng);
  for (int k = 0; k < n;) {
    const int len = std::max(1, static_cast<int>(std::lround(dwell(rng) * spec.rate)));
    for (int j = k; j < std::min(n, k + len); ++j) mode[j] = current;
    k += len;
    current = (current + 1) % s;
  }
  // Force amplitude per mode so that the static response is about phi_amplitude.
  std::vector<double> gain(s);
  for (int i = 0; i < s; ++i) gain[i] = spec.phi_amplitude * spec.modes[i].K_h / spec.jacobian;

  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double q = spec.encoder_counts > 0 ? 2.0 * M_PI / spec.encoder_counts : 0.0;
  const double gap_start = 0.45 * spec.duration, gap_end = gap_start + spec.gap_duration;

  IndependentLog out;
  out.truth = spec.modes;
  ExperimentLog& log = out.log;
  log.source = "independent-" + std::to_string(spec.seed);
  log.has_omega_l = spec.log_omega;
  log.has_tau_h = spec.tau_amplitude > 0;
  double phi = 0.0, omega = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    const int m = mode[k];
    if (k > 0) {
      // RK4 over [t − h, t] in the mode that holds on it (that of sample k − 1).
      const int mi = mode[k - 1];
      const double J = spec.J_plat + spec.modes[mi].J_h, C = spec.C_plat + spec.modes[mi].C_h;
      const double K = spec.modes[mi].K_h, g = gain[mi];
      auto accel = [&](double tt, double p, double w) {
        const double u = spec.jacobian * g * force_shape(tt) - spec.tau_amplitude * tau_shape(tt);
        return (u - C * w - K * p) / J;
      };
      const double dt = h / spec.substeps;
      for (int j = 0; j < spec.substeps; ++j) {
        const double t0 = t - h + j * dt;
        const double k1p = omega, k1w = accel(t0, phi, omega);
        const double k2p = omega + 0.5 * dt * k1w, k2w = accel(t0 + 0.5 * dt, phi + 0.5 * dt * k1p, k2p);
        const double k3p = omega + 0.5 * dt * k2w, k3w = accel(t0 + 0.5 * dt, phi + 0.5 * dt * k2p, k3p);
        const double k4p = omega + dt * k3w, k4w = accel(t0 + dt, phi + dt * k3p, k4p);
        phi += dt / 6.0 * (k1p + 2 * k2p + 2 * k3p + k4p);
        omega += dt / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w);
      }
    }
    // Sensor draws happen for every sample, logged or not, so a gap does not shift the others.
    double phi_meas = phi + spec.phi_noise * unit(rng);
    if (q > 0) phi_meas = q * std::round(phi_meas / q);
    const double omega_meas = omega + spec.omega_noise * unit(rng);
    double force = gain[m] * force_shape(t) + spec.force_noise * unit(rng);
    if (uniform(rng) < spec.outlier_rate) force += (uniform(rng) < 0.5 ? -1 : 1) * spec.outlier_magnitude;
    if (spec.gap_duration > 0 && t >= gap_start && t < gap_end) continue;
    log.t.push_back(t);
    log.mode.push_back(m + 1);
    log.phi_l.push_back(phi_meas);
    log.F_s.push_back(force);
    if (spec.log_omega) log.omega_l.push_back(omega_meas);
    if (log.has_tau_h) log.tau_h.push_back(spec.tau_amplitude * tau_shape(t));
    log.line.push_back(static_cast<int>(log.t.size()) + 1);
  }
  return out;
}

}  // namespace mjls::identification::testing
