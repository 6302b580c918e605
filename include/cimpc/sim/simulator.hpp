#pragma once

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "cimpc/algorithm/crba.hpp"
#include "cimpc/algorithm/jacobian.hpp"
#include "cimpc/algorithm/rnea.hpp"
#include "cimpc/contact/environment.hpp"
#include "cimpc/contact/signed_distance.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/multibody/configuration.hpp"
#include "cimpc/sim/simulator_interface.hpp"

namespace cimpc::sim {

/// Semi-implicit (symplectic) Euler on the rigid-body dynamics with its own contact model:
///
///   M (v+ - v) = dt (tau - C v - g - D v+ - Kp (q + dt v+ - q_ref) - Kd (v+ - v_ref))
///                + J^T lambda,                                        q+ = q ⊕ dt v+,
///
/// where D is the joint damping, Kp/Kd an optional implicit joint PD (PdTarget) and lambda
/// the contact impulses of the spheres that touch
/// (phi <= 0). Each contact is a stiff spring-damper in the normal direction taken at the new
/// velocity, lambda_n = dt max(0, -k (phi + dt u_n) - c u_n), with Coulomb friction
/// |lambda_t| <= mu lambda_n that can stick (u_t = 0). The coupled contacts are solved by
/// projected Gauss-Seidel on the Delassus operator W = J (M + dt D)^-1 J^T, so friction and
/// damping are implicit and the step is stable at 1 kHz for the example biped (docs/simulator.md).
/// This is deliberately not the optimizer's smooth force-at-a-distance model.
class Simulator final : public SimulatorInterface {
 public:
  Simulator(const Model& model, const Environment& environment, const SimulatorParameters& params)
      : model_(model), env_(environment), params_(params), data_(model_), llt_(model.nv) {
    params_.validate();
    env_.validate();
    const int nv = model_.nv;
    q_ = neutral(model_);
    v_ = Eigen::VectorXd::Zero(nv);
    const int ns = static_cast<int>(model_.contact_spheres.size());
    contacts_.resize(ns);
    pairs_.reserve(static_cast<std::size_t>(env_.num_shapes()) + 1);
    J_.resize(3 * ns, nv);
    MinvJT_.resize(nv, 3 * ns);
    W_.resize(3 * ns, 3 * ns);
    lambda_.resize(3 * ns);
    u_free_.resize(3 * ns);
    phi_.resize(ns);
    frames_.resize(ns);
    tau_.resize(nv);
    applied_ = Eigen::VectorXd::Zero(nv);
    nle_.resize(nv);
    kp_.resize(nv);
    kd_.resize(nv);
    q_error_.resize(nv);
    v_ref_.resize(nv);
    M_tilde_.resize(nv, nv);
    v_free_.resize(nv);
    rhs_.resize(nv);
    dv_step_.resize(nv);
    q_next_.resize(model_.nq);
    J_point_.resize(3, nv);
    active_.reserve(static_cast<std::size_t>(ns));
  }

  const Model& model() const override { return model_; }
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& v() const override { return v_; }
  double time() const override { return time_; }
  const std::vector<SphereContact>& contacts() const override { return contacts_; }
  const SimulatorParameters& parameters() const override { return params_; }
  /// The generalized force applied in the last step (after torque limits).
  const Eigen::VectorXd& applied_force() const override { return applied_; }

  /// Set the state; q must be a valid configuration (unit quaternion).
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t = 0.0) override {
    check_configuration(model_, q);
    check_vector<double>(v, model_.nv, "v");
    q_ = q;
    v_ = v;
    time_ = t;
  }

  using SimulatorInterface::step;
  /// The built-in PD is implicit as Drake's discrete solver makes its actuator PD: the actuator
  /// torque is evaluated at the new velocity, u = -Kp (q + dt v+ - q_ref) - Kd (v+ - v_ref)
  /// (plus the feed-forward in tau). Joints whose total torque would exceed the effort limit
  /// fall back to the saturated explicit torque.
  using PdTarget = sim::PdTarget;

