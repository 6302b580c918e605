#pragma once

#include <cmath>
#include <string>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/finite.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/multibody/configuration.hpp"
#include "cimpc/multibody/joint.hpp"
#include "cimpc/multibody/model.hpp"
#include "cimpc/spatial/quaternion.hpp"

/// Converters between the cimpc (Drake) state layout and the layouts of MuJoCo and Pinocchio.
/// Eigen only: nothing here includes MuJoCo or Pinocchio. Joints keep their order (the caller
/// maps joints by name when the other program numbers them differently); only the segments of
/// free joints change. Per free joint, with R = R_WB of its quaternion:
///
///   cimpc      q = [Q_WB (w,x,y,z), p_WB]   v = [w_WB in W, v_WB in W]
///   MuJoCo     q = [p_WB, Q_WB (w,x,y,z)]   v = [v_WB in W, w_WB in B]            (qpos, qvel)
///   Pinocchio  q = [p_WB, Q_WB (x,y,z,w)]   v = [v_WB in B, w_WB in B]  (free flyer, LOCAL)
///
/// v_WB is always the velocity of the body origin. On each free joint the velocity map
/// v_other = T v is orthogonal, so:
///   velocity       v_other   = T v
///   gen. force     tau_other = T tau           (power tau^T v is invariant: T^-T = T)
///   mass matrix    M_other   = T M T^T         (kinetic energy 1/2 v^T M v is invariant)
///   Jacobian       J_other   = J T^T           (J v = J_other v_other)
///   acceleration   MuJoCo:    a_mj  = T a      (d/dt R^T w_W = R^T dw_W/dt, as w x w = 0)
///                  Pinocchio: a_pin = T a + [-w_B x v_B; 0]   (d/dt R^T v_W picks up -w_B x v_B)
/// MuJoCo's qacc is the plain time derivative of qvel; Pinocchio's free-flyer acceleration is
/// the time derivative of its body-frame twist, hence the extra term.

namespace cimpc {

/// Foreign state layouts the converters know.
enum class StateConvention { kMujoco, kPinocchio };

}  // namespace cimpc

namespace cimpc::internal::layout {

using cimpc::StateConvention;

/// Rotation R_WB of the free joint of body b, read from q stored in `convention` (or in the
/// cimpc layout when `cimpc_layout`); throws on a non-unit or non-finite quaternion.
template <typename Scalar>
Matrix3<Scalar> free_joint_rotation(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                                    int b, bool cimpc_layout, StateConvention convention,
                                    const char* name) {
  const int iq = model.idx_q[b];
  Vector4<Scalar> wxyz;
  if (cimpc_layout) {
    wxyz = q.template segment<4>(iq);
  } else if (convention == StateConvention::kMujoco) {
    wxyz = q.template segment<4>(iq + 3);
  } else {
    wxyz << q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5];
  }
  const double norm = std::sqrt(cimpc::value_of(Scalar(wxyz.squaredNorm())));
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > quaternion_norm_tolerance<Scalar>())
    throw ConfigError(std::string("'") + name + "': quaternion of joint '" + model.joint_names[b] +
                "' has norm " + std::to_string(norm) + ", expected 1");
  return rotation_from_wxyz<Scalar>(wxyz);
}

/// x_other = T x on one free joint's six velocity-like entries (T as in the file comment).
template <typename Scalar, typename In, typename Out>
void free_to_other(StateConvention convention, const Matrix3<Scalar>& R,
                   const Eigen::MatrixBase<In>& x, Eigen::MatrixBase<Out> const& out_const) {
  auto& out = const_cast<Eigen::MatrixBase<Out>&>(out_const);
  const Vector3<Scalar> ang = x.template segment<3>(0), lin = x.template segment<3>(3);
  if (convention == StateConvention::kMujoco) {
    out.template segment<3>(0) = lin;
    out.template segment<3>(3) = R.transpose() * ang;
  } else {
    out.template segment<3>(0) = R.transpose() * lin;
    out.template segment<3>(3) = R.transpose() * ang;
  }
}

