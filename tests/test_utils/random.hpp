#pragma once

// Random geometry shared by the tests (fixed-seed generators are passed in).

#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cimpc::test {

/// A unit vector, uniform on the sphere (normalized Gaussian).
inline Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

/// A rotation, uniform on SO(3) (normalized Gaussian quaternion).
inline Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

}  // namespace cimpc::test
