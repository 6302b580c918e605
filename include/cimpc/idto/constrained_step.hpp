#pragma once

#include <algorithm>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/idto/penta_diagonal_matrix.hpp"
#include "cimpc/idto/penta_diagonal_solver.hpp"

namespace cimpc::idto {

/// Block-banded constraint Jacobian J = dh/dx (docs/method/idto.md#constraint-jacobian):
/// m row blocks of nc rows, n column blocks of bs columns. Row block r (the unactuated rows of
/// tau_r) is non-zero only in column blocks r-1, r, r+1 (knot index = column block index, q_0
/// included as block 0):
///
///   (J x)_r = Jm(r) x_{r-1} + Jt(r) x_r + Jp(r) x_{r+1},   r = 0 .. m-1,  m <= n-1.
///
/// Jm(0) lies outside the matrix (padding, never read). All blocks are allocated at
/// construction.
template <typename Scalar, int BlockSize = Eigen::Dynamic>
class BandedConstraintJacobianTpl {
 public:
  using BlockMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, BlockSize>;

  /// @param num_row_blocks        m in [1, n-1]
  /// @param constraint_block_size nc >= 1 (rows per block, e.g. the 6 base DoFs)
  /// @param num_col_blocks        n >= 2
  /// @param block_size            bs >= 1 (must equal BlockSize when fixed)
  BandedConstraintJacobianTpl(int num_row_blocks, int constraint_block_size, int num_col_blocks,
                              int block_size)
      : m_(num_row_blocks), nc_(constraint_block_size), n_(num_col_blocks), bs_(block_size) {
    CIMPC_CHECK_AS(ConfigError, num_col_blocks >= 2,
                "BandedConstraintJacobian: need num_col_blocks >= 2, got " << num_col_blocks);
    CIMPC_CHECK_AS(ConfigError, num_row_blocks >= 1 && num_row_blocks <= num_col_blocks - 1,
                "BandedConstraintJacobian: num_row_blocks must be in [1, " << num_col_blocks - 1
                                                                           << "], got "
                                                                           << num_row_blocks);
    CIMPC_CHECK_AS(ConfigError, constraint_block_size >= 1,
                "BandedConstraintJacobian: constraint_block_size must be >= 1");
    CIMPC_CHECK_AS(ConfigError, block_size >= 1, "BandedConstraintJacobian: block_size must be >= 1");
    if constexpr (BlockSize != Eigen::Dynamic) {
      CIMPC_CHECK_SIZE(block_size, BlockSize, "BandedConstraintJacobian block_size");
    }
    const BlockMatrix zero = BlockMatrix::Zero(nc_, bs_);
    Jm_.assign(m_, zero);
    Jt_.assign(m_, zero);
    Jp_.assign(m_, zero);
  }

  int num_row_blocks() const { return m_; }
  int constraint_block_size() const { return nc_; }
  int num_col_blocks() const { return n_; }
  int block_size() const { return bs_; }
  int rows() const { return m_ * nc_; }
  int cols() const { return n_ * bs_; }

  /// dh_r / dx_{r-1}, dh_r / dx_r, dh_r / dx_{r+1}; r in [0, m).
  BlockMatrix& Jm(int r) { return Jm_[check_index(r)]; }
  const BlockMatrix& Jm(int r) const { return Jm_[check_index(r)]; }
  BlockMatrix& Jt(int r) { return Jt_[check_index(r)]; }
  const BlockMatrix& Jt(int r) const { return Jt_[check_index(r)]; }
  BlockMatrix& Jp(int r) { return Jp_[check_index(r)]; }
  const BlockMatrix& Jp(int r) const { return Jp_[check_index(r)]; }

  void set_zero() {
    for (int r = 0; r < m_; ++r) {
      Jm_[r].setZero();
      Jt_[r].setZero();
      Jp_[r].setZero();
    }
  }

  /// y = J x. x size cols(), y size rows(). Does not allocate.
  void multiply(const Eigen::Ref<const VectorX<Scalar>>& x, Eigen::Ref<VectorX<Scalar>> y) const {
    CIMPC_CHECK_SIZE(x.size(), cols(), "x");
    CIMPC_CHECK_SIZE(y.size(), rows(), "y");
    for (int r = 0; r < m_; ++r) {
      auto y_r = y.segment(r * nc_, nc_);
      y_r.noalias() = Jt_[r] * x.segment(r * bs_, bs_);
      y_r.noalias() += Jp_[r] * x.segment((r + 1) * bs_, bs_);
      if (r >= 1) y_r.noalias() += Jm_[r] * x.segment((r - 1) * bs_, bs_);
    }
  }

