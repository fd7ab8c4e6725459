#include "mjls/hri/interaction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>

#include "mjls/core/discretization.h"
#include "mjls/core/markov_chain.h"
#include "checks.h"

namespace mjls::hri {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Uniform in [0, 1) from the top 53 bits: portable across standard libraries
// (std::uniform_real_distribution is not specified bit for bit).
double Uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

}  // namespace

bool InteractionOptions::IsValid(std::string* why) const {
  const std::pair<const char*, std::string> checks[] = {
      {"duration", internal::NotPositive(duration)},
      {"initial_mode", initial_mode < 0 ? "expected a mode number >= 1" : ""},
      {"reference.amplitude", internal::NotFinite(reference_amplitude)},
      {"reference.frequency", internal::NotNonNegative(reference_frequency)},
      {"human_torque.frequency", internal::NotNonNegative(human_frequency)},
      {"K_v", internal::NotFinite(impedance.K_v)},
      {"B_v", internal::NotFinite(impedance.B_v)},
      {"epsilon", internal::NotFinite(impedance.epsilon)},
  };
  for (const auto& [key, problem] : checks) {
    if (!problem.empty()) {
      if (why != nullptr) *why = std::string(key) + ": " + problem;
      return false;
    }
  }
  for (double d : mean_dwell) {
    if (!(d > 0.0 && std::isfinite(d))) {
      if (why != nullptr) *why = "mean_dwell: expected finite numbers > 0 [s]";
      return false;
    }
  }
  for (double a : human_amplitude) {
    if (!std::isfinite(a)) {
      if (why != nullptr) *why = "human_torque.amplitude: expected finite numbers";
      return false;
    }
  }
  return true;
}

double Rms(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return std::sqrt(sum / static_cast<double>(values.size()));
}

Eigen::MatrixXd InteractionChain(const Eigen::MatrixXd& transition, const InteractionOptions& options,
                                 double sample_time) {
  if (options.mean_dwell.empty()) return transition;
  const Eigen::Map<const Eigen::VectorXd> dwell(options.mean_dwell.data(),
                                                static_cast<Eigen::Index>(options.mean_dwell.size()));
  return core::PerStepChain(transition, dwell, sample_time, "simulation.mean_dwell");
}

std::vector<int> MarkovModeSequence(const Eigen::MatrixXd& transition, int initial_mode, int steps,
                                    std::uint64_t seed) {
  const core::MarkovChain chain(transition);
  if (initial_mode < 0 || initial_mode >= chain.num_modes())
    throw std::invalid_argument("initial_mode: expected a mode between 1 and " +
                                std::to_string(chain.num_modes()));
  std::mt19937_64 g(seed);
  std::vector<int> modes(static_cast<std::size_t>(std::max(steps, 0)));
  int theta = initial_mode;
  for (int k = 0; k < steps; ++k) {
    if (k > 0) {
      const double u = Uniform01(g);
      double cumulative = 0.0;
      int next = chain.num_modes() - 1;
      for (int j = 0; j < chain.num_modes(); ++j) {
        cumulative += chain.p(theta, j);
        if (u < cumulative) {
          next = j;
          break;
        }
      }
      theta = next;
    }
    modes[k] = theta;
  }
  return modes;
}

namespace {

void CheckInputs(const RobotParameters& robot, const std::vector<HumanParameters>& humans,
                 const core::MarkovChain& chain, double sample_time, const std::vector<Eigen::MatrixXd>& K,
                 const InteractionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("simulation." + why);
  robot.Validate();
  const int s = chain.num_modes();
  if (static_cast<int>(humans.size()) != s || static_cast<int>(K.size()) != s)
    throw std::invalid_argument("human_modes, K: expected one entry per mode");
  if (static_cast<int>(options.human_amplitude.size()) != s)
    throw std::invalid_argument("simulation.human_torque: expected one amplitude per mode");
  if (options.initial_mode >= s)
    throw std::invalid_argument("simulation.initial_mode: expected a mode between 1 and " + std::to_string(s));
  for (int i = 0; i < s; ++i) {
    if (K[i].rows() != 1 || K[i].cols() != 4)
      throw std::invalid_argument("K of mode " + std::to_string(i + 1) + ": expected 1x4");
    humans[i].Validate(internal::ItemKey("human_modes", static_cast<int>(i)));
  }
  if (!(sample_time > 0.0)) throw std::invalid_argument("sample_time: expected a positive number");
}

// The simulated plant of one mode: ZOH of eq. (20) with inputs [ω_m, τ_h].
struct ModePlant {
  Eigen::MatrixXd F, G, C2, D2;
};

// Continuous eq. (20), optionally with the φ_m disturbance closed through the
// spring: F_s = K_s(φ_m/(ρN_p) − 𝒥φ_l), so
//   G_φm φ_m = K_l K_s/(ρN_p J_l) · ρN_p(F_s/K_s + 𝒥φ_l) = (K_l/J_l) F_s + (K_l K_s 𝒥/J_l) φ_l,
// which cancels the −K_l/J_l of the F_s column and puts the human's stiffness on φ_l.
ModePlant DiscretizeMode(const RobotParameters& robot, const HumanParameters& human, bool phi_m_feedback,
                         double Ts) {
  const SrparContinuous m = BuildSrparContinuous(robot, human);
  Eigen::MatrixXd A = m.A;
  if (phi_m_feedback) {
    const double J_l = robot.J_plat + human.J_h;
    A(0, 1) += human.K_h / J_l;
    A(0, 2) += human.K_h * robot.K_s * robot.jacobian / J_l;
  }
  Eigen::MatrixXd inputs(3, 2);
  inputs << m.B, m.B_tau_h;
  const core::DiscretePair d = core::ZeroOrderHold(A, inputs, Ts);
  return {d.F, d.G, m.C2, m.D2};
}

// The signals of eqs. (24)-(25) over the run.
struct MetricSeries {
  std::vector<double> tau_Kv, tau_Bv, e_phi, e_omega, tracking;
};

void Finish(const MetricSeries& m, int num_modes, InteractionResult* out) {
  out->K_r = Rms(m.tau_Kv) / Rms(m.e_phi);
  out->B_r = Rms(m.tau_Bv) / Rms(m.e_omega);
  out->torque_tracking_rms = Rms(m.tracking);
  if (!out->finite) {
    // Metrics of a diverging run mean nothing: NaN (null in JSON), not a number
    // computed over the samples before the blow-up.
    out->K_r = out->B_r = out->torque_tracking_rms = std::numeric_limits<double>::quiet_NaN();
  }
  out->mode_occupancy.assign(static_cast<std::size_t>(num_modes), 0.0);
  for (std::size_t k = 0; k < out->time.size(); ++k) out->mode_occupancy[out->mode[k]] += 1.0;
  for (auto& o : out->mode_occupancy) o /= std::max<std::size_t>(1, out->time.size());
  out->mode.resize(out->time.size());
}

}  // namespace

