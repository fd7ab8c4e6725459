// The Jacobian of identification's output-error cost (Ceres Jets through the
// RK4 simulation, identification/src/output_error.cc) against central
// differences of the same simulation run on perturbed parameters
// (SimulateSegment, double precision): the Jet plumbing — which derivative
// slot each parameter takes, the chain rule of the log parameters, the rows of
// each segment — is checked as Ceres and Drake check their cost functions.

#include "output_error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "diagnostics.h"
#include "identification_fixtures.h"
#include "mjls/identification/identify.h"
#include "mjls/identification/log.h"
#include "segment_data.h"

namespace mjls::identification::internal {
namespace {

Eigen::MatrixXd Dense(const SparseJacobian& J) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(J.num_rows, J.num_cols);
  for (int r = 0; r < J.num_rows; ++r)
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) D(r, J.cols[k]) = J.values[k];
  return D;
}

TEST(OutputErrorJacobian, AgreesWithCentralDifferencesOfTheSimulation) {
  SyntheticLogOptions o = Segments();
  o.duration = 8.0;
  o.seed = 3;
  o.force_noise = 0.5;
  const ExperimentLog log = SimulateLog(kRobot, kHuman, AlwaysSwitch(2), o);
  IdentificationOptions options;
  options.max_iterations = 1;  // one step from a start away from the optimum: a generic point
  std::vector<Segment> segments;
  for (const Segment& s : SplitSegments(log, 0, options.gap_factor))
    if (s.mode == 1 && s.size() >= 100 && segments.size() < 2) segments.push_back(s);
  ASSERT_EQ(segments.size(), 2u);
  std::vector<SegmentData> data;
  std::vector<std::array<double, 2>> x0;
  for (const Segment& s : segments) {
    data.push_back(PrepareSegment(log, s, kRobot, options));
    x0.push_back({data.back().phi[0], 0.0});
  }
  const std::array<double, kNumParams> start = {std::log(1.3 * kHuman[0].J_h), std::log(0.7 * kHuman[0].C_h),
                                                std::log(1.2 * kHuman[0].K_h)};
  OutputErrorProblem problem(data, kRobot, options, start, x0);
  (void)problem.Solve(Weights{}, /*robust=*/false);
  const std::array<double, kNumParams> theta = problem.theta();
  x0 = problem.x0();
  std::vector<double> residuals;
  SparseJacobian sparse;
  ASSERT_TRUE(problem.Evaluate(&residuals, &sparse));
  const Eigen::MatrixXd J = Dense(sparse);
  ASSERT_EQ(J.cols(), kNumParams + 2 * static_cast<int>(segments.size()));

  // Residuals of all segments (rows segment by segment): φ_sim − φ_meas, unweighted.
  const auto simulate = [&](const std::array<double, kNumParams>& th, const std::vector<std::array<double, 2>>& s0) {
    const hri::HumanParameters human{std::exp(th[0]), std::exp(th[1]), std::exp(th[2])};
    std::vector<double> r;
    for (std::size_t s = 0; s < segments.size(); ++s) {
      std::vector<double> phi, omega;
      SimulateSegment(log, segments[s], kRobot, human, s0[s][0], s0[s][1], options, &phi, &omega);
      for (std::size_t k = 0; k < phi.size(); ++k) r.push_back(phi[k] - data[s].phi[k]);
    }
    return Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size())).eval();
  };
  const Eigen::VectorXd r0 = simulate(theta, x0);
  ASSERT_EQ(r0.size(), J.rows());
  EXPECT_LT((r0 - Eigen::Map<const Eigen::VectorXd>(residuals.data(), r0.size())).cwiseAbs().maxCoeff(), 1e-12);

  for (int c = 0; c < J.cols(); ++c) {
    const double h = c < kNumParams ? 1e-6 : 1e-7;
    std::array<double, kNumParams> up = theta, down = theta;
    std::vector<std::array<double, 2>> x_up = x0, x_down = x0;
    if (c < kNumParams) {
      up[c] += h;
      down[c] -= h;
    } else {
      const int s = (c - kNumParams) / 2, j = (c - kNumParams) % 2;
      x_up[s][j] += h;
      x_down[s][j] -= h;
    }
    const Eigen::VectorXd fd = (simulate(up, x_up) - simulate(down, x_down)) / (2 * h);
    const double scale = std::max(J.col(c).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((fd - J.col(c)).cwiseAbs().maxCoeff(), 1e-6 * scale) << "column " << c;
    EXPECT_GT(J.col(c).cwiseAbs().maxCoeff(), 0.0) << "column " << c;
  }
}

}  // namespace
}  // namespace mjls::identification::internal
