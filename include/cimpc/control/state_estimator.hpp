#pragma once

// A state estimator between the measurement and the controller (docs/walker.md#state-estimator).

#include <cmath>

#include <Eigen/Core>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/finite.hpp"
#include "cimpc/multibody/configuration.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc::control {

/// Settings of StateEstimator (walker YAML `estimator:`).
struct StateEstimatorParameters {
  bool enabled = false;  ///< off: the controller reads the measurement itself (the paper; cimpc's defaults turn it on)
  /// [m, rad, m/s, rad/s] standard deviation of the measurement noise on each entry of q (in the
  /// tangent space) and of v
  double measurement_std = 0.05;
  /// [m/s², rad/s²] standard deviation of the unmodelled acceleration of each coordinate, the
  /// process noise: small trusts the prediction (smooth, lags at impacts), large the measurement
  double acceleration_std = 20.0;
  /// [s] the estimator runs this long on measurements of the robot resting in its start pose
  /// before the controller starts (t = 0), as on hardware, where the estimator is running before
  /// the controller is switched on: the first plan is then not made from one raw measurement
  /// (run_closed_loop; docs/walker.md#state-estimator)
  double settle_time = 0.2;
};

/// A Kalman filter per generalized coordinate with the constant-velocity model
///   p_{k+1} = p_k + dt v_k + dt²/2 w_k,   v_{k+1} = v_k + dt w_k,   w_k ~ N(0, σ_a²),
/// measuring p and v with noise N(0, σ_m²) each. The positions live in the tangent space of the
/// configuration manifold: the prediction is q ⊕ dt v and the position innovation q̂ ⊖ q_meas
/// (difference), so a floating base's quaternion stays unit. Every coordinate shares σ_m, σ_a
/// and dt, hence one 2 x 2 covariance for all. A non-finite measurement is not used (the
/// prediction stands) and is counted. Does not allocate after construction.
class StateEstimator {
 public:
  StateEstimator(const Model& model, const StateEstimatorParameters& params, double dt)
      : model_(model), dt_(dt) {
    CIMPC_CHECK_AS(ConfigError, std::isfinite(dt) && dt > 0.0,
                   "StateEstimator: dt = " << dt << ", must be > 0 and finite");
    CIMPC_CHECK_AS(ConfigError, std::isfinite(params.measurement_std) && params.measurement_std > 0.0,
                   "StateEstimator: measurement_std = " << params.measurement_std << ", must be > 0");
    CIMPC_CHECK_AS(ConfigError,
                   std::isfinite(params.acceleration_std) && params.acceleration_std > 0.0,
                   "StateEstimator: acceleration_std = " << params.acceleration_std << ", must be > 0");
    // the constant-velocity model over one step and its process noise (white acceleration)
    F_ << 1.0, dt, 0.0, 1.0;
    Q_ << 0.25 * dt * dt * dt * dt, 0.5 * dt * dt * dt, 0.5 * dt * dt * dt, dt * dt;
    Q_ *= params.acceleration_std * params.acceleration_std;
    R_ = params.measurement_std * params.measurement_std * Eigen::Matrix2d::Identity();
    q_ = neutral(model);
    v_ = Eigen::VectorXd::Zero(model.nv);
    dq_ = v_;
    r_q_ = v_;
    r_v_ = v_;
    q_next_ = q_;
  }

  /// One step: predict over dt (from the second call on), then correct with (q_meas, v_meas).
  /// The first finite measurement initializes the estimate with covariance σ_m² I.
  void update(const Eigen::VectorXd& q_meas, const Eigen::VectorXd& v_meas) {
    const bool finite = all_finite(q_meas) && all_finite(v_meas);
    if (!finite) ++rejected_;
    if (!initialized_) {
      if (!finite) return;
      q_ = q_meas;
      normalize(model_, q_);
      v_ = v_meas;
      P_ = R_;
      initialized_ = true;
      return;
    }
    // predict: x = F x, P = F P F^T + Q
    dq_ = dt_ * v_;
    integrate(model_, q_, dq_, q_next_);
    q_.swap(q_next_);
    P_ = F_ * P_ * F_.transpose() + Q_;
    if (!finite) return;
    // correct: K = P (P + R)^-1, x += K (z - x), P = (I - K) P
    const Eigen::Matrix2d K = P_ * (P_ + R_).inverse();
    difference(model_, q_, q_meas, r_q_);  // position innovation in the tangent space at q̂
    r_v_ = v_meas - v_;
    dq_ = K(0, 0) * r_q_ + K(0, 1) * r_v_;
    v_ += K(1, 0) * r_q_ + K(1, 1) * r_v_;
    integrate(model_, q_, dq_, q_next_);
    q_.swap(q_next_);
    normalize(model_, q_);
    P_ = (Eigen::Matrix2d::Identity() - K) * P_;
  }

  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  bool initialized() const { return initialized_; }
  /// The shared covariance of (position, velocity) of every coordinate.
  const Eigen::Matrix2d& covariance() const { return P_; }
  /// Measurements not used because they were not finite.
  int rejected() const { return rejected_; }

 private:
  const Model& model_;
  double dt_;
  Eigen::Matrix2d F_, Q_, R_;  // transition, process and measurement covariances
  bool initialized_ = false;
  int rejected_ = 0;
  Eigen::VectorXd q_, v_, dq_, r_q_, r_v_, q_next_;
  Eigen::Matrix2d P_ = Eigen::Matrix2d::Zero();
};

}  // namespace cimpc::control
