#pragma once

#include <algorithm>
#include <cstdlib>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/types.hpp"

namespace cimpc::idto {

/// Symmetric block-pentadiagonal matrix (docs/method/idto.md#block-pentadiagonal-structure):
///
///   H = [ C_0  B_1^T A_2^T                      ]
///       [ B_1  C_1   B_2^T A_3^T                ]
///       [ A_2  B_2   C_2   B_3^T A_4^T          ]
///       [      ...   ...   ...   ...   ...      ]
///       [            A_{n-1} B_{n-1} C_{n-1}    ]
///
/// with n block rows of size block_size x block_size. Only the three lower block diagonals are
/// stored: A_i = H(i, i-2), B_i = H(i, i-1), C_i = H(i, i); the upper ones are their transposes.
/// A_0, A_1 and B_0 lie outside the matrix: they are kept (as zeros by set_zero()) so that block i
/// of every band is indexed by its block row, and they are never read.
/// Each C_i must be symmetric: multiply() and the dense and sparse conversions read the whole of
/// C_i, the factorizations read only its lower triangle.
///
/// @tparam BlockSize compile-time block size, or Eigen::Dynamic (size set at construction and
///                   all blocks allocated there; nothing is allocated afterwards).
template <typename Scalar, int BlockSize = Eigen::Dynamic>
class PentaDiagonalMatrixTpl {
 public:
  using BlockMatrix = Eigen::Matrix<Scalar, BlockSize, BlockSize>;
  using BlockVector = Eigen::Matrix<Scalar, BlockSize, 1>;

  /// @param num_block_rows n >= 1
  /// @param block_size     size of each square block (must equal BlockSize when fixed), >= 1
  PentaDiagonalMatrixTpl(int num_block_rows, int block_size)
      : num_block_rows_(num_block_rows), block_size_(block_size) {
    CIMPC_CHECK_AS(ConfigError, num_block_rows >= 1,
                "PentaDiagonalMatrix: num_block_rows must be >= 1, got " << num_block_rows);
    CIMPC_CHECK_AS(ConfigError, block_size >= 1, "PentaDiagonalMatrix: block_size must be >= 1, got " << block_size);
    if constexpr (BlockSize != Eigen::Dynamic) {
      CIMPC_CHECK_SIZE(block_size, BlockSize, "PentaDiagonalMatrix block_size");
    }
    const BlockMatrix zero = BlockMatrix::Zero(block_size, block_size);
    A_.assign(num_block_rows, zero);
    B_.assign(num_block_rows, zero);
    C_.assign(num_block_rows, zero);
  }

  int num_block_rows() const { return num_block_rows_; }
  int block_size() const { return block_size_; }
  /// Number of scalar rows (= columns), n * block_size.
  int rows() const { return num_block_rows_ * block_size_; }
  int cols() const { return rows(); }

  /// Block H(i, i-2); i in [0, n). Blocks with i < 2 are padding.
  BlockMatrix& A(int i) { return A_[check_index(i)]; }
  const BlockMatrix& A(int i) const { return A_[check_index(i)]; }
  /// Block H(i, i-1); i in [0, n). B(0) is padding.
  BlockMatrix& B(int i) { return B_[check_index(i)]; }
  const BlockMatrix& B(int i) const { return B_[check_index(i)]; }
  /// Block H(i, i) (symmetric); i in [0, n).
  BlockMatrix& C(int i) { return C_[check_index(i)]; }
  const BlockMatrix& C(int i) const { return C_[check_index(i)]; }

  /// Whole bands, for loops that fill every knot.
  std::vector<BlockMatrix>& A() { return A_; }
  const std::vector<BlockMatrix>& A() const { return A_; }
  std::vector<BlockMatrix>& B() { return B_; }
  const std::vector<BlockMatrix>& B() const { return B_; }
  std::vector<BlockMatrix>& C() { return C_; }
  const std::vector<BlockMatrix>& C() const { return C_; }

  /// Sets every stored block, padding included, to zero. Does not allocate.
  void set_zero() {
    for (int i = 0; i < num_block_rows_; ++i) {
      A_[i].setZero();
      B_[i].setZero();
      C_[i].setZero();
    }
  }

  /// Adds mu to every diagonal entry: H <- H + mu I. Does not allocate.
  void add_to_diagonal(Scalar mu) {
    for (int i = 0; i < num_block_rows_; ++i) C_[i].diagonal().array() += mu;
  }

