#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cholmod.h>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/idto/constrained_step.hpp"
#include "cimpc/idto/penta_diagonal_matrix.hpp"
#include "cimpc/idto/penta_diagonal_solver.hpp"

// This is the only cimpc header that includes cholmod.h; it needs the cimpc::suitesparse target.

namespace cimpc::idto {

namespace internal {

/// Owns a cholmod_common: cholmod_start on construction, cholmod_finish on destruction.
class CholmodCommon {
 public:
  CholmodCommon() {
    if (!cholmod_start(&common_)) throw Error("cholmod_start failed");
    // report problems through status codes only, never by printing
    common_.print = 0;
    common_.error_handler = nullptr;
    // LL^T also in simplicial mode: simplicial LDL^T would accept indefinite matrices silently
    common_.final_ll = 1;
  }
  ~CholmodCommon() { cholmod_finish(&common_); }
  CholmodCommon(const CholmodCommon&) = delete;
  CholmodCommon& operator=(const CholmodCommon&) = delete;

  cholmod_common* get() { return &common_; }
  const cholmod_common* get() const { return &common_; }

 private:
  cholmod_common common_;
};

/// Non-owning cholmod_sparse view of a compressed column-major Eigen matrix, read as symmetric
/// from its lower triangle (stype = -1: entries above the diagonal are ignored).
inline cholmod_sparse view_lower_symmetric(const Eigen::SparseMatrix<double>& A) {
  cholmod_sparse view{};
  view.nrow = static_cast<size_t>(A.rows());
  view.ncol = static_cast<size_t>(A.cols());
  view.nzmax = static_cast<size_t>(A.nonZeros());
  // CHOLMOD reads but never writes A in analyze/factorize
  view.p = const_cast<int*>(A.outerIndexPtr());
  view.i = const_cast<int*>(A.innerIndexPtr());
  view.nz = nullptr;
  view.x = const_cast<double*>(A.valuePtr());
  view.z = nullptr;
  view.stype = -1;
  view.itype = CHOLMOD_INT;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

/// Non-owning cholmod_dense view of a column-major Eigen matrix.
inline cholmod_dense view_dense(Eigen::Ref<Eigen::MatrixXd> X) {
  cholmod_dense view{};
  view.nrow = static_cast<size_t>(X.rows());
  view.ncol = static_cast<size_t>(X.cols());
  view.nzmax = static_cast<size_t>(X.outerStride() * X.cols());
  view.d = static_cast<size_t>(X.outerStride());
  view.x = X.data();
  view.z = nullptr;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  return view;
}

}  // namespace internal

/// Sparse Cholesky A + mu I = P^T L L^T P of a symmetric positive definite matrix with
/// SuiteSparse CHOLMOD (cross-check and fallback of the banded solver, docs/linear_algebra.md).
///
/// The symbolic analysis (fill-reducing ordering, elimination tree, supernodes) runs once per
/// sparsity pattern (cholmod_analyze); each new set of values costs one numeric factorization
/// (cholmod_factorize_p, which also adds the damping mu I). The matrix is read from its lower
/// triangle. For a PentaDiagonalMatrix the band pattern is built once and its values are
/// overwritten in place. Double precision only (CHOLMOD's real type).
///
/// Allocation: CHOLMOD allocates its factor on the first factorization and keeps it; solve
/// workspaces are reused while the number of right-hand sides stays the same.
class SparseSolver {
 public:
  /// CHOLMOD's choice between a simplicial (column by column) and a supernodal (dense BLAS
  /// blocks) factorization; kAuto lets CHOLMOD decide from the flop count.
  enum class Mode { kAuto, kSimplicial, kSupernodal };

  explicit SparseSolver(Mode mode = Mode::kAuto) {
    common_.get()->supernodal = mode == Mode::kSimplicial   ? CHOLMOD_SIMPLICIAL
                                : mode == Mode::kSupernodal ? CHOLMOD_SUPERNODAL
                                                            : CHOLMOD_AUTO;
  }
  ~SparseSolver() { release(); }
  SparseSolver(const SparseSolver&) = delete;
  SparseSolver& operator=(const SparseSolver&) = delete;