/// x = T^T x_other on one free joint's six entries.
template <typename Scalar, typename In, typename Out>
void free_from_other(StateConvention convention, const Matrix3<Scalar>& R,
                     const Eigen::MatrixBase<In>& x, Eigen::MatrixBase<Out> const& out_const) {
  auto& out = const_cast<Eigen::MatrixBase<Out>&>(out_const);
  const Vector3<Scalar> first = x.template segment<3>(0), second = x.template segment<3>(3);
  if (convention == StateConvention::kMujoco) {
    out.template segment<3>(0) = R * second;
    out.template segment<3>(3) = first;
  } else {
    out.template segment<3>(0) = R * second;
    out.template segment<3>(3) = R * first;
  }
}

/// Applies T (forward) or T^T (backward) to a vector; q is in the layout given by cimpc_layout.
template <typename Scalar>
void transform_vector(const ModelTpl<Scalar>& model, StateConvention convention,
                      ConstRefVectorX<Scalar> q, bool q_in_cimpc_layout, ConstRefVectorX<Scalar> x,
                      RefVectorX<Scalar> out, bool forward, const char* x_name,
                      const char* out_name) {
  CIMPC_CHECK_SIZE(q.size(), model.nq, "q");
  CIMPC_CHECK_SIZE(x.size(), model.nv, x_name);
  CIMPC_CHECK_SIZE(out.size(), model.nv, out_name);
  cimpc::check_all_finite(q, "'q'");
  cimpc::check_all_finite(x, std::string("'") + x_name + "'");
  for (int b = 1; b < model.nbodies; ++b) {
    const int iv = model.idx_v[b];
    if (model.joint_type[b] != JointType::kFree) {
      out[iv] = x[iv];
      continue;
    }
    const Matrix3<Scalar> R =
        free_joint_rotation(model, q, b, q_in_cimpc_layout, convention, "q");
    if (forward)
      free_to_other<Scalar>(convention, R, x.template segment<6>(iv), out.template segment<6>(iv));
    else
      free_from_other<Scalar>(convention, R, x.template segment<6>(iv),
                              out.template segment<6>(iv));
  }
}

/// out = T M T^T (forward) or T^T M T (backward): the vector map on every column, then on
/// every row.
template <typename Scalar>
void transform_square(const ModelTpl<Scalar>& model, StateConvention convention,
                      ConstRefVectorX<Scalar> q, bool q_in_cimpc_layout,
                      ConstRefMatrixX<Scalar> M, RefMatrixX<Scalar> out,
                      bool forward) {
  CIMPC_CHECK_SIZE(q.size(), model.nq, "q");
  CIMPC_CHECK_SIZE(M.rows(), model.nv, "M (rows)");
  CIMPC_CHECK_SIZE(M.cols(), model.nv, "M (cols)");
  CIMPC_CHECK_SIZE(out.rows(), model.nv, "M_out (rows)");
  CIMPC_CHECK_SIZE(out.cols(), model.nv, "M_out (cols)");
  cimpc::check_all_finite(q, "'q'");
  cimpc::check_all_finite(M, "'M'");
  out = M;
  for (int b = 1; b < model.nbodies; ++b) {
    if (model.joint_type[b] != JointType::kFree) continue;
    const int iv = model.idx_v[b];
    const Matrix3<Scalar> R =
        free_joint_rotation(model, q, b, q_in_cimpc_layout, convention, "q");
    for (int c = 0; c < model.nv; ++c) {
      const Vector6<Scalar> col = out.template block<6, 1>(iv, c);
      if (forward)
        free_to_other<Scalar>(convention, R, col, out.template block<6, 1>(iv, c));
      else
        free_from_other<Scalar>(convention, R, col, out.template block<6, 1>(iv, c));
    }
    for (int r = 0; r < model.nv; ++r) {
      const Vector6<Scalar> row = out.template block<1, 6>(r, iv).transpose();
      Vector6<Scalar> mapped;
      if (forward)
        free_to_other<Scalar>(convention, R, row, mapped);
      else
        free_from_other<Scalar>(convention, R, row, mapped);
      out.template block<1, 6>(r, iv) = mapped.transpose();
    }
  }
}

