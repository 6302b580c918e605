#pragma once

#include <numbers>
#include <cmath>
#include <random>
#include <string>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/finite.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/multibody/model.hpp"
#include "cimpc/spatial/quaternion.hpp"

namespace cimpc {

/// THE state layout of cimpc (Drake's; docs/dynamics.md#state-layout-public), pinned by
/// tests/multibody:
///
///   free joint   q = [Q_WB (w, x, y, z), p_WB (x, y, z)]     v = [w_WB in W, v_WB in W]
///   revolute     q = angle                                   v = angle rate
///   prismatic    q = displacement                            v = rate
///
/// Joints follow the depth-first body order, so for every coordinate after a base quaternion
/// the index in q is one larger than the index in v. The base velocity is that of the base
/// origin, both parts expressed in the world frame. Tangent-space increments use the same
/// coordinates: integrate(q, dv) rotates the base by exp([dw]x) on the left (a world-frame
/// rotation) and translates it by dp in world.
struct StateLayout {
  static constexpr int kQuaternionW = 0;  ///< offset of w inside a free joint's q
  static constexpr int kPosition = 4;     ///< offset of p_WB inside a free joint's q
  static constexpr int kAngular = 0;      ///< offset of w_WB inside a free joint's v
  static constexpr int kLinear = 3;       ///< offset of v_WB inside a free joint's v
};

/// Tolerance on | |Q| - 1 | for quaternions passed by users.
template <typename Scalar>
constexpr double quaternion_norm_tolerance() {
  return sizeof(Scalar) <= 4 ? 1e-5 : 1e-6;
}


/// Throws DimensionError on a wrong size, NumericalError on NaN/inf, Error on a non-unit
/// base quaternion; `name` is the argument's name in the message.
template <typename Scalar>
void check_configuration(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                         const char* name = "q") {
  CIMPC_CHECK_SIZE(q.size(), model.nq, name);
  if (!all_finite(q))
    throw NumericalError(std::string("'") + name + "' contains NaN or infinite entries");
  for (int b = 1; b < model.nbodies; ++b) {
    if (model.joint_type[b] != JointType::kFree) continue;
    const double norm = std::sqrt(value_of(q.template segment<4>(model.idx_q[b]).squaredNorm()));
    if (std::abs(norm - 1.0) > quaternion_norm_tolerance<Scalar>())
      throw ConfigError(std::string("'") + name + "': quaternion of joint '" + model.joint_names[b] +
                  "' has norm " + std::to_string(norm) + ", expected 1 (normalize it first)");
  }
}

/// Throws DimensionError on a wrong size and NumericalError on NaN/inf entries.
template <typename Scalar, typename Derived>
void check_vector(const Eigen::MatrixBase<Derived>& x, int expected_size, const char* name) {
  CIMPC_CHECK_SIZE(x.size(), expected_size, name);
  if (!all_finite(x))
    throw NumericalError(std::string("'") + name + "' contains NaN or infinite entries");
}

/// Neutral configuration: identity quaternions, zero positions and joint values.
template <typename Scalar>
VectorX<Scalar> neutral(const ModelTpl<Scalar>& model) {
  VectorX<Scalar> q = VectorX<Scalar>::Zero(model.nq);
  for (int b = 1; b < model.nbodies; ++b)
    if (model.joint_type[b] == JointType::kFree) q[model.idx_q[b]] = Scalar(1);
  return q;
}

/// Normalizes every quaternion of q in place (throws if one is zero or not finite).
template <typename Scalar>
void normalize(const ModelTpl<Scalar>& model, RefVectorX<Scalar> q) {
  using std::sqrt;
  CIMPC_CHECK_SIZE(q.size(), model.nq, "q");
  for (int b = 1; b < model.nbodies; ++b) {
    if (model.joint_type[b] != JointType::kFree) continue;
    auto quat = q.template segment<4>(model.idx_q[b]);
    const Scalar norm = sqrt(quat.squaredNorm());
    CIMPC_CHECK_AS(NumericalError, value_of(norm) > 1e-12 && std::isfinite(value_of(norm)),
                "normalize: quaternion of joint '" << model.joint_names[b] << "' is degenerate");
    quat /= norm;
  }
}

/// q ⊕ dv: the configuration reached by following the velocity dv for unit time.
/// Free joint: Q' = exp(dw) ⊗ Q (world-frame rotation), p' = p + dp.
template <typename Scalar>
void integrate(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> dv,
               RefVectorX<Scalar> q_out) {
  CIMPC_CHECK_SIZE(q.size(), model.nq, "q");
  CIMPC_CHECK_SIZE(dv.size(), model.nv, "v");
  CIMPC_CHECK_SIZE(q_out.size(), model.nq, "q_out");
  for (int b = 1; b < model.nbodies; ++b) {
    const int iq = model.idx_q[b], iv = model.idx_v[b];
    if (model.joint_type[b] == JointType::kFree) {
      const Vector4<Scalar> quat = q.template segment<4>(iq);
      const Vector3<Scalar> dw = dv.template segment<3>(iv);
      q_out.template segment<4>(iq) = quaternion_multiply<Scalar>(quaternion_exp<Scalar>(dw), quat);
      q_out.template segment<3>(iq + 4) = q.template segment<3>(iq + 4) + dv.template segment<3>(iv + 3);
    } else {
      q_out[iq] = q[iq] + dv[iv];
    }
  }
}

template <typename Scalar>
VectorX<Scalar> integrate(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                          ConstRefVectorX<Scalar> dv) {
  VectorX<Scalar> out(model.nq);
  integrate(model, q, dv, out);
  return out;
}

/// q1 ⊖ q0: the velocity dv with integrate(q0, dv) = q1 (shortest rotation for quaternions).
template <typename Scalar>
void difference(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q0, ConstRefVectorX<Scalar> q1,
                RefVectorX<Scalar> dv_out) {
  CIMPC_CHECK_SIZE(q0.size(), model.nq, "q0");
  CIMPC_CHECK_SIZE(q1.size(), model.nq, "q1");
  CIMPC_CHECK_SIZE(dv_out.size(), model.nv, "dv_out");
  for (int b = 1; b < model.nbodies; ++b) {
    const int iq = model.idx_q[b], iv = model.idx_v[b];
    if (model.joint_type[b] == JointType::kFree) {
      Vector4<Scalar> quat0_inv = q0.template segment<4>(iq);
      quat0_inv.template tail<3>() *= Scalar(-1);
      const Vector4<Scalar> rel =
          quaternion_multiply<Scalar>(Vector4<Scalar>(q1.template segment<4>(iq)), quat0_inv);
      dv_out.template segment<3>(iv) = quaternion_log<Scalar>(rel);
      dv_out.template segment<3>(iv + 3) =
          q1.template segment<3>(iq + 4) - q0.template segment<3>(iq + 4);
    } else {
      dv_out[iv] = q1[iq] - q0[iq];
    }
  }
}

template <typename Scalar>
VectorX<Scalar> difference(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q0,
                           ConstRefVectorX<Scalar> q1) {
  VectorX<Scalar> out(model.nv);
  difference(model, q0, q1, out);
  return out;
}

/// Random configuration: joints uniform within finite limits (else in [-pi, pi]), base
/// position uniform in [-1, 1]^3, base orientation uniform on SO(3).
template <typename Scalar, typename Generator>
VectorX<Scalar> random_configuration(const ModelTpl<Scalar>& model, Generator& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  VectorX<Scalar> q(model.nq);
  for (int b = 1; b < model.nbodies; ++b) {
    const int iq = model.idx_q[b];
    if (model.joint_type[b] == JointType::kFree) {
      Vector4<double> quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
      quat.normalize();
      for (int k = 0; k < 4; ++k) q[iq + k] = Scalar(quat[k]);
      for (int k = 0; k < 3; ++k) q[iq + 4 + k] = Scalar(2.0 * unit(rng) - 1.0);
    } else {
      double lo = value_of(model.lower_position_limit[iq]);
      double hi = value_of(model.upper_position_limit[iq]);
      if (!std::isfinite(lo) || !std::isfinite(hi)) {
        lo = -std::numbers::pi;
        hi = std::numbers::pi;
      }
      q[iq] = Scalar(lo + (hi - lo) * unit(rng));
    }
  }
  return q;
}

/// The map N(q) with qdot = N(q) v (size nq x nv). For a free joint the quaternion block is
/// dQ/dt = 1/2 [0; w] ⊗ Q.
template <typename Scalar>
MatrixX<Scalar> velocity_to_qdot_map(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q) {
  check_configuration(model, q);
  MatrixX<Scalar> N = MatrixX<Scalar>::Zero(model.nq, model.nv);
  for (int b = 1; b < model.nbodies; ++b) {
    const int iq = model.idx_q[b], iv = model.idx_v[b];
    if (model.joint_type[b] == JointType::kFree) {
      const Scalar w = q[iq], x = q[iq + 1], y = q[iq + 2], z = q[iq + 3];
      Eigen::Matrix<Scalar, 4, 3> E;
      E << -x, -y, -z, w, z, -y, -z, w, x, y, -x, w;
      N.template block<4, 3>(iq, iv) = Scalar(0.5) * E;
      N.template block<3, 3>(iq + 4, iv + 3).setIdentity();
    } else {
      N(iq, iv) = Scalar(1);
    }
  }
  return N;
}

/// The map N+(q) with v = N+(q) qdot (size nv x nq), a left inverse of N(q) on unit
/// quaternions: w = 2 [dQ/dt ⊗ Q*]_xyz.
template <typename Scalar>
MatrixX<Scalar> qdot_to_velocity_map(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q) {
  check_configuration(model, q);
  MatrixX<Scalar> Np = MatrixX<Scalar>::Zero(model.nv, model.nq);
  for (int b = 1; b < model.nbodies; ++b) {
    const int iq = model.idx_q[b], iv = model.idx_v[b];
    if (model.joint_type[b] == JointType::kFree) {
      const Scalar w = q[iq], x = q[iq + 1], y = q[iq + 2], z = q[iq + 3];
      Eigen::Matrix<Scalar, 3, 4> E;
      E << -x, w, -z, y, -y, z, w, -x, -z, -y, x, w;
      Np.template block<3, 4>(iv, iq) = Scalar(2) * E;
      Np.template block<3, 3>(iv + 3, iq + 4).setIdentity();
    } else {
      Np(iv, iq) = Scalar(1);
    }
  }
  return Np;
}

namespace internal {

/// Rotation of the floating base (identity without one).
template <typename Scalar>
Matrix3<Scalar> base_rotation(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q) {
  if (!model.has_floating_base()) return Matrix3<Scalar>::Identity();
  return rotation_from_wxyz<Scalar>(q.template head<4>());
}

/// v_int = T^T v with T = blkdiag(R, R, 1): body-frame base velocity.
template <typename Scalar>
void velocity_to_internal(const ModelTpl<Scalar>& model, const Matrix3<Scalar>& R,
                          ConstRefVectorX<Scalar> v, RefVectorX<Scalar> v_int) {
  v_int = v;
  if (!model.has_floating_base()) return;
  v_int.template head<3>() = R.transpose() * v.template head<3>();
  v_int.template segment<3>(3) = R.transpose() * v.template segment<3>(3);
}

/// a_int = T^T a + c, c = [0; -w_B x v_B]: the time derivative of the body-frame velocity.
template <typename Scalar>
void acceleration_to_internal(const ModelTpl<Scalar>& model, const Matrix3<Scalar>& R,
                              ConstRefVectorX<Scalar> v_int, ConstRefVectorX<Scalar> a,
                              RefVectorX<Scalar> a_int) {
  a_int = a;
  if (!model.has_floating_base()) return;
  const Vector3<Scalar> w_B = v_int.template head<3>(), v_B = v_int.template segment<3>(3);
  a_int.template head<3>() = R.transpose() * a.template head<3>();
  a_int.template segment<3>(3) = R.transpose() * a.template segment<3>(3) - w_B.cross(v_B);
}

/// Inverse of acceleration_to_internal: a = T (a_int - c).
template <typename Scalar>
void acceleration_from_internal(const ModelTpl<Scalar>& model, const Matrix3<Scalar>& R,
                                ConstRefVectorX<Scalar> v_int, ConstRefVectorX<Scalar> a_int,
                                RefVectorX<Scalar> a) {
  a = a_int;
  if (!model.has_floating_base()) return;
  const Vector3<Scalar> w_B = v_int.template head<3>(), v_B = v_int.template segment<3>(3);
  a.template head<3>() = R * a_int.template head<3>();
  a.template segment<3>(3) = R * (a_int.template segment<3>(3) + w_B.cross(v_B));
}

/// Generalized force from internal to public layout: tau = T tau_int (T is orthogonal, so
/// the power tau^T v is the same in both).
template <typename Scalar>
void force_from_internal(const ModelTpl<Scalar>& model, const Matrix3<Scalar>& R,
                         RefVectorX<Scalar> tau) {
  if (!model.has_floating_base()) return;
  tau.template head<3>() = (R * tau.template head<3>()).eval();
  tau.template segment<3>(3) = (R * tau.template segment<3>(3)).eval();
}

template <typename Scalar>
void force_to_internal(const ModelTpl<Scalar>& model, const Matrix3<Scalar>& R,
                       RefVectorX<Scalar> tau) {
  if (!model.has_floating_base()) return;
  tau.template head<3>() = (R.transpose() * tau.template head<3>()).eval();
  tau.template segment<3>(3) = (R.transpose() * tau.template segment<3>(3)).eval();
}

/// Rows of a matrix from internal to public: rows 0..5 multiplied by blkdiag(R, R).
template <typename Scalar, typename Derived>
void rotate_base_rows(const ModelTpl<Scalar>& model, const Matrix3<Scalar>& R,
                      Eigen::MatrixBase<Derived>& mat) {
  if (!model.has_floating_base()) return;
  for (Eigen::Index c = 0; c < mat.cols(); ++c) {
    mat.template block<3, 1>(0, c) = (R * mat.template block<3, 1>(0, c)).eval();
    mat.template block<3, 1>(3, c) = (R * mat.template block<3, 1>(3, c)).eval();
  }
}

/// Columns of a matrix from internal to public: columns 0..5 multiplied by blkdiag(R^T, R^T).
template <typename Scalar, typename Derived>
void rotate_base_cols(const ModelTpl<Scalar>& model, const Matrix3<Scalar>& R,
                      Eigen::MatrixBase<Derived>& mat) {
  if (!model.has_floating_base()) return;
  for (Eigen::Index r = 0; r < mat.rows(); ++r) {
    mat.template block<1, 3>(r, 0) = (mat.template block<1, 3>(r, 0) * R.transpose()).eval();
    mat.template block<1, 3>(r, 3) = (mat.template block<1, 3>(r, 3) * R.transpose()).eval();
  }
}

}  // namespace internal

}  // namespace cimpc
