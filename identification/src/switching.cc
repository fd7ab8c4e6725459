// IdentifySwitching and SelectModeCount (switching.h): the HMM fit
// (switching_em.cc), Viterbi labels, then the output-error fit of Identify()
// on the decoded segments.

#include "mjls/identification/switching.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "hmm.h"
#include "load_model.h"
#include "mjls/core/format.h"
#include "mjls/identification/transition_estimate.h"
#include "switching_em.h"

namespace mjls::identification {
namespace {

using internal::HmmFit;
using internal::SwitchingSequence;

void Validate(const std::vector<ExperimentLog>& logs, const hri::RobotParameters& robot,
              const IdentificationOptions& options, const SwitchingOptions& switching, int min_modes) {
  internal::ValidateLoadSide(robot);
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("identification options: " + why);
  if (!switching.IsValid(&why)) throw std::invalid_argument("switching options: " + why);
  if (logs.empty()) throw std::invalid_argument("no log given");
  std::size_t samples = 0;
  std::string files;
  for (const auto& log : logs) {
    if (log.size() == 0) throw std::invalid_argument(log.source + ": empty log");
    samples += log.size();
    files += (files.empty() ? "" : ", ") + log.source;
  }
  // Each mode's fit needs min_mode_samples samples: fewer in all the logs can
  // never be identified, whatever the decoding (bad input, not a failed fit).
  const std::size_t needed = static_cast<std::size_t>(min_modes) * options.min_mode_samples;
  if (samples < needed)
    throw std::invalid_argument(files + ": too little data: " + std::to_string(samples) + " samples; " +
                                std::to_string(min_modes) + " mode(s) need at least " +
                                std::to_string(needed) + " (" + std::to_string(options.min_mode_samples) +
                                " per mode)");
}

double MedianStep(const std::vector<ExperimentLog>& logs) {
  std::vector<double> dt;
  for (const auto& log : logs) {
    for (std::size_t k = 1; k < log.size(); ++k) dt.push_back(log.t[k] - log.t[k - 1]);
  }
  if (dt.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  return dt[dt.size() / 2];
}

// Viterbi labels (0-based, HMM order) and their posteriors on every sample;
// a stretch's end samples take their neighbour's, stretches without rows mode 0.
std::vector<SampleLabels> Decode(const std::vector<ExperimentLog>& logs,
                                 const std::vector<SwitchingSequence>& seqs, const HmmFit& fit,
                                 const SwitchingOptions& options) {
  std::vector<SampleLabels> labels(logs.size());
  const int s = fit.model.modes();
  for (std::size_t i = 0; i < logs.size(); ++i) {
    labels[i].mode.assign(logs[i].size(), 0);
    labels[i].probability.assign(logs[i].size(), 1.0 / s);
  }
  const Eigen::VectorXd initial = internal::StationaryDistribution(fit.model.transition);
  for (std::size_t q = 0; q < seqs.size(); ++q) {
    const SwitchingSequence& seq = seqs[q];
    if (seq.rows() == 0) continue;
    const std::vector<int> path =
        internal::Viterbi(internal::LogEmission(seq, fit.model, options), fit.model.transition, initial);
    SampleLabels& out = labels[seq.log_index];
    for (Eigen::Index r = 0; r < seq.rows(); ++r) {
      const std::size_t k = seq.begin + 1 + static_cast<std::size_t>(r);
      out.mode[k] = path[r];
      out.probability[k] = fit.posterior[q](r, path[r]);
    }
    out.mode[seq.begin] = out.mode[seq.begin + 1];
    out.probability[seq.begin] = out.probability[seq.begin + 1];
    out.mode[seq.end - 1] = out.mode[seq.end - 2];
    out.probability[seq.end - 1] = out.probability[seq.end - 2];
  }
  return labels;
}

// Mean decoded run length per mode (runs end at a mode change or a gap), s.
std::vector<double> DwellTimes(const std::vector<SampleLabels>& labels,
                               const std::vector<SwitchingSequence>& seqs, int s, double h) {
  std::vector<double> samples(s, 0.0), runs(s, 0.0);
  for (const auto& seq : seqs) {
    const auto& mode = labels[seq.log_index].mode;
    for (std::size_t k = seq.begin; k < seq.end; ++k) {
      samples[mode[k] - 1] += 1.0;
      if (k == seq.begin || mode[k] != mode[k - 1]) runs[mode[k] - 1] += 1.0;
    }
  }
  std::vector<double> dwell(s);
  for (int m = 0; m < s; ++m) {
    dwell[m] = runs[m] > 0 ? samples[m] / runs[m] * h : std::numeric_limits<double>::quiet_NaN();
  }
  return dwell;
}

// "" when every decoded mode has enough samples in runs long enough for the
// output-error fit, else which mode falls short and by how much.
std::string DataShortfall(const std::vector<ExperimentLog>& labeled, const IdentificationOptions& options, int s) {
  std::vector<int> samples(s + 1, 0);
  for (std::size_t i = 0; i < labeled.size(); ++i) {
    for (const Segment& seg : SplitSegments(labeled[i], static_cast<int>(i), options.gap_factor)) {
      if (static_cast<int>(seg.size()) >= options.min_segment_samples) samples[seg.mode] += static_cast<int>(seg.size());
    }
  }
  for (int m = 1; m <= s; ++m) {
    if (samples[m] < options.min_mode_samples) {
      return "decoded mode " + std::to_string(m) + " (modes by increasing K_h) holds " + std::to_string(samples[m]) +
             " samples in runs of at least " + std::to_string(options.min_segment_samples) + ", need " +
             std::to_string(options.min_mode_samples);
    }
  }
  return "";
}

std::string NotSupported(int s, const std::string& shortfall) {
  return "the logs do not support " + std::to_string(s) + " modes: " + shortfall + "; try fewer modes or --modes auto";
}

// Renumbers the modes so that mode 1 has the smallest K_h of `stiffness`.
std::vector<int> OrderByStiffness(const std::vector<double>& stiffness) {
  std::vector<int> order(stiffness.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return stiffness[a] < stiffness[b]; });
  return order;  // order[new] = old
}

// The Viterbi labels renumbered by the equation-error K (1-based), and the logs labelled with them.
struct Decoded {
  std::vector<SampleLabels> labels;
  std::vector<ExperimentLog> labeled;
  std::vector<int> order;  ///< order[new] = HMM index
};

Decoded DecodeByStiffness(const std::vector<ExperimentLog>& logs, const std::vector<SwitchingSequence>& seqs,
                          const HmmFit& fit, const SwitchingOptions& switching) {
  const int s = fit.model.modes();
  Decoded d;
  d.labels = Decode(logs, seqs, fit, switching);
  std::vector<double> k_hmm(s);
  for (int m = 0; m < s; ++m) k_hmm[m] = fit.model.Stiffness(m);
  d.order = OrderByStiffness(k_hmm);
  std::vector<int> rank(s);
  for (int m = 0; m < s; ++m) rank[d.order[m]] = m;
  d.labeled = logs;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    for (int& m : d.labels[i].mode) m = rank[m] + 1;
    d.labeled[i].mode = d.labels[i].mode;
  }
  return d;
}

// Decoded runs the output-error refit leaves out (shorter than min_segment_samples).
void CountShortRuns(const std::vector<ExperimentLog>& labeled, const IdentificationOptions& options,
                    SwitchingResult* result) {
  for (std::size_t i = 0; i < labeled.size(); ++i) {
    for (const Segment& seg : SplitSegments(labeled[i], static_cast<int>(i), options.gap_factor)) {
      if (static_cast<int>(seg.size()) >= options.min_segment_samples) continue;
      ++result->short_runs;
      result->short_run_samples += static_cast<int>(seg.size());
    }
  }
}

SwitchingResult Finish(const std::vector<ExperimentLog>& logs, const hri::RobotParameters& robot,
                       IdentificationOptions options, const SwitchingOptions& switching,
                       const std::vector<SwitchingSequence>& seqs, const HmmFit& fit) {
  const int s = fit.model.modes();
  SwitchingResult result;
  result.sample_time = MedianStep(logs);
  result.log_likelihood = fit.log_likelihood;
  result.parameters = internal::HmmParameters(s);
  result.samples = fit.samples;
  result.em_iterations = fit.iterations;
  result.reseeds = fit.reseeds;
  // HMM order → K order of the equation-error β, so the output-error fit sees modes 1..s by K.
  Decoded decoded = DecodeByStiffness(logs, seqs, fit, switching);
  std::vector<SampleLabels> labels = std::move(decoded.labels);
  const std::vector<int>& order = decoded.order;
  const std::string shortfall = DataShortfall(decoded.labeled, options, s);
  if (!shortfall.empty()) {
    result.failure = NotSupported(s, shortfall);
    result.labels = std::move(labels);
    return result;
  }
  CountShortRuns(decoded.labeled, options, &result);
  options.num_modes = s;
  result.fit = Identify(decoded.labeled, robot, options);
  // If the output-error K_h reorders the modes, renumber everything once more.
  std::vector<double> k_fit(s);
  for (int m = 0; m < s; ++m) k_fit[m] = result.fit.modes[m].estimate.K_h;
  const std::vector<int> second = OrderByStiffness(k_fit);
  std::vector<int> rank2(s);
  for (int m = 0; m < s; ++m) rank2[second[m]] = m;
  std::vector<ModeEstimate> modes(s);
  for (int m = 0; m < s; ++m) {
    modes[m] = result.fit.modes[second[m]];
    modes[m].mode = m + 1;
  }
  result.fit.modes = modes;
  for (auto& l : labels) {
    for (int& m : l.mode) m = rank2[m - 1] + 1;
  }
  // The chain: new index n ← HMM index order[second[n]].
  Eigen::MatrixXd counts(s, s);
  for (int a = 0; a < s; ++a) {
    for (int b = 0; b < s; ++b) counts(a, b) = fit.counts(order[second[a]], order[second[b]]);
  }
  result.chain = TransitionFromCounts(counts, result.sample_time);
  result.transition = result.chain.P;
  result.dwell_time_s = DwellTimes(labels, seqs, s, result.sample_time);
  long ambiguous = 0, total = 0;
  for (const auto& l : labels) {
    for (double p : l.probability) {
      ambiguous += p < 0.9;
      ++total;
    }
  }
  result.ambiguous_fraction = total > 0 ? static_cast<double>(ambiguous) / total : 0.0;
  result.labels = std::move(labels);
  return result;
}

}  // namespace

