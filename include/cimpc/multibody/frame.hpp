#pragma once

#include <string>

#include "cimpc/spatial/transform.hpp"

namespace cimpc {

/// A named frame rigidly attached to a body: every URDF link (also the merged ones), sites,
/// contact points. X_BF is its pose in the body frame.
template <typename Scalar>
struct FrameTpl {
  std::string name;
  int body = 0;
  TransformTpl<Scalar> X_BF;

  template <typename NewScalar>
  FrameTpl<NewScalar> cast() const {
    return FrameTpl<NewScalar>{name, body, X_BF.template cast<NewScalar>()};
  }
};

/// A collision sphere attached to a body (centre in the body frame).
template <typename Scalar>
struct ContactSphereTpl {
  std::string name;
  int body = 0;
  Vector3<Scalar> p_BC = Vector3<Scalar>::Zero();
  Scalar radius = Scalar(0);

  template <typename NewScalar>
  ContactSphereTpl<NewScalar> cast() const {
    return ContactSphereTpl<NewScalar>{name, body, p_BC.template cast<NewScalar>(),
                                       NewScalar(radius)};
  }
};

/// A collision box attached to a body: pose of its centre in the body frame and half sizes.
template <typename Scalar>
struct ContactBoxTpl {
  std::string name;
  int body = 0;
  TransformTpl<Scalar> X_BO;
  Vector3<Scalar> half_extents = Vector3<Scalar>::Zero();

  template <typename NewScalar>
  ContactBoxTpl<NewScalar> cast() const {
    return ContactBoxTpl<NewScalar>{name, body, X_BO.template cast<NewScalar>(),
                                    half_extents.template cast<NewScalar>()};
  }
};

using Frame = FrameTpl<double>;
using ContactSphere = ContactSphereTpl<double>;
using ContactBox = ContactBoxTpl<double>;

}  // namespace cimpc