/// out = J T^T (forward) or J_other T (backward): the inverse vector map on every row.
template <typename Scalar>
void transform_jacobian(const ModelTpl<Scalar>& model, StateConvention convention,
                        ConstRefVectorX<Scalar> q, bool q_in_cimpc_layout,
                        ConstRefMatrixX<Scalar> J, RefMatrixX<Scalar> out,
                        bool forward) {
  CIMPC_CHECK_SIZE(q.size(), model.nq, "q");
  CIMPC_CHECK_SIZE(J.cols(), model.nv, "J (cols)");
  CIMPC_CHECK_SIZE(out.rows(), J.rows(), "J_out (rows)");
  CIMPC_CHECK_SIZE(out.cols(), model.nv, "J_out (cols)");
  cimpc::check_all_finite(q, "'q'");
  cimpc::check_all_finite(J, "'J'");
  out = J;
  for (int b = 1; b < model.nbodies; ++b) {
    if (model.joint_type[b] != JointType::kFree) continue;
    const int iv = model.idx_v[b];
    const Matrix3<Scalar> R =
        free_joint_rotation(model, q, b, q_in_cimpc_layout, convention, "q");
    for (int r = 0; r < J.rows(); ++r) {
      const Vector6<Scalar> row = out.template block<1, 6>(r, iv).transpose();
      Vector6<Scalar> mapped;
      // J_other = J T^T: each row is mapped by T (rows of J are covectors, like tau)
      if (forward)
        free_to_other<Scalar>(convention, R, row, mapped);
      else
        free_from_other<Scalar>(convention, R, row, mapped);
      out.template block<1, 6>(r, iv) = mapped.transpose();
    }
  }
}

template <typename Scalar>
void q_to_other(const ModelTpl<Scalar>& model, StateConvention convention,
                ConstRefVectorX<Scalar> q, RefVectorX<Scalar> q_other) {
  CIMPC_CHECK_SIZE(q.size(), model.nq, "q");
  CIMPC_CHECK_SIZE(q_other.size(), model.nq, "q_out");
  cimpc::check_all_finite(q, "'q'");
  for (int b = 1; b < model.nbodies; ++b) {
    const int iq = model.idx_q[b];
    if (model.joint_type[b] != JointType::kFree) {
      q_other[iq] = q[iq];
      continue;
    }
    free_joint_rotation(model, q, b, true, convention, "q");  // unit check only
    const Vector4<Scalar> wxyz = q.template segment<4>(iq);
    const Vector3<Scalar> p = q.template segment<3>(iq + 4);
    q_other.template segment<3>(iq) = p;
    if (convention == StateConvention::kMujoco) {
      q_other.template segment<4>(iq + 3) = wxyz;
    } else {
      q_other.template segment<3>(iq + 3) = wxyz.template tail<3>();
      q_other[iq + 6] = wxyz[0];
    }
  }
}

template <typename Scalar>
void q_from_other(const ModelTpl<Scalar>& model, StateConvention convention,
                  ConstRefVectorX<Scalar> q_other, RefVectorX<Scalar> q) {
  CIMPC_CHECK_SIZE(q_other.size(), model.nq, "q_in");
  CIMPC_CHECK_SIZE(q.size(), model.nq, "q");
  cimpc::check_all_finite(q_other, "'q_in'");
  for (int b = 1; b < model.nbodies; ++b) {
    const int iq = model.idx_q[b];
    if (model.joint_type[b] != JointType::kFree) {
      q[iq] = q_other[iq];
      continue;
    }
    free_joint_rotation(model, q_other, b, false, convention, "q_in");  // unit check only
    const Vector3<Scalar> p = q_other.template segment<3>(iq);
    if (convention == StateConvention::kMujoco) {
      q.template segment<4>(iq) = q_other.template segment<4>(iq + 3);
    } else {
      q[iq] = q_other[iq + 6];
      q.template segment<3>(iq + 1) = q_other.template segment<3>(iq + 3);
    }
    q.template segment<3>(iq + 4) = p;
  }
}

}  // namespace cimpc::internal::layout

namespace cimpc {

// ----- MuJoCo: qpos = [p, Q (w,x,y,z), s], qvel = [v_WB in W, w_WB in B, sdot] -----
// Functions named *_to_mujoco take the cimpc q; *_from_mujoco take MuJoCo's qpos.
// Writing overloads (last argument an output of the right size) never allocate.

/// cimpc q -> MuJoCo qpos (size model.nq each).
template <typename Scalar>
void q_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                 RefVectorX<Scalar> q_mj) {
  cimpc::internal::layout::q_to_other(model, StateConvention::kMujoco, q, q_mj);
}