bool SwitchingOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (num_modes < 1 || num_modes > kMaxSwitchingModes) {
    return fail("num_modes: expected 1.." + std::to_string(kMaxSwitchingModes) + ", got " + std::to_string(num_modes));
  }
  if (restarts < 1) return fail("restarts: expected >= 1, got " + std::to_string(restarts));
  if (max_em_iterations < 1) return fail("max_em_iterations: expected >= 1");
  if (!(tolerance > 0)) return fail("tolerance: expected > 0");
  if (!(window_seconds > 0 && std::isfinite(window_seconds))) return fail("window_seconds: expected > 0");
  if (!(outlier_probability >= 0 && outlier_probability < 0.5)) return fail("outlier_probability: expected in [0, 0.5)");
  if (!(outlier_scale > 1 && std::isfinite(outlier_scale))) return fail("outlier_scale: expected > 1");
  if (!(min_occupancy >= 0 && std::isfinite(min_occupancy))) return fail("min_occupancy: expected >= 0");
  if (max_reseeds < 0) return fail("max_reseeds: expected >= 0, got " + std::to_string(max_reseeds));
  return true;
}

SwitchingResult IdentifySwitching(const std::vector<ExperimentLog>& logs, const hri::RobotParameters& robot,
                                  const IdentificationOptions& options, const SwitchingOptions& switching) {
  Validate(logs, robot, options, switching, switching.num_modes);
  const std::vector<SwitchingSequence> seqs = internal::MakeSequences(logs, robot, options);
  const HmmFit fit = internal::FitHmm(seqs, switching, switching.num_modes);
  if (fit.samples == 0) throw std::invalid_argument("the logs hold no stretch of 3 or more samples without a gap");
  return Finish(logs, robot, options, switching, seqs, fit);
}

