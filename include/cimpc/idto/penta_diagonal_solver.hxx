#pragma once

#include "cimpc/idto/penta_diagonal_solver.hpp"

#include <cmath>
#include <limits>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/exceptions.hpp"

namespace cimpc::idto {

namespace internal {

/// Unblocked in-place Cholesky G = L L^T of the lower triangle of a small dense block
/// (Eigen's left-looking llt_inplace::unblocked, plus pivot checks;
/// docs/method/idto.md#banded-cholesky).
template <typename Derived>
FactorizationFailure cholesky_lower_in_place(Eigen::MatrixBase<Derived>& G) {
  using Scalar = typename Derived::Scalar;
  const Eigen::Index n = G.rows();
  const Scalar tolerance = Scalar(n) * std::numeric_limits<Scalar>::epsilon();
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index rest = n - j - 1;
    // pivot d_j = G_jj - |L_j,0:j|^2
    const Scalar g_jj = G(j, j);
    const Scalar d = g_jj - G.row(j).head(j).squaredNorm();
    if (!Eigen::numext::isfinite(d)) return FactorizationFailure::kNonFinite;
    if (!(d > tolerance * std::abs(g_jj))) return FactorizationFailure::kNonPositivePivot;
    const Scalar l_jj = std::sqrt(d);
    G(j, j) = l_jj;
    // column below the pivot: L_j+1:n,j = (G_j+1:n,j - L_j+1:n,0:j L_j,0:j^T) / l_jj
    if (rest > 0) {
      if (j > 0) {
        G.col(j).tail(rest).noalias() -=
            G.bottomLeftCorner(rest, j) * G.row(j).head(j).transpose();
      }
      G.col(j).tail(rest) /= l_jj;
    }
  }
  return FactorizationFailure::kNone;
}

}  // namespace internal

template <typename Scalar, int BlockSize>
PentaDiagonalSolverTpl<Scalar, BlockSize>::PentaDiagonalSolverTpl(int num_block_rows,
                                                                  int block_size, int num_negative)
    : num_block_rows_(num_block_rows), block_size_(block_size), num_negative_(num_negative) {
  CIMPC_CHECK_AS(ConfigError, num_block_rows >= 1,
              "PentaDiagonalSolver: num_block_rows must be >= 1, got " << num_block_rows);
  CIMPC_CHECK_AS(ConfigError, block_size >= 1, "PentaDiagonalSolver: block_size must be >= 1, got " << block_size);
  if constexpr (BlockSize != Eigen::Dynamic) {
    CIMPC_CHECK_SIZE(block_size, BlockSize, "PentaDiagonalSolver block_size");
  }
  CIMPC_CHECK_AS(ConfigError, num_negative >= 0 && num_negative <= block_size,
              "PentaDiagonalSolver: num_negative must be in [0, " << block_size << "], got "
                                                                 << num_negative);
  const BlockMatrix zero = BlockMatrix::Zero(block_size, block_size);
  L_diag_.assign(num_block_rows, zero);
  V_sub1_.assign(num_block_rows, zero);
  V_sub2_.assign(num_block_rows, zero);
}

template <typename Scalar, int BlockSize>
Eigen::ComputationInfo PentaDiagonalSolverTpl<Scalar, BlockSize>::compute(const Matrix& H,
                                                                          Scalar mu) {
  CIMPC_CHECK_AS(ConfigError, mu >= Scalar(0) && Eigen::numext::isfinite(mu),
              "PentaDiagonalSolver::compute: damping must be finite and >= 0, got " << mu);
  num_attempts_ = 1;
  return factorize(H, mu);
}

