#include "mjls/hri/mu_study.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mjls/core/format.h"
#include "mjls/core/jump_linear_system.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/riccati.h"
#include "mjls/core/robust_regulator.h"
#include "mjls/core/stability.h"
#include "mjls/hri/design.h"
#include "mjls/hri/srpar.h"
#include "checks.h"

namespace mjls::hri {
namespace {

void CheckInput(const Scenario& sc, const std::vector<double>& mu,
                const std::vector<std::vector<PublishedNumber>>& table5) {
  sc.Validate();
  if (mu.empty()) throw std::invalid_argument("mu: expected at least one value");
  for (double m : mu)
    if (!(m > 0.0))
      throw std::invalid_argument("mu: expected positive numbers (or inf), got " + core::FormatNumber(m));
  if (static_cast<int>(table5.size()) != sc.num_modes())
    throw std::invalid_argument("table5: expected one row of 4 published gains per mode (" +
                                std::to_string(sc.num_modes()) + "), got " + std::to_string(table5.size()));
  for (std::size_t i = 0; i < table5.size(); ++i) {
    const std::string where = internal::ItemKey("table5", static_cast<int>(i));
    if (table5[i].size() != 4)
      throw std::invalid_argument(where + ": expected 4 gains [K1 K2 K3 K_int], got " +
                                  std::to_string(table5[i].size()));
    for (const PublishedNumber& k : table5[i])
      if (!std::isfinite(k.value) || !(k.half_unit > 0.0))
        throw std::invalid_argument(where + ": expected finite gains with a positive half unit");
  }
}

// What every μ shares: the plant with and without the uncertainty, the design
// and the LQR-DMJLS reference.
struct StudySetup {
  core::MarkovChain chain;
  core::JumpLinearSystem uncertain;
  core::JumpLinearSystem certain;  // H = 0, E = 0: RR without uncertainty
  core::QuadraticWeights weights;
  std::vector<Eigen::MatrixXd> terminal;
  core::RecursionOptions recursion;  // exactly lqr.horizon steps
  core::RecursionResult lqr;
};

StudySetup MakeSetup(const Scenario& sc, const std::vector<ModeUncertaintyReport>& reports) {
  std::vector<core::ModeUncertainty> uncertainty;
  for (const auto& r : reports) uncertainty.push_back(r.uncertainty);
  const core::MarkovChain chain(sc.transition);
  core::JumpLinearSystem uncertain =
      BuildSrparJumpSystem(sc.robot, sc.human_modes, chain, sc.sample_time, uncertainty);
  const int n = uncertain.num_states(), m = uncertain.num_inputs();
  const core::ModeUncertainty none{Eigen::MatrixXd::Zero(n, 1), Eigen::MatrixXd::Zero(1, n),
                                   Eigen::MatrixXd::Zero(1, m)};
  core::JumpLinearSystem certain = BuildSrparJumpSystem(
      sc.robot, sc.human_modes, chain, sc.sample_time,
      std::vector<core::ModeUncertainty>(sc.human_modes.size(), none));
  core::RecursionOptions recursion;
  recursion.max_iterations = sc.lqr.horizon;
  recursion.tolerance = 0.0;
  StudySetup setup{chain,         std::move(uncertain), std::move(certain), Weights(sc),
                   {},            recursion,            {}};
  setup.terminal = core::ScaledIdentityTerminal(setup.uncertain, sc.lqr.terminal);
  setup.lqr = core::SolveLqrRecursion(setup.certain, setup.weights, setup.terminal, recursion);
  return setup;
}

// max_i max|A_i − B_i| / max|B_i|, +∞ when a side has no gains.
double MaxRelativeGap(const std::vector<Eigen::MatrixXd>& A, const std::vector<Eigen::MatrixXd>& B) {
  if (A.size() != B.size()) return std::numeric_limits<double>::infinity();
  double gap = 0.0;
  for (std::size_t i = 0; i < B.size(); ++i)
    gap = std::max(gap, (A[i] - B[i]).cwiseAbs().maxCoeff() / B[i].cwiseAbs().maxCoeff());
  return gap;
}

double Table5Distance(const std::vector<Eigen::MatrixXd>& K,
                      const std::vector<std::vector<PublishedNumber>>& table5) {
  double distance = 0.0;
  for (std::size_t i = 0; i < K.size(); ++i)
    for (int c = 0; c < 4; ++c) {
      const PublishedNumber& k = table5[i][c];
      distance = std::max(distance, std::abs(K[i](0, c) - k.value) / std::max(std::abs(k.value), k.half_unit));
    }
  return distance;
}

MuStudyRow StudyOneMu(const Scenario& sc, const StudySetup& setup, double mu,
                      const std::vector<std::vector<PublishedNumber>>& table5) {
  core::RobustOptions options;
  options.mu = mu;
  options.alpha = sc.rr.alpha;
  options.recursion = setup.recursion;
  const core::RobustResult r = core::SolveRobustRecursion(setup.uncertain, setup.weights, setup.terminal, options);
  const core::RobustResult r0 = core::SolveRobustRecursion(setup.certain, setup.weights, setup.terminal, options);
  MuStudyRow row;
  row.mu = mu;
  row.termination = r.termination;
  row.message = r.message;
  row.rr_without_uncertainty_vs_lqr = MaxRelativeGap(r0.K, setup.lqr.K);
  if (static_cast<int>(r.K.size()) != setup.uncertain.num_modes()) return row;
  row.K = r.K;
  const std::vector<Eigen::MatrixXd> A = core::ClosedLoop(setup.uncertain, r.K);
  row.mode_radii = core::ModeSpectralRadii(A);
  row.mss_radius = core::MeanSquareRadius(setup.chain, A);
  row.table5_distance = Table5Distance(r.K, table5);
  for (std::size_t i = 0; i < r.K.size(); ++i) {
    const core::ModeUncertainty& u = setup.uncertain.uncertainty(static_cast<int>(i));
    row.uncertainty_gain.push_back((u.E_F + u.E_B * r.K[i]).norm());
  }
  row.min_rcond = r.min_rcond;
  return row;
}

}  // namespace

MuStudyResult RunMuStudy(const Scenario& sc, const std::vector<double>& mu,
                         const std::vector<std::vector<PublishedNumber>>& table5) {
  CheckInput(sc, mu, table5);
  MuStudyResult result;
  // The scenario's `rr.bound:` options (or their defaults), as `reproduce` uses them.
  result.uncertainty = sc.robustness.human_distribution.empty()
                           ? DeriveSrparUncertaintyReport(sc.robot, sc.human_modes, sc.robustness.relative_std,
                                                          sc.sample_time, sc.rr.bound)
                           : DeriveSrparUncertaintyReport(sc.robot, sc.human_modes, ScenarioHumanSampler(sc),
                                                          sc.sample_time, sc.rr.bound);
  const StudySetup setup = MakeSetup(sc, result.uncertainty);
  for (double m : mu) result.rows.push_back(StudyOneMu(sc, setup, m, table5));
  return result;
}

}  // namespace mjls::hri
