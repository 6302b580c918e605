#pragma once

#include "cimpc/core/types.hpp"

namespace cimpc {

/// Skew-symmetric matrix [u]x such that [u]x w = u x w.
template <typename Scalar>
Matrix3<Scalar> skew(const Vector3<Scalar>& u) {
  Matrix3<Scalar> S;
  S << Scalar(0), -u.z(), u.y(), u.z(), Scalar(0), -u.x(), -u.y(), u.x(), Scalar(0);
  return S;
}

/// Inverse of skew: the vector of the skew-symmetric part of S.
template <typename Scalar>
Vector3<Scalar> unskew(const Matrix3<Scalar>& S) {
  return Vector3<Scalar>(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1)) / Scalar(2);
}

}  // namespace cimpc
