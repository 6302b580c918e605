#pragma once

#include "cimpc/core/types.hpp"
#include "cimpc/spatial/skew.hpp"
#include "cimpc/spatial/transform.hpp"

namespace cimpc {

/// Rigid-body inertia: mass m, centre of mass c (in the body frame) and rotational inertia
/// I_c about the centre of mass (in the body frame). As a spatial matrix about the frame origin
///   I = [I_c + m [c]x [c]x^T,  m [c]x ;  m [c]x^T,  m 1].
template <typename Scalar>
struct InertiaTpl {
  Scalar mass = Scalar(0);
  Vector3<Scalar> com = Vector3<Scalar>::Zero();
  Matrix3<Scalar> rotational = Matrix3<Scalar>::Zero();  // about the COM

  InertiaTpl() = default;
  InertiaTpl(const Scalar& m, const Vector3<Scalar>& c, const Matrix3<Scalar>& I_c)
      : mass(m), com(c), rotational(I_c) {}

  static InertiaTpl Zero() { return InertiaTpl(); }

  /// Spatial inertia matrix about the frame origin (angular first).
  Matrix6<Scalar> matrix() const {
    Matrix6<Scalar> I;
    const Matrix3<Scalar> C = skew<Scalar>(com);
    I.template topLeftCorner<3, 3>() = rotational - mass * C * C;
    I.template topRightCorner<3, 3>() = mass * C;
    I.template bottomLeftCorner<3, 3>() = -mass * C;
    I.template bottomRightCorner<3, 3>() = mass * Matrix3<Scalar>::Identity();
    return I;
  }

  /// Momentum I V of the spatial velocity V = [w; v] (about the frame origin) without forming
  /// the 6x6 matrix: p = m (v - c x w), L = I_c w + c x p.
  Vector6<Scalar> operator*(const Vector6<Scalar>& V) const {
    const Vector3<Scalar> w = V.template head<3>();
    const Vector3<Scalar> p = mass * (V.template tail<3>() - com.cross(w));
    Vector6<Scalar> h;
    h.template head<3>().noalias() = rotational * w;
    h.template head<3>() += com.cross(p);
    h.template tail<3>() = p;
    return h;
  }

  /// The same body seen from frame A, given X_AB (this inertia is expressed in B).
  InertiaTpl transformed(const TransformTpl<Scalar>& X_AB) const {
    return InertiaTpl(mass, X_AB.act_point(com), X_AB.R * rotational * X_AB.R.transpose());
  }

  /// Combined inertia of two bodies rigidly attached, both expressed in the same frame
  /// (parallel-axis theorem about the combined centre of mass).
  InertiaTpl operator+(const InertiaTpl& other) const {
    const Scalar m = mass + other.mass;
    if (m == Scalar(0)) return InertiaTpl();
    const Vector3<Scalar> c = (mass * com + other.mass * other.com) / m;
    const Vector3<Scalar> d1 = com - c, d2 = other.com - c;
    const Matrix3<Scalar> S1 = skew<Scalar>(d1), S2 = skew<Scalar>(d2);
    const Matrix3<Scalar> I = rotational - mass * S1 * S1 + other.rotational - other.mass * S2 * S2;
    return InertiaTpl(m, c, I);
  }

  template <typename NewScalar>
  InertiaTpl<NewScalar> cast() const {
    return InertiaTpl<NewScalar>(NewScalar(mass), com.template cast<NewScalar>(),
                                 rotational.template cast<NewScalar>());
  }
};

using Inertia = InertiaTpl<double>;

}  // namespace cimpc