  /// Symbolic analysis of the pattern of A (square, compressed; lower triangle read).
  void analyze_pattern(const Eigen::SparseMatrix<double>& A) {
    check_square_compressed(A);
    release_factor();
    cholmod_sparse view = internal::view_lower_symmetric(A);
    factor_ = cholmod_analyze(&view, common_.get());
    if (factor_ == nullptr) throw NumericalError("cholmod_analyze failed");
    pattern_outer_.assign(A.outerIndexPtr(), A.outerIndexPtr() + A.outerSize() + 1);
    pattern_inner_.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
    info_ = Eigen::InvalidInput;
  }

  /// Numeric factorization of A + mu I; A must have the analyzed pattern.
  Eigen::ComputationInfo factorize(const Eigen::SparseMatrix<double>& A, double mu = 0.0) {
    check_square_compressed(A);
    CIMPC_CHECK_AS(LogicError, factor_ != nullptr, "SparseSolver::factorize: call analyze_pattern first");
    CIMPC_CHECK_AS(LogicError, same_pattern(A), "SparseSolver::factorize: pattern differs from the analyzed one");
    CIMPC_CHECK_AS(ConfigError, mu >= 0.0 && std::isfinite(mu), "SparseSolver: damping must be finite and >= 0");
    // CHOLMOD does not test for NaN; a non-finite input is reported here
    const Eigen::Map<const Eigen::VectorXd> values(A.valuePtr(), A.nonZeros());
    mu_ = mu;
    if (!values.allFinite()) {
      failure_ = FactorizationFailure::kNonFinite;
      info_ = Eigen::NumericalIssue;
      return info_;
    }
    cholmod_sparse view = internal::view_lower_symmetric(A);
    double beta[2] = {mu, 0.0};
    const int ok = cholmod_factorize_p(&view, beta, nullptr, 0, factor_, common_.get());
    const bool positive_definite =
        ok && common_.get()->status == CHOLMOD_OK && factor_->minor == factor_->n;
    failure_ = positive_definite ? FactorizationFailure::kNone
                                 : FactorizationFailure::kNonPositivePivot;
    info_ = positive_definite ? Eigen::Success : Eigen::NumericalIssue;
    return info_;
  }

  /// analyze_pattern (only when the pattern changed) + factorize.
  Eigen::ComputationInfo compute(const Eigen::SparseMatrix<double>& A, double mu = 0.0) {
    check_square_compressed(A);
    if (factor_ == nullptr || !same_pattern(A)) analyze_pattern(A);
    return factorize(A, mu);
  }

  /// Assembles the lower triangle of H (pattern built once, values overwritten) and factorizes
  /// H + mu I.
  template <int BlockSize>
  Eigen::ComputationInfo compute(const PentaDiagonalMatrixTpl<double, BlockSize>& H,
                                 double mu = 0.0) {
    assemble(H);
    return compute(assembled_, mu);
  }

  /// As PentaDiagonalSolverTpl::compute_with_damping: on a non-positive pivot, retry with
  /// mu_k = initial_relative * max_i |H_ii| * growth^k.
  template <int BlockSize>
  Eigen::ComputationInfo compute_with_damping(const PentaDiagonalMatrixTpl<double, BlockSize>& H,
                                              const FactorizationDamping& damping = {}) {
    num_attempts_ = 1;
    if (compute(H) == Eigen::Success || failure_ == FactorizationFailure::kNonFinite) return info_;
    double scale = 0.0;
    for (int i = 0; i < H.num_block_rows(); ++i) {
      scale = std::max(scale, H.C(i).diagonal().cwiseAbs().maxCoeff());
    }
    if (!(scale > 0.0)) scale = 1.0;
    double mu = damping.initial_relative * scale;
    for (int attempt = 0; attempt < damping.max_attempts; ++attempt, mu *= damping.growth) {
      ++num_attempts_;
      if (factorize(assembled_, mu) == Eigen::Success) return info_;
    }
    return info_;
  }

  /// Overwrites X (rows n, any columns, column-major) with (A + mu I)^{-1} X.
  void solve_in_place(Eigen::Ref<Eigen::MatrixXd> X) {
    CIMPC_CHECK_AS(LogicError, factor_ != nullptr, "SparseSolver::solve: nothing factorized");
    CIMPC_CHECK_SIZE(X.rows(), static_cast<long>(factor_->n), "right-hand side rows");
    if (info_ != Eigen::Success) {
      throw NumericalError("SparseSolver::solve: no successful factorization");
    }
    cholmod_dense b = internal::view_dense(X);
    if (!cholmod_solve2(CHOLMOD_A, factor_, &b, nullptr, &x_, nullptr, &y_, &e_,
                        common_.get())) {
      throw NumericalError("cholmod_solve2 failed");
    }
    const auto* x = static_cast<const double*>(x_->x);
    for (Eigen::Index j = 0; j < X.cols(); ++j) {
      X.col(j) = Eigen::Map<const Eigen::VectorXd>(x + j * static_cast<Eigen::Index>(x_->d),
                                                   X.rows());
    }
  }