/// MuJoCo qpos -> cimpc q (size model.nq each).
template <typename Scalar>
void q_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj,
                   RefVectorX<Scalar> q) {
  cimpc::internal::layout::q_from_other(model, StateConvention::kMujoco, q_mj, q);
}

/// cimpc v -> MuJoCo qvel: v_mj = T(q) v. @param q cimpc configuration (size model.nq)
template <typename Scalar>
void v_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                 ConstRefVectorX<Scalar> v, RefVectorX<Scalar> v_mj) {
  cimpc::internal::layout::transform_vector(model, StateConvention::kMujoco, q, true, v, v_mj, true, "v", "v_mj");
}

/// MuJoCo qvel -> cimpc v: v = T^T v_mj. @param q_mj MuJoCo qpos (size model.nq)
template <typename Scalar>
void v_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj,
                   ConstRefVectorX<Scalar> v_mj, RefVectorX<Scalar> v) {
  cimpc::internal::layout::transform_vector(model, StateConvention::kMujoco, q_mj, false, v_mj, v, false, "v_mj",
                             "v");
}

/// cimpc a -> MuJoCo qacc: a_mj = T(q) a (no bias term, see the file comment).
template <typename Scalar>
void a_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                 ConstRefVectorX<Scalar> a, RefVectorX<Scalar> a_mj) {
  cimpc::internal::layout::transform_vector(model, StateConvention::kMujoco, q, true, a, a_mj, true, "a", "a_mj");
}

/// MuJoCo qacc -> cimpc a.
template <typename Scalar>
void a_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj,
                   ConstRefVectorX<Scalar> a_mj, RefVectorX<Scalar> a) {
  cimpc::internal::layout::transform_vector(model, StateConvention::kMujoco, q_mj, false, a_mj, a, false, "a_mj",
                             "a");
}

/// cimpc generalized force -> MuJoCo qfrc (pairs with qvel by power): tau_mj = T(q) tau.
template <typename Scalar>
void tau_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                   ConstRefVectorX<Scalar> tau, RefVectorX<Scalar> tau_mj) {
  cimpc::internal::layout::transform_vector(model, StateConvention::kMujoco, q, true, tau, tau_mj, true, "tau",
                             "tau_mj");
}

/// MuJoCo qfrc -> cimpc generalized force: tau = T^T tau_mj.
template <typename Scalar>
void tau_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj,
                     ConstRefVectorX<Scalar> tau_mj, RefVectorX<Scalar> tau) {
  cimpc::internal::layout::transform_vector(model, StateConvention::kMujoco, q_mj, false, tau_mj, tau, false,
                             "tau_mj", "tau");
}

/// cimpc mass matrix -> MuJoCo's (mj_fullM): M_mj = T M T^T (nv x nv each).
template <typename Scalar>
void mass_matrix_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                           ConstRefMatrixX<Scalar> M, RefMatrixX<Scalar> M_mj) {
  cimpc::internal::layout::transform_square(model, StateConvention::kMujoco, q, true, M, M_mj, true);
}

/// MuJoCo mass matrix -> cimpc's: M = T^T M_mj T.
template <typename Scalar>
void mass_matrix_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj,
                             ConstRefMatrixX<Scalar> M_mj, RefMatrixX<Scalar> M) {
  cimpc::internal::layout::transform_square(model, StateConvention::kMujoco, q_mj, false, M_mj, M, false);
}

/// cimpc Jacobian (k x nv, J v = quantity) -> MuJoCo's (mj_jac; J_mj v_mj = J v): J_mj = J T^T.
template <typename Scalar>
void jacobian_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                        ConstRefMatrixX<Scalar> J, RefMatrixX<Scalar> J_mj) {
  cimpc::internal::layout::transform_jacobian(model, StateConvention::kMujoco, q, true, J, J_mj, true);
}

/// MuJoCo Jacobian -> cimpc's: J = J_mj T.
template <typename Scalar>
void jacobian_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj,
                          ConstRefMatrixX<Scalar> J_mj, RefMatrixX<Scalar> J) {
  cimpc::internal::layout::transform_jacobian(model, StateConvention::kMujoco, q_mj, false, J_mj, J, false);
}