  /// y = J^T lambda. lambda size rows(), y size cols(). Does not allocate.
  void multiply_transpose(const Eigen::Ref<const VectorX<Scalar>>& lambda,
                          Eigen::Ref<VectorX<Scalar>> y) const {
    CIMPC_CHECK_SIZE(lambda.size(), rows(), "lambda");
    CIMPC_CHECK_SIZE(y.size(), cols(), "y");
    y.setZero();
    for (int r = 0; r < m_; ++r) {
      const auto lambda_r = lambda.segment(r * nc_, nc_);
      y.segment(r * bs_, bs_).noalias() += Jt_[r].transpose() * lambda_r;
      y.segment((r + 1) * bs_, bs_).noalias() += Jp_[r].transpose() * lambda_r;
      if (r >= 1) y.segment((r - 1) * bs_, bs_).noalias() += Jm_[r].transpose() * lambda_r;
    }
  }

  /// Dense copy, rows() x cols() (tests, reference formulas).
  MatrixX<Scalar> to_dense() const {
    MatrixX<Scalar> J = MatrixX<Scalar>::Zero(rows(), cols());
    for (int r = 0; r < m_; ++r) {
      J.block(r * nc_, r * bs_, nc_, bs_) = Jt_[r];
      J.block(r * nc_, (r + 1) * bs_, nc_, bs_) = Jp_[r];
      if (r >= 1) J.block(r * nc_, (r - 1) * bs_, nc_, bs_) = Jm_[r];
    }
    return J;
  }

 private:
  int check_index(int r) const {
    CIMPC_CHECK_AS(DimensionError, r >= 0 && r < m_,
                "BandedConstraintJacobian: row block " << r << " outside [0, " << m_ << ")");
    return r;
  }

  int m_;
  int nc_;
  int n_;
  int bs_;
  std::vector<BlockMatrix> Jm_;
  std::vector<BlockMatrix> Jt_;
  std::vector<BlockMatrix> Jp_;
};

using BandedConstraintJacobian = BandedConstraintJacobianTpl<double>;

/// How ConstrainedStepTpl solves the KKT system.
enum class ConstrainedStepMethod {
  /// Default: one banded signed factorization of the time-interleaved KKT matrix,
  /// O(n (bs + nc)^3).
  kBandedKkt,
  /// The original IDTO code's two stages: banded Cholesky of H, m nc solves for H^{-1} J^T,
  /// dense Schur complement J H^{-1} J^T and its dense Cholesky; O(n^2 m nc bs^2 + (m nc)^3).
  /// Kept as an independent oracle and for comparison.
  kSchurComplement,
};

/// Settings of ConstrainedStepTpl, with their defaults.
template <typename Scalar>
struct ConstrainedStepParametersTpl {
  ConstrainedStepMethod method = ConstrainedStepMethod::kBandedKkt;
  /// delta of the regularized multiplier block -delta I of the banded KKT (makes it
  /// quasi-definite even when J loses rank); removed again by iterative refinement.
  Scalar kkt_regularization = Scalar(1e-10);
  /// Refinement steps of the banded KKT against the unregularized system.
  int refinement_steps = 2;
  /// Retry with H + mu I (Levenberg-Marquardt) when H is not positive definite.
  bool damp_on_failure = true;
  FactorizationDampingTpl<Scalar> damping;
};
using ConstrainedStepParameters = ConstrainedStepParametersTpl<double>;

/// Equality-constrained Gauss-Newton step (docs/method/idto.md#constrained-step):
///
///   min_dx 0.5 dx^T H dx + g^T dx   s.t.   J dx = -h,
///
/// i.e. the KKT system [H J^T; J 0] [dx; lambda] = -[g; h], so that H dx + J^T lambda = -g and
/// lambda = (J H^{-1} J^T)^{-1} (h - J H^{-1} g). H is block-pentadiagonal SPD (n blocks of
/// bs), J block-banded (BandedConstraintJacobianTpl, m blocks of nc rows). dx is the
/// Gauss-Newton point of the dogleg with the merit gradient g + J^T lambda.
///
/// Default method (kBandedKkt, docs/method/idto.md#banded-kkt-factorization): order the
/// unknowns as z_c = [x_c; lambda_{c-1}] (z_0 and blocks past the last multiplier carry nc
/// dummy unknowns with diagonal -1). Each
/// lambda_{c-1} couples only to x_{c-2}, x_{c-1}, x_c, so the KKT matrix is block-pentadiagonal
/// with blocks of bs + nc, and, since every multiplier comes after the unknowns it touches, its
/// signed factorization L S L^T (S = +1 on x, -1 on lambda; PentaDiagonalSolverTpl with
/// num_negative = nc) exists without pivoting whenever H is SPD and J has full row rank. The
/// multiplier block carries -delta I for robustness; `refinement_steps` of iterative refinement
/// against the unregularized system remove its effect (error factor ~ delta ||S^{-1}||).
/// Humanoid (n = 26, bs = 24, nc = 6): blocks of 30, about 4 Mflop per factorization against
/// about 50 Mflop for the Schur complement.
///
/// If H (+0) is not positive definite and damp_on_failure is set, the step is computed for
/// H + mu I with the smallest mu of the damping schedule that works; damping() reports it.
/// compute() and solve() do not allocate after construction.
template <typename Scalar, int BlockSize = Eigen::Dynamic>
class ConstrainedStepTpl {
 public:
  using Matrix = PentaDiagonalMatrixTpl<Scalar, BlockSize>;
  using Jacobian = BandedConstraintJacobianTpl<Scalar, BlockSize>;
  using Parameters = ConstrainedStepParametersTpl<Scalar>;