  /// x = (A + mu I)^{-1} b.
  void solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) {
    CIMPC_CHECK_SIZE(x.size(), b.size(), "x");
    x = b;
    Eigen::Map<Eigen::MatrixXd> x_matrix(x.data(), x.size(), 1);
    solve_in_place(x_matrix);
  }

  /// Returns (A + mu I)^{-1} b (allocates the result).
  Eigen::VectorXd solve(const Eigen::Ref<const Eigen::VectorXd>& b) {
    Eigen::VectorXd x(b.size());
    solve(b, x);
    return x;
  }

  Eigen::ComputationInfo info() const { return info_; }
  FactorizationFailure failure() const { return failure_; }
  double damping() const { return mu_; }
  int num_attempts() const { return num_attempts_; }
  /// True when CHOLMOD chose a supernodal factorization.
  bool is_supernodal() const { return factor_ != nullptr && factor_->is_super; }
  /// Non-zeros of the factor L (fill-in included).
  double factor_nonzeros() const { return common_.get()->lnz; }

  /// Lower triangle of the last assembled PentaDiagonalMatrix.
  const Eigen::SparseMatrix<double>& assembled() const { return assembled_; }

 private:
  template <int BlockSize>
  void assemble(const PentaDiagonalMatrixTpl<double, BlockSize>& H) {
    const int n = H.num_block_rows();
    const int bs = H.block_size();
    if (assembled_.rows() != H.rows() || assembled_block_size_ != bs) {
      assembled_ = H.to_sparse(PentaDiagonalMatrixTpl<double, BlockSize>::SparseStorage::kLower);
      assembled_block_size_ = bs;
      return;
    }
    // overwrite the values in the pattern order of to_sparse(kLower): column by column,
    // block rows j .. j+2, rows at or below the diagonal
    double* value = assembled_.valuePtr();
    for (int j = 0; j < n; ++j) {
      for (int c = 0; c < bs; ++c) {
        for (int r = c; r < bs; ++r) *value++ = H.C(j)(r, c);
        if (j + 1 < n) {
          for (int r = 0; r < bs; ++r) *value++ = H.B(j + 1)(r, c);
        }
        if (j + 2 < n) {
          for (int r = 0; r < bs; ++r) *value++ = H.A(j + 2)(r, c);
        }
      }
    }
  }

  bool same_pattern(const Eigen::SparseMatrix<double>& A) const {
    return static_cast<size_t>(A.outerSize() + 1) == pattern_outer_.size() &&
           static_cast<size_t>(A.nonZeros()) == pattern_inner_.size() &&
           std::equal(pattern_outer_.begin(), pattern_outer_.end(), A.outerIndexPtr()) &&
           std::equal(pattern_inner_.begin(), pattern_inner_.end(), A.innerIndexPtr());
  }

  static void check_square_compressed(const Eigen::SparseMatrix<double>& A) {
    CIMPC_CHECK_SIZE(A.cols(), A.rows(), "A columns");
    CIMPC_CHECK_AS(LogicError, A.isCompressed(), "SparseSolver: A must be compressed (call makeCompressed())");
  }

  void release_factor() {
    if (factor_ != nullptr) cholmod_free_factor(&factor_, common_.get());
  }

  void release() {
    release_factor();
    if (x_ != nullptr) cholmod_free_dense(&x_, common_.get());
    if (y_ != nullptr) cholmod_free_dense(&y_, common_.get());
    if (e_ != nullptr) cholmod_free_dense(&e_, common_.get());
  }

