// Synthetic logs: the load side model of identify.h driven by a multisine
// spring force (and optionally a multisine human torque), sampled with the
// sensor imperfections a real rig has.

#include "mjls/identification/synthetic.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include "load_model.h"
#include "mjls/core/format.h"

namespace mjls::identification {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// Σ_i a sin(2π f_i t + ψ_i), log-spaced f_i in [f_min, f_max], unit RMS.
class Multisine {
 public:
  Multisine(double f_min, double f_max, int n, std::mt19937_64* rng) {
    std::uniform_real_distribution<double> phase(0.0, kTwoPi);
    for (int i = 0; i < n; ++i) {
      const double s = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
      freq_.push_back(kTwoPi * f_min * std::pow(f_max / f_min, s));
      phase_.push_back(phase(*rng));
    }
    amplitude_ = std::sqrt(2.0 / n);
  }
  double operator()(double t) const {
    double v = 0.0;
    for (std::size_t i = 0; i < freq_.size(); ++i) v += std::sin(freq_[i] * t + phase_[i]);
    return amplitude_ * v;
  }

 private:
  std::vector<double> freq_, phase_;
  double amplitude_ = 0.0;
};

std::string Num(double v) { return core::FormatNumber(v, 6); }

}  // namespace

bool SyntheticLogOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (!(duration > 0 && std::isfinite(duration))) return fail("duration: expected > 0, got " + Num(duration));
  if (!(sample_rate > 0 && std::isfinite(sample_rate))) return fail("sample_rate: expected > 0 Hz, got " + Num(sample_rate));
  if (!(segment_min > 0 && segment_max >= segment_min && std::isfinite(segment_max)))
    return fail("segment_min/segment_max: expected 0 < min <= max, got " + Num(segment_min) + ", " + Num(segment_max));
  if (!(excitation_phi > 0)) return fail("excitation_phi: expected > 0");
  if (!(f_min > 0 && f_max >= f_min)) return fail("f_min/f_max: expected 0 < f_min <= f_max");
  if (f_max > 0.5 * sample_rate) return fail("f_max: above the Nyquist frequency " + Num(0.5 * sample_rate) + " Hz");
  if (num_sines < 1) return fail("num_sines: expected >= 1");
  if (!(phi_noise >= 0)) return fail("phi_noise: expected >= 0, got " + Num(phi_noise));
  if (!(encoder_resolution >= 0)) return fail("encoder_resolution: expected >= 0, got " + Num(encoder_resolution));
  if (!(force_noise >= 0)) return fail("force_noise: expected >= 0, got " + Num(force_noise));
  if (!(outlier_rate >= 0 && outlier_rate <= 1)) return fail("outlier_rate: expected in [0, 1], got " + Num(outlier_rate));
  if (!(outlier_magnitude >= 0)) return fail("outlier_magnitude: expected >= 0");
  if (gaps < 0) return fail("gaps: expected >= 0, got " + std::to_string(gaps));
  if (!(gap_duration > 0)) return fail("gap_duration: expected > 0, got " + Num(gap_duration));
  if (!(omega_noise >= 0)) return fail("omega_noise: expected >= 0");
  if (!(tau_h_amplitude >= 0)) return fail("tau_h_amplitude: expected >= 0");
  if (simulation_substeps < 1) return fail("simulation_substeps: expected >= 1");
  if (initial_mode < 0) return fail("initial_mode: expected >= 0");
  return true;
}

