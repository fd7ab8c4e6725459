// Parametric bootstrap of IdentifySwitching (switching.h): logs simulated
// from the fitted model and re-identified from scratch, so that the spread
// includes the segmentation.
//
// The simulated logs keep the logged input and the decoded mode path: the
// bootstrap is conditional on both, as a fixed-design residual bootstrap is
// on its regressors. The first version drew a new path from the fitted chain,
// which pairs the input of one mode with the dynamics of another: where the
// input's amplitude follows the mode (a stiff person is pushed harder, as in
// `mjls simulate --log`), a stiff mode fed a soft mode's input is barely
// excited and vice versa. It also resampled residuals standardised by σ_phi
// across modes, which scales a mode's white (quantisation) part by the ratio
// of the modes' coloured parts, and kept the error carried over a switch.
// Its SDs were 0.3-0.4x the spread over independent logs for the soft mode and
// 1.3-1.6x for the stiff one (README, coverage study).

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "mjls/identification/switching.h"

namespace mjls::identification {
namespace {

constexpr double kBlockSeconds = 1.0;  // residual blocks: the HAC's longest lag

// The fitted model's φ_l response to the input of `log` along log.mode (the
// state carried across switches, restarted at gaps from the logged φ_l and
// its difference), without noise.
std::vector<double> ModelResponse(const ExperimentLog& log, const hri::RobotParameters& robot,
                                  const IdentificationOptions& options, const SwitchingResult& fit) {
  ExperimentLog one_mode = log;
  std::fill(one_mode.mode.begin(), one_mode.mode.end(), 1);
  std::vector<double> response(log.size()), phi, omega;
  for (const Segment& stretch : SplitSegments(one_mode, 0, options.gap_factor)) {
    double p = log.phi_l[stretch.begin];
    double w = stretch.size() > 1
                   ? (log.phi_l[stretch.begin + 1] - p) / (log.t[stretch.begin + 1] - log.t[stretch.begin])
                   : 0.0;
    std::size_t b = stretch.begin;
    while (b < stretch.end) {
      std::size_t e = b + 1;
      while (e < stretch.end && log.mode[e] == log.mode[b]) ++e;
      // One sample past the run (if any) gives the state where the next run starts.
      const Segment run{0, log.mode[b], b, std::min(e + 1, stretch.end)};
      if (run.size() >= 2) {
        SimulateSegment(log, run, robot, fit.fit.modes[log.mode[b] - 1].estimate, p, w, options, &phi, &omega);
      } else {
        phi.assign(1, p);
        omega.assign(1, w);
      }
      for (std::size_t k = b; k < e; ++k) response[k] = phi[k - b];
      if (e < stretch.end) {
        p = phi[e - b];
        w = omega[e - b];
      }
      b = e;
    }
  }
  return response;
}

// Takes out of `residual` (φ_l minus ModelResponse along decoded.mode) the
// free response from the best initial state of each decoded run, so that it
// becomes the output-error fit's residual (which has a free initial state per
// segment). What is left out is the carried-over error of the previous run:
// resampled into the middle of a run it would be noise the data do not have.
void RemoveInitialStates(const ExperimentLog& decoded, const hri::RobotParameters& robot,
                         const IdentificationOptions& options, const SwitchingResult& fit,
                         std::vector<double>* residual) {
  ExperimentLog unforced = decoded;  // the free response: no input
  std::fill(unforced.F_s.begin(), unforced.F_s.end(), 0.0);
  std::fill(unforced.tau_h.begin(), unforced.tau_h.end(), 0.0);
  std::vector<double> h1, h2, omega;
  for (const Segment& run : SplitSegments(decoded, 0, options.gap_factor)) {
    if (run.size() < 3) continue;
    const hri::HumanParameters& human = fit.fit.modes[run.mode - 1].estimate;
    SimulateSegment(unforced, run, robot, human, 1.0, 0.0, options, &h1, &omega);
    SimulateSegment(unforced, run, robot, human, 0.0, 1.0, options, &h2, &omega);
    Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (std::size_t k = run.begin; k < run.end; ++k) {
      const Eigen::Vector2d h(h1[k - run.begin], h2[k - run.begin]);
      normal += h * h.transpose();
      rhs += h * (*residual)[k];
    }
    const Eigen::Vector2d x0 = normal.ldlt().solve(rhs);
    if (!x0.allFinite()) continue;
    for (std::size_t k = run.begin; k < run.end; ++k) {
      (*residual)[k] -= x0(0) * h1[k - run.begin] + x0(1) * h2[k - run.begin];
    }
  }
}

// Noise for `decoded`: each run of mode m filled with circular blocks of
// `block` samples (cut at the run's end) from pool[m], that mode's residuals.
// Blocks keep the colour that force noise filtered by the dynamics gives
// them; drawing within the mode keeps both its coloured and its white
// (quantisation) level, which differ in ratio from mode to mode.
std::vector<double> BlockResample(const ExperimentLog& decoded, const std::vector<std::vector<double>>& pool,
                                  std::size_t block, std::mt19937_64* rng) {
  std::vector<double> out;
  out.reserve(decoded.size());
  while (out.size() < decoded.size()) {
    const std::vector<double>& from = pool[decoded.mode[out.size()] - 1];
    std::uniform_int_distribution<std::size_t> start(0, from.size() - 1);
    const std::size_t b = start(*rng);
    const int m = decoded.mode[out.size()];
    for (std::size_t j = 0; j < block && out.size() < decoded.size() && decoded.mode[out.size()] == m; ++j) {
      out.push_back(from[(b + j) % from.size()]);
    }
  }
  return out;
}

// Per mode the covariance and standard deviations of the replicates' (J_h,
// C_h, K_h) and the 95 % intervals estimate · exp(±1.96 s_log), s_log the
// standard deviation of the replicates' log θ (the output-error fit's form:
// positive; percentile intervals need hundreds of replicates to cover).
// NaN with fewer than two replicates.
void Summarise(const std::vector<std::vector<std::array<double, 3>>>& draws, const SwitchingResult& fit,
               BootstrapResult* out) {
  constexpr double kZ95 = 1.959963984540054;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t s = draws.size();
  out->std_error.assign(s, {nan, nan, nan});
  out->ci95.assign(s, {{{nan, nan}, {nan, nan}, {nan, nan}}});
  out->covariance.assign(s, {{{nan, nan, nan}, {nan, nan, nan}, {nan, nan, nan}}});
  out->log_covariance = out->covariance;
  if (out->replicates < 2) return;
  for (std::size_t m = 0; m < s; ++m) {
    const std::size_t n = draws[m].size();
    const hri::HumanParameters& e = fit.fit.modes[m].estimate;
    const std::array<double, 3> estimate = {e.J_h, e.C_h, e.K_h};
    std::array<double, 3> mean{}, mean_log{};
    for (const auto& d : draws[m]) {
      for (int a = 0; a < 3; ++a) {
        mean[a] += d[a] / n;
        mean_log[a] += std::log(d[a]) / n;
      }
    }
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        double ss = 0.0, ss_log = 0.0;
        for (const auto& d : draws[m]) {
          ss += (d[a] - mean[a]) * (d[b] - mean[b]);
          ss_log += (std::log(d[a]) - mean_log[a]) * (std::log(d[b]) - mean_log[b]);
        }
        out->covariance[m][a][b] = ss / (n - 1);
        out->log_covariance[m][a][b] = ss_log / (n - 1);
      }
      out->std_error[m][a] = std::sqrt(out->covariance[m][a][a]);
      const double s_log = std::sqrt(out->log_covariance[m][a][a]);
      out->ci95[m][a] = {estimate[a] * std::exp(-kZ95 * s_log), estimate[a] * std::exp(kZ95 * s_log)};
    }
  }
}

}  // namespace