  /// @param num_blocks            n >= 2 blocks of H
  /// @param block_size            bs
  /// @param num_constraint_blocks m in [1, n-1]
  /// @param constraint_block_size nc >= 1
  ConstrainedStepTpl(int num_blocks, int block_size, int num_constraint_blocks,
                     int constraint_block_size, const Parameters& parameters = {})
      : n_(num_blocks),
        bs_(block_size),
        m_(num_constraint_blocks),
        nc_(constraint_block_size),
        parameters_(parameters),
        kkt_(num_blocks, block_size + constraint_block_size),
        kkt_solver_(num_blocks, block_size + constraint_block_size, constraint_block_size),
        hessian_solver_(num_blocks, block_size),
        z_(num_blocks * (block_size + constraint_block_size)),
        residual_x_(num_blocks * block_size),
        residual_lambda_(num_constraint_blocks * constraint_block_size) {
    // validates m, nc, n, bs with the Jacobian's own checks
    const Jacobian shape(num_constraint_blocks, constraint_block_size, num_blocks, block_size);
    CIMPC_CHECK_AS(ConfigError, parameters.kkt_regularization >= Scalar(0) && parameters.refinement_steps >= 0,
                "ConstrainedStepParameters: kkt_regularization and refinement_steps must be >= 0");
    if (parameters.method == ConstrainedStepMethod::kSchurComplement) {
      const int num_constraints = m_ * nc_;
      H_inv_Jt_.resize(n_ * bs_, num_constraints);
      schur_.resize(num_constraints, num_constraints);
      schur_llt_.compute(MatrixX<Scalar>::Identity(num_constraints, num_constraints));  // defined info()
    }
  }

  /// Factorizes the KKT system for H and J (sizes as constructed).
  /// @return info(): Eigen::Success, or Eigen::NumericalIssue if H is not positive definite
  ///         (after damping, if enabled) or J H^{-1} J^T is singular.
  Eigen::ComputationInfo compute(const Matrix& H, const Jacobian& J) {
    check_sizes(H, J);
    H_ = &H;
    J_ = &J;
    if (parameters_.method == ConstrainedStepMethod::kBandedKkt) {
      info_ = factorize_banded_kkt(H, J);
    } else {
      info_ = factorize_schur(H, J);
    }
    return info_;
  }

  /// Solves for the step and the multipliers with the current factorization. H and J passed to
  /// compute() must still be alive and unchanged (refinement reads them).
  /// @param g      gradient, size n bs
  /// @param h      constraint values, size m nc
  /// @param dx     output step, size n bs; J dx = -h
  /// @param lambda output multipliers, size m nc; H dx + J^T lambda = -g
  void solve(const Eigen::Ref<const VectorX<Scalar>>& g, const Eigen::Ref<const VectorX<Scalar>>& h,
             Eigen::Ref<VectorX<Scalar>> dx, Eigen::Ref<VectorX<Scalar>> lambda) {
    CIMPC_CHECK_SIZE(g.size(), n_ * bs_, "g");
    CIMPC_CHECK_SIZE(h.size(), m_ * nc_, "h");
    CIMPC_CHECK_SIZE(dx.size(), n_ * bs_, "dx");
    CIMPC_CHECK_SIZE(lambda.size(), m_ * nc_, "lambda");
    if (info_ != Eigen::Success) {
      throw NumericalError("ConstrainedStep::solve: no successful factorization");
    }
    if (parameters_.method == ConstrainedStepMethod::kBandedKkt) {
      solve_banded_kkt(g, h, dx, lambda);
    } else {
      solve_schur(g, h, dx, lambda);
    }
  }

