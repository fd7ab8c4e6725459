// Baum–Welch EM for the Markov-switching regression of switching_em.h.
// Initialisation: equation-error fits of β on short windows, clustered by
// k-means (the first start from quantiles of β₃, the others k-means++), the
// windows' clusters taken as hard posteriors for a first M-step.

#include "switching_em.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "hmm.h"
#include "segment_data.h"

namespace mjls::identification::internal {
namespace {

constexpr double kLogSqrt2Pi = 0.91893853320467274178;
constexpr double kMinTransition = 1e-10;

// Weighted least squares of a on x (column-scaled normal equations). False
// when the weighted regressors are rank deficient.
bool WeightedFit(const Eigen::MatrixXd& AtA, const Eigen::Vector3d& Atb, Eigen::Vector3d* beta) {
  const Eigen::Vector3d d = AtA.diagonal();
  if (!(d.minCoeff() > 0)) return false;
  const Eigen::Vector3d scale = d.cwiseSqrt().cwiseInverse();
  const Eigen::Matrix3d S = scale.asDiagonal();
  const Eigen::Matrix3d N = S * AtA * S;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(N);
  const Eigen::Vector3d sv = svd.singularValues();
  if (!(sv(2) > 1e-10 * sv(0))) return false;
  *beta = S * N.ldlt().solve(S * Atb);
  return beta->allFinite();
}

// M-step for β and σ from posteriors (and the inlier responsibilities at the
// current model); a mode with almost no weight keeps its old β. σ is shared:
// the prediction error is the φ_l sensor's noise through the second
// difference, the same in every mode (per-mode σ would let a single-mode log
// split into "modes" of different noise level).
void UpdateRegression(const std::vector<SwitchingSequence>& seqs,
                      const std::vector<Eigen::MatrixXd>& posterior, const SwitchingOptions& options,
                      HmmModel* model) {
  const int s = model->modes();
  const double eps = options.outlier_probability, lambda = options.outlier_scale;
  double ss_all = 0.0, weight_all = 0.0;
  for (int m = 0; m < s; ++m) {
    Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
    double weight = 0.0;
    std::vector<Eigen::VectorXd> w(seqs.size());
    const Eigen::RowVector3d beta = model->beta.row(m);
    const double sigma = model->sigma(m);
    for (std::size_t q = 0; q < seqs.size(); ++q) {
      const auto& seq = seqs[q];
      if (seq.rows() == 0) continue;
      const Eigen::ArrayXd z = ((seq.a - seq.x * beta.transpose()) / sigma).array();
      // Inlier responsibility (1 when there is no outlier component).
      Eigen::ArrayXd inlier = Eigen::ArrayXd::Ones(z.size());
      if (eps > 0 && std::isfinite(sigma)) {
        const Eigen::ArrayXd in = (1 - eps) * (-0.5 * z.square()).exp();
        const Eigen::ArrayXd out = eps / lambda * (-0.5 * z.square() / (lambda * lambda)).exp();
        inlier = (in + out > 0).select(in / (in + out), 0.0);
      }
      w[q] = posterior[q].col(m).array() * inlier;
      AtA.noalias() += seq.x.transpose() * w[q].asDiagonal() * seq.x;
      Atb.noalias() += seq.x.transpose() * w[q].cwiseProduct(seq.a);
      weight += w[q].sum();
    }
    Eigen::Vector3d b = beta.transpose();
    if (weight >= 10.0 && WeightedFit(AtA, Atb, &b)) model->beta.row(m) = b.transpose();
    for (std::size_t q = 0; q < seqs.size(); ++q) {
      if (seqs[q].rows() == 0) continue;
      ss_all += w[q].dot((seqs[q].a - seqs[q].x * model->beta.row(m).transpose()).cwiseAbs2());
    }
    weight_all += weight;
  }
  if (weight_all > 0) model->sigma.setConstant(std::max(std::sqrt(ss_all / weight_all), 1e-12));
}

// Transition counts → row-stochastic P, every entry at least kMinTransition.
Eigen::MatrixXd NormaliseTransitions(Eigen::MatrixXd counts) {
  counts = counts.cwiseMax(0.0);
  for (Eigen::Index i = 0; i < counts.rows(); ++i) {
    const double sum = counts.row(i).sum();
    if (!(sum > 0)) counts.row(i).setConstant(1.0);
    counts.row(i) /= counts.row(i).sum();
    counts.row(i) = counts.row(i).cwiseMax(kMinTransition);
    counts.row(i) /= counts.row(i).sum();
  }
  return counts;
}

struct Window {
  std::size_t seq = 0;
  Eigen::Index begin = 0, end = 0;
  Eigen::Vector3d beta;
};

std::vector<Window> WindowFits(const std::vector<SwitchingSequence>& seqs, Eigen::Index length) {
  std::vector<Window> windows;
  for (std::size_t q = 0; q < seqs.size(); ++q) {
    const auto& seq = seqs[q];
    for (Eigen::Index b = 0; b + length <= seq.rows(); b += length) {
      // The last window takes a short tail.
      const Eigen::Index e = seq.rows() - (b + length) < length ? seq.rows() : b + length;
      const auto x = seq.x.middleRows(b, e - b);
      Window w{q, b, e, Eigen::Vector3d::Zero()};
      if (WeightedFit(x.transpose() * x, x.transpose() * seq.a.segment(b, e - b), &w.beta)) {
        windows.push_back(w);
      }
      if (e == seq.rows()) break;
    }
  }
  return windows;
}

// Robustly standardised window parameters (median, MAD), clipped at ±5.
std::vector<Eigen::Vector3d> Features(const std::vector<Window>& windows) {
  std::vector<Eigen::Vector3d> f(windows.size());
  for (int c = 0; c < 3; ++c) {
    std::vector<double> v;
    for (const auto& w : windows) v.push_back(w.beta(c));
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    const double median = v[v.size() / 2];
    for (auto& x : v) x = std::abs(x - median);
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    const double mad = std::max(1.4826 * v[v.size() / 2], 1e-300);
    for (std::size_t i = 0; i < windows.size(); ++i) {
      f[i](c) = std::clamp((windows[i].beta(c) - median) / mad, -5.0, 5.0);
    }
  }
  return f;
}

// Lloyd's k-means from `centers`; returns the cluster of every point.
std::vector<int> KMeans(const std::vector<Eigen::Vector3d>& f, std::vector<Eigen::Vector3d> centers) {
  const int s = static_cast<int>(centers.size());
  std::vector<int> label(f.size(), 0);
  for (int iteration = 0; iteration < 100; ++iteration) {
    bool changed = false;
    for (std::size_t i = 0; i < f.size(); ++i) {
      int best = 0;
      for (int m = 1; m < s; ++m) {
        if ((f[i] - centers[m]).squaredNorm() < (f[i] - centers[best]).squaredNorm()) best = m;
      }
      changed = changed || best != label[i];
      label[i] = best;
    }
    if (!changed && iteration > 0) break;
    std::vector<Eigen::Vector3d> sum(s, Eigen::Vector3d::Zero());
    std::vector<int> count(s, 0);
    for (std::size_t i = 0; i < f.size(); ++i) {
      sum[label[i]] += f[i];
      ++count[label[i]];
    }
    for (int m = 0; m < s; ++m) {
      if (count[m] > 0) centers[m] = sum[m] / count[m];
    }
  }
  return label;
}

// Start `restart`: 0 from equal-count groups of β₃ (−K/J), else k-means++.
std::vector<Eigen::Vector3d> InitialCenters(const std::vector<Eigen::Vector3d>& f, int s, int restart,
                                            std::uint64_t seed) {
  std::vector<Eigen::Vector3d> centers;
  if (restart == 0) {
    std::vector<std::size_t> order(f.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return f[i](2) < f[j](2); });
    for (int m = 0; m < s; ++m) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      const std::size_t b = order.size() * m / s, e = order.size() * (m + 1) / s;
      for (std::size_t i = b; i < e; ++i) sum += f[order[i]];
      centers.push_back(sum / std::max<std::size_t>(1, e - b));
    }
    return centers;
  }
  std::seed_seq seq{seed, static_cast<std::uint64_t>(restart)};
  std::mt19937_64 rng(seq);
  centers.push_back(f[std::uniform_int_distribution<std::size_t>(0, f.size() - 1)(rng)]);
  std::vector<double> d2(f.size());
  while (static_cast<int>(centers.size()) < s) {
    for (std::size_t i = 0; i < f.size(); ++i) {
      d2[i] = std::numeric_limits<double>::infinity();
      for (const auto& c : centers) d2[i] = std::min(d2[i], (f[i] - c).squaredNorm());
    }
    std::discrete_distribution<std::size_t> pick(d2.begin(), d2.end());
    centers.push_back(f[pick(rng)]);
  }
  return centers;
}

