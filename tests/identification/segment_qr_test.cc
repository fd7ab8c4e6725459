// The segment-wise QR behind identify's covariance (identification/src/segment_qr.h):
// the θ block of (J̃ᵀJ̃)⁻¹ against a dense QR of the whole Jacobian, and the rank test.

#include "segment_qr.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "test_utils.h"

namespace mjls::identification::internal {
namespace {

constexpr double kInverseTol = 1e-12;  // relative, of the largest entry

// A block-angular Jacobian: segment s has n_s rows (2 n_s with ω), columns θ
// (3, all rows) and its own (φ₀, ω₀); dense and in SparseJacobian form.
struct Problem {
  std::vector<SegmentData> data;
  Eigen::MatrixXd dense;
  SparseJacobian sparse;
};

int RowsOf(const SegmentData& d) { return static_cast<int>(d.t.size()) * (d.has_omega ? 2 : 1); }

Problem RandomProblem(const std::vector<int>& samples, const std::vector<bool>& omega, unsigned seed) {
  Problem p;
  int rows = 0;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    SegmentData d;
    d.t.assign(samples[s], 0.0);
    d.has_omega = omega[s];
    rows += RowsOf(d);
    p.data.push_back(d);
  }
  const int cols = kNumParams + 2 * static_cast<int>(samples.size());
  p.dense = Eigen::MatrixXd::Zero(rows, cols);
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  int row = 0;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    for (int k = 0; k < RowsOf(p.data[s]); ++k, ++row) {
      for (int j = 0; j < kNumParams; ++j) p.dense(row, j) = normal(rng);
      // Initial-state columns decay along the segment, as a free response does.
      for (int j = 0; j < 2; ++j) p.dense(row, kNumParams + 2 * s + j) = normal(rng) * std::exp(-k / 50.0);
    }
  }
  return p;
}

// The CRS form of the block pattern (every entry of the segment's five columns stored).
SparseJacobian ToSparse(const std::vector<SegmentData>& data, const Eigen::MatrixXd& dense) {
  SparseJacobian j;
  j.num_rows = static_cast<int>(dense.rows());
  j.num_cols = static_cast<int>(dense.cols());
  j.rows.push_back(0);
  int row = 0;
  for (std::size_t s = 0; s < data.size(); ++s) {
    for (int k = 0; k < RowsOf(data[s]); ++k, ++row) {
      for (int c : {0, 1, 2, kNumParams + 2 * static_cast<int>(s), kNumParams + 2 * static_cast<int>(s) + 1}) {
        j.cols.push_back(c);
        j.values.push_back(dense(row, c));
      }
      j.rows.push_back(static_cast<int>(j.cols.size()));
    }
  }
  return j;
}

bool FullRank(const Problem& p, Eigen::Matrix3d* block = nullptr) {
  Eigen::Matrix3d unused;
  return ThetaInverseNormal(p.data, ToSparse(p.data, p.dense), true, block != nullptr ? block : &unused);
}

// SuiteSparseQR's default tolerance for the problem: 20 (m + n) ε max column norm.
double SpqrTolerance(const Problem& p) {
  return 20.0 * static_cast<double>(p.dense.rows() + p.dense.cols()) *
         std::numeric_limits<double>::epsilon() * p.dense.colwise().norm().maxCoeff();
}

TEST(SegmentQr, ThetaBlockEqualsTheDenseInverseOfTheNormalMatrix) {
  // Segments of 7 to 1300 samples (more rows than are folded at once), with and without ω.
  const Problem p = RandomProblem({7, 40, 1300, 25}, {false, true, false, true}, 11);
  Eigen::Matrix3d block;
  ASSERT_TRUE(FullRank(p, &block));
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(p.dense);
  const int n = static_cast<int>(p.dense.cols());
  const Eigen::MatrixXd R = qr.matrixQR().topRows(n).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd R_inv = R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd dense_inverse = R_inv * R_inv.transpose();
  EXPECT_TRUE(test::CompareMatrices(block, dense_inverse.topLeftCorner<3, 3>(), kInverseTol, test::Tolerance::kRelative));
  // Residual: with the initial states eliminated (their Schur complement), B_θθ·block = I.
  const Eigen::MatrixXd B = p.dense.transpose() * p.dense;
  const Eigen::MatrixXd schur = B.topLeftCorner<3, 3>() - B.topRightCorner(3, n - 3) *
                                    B.bottomRightCorner(n - 3, n - 3).inverse() * B.bottomLeftCorner(n - 3, 3);
  EXPECT_TRUE(test::CompareMatrices(schur * block, Eigen::Matrix3d::Identity(), 1e-10));
  // J̃ → 1e-100 J̃ scales the inverse by 1e200 (no underflow on the way).
  Problem small = p;
  small.dense *= 1e-100;
  Eigen::Matrix3d small_block;
  ASSERT_TRUE(FullRank(small, &small_block));
  EXPECT_TRUE(test::CompareMatrices(small_block, 1e200 * block, kInverseTol, test::Tolerance::kRelative));
}