template <typename Scalar, int BlockSize>
Eigen::ComputationInfo PentaDiagonalSolverTpl<Scalar, BlockSize>::compute_with_damping(
    const Matrix& H, const Damping& damping) {
  CIMPC_CHECK_AS(ConfigError, damping.initial_relative > Scalar(0) && damping.growth > Scalar(1) &&
                  damping.max_attempts >= 0,
              "FactorizationDamping: need initial_relative > 0, growth > 1, max_attempts >= 0");
  num_attempts_ = 1;
  if (factorize(H, Scalar(0)) == Eigen::Success) return info_;
  if (failure_ == FactorizationFailure::kNonFinite) return info_;

  // scale of the damping: largest diagonal magnitude of the positive-signature entries
  const int num_positive = block_size_ - num_negative_;
  Scalar scale(0);
  for (int i = 0; i < num_block_rows_; ++i) {
    if (num_positive > 0) {
      scale = std::max(scale, H.C(i).diagonal().head(num_positive).cwiseAbs().maxCoeff());
    }
  }
  if (!(scale > Scalar(0))) scale = Scalar(1);

  // Levenberg-Marquardt retries: mu_k = initial_relative * scale * growth^k
  Scalar mu = damping.initial_relative * scale;
  for (int attempt = 0; attempt < damping.max_attempts; ++attempt, mu *= damping.growth) {
    ++num_attempts_;
    if (factorize(H, mu) == Eigen::Success) return info_;
    if (failure_ == FactorizationFailure::kNonFinite) return info_;
  }
  return info_;
}

template <typename Scalar, int BlockSize>
Eigen::ComputationInfo PentaDiagonalSolverTpl<Scalar, BlockSize>::factorize(const Matrix& H,
                                                                            Scalar mu) {
  CIMPC_CHECK_SIZE(H.num_block_rows(), num_block_rows_, "H num_block_rows");
  CIMPC_CHECK_SIZE(H.block_size(), block_size_, "H block_size");
  const int num_positive = block_size_ - num_negative_;
  mu_ = mu;
  info_ = Eigen::NumericalIssue;
  for (int i = 0; i < num_block_rows_; ++i) {
    BlockMatrix& G = L_diag_[i];
    G = H.C(i);
    if (mu != Scalar(0)) G.diagonal().head(num_positive).array() += mu;
    // V_{i,i-2} = A_i L_{i-2,i-2}^{-T};  G -= V_{i,i-2} S V_{i,i-2}^T
    if (i >= 2) {
      V_sub2_[i] = H.A(i);
      L_diag_[i - 2].template triangularView<Eigen::Lower>().transpose().template solveInPlace<
          Eigen::OnTheRight>(V_sub2_[i]);
      subtract_signed_gram(G, V_sub2_[i]);
    }
    // V_{i,i-1} = (B_i - V_{i,i-2} S V_{i-1,i-2}^T) L_{i-1,i-1}^{-T};  G -= V_{i,i-1} S V_{i,i-1}^T
    if (i >= 1) {
      V_sub1_[i] = H.B(i);
      if (i >= 2) subtract_signed_product(V_sub1_[i], V_sub2_[i], V_sub1_[i - 1]);
      L_diag_[i - 1].template triangularView<Eigen::Lower>().transpose().template solveInPlace<
          Eigen::OnTheRight>(V_sub1_[i]);
      subtract_signed_gram(G, V_sub1_[i]);
    }
    // G = L_ii S_i L_ii^T
    failure_ = factorize_diagonal_block(G);
    if (failure_ != FactorizationFailure::kNone) {
      failed_block_ = i;
      return info_;
    }
  }
  failed_block_ = -1;
  info_ = Eigen::Success;
  return info_;
}

template <typename Scalar, int BlockSize>
FactorizationFailure PentaDiagonalSolverTpl<Scalar, BlockSize>::factorize_diagonal_block(
    BlockMatrix& G) const {
  const int np = block_size_ - num_negative_;
  const int nn = num_negative_;
  if (nn == 0) return internal::cholesky_lower_in_place(G);
  // signed Cholesky [L11 0; L21 L22] diag(I, -I) [..]^T: L11 L11^T = G11,
  // L21 = G21 L11^{-T}, L22 L22^T = L21 L21^T - G22
  auto G11 = G.topLeftCorner(np, np);
  auto L21 = G.bottomLeftCorner(nn, np);
  auto G22 = G.bottomRightCorner(nn, nn);
  if (np > 0) {
    const FactorizationFailure failure = internal::cholesky_lower_in_place(G11);
    if (failure != FactorizationFailure::kNone) return failure;
    G11.template triangularView<Eigen::Lower>().transpose().template solveInPlace<
        Eigen::OnTheRight>(L21);
    G22 = -G22;
    G22.noalias() += L21 * L21.transpose();
  } else {
    G22 = -G22;
  }
  return internal::cholesky_lower_in_place(G22);
}