// The model after one M-step on the windows' clusters as hard posteriors.
HmmModel InitialModel(const std::vector<SwitchingSequence>& seqs, const std::vector<Window>& windows,
                      const std::vector<int>& cluster, int s, const SwitchingOptions& options) {
  std::vector<Eigen::MatrixXd> posterior(seqs.size());
  for (std::size_t q = 0; q < seqs.size(); ++q) posterior[q] = Eigen::MatrixXd::Zero(seqs[q].rows(), s);
  int switches = 0;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const Window& w = windows[i];
    posterior[w.seq].block(w.begin, cluster[i], w.end - w.begin, 1).setOnes();
    if (i > 0 && windows[i - 1].seq == w.seq && cluster[i - 1] != cluster[i]) ++switches;
  }
  HmmModel model;
  model.beta = Eigen::MatrixXd::Zero(s, 3);
  model.sigma = Eigen::VectorXd::Constant(s, std::numeric_limits<double>::infinity());
  // The pooled fit first, for modes that get no window.
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  Eigen::Index rows = 0;
  for (const auto& seq : seqs) {
    AtA += seq.x.transpose() * seq.x;
    Atb += seq.x.transpose() * seq.a;
    rows += seq.rows();
  }
  Eigen::Vector3d pooled = Eigen::Vector3d::Zero();
  WeightedFit(AtA, Atb, &pooled);
  double ss = 0.0;
  for (const auto& seq : seqs) ss += (seq.a - seq.x * pooled).squaredNorm();
  for (int m = 0; m < s; ++m) model.beta.row(m) = pooled.transpose();
  model.sigma.setConstant(std::max(std::sqrt(ss / std::max<Eigen::Index>(rows, 1)), 1e-12));
  SwitchingOptions no_outliers = options;
  no_outliers.outlier_probability = 0.0;
  UpdateRegression(seqs, posterior, no_outliers, &model);
  const double q = s == 1 ? 0.0 : std::clamp(static_cast<double>(switches) / std::max<Eigen::Index>(rows, 1), 1e-4, 0.05);
  model.transition = Eigen::MatrixXd::Constant(s, s, s == 1 ? 1.0 : q / (s - 1));
  model.transition.diagonal().setConstant(1.0 - q);
  return model;
}

