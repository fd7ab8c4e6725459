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
  if (!(excitation_phi > 0 && std::isfinite(excitation_phi)))
    return fail("excitation_phi: expected a finite number > 0, got " + Num(excitation_phi));
  if (!(f_min > 0 && f_max >= f_min && std::isfinite(f_max)))
    return fail("f_min/f_max: expected finite 0 < f_min <= f_max");
  if (f_max > 0.5 * sample_rate) return fail("f_max: above the Nyquist frequency " + Num(0.5 * sample_rate) + " Hz");
  if (num_sines < 1) return fail("num_sines: expected >= 1");
  if (!(phi_noise >= 0)) return fail("phi_noise: expected >= 0, got " + Num(phi_noise));
  if (!(encoder_resolution >= 0)) return fail("encoder_resolution: expected >= 0, got " + Num(encoder_resolution));
  if (!(force_noise >= 0)) return fail("force_noise: expected >= 0, got " + Num(force_noise));
  if (!(outlier_rate >= 0 && outlier_rate <= 1)) return fail("outlier_rate: expected in [0, 1], got " + Num(outlier_rate));
  if (!(outlier_magnitude >= 0)) return fail("outlier_magnitude: expected >= 0");
  if (gaps < 0 || gaps > kMaxSyntheticGaps)
    return fail("gaps: expected 0.." + std::to_string(kMaxSyntheticGaps) + ", got " + std::to_string(gaps));
  if (!(gap_duration > 0 && std::isfinite(gap_duration)))
    return fail("gap_duration: expected a finite number > 0, got " + Num(gap_duration));
  if (!(omega_noise >= 0)) return fail("omega_noise: expected >= 0");
  if (!(tau_h_amplitude >= 0)) return fail("tau_h_amplitude: expected >= 0");
  for (const double v : {phi_noise, encoder_resolution, force_noise, outlier_magnitude, omega_noise, tau_h_amplitude})
    if (!std::isfinite(v)) return fail("noise, resolution and amplitude options: expected finite numbers, got " + Num(v));
  const double samples = (duration + gaps * gap_duration) * sample_rate;
  if (!(samples <= kMaxSyntheticSamples))
    return fail("duration/sample_rate: (duration + gaps x gap_duration) x sample_rate = " + Num(samples) +
                " samples, above the cap of " + Num(kMaxSyntheticSamples));
  if (simulation_substeps < 1) return fail("simulation_substeps: expected >= 1");
  if (initial_mode < 0) return fail("initial_mode: expected >= 0");
  return true;
}