template <typename Scalar, int BlockSize>
void PentaDiagonalSolverTpl<Scalar, BlockSize>::subtract_signed_gram(BlockMatrix& G,
                                                                     const BlockMatrix& X) const {
  // lower triangle of G -= X S X^T (symmetric rank-k updates: half the flops of the full
  // product; the factorization reads only the lower triangle of the diagonal blocks)
  auto G_lower = G.template selfadjointView<Eigen::Lower>();
  if (num_negative_ == 0) {
    G_lower.rankUpdate(X, Scalar(-1));
    return;
  }
  const int np = block_size_ - num_negative_;
  const int nn = num_negative_;
  if (np > 0) G_lower.rankUpdate(X.leftCols(np), Scalar(-1));
  G_lower.rankUpdate(X.rightCols(nn), Scalar(1));
}

template <typename Scalar, int BlockSize>
void PentaDiagonalSolverTpl<Scalar, BlockSize>::subtract_signed_product(BlockMatrix& G,
                                                                        const BlockMatrix& X,
                                                                        const BlockMatrix& Y) const {
  // G -= X S Y^T = X_+ Y_+^T - X_- Y_-^T, split by signature columns
  if (num_negative_ == 0) {
    G.noalias() -= X * Y.transpose();
    return;
  }
  const int np = block_size_ - num_negative_;
  const int nn = num_negative_;
  if (np > 0) G.noalias() -= X.leftCols(np) * Y.leftCols(np).transpose();
  G.noalias() += X.rightCols(nn) * Y.rightCols(nn).transpose();
}

template <typename Scalar, int BlockSize>
template <typename Derived>
void PentaDiagonalSolverTpl<Scalar, BlockSize>::solve_in_place(
    Eigen::MatrixBase<Derived>& X) const {
  CIMPC_CHECK_SIZE(X.rows(), rows(), "right-hand side rows");
  if (info_ != Eigen::Success) {
    throw NumericalError(
        "PentaDiagonalSolver::solve: no successful factorization (call compute first and check "
        "info())");
  }
  const int n = num_block_rows_;
  const int bs = block_size_;
  const int np = bs - num_negative_;
  const int nn = num_negative_;
  // forward: L y = b, block by block; row i keeps u_i = S_i y_i
  for (int i = 0; i < n; ++i) {
    auto X_i = X.middleRows(i * bs, bs);
    if (i >= 1) X_i.noalias() -= V_sub1_[i] * X.middleRows((i - 1) * bs, bs);
    if (i >= 2) X_i.noalias() -= V_sub2_[i] * X.middleRows((i - 2) * bs, bs);
    L_diag_[i].template triangularView<Eigen::Lower>().solveInPlace(X_i);
    if (nn > 0) X_i.bottomRows(nn) = -X_i.bottomRows(nn);
  }
  // backward: L^T x = u, with L_{k,i}^T = S V_{k,i}^T
  for (int i = n - 1; i >= 0; --i) {
    auto X_i = X.middleRows(i * bs, bs);
    for (int k = i + 1; k <= std::min(i + 2, n - 1); ++k) {
      const BlockMatrix& V = (k == i + 1) ? V_sub1_[k] : V_sub2_[k];
      const auto X_k = X.middleRows(k * bs, bs);
      if (nn == 0) {
        X_i.noalias() -= V.transpose() * X_k;
      } else {
        if (np > 0) X_i.topRows(np).noalias() -= V.leftCols(np).transpose() * X_k;
        X_i.bottomRows(nn).noalias() += V.rightCols(nn).transpose() * X_k;
      }
    }
    L_diag_[i].template triangularView<Eigen::Lower>().transpose().solveInPlace(X_i);
  }
}

template <typename Scalar, int BlockSize>
void PentaDiagonalSolverTpl<Scalar, BlockSize>::solve(const Eigen::Ref<const VectorX<Scalar>>& b,
                                                      Eigen::Ref<VectorX<Scalar>> x) const {
  CIMPC_CHECK_SIZE(b.size(), rows(), "b");
  CIMPC_CHECK_SIZE(x.size(), rows(), "x");
  x = b;
  solve_in_place(x);
}

template <typename Scalar, int BlockSize>
VectorX<Scalar> PentaDiagonalSolverTpl<Scalar, BlockSize>::solve(
    const Eigen::Ref<const VectorX<Scalar>>& b) const {
  CIMPC_CHECK_SIZE(b.size(), rows(), "b");
  VectorX<Scalar> x = b;
  solve_in_place(x);
  return x;
}

}  // namespace cimpc::idto