TEST(SegmentQr, RankDeficientWhenAParameterHasNoEffect) {
  Problem p = RandomProblem({30, 60}, {false, true}, 3);
  ASSERT_TRUE(FullRank(p));
  p.dense.col(1).setZero();  // C_h moves nothing
  EXPECT_FALSE(FullRank(p));
}

TEST(SegmentQr, RankDeficientWhenTwoInitialStatesActAlike) {
  Problem p = RandomProblem({30, 60, 20}, {false, true, false}, 4);
  p.dense.col(kNumParams + 2 * 1 + 1) = -2.0 * p.dense.col(kNumParams + 2 * 1);  // segment 1: ω₀ ∝ φ₀
  EXPECT_FALSE(FullRank(p));
}

TEST(SegmentQr, RankDeficientWhenAParameterActsLikeAnInitialState) {
  // K_h acts in segment 0 only, exactly as that segment's φ₀ does: the initial
  // states come first in the factorization, so the dependence shows on θ.
  Problem p = RandomProblem({30, 60}, {false, false}, 5);
  p.dense.col(2).setZero();
  p.dense.col(2).head(30) = 0.5 * p.dense.col(kNumParams).head(30);
  EXPECT_FALSE(FullRank(p));
}

TEST(SegmentQr, RankTestDoesNotDependOnTheColumnOrder) {
  // Segment 0: φ₀ = ε (u + η z), u its ω₀ column, z ⟂ u a unit vector, ε = 1e-3.
  // φ₀ is within ε‖u‖η = 0.1 tol of ω₀'s span, while ω₀ is 100 tol away from
  // φ₀'s: a dead-column test that takes φ₀ first passes, one that takes ω₀
  // first (as a fill-reducing order may) does not. Deficient either way.
  for (bool swap : {false, true}) {
    Problem p = RandomProblem({200, 300}, {false, true}, 7);
    const Eigen::VectorXd u = p.dense.col(kNumParams + 1).head(200);
    Eigen::VectorXd z = Eigen::VectorXd::LinSpaced(200, -1.0, 1.0);
    z -= z.dot(u) / u.squaredNorm() * u;
    z.normalize();
    const double eta = 100.0 * SpqrTolerance(p) / u.norm();
    p.dense.col(kNumParams).head(200) = 1e-3 * (u + eta * u.norm() * z);
    if (swap) p.dense.col(kNumParams).swap(p.dense.col(kNumParams + 1));
    EXPECT_FALSE(FullRank(p)) << (swap ? "ω₀ first" : "φ₀ first");
  }
}

TEST(SegmentQr, RankTestIsAtSuiteSparseQrsToleranceWhateverTheScale) {
  // K_h's column = J_h's + δ z (z a unit vector): its distance from the span of
  // the others is ≈ δ, so deficient below tol and full rank well above it, at
  // any scale of J̃.
  for (double scale : {1.0, 1e-150, 1e150}) {
    for (double factor : {0.5, 1e3}) {
      Problem p = RandomProblem({200, 300}, {false, true}, 6);
      Eigen::VectorXd z = Eigen::VectorXd::Zero(p.dense.rows());
      z.tail(100).setOnes();
      z /= z.norm();
      const double delta = factor * SpqrTolerance(p);
      p.dense.col(2) = p.dense.col(0) + delta * z;
      p.dense *= scale;
      EXPECT_EQ(FullRank(p), factor > 1.0) << "scale " << scale << ", δ = " << factor << " tol";
    }
  }
}

}  // namespace
}  // namespace mjls::identification::internal