ExperimentLog SimulateLog(const hri::RobotParameters& robot,
                          const std::vector<hri::HumanParameters>& human,
                          const Eigen::MatrixXd& transition, const SyntheticLogOptions& options) {
  internal::ValidateLoadSide(robot);
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("simulate: " + why);
  const int s = static_cast<int>(human.size());
  if (s < 1) throw std::invalid_argument("human_modes: expected at least one mode");
  for (int i = 0; i < s; ++i) {
    const auto& h = human[i];
    if (!(h.J_h > 0 && h.C_h >= 0 && h.K_h > 0 && std::isfinite(h.J_h + h.C_h + h.K_h))) {
      throw std::invalid_argument("human_modes[" + std::to_string(i) +
                                  "]: expected J_h > 0, C_h >= 0, K_h > 0");
    }
  }
  if (transition.rows() != s || transition.cols() != s) {
    throw std::invalid_argument("transition: expected " + std::to_string(s) + "x" +
                                std::to_string(s) + " (one row per human mode), got " +
                                std::to_string(transition.rows()) + "x" +
                                std::to_string(transition.cols()));
  }
  for (int i = 0; i < s; ++i) {
    if ((transition.row(i).array() < 0).any() || std::abs(transition.row(i).sum() - 1.0) > 1e-9) {
      throw std::invalid_argument("transition: row " + std::to_string(i + 1) +
                                  " is not a probability distribution (non-negative, sum 1)");
    }
  }
  if (options.initial_mode > s) {
    throw std::invalid_argument("initial_mode: " + std::to_string(options.initial_mode) +
                                " outside 1.." + std::to_string(s));
  }

  // Separate streams, so that e.g. adding sensor noise leaves the excitation,
  // the mode sequence and the gaps of a seed unchanged.
  std::seed_seq excitation_seed{options.seed, std::uint64_t{1}};
  std::seed_seq modes_seed{options.seed, std::uint64_t{2}};
  std::seed_seq noise_seed{options.seed, std::uint64_t{3}};
  std::mt19937_64 excitation_rng(excitation_seed), rng(modes_seed), noise_rng(noise_seed);
  const Multisine force_shape(options.f_min, options.f_max, options.num_sines, &excitation_rng);
  const Multisine torque_shape(0.1, 2.0, 6, &excitation_rng);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  const double dt = 1.0 / options.sample_rate;
  const auto logged = static_cast<long>(std::llround(options.duration * options.sample_rate));
  // Gaps start at random logged-sample indices, away from the ends.
  std::vector<long> gap_at;
  for (int g = 0; g < options.gaps; ++g) {
    gap_at.push_back(static_cast<long>(logged * (0.2 + 0.6 * uniform(rng))));
  }
  const auto gap_steps = static_cast<long>(std::llround(options.gap_duration * options.sample_rate));

  int mode = options.initial_mode > 0 ? options.initial_mode
                                      : 1 + static_cast<int>(uniform(rng) * s) % s;
  auto draw_dwell = [&] {
    return options.segment_min + (options.segment_max - options.segment_min) * uniform(rng);
  };
  double switch_at = draw_dwell();

  ExperimentLog log;
  log.source = "simulated";
  log.has_omega_l = options.log_omega;
  log.has_tau_h = options.log_tau_h;
  double phi = 0.0, omega = 0.0, t = 0.0;
  long step = 0;  // index on the uniform time grid, gaps included
  auto force_true = [&](double time, int m) {
    return options.excitation_phi * human[m - 1].K_h / robot.jacobian * force_shape(time);
  };
  auto torque_true = [&](double time) { return options.tau_h_amplitude * torque_shape(time); };
  for (long k = 0; k < logged; ++k) {
    // A gap: the dynamics run on, nothing is logged.
    for (long g : gap_at) {
      if (g != k) continue;
      for (long j = 0; j < gap_steps; ++j, ++step) {
        t = step * dt;
        const double u0 = robot.jacobian * force_true(t, mode) - torque_true(t);
        const double u1 = robot.jacobian * force_true(t + dt, mode) - torque_true(t + dt);
        const auto& h = human[mode - 1];
        internal::InputInterval in{u0, u1, (u1 - u0) / dt, (u1 - u0) / dt, dt};
        internal::Advance(robot.J_plat + h.J_h, robot.C_plat + h.C_h, h.K_h, in,
                          options.simulation_substeps, &phi, &omega);
      }
    }
    t = step * dt;
    // The mode switches on the sample grid; it holds over [t_k, t_{k+1}).
    while (t >= switch_at) {
      std::discrete_distribution<int> next(transition.row(mode - 1).data(),
                                           transition.row(mode - 1).data() + s);
      mode = 1 + next(rng);
      switch_at += draw_dwell();
    }
    const double F = force_true(t, mode);
    const double tau = torque_true(t);
    double phi_meas = phi + options.phi_noise * normal(noise_rng);
    if (options.encoder_resolution > 0) {
      phi_meas = options.encoder_resolution * std::round(phi_meas / options.encoder_resolution);
    }
    double F_meas = F + options.force_noise * normal(noise_rng);
    if (uniform(noise_rng) < options.outlier_rate) {
      const double sign = uniform(noise_rng) < 0.5 ? -1.0 : 1.0;
      F_meas += sign * options.outlier_magnitude * (0.5 + 0.5 * uniform(noise_rng));
    }
    log.t.push_back(t);
    log.mode.push_back(mode);
    log.phi_l.push_back(phi_meas);
    log.F_s.push_back(F_meas);
    if (options.log_omega) log.omega_l.push_back(omega + options.omega_noise * normal(noise_rng));
    if (options.log_tau_h) log.tau_h.push_back(tau);
    log.line.push_back(static_cast<int>(k + 2));
    // The true dynamics over [t, t + dt] with the exact (continuous) inputs: RK4
    // sub-steps sample them densely, unlike the fit, which interpolates the samples.
    const auto& h = human[mode - 1];
    const double J = robot.J_plat + h.J_h, C = robot.C_plat + h.C_h, K = h.K_h;
    const int m = options.simulation_substeps;
    const double hs = dt / m;
    const double u_start = robot.jacobian * F - tau;
    const double u_end = robot.jacobian * force_true(t + dt, mode) - torque_true(t + dt);
    auto u_at = [&](double time) {
      if (options.piecewise_linear_input) return u_start + (u_end - u_start) * (time - t) / dt;
      return robot.jacobian * force_true(time, mode) - torque_true(time);
    };
    for (int j = 0; j < m; ++j) {
      const double ta = t + j * hs;
      internal::Rk4Step(J, C, K, u_at(ta), u_at(ta + 0.5 * hs), u_at(ta + hs), hs, &phi, &omega);
    }
    ++step;
  }
  return log;
}

}  // namespace mjls::identification