  Eigen::ComputationInfo info() const { return info_; }
  /// Damping mu added to H for the current factorization (0 if none).
  Scalar damping() const {
    return parameters_.method == ConstrainedStepMethod::kBandedKkt ? kkt_solver_.damping()
                                                                   : hessian_solver_.damping();
  }
  const Parameters& parameters() const { return parameters_; }

 private:
  void check_sizes(const Matrix& H, const Jacobian& J) const {
    CIMPC_CHECK_SIZE(H.num_block_rows(), n_, "H num_block_rows");
    CIMPC_CHECK_SIZE(H.block_size(), bs_, "H block_size");
    CIMPC_CHECK_SIZE(J.num_row_blocks(), m_, "J num_row_blocks");
    CIMPC_CHECK_SIZE(J.constraint_block_size(), nc_, "J constraint_block_size");
    CIMPC_CHECK_SIZE(J.num_col_blocks(), n_, "J num_col_blocks");
    CIMPC_CHECK_SIZE(J.block_size(), bs_, "J block_size");
  }

  Eigen::ComputationInfo factorize_with_policy(auto& solver, const auto& matrix) {
    if (parameters_.damp_on_failure) return solver.compute_with_damping(matrix, parameters_.damping);
    return solver.compute(matrix);
  }

  // assemble the time-interleaved KKT matrix, z_c = [x_c; lambda_{c-1}]. The blocks that stay
  // zero (the multiplier columns of A and B, the multiplier rows outside [0, m), the
  // multiplier-multiplier block) are zeroed once by the constructor of kkt_ and never
  // written, so only the H and J parts are copied here.
  Eigen::ComputationInfo factorize_banded_kkt(const Matrix& H, const Jacobian& J) {
    for (int c = 0; c < n_; ++c) {
      kkt_.C(c).topLeftCorner(bs_, bs_) = H.C(c);
      if (c >= 1) kkt_.B(c).topLeftCorner(bs_, bs_) = H.B(c);
      if (c >= 2) kkt_.A(c).topLeftCorner(bs_, bs_) = H.A(c);
      // multiplier lambda_r with r = c - 1 couples to x_{r-1} (A), x_r (B), x_{r+1} (C)
      const int r = c - 1;
      auto lambda_block = kkt_.C(c).bottomRightCorner(nc_, nc_);
      if (r >= 0 && r < m_) {
        kkt_.C(c).bottomLeftCorner(nc_, bs_) = J.Jp(r);
        kkt_.C(c).topRightCorner(bs_, nc_) = J.Jp(r).transpose();
        kkt_.B(c).bottomLeftCorner(nc_, bs_) = J.Jt(r);
        if (r >= 1) kkt_.A(c).bottomLeftCorner(nc_, bs_) = J.Jm(r);
        lambda_block.diagonal().setConstant(-parameters_.kkt_regularization);
      } else {
        // dummy unknowns: -1 on the diagonal, zero right-hand side, zero solution
        lambda_block.diagonal().setConstant(Scalar(-1));
      }
    }
    return factorize_with_policy(kkt_solver_, kkt_);
  }

  void solve_banded_kkt(const Eigen::Ref<const VectorX<Scalar>>& g,
                        const Eigen::Ref<const VectorX<Scalar>>& h, Eigen::Ref<VectorX<Scalar>> dx,
                        Eigen::Ref<VectorX<Scalar>> lambda) {
    // first solve with the regularized factorization
    scatter(-g, -h);
    kkt_solver_.solve_in_place(z_);
    gather(dx, lambda);
    // iterative refinement against [H + mu I, J^T; J, 0]
    const Scalar mu = kkt_solver_.damping();
    for (int step = 0; step < parameters_.refinement_steps; ++step) {
      H_->multiply(dx, residual_x_);
      residual_x_ += mu * dx + g;
      J_->multiply_transpose(lambda, z_.head(n_ * bs_));  // z_ used as scratch for J^T lambda
      residual_x_ += z_.head(n_ * bs_);
      J_->multiply(dx, residual_lambda_);
      residual_lambda_ += h;
      scatter(-residual_x_, -residual_lambda_);
      kkt_solver_.solve_in_place(z_);
      add_gathered(dx, lambda);
    }
  }

  // z_ <- [x_c; lambda_{c-1}] interleaving of (x, lambda); dummies get 0
  template <typename X, typename L>
  void scatter(const X& x, const L& lam) {
    const int nk = bs_ + nc_;
    for (int c = 0; c < n_; ++c) {
      z_.segment(c * nk, bs_) = x.segment(c * bs_, bs_);
      const int r = c - 1;
      if (r >= 0 && r < m_) {
        z_.segment(c * nk + bs_, nc_) = lam.segment(r * nc_, nc_);
      } else {
        z_.segment(c * nk + bs_, nc_).setZero();
      }
    }
  }