// Rows of the initial window fits: options.window_seconds at the logs' step, at least 10.
Eigen::Index WindowRows(const std::vector<SwitchingSequence>& seqs, const SwitchingOptions& options) {
  double h = 0.0;
  for (const auto& seq : seqs) {
    if (seq.rows() > 0) {
      h = 1.0 / seq.d_v(0) / 2.0;
      break;
    }
  }
  return std::max<Eigen::Index>(10, std::llround(options.window_seconds / std::max(h, 1e-300)));
}

// Σ_k P(mode m at k) (a_k − x_k β_m)², the weighted residual sum of squares of every mode.
Eigen::VectorXd WeightedResidual(const std::vector<SwitchingSequence>& seqs,
                                 const std::vector<Eigen::MatrixXd>& posterior, const HmmModel& model) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(model.modes());
  for (std::size_t q = 0; q < seqs.size(); ++q) {
    if (seqs[q].rows() == 0) continue;
    for (int m = 0; m < model.modes(); ++m) {
      const Eigen::VectorXd r = seqs[q].a - seqs[q].x * model.beta.row(m).transpose();
      out(m) += posterior[q].col(m).dot(r.cwiseAbs2());
    }
  }
  return out;
}

// Re-seeds the emptied mode `empty` by splitting `donor`: window fits over the
// runs of samples whose most probable mode is `donor`, 2-means of their
// standardised β (started from the halves of β₃), one M-step per half; the
// new mode enters and leaves as the donor does. False when the donor's
// samples do not give two non-empty clusters of windows.
bool SplitMode(const std::vector<SwitchingSequence>& seqs, const std::vector<Eigen::MatrixXd>& posterior,
               int donor, int empty, Eigen::Index length, const SwitchingOptions& options, HmmModel* model) {
  std::vector<Window> windows;
  for (std::size_t q = 0; q < seqs.size(); ++q) {
    const auto& seq = seqs[q];
    Eigen::Index begin = 0;
    for (Eigen::Index r = 0; r <= seq.rows(); ++r) {
      Eigen::Index m = -1;
      if (r < seq.rows()) posterior[q].row(r).maxCoeff(&m);
      if (m == donor) continue;
      for (Eigen::Index b = begin; b + length <= r; b += length) {
        const Eigen::Index e = r - (b + length) < length ? r : b + length;
        const auto x = seq.x.middleRows(b, e - b);
        Window w{q, b, e, Eigen::Vector3d::Zero()};
        if (WeightedFit(x.transpose() * x, x.transpose() * seq.a.segment(b, e - b), &w.beta)) windows.push_back(w);
        if (e == r) break;
      }
      begin = r + 1;
    }
  }
  if (windows.size() < 2) return false;
  const std::vector<Eigen::Vector3d> f = Features(windows);
  const std::vector<int> cluster = KMeans(f, InitialCenters(f, 2, 0, options.seed));
  std::vector<Eigen::MatrixXd> hard(seqs.size());
  for (std::size_t q = 0; q < seqs.size(); ++q) hard[q] = Eigen::MatrixXd::Zero(seqs[q].rows(), model->modes());
  int in_empty = 0;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const Window& w = windows[i];
    hard[w.seq].block(w.begin, cluster[i] == 0 ? donor : empty, w.end - w.begin, 1).setOnes();
    in_empty += cluster[i];
  }
  if (in_empty == 0 || in_empty == static_cast<int>(windows.size())) return false;
  SwitchingOptions no_outliers = options;
  no_outliers.outlier_probability = 0.0;
  const Eigen::VectorXd sigma = model->sigma;
  model->beta.row(empty) = model->beta.row(donor);
  UpdateRegression(seqs, hard, no_outliers, model);
  model->sigma = sigma;  // shared by every mode: the split does not change the noise
  Eigen::MatrixXd& P = model->transition;
  const double stay = P(donor, donor), leave = std::max(1.0 - stay, 1e-4);
  P.col(empty) = P.col(donor);
  P.row(empty) = P.row(donor);
  P(empty, empty) = stay;
  P(empty, donor) = P(donor, empty) = leave;
  P = NormaliseTransitions(P);
  return true;
}