ModeSelection SelectModeCount(const std::vector<ExperimentLog>& logs, const hri::RobotParameters& robot,
                              const IdentificationOptions& options, const SwitchingOptions& switching,
                              int max_modes) {
  Validate(logs, robot, options, switching, 1);
  if (max_modes < 1 || max_modes > kMaxSwitchingModes) {
    throw std::invalid_argument("max_modes: expected 1.." + std::to_string(kMaxSwitchingModes));
  }
  const std::vector<SwitchingSequence> seqs = internal::MakeSequences(logs, robot, options);
  ModeSelection selection;
  std::vector<HmmFit> fits;
  for (int s = 1; s <= max_modes; ++s) {
    fits.push_back(internal::FitHmm(seqs, switching, s));
    const HmmFit& fit = fits.back();
    if (fit.samples == 0) throw std::invalid_argument("the logs hold no stretch of 3 or more samples without a gap");
    ModeCount row{s, fit.log_likelihood, internal::HmmParameters(s), 0.0, true, ""};
    row.bic = -2.0 * row.log_likelihood + row.parameters * std::log(static_cast<double>(fit.samples));
    // A candidate whose decoded modes cannot be fitted is reported, not chosen.
    row.reason = DataShortfall(DecodeByStiffness(logs, seqs, fit, switching).labeled, options, s);
    row.fitted = row.reason.empty();
    selection.table.push_back(row);
  }
  int best = -1;
  for (std::size_t i = 0; i < selection.table.size(); ++i) {
    if (selection.table[i].fitted && (best < 0 || selection.table[i].bic < selection.table[best].bic)) {
      best = static_cast<int>(i);
    }
  }
  if (best < 0) {
    std::string why;
    for (const auto& row : selection.table) why += (why.empty() ? "" : "; ") + std::to_string(row.modes) + ": " + row.reason;
    selection.result.failure = "no number of modes from 1 to " + std::to_string(max_modes) +
                               " could be fitted (" + why + ")";
    return selection;
  }
  selection.best = selection.table[best].modes;
  selection.result = Finish(logs, robot, options, switching, seqs, fits[best]);
  return selection;
}