  void gather(Eigen::Ref<VectorX<Scalar>> x, Eigen::Ref<VectorX<Scalar>> lam) const {
    const int nk = bs_ + nc_;
    for (int c = 0; c < n_; ++c) {
      x.segment(c * bs_, bs_) = z_.segment(c * nk, bs_);
      const int r = c - 1;
      if (r >= 0 && r < m_) lam.segment(r * nc_, nc_) = z_.segment(c * nk + bs_, nc_);
    }
  }

  void add_gathered(Eigen::Ref<VectorX<Scalar>> x, Eigen::Ref<VectorX<Scalar>> lam) const {
    const int nk = bs_ + nc_;
    for (int c = 0; c < n_; ++c) {
      x.segment(c * bs_, bs_) += z_.segment(c * nk, bs_);
      const int r = c - 1;
      if (r >= 0 && r < m_) lam.segment(r * nc_, nc_) += z_.segment(c * nk + bs_, nc_);
    }
  }

  // reference two-stage method: Y = H^{-1} J^T, S = J Y, LLT(S)
  Eigen::ComputationInfo factorize_schur(const Matrix& H, const Jacobian& J) {
    if (factorize_with_policy(hessian_solver_, H) != Eigen::Success) return Eigen::NumericalIssue;
    // J^T, dense, written block by block
    H_inv_Jt_.setZero();
    for (int r = 0; r < m_; ++r) {
      H_inv_Jt_.block(r * bs_, r * nc_, bs_, nc_) = J.Jt(r).transpose();
      H_inv_Jt_.block((r + 1) * bs_, r * nc_, bs_, nc_) = J.Jp(r).transpose();
      if (r >= 1) H_inv_Jt_.block((r - 1) * bs_, r * nc_, bs_, nc_) = J.Jm(r).transpose();
    }
    hessian_solver_.solve_in_place(H_inv_Jt_);
    // S = J Y, using the band of J: row block r reads rows of Y at blocks r-1, r, r+1
    for (int r = 0; r < m_; ++r) {
      auto S_r = schur_.middleRows(r * nc_, nc_);
      S_r.noalias() = J.Jt(r) * H_inv_Jt_.middleRows(r * bs_, bs_);
      S_r.noalias() += J.Jp(r) * H_inv_Jt_.middleRows((r + 1) * bs_, bs_);
      if (r >= 1) S_r.noalias() += J.Jm(r) * H_inv_Jt_.middleRows((r - 1) * bs_, bs_);
    }
    schur_llt_.compute(schur_);
    if (schur_llt_.info() != Eigen::Success || !schur_llt_.matrixLLT().allFinite()) {
      return Eigen::NumericalIssue;
    }
    return Eigen::Success;
  }

  void solve_schur(const Eigen::Ref<const VectorX<Scalar>>& g,
                   const Eigen::Ref<const VectorX<Scalar>>& h, Eigen::Ref<VectorX<Scalar>> dx,
                   Eigen::Ref<VectorX<Scalar>> lambda) {
    // w = H^{-1} g (in dx);  lambda = S^{-1} (h - J w);  dx = -(w + H^{-1} J^T lambda)
    dx = g;
    hessian_solver_.solve_in_place(dx);
    J_->multiply(dx, residual_lambda_);
    lambda = h - residual_lambda_;
    schur_llt_.solveInPlace(lambda);
    dx.noalias() += H_inv_Jt_ * lambda;
    dx = -dx;
  }

  int n_;
  int bs_;
  int m_;
  int nc_;
  Parameters parameters_;
  const Matrix* H_ = nullptr;
  const Jacobian* J_ = nullptr;
  Eigen::ComputationInfo info_ = Eigen::InvalidInput;
  // banded KKT
  PentaDiagonalMatrixTpl<Scalar> kkt_;
  PentaDiagonalSolverTpl<Scalar> kkt_solver_;
  // Schur complement
  PentaDiagonalSolverTpl<Scalar, BlockSize> hessian_solver_;
  MatrixX<Scalar> H_inv_Jt_;
  MatrixX<Scalar> schur_;
  Eigen::LLT<MatrixX<Scalar>> schur_llt_;
  // scratch
  VectorX<Scalar> z_;
  VectorX<Scalar> residual_x_;
  VectorX<Scalar> residual_lambda_;
};

using ConstrainedStep = ConstrainedStepTpl<double>;

}  // namespace cimpc::idto
