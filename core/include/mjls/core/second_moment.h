#pragma once

// The second-moment operator 𝒯 restricted to symmetric tuples: the kernel of
// core::MeanSquareRadius and of the batched stability kernel
// (batch_stability.h), public so that batched studies can build it in
// fixed-size storage without allocating.

#include <vector>

#include <Eigen/Dense>

namespace mjls::core {

/// Fills *K (d square, d = n(n+1)/2) with X ↦ A X Aᵀ on symmetric n×n X, in
/// the basis E_ab = e_a e_bᵀ + e_b e_aᵀ (a < b), e_a e_aᵀ (a = b), ordered
/// a = 0..n−1, b = a..n−1; coordinates are Y(r, c), r ≤ c, in the same order.
/// Column ab holds Y(r, c) = A(r,a)A(c,b) + A(r,b)A(c,a) (a < b), A(r,a)A(c,a)
/// (a = b). r_σ(K) = r_σ(A)². `MatK` may be fixed-size (no allocation).
template <typename MatA, typename MatK>
void SymmetricKronecker(const MatA& A, MatK* K) {
  const Eigen::Index n = A.rows();
  const Eigen::Index d = n * (n + 1) / 2;
  K->resize(d, d);
  Eigen::Index column = 0;
  for (Eigen::Index a = 0; a < n; ++a) {
    for (Eigen::Index b = a; b < n; ++b, ++column) {
      Eigen::Index k = 0;
      for (Eigen::Index r = 0; r < n; ++r)
        for (Eigen::Index c = r; c < n; ++c, ++k)
          (*K)(k, column) = a == b ? A(r, a) * A(c, a) : A(r, a) * A(c, b) + A(r, b) * A(c, a);
    }
  }
}

/// Fills *T (s·d square) from the per-mode blocks K_i of SymmetricKronecker:
/// block (j, i) is p_ij K_i, so (𝒯X)_j = Σ_i p_ij A_i X_i A_iᵀ.
template <typename MatK, typename MatT>
void AssembleSecondMomentOperator(const Eigen::MatrixXd& transition, const MatK* K, MatT* T) {
  const Eigen::Index s = transition.rows();
  const Eigen::Index d = K[0].rows();
  T->resize(s * d, s * d);
  for (Eigen::Index i = 0; i < s; ++i)
    for (Eigen::Index j = 0; j < s; ++j) T->block(j * d, i * d, d, d) = transition(i, j) * K[i];
}

/// Fills *T (s·d square, d = n(n+1)/2) with 𝒯 on symmetric tuples (the basis
/// of SymmetricKronecker in each mode).
template <typename MatA, typename MatT>
void SymmetricSecondMomentOperator(const Eigen::MatrixXd& transition, const std::vector<MatA>& A,
                                   MatT* T) {
  std::vector<Eigen::MatrixXd> K(A.size());
  for (std::size_t i = 0; i < A.size(); ++i) SymmetricKronecker(A[i], &K[i]);
  AssembleSecondMomentOperator(transition, K.data(), T);
}

}  // namespace mjls::core