// Returning overloads (allocate the result).

template <typename Scalar>
VectorX<Scalar> q_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q) {
  VectorX<Scalar> out(model.nq);
  q_to_mujoco(model, q, out);
  return out;
}
template <typename Scalar>
VectorX<Scalar> q_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj) {
  VectorX<Scalar> out(model.nq);
  q_from_mujoco(model, q_mj, out);
  return out;
}
template <typename Scalar>
VectorX<Scalar> v_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                            ConstRefVectorX<Scalar> v) {
  VectorX<Scalar> out(model.nv);
  v_to_mujoco(model, q, v, out);
  return out;
}
template <typename Scalar>
VectorX<Scalar> v_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj,
                              ConstRefVectorX<Scalar> v_mj) {
  VectorX<Scalar> out(model.nv);
  v_from_mujoco(model, q_mj, v_mj, out);
  return out;
}
template <typename Scalar>
VectorX<Scalar> a_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                            ConstRefVectorX<Scalar> a) {
  VectorX<Scalar> out(model.nv);
  a_to_mujoco(model, q, a, out);
  return out;
}
template <typename Scalar>
VectorX<Scalar> a_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj,
                              ConstRefVectorX<Scalar> a_mj) {
  VectorX<Scalar> out(model.nv);
  a_from_mujoco(model, q_mj, a_mj, out);
  return out;
}
template <typename Scalar>
VectorX<Scalar> tau_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                              ConstRefVectorX<Scalar> tau) {
  VectorX<Scalar> out(model.nv);
  tau_to_mujoco(model, q, tau, out);
  return out;
}
template <typename Scalar>
VectorX<Scalar> tau_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj,
                                ConstRefVectorX<Scalar> tau_mj) {
  VectorX<Scalar> out(model.nv);
  tau_from_mujoco(model, q_mj, tau_mj, out);
  return out;
}
template <typename Scalar>
MatrixX<Scalar> mass_matrix_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                                      ConstRefMatrixX<Scalar> M) {
  MatrixX<Scalar> out(model.nv, model.nv);
  mass_matrix_to_mujoco(model, q, M, out);
  return out;
}
template <typename Scalar>
MatrixX<Scalar> mass_matrix_from_mujoco(const ModelTpl<Scalar>& model,
                                        ConstRefVectorX<Scalar> q_mj,
                                        ConstRefMatrixX<Scalar> M_mj) {
  MatrixX<Scalar> out(model.nv, model.nv);
  mass_matrix_from_mujoco(model, q_mj, M_mj, out);
  return out;
}
template <typename Scalar>
MatrixX<Scalar> jacobian_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj,
                                     ConstRefMatrixX<Scalar> J_mj) {
  MatrixX<Scalar> out(J_mj.rows(), model.nv);
  jacobian_from_mujoco(model, q_mj, J_mj, out);
  return out;
}
template <typename Scalar>
MatrixX<Scalar> jacobian_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                                   ConstRefMatrixX<Scalar> J) {
  MatrixX<Scalar> out(J.rows(), model.nv);
  jacobian_to_mujoco(model, q, J, out);
  return out;
}

// ----- Pinocchio free flyer: q = [p, Q (x,y,z,w), s], v = [v_WB in B, w_WB in B, sdot] -----
// (pinocchio::LOCAL convention of JointModelFreeFlyer). *_to_ take the cimpc q, *_from_
// take Pinocchio's q.