// Samples (posterior mass) per mode.
Eigen::VectorXd Occupancy(const std::vector<Eigen::MatrixXd>& posterior, int s) {
  Eigen::VectorXd occupancy = Eigen::VectorXd::Zero(s);
  for (const auto& p : posterior) {
    if (p.rows() > 0) occupancy += p.colwise().sum().transpose();
  }
  return occupancy;
}

}  // namespace

HmmFit RunEm(const std::vector<SwitchingSequence>& seqs, HmmModel model, const SwitchingOptions& options) {
  HmmFit fit, collapsed;
  bool have_collapsed = false;
  int reseeds = 0;
  for (const auto& seq : seqs) fit.samples += static_cast<int>(seq.rows());
  fit.posterior.resize(seqs.size());
  const int s = model.modes();
  const Eigen::Index length = WindowRows(seqs, options);
  double previous = -std::numeric_limits<double>::infinity();
  for (int iteration = 0;; ++iteration) {
    // E-step.
    const Eigen::VectorXd initial = StationaryDistribution(model.transition);
    Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(s, s);
    double ll = 0.0;
    for (std::size_t q = 0; q < seqs.size(); ++q) {
      if (seqs[q].rows() == 0) continue;
      ForwardBackward fb = RunForwardBackward(LogEmission(seqs[q], model, options), model.transition, initial);
      ll += fb.log_likelihood;
      counts += fb.transitions;
      fit.posterior[q] = std::move(fb.posterior);
    }
    fit.model = model;
    fit.counts = counts;
    fit.log_likelihood = ll;
    fit.iterations = iteration;
    if (!std::isfinite(ll) || iteration >= options.max_em_iterations) break;
    // An emptied mode: split the worst-fitting one (largest weighted residual) for it.
    Eigen::Index emptied = 0;
    if (s > 1 && reseeds < options.max_reseeds && Occupancy(fit.posterior, s).minCoeff(&emptied) < options.min_occupancy) {
      if (!have_collapsed) {
        collapsed = fit;
        have_collapsed = true;
      }
      Eigen::VectorXd rss = WeightedResidual(seqs, fit.posterior, model);
      rss(emptied) = -1.0;
      Eigen::Index donor = 0;
      rss.maxCoeff(&donor);
      ++reseeds;
      if (SplitMode(seqs, fit.posterior, static_cast<int>(donor), static_cast<int>(emptied), length, options, &model)) {
        previous = -std::numeric_limits<double>::infinity();
        continue;
      }
    }
    if (ll - previous < options.tolerance * fit.samples) break;
    previous = ll;
    // M-step.
    UpdateRegression(seqs, fit.posterior, options, &model);
    if (s > 1) model.transition = NormaliseTransitions(counts);
  }
  // A split must earn its parameters: else the data hold fewer than s modes.
  if (have_collapsed) {
    const double penalty = 0.5 * (HmmParameters(s) - HmmParameters(s - 1)) * std::log(std::max(fit.samples, 2));
    const bool still_empty = Occupancy(fit.posterior, s).minCoeff() < options.min_occupancy;
    if (still_empty || !(fit.log_likelihood > collapsed.log_likelihood + penalty)) fit = std::move(collapsed);
  }
  fit.reseeds = reseeds;
  return fit;
}

