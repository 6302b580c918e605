#pragma once

#include <vector>

#include <Eigen/Core>

#include "cimpc/core/types.hpp"
#include "cimpc/idto/penta_diagonal_matrix.hpp"

namespace cimpc::idto {

/// Why the last factorization failed.
enum class FactorizationFailure {
  kNone,              ///< success
  kNonPositivePivot,  ///< a pivot was <= its round-off level: H (+ mu I) is not positive definite
  kNonFinite,         ///< a pivot was NaN or infinite: H holds non-finite entries
};

/// Levenberg-Marquardt fallback of PentaDiagonalSolverTpl::compute_with_damping:
/// after a failure, retry with mu_k = initial_relative * scale * growth^k, k = 0, 1, ...,
/// where scale = max_i |H_ii| (1 if that is zero).
template <typename Scalar>
struct FactorizationDampingTpl {
  Scalar initial_relative = Scalar(1e-10);  ///< first damping relative to the largest diagonal
  Scalar growth = Scalar(10);               ///< factor between attempts, > 1
  int max_attempts = 20;                    ///< damped attempts after the undamped one, >= 0
};
using FactorizationDamping = FactorizationDampingTpl<double>;

/// Banded block Cholesky factorization of a symmetric block-pentadiagonal matrix
/// (docs/method/idto.md#banded-cholesky; replaces the block LU of the original IDTO code):
///
///   H + mu I_+ = L S L^T,
///
/// L block lower triangular with lower bandwidth two blocks (L_{i,i}, L_{i,i-1}, L_{i,i-2}) and
/// lower-triangular diagonal blocks; S = blockdiag(S_i), S_i = diag(I_{bs - m}, -I_m) with m =
/// num_negative. For m = 0 (the default) this is the Cholesky factorization H = L L^T of an SPD
/// matrix. For m > 0 it is the signed ("quasi-definite") factorization used for the
/// time-interleaved KKT system (docs/method/idto.md#banded-kkt-factorization), in which the
/// last m entries of each block are multipliers and the Schur complement on them is negative
/// definite.
///
/// Recurrences for block row i, with V_{i,k} = L_{i,k} S stored for k < i:
///   V_{i,i-2} = A_i L_{i-2,i-2}^{-T}
///   V_{i,i-1} = (B_i - V_{i,i-2} S V_{i-1,i-2}^T) L_{i-1,i-1}^{-T}
///   L_{i,i} S_i L_{i,i}^T = C_i + mu I_+ - V_{i,i-2} S V_{i,i-2}^T - V_{i,i-1} S V_{i,i-1}^T
/// (the last two as symmetric rank-k updates of the lower triangle only).
/// Cost: about 6 bs^3 flops per block row for the factorization and 10 bs^2 per block row and
/// right-hand side for a solve; storage 3 n bs^2. All storage is allocated by the constructor;
/// compute() and solve_in_place() do not allocate.
///
/// Failure detection: a pivot d = G_jj - sum_k L_jk^2 that is not finite, or not larger than
/// n_b * eps * |G_jj| (cancellation down to round-off), stops the factorization with
/// info() = Eigen::NumericalIssue; nothing is returned quietly.
template <typename Scalar, int BlockSize = Eigen::Dynamic>
class PentaDiagonalSolverTpl {
 public:
  using Matrix = PentaDiagonalMatrixTpl<Scalar, BlockSize>;
  using BlockMatrix = typename Matrix::BlockMatrix;
  using Damping = FactorizationDampingTpl<Scalar>;

  /// @param num_block_rows n >= 1
  /// @param block_size     bs >= 1 (must equal BlockSize when fixed)
  /// @param num_negative   m in [0, bs]: trailing entries of each block with negative signature
  PentaDiagonalSolverTpl(int num_block_rows, int block_size, int num_negative = 0);

  /// Factorizes H + mu I_+ (mu added to the diagonal entries of positive signature).
  /// @param H  n x n blocks of size bs; only the lower triangle of each C_i is read
  /// @param mu damping >= 0
  /// @return info(): Eigen::Success or Eigen::NumericalIssue
  Eigen::ComputationInfo compute(const Matrix& H, Scalar mu = Scalar(0));

  /// Factorizes H; on a non-positive pivot retries with growing damping (Levenberg-Marquardt
  /// fallback) until it succeeds or the attempts run out. A non-finite pivot stops
  /// at once (damping cannot repair NaN). damping() reports the mu of the result.
  Eigen::ComputationInfo compute_with_damping(const Matrix& H, const Damping& damping = {});

  /// Overwrites X (rows n bs, any number of columns) with (H + mu I_+)^{-1} X. Does not allocate.
  /// Throws cimpc::NumericalError if the last factorization did not succeed.
  template <typename Derived>
  void solve_in_place(Eigen::MatrixBase<Derived>& X) const;

  /// x = (H + mu I_+)^{-1} b; b and x of size n bs. Does not allocate.
  void solve(const Eigen::Ref<const VectorX<Scalar>>& b, Eigen::Ref<VectorX<Scalar>> x) const;

  /// Returns (H + mu I_+)^{-1} b (allocates the result).
  VectorX<Scalar> solve(const Eigen::Ref<const VectorX<Scalar>>& b) const;

  Eigen::ComputationInfo info() const { return info_; }
  FactorizationFailure failure() const { return failure_; }
  /// Block row at which the last failed factorization stopped, -1 on success.
  int failed_block() const { return failed_block_; }
  /// Damping mu of the current factorization (0 if none was needed).
  Scalar damping() const { return mu_; }
  /// Factorizations tried by the last compute call (1 when the undamped one succeeded).
  int num_attempts() const { return num_attempts_; }

  int num_block_rows() const { return num_block_rows_; }
  int block_size() const { return block_size_; }
  int num_negative() const { return num_negative_; }
  int rows() const { return num_block_rows_ * block_size_; }

  /// Factor blocks L_{i,i} (lower triangle) and V_{i,i-1} = L_{i,i-1} S, V_{i,i-2} = L_{i,i-2} S.
  const BlockMatrix& L_diagonal(int i) const { return L_diag_[i]; }
  const BlockMatrix& V_sub1(int i) const { return V_sub1_[i]; }
  const BlockMatrix& V_sub2(int i) const { return V_sub2_[i]; }

 private:
  Eigen::ComputationInfo factorize(const Matrix& H, Scalar mu);
  FactorizationFailure factorize_diagonal_block(BlockMatrix& G) const;
  void subtract_signed_gram(BlockMatrix& G, const BlockMatrix& X) const;
  void subtract_signed_product(BlockMatrix& G, const BlockMatrix& X, const BlockMatrix& Y) const;

  int num_block_rows_;
  int block_size_;
  int num_negative_;
  std::vector<BlockMatrix> L_diag_;
  std::vector<BlockMatrix> V_sub1_;
  std::vector<BlockMatrix> V_sub2_;
  Eigen::ComputationInfo info_ = Eigen::InvalidInput;
  FactorizationFailure failure_ = FactorizationFailure::kNone;
  int failed_block_ = -1;
  Scalar mu_ = Scalar(0);
  int num_attempts_ = 0;
};

using PentaDiagonalSolver = PentaDiagonalSolverTpl<double>;

}  // namespace cimpc::idto

#include "cimpc/idto/penta_diagonal_solver.hxx"