  /// Allocates nothing (every buffer is sized in the constructor).
  void step(const Eigen::VectorXd& tau, const PdTarget* pd) override {
    check_vector<double>(tau, model_.nv, "tau");
    const double dt = params_.time_step;
    const int nv = model_.nv;
    kp_.setZero();
    kd_.setZero();
    q_error_.setZero();
    v_ref_.setZero();
    if (pd != nullptr) {
      check_configuration(model_, pd->q_ref, "q_ref");
      check_vector<double>(pd->v_ref, nv, "v_ref");
      check_vector<double>(pd->kp, nv, "kp");
      check_vector<double>(pd->kd, nv, "kd");
      kp_ = pd->kp;
      kd_ = pd->kd;
      difference(model_, pd->q_ref, q_, q_error_);  // q - q_ref in the tangent space
      v_ref_ = pd->v_ref;
    }
    tau_ = tau;
    crba(model_, data_, q_);
    nle_ = nonlinear_effects(model_, data_, q_, v_);
    solve_free_velocity(dt);
    if (params_.torque_limits) {
      // the torque each actuator applies at the new velocity; saturated joints become
      // explicit with the clamped torque, and the free velocity is solved once more
      bool saturated = false;
      for (int i = 0; i < nv; ++i) {
        const double limit = model_.effort_limit[i];
        if (!std::isfinite(limit)) continue;
        const double u = tau_[i] - kp_[i] * (q_error_[i] + dt * v_free_[i]) -
                         kd_[i] * (v_free_[i] - v_ref_[i]);
        if (std::abs(u) <= limit) continue;
        saturated = true;
        tau_[i] = std::clamp(u, -limit, limit);
        kp_[i] = kd_[i] = q_error_[i] = v_ref_[i] = 0.0;
      }
      if (saturated) solve_free_velocity(dt);
    }
    // applied generalized force, PD included, for logging
    applied_ = tau_ - kp_.cwiseProduct(q_error_ + dt * v_free_) - kd_.cwiseProduct(v_free_ - v_ref_);

    solve_contacts(dt);

    // symplectic update of the configuration with the new velocity
    dv_step_ = dt * v_;
    integrate(model_, q_, dv_step_, q_next_);
    normalize(model_, q_next_);
    q_.swap(q_next_);
    time_ += dt;
    if (!cimpc::all_finite(q_) || !cimpc::all_finite(v_)) {
      std::ostringstream msg;
      msg << "simulator: state became non-finite at t = " << time_ << " s";
      throw SimulationError(msg.str());
    }
  }

 private:
  // (M + dt (D + Kd) + dt^2 Kp) v* = M v + dt (tau - nle - Kp (q - q_ref) + Kd v_ref)
  void solve_free_velocity(double dt) {
    M_tilde_ = data_.M;
    M_tilde_.diagonal() += dt * kd_ + dt * dt * kp_;
    if (params_.joint_damping) M_tilde_.diagonal() += dt * model_.damping;
    rhs_ = tau_ - nle_ - kp_.cwiseProduct(q_error_) + kd_.cwiseProduct(v_ref_);
    rhs_ *= dt;
    rhs_.noalias() += data_.M * v_;
    llt_.compute(M_tilde_);
    if (llt_.info() != Eigen::Success) throw SimulationError("simulator: mass matrix is singular");
    v_free_ = llt_.solve(rhs_);
  }