std::vector<std::string> DistinguishabilityWarnings(const SwitchingResult& fit, const BootstrapResult* bootstrap) {
  std::vector<std::string> warnings;
  const int s = static_cast<int>(fit.fit.modes.size());
  const BootstrapResult* intervals = bootstrap != nullptr && bootstrap->replicates >= 2 ? bootstrap : nullptr;
  for (int i = 0; i < s; ++i) {
    for (int j = i + 1; j < s; ++j) {
      bool all_overlap = true;
      for (int a = 0; a < 3 && all_overlap; ++a) {
        const auto& ci_i = intervals ? intervals->ci95[i][a] : fit.fit.modes[i].ci95[a];
        const auto& ci_j = intervals ? intervals->ci95[j][a] : fit.fit.modes[j].ci95[a];
        if (!(std::isfinite(ci_i[0]) && std::isfinite(ci_i[1]) && std::isfinite(ci_j[0]) && std::isfinite(ci_j[1]))) {
          all_overlap = false;
        } else {
          all_overlap = ci_i[0] <= ci_j[1] && ci_j[0] <= ci_i[1];
        }
      }
      if (all_overlap) {
        warnings.push_back("modes " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                           " are not distinguishable: the 95 % intervals of J_h, C_h and K_h all overlap (" +
                           (intervals ? "bootstrap" : "output-error, segmentation taken as known") +
                           "); the log may hold fewer modes (try --modes auto)");
      }
    }
  }
  if (bootstrap != nullptr && bootstrap->failed > 0) {
    warnings.push_back(std::to_string(bootstrap->failed) + " of " +
                       std::to_string(bootstrap->failed + bootstrap->replicates) +
                       " bootstrap replicates lost a mode (their logs, simulated from this fit, did not support " +
                       std::to_string(fit.fit.modes.size()) +
                       " modes): the modes may not be distinguishable" +
                       (intervals ? "; the bootstrap errors come from the other " + std::to_string(bootstrap->replicates)
                                  : std::string()));
  }
  if (fit.ambiguous_fraction > 0.05) {
    warnings.push_back(core::FormatNumber(100.0 * fit.ambiguous_fraction, 3) +
                       " % of the samples have a posterior below 0.9 for their decoded mode: the modes are "
                       "hard to tell apart on those samples");
  }
  return warnings;
}

}  // namespace mjls::identification
