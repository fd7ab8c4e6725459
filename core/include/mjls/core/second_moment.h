#pragma once

// The second-moment operator 𝒯 restricted to symmetric tuples: the kernel of
// core::MeanSquareRadius, public so that batched studies (hri's robustness
// study) can build it in fixed-size storage without allocating.

#include <vector>

#include <Eigen/Dense>

namespace mjls::core {

/// Fills *T (s·d square, d = n(n+1)/2) with 𝒯 on the basis E_ab = e_a e_bᵀ +
/// e_b e_aᵀ (a < b), e_a e_aᵀ: column (i, ab) holds the coordinates Y(r, c),
/// r ≤ c, of A_i E_ab A_iᵀ, i.e. Y(r, c) = A(r,a)A(c,b) + A(r,b)A(c,a) (a < b),
/// A(r,a)A(c,a) (a = b); block (j, i) is p_ij times that, so
/// (𝒯X)_j = Σ_i p_ij A_i X_i A_iᵀ. `MatT` may be fixed-size (no allocation).
template <typename MatA, typename MatT>
void SymmetricSecondMomentOperator(const Eigen::MatrixXd& transition, const std::vector<MatA>& A,
                                   MatT* T) {
  const Eigen::Index s = static_cast<Eigen::Index>(A.size());
  const Eigen::Index n = A[0].rows();
  const Eigen::Index d = n * (n + 1) / 2;
  T->resize(s * d, s * d);
  for (Eigen::Index i = 0; i < s; ++i) {
    const MatA& M = A[i];
    Eigen::Index column = 0;
    for (Eigen::Index a = 0; a < n; ++a) {
      for (Eigen::Index b = a; b < n; ++b, ++column) {
        Eigen::Index k = 0;
        for (Eigen::Index r = 0; r < n; ++r) {
          for (Eigen::Index c = r; c < n; ++c, ++k) {
            const double y = a == b ? M(r, a) * M(c, a) : M(r, a) * M(c, b) + M(r, b) * M(c, a);
            for (Eigen::Index j = 0; j < s; ++j) (*T)(j * d + k, i * d + column) = transition(i, j) * y;
          }
        }
      }
    }
  }
}

}  // namespace mjls::core