  /// y = H x, reading the upper bands as transposes of the lower ones. Does not allocate.
  /// @param x size rows()
  /// @param y size rows(); must not alias x
  void multiply(const Eigen::Ref<const VectorX<Scalar>>& x, Eigen::Ref<VectorX<Scalar>> y) const {
    CIMPC_CHECK_SIZE(x.size(), rows(), "x");
    CIMPC_CHECK_SIZE(y.size(), rows(), "y");
    const int n = num_block_rows_;
    const int bs = block_size_;
    for (int i = 0; i < n; ++i) {
      auto y_i = y.segment(i * bs, bs);
      // diagonal, then lower bands (A_i, B_i), then upper bands (B_{i+1}^T, A_{i+2}^T)
      y_i.noalias() = C_[i] * x.segment(i * bs, bs);
      if (i >= 1) y_i.noalias() += B_[i] * x.segment((i - 1) * bs, bs);
      if (i >= 2) y_i.noalias() += A_[i] * x.segment((i - 2) * bs, bs);
      if (i + 1 < n) y_i.noalias() += B_[i + 1].transpose() * x.segment((i + 1) * bs, bs);
      if (i + 2 < n) y_i.noalias() += A_[i + 2].transpose() * x.segment((i + 2) * bs, bs);
    }
  }

  /// Returns H x (allocates the result; use multiply() in hot paths).
  VectorX<Scalar> operator*(const Eigen::Ref<const VectorX<Scalar>>& x) const {
    VectorX<Scalar> y(rows());
    multiply(x, y);
    return y;
  }

  /// Full symmetric dense copy (for tests and small problems).
  MatrixX<Scalar> to_dense() const {
    const int bs = block_size_;
    MatrixX<Scalar> H = MatrixX<Scalar>::Zero(rows(), rows());
    for (int i = 0; i < num_block_rows_; ++i) {
      H.block(i * bs, i * bs, bs, bs) = C_[i];
      if (i >= 1) {
        H.block(i * bs, (i - 1) * bs, bs, bs) = B_[i];
        H.block((i - 1) * bs, i * bs, bs, bs) = B_[i].transpose();
      }
      if (i >= 2) {
        H.block(i * bs, (i - 2) * bs, bs, bs) = A_[i];
        H.block((i - 2) * bs, i * bs, bs, bs) = A_[i].transpose();
      }
    }
    return H;
  }

  /// Which part of the matrix to_sparse() writes.
  enum class SparseStorage { kFull, kLower };

  /// Column-major sparse copy holding every entry of the band blocks (explicit zeros included,
  /// so the pattern depends only on n and block_size). kLower keeps row >= column, which is
  /// what a symmetric factorization (CHOLMOD with stype = -1) reads.
  Eigen::SparseMatrix<Scalar> to_sparse(SparseStorage storage = SparseStorage::kFull) const {
    const int bs = block_size_;
    const int n = num_block_rows_;
    Eigen::SparseMatrix<Scalar> S(rows(), rows());
    // reserve per column: block column j touches block rows j-2 .. j+2
    Eigen::VectorXi nnz_per_col(rows());
    for (int j = 0; j < n; ++j) {
      const int first = storage == SparseStorage::kFull ? std::max(0, j - 2) : j;
      const int last = std::min(n - 1, j + 2);
      nnz_per_col.segment(j * bs, bs).setConstant((last - first + 1) * bs);
    }
    S.reserve(nnz_per_col);
    for (int j = 0; j < n; ++j) {
      for (int c = 0; c < bs; ++c) {
        const int col = j * bs + c;
        const int first_block = storage == SparseStorage::kFull ? std::max(0, j - 2) : j;
        const int last_block = std::min(n - 1, j + 2);
        for (int i = first_block; i <= last_block; ++i) {
          for (int r = 0; r < bs; ++r) {
            const int row = i * bs + r;
            if (storage == SparseStorage::kLower && row < col) continue;
            S.insert(row, col) = entry(i, j, r, c);
          }
        }
      }
    }
    S.makeCompressed();
    return S;
  }

  /// Block H(i, j) for |i - j| <= 2 as a value (upper blocks transposed); for assembly helpers.
  BlockMatrix block(int i, int j) const {
    CIMPC_CHECK_AS(ConfigError, std::abs(i - j) <= 2 && i >= 0 && j >= 0 && i < num_block_rows_ &&
                    j < num_block_rows_,
                "PentaDiagonalMatrix::block: (" << i << ", " << j << ") is outside the band");
    if (i == j) return C_[i];
    if (i == j + 1) return B_[i];
    if (i == j + 2) return A_[i];
    if (j == i + 1) return B_[j].transpose();
    return A_[j].transpose();
  }

 private:
  // entry (r, c) of block H(i, j), |i - j| <= 2, read from the stored lower bands
  Scalar entry(int i, int j, int r, int c) const {
    if (i >= j) return lower_band(i - j)[i](r, c);
    return lower_band(j - i)[j](c, r);
  }
  const std::vector<BlockMatrix>& lower_band(int offset) const {
    return offset == 0 ? C_ : (offset == 1 ? B_ : A_);
  }

  int check_index(int i) const {
    CIMPC_CHECK_AS(DimensionError, i >= 0 && i < num_block_rows_,
                "PentaDiagonalMatrix: block index " << i << " outside [0, " << num_block_rows_
                                                    << ")");
    return i;
  }

  int num_block_rows_;
  int block_size_;
  std::vector<BlockMatrix> A_;
  std::vector<BlockMatrix> B_;
  std::vector<BlockMatrix> C_;
};

using PentaDiagonalMatrix = PentaDiagonalMatrixTpl<double>;

}  // namespace cimpc::idto