template <typename Scalar>
VectorX<Scalar> q_to_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q) {
  VectorX<Scalar> out(model.nq);
  cimpc::internal::layout::q_to_other(model, StateConvention::kPinocchio, q, out);
  return out;
}
template <typename Scalar>
VectorX<Scalar> q_from_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_pin) {
  VectorX<Scalar> out(model.nq);
  cimpc::internal::layout::q_from_other(model, StateConvention::kPinocchio, q_pin, out);
  return out;
}
/// v_pin = T(q) v.
template <typename Scalar>
VectorX<Scalar> v_to_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                               ConstRefVectorX<Scalar> v) {
  VectorX<Scalar> out(model.nv);
  cimpc::internal::layout::transform_vector(model, StateConvention::kPinocchio, q, true, v, out, true, "v",
                             "v_pin");
  return out;
}
template <typename Scalar>
VectorX<Scalar> v_from_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_pin,
                                 ConstRefVectorX<Scalar> v_pin) {
  VectorX<Scalar> out(model.nv);
  cimpc::internal::layout::transform_vector(model, StateConvention::kPinocchio, q_pin, false, v_pin, out, false,
                             "v_pin", "v");
  return out;
}
/// a_pin = T(q) a + [-w_B x v_B; 0] per free joint (v is needed for the bias term).
template <typename Scalar>
VectorX<Scalar> a_to_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                               ConstRefVectorX<Scalar> v, ConstRefVectorX<Scalar> a) {
  VectorX<Scalar> out(model.nv);
  cimpc::internal::layout::transform_vector(model, StateConvention::kPinocchio, q, true, a, out, true, "a",
                             "a_pin");
  const VectorX<Scalar> v_pin = v_to_pinocchio(model, q, v);
  for (int b = 1; b < model.nbodies; ++b) {
    if (model.joint_type[b] != JointType::kFree) continue;
    const int iv = model.idx_v[b];
    const Vector3<Scalar> v_B = v_pin.template segment<3>(iv), w_B = v_pin.template segment<3>(iv + 3);
    out.template segment<3>(iv) -= w_B.cross(v_B);
  }
  return out;
}
/// a = T^T (a_pin - [-w_B x v_B; 0]). @param v_pin Pinocchio's velocity
template <typename Scalar>
VectorX<Scalar> a_from_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_pin,
                                 ConstRefVectorX<Scalar> v_pin, ConstRefVectorX<Scalar> a_pin) {
  CIMPC_CHECK_SIZE(v_pin.size(), model.nv, "v_pin");
  CIMPC_CHECK_SIZE(a_pin.size(), model.nv, "a_pin");
  VectorX<Scalar> unbiased = a_pin;
  for (int b = 1; b < model.nbodies; ++b) {
    if (model.joint_type[b] != JointType::kFree) continue;
    const int iv = model.idx_v[b];
    const Vector3<Scalar> v_B = v_pin.template segment<3>(iv), w_B = v_pin.template segment<3>(iv + 3);
    unbiased.template segment<3>(iv) += w_B.cross(v_B);
  }
  VectorX<Scalar> out(model.nv);
  cimpc::internal::layout::transform_vector(model, StateConvention::kPinocchio, q_pin, false, unbiased, out,
                             false, "a_pin", "a");
  return out;
}
/// tau_pin = T(q) tau.
template <typename Scalar>
VectorX<Scalar> tau_to_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                                 ConstRefVectorX<Scalar> tau) {
  VectorX<Scalar> out(model.nv);
  cimpc::internal::layout::transform_vector(model, StateConvention::kPinocchio, q, true, tau, out, true, "tau",
                             "tau_pin");
  return out;
}
template <typename Scalar>
VectorX<Scalar> tau_from_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_pin,
                                   ConstRefVectorX<Scalar> tau_pin) {
  VectorX<Scalar> out(model.nv);
  cimpc::internal::layout::transform_vector(model, StateConvention::kPinocchio, q_pin, false, tau_pin, out, false,
                             "tau_pin", "tau");
  return out;
}
/// M_pin = T M T^T.
template <typename Scalar>
MatrixX<Scalar> mass_matrix_to_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q,
                                         ConstRefMatrixX<Scalar> M) {
  MatrixX<Scalar> out(model.nv, model.nv);
  cimpc::internal::layout::transform_square(model, StateConvention::kPinocchio, q, true, M, out, true);
  return out;
}
template <typename Scalar>
MatrixX<Scalar> mass_matrix_from_pinocchio(const ModelTpl<Scalar>& model,
                                           ConstRefVectorX<Scalar> q_pin,
                                           ConstRefMatrixX<Scalar> M_pin) {
  MatrixX<Scalar> out(model.nv, model.nv);
  cimpc::internal::layout::transform_square(model, StateConvention::kPinocchio, q_pin, false, M_pin, out, false);
  return out;
}

}  // namespace cimpc
