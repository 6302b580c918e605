#pragma once

#include "cimpc/idto/trajectory_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "cimpc/spatial/skew.hpp"

namespace cimpc::idto {

namespace internal {

/// Inverse of the left Jacobian of SO(3): d log(exp(d) X) / d d at d = 0 with phi = log(X),
///   J_l^{-1}(phi) = I - [phi]x / 2 + (1/th^2 - (1 + cos th) / (2 th sin th)) [phi]x^2.
/// The right one is J_r^{-1}(phi) = J_l^{-1}(-phi).
template <typename Scalar>
Matrix3<Scalar> so3_left_jacobian_inverse(const Vector3<Scalar>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Scalar theta2 = phi.squaredNorm();
  Scalar coef;
  if (theta2 < Scalar(1e-8)) {
    coef = Scalar(1) / Scalar(12) + theta2 / Scalar(720);  // series of the expression below
  } else {
    const Scalar theta = sqrt(theta2);
    coef = Scalar(1) / theta2 - (Scalar(1) + cos(theta)) / (Scalar(2) * theta * sin(theta));
  }
  const Matrix3<Scalar> K = skew<Scalar>(phi);
  return Matrix3<Scalar>::Identity() - Scalar(0.5) * K + coef * K * K;
}

inline double elapsed_ms(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

/// Trust ratio rho = actual / predicted merit decrease and whether the step is taken
/// (docs/method/idto.md#trust-ratio).
/// Both changes below the round-off level of L (10 eps / dt^2): keep the radius (rho = 1/2),
/// but only for a step that does not increase the merit; otherwise that threshold (2200 at
/// dt = 1e-9) would let a much worse iterate be accepted and returned. eta = 0, and
/// actual >= 0 is required also when round-off makes the predicted decrease negative.
template <typename Scalar>
struct TrustStep {
  Scalar rho;
  bool accepted;
};

template <typename Scalar>
TrustStep<Scalar> trust_step(Scalar actual, Scalar predicted, Scalar dt) {
  using std::abs;
  const Scalar round_off = Scalar(10) * std::numeric_limits<Scalar>::epsilon() / (dt * dt);
  const Scalar rho = actual >= Scalar(0) && actual < round_off && abs(predicted) < round_off
                         ? Scalar(0.5)
                         : actual / predicted;
  return {rho, rho > Scalar(0) && actual >= Scalar(0)};
}

}  // namespace internal

template <typename Scalar>
TrajectoryOptimizerTpl<Scalar>::TrajectoryOptimizerTpl(const Model& model, const Problem& problem,
                                                       const Parameters& parameters)
    : TrajectoryOptimizerTpl(model, EnvironmentTpl<Scalar>(), problem, parameters) {}

template <typename Scalar>
TrajectoryOptimizerTpl<Scalar>::TrajectoryOptimizerTpl(const Model& model,
                                                       const EnvironmentTpl<Scalar>& environment,
                                                       const Problem& problem,
                                                       const Parameters& parameters)
    : model_(model),
      environment_(environment),
      problem_(problem),
      parameters_(parameters),
      data_(model),
      contact_data_(model),
      phi_max_(0),
      contact_ws_(model, environment.num_shapes()),
      N_(problem.num_steps),
      nq_(model.nq),
      nv_(model.nv),
      nu_(0),
      nfree_(0),
      dt_(problem.time_step),
      H_(std::max(problem.num_steps + 1, 1), std::max(model.nv, 1)),
      H_scaled_(std::max(problem.num_steps + 1, 1), std::max(model.nv, 1)),
      hessian_solver_(std::max(problem.num_steps + 1, 1), std::max(model.nv, 1)),
      radius_(parameters.trust_region_initial) {
  problem_.validate(model_);
  parameters_.validate();
  CIMPC_CHECK_AS(ConfigError, nv_ >= 1, "TrajectoryOptimizer: the model has no degrees of freedom");
  for (int b = 1; b < model_.nbodies; ++b) {
    if (model_.joint_type[b] == JointType::kFree) free_iv_.push_back(model_.idx_v[b]);
  }
  nfree_ = static_cast<int>(free_iv_.size());
  if (problem_.unactuated_dofs) {
    unactuated_ = *problem_.unactuated_dofs;
  } else {
    for (int iv : free_iv_)
      for (int k = 0; k < 6; ++k) unactuated_.push_back(iv + k);
  }
  nu_ = static_cast<int>(unactuated_.size());
  environment_.validate();
  nspheres_ = static_cast<int>(model_.contact_spheres.size());
  has_contact_ = nspheres_ > 0 && environment_.num_shapes() > 0;
  if (has_contact_) phi_max_ = query_cutoff_distance(parameters_.contact);
  pairs_.reserve(static_cast<std::size_t>(environment_.num_shapes()));
  tau_c_p_ = VectorX<Scalar>::Zero(nv_);
  tau_c_m_ = tau_c_p_;
  q_c_pert_ = problem_.q_init;
  active_dofs_.assign(static_cast<std::size_t>(nv_), 0);

  const int n = N_ + 1;
  q_.assign(n, problem_.q_init);
  q_trial_ = q_;
  fd_q_ = q_;
  allocate_values(values_);
  allocate_values(trial_values_);
  const MatrixX<Scalar> zero = MatrixX<Scalar>::Zero(nv_, nv_);
  T_plus_.assign(N_, zero);
  T_zero_.assign(N_, zero);
  T_minus_.assign(N_, zero);
  Dq_ = zero;
  Dv_ = zero;
  P_ = zero;
  U_ = MatrixX<Scalar>::Zero(nv_, 3 * nv_);
  gram_ = MatrixX<Scalar>::Zero(3 * nv_, 3 * nv_);
  sqrt_w_ = VectorX<Scalar>::Zero(nv_);
  g_ = VectorX<Scalar>::Zero(n * nv_);
  D_ = VectorX<Scalar>::Ones(n * nv_);
  g_scaled_ = g_;
  g_merit_ = g_;
  p_gn_ = g_;
  p_cauchy_ = g_;
  p_ = g_;
  Hp_ = g_;
  dq_ = g_;
  lambda_ = VectorX<Scalar>::Zero(N_ * nu_);
  if (has_constraints()) {
    J_.emplace(N_, nu_, n, nv_);
    constrained_step_.emplace(n, nv_, N_, nu_);
  }
  v_a_ = VectorX<Scalar>::Zero(nv_);
  v_b_ = v_a_;
  a_tmp_ = v_a_;
  tau_p_ = v_a_;
  tau_m_ = v_a_;
  w_tmp_ = v_a_;
  dv_tmp_ = v_a_;
  q_a_ = problem_.q_init;
  q_b_ = q_a_;
  q_c_ = q_a_;
  q_pert_ = q_a_;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::allocate_values(Values& values) const {
  values.v.assign(N_ + 1, VectorX<Scalar>::Zero(nv_));
  values.a.assign(N_, VectorX<Scalar>::Zero(nv_));
  values.tau.assign(N_, VectorX<Scalar>::Zero(nv_));
  values.e_q.assign(N_ + 1, VectorX<Scalar>::Zero(nv_));
  const std::size_t nrot = static_cast<std::size_t>((N_ + 1) * nfree_);
  values.rot_q.assign(nrot, Matrix3<Scalar>::Identity());
  values.rot_v0.assign(nrot, Matrix3<Scalar>::Identity());
  values.rot_vm.assign(nrot, Matrix3<Scalar>::Identity());
  values.h = VectorX<Scalar>::Zero(N_ * nu_);
  values.contact_force.assign(static_cast<std::size_t>((N_ + 1) * nspheres_),
                              Vector3<Scalar>::Zero());
}

// ---------------------------------------------------------------- problem updates

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::set_initial_state(ConstRefVectorX<Scalar> q_init,
                                                       ConstRefVectorX<Scalar> v_init) {
  check_configuration(model_, q_init, "q_init");
  check_vector<Scalar>(v_init, nv_, "v_init");
  problem_.q_init = q_init;
  problem_.v_init = v_init;
  q_[0] = q_init;
  values_valid_ = derivatives_valid_ = factorization_valid_ = false;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::set_nominal(const Trajectory& q_nom, const Trajectory& v_nom) {
  CIMPC_CHECK_SIZE(static_cast<int>(q_nom.size()), N_ + 1, "q_nom (number of knots)");
  CIMPC_CHECK_SIZE(static_cast<int>(v_nom.size()), N_ + 1, "v_nom (number of knots)");
  for (int t = 0; t <= N_; ++t) {
    check_configuration(model_, q_nom[t], "q_nom");
    check_vector<Scalar>(v_nom[t], nv_, "v_nom");
    problem_.q_nom[t] = q_nom[t];
    problem_.v_nom[t] = v_nom[t];
  }
  values_valid_ = derivatives_valid_ = factorization_valid_ = false;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::check_trajectory(const Trajectory& q, const char* name) const {
  CIMPC_CHECK_SIZE(static_cast<int>(q.size()), N_ + 1, name);
  for (int t = 0; t <= N_; ++t) check_configuration(model_, q[t], name);
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::set_initial_guess(const Trajectory& q_guess) {
  check_trajectory(q_guess, "q_guess");
  for (int t = 1; t <= N_; ++t) q_[t] = q_guess[t];
  q_[0] = problem_.q_init;
  values_valid_ = derivatives_valid_ = factorization_valid_ = false;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::shift_warm_start() {
  for (int t = 0; t < N_; ++t) q_[t].swap(q_[t + 1]);
  q_[N_] = q_[N_ - 1];
  q_[0] = problem_.q_init;
  values_valid_ = derivatives_valid_ = factorization_valid_ = false;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::reset_solver_state() {
  radius_ = parameters_.trust_region_initial;
  D_.setOnes();
}

// ---------------------------------------------------------------- values

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_velocity(const VectorX<Scalar>& q_prev,
                                                   const VectorX<Scalar>& q, VectorX<Scalar>& v,
                                                   Matrix3<Scalar>* rot_v0,
                                                   Matrix3<Scalar>* rot_vm) {
  // v_t = (q_t ⊖ q_{t-1}) / dt with the exact log map (docs/method/idto.md#velocity-jacobians)
  difference(model_, q_prev, q, v);
  for (int j = 0; j < nfree_; ++j) {
    const Vector3<Scalar> phi = v.template segment<3>(free_iv_[j]);
    // d phi / d(left perturbation of q_t) = J_l^{-1}(phi); of q_{t-1}: -J_r^{-1}(phi)
    if (rot_v0) rot_v0[j] = internal::so3_left_jacobian_inverse<Scalar>(phi);
    if (rot_vm) rot_vm[j] = internal::so3_left_jacobian_inverse<Scalar>(Vector3<Scalar>(-phi));
  }
  v /= dt_;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_inverse_dynamics(const VectorX<Scalar>& q,
                                                           const VectorX<Scalar>& v,
                                                           const VectorX<Scalar>& a,
                                                           VectorX<Scalar>& tau,
                                                           Vector3<Scalar>* sphere_forces) {
  // tau = M a + C v - tau_g + D v - sum J_c^T f (all at the end of the interval)
  tau = rnea(model_, data_, q, v, a);
  tau.array() += model_.damping.array() * v.array();
  // rnea's forward pass left data_.X_WB, data_.J at q: the contact term reuses them
  if (has_contact_) add_contact_forces(data_, v, tau, nullptr, nullptr, sphere_forces);
}

template <typename Scalar>
bool TrajectoryOptimizerTpl<Scalar>::add_contact_forces(const DataTpl<Scalar>& data,
                                                        const VectorX<Scalar>& v,
                                                        VectorX<Scalar>& tau,
                                                        MatrixX<Scalar>* dtau_dq,
                                                        MatrixX<Scalar>* dtau_dv,
                                                        Vector3<Scalar>* sphere_forces) {
  // every robot sphere against every environment shape within the cutoff phi_max, at the
  // placements of `data` (forward kinematics at q already done)
  return add_contact_generalized_forces(model_, data, environment_, parameters_.contact, phi_max_,
                                        v, tau, contact_ws_, dtau_dq, dtau_dv, sphere_forces);
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::add_contact_derivatives(const DataTpl<Scalar>& data,
                                                             const VectorX<Scalar>& q,
                                                             const VectorX<Scalar>& v,
                                                             MatrixX<Scalar>& Dq,
                                                             MatrixX<Scalar>& Dv) {
  tau_c_p_.setZero();
  if (parameters_.contact_derivatives == ContactDerivativeMethod::kAnalytic) {
    // exact in q and v (docs/contact.md#into-generalized-coordinates)
    add_contact_forces(data, v, tau_c_p_, &Dq, &Dv, nullptr);
    return;
  }
  // exact in v; central differences in q over the DoFs that support a sphere in contact
  if (!add_contact_forces(data, v, tau_c_p_, nullptr, &Dv, nullptr)) return;  // no pair
  std::fill(active_dofs_.begin(), active_dofs_.end(), char(0));
  for (int s = 0; s < nspheres_; ++s) {
    const ContactSphereTpl<Scalar>& sphere = model_.contact_spheres[s];
    const Vector3<Scalar> c = data.X_WB[sphere.body].act_point(sphere.p_BC);
    if (calc_signed_distances(environment_, c, sphere.radius, phi_max_, pairs_) == 0) continue;
    for (int i = 0; i < nv_; ++i)
      if (model_.is_ancestor_or_self(model_.body_of_v[i], sphere.body)) active_dofs_[i] = 1;
  }
  const Scalar h = parameters_.finite_difference_step;
  for (int i = 0; i < nv_; ++i) {
    if (!active_dofs_[i]) continue;  // the contact term does not depend on this DoF
    dv_tmp_.setZero();
    dv_tmp_[i] = h;
    integrate(model_, q, dv_tmp_, q_c_pert_);
    forward_kinematics(model_, contact_data_, q_c_pert_);
    tau_c_p_.setZero();
    add_contact_forces(contact_data_, v, tau_c_p_, nullptr, nullptr, nullptr);
    dv_tmp_[i] = -h;
    integrate(model_, q, dv_tmp_, q_c_pert_);
    forward_kinematics(model_, contact_data_, q_c_pert_);
    tau_c_m_.setZero();
    add_contact_forces(contact_data_, v, tau_c_m_, nullptr, nullptr, nullptr);
    Dq.col(i) += (tau_c_p_ - tau_c_m_) / (Scalar(2) * h);
  }
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_values(const Trajectory& q, Values& values) {
  const Problem& p = problem_;
  values.v[0] = p.v_init;
  for (int t = 1; t <= N_; ++t) {
    calc_velocity(q[t - 1], q[t], values.v[t], nfree_ ? &values.rot_v0[t * nfree_] : nullptr,
                  nfree_ ? &values.rot_vm[t * nfree_] : nullptr);
  }
  for (int t = 0; t < N_; ++t) {
    values.a[t] = (values.v[t + 1] - values.v[t]) / dt_;
    calc_inverse_dynamics(q[t + 1], values.v[t + 1], values.a[t], values.tau[t],
                          nspheres_ ? &values.contact_force[(t + 1) * nspheres_] : nullptr);
  }
  // contact forces at knot 0 (reported only; they do not enter the cost)
  if (has_contact_) {
    w_tmp_.setZero();
    forward_kinematics(model_, contact_data_, q[0]);
    add_contact_forces(contact_data_, values.v[0], w_tmp_, nullptr, nullptr,
                       &values.contact_force[0]);
  }
  // tracking errors in the tangent space and their Jacobians J_l^{-1}
  for (int t = 0; t <= N_; ++t) {
    difference(model_, p.q_nom[t], q[t], values.e_q[t]);
    for (int j = 0; j < nfree_; ++j) {
      values.rot_q[t * nfree_ + j] = internal::so3_left_jacobian_inverse<Scalar>(
          Vector3<Scalar>(values.e_q[t].template segment<3>(free_iv_[j])));
    }
  }
  // cost
  Scalar cost(0);
  for (int t = 0; t < N_; ++t) {
    w_tmp_ = values.v[t] - p.v_nom[t];
    cost += dt_ * ((values.e_q[t].array().square() * p.Qq.array()).sum() +
                   (w_tmp_.array().square() * p.Qv.array()).sum() +
                   (values.tau[t].array().square() * p.R.array()).sum());
  }
  w_tmp_ = values.v[N_] - p.v_nom[N_];
  cost += (values.e_q[N_].array().square() * p.Qf_q.array()).sum() +
          (w_tmp_.array().square() * p.Qf_v.array()).sum();
  values.cost = cost;
  for (int t = 0; t < N_; ++t)
    for (int i = 0; i < nu_; ++i) values.h[t * nu_ + i] = values.tau[t][unactuated_[i]];
  values.merit = calc_merit(values);
}

template <typename Scalar>
Scalar TrajectoryOptimizerTpl<Scalar>::calc_merit(const Values& values) const {
  // phi = L + h^T lambda with lambda frozen at the current iterate
  // (docs/method/idto.md#merit-function)
  if (!has_constraints()) return values.cost;
  return values.cost + values.h.dot(lambda_);
}

// ---------------------------------------------------------------- tangent-map helpers

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::add_map_transpose_times(Scalar s, const Matrix3<Scalar>* rot,
                                                             const VectorX<Scalar>& x,
                                                             Eigen::Ref<VectorX<Scalar>> y) const {
  y += s * x;
  for (int j = 0; j < nfree_; ++j) {
    const int iv = free_iv_[j];
    const Vector3<Scalar> x3 = x.template segment<3>(iv);
    y.template segment<3>(iv) += s * (rot[j].transpose() * x3 - x3);
  }
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::add_map_gram(Scalar s1, const Matrix3<Scalar>* rot1, Scalar s2,
                                                  const Matrix3<Scalar>* rot2,
                                                  const VectorX<Scalar>& w,
                                                  MatrixX<Scalar>& H) const {
  const Scalar s = s1 * s2;
  H.diagonal() += s * w;
  for (int j = 0; j < nfree_; ++j) {
    const int iv = free_iv_[j];
    const Matrix3<Scalar> W3 = w.template segment<3>(iv).asDiagonal();
    const Matrix3<Scalar> R1 = rot1 ? rot1[j] : Matrix3<Scalar>::Identity();
    const Matrix3<Scalar> R2 = rot2 ? rot2[j] : Matrix3<Scalar>::Identity();
    H.template block<3, 3>(iv, iv) += s * (R1.transpose() * W3 * R2 - W3);
  }
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::right_multiply_map(const MatrixX<Scalar>& X, Scalar s,
                                                        const Matrix3<Scalar>* rot,
                                                        MatrixX<Scalar>& out,
                                                        bool accumulate) const {
  if (accumulate) {
    out += s * X;
  } else {
    out = s * X;
  }
  for (int j = 0; j < nfree_; ++j) {
    const int iv = free_iv_[j];
    const Matrix3<Scalar> delta = s * (rot[j] - Matrix3<Scalar>::Identity());
    out.middleCols(iv, 3).noalias() += X.middleCols(iv, 3) * delta;
  }
}

// ---------------------------------------------------------------- partials

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_partials(const Trajectory& q, const Values& values) {
  if (parameters_.derivatives == DerivativeMethod::kAnalytic) {
    calc_partials_analytic(q, values);
  } else {
    calc_partials_finite_differences(q, values);
  }
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_partials_analytic(const Trajectory& q,
                                                            const Values& values) {
  // chain rule with one ID derivative at (q_{t+1}, v_{t+1}, a_t)
  // (docs/method/idto.md#analytic-chain-rule):
  //   T+_t = Dq + (Dv + M/dt) V0_{t+1},  T0_t = (Dv + M/dt) V-_{t+1} - M/dt V0_t,
  //   T-_t = -M/dt V-_t,  with V0_t = Map(J_l^{-1}) / dt and V-_t = -Map(J_r^{-1}) / dt.
  const Scalar inv_dt = Scalar(1) / dt_;
  for (int t = 0; t < N_; ++t) {
    const int k = t + 1;
    compute_rnea_derivatives(model_, data_, q[k], values.v[k], values.a[t]);
    Dq_ = data_.dtau_dq;
    Dv_ = data_.dtau_dv;
    Dv_.diagonal() += model_.damping;
    // compute_rnea_derivatives left data_.X_WB, data_.J at q[k]
    if (has_contact_) add_contact_derivatives(data_, q[k], values.v[k], Dq_, Dv_);
    const MatrixX<Scalar>& M = data_.M;
    P_ = Dv_ + inv_dt * M;
    T_plus_[t] = Dq_;
    right_multiply_map(P_, inv_dt, rot_at(values.rot_v0, k), T_plus_[t], true);
    if (t >= 1) {
      right_multiply_map(P_, -inv_dt, rot_at(values.rot_vm, k), T_zero_[t], false);
      right_multiply_map(M, -inv_dt * inv_dt, rot_at(values.rot_v0, t), T_zero_[t], true);
    } else {
      T_zero_[t].setZero();
    }
    if (t >= 2) {
      right_multiply_map(M, inv_dt * inv_dt, rot_at(values.rot_vm, t), T_minus_[t], false);
    } else {
      T_minus_[t].setZero();
    }
  }
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_tau_local(int t, const VectorX<Scalar>& q_prev,
                                                    const VectorX<Scalar>& q,
                                                    const VectorX<Scalar>& q_next,
                                                    VectorX<Scalar>& tau) {
  // v_t, v_{t+1}, a_t and tau_t from the three knots they depend on
  if (t == 0) {
    v_a_ = problem_.v_init;
  } else {
    calc_velocity(q_prev, q, v_a_, nullptr, nullptr);
  }
  calc_velocity(q, q_next, v_b_, nullptr, nullptr);
  a_tmp_ = (v_b_ - v_a_) / dt_;
  calc_inverse_dynamics(q_next, v_b_, a_tmp_, tau);
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_partials_finite_differences(const Trajectory& q,
                                                                      const Values&) {
  // central differences of tau_t in the tangent space of q_{t-1}, q_t, q_{t+1}
  const Scalar h = parameters_.finite_difference_step;
  for (int t = 0; t < N_; ++t) {
    const VectorX<Scalar>& q_prev = t >= 1 ? q[t - 1] : q[t];
    for (int which = 0; which < 3; ++which) {
      const int s = t - 1 + which;  // knot perturbed
      MatrixX<Scalar>& T = which == 0 ? T_minus_[t] : (which == 1 ? T_zero_[t] : T_plus_[t]);
      if (s < 1) {
        T.setZero();
        continue;
      }
      for (int i = 0; i < nv_; ++i) {
        for (int sign = 0; sign < 2; ++sign) {
          dv_tmp_.setZero();
          dv_tmp_[i] = sign == 0 ? h : -h;
          integrate(model_, q[s], dv_tmp_, q_pert_);
          q_a_ = q_prev;
          q_b_ = q[t];
          q_c_ = q[t + 1];
          if (which == 0) q_a_ = q_pert_;
          if (which == 1) q_b_ = q_pert_;
          if (which == 2) q_c_ = q_pert_;
          calc_tau_local(t, q_a_, q_b_, q_c_, sign == 0 ? tau_p_ : tau_m_);
        }
        T.col(i) = (tau_p_ - tau_m_) / (Scalar(2) * h);
      }
    }
  }
}

// ---------------------------------------------------------------- assembly

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::assemble(const Values& values) {
  const Problem& p = problem_;
  const Scalar inv_dt = Scalar(1) / dt_;
  H_.set_zero();
  g_.setZero();
  // position tracking, knots 1..N: residual e_q[t], Jacobian Map(J_l^{-1}(e))
  for (int t = 1; t <= N_; ++t) {
    const bool terminal = t == N_;
    if (terminal) {
      w_tmp_ = Scalar(2) * p.Qf_q;
    } else {
      w_tmp_ = Scalar(2) * dt_ * p.Qq;
    }
    const Matrix3<Scalar>* E = rot_at(values.rot_q, t);
    dv_tmp_ = w_tmp_.cwiseProduct(values.e_q[t]);
    add_map_transpose_times(Scalar(1), E, dv_tmp_, g_.segment(t * nv_, nv_));
    add_map_gram(Scalar(1), E, Scalar(1), E, w_tmp_, H_.C(t));
  }
  // velocity tracking, knots 1..N: V0_t on q_t, V-_t on q_{t-1}
  for (int t = 1; t <= N_; ++t) {
    const bool terminal = t == N_;
    if (terminal) {
      w_tmp_ = Scalar(2) * p.Qf_v;
    } else {
      w_tmp_ = Scalar(2) * dt_ * p.Qv;
    }
    dv_tmp_ = w_tmp_.cwiseProduct(values.v[t] - p.v_nom[t]);
    const Matrix3<Scalar>* R0 = rot_at(values.rot_v0, t);
    const Matrix3<Scalar>* Rm = rot_at(values.rot_vm, t);
    add_map_transpose_times(inv_dt, R0, dv_tmp_, g_.segment(t * nv_, nv_));
    add_map_gram(inv_dt, R0, inv_dt, R0, w_tmp_, H_.C(t));
    if (t - 1 >= 1) {
      add_map_transpose_times(-inv_dt, Rm, dv_tmp_, g_.segment((t - 1) * nv_, nv_));
      add_map_gram(-inv_dt, Rm, -inv_dt, Rm, w_tmp_, H_.C(t - 1));
      add_map_gram(inv_dt, R0, -inv_dt, Rm, w_tmp_, H_.B(t));
    }
  }
  // generalized forces, t = 0..N-1: T+ on q_{t+1}, T0 on q_t, T- on q_{t-1}. With
  // U = sqrt(W) [T- T0 T+] (the blocks present at t), the six Hessian blocks of knot t are the
  // lower block triangle of U^T U: one symmetric rank-nv update of a (3 nv)^2 scratch instead
  // of six dense products (C blocks: lower triangle only, mirrored below).
  w_tmp_ = Scalar(2) * dt_ * p.R;
  sqrt_w_ = w_tmp_.cwiseSqrt();
  for (int t = 0; t < N_; ++t) {
    dv_tmp_ = w_tmp_.cwiseProduct(values.tau[t]);
    const MatrixX<Scalar>& Tp = T_plus_[t];
    const MatrixX<Scalar>& T0 = T_zero_[t];
    const MatrixX<Scalar>& Tm = T_minus_[t];
    g_.segment((t + 1) * nv_, nv_).noalias() += Tp.transpose() * dv_tmp_;
    if (t >= 1) g_.segment(t * nv_, nv_).noalias() += T0.transpose() * dv_tmp_;
    if (t >= 2) g_.segment((t - 1) * nv_, nv_).noalias() += Tm.transpose() * dv_tmp_;
    // blocks present: T- (t >= 2), T0 (t >= 1), T+; columns of U in that order
    const int nb = std::min(t, 2) + 1;
    const int first = t + 1 - (nb - 1);  // knot of the first present block
    int col = 0;
    if (t >= 2) {
      U_.middleCols(col, nv_).noalias() = sqrt_w_.asDiagonal() * Tm;
      col += nv_;
    }
    if (t >= 1) {
      U_.middleCols(col, nv_).noalias() = sqrt_w_.asDiagonal() * T0;
      col += nv_;
    }
    U_.middleCols(col, nv_).noalias() = sqrt_w_.asDiagonal() * Tp;
    const int w = nb * nv_;
    auto G = gram_.topLeftCorner(w, w);
    G.template triangularView<Eigen::Lower>().setZero();
    G.template selfadjointView<Eigen::Lower>().rankUpdate(U_.leftCols(w).transpose());
    for (int i = 0; i < nb; ++i) {
      const int ki = first + i;
      H_.C(ki).template triangularView<Eigen::Lower>() += G.block(i * nv_, i * nv_, nv_, nv_);
      if (i >= 1) H_.B(ki) += G.block(i * nv_, (i - 1) * nv_, nv_, nv_);
      if (i >= 2) H_.A(ki) += G.block(i * nv_, (i - 2) * nv_, nv_, nv_);
    }
  }
  // the C blocks got the torque terms in their lower triangles only: mirror them
  for (int t = 1; t <= N_; ++t) {
    H_.C(t).template triangularView<Eigen::StrictlyUpper>() = H_.C(t).transpose();
  }
  // frozen knot 0
  H_.C(0).setIdentity();
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_scaling() {
  // D_ii from diag(H); entries with H_ii <= 1 stay unscaled, block 0 has D = 1
  const bool adaptive = parameters_.scaling_method == ScalingMethod::kAdaptiveSqrt ||
                        parameters_.scaling_method == ScalingMethod::kAdaptiveDoubleSqrt;
  const bool double_sqrt = parameters_.scaling_method == ScalingMethod::kDoubleSqrt ||
                           parameters_.scaling_method == ScalingMethod::kAdaptiveDoubleSqrt;
  using std::pow;
  for (int t = 0; t <= N_; ++t) {
    for (int i = 0; i < nv_; ++i) {
      const int idx = t * nv_ + i;
      if (!parameters_.scaling || t == 0) {
        D_[idx] = Scalar(1);
        continue;
      }
      const Scalar Hii = H_.C(t)(i, i);
      Scalar d = Scalar(1);
      if (Hii > Scalar(1)) d = pow(Hii, double_sqrt ? Scalar(-0.25) : Scalar(-0.5));
      D_[idx] = std::min(adaptive ? D_[idx] : Scalar(1), d);
    }
  }
  // H~ = D H D block by block, g~ = D g
  for (int t = 0; t <= N_; ++t) {
    const auto Dt = D_.segment(t * nv_, nv_);
    H_scaled_.C(t) = Dt.asDiagonal() * H_.C(t) * Dt.asDiagonal();
    if (t >= 1) {
      H_scaled_.B(t) = Dt.asDiagonal() * H_.B(t) * D_.segment((t - 1) * nv_, nv_).asDiagonal();
    }
    if (t >= 2) {
      H_scaled_.A(t) = Dt.asDiagonal() * H_.A(t) * D_.segment((t - 2) * nv_, nv_).asDiagonal();
    }
  }
  g_scaled_ = D_.cwiseProduct(g_);
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::assemble_constraint_jacobian() {
  // row block r = tau_r[U]; columns r+1 (T+), r (T0, r >= 1), r-1 (T-, r >= 2); J~ = J D
  auto& J = *J_;
  for (int r = 0; r < N_; ++r) {
    for (int i = 0; i < nu_; ++i) {
      const int row = unactuated_[i];
      J.Jp(r).row(i) = T_plus_[r].row(row).cwiseProduct(D_.segment((r + 1) * nv_, nv_).transpose());
      J.Jt(r).row(i) = T_zero_[r].row(row).cwiseProduct(D_.segment(r * nv_, nv_).transpose());
      if (r >= 1) {
        J.Jm(r).row(i) =
            T_minus_[r].row(row).cwiseProduct(D_.segment((r - 1) * nv_, nv_).transpose());
      }
    }
  }
}

// ---------------------------------------------------------------- step

template <typename Scalar>
bool TrajectoryOptimizerTpl<Scalar>::calc_dogleg_step(Scalar radius) {
  using std::sqrt;
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  // Cauchy point along the (merit) gradient: p_U = -(g^T g / g^T H g) g
  H_scaled_.multiply(g_merit_, Hp_);
  const Scalar gg = g_merit_.squaredNorm();
  const Scalar gHg = g_merit_.dot(Hp_);
  const Scalar alpha = gHg > Scalar(0) ? gg / gHg : Scalar(0);
  p_cauchy_ = -alpha * g_merit_;
  const Scalar norm_u = p_cauchy_.norm();
  if (norm_u >= radius) {
    p_ = (radius / norm_u) * p_cauchy_;
    return true;
  }
  if (p_gn_.norm() <= radius) {
    p_ = p_gn_;
    return false;
  }
  // |p_U + s (p_H - p_U)| = Delta, computed relative to Delta for round-off
  p_ = (p_gn_ - p_cauchy_) / radius;
  const Scalar a = p_.squaredNorm();
  const Scalar b = Scalar(2) * (p_cauchy_ / radius).dot(p_);
  const Scalar c = (p_cauchy_ / radius).squaredNorm() - Scalar(1);
  Scalar s = a < eps ? -c / b : (-b + sqrt(b * b - Scalar(4) * a * c)) / (Scalar(2) * a);
  s = std::clamp(s, Scalar(0), Scalar(1));
  p_ = p_cauchy_ + s * (p_gn_ - p_cauchy_);
  return true;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::apply_step(const Trajectory& q, const VectorX<Scalar>& dq,
                                                Trajectory& q_out) const {
  q_out[0] = q[0];
  for (int t = 1; t <= N_; ++t) {
    integrate(model_, q[t], dq.segment(t * nv_, nv_), q_out[t]);
    if (nfree_ > 0) normalize(model_, q_out[t]);
  }
}

template <typename Scalar>
bool TrajectoryOptimizerTpl<Scalar>::check_convergence(Scalar cost_prev, Scalar cost_new,
                                                       Scalar g_dot_dq, Scalar step_norm,
                                                       Scalar q_norm) const {
  using std::abs;
  const Parameters& p = parameters_;
  const bool cost_ok =
      abs(cost_prev - cost_new) < p.cost_reduction_abs_tol + p.cost_reduction_rel_tol * cost_new;
  const bool gradient_ok = abs(g_dot_dq) < p.gradient_abs_tol + p.gradient_rel_tol * cost_prev;
  const bool step_ok = step_norm < p.step_abs_tol + p.step_rel_tol * q_norm;
  return cost_ok || gradient_ok || step_ok;
}

// ---------------------------------------------------------------- solve

template <typename Scalar>
ExitStatus TrajectoryOptimizerTpl<Scalar>::solve(Solution& solution, Stats& stats) {
  using std::abs;
  using std::isfinite;
  const auto solve_start = Clock::now();
  stats.iterations.clear();
  stats.iterations.reserve(static_cast<std::size_t>(parameters_.max_iterations));
  stats.status = ExitStatus::kMaxIterations;
  stats.reason = "iteration budget exhausted";
  lambda_.setZero();
  calc_values(q_, values_);
  values_valid_ = true;
  derivatives_valid_ = factorization_valid_ = false;
  stats.initial_cost = values_.cost;
  if (!isfinite(values_.cost)) {
    stats.status = ExitStatus::kNonFinite;
    stats.reason = "the cost of the initial guess is not finite";
  }
  const bool constrained = has_constraints();
  int k = 0;
  for (; k < parameters_.max_iterations && stats.status == ExitStatus::kMaxIterations; ++k) {
    const auto iteration_start = Clock::now();
    IterationStats it;
    it.iteration = k;
    it.cost = values_.cost;
    it.trust_region_radius = radius_;
    it.constraint_violation = nu_ > 0 ? values_.h.cwiseAbs().maxCoeff() : Scalar(0);

    // derivatives, gradient, Hessian, scaling, constraints: cached per iterate
    if (!derivatives_valid_) {
      auto start = Clock::now();
      calc_partials(q_, values_);
      it.time_derivatives_ms = internal::elapsed_ms(start);
      start = Clock::now();
      assemble(values_);
      calc_scaling();
      if (constrained) assemble_constraint_jacobian();
      it.time_assembly_ms = internal::elapsed_ms(start);
      derivatives_valid_ = true;
      if (!g_.allFinite()) {
        stats.status = ExitStatus::kNonFinite;
        stats.reason = "the gradient is not finite at the current iterate";
        it.time_total_ms = internal::elapsed_ms(iteration_start);
        stats.iterations.push_back(it);
        break;
      }
    }
    it.gradient_norm = g_.norm();

    // Gauss-Newton point (and multipliers): one factorization per iterate
    auto start = Clock::now();
    if (!factorization_valid_) {
      const Eigen::ComputationInfo info =
          constrained ? constrained_step_->compute(H_scaled_, *J_)
                      : hessian_solver_.compute_with_damping(H_scaled_);
      if (info != Eigen::Success) {
        stats.status = ExitStatus::kFactorizationFailed;
        stats.reason = constrained ? "the KKT factorization failed (even with damping)"
                                   : "the Hessian factorization failed (even with damping)";
        it.time_factorization_ms = internal::elapsed_ms(start);
        it.time_total_ms = internal::elapsed_ms(iteration_start);
        stats.iterations.push_back(it);
        break;
      }
      it.time_factorization_ms = internal::elapsed_ms(start);
      start = Clock::now();
      if (constrained) {
        constrained_step_->solve(g_scaled_, values_.h, p_gn_, lambda_);
        // merit gradient g~ + J~^T lambda; Hp_ as scratch
        J_->multiply_transpose(lambda_, Hp_);
        g_merit_ = g_scaled_ + Hp_;
        values_.merit = calc_merit(values_);
      } else {
        hessian_solver_.solve(g_scaled_, p_gn_);
        p_gn_ = -p_gn_;
        g_merit_ = g_scaled_;
      }
      factorization_valid_ = true;
    }

    bool accepted = false;
    if (parameters_.method == SolverMethod::kTrustRegion) {
      const bool boundary = calc_dogleg_step(radius_);
      // predicted decrease of the model, in scaled variables
      H_scaled_.multiply(p_, Hp_);
      const Scalar predicted = -g_merit_.dot(p_) - Scalar(0.5) * p_.dot(Hp_);
      dq_ = D_.cwiseProduct(p_);
      it.time_step_ms = internal::elapsed_ms(start);
      start = Clock::now();
      apply_step(q_, dq_, q_trial_);
      calc_values(q_trial_, trial_values_);
      trial_values_.merit = calc_merit(trial_values_);
      const Scalar actual = values_.merit - trial_values_.merit;
      internal::TrustStep<Scalar> step = internal::trust_step(actual, predicted, dt_);
      if (!isfinite(trial_values_.cost)) step = {-std::numeric_limits<Scalar>::infinity(), false};
      const Scalar rho = step.rho;
      it.trust_ratio = rho;
      it.step_norm = dq_.norm();
      accepted = step.accepted;
      // radius update (docs/method/idto.md#radius-update)
      if (rho < Scalar(0.25)) {
        radius_ = radius_ / Scalar(4);
      } else if (rho > Scalar(0.75) && boundary) {
        radius_ = std::min(Scalar(2) * radius_, parameters_.trust_region_max);
      }
    } else {
      // Armijo on L along the Gauss-Newton direction, unscaled (ignores constraints)
      dq_ = D_.cwiseProduct(p_gn_);
      const Scalar slope = g_.dot(dq_);
      it.time_step_ms = internal::elapsed_ms(start);
      start = Clock::now();
      Scalar alpha(1);
      for (int ls = 0; ls < parameters_.max_linesearch_iterations; ++ls) {
        p_ = alpha * dq_;
        apply_step(q_, p_, q_trial_);
        calc_values(q_trial_, trial_values_);
        if (isfinite(trial_values_.cost) &&
            trial_values_.cost <= values_.cost + parameters_.armijo_c * alpha * slope) {
          accepted = true;
          break;
        }
        alpha *= Scalar(0.8);
      }
      it.trust_ratio = Scalar(accepted ? 1 : 0);
      it.step_norm = alpha * dq_.norm();
      dq_ = p_;
      if (!accepted) {
        stats.status = ExitStatus::kLinesearchFailed;
        stats.reason = "Armijo line search found no sufficient decrease";
      }
    }

    if (accepted) {
      const Scalar cost_prev = values_.cost;
      std::swap(q_, q_trial_);
      std::swap(values_, trial_values_);
      derivatives_valid_ = factorization_valid_ = false;
      if (parameters_.check_convergence) {
        Scalar q_norm(0);
        for (int t = 0; t <= N_; ++t) q_norm += q_[t].squaredNorm();
        using std::sqrt;
        if (check_convergence(cost_prev, values_.cost, g_.dot(dq_), it.step_norm, sqrt(q_norm))) {
          stats.status = ExitStatus::kConverged;
          stats.reason = "a convergence criterion was met";
        }
      }
    }
    it.accepted = accepted;
    it.time_other_ms = internal::elapsed_ms(start);
    it.time_total_ms = internal::elapsed_ms(iteration_start);
    stats.iterations.push_back(it);
  }
  stats.num_iterations = static_cast<int>(stats.iterations.size());
  stats.final_cost = values_.cost;
  stats.max_constraint_violation = nu_ > 0 ? values_.h.cwiseAbs().maxCoeff() : Scalar(0);
  fill_solution(solution);
  stats.solve_time_ms = internal::elapsed_ms(solve_start);
  return stats.status;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::fill_solution(Solution& solution) const {
  solution.q.resize(N_ + 1);
  solution.v.resize(N_ + 1);
  solution.tau.resize(N_);
  for (int t = 0; t <= N_; ++t) {
    solution.q[t] = q_[t];
    solution.v[t] = values_.v[t];
    if (t < N_) solution.tau[t] = values_.tau[t];
  }
  solution.contact_forces.resize(N_ + 1);
  for (int t = 0; t <= N_; ++t) {
    solution.contact_forces[t].resize(nspheres_);
    for (int s = 0; s < nspheres_; ++s)
      solution.contact_forces[t][s] = values_.contact_force[t * nspheres_ + s];
  }
  solution.cost = values_.cost;
}

// ---------------------------------------------------------------- evaluation API

template <typename Scalar>
Scalar TrajectoryOptimizerTpl<Scalar>::calc_cost(const Trajectory& q) {
  check_trajectory(q, "q");
  calc_values(q, trial_values_);
  values_valid_ = false;
  return trial_values_.cost;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_gradient_and_hessian(const Trajectory& q,
                                                               VectorX<Scalar>& g, Hessian& H) {
  check_trajectory(q, "q");
  calc_values(q, trial_values_);
  calc_partials(q, trial_values_);
  assemble(trial_values_);
  g = g_;
  H = H_;
  values_valid_ = derivatives_valid_ = factorization_valid_ = false;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_residuals(const Trajectory& q, VectorX<Scalar>& r) {
  // sqrt(2 dt Q) blocks for t = 0..N-1, then the terminal ones
  using std::sqrt;
  check_trajectory(q, "q");
  calc_values(q, trial_values_);
  values_valid_ = false;
  const Problem& p = problem_;
  r.resize(num_residuals());
  int row = 0;
  const auto put = [&](const VectorX<Scalar>& x, const VectorX<Scalar>& w, Scalar factor) {
    r.segment(row, nv_) = (factor * w).cwiseSqrt().cwiseProduct(x);
    row += nv_;
  };
  const Scalar running = Scalar(2) * dt_;
  for (int t = 0; t < N_; ++t) {
    put(trial_values_.e_q[t], p.Qq, running);
    put(VectorX<Scalar>(trial_values_.v[t] - p.v_nom[t]), p.Qv, running);
    put(trial_values_.tau[t], p.R, running);
  }
  put(trial_values_.e_q[N_], p.Qf_q, Scalar(2));
  put(VectorX<Scalar>(trial_values_.v[N_] - p.v_nom[N_]), p.Qf_v, Scalar(2));
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_tau_partials(const Trajectory& q, Trajectory& tau,
                                                       std::vector<MatrixX<Scalar>>& T_plus,
                                                       std::vector<MatrixX<Scalar>>& T_zero,
                                                       std::vector<MatrixX<Scalar>>& T_minus) {
  check_trajectory(q, "q");
  calc_values(q, trial_values_);
  calc_partials(q, trial_values_);
  tau = trial_values_.tau;
  T_plus = T_plus_;
  T_zero = T_zero_;
  T_minus = T_minus_;
  values_valid_ = derivatives_valid_ = factorization_valid_ = false;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_constraints(const Trajectory& q, VectorX<Scalar>& h) {
  check_trajectory(q, "q");
  calc_values(q, trial_values_);
  values_valid_ = false;
  h = trial_values_.h;
}

}  // namespace cimpc::idto