  internal::CholmodCommon common_;
  cholmod_factor* factor_ = nullptr;
  cholmod_dense* x_ = nullptr;
  cholmod_dense* y_ = nullptr;
  cholmod_dense* e_ = nullptr;
  std::vector<int> pattern_outer_;
  std::vector<int> pattern_inner_;
  Eigen::SparseMatrix<double> assembled_;
  int assembled_block_size_ = 0;
  Eigen::ComputationInfo info_ = Eigen::InvalidInput;
  FactorizationFailure failure_ = FactorizationFailure::kNone;
  double mu_ = 0.0;
  int num_attempts_ = 0;
};

/// The constrained step of ConstrainedStepTpl (docs/method/idto.md#constrained-step) on the
/// CHOLMOD path, by the original IDTO code's two stages:
/// lambda = (J H^{-1} J^T)^{-1} (h - J H^{-1} g), dx = -H^{-1} (g + J^T lambda),
/// with H factorized by SparseSolver and the m nc x m nc Schur complement by a dense Cholesky.
/// A cross-check of the banded KKT and the fallback for non-banded structures.
class SparseConstrainedStep {
 public:
  SparseConstrainedStep(int num_blocks, int block_size, int num_constraint_blocks,
                        int constraint_block_size)
      : n_(num_blocks), bs_(block_size), m_(num_constraint_blocks), nc_(constraint_block_size) {
    const BandedConstraintJacobian shape(m_, nc_, n_, bs_);  // validates the sizes
    H_inv_Jt_.resize(n_ * bs_, m_ * nc_);
    schur_.resize(m_ * nc_, m_ * nc_);
    schur_llt_.compute(Eigen::MatrixXd::Identity(m_ * nc_, m_ * nc_));  // sizes it with a defined info()
    Jw_.resize(m_ * nc_);
  }

  /// Factorizes H (damped on failure, as the banded path) and the Schur complement.
  template <int BlockSize>
  Eigen::ComputationInfo compute(const PentaDiagonalMatrixTpl<double, BlockSize>& H,
                                 const BandedConstraintJacobianTpl<double, BlockSize>& J,
                                 const FactorizationDamping& damping = {}) {
    CIMPC_CHECK_SIZE(H.num_block_rows(), n_, "H num_block_rows");
    CIMPC_CHECK_SIZE(H.block_size(), bs_, "H block_size");
    CIMPC_CHECK_SIZE(J.num_row_blocks(), m_, "J num_row_blocks");
    CIMPC_CHECK_SIZE(J.constraint_block_size(), nc_, "J constraint_block_size");
    CIMPC_CHECK_SIZE(J.num_col_blocks(), n_, "J num_col_blocks");
    CIMPC_CHECK_SIZE(J.block_size(), bs_, "J block_size");
    info_ = Eigen::NumericalIssue;
    if (solver_.compute_with_damping(H, damping) != Eigen::Success) return info_;
    J_dense_ = J.to_dense();
    H_inv_Jt_ = J_dense_.transpose();
    solver_.solve_in_place(H_inv_Jt_);
    schur_.noalias() = J_dense_ * H_inv_Jt_;
    schur_llt_.compute(schur_);
    if (schur_llt_.info() != Eigen::Success || !schur_llt_.matrixLLT().allFinite()) return info_;
    info_ = Eigen::Success;
    return info_;
  }

  /// dx (size n bs) and lambda (size m nc) with H dx + J^T lambda = -g and J dx = -h.
  void solve(const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::Ref<const Eigen::VectorXd>& h,
             Eigen::Ref<Eigen::VectorXd> dx, Eigen::Ref<Eigen::VectorXd> lambda) {
    CIMPC_CHECK_SIZE(g.size(), n_ * bs_, "g");
    CIMPC_CHECK_SIZE(h.size(), m_ * nc_, "h");
    CIMPC_CHECK_SIZE(dx.size(), n_ * bs_, "dx");
    CIMPC_CHECK_SIZE(lambda.size(), m_ * nc_, "lambda");
    if (info_ != Eigen::Success) {
      throw NumericalError("SparseConstrainedStep::solve: no successful factorization");
    }
    solver_.solve(g, dx);  // w = H^{-1} g
    Jw_.noalias() = J_dense_ * dx;
    lambda = h - Jw_;
    schur_llt_.solveInPlace(lambda);
    dx.noalias() += H_inv_Jt_ * lambda;
    dx = -dx;
  }

  Eigen::ComputationInfo info() const { return info_; }
  double damping() const { return solver_.damping(); }
  const SparseSolver& hessian_solver() const { return solver_; }

 private:
  int n_;
  int bs_;
  int m_;
  int nc_;
  SparseSolver solver_;
  Eigen::MatrixXd J_dense_;
  Eigen::MatrixXd H_inv_Jt_;
  Eigen::MatrixXd schur_;
  Eigen::LLT<Eigen::MatrixXd> schur_llt_;
  Eigen::VectorXd Jw_;
  Eigen::ComputationInfo info_ = Eigen::InvalidInput;
};

}  // namespace cimpc::idto