InteractionResult SimulateInteraction(const RobotParameters& robot,
                                      const std::vector<HumanParameters>& humans,
                                      const Eigen::MatrixXd& transition, double sample_time,
                                      const std::vector<Eigen::MatrixXd>& K,
                                      const InteractionOptions& options) {
  const core::MarkovChain chain(transition);
  CheckInputs(robot, humans, chain, sample_time, K, options);
  const int s = chain.num_modes();
  const double Ts = sample_time;
  const int steps = static_cast<int>(std::llround(options.duration / Ts));
  const double c = options.impedance.reference == ReferenceConversion::kTorque ? 1.0 : 1.0 / robot.jacobian;
  const double Kv = options.impedance.K_v, Bv = options.impedance.B_v, eps = options.impedance.epsilon;
  std::vector<ModePlant> plant;
  for (int i = 0; i < s; ++i) plant.push_back(DiscretizeMode(robot, humans[i], options.phi_m_feedback, Ts));

  InteractionResult out;
  out.mode = MarkovModeSequence(InteractionChain(transition, options, Ts), options.initial_mode, steps, options.seed);
  MetricSeries metrics;
  for (auto* v : {&out.time, &out.tau_plat, &out.tau_d, &out.tau_h, &out.phi_l, &out.phi_d, &out.omega_l,
                  &out.omega_d, &out.u, &metrics.tau_Kv, &metrics.tau_Bv, &metrics.e_phi, &metrics.e_omega,
                  &metrics.tracking})
    v->reserve(static_cast<std::size_t>(steps));

  Eigen::Vector3d xa = Eigen::Vector3d::Zero();
  double x_int = 0.0;
  const double w = 2.0 * kPi * options.reference_frequency;
  const double wh = 2.0 * kPi * options.human_frequency;
  for (int k = 0; k < steps; ++k) {
    const double t = k * Ts;
    const int theta = out.mode[k];
    const ModePlant& p = plant[theta];
    const double phi_d = options.reference_amplitude * std::sin(w * t);
    const double omega_d = options.reference_amplitude * w * std::cos(w * t);
    const double tau_h = options.human_amplitude[theta] * std::sin(wh * t);
    Eigen::Vector4d x;
    x << xa, x_int;
    const double u = (K[theta] * x)(0, 0);
    // z = [ω_l; φ_l] = C2 x_a + D2 ω_m (eq. 21).
    const Eigen::Vector2d z = p.C2 * xa + p.D2 * u;
    const double omega_l = z(0), phi_l = z(1);
    // Impedance law, eq. (1): τ_d = B_v(ω_d − ω_l) + K_v(φ_d − φ_l) + K_v ε φ_d.
    const double tau_d = Bv * (omega_d - omega_l) + Kv * (phi_d - phi_l) + Kv * eps * phi_d;
    const double tau_plat = robot.jacobian * xa(1);
    for (auto [series, value] : {std::pair{&out.time, t}, {&out.tau_plat, tau_plat}, {&out.tau_d, tau_d},
                                 {&out.tau_h, tau_h}, {&out.phi_l, phi_l}, {&out.phi_d, phi_d},
                                 {&out.omega_l, omega_l}, {&out.omega_d, omega_d}, {&out.u, u}})
      series->push_back(value);
    const double ep = phi_d - phi_l + eps * phi_l;  // e_φ as eq. (25) defines it
    const double ew = omega_d - omega_l;
    metrics.e_phi.push_back(ep);
    metrics.e_omega.push_back(ew);
    metrics.tau_Kv.push_back(tau_plat - Bv * ew);
    metrics.tau_Bv.push_back(tau_plat - Kv * ep);
    metrics.tracking.push_back(tau_plat - tau_d);

    // x_int integrates (r − F_s), r = c τ_d (eq. 22 with C_a = [0 −1 0]).
    x_int += Ts * (c * tau_d - xa(1));
    xa = p.F * xa + p.G.col(0) * u + p.G.col(1) * tau_h;
    // Divergence: non-finite, or a state beyond any physical meaning (1e12
    // in SI units); reported in the result, not thrown.
    if (!xa.allFinite() || !std::isfinite(x_int) || xa.cwiseAbs().maxCoeff() > 1e12 || std::abs(x_int) > 1e12) {
      out.finite = false;
      break;
    }
  }
  Finish(metrics, s, &out);
  return out;
}

}  // namespace mjls::hri
