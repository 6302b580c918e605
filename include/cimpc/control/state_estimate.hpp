#pragma once

// The controller's state estimate: the simulator's state with the scenario's noise.

#include <random>
#include <Eigen/Core>

#include "cimpc/sim/simulator_interface.hpp"

namespace cimpc::control {

namespace internal {

/// The controller's copy of the state: the simulator's, with i.i.d. Gaussian estimation noise
/// when the scenario asks: on every entry of q (the quaternion too when
/// Scenario::state_noise_on_quaternion; otherwise all but the quaternion) and of v, drawn in
/// that order each tick. A noised quaternion is then normalized: the controller's kinematics
/// reject a non-unit one, and the paper's (Drake's) kinematics normalize it implicitly, so this
/// is the rotation those runs used. Who reads the copy is Scenario::state_noise_reach. Does not
/// allocate.
class StateMeasurement {
 public:
  StateMeasurement(double noise_std, bool on_quaternion, unsigned seed)
      : noise_std_(noise_std), first_q_(on_quaternion ? 0 : 4), rng_(seed) {}

  void read(const sim::SimulatorInterface& simulator, Eigen::VectorXd& q, Eigen::VectorXd& v) {
    q = simulator.q();
    v = simulator.v();
    if (noise_std_ > 0) {
      for (int k = first_q_; k < q.size(); ++k) q[k] += noise_std_ * noise_(rng_);
      for (int k = 0; k < v.size(); ++k) v[k] += noise_std_ * noise_(rng_);
      if (first_q_ == 0) q.head<4>().normalize();
    }
  }

 private:
  double noise_std_;
  int first_q_;  ///< 0: the quaternion is noised too; 4: it is not
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace internal

}  // namespace cimpc::control