BootstrapResult BootstrapSwitching(const std::vector<ExperimentLog>& logs, const hri::RobotParameters& robot,
                                   const IdentificationOptions& options, const SwitchingOptions& switching,
                                   const SwitchingResult& fit, int replicates, std::uint64_t seed) {
  if (replicates < 2) throw std::invalid_argument("bootstrap replicates: expected >= 2, got " + std::to_string(replicates));
  const int s = static_cast<int>(fit.fit.modes.size());
  SwitchingOptions again = switching;
  again.num_modes = s;
  // Per log, the fitted model's response along the decoded labels; per mode,
  // the pool of its output-error residuals (all logs, in order).
  std::vector<ExperimentLog> decoded = logs;
  std::vector<std::vector<double>> response(logs.size()), pool(s);
  for (std::size_t i = 0; i < logs.size(); ++i) {
    decoded[i].mode = fit.labels[i].mode;
    decoded[i].has_omega_l = false;
    decoded[i].omega_l.clear();
    response[i] = ModelResponse(decoded[i], robot, options, fit);
    std::vector<double> residual(logs[i].size());
    for (std::size_t k = 0; k < logs[i].size(); ++k) residual[k] = logs[i].phi_l[k] - response[i][k];
    RemoveInitialStates(decoded[i], robot, options, fit, &residual);
    for (std::size_t k = 0; k < logs[i].size(); ++k) pool[decoded[i].mode[k] - 1].push_back(residual[k]);
  }
  const std::size_t block = static_cast<std::size_t>(std::max(1.0, std::round(kBlockSeconds / fit.sample_time)));
  std::vector<std::vector<std::array<double, 3>>> draws(s);
  BootstrapResult out;
  for (int r = 0; r < replicates; ++r) {
    std::seed_seq seq{seed, static_cast<std::uint64_t>(r)};
    std::mt19937_64 rng(seq);
    std::vector<ExperimentLog> simulated = decoded;
    for (std::size_t i = 0; i < logs.size(); ++i) {
      const std::vector<double> noise = BlockResample(decoded[i], pool, block, &rng);
      for (std::size_t k = 0; k < noise.size(); ++k) simulated[i].phi_l[k] = response[i][k] + noise[k];
    }
    const SwitchingResult again_fit = IdentifySwitching(simulated, robot, options, again);
    if (!again_fit.failure.empty()) {
      ++out.failed;
      continue;
    }
    long right = 0, total = 0;
    for (std::size_t i = 0; i < simulated.size(); ++i) {
      for (std::size_t k = 0; k < simulated[i].size(); ++k) {
        right += again_fit.labels[i].mode[k] == simulated[i].mode[k];
        ++total;
      }
    }
    for (int m = 0; m < s; ++m) {
      const auto& e = again_fit.fit.modes[m].estimate;
      draws[m].push_back({e.J_h, e.C_h, e.K_h});
    }
    out.label_accuracy.push_back(static_cast<double>(right) / total);
    ++out.replicates;
  }
  Summarise(draws, fit, &out);
  return out;
}

void UseBootstrapUncertainty(const BootstrapResult& bootstrap, SwitchingResult* fit) {
  if (bootstrap.std_error.size() != fit->fit.modes.size()) {
    throw std::invalid_argument("bootstrap: " + std::to_string(bootstrap.std_error.size()) + " modes, the fit has " +
                                std::to_string(fit->fit.modes.size()));
  }
  for (std::size_t m = 0; m < fit->fit.modes.size(); ++m) {
    ModeEstimate& est = fit->fit.modes[m];
    est.std_error = bootstrap.std_error[m];
    est.ci95 = bootstrap.ci95[m];
    est.covariance = bootstrap.covariance[m];
    est.log_covariance = bootstrap.log_covariance[m];
    est.covariance_model = "bootstrap";
  }
}

}  // namespace mjls::identification