  // contact impulses by projected Gauss-Seidel, then v+ = v* + (M + dt D)^-1 J^T lambda
  void solve_contacts(double dt) {
    const int ns = static_cast<int>(model_.contact_spheres.size());
    forward_kinematics(model_, data_, q_);
    std::vector<int>& active = active_;
    active.clear();
    for (int s = 0; s < ns; ++s) {
      const auto& sphere = model_.contact_spheres[s];
      const Eigen::Vector3d c = data_.X_WB[sphere.body].act_point(sphere.p_BC);
      calc_signed_distances(env_, c, sphere.radius, 0.0, pairs_);
      contacts_[s] = SphereContact();
      // the deepest pair of this sphere, if any touches
      int deepest = -1;
      for (int k = 0; k < static_cast<int>(pairs_.size()); ++k)
        if (deepest < 0 || pairs_[k].phi < pairs_[deepest].phi) deepest = k;
      if (deepest < 0) continue;
      const SignedDistance& pair = pairs_[deepest];
      if (pair.phi < -params_.max_penetration) {
        std::ostringstream msg;
        msg << "simulator: sphere '" << sphere.name << "' penetrates " << -pair.phi
            << " m at t = " << time_ << " s (limit " << params_.max_penetration
            << " m): the contact is too soft or the robot fell through";
        throw SimulationError(msg.str());
      }
      const int row = static_cast<int>(active.size());
      active.push_back(s);
      phi_[row] = pair.phi;
      // contact frame: normal first, then two tangents
      Eigen::Matrix3d frame;
      frame.col(0) = pair.n;
      frame.col(1) = pair.n.unitOrthogonal();
      frame.col(2) = pair.n.cross(frame.col(1));
      frames_[row] = frame;
      point_jacobian(model_, data_, sphere.body, pair.p_WC, J_point_);
      J_.middleRows(3 * row, 3).noalias() = frame.transpose() * J_point_;
      contacts_[s].active = true;
      contacts_[s].phi = pair.phi;
      contacts_[s].point_W = pair.p_WC;
    }
    const int na = static_cast<int>(active.size());
    if (na == 0) {
      v_ = v_free_;
      return;
    }
    auto J = J_.topRows(3 * na);
    MinvJT_.leftCols(3 * na) = llt_.solve(J.transpose());
    W_.topLeftCorner(3 * na, 3 * na).noalias() = J * MinvJT_.leftCols(3 * na);
    u_free_.head(3 * na).noalias() = J * v_free_;
    lambda_.head(3 * na).setZero();
    const double k = params_.contact_stiffness, c = params_.contact_damping;
    const double mu = params_.friction_coefficient;
    for (int iter = 0; iter < params_.contact_iterations; ++iter) {
      double change = 0;
      for (int i = 0; i < na; ++i) {
        // velocity of contact i without its own impulse
        Eigen::Vector3d b = u_free_.segment<3>(3 * i);
        b.noalias() += W_.block(3 * i, 0, 3, 3 * na) * lambda_.head(3 * na);
        const Eigen::Matrix3d Wii = W_.block<3, 3>(3 * i, 3 * i);
        b.noalias() -= Wii * lambda_.segment<3>(3 * i);
        // normal: lambda_n = dt max(0, -k (phi + dt u_n) - c u_n), u_n = b_n + Wnn lambda_n
        const double gain = dt * (k * dt + c);
        const double b_n = b[0] + Wii.block<1, 2>(0, 1).dot(lambda_.segment<2>(3 * i + 1));
        const double lambda_n =
            std::max(0.0, dt * (-k * phi_[i] - (k * dt + c) * b_n) / (1.0 + gain * Wii(0, 0)));
        // tangent: the impulse that stops sliding, projected onto the friction disc
        Eigen::Vector2d b_t = b.tail<2>() + Wii.block<2, 1>(1, 0) * lambda_n;
        Eigen::Vector2d lambda_t = -Wii.block<2, 2>(1, 1).ldlt().solve(b_t);
        const double limit = mu * lambda_n;
        if (lambda_t.norm() > limit) {
          // sliding: Coulomb friction opposes the slip u_t = b_t + W_tt lambda_t; a few
          // fixed-point passes from the projected sticking impulse find that direction
          lambda_t *= limit / lambda_t.norm();
          for (int pass = 0; pass < 8; ++pass) {
            const Eigen::Vector2d slip = b_t + Wii.block<2, 2>(1, 1) * lambda_t;
            if (slip.norm() < 1e-12) break;
            lambda_t = -limit * slip.normalized();
          }
        }
        const Eigen::Vector3d lambda_new(lambda_n, lambda_t.x(), lambda_t.y());
        change = std::max(change, (lambda_new - lambda_.segment<3>(3 * i)).cwiseAbs().maxCoeff());
        lambda_.segment<3>(3 * i) = lambda_new;
      }
      if (change < params_.contact_tolerance) break;
    }
    v_ = v_free_;
    v_.noalias() += MinvJT_.leftCols(3 * na) * lambda_.head(3 * na);
    for (int i = 0; i < na; ++i) {
      contacts_[active[i]].force_W = frames_[i] * lambda_.segment<3>(3 * i) / dt;
      contacts_[active[i]].normal_force = lambda_[3 * i] / dt;
    }
  }

  Model model_;
  Environment env_;
  SimulatorParameters params_;
  Data data_;
  Eigen::VectorXd q_, v_;
  double time_ = 0.0;
  std::vector<SphereContact> contacts_;
  std::vector<SignedDistance> pairs_;
  Eigen::MatrixXd J_, MinvJT_, W_, M_tilde_;
  Eigen::VectorXd lambda_, u_free_, phi_, tau_, v_free_, rhs_, applied_, nle_;
  Eigen::VectorXd kp_, kd_, q_error_, v_ref_, dv_step_, q_next_;
  Matrix3X<double> J_point_;
  std::vector<int> active_;
  std::vector<Eigen::Matrix3d> frames_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace cimpc::sim
