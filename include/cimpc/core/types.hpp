#pragma once

#include <type_traits>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cimpc {

/// Eigen aliases per scalar. Column-major, the Eigen default.
template <typename Scalar>
using Vector2 = Eigen::Matrix<Scalar, 2, 1>;  ///< planar HLIP states (position, velocity)
template <typename Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar>
using Vector4 = Eigen::Matrix<Scalar, 4, 1>;
/// A quaternion's coefficients in cimpc's order w, x, y, z (docs/dynamics.md).
template <typename Scalar>
using Quaternion4 = Eigen::Matrix<Scalar, 4, 1>;
template <typename Scalar>
using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
template <typename Scalar>
using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
template <typename Scalar>
using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
template <typename Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
template <typename Scalar>
using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
template <typename Scalar>
using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <typename Scalar>
using Matrix3X = Eigen::Matrix<Scalar, 3, Eigen::Dynamic>;
template <typename Scalar>
using Matrix6X = Eigen::Matrix<Scalar, 6, Eigen::Dynamic>;

/// Read-only and writable references used by every public entry point. The scalar is taken
/// from the model argument (type_identity makes it non-deduced here), so any Eigen vector
/// expression of the right scalar binds.
template <typename Scalar>
using ConstRefVectorX = const Eigen::Ref<const VectorX<std::type_identity_t<Scalar>>>&;
template <typename Scalar>
using RefVectorX = Eigen::Ref<VectorX<std::type_identity_t<Scalar>>>;
template <typename Scalar>
using ConstRefMatrixX = const Eigen::Ref<const MatrixX<std::type_identity_t<Scalar>>>&;
template <typename Scalar>
using RefMatrixX = Eigen::Ref<MatrixX<std::type_identity_t<Scalar>>>;

}  // namespace cimpc
