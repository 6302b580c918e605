#pragma once

#include <algorithm>
#include <random>

#include <Eigen/Core>

#include "cimpc/idto/penta_diagonal_matrix.hpp"

namespace cimpc::test {

/// |x - reference| / max(1, |reference|) (Frobenius norm).
template <typename A, typename B>
double relative_error(const Eigen::MatrixBase<A>& x, const Eigen::MatrixBase<B>& reference) {
  return (x - reference).norm() / std::max(1.0, reference.norm());
}

/// Random n x n block matrix with fixed seed, entries uniform in [-1, 1].
inline Eigen::MatrixXd random_matrix(std::mt19937& rng, int rows, int cols) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) M(i, j) = uniform(rng);
  }
  return M;
}

inline Eigen::VectorXd random_vector(std::mt19937& rng, int size) {
  return random_matrix(rng, size, 1);
}

/// Random SPD block-pentadiagonal matrix with the structure of a Gauss-Newton Hessian
/// (docs/method/idto.md#block-pentadiagonal-structure): H = sum_t J_t^T J_t + shift I, where
/// the residual block t depends on the unknown blocks t-1, t, t+1, so that H couples blocks at
/// distance <= 2.
template <int BlockSize = Eigen::Dynamic>
void fill_random_spd(std::mt19937& rng, idto::PentaDiagonalMatrixTpl<double, BlockSize>& H,
                     double shift = 1e-3) {
  const int n = H.num_block_rows();
  const int bs = H.block_size();
  H.set_zero();
  for (int t = 0; t < n; ++t) {
    // residual r_t = Jm x_{t-1} + Jt x_t + Jp x_{t+1}, with bs + 1 rows
    const int first = std::max(0, t - 1);
    const int last = std::min(n - 1, t + 1);
    Eigen::MatrixXd J[3];
    for (int k = first; k <= last; ++k) J[k - t + 1] = random_matrix(rng, bs + 1, bs);
    for (int a = first; a <= last; ++a) {
      for (int b = first; b <= a; ++b) {
        const Eigen::MatrixXd block = J[a - t + 1].transpose() * J[b - t + 1];
        if (a == b) H.C(a) += block;
        if (a == b + 1) H.B(a) += block;
        if (a == b + 2) H.A(a) += block;
      }
    }
  }
  H.add_to_diagonal(shift);
}

}  // namespace cimpc::test