std::vector<SwitchingSequence> MakeSequences(const std::vector<ExperimentLog>& logs,
                                             const hri::RobotParameters& robot,
                                             const IdentificationOptions& options) {
  std::vector<SwitchingSequence> out;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    ExperimentLog one_mode = logs[i];
    std::fill(one_mode.mode.begin(), one_mode.mode.end(), 1);
    for (const Segment& seg : SplitSegments(one_mode, static_cast<int>(i), options.gap_factor)) {
      SwitchingSequence seq;
      seq.log_index = static_cast<int>(i);
      seq.begin = seg.begin;
      seq.end = seg.end;
      const Eigen::Index rows = seg.size() >= 3 ? static_cast<Eigen::Index>(seg.size()) - 2 : 0;
      seq.x.resize(rows, 3);
      seq.a.resize(rows);
      seq.d_a.resize(rows);
      seq.d_v.resize(rows);
      if (rows > 0) {
        const SegmentData d = PrepareSegment(one_mode, seg, robot, options);
        for (Eigen::Index r = 0; r < rows; ++r) {
          const std::size_t k = static_cast<std::size_t>(r) + 1;
          const double h1 = d.t[k] - d.t[k - 1], h2 = d.t[k + 1] - d.t[k], span = h1 + h2;
          seq.a(r) = 2.0 * ((d.phi[k + 1] - d.phi[k]) / h2 - (d.phi[k] - d.phi[k - 1]) / h1) / span;
          seq.x.row(r) << d.u[k], (d.phi[k + 1] - d.phi[k - 1]) / span, d.phi[k];
          seq.d_a(r) = 2.0 / (h2 * span);
          seq.d_v(r) = 1.0 / span;
        }
      }
      out.push_back(std::move(seq));
    }
  }
  return out;
}

Eigen::MatrixXd LogEmission(const SwitchingSequence& seq, const HmmModel& model,
                            const SwitchingOptions& options) {
  const int s = model.modes();
  const double eps = options.outlier_probability, lambda = options.outlier_scale;
  Eigen::MatrixXd out(seq.rows(), s);
  for (int m = 0; m < s; ++m) {
    const double sigma = model.sigma(m);
    const Eigen::ArrayXd z = ((seq.a - seq.x * model.beta.row(m).transpose()) / sigma).array();
    const Eigen::ArrayXd log_in = std::log1p(-eps) - 0.5 * z.square();
    Eigen::ArrayXd log_mix = log_in;
    if (eps > 0) {
      const Eigen::ArrayXd log_out = std::log(eps / lambda) - 0.5 * z.square() / (lambda * lambda);
      const Eigen::ArrayXd top = log_in.max(log_out);
      log_mix = top + ((log_in - top).exp() + (log_out - top).exp()).log();
    }
    const Eigen::ArrayXd jacobian = (seq.d_a - model.beta(m, 1) * seq.d_v).array().abs();
    out.col(m) = log_mix - kLogSqrt2Pi - std::log(sigma) + jacobian.log();
  }
  return out;
}

HmmFit FitHmm(const std::vector<SwitchingSequence>& sequences, const SwitchingOptions& options,
              int modes) {
  const Eigen::Index length = WindowRows(sequences, options);
  const std::vector<Window> windows = WindowFits(sequences, length);
  const std::vector<Eigen::Vector3d> f = windows.empty() ? std::vector<Eigen::Vector3d>() : Features(windows);
  HmmFit best;
  best.log_likelihood = -std::numeric_limits<double>::infinity();
  const int starts = modes == 1 || static_cast<int>(windows.size()) < modes ? 1 : options.restarts;
  for (int r = 0; r < starts; ++r) {
    std::vector<int> cluster(windows.size(), 0);
    if (modes > 1 && static_cast<int>(windows.size()) >= modes) {
      cluster = KMeans(f, InitialCenters(f, modes, r, options.seed));
    }
    HmmFit fit = RunEm(sequences, InitialModel(sequences, windows, cluster, modes, options), options);
    if (r == 0 || fit.log_likelihood > best.log_likelihood) best = std::move(fit);
  }
  return best;
}

}  // namespace mjls::identification::internal