namespace {

// Throws std::invalid_argument naming the first invalid input.
void ValidateInputs(const hri::RobotParameters& robot, const std::vector<hri::HumanParameters>& human,
                    const Eigen::MatrixXd& transition, const SyntheticLogOptions& options) {
  internal::ValidateLoadSide(robot);
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("simulate: " + why);
  const int s = static_cast<int>(human.size());
  if (s < 1) throw std::invalid_argument("human_modes: expected at least one mode");
  for (int i = 0; i < s; ++i) {
    const auto& h = human[i];
    if (!(h.J_h > 0 && h.C_h >= 0 && h.K_h > 0 && std::isfinite(h.J_h + h.C_h + h.K_h))) {
      throw std::invalid_argument("human_modes[" + std::to_string(i + 1) +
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
}

// Random stream `index` of a seed. Separate streams, so that e.g. adding
// sensor noise leaves the excitation, the mode sequence and the gaps of a seed
// unchanged.
std::mt19937_64 Stream(std::uint64_t seed, std::uint64_t index) {
  std::seed_seq seq{seed, index};
  return std::mt19937_64(seq);
}

// One simulated run: the random streams, the mode chain and the load's state
// (φ, ω) on a uniform time grid t = step·dt that runs on through the gaps.
class LogSimulator {
 public:
  LogSimulator(const hri::RobotParameters& robot, const std::vector<hri::HumanParameters>& human,
               const Eigen::MatrixXd& transition, const SyntheticLogOptions& options)
      : robot_(robot),
        human_(human),
        transition_(transition),
        o_(options),
        excitation_rng_(Stream(options.seed, 1)),
        modes_rng_(Stream(options.seed, 2)),
        noise_rng_(Stream(options.seed, 3)),
        force_shape_(options.f_min, options.f_max, options.num_sines, &excitation_rng_),
        torque_shape_(0.1, 2.0, 6, &excitation_rng_),
        dt_(1.0 / options.sample_rate),
        logged_(static_cast<long>(std::llround(options.duration * options.sample_rate))),
        gap_steps_(static_cast<long>(std::llround(options.gap_duration * options.sample_rate))) {
    // Gaps start at random logged-sample indices, away from the ends.
    for (int g = 0; g < o_.gaps; ++g) {
      gap_at_.push_back(static_cast<long>(logged_ * (0.2 + 0.6 * uniform_(modes_rng_))));
    }
    const int s = static_cast<int>(human_.size());
    mode_ = o_.initial_mode > 0 ? o_.initial_mode
                                : 1 + static_cast<int>(uniform_(modes_rng_) * s) % s;
    if (o_.switching == ModeSwitching::kSegments) switch_at_ = DrawDwell();
  }

  ExperimentLog Run() {
    ExperimentLog log;
    log.source = "simulated";
    log.has_omega_l = o_.log_omega;
    log.has_tau_h = o_.log_tau_h;
    for (long k = 0; k < logged_; ++k) {
      for (long g : gap_at_) {
        if (g == k) RunThroughGap();
      }
      const double t = step_ * dt_;
      SwitchModes(t);
      Record(k, t, &log);
      Integrate(t);
      ++step_;
    }
    return log;
  }

 private:
  double DrawDwell() {
    return o_.segment_min + (o_.segment_max - o_.segment_min) * uniform_(modes_rng_);
  }
  double ForceTrue(double time) const {
    return o_.excitation_phi * human_[mode_ - 1].K_h / robot_.jacobian * force_shape_(time);
  }
  double TorqueTrue(double time) const { return o_.tau_h_amplitude * torque_shape_(time); }

  // A gap: the dynamics run on (driven by the chords of the sampled inputs),
  // nothing is logged.
  void RunThroughGap() {
    for (long j = 0; j < gap_steps_; ++j, ++step_) {
      const double t = step_ * dt_;
      if (o_.switching == ModeSwitching::kPerStep && step_ > 0) Jump(/*embedded=*/false);
      const double u0 = robot_.jacobian * ForceTrue(t) - TorqueTrue(t);
      const double u1 = robot_.jacobian * ForceTrue(t + dt_) - TorqueTrue(t + dt_);
      const auto& h = human_[mode_ - 1];
      internal::InputInterval in{u0, u1, (u1 - u0) / dt_, (u1 - u0) / dt_, dt_};
      internal::Advance(robot_.J_plat + h.J_h, robot_.C_plat + h.C_h, h.K_h, in,
                        o_.simulation_substeps, &phi_, &omega_);
    }
  }

  // The mode switches on the sample grid; it holds over [t_k, t_{k+1}).
  // Per step: one draw from the row at every sample interval after the first.
  void SwitchModes(double t) {
    if (o_.switching == ModeSwitching::kPerStep) {
      if (step_ > 0) Jump(/*embedded=*/false);
      return;
    }
    while (t >= switch_at_) {
      Jump(/*embedded=*/true);
      switch_at_ += DrawDwell();
    }
  }

  // The next mode from the current mode's row (the embedded jump chain's row:
  // no self-transition, renormalized; unchanged when the row has no other mode).
  void Jump(bool embedded) {
    // A copy: a row of the column-major matrix is not contiguous.
    Eigen::RowVectorXd p = transition_.row(mode_ - 1);
    if (embedded) {
      p(mode_ - 1) = 0.0;
      if (!(p.sum() > 0.0)) return;
    }
    std::discrete_distribution<int> next(p.data(), p.data() + p.size());
    mode_ = 1 + next(modes_rng_);
  }

  // Sample k at time t, with the sensors' noise, quantization and spikes.
  void Record(long k, double t, ExperimentLog* log) {
    double phi_meas = phi_ + o_.phi_noise * normal_(noise_rng_);
    if (o_.encoder_resolution > 0) {
      phi_meas = o_.encoder_resolution * std::round(phi_meas / o_.encoder_resolution);
    }
    double F_meas = ForceTrue(t) + o_.force_noise * normal_(noise_rng_);
    if (uniform_(noise_rng_) < o_.outlier_rate) {
      const double sign = uniform_(noise_rng_) < 0.5 ? -1.0 : 1.0;
      F_meas += sign * o_.outlier_magnitude * (0.5 + 0.5 * uniform_(noise_rng_));
    }
    log->t.push_back(t);
    log->mode.push_back(mode_);
    log->phi_l.push_back(phi_meas);
    log->F_s.push_back(F_meas);
    if (o_.log_omega) log->omega_l.push_back(omega_ + o_.omega_noise * normal_(noise_rng_));
    if (o_.log_tau_h) log->tau_h.push_back(TorqueTrue(t));
    log->line.push_back(static_cast<int>(k + 2));
  }

  // The true dynamics over [t, t + dt] with the exact (continuous) inputs: RK4
  // sub-steps sample them densely, unlike the fit, which interpolates the samples.
  void Integrate(double t) {
    const auto& h = human_[mode_ - 1];
    const double J = robot_.J_plat + h.J_h, C = robot_.C_plat + h.C_h, K = h.K_h;
    const int m = o_.simulation_substeps;
    const double hs = dt_ / m;
    const double u_start = robot_.jacobian * ForceTrue(t) - TorqueTrue(t);
    const double u_end = robot_.jacobian * ForceTrue(t + dt_) - TorqueTrue(t + dt_);
    auto u_at = [&](double time) {
      if (o_.piecewise_linear_input) return u_start + (u_end - u_start) * (time - t) / dt_;
      return robot_.jacobian * ForceTrue(time) - TorqueTrue(time);
    };
    for (int j = 0; j < m; ++j) {
      const double ta = t + j * hs;
      internal::Rk4Step(J, C, K, u_at(ta), u_at(ta + 0.5 * hs), u_at(ta + hs), hs, &phi_, &omega_);
    }
  }

  const hri::RobotParameters& robot_;
  const std::vector<hri::HumanParameters>& human_;
  const Eigen::MatrixXd& transition_;
  const SyntheticLogOptions& o_;
  std::mt19937_64 excitation_rng_, modes_rng_, noise_rng_;
  const Multisine force_shape_, torque_shape_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  const double dt_;
  const long logged_, gap_steps_;
  std::vector<long> gap_at_;
  int mode_ = 1;
  double switch_at_ = 0.0;
  double phi_ = 0.0, omega_ = 0.0;
  long step_ = 0;
};

}  // namespace

ExperimentLog SimulateLog(const hri::RobotParameters& robot,
                          const std::vector<hri::HumanParameters>& human,
                          const Eigen::MatrixXd& transition, const SyntheticLogOptions& options) {
  ValidateInputs(robot, human, transition, options);
  return LogSimulator(robot, human, transition, options).Run();
}

}  // namespace mjls::identification
