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
    // series of the expression below, 1/12 + th^2/720; summed in place so that an autodiff
    // scalar never adds a constant's empty derivatives inside an expression
    coef = theta2 / Scalar(720);
    coef += Scalar(1.0 / 12.0);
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
      phi_max_(0),
      N_(problem.num_steps),
      nq_(model.nq),
      nv_(model.nv),
      nu_(0),
      nfree_(0),
      h_min_(0) {
  problem_.validate(model_);
  h_.assign(static_cast<std::size_t>(N_) + 1, Scalar(0));
  inv_h_ = h_;
  for (int t = 1; t <= N_; ++t) {
    h_[t] = problem_.interval(t);
    inv_h_[t] = Scalar(1) / h_[t];
    h_min_ = t == 1 ? h_[t] : std::min(h_min_, h_[t]);
  }
  w_.assign(static_cast<std::size_t>(N_), Scalar(0));
  for (int t = 0; t < N_; ++t)
    w_[t] = problem_.running_weights.empty() ? h_[t + 1] : Scalar(h_[t + 1] * problem_.running_weights[t]);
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
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::allocate(Workspace& ws) const {
  const int n = N_ + 1;
  ws.pairs.reserve(static_cast<std::size_t>(environment_.num_shapes()));
  ws.tau_c_p = VectorX<Scalar>::Zero(nv_);
  ws.tau_c_m = ws.tau_c_p;
  ws.q_c_pert = problem_.q_init;
  ws.active_dofs.assign(static_cast<std::size_t>(nv_), 0);
  ws.q_trial.assign(n, problem_.q_init);
  allocate_values(ws.values);
  allocate_values(ws.trial_values);
  const MatrixX<Scalar> zero = MatrixX<Scalar>::Zero(nv_, nv_);
  ws.T_plus.assign(N_, zero);
  ws.T_zero.assign(N_, zero);
  ws.T_minus.assign(N_, zero);
  ws.Dq = zero;
  ws.Dv = zero;
  ws.P = zero;
  ws.U = MatrixX<Scalar>::Zero(nv_, 3 * nv_);
  ws.gram = MatrixX<Scalar>::Zero(3 * nv_, 3 * nv_);
  ws.sqrt_w = VectorX<Scalar>::Zero(nv_);
  ws.g = VectorX<Scalar>::Zero(n * nv_);
  ws.g_scaled = ws.g;
  ws.g_merit = ws.g;
  ws.p_gn = ws.g;
  ws.p_cauchy = ws.g;
  ws.p = ws.g;
  ws.Hp = ws.g;
  ws.dq = ws.g;
  ws.lambda = VectorX<Scalar>::Zero(N_ * nu_);
  if (has_constraints()) {
    ws.J.emplace(N_, nu_, n, nv_);
    ws.constrained_step.emplace(n, nv_, N_, nu_);
  }
  ws.v_a = VectorX<Scalar>::Zero(nv_);
  ws.v_b = ws.v_a;
  ws.a_tmp = ws.v_a;
  ws.tau_p = ws.v_a;
  ws.tau_m = ws.v_a;
  ws.w_tmp = ws.v_a;
  ws.dv_tmp = ws.v_a;
  ws.q_a = problem_.q_init;
  ws.q_b = ws.q_a;
  ws.q_c = ws.q_a;
  ws.q_pert = ws.q_a;
  ws.derivatives_valid = ws.factorization_valid = false;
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
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::set_environment(const EnvironmentTpl<Scalar>& environment) {
  CIMPC_CHECK_AS(ConfigError,
                 environment.half_spaces.size() == environment_.half_spaces.size() &&
                     environment.boxes.size() == environment_.boxes.size() &&
                     environment.spheres.size() == environment_.spheres.size(),
                 "set_environment: the environment must keep its shape counts ("
                     << environment_.half_spaces.size() << " half-spaces, " << environment_.boxes.size()
                     << " boxes, " << environment_.spheres.size() << " spheres), got "
                     << environment.half_spaces.size() << ", " << environment.boxes.size() << ", "
                     << environment.spheres.size());
  environment.validate();
  environment_.half_spaces = environment.half_spaces;
  environment_.boxes = environment.boxes;
  environment_.spheres = environment.spheres;
}

// ---------------------------------------------------------------- state

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::check_trajectory(const Trajectory& q, const char* name) const {
  CIMPC_CHECK_SIZE(static_cast<int>(q.size()), N_ + 1, name);
  for (int t = 0; t <= N_; ++t) check_configuration(model_, q[t], name);
}

template <typename Scalar>
typename TrajectoryOptimizerTpl<Scalar>::State TrajectoryOptimizerTpl<Scalar>::make_state() const {
  State state(model_, environment_.num_shapes(), N_);
  state.num_steps_ = N_;
  state.nq_ = nq_;
  state.nv_ = nv_;
  state.num_constraints_ = has_constraints() ? N_ * nu_ : 0;
  state.num_spheres_ = nspheres_;
  state.warm_start_.q.assign(N_ + 1, problem_.q_init);
  state.warm_start_.trust_region_radius = parameters_.trust_region_initial;
  state.warm_start_.scaling = VectorX<Scalar>::Ones((N_ + 1) * nv_);
  allocate(state.workspace_);
  return state;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::check_state(const State& state) const {
  CIMPC_CHECK_AS(LogicError,
                 state.num_steps_ == N_ && state.nq_ == nq_ && state.nv_ == nv_ &&
                     state.num_constraints_ == (has_constraints() ? N_ * nu_ : 0) &&
                     state.num_spheres_ == nspheres_,
                 "TrajectoryOptimizer: the state was made by an optimizer of other sizes (N = " +
                     std::to_string(state.num_steps_) + ", nv = " + std::to_string(state.nv_) +
                     "; this one has N = " + std::to_string(N_) + ", nv = " +
                     std::to_string(nv_) + "): use make_state()");
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::set_initial_guess(State& state,
                                                       const Trajectory& q_guess) const {
  check_state(state);
  check_trajectory(q_guess, "q_guess");
  Trajectory& q = state.warm_start_.q;
  for (int t = 1; t <= N_; ++t) q[t] = q_guess[t];
  q[0] = problem_.q_init;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::set_warm_start(State& state,
                                                    const WarmStart& warm_start) const {
  check_state(state);
  check_trajectory(warm_start.q, "warm_start.q");
  const double radius = value_of(warm_start.trust_region_radius);
  CIMPC_CHECK_AS(ConfigError, std::isfinite(radius) && radius > 0.0,
                 "TrajectoryOptimizer: warm_start.trust_region_radius = "
                     << radius << ", must be > 0 and finite");
  CIMPC_CHECK_SIZE(warm_start.scaling.size(), (N_ + 1) * nv_, "warm_start.scaling");
  for (Eigen::Index i = 0; i < warm_start.scaling.size(); ++i) {
    const double d = value_of(warm_start.scaling[i]);
    CIMPC_CHECK_AS(ConfigError, std::isfinite(d) && d > 0.0,
                   "TrajectoryOptimizer: warm_start.scaling[" << i << "] = " << d
                                                              << ", must be > 0 and finite");
  }
  state.warm_start_ = warm_start;
  state.warm_start_.q[0] = problem_.q_init;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::shift_warm_start(State& state) const {
  check_state(state);
  for (int t = 2; t <= N_; ++t) {
    CIMPC_CHECK_AS(ConfigError, h_[t] == h_[1],
                   "TrajectoryOptimizer::shift_warm_start: the knots are spaced unevenly, so a shift by one "
                   "knot is no fixed time; interpolate the last plan at the new knot times instead");
  }
  state.warm_start_.shift();
  state.warm_start_.q[0] = problem_.q_init;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::reset_solver_state(State& state) const {
  check_state(state);
  state.warm_start_.trust_region_radius = parameters_.trust_region_initial;
  state.warm_start_.scaling.setOnes();
}

// ---------------------------------------------------------------- values

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_velocity(const VectorX<Scalar>& q_prev,
                                                   const VectorX<Scalar>& q, const Scalar& h,
                                                   VectorX<Scalar>& v,
                                                   Matrix3<Scalar>* rot_v0,
                                                   Matrix3<Scalar>* rot_vm) const {
  // v_t = (q_t ⊖ q_{t-1}) / h_t with the exact log map (docs/method/idto.md#velocity-jacobians)
  difference(model_, q_prev, q, v);
  for (int j = 0; j < nfree_; ++j) {
    const Vector3<Scalar> phi = v.template segment<3>(free_iv_[j]);
    // d phi / d(left perturbation of q_t) = J_l^{-1}(phi); of q_{t-1}: -J_r^{-1}(phi)
    if (rot_v0) rot_v0[j] = internal::so3_left_jacobian_inverse<Scalar>(phi);
    if (rot_vm) rot_vm[j] = internal::so3_left_jacobian_inverse<Scalar>(Vector3<Scalar>(-phi));
  }
  v /= h;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_inverse_dynamics(Workspace& ws,
                                                           const VectorX<Scalar>& q,
                                                           const VectorX<Scalar>& v,
                                                           const VectorX<Scalar>& a,
                                                           VectorX<Scalar>& tau,
                                                           Vector3<Scalar>* sphere_forces) const {
  // tau = M a + C v - tau_g + D v - sum J_c^T f (all at the end of the interval)
  tau = rnea(model_, ws.data, q, v, a);
  tau.array() += model_.damping.array() * v.array();
  // rnea's forward pass left ws.data.X_WB, ws.data.J at q: the contact term reuses them
  if (has_contact_) add_contact_forces(ws, ws.data, v, tau, nullptr, nullptr, sphere_forces);
}

template <typename Scalar>
bool TrajectoryOptimizerTpl<Scalar>::add_contact_forces(Workspace& ws,
                                                        const DataTpl<Scalar>& data,
                                                        const VectorX<Scalar>& v,
                                                        VectorX<Scalar>& tau,
                                                        MatrixX<Scalar>* dtau_dq,
                                                        MatrixX<Scalar>* dtau_dv,
                                                        Vector3<Scalar>* sphere_forces) const {
  // every robot sphere against every environment shape within the cutoff phi_max, at the
  // placements of `data` (forward kinematics at q already done)
  return add_contact_generalized_forces(model_, data, environment_, parameters_.contact, phi_max_,
                                        v, tau, ws.contact, dtau_dq, dtau_dv, sphere_forces);
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::add_contact_derivatives(Workspace& ws,
                                                             const VectorX<Scalar>& q,
                                                             const VectorX<Scalar>& v,
                                                             MatrixX<Scalar>& Dq,
                                                             MatrixX<Scalar>& Dv) const {
  const DataTpl<Scalar>& data = ws.data;
  ws.tau_c_p.setZero();
  if (parameters_.contact_derivatives == ContactDerivativeMethod::kAnalytic) {
    // exact in q and v (docs/contact.md#into-generalized-coordinates)
    add_contact_forces(ws, data, v, ws.tau_c_p, &Dq, &Dv, nullptr);
    return;
  }
  // exact in v; central differences in q over the DoFs that support a sphere in contact
  if (!add_contact_forces(ws, data, v, ws.tau_c_p, nullptr, &Dv, nullptr)) return;  // no pair
  std::fill(ws.active_dofs.begin(), ws.active_dofs.end(), char(0));
  for (int s = 0; s < nspheres_; ++s) {
    const ContactSphereTpl<Scalar>& sphere = model_.contact_spheres[s];
    const Vector3<Scalar> c = data.X_WB[sphere.body].act_point(sphere.p_BC);
    if (calc_signed_distances(environment_, c, sphere.radius, phi_max_, ws.pairs) == 0) continue;
    for (int i = 0; i < nv_; ++i)
      if (model_.is_ancestor_or_self(model_.body_of_v[i], sphere.body)) ws.active_dofs[i] = 1;
  }
  const Scalar h = parameters_.finite_difference_step;
  for (int i = 0; i < nv_; ++i) {
    if (!ws.active_dofs[i]) continue;  // the contact term does not depend on this DoF
    ws.dv_tmp.setZero();
    ws.dv_tmp[i] = h;
    integrate(model_, q, ws.dv_tmp, ws.q_c_pert);
    forward_kinematics(model_, ws.contact_data, ws.q_c_pert);
    ws.tau_c_p.setZero();
    add_contact_forces(ws, ws.contact_data, v, ws.tau_c_p, nullptr, nullptr, nullptr);
    ws.dv_tmp[i] = -h;
    integrate(model_, q, ws.dv_tmp, ws.q_c_pert);
    forward_kinematics(model_, ws.contact_data, ws.q_c_pert);
    ws.tau_c_m.setZero();
    add_contact_forces(ws, ws.contact_data, v, ws.tau_c_m, nullptr, nullptr, nullptr);
    Dq.col(i) += (ws.tau_c_p - ws.tau_c_m) / (Scalar(2) * h);
  }
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_values(Workspace& ws, const Trajectory& q,
                                                 Values& values) const {
  const Problem& p = problem_;
  values.v[0] = p.v_init;
  for (int t = 1; t <= N_; ++t) {
    calc_velocity(q[t - 1], q[t], h_[t], values.v[t], nfree_ ? &values.rot_v0[t * nfree_] : nullptr,
                  nfree_ ? &values.rot_vm[t * nfree_] : nullptr);
  }
  for (int t = 0; t < N_; ++t) {
    values.a[t] = (values.v[t + 1] - values.v[t]) / h_[t + 1];
    calc_inverse_dynamics(ws, q[t + 1], values.v[t + 1], values.a[t], values.tau[t],
                          nspheres_ ? &values.contact_force[(t + 1) * nspheres_] : nullptr);
  }
  // contact forces at knot 0 (reported only; they do not enter the cost)
  if (has_contact_) {
    ws.w_tmp.setZero();
    forward_kinematics(model_, ws.contact_data, q[0]);
    add_contact_forces(ws, ws.contact_data, values.v[0], ws.w_tmp, nullptr, nullptr,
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
    ws.w_tmp = values.v[t] - p.v_nom[t];
    cost += w_[t] * ((values.e_q[t].array().square() * p.Qq.array()).sum() +
                   (ws.w_tmp.array().square() * p.Qv.array()).sum() +
                   (values.tau[t].array().square() * p.R.array()).sum());
  }
  ws.w_tmp = values.v[N_] - p.v_nom[N_];
  cost += (values.e_q[N_].array().square() * p.Qf_q.array()).sum() +
          (ws.w_tmp.array().square() * p.Qf_v.array()).sum();
  values.cost = cost;
  for (int t = 0; t < N_; ++t)
    for (int i = 0; i < nu_; ++i) values.h[t * nu_ + i] = values.tau[t][unactuated_[i]];
  values.merit = calc_merit(values, ws.lambda);
}

template <typename Scalar>
Scalar TrajectoryOptimizerTpl<Scalar>::calc_merit(const Values& values,
                                                  const VectorX<Scalar>& lambda) const {
  // phi = L + h^T lambda with lambda frozen at the current iterate
  // (docs/method/idto.md#merit-function)
  if (!has_constraints()) return values.cost;
  return values.cost + values.h.dot(lambda);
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
void TrajectoryOptimizerTpl<Scalar>::calc_partials(Workspace& ws, const Trajectory& q,
                                                   const Values& values) const {
  if (parameters_.derivatives == DerivativeMethod::kAnalytic) {
    calc_partials_analytic(ws, q, values);
  } else {
    calc_partials_finite_differences(ws, q);
  }
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_partials_analytic(Workspace& ws, const Trajectory& q,
                                                            const Values& values) const {
  // chain rule with one ID derivative at (q_{t+1}, v_{t+1}, a_t)
  // (docs/method/idto.md#analytic-chain-rule):
  //   T+_t = Dq + (Dv + M/h_{t+1}) V0_{t+1},  T0_t = (Dv + M/h_{t+1}) V-_{t+1} - M/h_{t+1} V0_t,
  //   T-_t = -M/h_{t+1} V-_t,  with V0_t = Map(J_l^{-1}) / h_t and V-_t = -Map(J_r^{-1}) / h_t.
  for (int t = 0; t < N_; ++t) {
    const int k = t + 1;
    const Scalar inv_dt = inv_h_[k];
    compute_rnea_derivatives(model_, ws.data, q[k], values.v[k], values.a[t]);
    ws.Dq = ws.data.dtau_dq;
    ws.Dv = ws.data.dtau_dv;
    ws.Dv.diagonal() += model_.damping;
    // compute_rnea_derivatives left ws.data.X_WB, ws.data.J at q[k]
    if (has_contact_) add_contact_derivatives(ws, q[k], values.v[k], ws.Dq, ws.Dv);
    const MatrixX<Scalar>& M = ws.data.M;
    ws.P = ws.Dv + inv_dt * M;
    ws.T_plus[t] = ws.Dq;
    right_multiply_map(ws.P, inv_dt, rot_at(values.rot_v0, k), ws.T_plus[t], true);
    if (t >= 1) {
      right_multiply_map(ws.P, -inv_dt, rot_at(values.rot_vm, k), ws.T_zero[t], false);
      right_multiply_map(M, -inv_dt * inv_h_[t], rot_at(values.rot_v0, t), ws.T_zero[t], true);
    } else {
      ws.T_zero[t].setZero();
    }
    if (t >= 2) {
      right_multiply_map(M, inv_dt * inv_h_[t], rot_at(values.rot_vm, t), ws.T_minus[t], false);
    } else {
      ws.T_minus[t].setZero();
    }
  }
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_tau_local(Workspace& ws, int t,
                                                    const VectorX<Scalar>& q_prev,
                                                    const VectorX<Scalar>& q,
                                                    const VectorX<Scalar>& q_next,
                                                    VectorX<Scalar>& tau) const {
  // v_t, v_{t+1}, a_t and tau_t from the three knots they depend on
  if (t == 0) {
    ws.v_a = problem_.v_init;
  } else {
    calc_velocity(q_prev, q, h_[t], ws.v_a, nullptr, nullptr);
  }
  calc_velocity(q, q_next, h_[t + 1], ws.v_b, nullptr, nullptr);
  ws.a_tmp = (ws.v_b - ws.v_a) / h_[t + 1];
  calc_inverse_dynamics(ws, q_next, ws.v_b, ws.a_tmp, tau);
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_partials_finite_differences(Workspace& ws,
                                                                      const Trajectory& q) const {
  // central differences of tau_t in the tangent space of q_{t-1}, q_t, q_{t+1}
  const Scalar h = parameters_.finite_difference_step;
  for (int t = 0; t < N_; ++t) {
    const VectorX<Scalar>& q_prev = t >= 1 ? q[t - 1] : q[t];
    for (int which = 0; which < 3; ++which) {
      const int s = t - 1 + which;  // knot perturbed
      MatrixX<Scalar>& T = which == 0 ? ws.T_minus[t] : (which == 1 ? ws.T_zero[t] : ws.T_plus[t]);
      if (s < 1) {
        T.setZero();
        continue;
      }
      for (int i = 0; i < nv_; ++i) {
        for (int sign = 0; sign < 2; ++sign) {
          ws.dv_tmp.setZero();
          ws.dv_tmp[i] = sign == 0 ? h : -h;
          integrate(model_, q[s], ws.dv_tmp, ws.q_pert);
          ws.q_a = q_prev;
          ws.q_b = q[t];
          ws.q_c = q[t + 1];
          if (which == 0) ws.q_a = ws.q_pert;
          if (which == 1) ws.q_b = ws.q_pert;
          if (which == 2) ws.q_c = ws.q_pert;
          calc_tau_local(ws, t, ws.q_a, ws.q_b, ws.q_c, sign == 0 ? ws.tau_p : ws.tau_m);
        }
        T.col(i) = (ws.tau_p - ws.tau_m) / (Scalar(2) * h);
      }
    }
  }
}

// ---------------------------------------------------------------- assembly

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::assemble(Workspace& ws, const Values& values) const {
  const Problem& p = problem_;
  ws.H.set_zero();
  ws.g.setZero();
  // position tracking, knots 1..N: residual e_q[t], Jacobian Map(J_l^{-1}(e))
  for (int t = 1; t <= N_; ++t) {
    const bool terminal = t == N_;
    if (terminal) {
      ws.w_tmp = Scalar(2) * p.Qf_q;
    } else {
      ws.w_tmp = Scalar(2) * w_[t] * p.Qq;
    }
    const Matrix3<Scalar>* E = rot_at(values.rot_q, t);
    ws.dv_tmp = ws.w_tmp.cwiseProduct(values.e_q[t]);
    add_map_transpose_times(Scalar(1), E, ws.dv_tmp, ws.g.segment(t * nv_, nv_));
    add_map_gram(Scalar(1), E, Scalar(1), E, ws.w_tmp, ws.H.C(t));
  }
  // velocity tracking, knots 1..N: V0_t on q_t, V-_t on q_{t-1}
  for (int t = 1; t <= N_; ++t) {
    const bool terminal = t == N_;
    if (terminal) {
      ws.w_tmp = Scalar(2) * p.Qf_v;
    } else {
      ws.w_tmp = Scalar(2) * w_[t] * p.Qv;
    }
    const Scalar inv_dt = inv_h_[t];
    ws.dv_tmp = ws.w_tmp.cwiseProduct(values.v[t] - p.v_nom[t]);
    const Matrix3<Scalar>* R0 = rot_at(values.rot_v0, t);
    const Matrix3<Scalar>* Rm = rot_at(values.rot_vm, t);
    add_map_transpose_times(inv_dt, R0, ws.dv_tmp, ws.g.segment(t * nv_, nv_));
    add_map_gram(inv_dt, R0, inv_dt, R0, ws.w_tmp, ws.H.C(t));
    if (t - 1 >= 1) {
      add_map_transpose_times(-inv_dt, Rm, ws.dv_tmp, ws.g.segment((t - 1) * nv_, nv_));
      add_map_gram(-inv_dt, Rm, -inv_dt, Rm, ws.w_tmp, ws.H.C(t - 1));
      add_map_gram(inv_dt, R0, -inv_dt, Rm, ws.w_tmp, ws.H.B(t));
    }
  }
  // generalized forces, t = 0..N-1: T+ on q_{t+1}, T0 on q_t, T- on q_{t-1}. With
  // U = sqrt(W) [T- T0 T+] (the blocks present at t), the six Hessian blocks of knot t are the
  // lower block triangle of U^T U: one symmetric rank-nv update of a (3 nv)^2 scratch instead
  // of six dense products (C blocks: lower triangle only, mirrored below).
  for (int t = 0; t < N_; ++t) {
    if (t == 0 || w_[t] != w_[t - 1]) {  // the weight 2 w_t R and its square root
      ws.w_tmp = Scalar(2) * w_[t] * p.R;
      ws.sqrt_w = ws.w_tmp.cwiseSqrt();
    }
    ws.dv_tmp = ws.w_tmp.cwiseProduct(values.tau[t]);
    const MatrixX<Scalar>& Tp = ws.T_plus[t];
    const MatrixX<Scalar>& T0 = ws.T_zero[t];
    const MatrixX<Scalar>& Tm = ws.T_minus[t];
    ws.g.segment((t + 1) * nv_, nv_).noalias() += Tp.transpose() * ws.dv_tmp;
    if (t >= 1) ws.g.segment(t * nv_, nv_).noalias() += T0.transpose() * ws.dv_tmp;
    if (t >= 2) ws.g.segment((t - 1) * nv_, nv_).noalias() += Tm.transpose() * ws.dv_tmp;
    // blocks present: T- (t >= 2), T0 (t >= 1), T+; columns of U in that order
    const int nb = std::min(t, 2) + 1;
    const int first = t + 1 - (nb - 1);  // knot of the first present block
    int col = 0;
    if (t >= 2) {
      ws.U.middleCols(col, nv_).noalias() = ws.sqrt_w.asDiagonal() * Tm;
      col += nv_;
    }
    if (t >= 1) {
      ws.U.middleCols(col, nv_).noalias() = ws.sqrt_w.asDiagonal() * T0;
      col += nv_;
    }
    ws.U.middleCols(col, nv_).noalias() = ws.sqrt_w.asDiagonal() * Tp;
    const int w = nb * nv_;
    auto G = ws.gram.topLeftCorner(w, w);
    G.template triangularView<Eigen::Lower>().setZero();
    G.template selfadjointView<Eigen::Lower>().rankUpdate(ws.U.leftCols(w).transpose());
    for (int i = 0; i < nb; ++i) {
      const int ki = first + i;
      ws.H.C(ki).template triangularView<Eigen::Lower>() += G.block(i * nv_, i * nv_, nv_, nv_);
      if (i >= 1) ws.H.B(ki) += G.block(i * nv_, (i - 1) * nv_, nv_, nv_);
      if (i >= 2) ws.H.A(ki) += G.block(i * nv_, (i - 2) * nv_, nv_, nv_);
    }
  }
  // the C blocks got the torque terms in their lower triangles only: mirror them
  for (int t = 1; t <= N_; ++t) {
    ws.H.C(t).template triangularView<Eigen::StrictlyUpper>() = ws.H.C(t).transpose();
  }
  // frozen knot 0
  ws.H.C(0).setIdentity();
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_scaling(Workspace& ws, VectorX<Scalar>& D) const {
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
        D[idx] = Scalar(1);
        continue;
      }
      const Scalar Hii = ws.H.C(t)(i, i);
      Scalar d = Scalar(1);
      if (Hii > Scalar(1)) d = pow(Hii, double_sqrt ? Scalar(-0.25) : Scalar(-0.5));
      D[idx] = std::min(adaptive ? D[idx] : Scalar(1), d);
    }
  }
  // H~ = D H D block by block, g~ = D g
  for (int t = 0; t <= N_; ++t) {
    const auto Dt = D.segment(t * nv_, nv_);
    ws.H_scaled.C(t) = Dt.asDiagonal() * ws.H.C(t) * Dt.asDiagonal();
    if (t >= 1) {
      ws.H_scaled.B(t) = Dt.asDiagonal() * ws.H.B(t) * D.segment((t - 1) * nv_, nv_).asDiagonal();
    }
    if (t >= 2) {
      ws.H_scaled.A(t) = Dt.asDiagonal() * ws.H.A(t) * D.segment((t - 2) * nv_, nv_).asDiagonal();
    }
  }
  ws.g_scaled = D.cwiseProduct(ws.g);
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::assemble_constraint_jacobian(Workspace& ws,
                                                                  const VectorX<Scalar>& D) const {
  // row block r = tau_r[U]; columns r+1 (T+), r (T0, r >= 1), r-1 (T-, r >= 2); J~ = J D
  auto& J = *ws.J;
  for (int r = 0; r < N_; ++r) {
    for (int i = 0; i < nu_; ++i) {
      const int row = unactuated_[i];
      J.Jp(r).row(i) = ws.T_plus[r].row(row).cwiseProduct(D.segment((r + 1) * nv_, nv_).transpose());
      J.Jt(r).row(i) = ws.T_zero[r].row(row).cwiseProduct(D.segment(r * nv_, nv_).transpose());
      if (r >= 1) {
        J.Jm(r).row(i) =
            ws.T_minus[r].row(row).cwiseProduct(D.segment((r - 1) * nv_, nv_).transpose());
      }
    }
  }
}

// ---------------------------------------------------------------- step

template <typename Scalar>
bool TrajectoryOptimizerTpl<Scalar>::calc_dogleg_step(Workspace& ws, Scalar radius) const {
  using std::sqrt;
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  // Cauchy point along the (merit) gradient: p_U = -(g^T g / g^T H g) g
  ws.H_scaled.multiply(ws.g_merit, ws.Hp);
  const Scalar gg = ws.g_merit.squaredNorm();
  const Scalar gHg = ws.g_merit.dot(ws.Hp);
  const Scalar alpha = gHg > Scalar(0) ? gg / gHg : Scalar(0);
  ws.p_cauchy = -alpha * ws.g_merit;
  const Scalar norm_u = ws.p_cauchy.norm();
  if (norm_u >= radius) {
    ws.p = (radius / norm_u) * ws.p_cauchy;
    return true;
  }
  if (ws.p_gn.norm() <= radius) {
    ws.p = ws.p_gn;
    return false;
  }
  // |p_U + s (p_H - p_U)| = Delta, computed relative to Delta for round-off
  ws.p = (ws.p_gn - ws.p_cauchy) / radius;
  const Scalar a = ws.p.squaredNorm();
  const Scalar b = Scalar(2) * (ws.p_cauchy / radius).dot(ws.p);
  const Scalar c = (ws.p_cauchy / radius).squaredNorm() - Scalar(1);
  Scalar s = a < eps ? -c / b : (-b + sqrt(b * b - Scalar(4) * a * c)) / (Scalar(2) * a);
  s = std::clamp(s, Scalar(0), Scalar(1));
  ws.p = ws.p_cauchy + s * (ws.p_gn - ws.p_cauchy);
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
ExitStatus TrajectoryOptimizerTpl<Scalar>::solve(State& state, Solution& solution,
                                                 Stats& stats) const {
  using std::isfinite;
  const auto solve_start = Clock::now();
  check_state(state);
  Workspace& ws = state.workspace_;
  Trajectory& q = state.warm_start_.q;
  q[0] = problem_.q_init;
  stats.iterations.clear();
  stats.iterations.reserve(static_cast<std::size_t>(parameters_.max_iterations));
  stats.status = ExitStatus::kMaxIterations;
  stats.reason = "iteration budget exhausted";
  ws.lambda.setZero();
  calc_values(ws, q, ws.values);
  ws.derivatives_valid = ws.factorization_valid = false;
  stats.initial_cost = ws.values.cost;
  if (!isfinite(ws.values.cost)) {
    stats.status = ExitStatus::kNonFinite;
    stats.reason = "the cost of the initial guess is not finite";
  }
  for (int k = 0; k < parameters_.max_iterations && stats.status == ExitStatus::kMaxIterations;
       ++k) {
    const auto iteration_start = Clock::now();
    IterationStats it;
    it.iteration = k;
    it.cost = ws.values.cost;
    it.trust_region_radius = state.warm_start_.trust_region_radius;
    it.constraint_violation = nu_ > 0 ? ws.values.h.cwiseAbs().maxCoeff() : Scalar(0);
    auto start = Clock::now();
    if (!prepare_iteration(state, it, stats, start)) {
      it.time_total_ms = internal::elapsed_ms(iteration_start);
      stats.iterations.push_back(it);
      break;
    }
    const bool accepted = parameters_.method == SolverMethod::kTrustRegion
                              ? trust_region_step(state, it, start)
                              : linesearch_step(state, it, stats, start);
    if (accepted) {
      const Scalar cost_prev = ws.values.cost;
      std::swap(q, ws.q_trial);
      std::swap(ws.values, ws.trial_values);
      ws.derivatives_valid = ws.factorization_valid = false;
      if (parameters_.check_convergence) {
        Scalar q_norm(0);
        for (int t = 0; t <= N_; ++t) q_norm += q[t].squaredNorm();
        using std::sqrt;
        if (check_convergence(cost_prev, ws.values.cost, ws.g.dot(ws.dq), it.step_norm,
                              sqrt(q_norm))) {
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
  stats.final_cost = ws.values.cost;
  stats.max_constraint_violation = nu_ > 0 ? ws.values.h.cwiseAbs().maxCoeff() : Scalar(0);
  fill_solution(state, solution);
  stats.solve_time_ms = internal::elapsed_ms(solve_start);
  return stats.status;
}

template <typename Scalar>
bool TrajectoryOptimizerTpl<Scalar>::prepare_iteration(State& state, IterationStats& it,
                                                       Stats& stats,
                                                       Clock::time_point& start) const {
  Workspace& ws = state.workspace_;
  const bool constrained = has_constraints();
  // derivatives, gradient, Hessian, scaling, constraints: once per iterate
  if (!ws.derivatives_valid) {
    calc_partials(ws, state.warm_start_.q, ws.values);
    it.time_derivatives_ms = internal::elapsed_ms(start);
    start = Clock::now();
    assemble(ws, ws.values);
    calc_scaling(ws, state.warm_start_.scaling);
    if (constrained) assemble_constraint_jacobian(ws, state.warm_start_.scaling);
    it.time_assembly_ms = internal::elapsed_ms(start);
    ws.derivatives_valid = true;
    if (!ws.g.allFinite()) {
      stats.status = ExitStatus::kNonFinite;
      stats.reason = "the gradient is not finite at the current iterate";
      return false;
    }
  }
  it.gradient_norm = ws.g.norm();

  // Gauss-Newton point (and multipliers): one factorization per iterate
  start = Clock::now();
  if (ws.factorization_valid) return true;
  const Eigen::ComputationInfo info =
      constrained ? ws.constrained_step->compute(ws.H_scaled, *ws.J)
                  : ws.hessian_solver.compute_with_damping(ws.H_scaled);
  it.time_factorization_ms = internal::elapsed_ms(start);
  if (info != Eigen::Success) {
    stats.status = ExitStatus::kFactorizationFailed;
    stats.reason = constrained ? "the KKT factorization failed (even with damping)"
                               : "the Hessian factorization failed (even with damping)";
    return false;
  }
  start = Clock::now();
  if (constrained) {
    ws.constrained_step->solve(ws.g_scaled, ws.values.h, ws.p_gn, ws.lambda);
    // merit gradient g~ + J~^T lambda; Hp as scratch
    ws.J->multiply_transpose(ws.lambda, ws.Hp);
    ws.g_merit = ws.g_scaled + ws.Hp;
    ws.values.merit = calc_merit(ws.values, ws.lambda);
  } else {
    ws.hessian_solver.solve(ws.g_scaled, ws.p_gn);
    ws.p_gn = -ws.p_gn;
    ws.g_merit = ws.g_scaled;
  }
  ws.factorization_valid = true;
  return true;
}

template <typename Scalar>
bool TrajectoryOptimizerTpl<Scalar>::trust_region_step(State& state, IterationStats& it,
                                                       Clock::time_point& start) const {
  using std::isfinite;
  Workspace& ws = state.workspace_;
  Scalar& radius = state.warm_start_.trust_region_radius;
  const bool boundary = calc_dogleg_step(ws, radius);
  // predicted decrease of the model, in scaled variables
  ws.H_scaled.multiply(ws.p, ws.Hp);
  const Scalar predicted = -ws.g_merit.dot(ws.p) - Scalar(0.5) * ws.p.dot(ws.Hp);
  ws.dq = state.warm_start_.scaling.cwiseProduct(ws.p);
  it.time_step_ms = internal::elapsed_ms(start);
  start = Clock::now();
  apply_step(state.warm_start_.q, ws.dq, ws.q_trial);
  calc_values(ws, ws.q_trial, ws.trial_values);
  ws.trial_values.merit = calc_merit(ws.trial_values, ws.lambda);
  const Scalar actual = ws.values.merit - ws.trial_values.merit;
  internal::TrustStep<Scalar> step = internal::trust_step(actual, predicted, h_min_);
  if (!isfinite(ws.trial_values.cost)) step = {-std::numeric_limits<Scalar>::infinity(), false};
  it.trust_ratio = step.rho;
  it.step_norm = ws.dq.norm();
  // radius update (docs/method/idto.md#radius-update)
  if (step.rho < Scalar(0.25)) {
    radius = radius / Scalar(4);
  } else if (step.rho > Scalar(0.75) && boundary) {
    radius = std::min(Scalar(2) * radius, parameters_.trust_region_max);
  }
  return step.accepted;
}

template <typename Scalar>
bool TrajectoryOptimizerTpl<Scalar>::linesearch_step(State& state, IterationStats& it,
                                                     Stats& stats,
                                                     Clock::time_point& start) const {
  using std::isfinite;
  Workspace& ws = state.workspace_;
  // Armijo on L along the Gauss-Newton direction, unscaled (ignores constraints)
  ws.dq = state.warm_start_.scaling.cwiseProduct(ws.p_gn);
  const Scalar slope = ws.g.dot(ws.dq);
  it.time_step_ms = internal::elapsed_ms(start);
  start = Clock::now();
  bool accepted = false;
  Scalar alpha(1);
  for (int ls = 0; ls < parameters_.max_linesearch_iterations; ++ls) {
    ws.p = alpha * ws.dq;
    apply_step(state.warm_start_.q, ws.p, ws.q_trial);
    calc_values(ws, ws.q_trial, ws.trial_values);
    if (isfinite(ws.trial_values.cost) &&
        ws.trial_values.cost <= ws.values.cost + parameters_.armijo_c * alpha * slope) {
      accepted = true;
      break;
    }
    alpha *= Scalar(0.8);
  }
  it.trust_ratio = Scalar(accepted ? 1 : 0);
  it.step_norm = alpha * ws.dq.norm();
  ws.dq = ws.p;
  if (!accepted) {
    stats.status = ExitStatus::kLinesearchFailed;
    stats.reason = "Armijo line search found no sufficient decrease";
  }
  return accepted;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::fill_solution(const State& state, Solution& solution) const {
  const Trajectory& q = state.warm_start_.q;
  const Values& values = state.workspace_.values;
  solution.q.resize(N_ + 1);
  solution.v.resize(N_ + 1);
  solution.tau.resize(N_);
  for (int t = 0; t <= N_; ++t) {
    solution.q[t] = q[t];
    solution.v[t] = values.v[t];
    if (t < N_) solution.tau[t] = values.tau[t];
  }
  solution.contact_forces.resize(N_ + 1);
  for (int t = 0; t <= N_; ++t) {
    solution.contact_forces[t].resize(nspheres_);
    for (int s = 0; s < nspheres_; ++s)
      solution.contact_forces[t][s] = values.contact_force[t * nspheres_ + s];
  }
  solution.cost = values.cost;
}

// ---------------------------------------------------------------- evaluation API

template <typename Scalar>
typename TrajectoryOptimizerTpl<Scalar>::State TrajectoryOptimizerTpl<Scalar>::evaluate(
    const Trajectory& q, bool with_partials) const {
  check_trajectory(q, "q");
  State scratch = make_state();
  Workspace& ws = scratch.workspace_;
  calc_values(ws, q, ws.values);
  if (with_partials) calc_partials(ws, q, ws.values);
  return scratch;
}

template <typename Scalar>
Scalar TrajectoryOptimizerTpl<Scalar>::calc_cost(const Trajectory& q) const {
  return evaluate(q, false).workspace_.values.cost;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_gradient_and_hessian(const Trajectory& q,
                                                               VectorX<Scalar>& g,
                                                               Hessian& H) const {
  State scratch = evaluate(q, true);
  Workspace& ws = scratch.workspace_;
  assemble(ws, ws.values);
  g = ws.g;
  H = ws.H;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_residuals(const Trajectory& q, VectorX<Scalar>& r) const {
  // sqrt(2 h_{t+1} Q) blocks for t = 0..N-1, then the terminal ones
  using std::sqrt;
  const State scratch = evaluate(q, false);
  const Values& values = scratch.workspace_.values;
  const Problem& p = problem_;
  r.resize(num_residuals());
  int row = 0;
  const auto put = [&](const VectorX<Scalar>& x, const VectorX<Scalar>& w, Scalar factor) {
    r.segment(row, nv_) = (factor * w).cwiseSqrt().cwiseProduct(x);
    row += nv_;
  };
  for (int t = 0; t < N_; ++t) {
    const Scalar running = Scalar(2) * w_[t];
    put(values.e_q[t], p.Qq, running);
    put(VectorX<Scalar>(values.v[t] - p.v_nom[t]), p.Qv, running);
    put(values.tau[t], p.R, running);
  }
  put(values.e_q[N_], p.Qf_q, Scalar(2));
  put(VectorX<Scalar>(values.v[N_] - p.v_nom[N_]), p.Qf_v, Scalar(2));
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_tau_partials(const Trajectory& q, Trajectory& tau,
                                                       std::vector<MatrixX<Scalar>>& T_plus,
                                                       std::vector<MatrixX<Scalar>>& T_zero,
                                                       std::vector<MatrixX<Scalar>>& T_minus) const {
  const State scratch = evaluate(q, true);
  const Workspace& ws = scratch.workspace_;
  tau = ws.values.tau;
  T_plus = ws.T_plus;
  T_zero = ws.T_zero;
  T_minus = ws.T_minus;
}

template <typename Scalar>
void TrajectoryOptimizerTpl<Scalar>::calc_constraints(const Trajectory& q,
                                                      VectorX<Scalar>& h) const {
  h = evaluate(q, false).workspace_.values.h;
}

}  // namespace cimpc::idto
