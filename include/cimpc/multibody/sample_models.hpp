#pragma once

#include <cmath>
#include <random>
#include <string>

#include "cimpc/multibody/model.hpp"
#include "cimpc/spatial/quaternion.hpp"

namespace cimpc {

/// Small models built in code, used by tests and examples.

/// Planar pendulum: one revolute joint about y, a point-like bob of mass m at distance l
/// below the pivot (a small rotational inertia keeps M positive definite).
template <typename Scalar = double>
ModelTpl<Scalar> build_pendulum(Scalar mass = Scalar(1), Scalar length = Scalar(1)) {
  ModelTpl<Scalar> model;
  model.name = "pendulum";
  const Matrix3<Scalar> I_c = Matrix3<Scalar>::Identity() * Scalar(1e-3);
  model.add_body(0, JointType::kRevolute, TransformTpl<Scalar>(), Vector3<Scalar>::UnitY(),
                 "pivot", "bob", InertiaTpl<Scalar>(mass, Vector3<Scalar>(0, 0, -length), I_c));
  return model;
}

/// Acrobot-like double pendulum in the x-z plane: two revolute joints about y, links of
/// length l with their mass at the far end.
template <typename Scalar = double>
ModelTpl<Scalar> build_double_pendulum(Scalar m1 = Scalar(1), Scalar m2 = Scalar(1),
                                       Scalar l1 = Scalar(1), Scalar l2 = Scalar(1)) {
  ModelTpl<Scalar> model;
  model.name = "double_pendulum";
  const Matrix3<Scalar> I_c = Matrix3<Scalar>::Identity() * Scalar(1e-3);
  model.add_body(0, JointType::kRevolute, TransformTpl<Scalar>(), Vector3<Scalar>::UnitY(),
                 "shoulder", "upper", InertiaTpl<Scalar>(m1, Vector3<Scalar>(0, 0, -l1), I_c));
  model.add_body(1, JointType::kRevolute,
                 TransformTpl<Scalar>(Matrix3<Scalar>::Identity(), Vector3<Scalar>(0, 0, -l1)),
                 Vector3<Scalar>::UnitY(), "elbow", "lower",
                 InertiaTpl<Scalar>(m2, Vector3<Scalar>(0, 0, -l2), I_c));
  return model;
}

/// A free-floating box (one free joint), mass m and half sizes (a, b, c).
template <typename Scalar = double>
ModelTpl<Scalar> build_free_box(Scalar mass = Scalar(2), Vector3<Scalar> half = Vector3<Scalar>(0.1, 0.2, 0.3)) {
  ModelTpl<Scalar> model;
  model.name = "free_box";
  Matrix3<Scalar> I_c = Matrix3<Scalar>::Zero();
  I_c(0, 0) = mass / Scalar(3) * (half.y() * half.y() + half.z() * half.z());
  I_c(1, 1) = mass / Scalar(3) * (half.x() * half.x() + half.z() * half.z());
  I_c(2, 2) = mass / Scalar(3) * (half.x() * half.x() + half.y() * half.y());
  model.add_body(0, JointType::kFree, TransformTpl<Scalar>(), Vector3<Scalar>::Zero(), "root",
                 "box", InertiaTpl<Scalar>(mass, Vector3<Scalar>(0.01, -0.02, 0.03), I_c));
  return model;
}

/// Random tree with depth-first numbering: revolute and prismatic joints with random axes
/// and placements, random physically valid inertias, optionally under a free joint.
template <typename Scalar = double>
ModelTpl<Scalar> build_random_tree(int num_joints, bool floating_base, unsigned seed = 42) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> positive(0.2, 1.0);
  auto random_vec = [&]() { return Vector3<Scalar>(unit(rng), unit(rng), unit(rng)); };
  auto random_inertia = [&]() {
    // principal moments from a random box, rotated randomly: always physically valid
    const Vector3<double> half(positive(rng), positive(rng), positive(rng));
    const double m = positive(rng) * 2.0;
    Vector3<double> moments(m / 3 * (half.y() * half.y() + half.z() * half.z()),
                            m / 3 * (half.x() * half.x() + half.z() * half.z()),
                            m / 3 * (half.x() * half.x() + half.y() * half.y()));
    const Matrix3<double> Rr = rotation_exp<double>(Vector3<double>(unit(rng), unit(rng), unit(rng)));
    const Matrix3<double> I = Rr * moments.asDiagonal() * Rr.transpose();
    return InertiaTpl<Scalar>(Scalar(m), (random_vec() * Scalar(0.3)).eval(), I.cast<Scalar>());
  };
  ModelTpl<Scalar> model;
  model.name = "random_tree";
  if (floating_base)
    model.add_body(0, JointType::kFree, TransformTpl<Scalar>(), Vector3<Scalar>::Zero(),
                   "root_joint", "base", random_inertia());
  for (int j = 0; j < num_joints; ++j) {
    // a parent on the chain from the last body to the world keeps depth-first order
    std::vector<int> chain;
    for (int a = model.nbodies - 1; a >= 0; a = model.parent[a]) chain.push_back(a);
    if (floating_base) chain.pop_back();  // children of the base, not of the world
    std::uniform_int_distribution<int> pick(0, static_cast<int>(chain.size()) - 1);
    const int parent = chain[pick(rng)];
    const JointType type = (unit(rng) > -0.6) ? JointType::kRevolute : JointType::kPrismatic;
    const TransformTpl<Scalar> X_PJ(rotation_exp<double>(Vector3<double>(unit(rng), unit(rng), unit(rng))).cast<Scalar>(),
                                    (random_vec() * Scalar(0.5)).eval());
    JointLimitsTpl<Scalar> limits;
    limits.lower = Scalar(-2);
    limits.upper = Scalar(2);
    model.add_body(parent, type, X_PJ, random_vec(), "joint" + std::to_string(j),
                   "body" + std::to_string(j), random_inertia(), limits);
  }
  return model;
}

}  // namespace cimpc
