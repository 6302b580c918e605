#pragma once

#include <string>

#include "cimpc/core/types.hpp"
#include "cimpc/spatial/quaternion.hpp"
#include "cimpc/spatial/transform.hpp"

namespace cimpc {

/// Joint kinds. Fixed joints never reach the tree: loaders merge them into the parent body.
enum class JointType { kFree, kRevolute, kPrismatic, kFixed };

inline const char* joint_type_name(JointType type) {
  switch (type) {
    case JointType::kFree: return "free";
    case JointType::kRevolute: return "revolute";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kFixed: return "fixed";
  }
  return "unknown";
}

/// Number of configuration coordinates of a joint: free 7 (quaternion w,x,y,z then position).
inline int joint_nq(JointType type) {
  switch (type) {
    case JointType::kFree: return 7;
    case JointType::kRevolute:
    case JointType::kPrismatic: return 1;
    case JointType::kFixed: return 0;
  }
  return 0;
}

/// Number of velocity coordinates of a joint: free 6 (angular then linear, world frame).
inline int joint_nv(JointType type) {
  switch (type) {
    case JointType::kFree: return 6;
    case JointType::kRevolute:
    case JointType::kPrismatic: return 1;
    case JointType::kFixed: return 0;
  }
  return 0;
}

/// Joint transform X_J(q): pose of the child (body) frame in the joint frame.
/// Revolute: rotation about the unit axis; prismatic: translation along it; free: (R(quat), p).
template <typename Scalar, typename Derived>
TransformTpl<Scalar> joint_transform(JointType type, const Vector3<Scalar>& axis,
                                     const Eigen::MatrixBase<Derived>& q_joint) {
  switch (type) {
    case JointType::kFree:
      return TransformTpl<Scalar>(rotation_from_wxyz<Scalar>(q_joint.template head<4>()),
                                  q_joint.template segment<3>(4));
    case JointType::kRevolute:
      return TransformTpl<Scalar>(rotation_about_axis<Scalar>(axis, q_joint[0]),
                                  Vector3<Scalar>::Zero());
    case JointType::kPrismatic:
      return TransformTpl<Scalar>(Matrix3<Scalar>::Identity(), axis * q_joint[0]);
    case JointType::kFixed:
      break;
  }
  return TransformTpl<Scalar>();
}

}  // namespace cimpc
