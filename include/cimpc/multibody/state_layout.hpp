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

/// Which way a conversion goes. The configuration argument is in the layout the data comes
/// from: cimpc's q for kToOther, the other program's for kFromOther.
enum class LayoutDirection { kToOther, kFromOther };

/// How a matrix transforms (vectors: v, a without bias, tau all map by T).
enum class LayoutMatrix {
  kMassMatrix,  ///< M_other = T M T^T
  kJacobian,    ///< J_other = J T^T
};

namespace internal::layout {

/// The table of conversions: how each convention stores a free joint. Both foreign layouts put
/// the position first and the linear velocity first; they differ in the quaternion's order and
/// in which velocity parts they express in the body frame.
struct ConventionRow {
  const char* name;
  bool quaternion_xyzw;  ///< Q stored (x, y, z, w) instead of (w, x, y, z)
  bool linear_in_body;   ///< v_WB expressed in B (else in W)
  bool angular_in_body;  ///< w_WB expressed in B (else in W)
};
inline constexpr ConventionRow kConventions[] = {
    /* kMujoco    */ {"MuJoCo", false, false, true},
    /* kPinocchio */ {"Pinocchio", true, true, true},
};
inline const ConventionRow& row_of(StateConvention convention) {
  return kConventions[static_cast<int>(convention)];
}

/// Rotation R_WB of the free joint of body b, read from q in the layout `direction` takes
/// configurations in; throws ConfigError on a non-unit or non-finite quaternion.
template <typename Scalar>
Matrix3<Scalar> free_joint_rotation(const ModelTpl<Scalar>& model, StateConvention convention,
                                    LayoutDirection direction, ConstRefVectorX<Scalar> q, int b,
                                    const char* name) {
  const int iq = model.idx_q[b];
  Vector4<Scalar> wxyz;
  if (direction == LayoutDirection::kToOther) {
    wxyz = q.template segment<4>(iq);
  } else if (!row_of(convention).quaternion_xyzw) {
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

/// One free joint's six velocity-like entries: x_other = T x (kToOther; cimpc's [w; v] to the
/// other's [v; w], each part rotated into B where the row says so) or x = T^T x_other.
template <typename Scalar, typename In, typename Out>
void map_free_joint(const ConventionRow& row, LayoutDirection direction, const Matrix3<Scalar>& R,
                    const Eigen::MatrixBase<In>& x, Eigen::MatrixBase<Out> const& out_const) {
  auto& out = const_cast<Eigen::MatrixBase<Out>&>(out_const);  // Eigen's idiom for block outputs
  if (direction == LayoutDirection::kToOther) {
    const Vector3<Scalar> ang = x.template segment<3>(0), lin = x.template segment<3>(3);
    out.template segment<3>(0) = row.linear_in_body ? Vector3<Scalar>(R.transpose() * lin) : lin;
    out.template segment<3>(3) = row.angular_in_body ? Vector3<Scalar>(R.transpose() * ang) : ang;
  } else {
    const Vector3<Scalar> lin = x.template segment<3>(0), ang = x.template segment<3>(3);
    out.template segment<3>(0) = row.angular_in_body ? Vector3<Scalar>(R * ang) : ang;
    out.template segment<3>(3) = row.linear_in_body ? Vector3<Scalar>(R * lin) : lin;
  }
}

}  // namespace internal::layout

/// Converts a velocity-like vector (v, a without Pinocchio's bias, tau) between cimpc's layout
/// and `convention`'s: out = T(q) x (kToOther) or T^T x (kFromOther). Joints other than free
/// ones are copied. Names are the arguments' names in error messages.
template <typename Scalar>
void convert_vector(const ModelTpl<Scalar>& model, StateConvention convention, LayoutDirection direction,
                    ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> x, RefVectorX<Scalar> out,
                    const char* x_name = "x", const char* out_name = "out") {
  namespace layout = internal::layout;
  CIMPC_CHECK_SIZE(q.size(), model.nq, "q");
  CIMPC_CHECK_SIZE(x.size(), model.nv, x_name);
  CIMPC_CHECK_SIZE(out.size(), model.nv, out_name);
  check_all_finite(q, "'q'");
  check_all_finite(x, std::string("'") + x_name + "'");
  for (int b = 1; b < model.nbodies; ++b) {
    const int iv = model.idx_v[b];
    if (model.joint_type[b] != JointType::kFree) {
      out[iv] = x[iv];
      continue;
    }
    const Matrix3<Scalar> R = layout::free_joint_rotation(model, convention, direction, q, b, "q");
    layout::map_free_joint(layout::row_of(convention), direction, R, x.template segment<6>(iv),
                           out.template segment<6>(iv));
  }
}

/// Converts an nv x nv mass matrix (T M T^T) or a k x nv Jacobian (J T^T) between layouts; the
/// inverse maps for kFromOther. A mass matrix maps on every column, then on every row; a
/// Jacobian's rows are covectors, like tau, and map as vectors.
template <typename Scalar>
void convert_matrix(const ModelTpl<Scalar>& model, StateConvention convention, LayoutDirection direction,
                    LayoutMatrix kind, ConstRefVectorX<Scalar> q, ConstRefMatrixX<Scalar> M,
                    RefMatrixX<Scalar> out) {
  namespace layout = internal::layout;
  const bool square = kind == LayoutMatrix::kMassMatrix;
  const char* name = square ? "M" : "J";
  CIMPC_CHECK_SIZE(q.size(), model.nq, "q");
  if (square) CIMPC_CHECK_SIZE(M.rows(), model.nv, "M (rows)");
  CIMPC_CHECK_SIZE(M.cols(), model.nv, std::string(name) + " (cols)");
  CIMPC_CHECK_SIZE(out.rows(), M.rows(), std::string(name) + "_out (rows)");
  CIMPC_CHECK_SIZE(out.cols(), model.nv, std::string(name) + "_out (cols)");
  check_all_finite(q, "'q'");
  check_all_finite(M, std::string("'") + name + "'");
  const layout::ConventionRow& row = layout::row_of(convention);
  out = M;
  for (int b = 1; b < model.nbodies; ++b) {
    if (model.joint_type[b] != JointType::kFree) continue;
    const int iv = model.idx_v[b];
    const Matrix3<Scalar> R = layout::free_joint_rotation(model, convention, direction, q, b, "q");
    if (square) {
      for (int c = 0; c < model.nv; ++c) {
        const Vector6<Scalar> col = out.template block<6, 1>(iv, c);
        layout::map_free_joint(row, direction, R, col, out.template block<6, 1>(iv, c));
      }
    }
    for (int r = 0; r < out.rows(); ++r) {
      const Vector6<Scalar> in_row = out.template block<1, 6>(r, iv).transpose();
      Vector6<Scalar> mapped;
      layout::map_free_joint(row, direction, R, in_row, mapped);
      out.template block<1, 6>(r, iv) = mapped.transpose();
    }
  }
}

/// Converts a configuration: cimpc's [Q (w,x,y,z), p] per free joint to `convention`'s [p, Q in
/// its order] (kToOther) or back. Checks that each free joint's quaternion is unit.
template <typename Scalar>
void convert_configuration(const ModelTpl<Scalar>& model, StateConvention convention,
                           LayoutDirection direction, ConstRefVectorX<Scalar> q_in, RefVectorX<Scalar> q_out) {
  namespace layout = internal::layout;
  const bool to_other = direction == LayoutDirection::kToOther;
  const char* in_name = to_other ? "q" : "q_in";
  CIMPC_CHECK_SIZE(q_in.size(), model.nq, in_name);
  CIMPC_CHECK_SIZE(q_out.size(), model.nq, to_other ? "q_out" : "q");
  check_all_finite(q_in, std::string("'") + in_name + "'");
  const bool xyzw = layout::row_of(convention).quaternion_xyzw;
  for (int b = 1; b < model.nbodies; ++b) {
    const int iq = model.idx_q[b];
    if (model.joint_type[b] != JointType::kFree) {
      q_out[iq] = q_in[iq];
      continue;
    }
    layout::free_joint_rotation(model, convention, direction, q_in, b, in_name);  // unit check only
    if (to_other) {
      const Vector4<Scalar> wxyz = q_in.template segment<4>(iq);
      const Vector3<Scalar> p = q_in.template segment<3>(iq + 4);
      q_out.template segment<3>(iq) = p;
      if (xyzw) {
        q_out.template segment<3>(iq + 3) = wxyz.template tail<3>();
        q_out[iq + 6] = wxyz[0];
      } else {
        q_out.template segment<4>(iq + 3) = wxyz;
      }
    } else {
      const Vector3<Scalar> p = q_in.template segment<3>(iq);
      if (xyzw) {
        q_out[iq] = q_in[iq + 6];
        q_out.template segment<3>(iq + 1) = q_in.template segment<3>(iq + 3);
      } else {
        q_out.template segment<4>(iq) = q_in.template segment<4>(iq + 3);
      }
      q_out.template segment<3>(iq + 4) = p;
    }
  }
}

// ----- Named conversions: MuJoCo qpos = [p, Q (w,x,y,z), s], qvel = [v_WB in W, w_WB in B, sdot];
// Pinocchio free flyer (LOCAL) q = [p, Q (x,y,z,w), s], v = [v_WB in B, w_WB in B, sdot].
// *_to_* take the cimpc q, *_from_* the other program's. The writing overloads (last argument
// an output of the right size) never allocate; the returning ones allocate the result.

template <typename Scalar>
void q_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, RefVectorX<Scalar> q_mj) {
  convert_configuration(model, StateConvention::kMujoco, LayoutDirection::kToOther, q, q_mj);
}
template <typename Scalar>
void q_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj, RefVectorX<Scalar> q) {
  convert_configuration(model, StateConvention::kMujoco, LayoutDirection::kFromOther, q_mj, q);
}

/// velocity: v_mj = T(q) v; back: v = T^T v_mj
template <typename Scalar>
void v_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v, RefVectorX<Scalar> v_mj) {
  convert_vector(model, StateConvention::kMujoco, LayoutDirection::kToOther, q, v, v_mj, "v", "v_mj");
}
template <typename Scalar>
void v_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj, ConstRefVectorX<Scalar> v_mj, RefVectorX<Scalar> v) {
  convert_vector(model, StateConvention::kMujoco, LayoutDirection::kFromOther, q_mj, v_mj, v, "v_mj", "v");
}

/// acceleration (no bias term for MuJoCo): a_mj = T(q) a; back: a = T^T a_mj
template <typename Scalar>
void a_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> a, RefVectorX<Scalar> a_mj) {
  convert_vector(model, StateConvention::kMujoco, LayoutDirection::kToOther, q, a, a_mj, "a", "a_mj");
}
template <typename Scalar>
void a_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj, ConstRefVectorX<Scalar> a_mj, RefVectorX<Scalar> a) {
  convert_vector(model, StateConvention::kMujoco, LayoutDirection::kFromOther, q_mj, a_mj, a, "a_mj", "a");
}

/// generalized force (pairs with qvel by power): tau_mj = T(q) tau; back: tau = T^T tau_mj
template <typename Scalar>
void tau_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> tau, RefVectorX<Scalar> tau_mj) {
  convert_vector(model, StateConvention::kMujoco, LayoutDirection::kToOther, q, tau, tau_mj, "tau", "tau_mj");
}
template <typename Scalar>
void tau_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj, ConstRefVectorX<Scalar> tau_mj, RefVectorX<Scalar> tau) {
  convert_vector(model, StateConvention::kMujoco, LayoutDirection::kFromOther, q_mj, tau_mj, tau, "tau_mj", "tau");
}

/// mass matrix (mj_fullM): M_mj = T M T^T
template <typename Scalar>
void mass_matrix_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefMatrixX<Scalar> M, RefMatrixX<Scalar> M_mj) {
  convert_matrix(model, StateConvention::kMujoco, LayoutDirection::kToOther, LayoutMatrix::kMassMatrix, q, M, M_mj);
}
template <typename Scalar>
void mass_matrix_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj, ConstRefMatrixX<Scalar> M_mj, RefMatrixX<Scalar> M) {
  convert_matrix(model, StateConvention::kMujoco, LayoutDirection::kFromOther, LayoutMatrix::kMassMatrix, q_mj, M_mj, M);
}

/// Jacobian (mj_jac; J_mj v_mj = J v): J_mj = J T^T
template <typename Scalar>
void jacobian_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefMatrixX<Scalar> J, RefMatrixX<Scalar> J_mj) {
  convert_matrix(model, StateConvention::kMujoco, LayoutDirection::kToOther, LayoutMatrix::kJacobian, q, J, J_mj);
}
template <typename Scalar>
void jacobian_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj, ConstRefMatrixX<Scalar> J_mj, RefMatrixX<Scalar> J) {
  convert_matrix(model, StateConvention::kMujoco, LayoutDirection::kFromOther, LayoutMatrix::kJacobian, q_mj, J_mj, J);
}

// Returning overloads.

template <typename Scalar>
VectorX<Scalar> q_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q) {
  VectorX<Scalar> out(model.nq);
  convert_configuration(model, StateConvention::kMujoco, LayoutDirection::kToOther, q, out);
  return out;
}
template <typename Scalar>
VectorX<Scalar> q_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj) {
  VectorX<Scalar> out(model.nq);
  convert_configuration(model, StateConvention::kMujoco, LayoutDirection::kFromOther, q_mj, out);
  return out;
}

template <typename Scalar>
VectorX<Scalar> v_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v) {
  VectorX<Scalar> out(model.nv);
  convert_vector(model, StateConvention::kMujoco, LayoutDirection::kToOther, q, v, out, "v", "v_mj");
  return out;
}
template <typename Scalar>
VectorX<Scalar> v_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj, ConstRefVectorX<Scalar> v_mj) {
  VectorX<Scalar> out(model.nv);
  convert_vector(model, StateConvention::kMujoco, LayoutDirection::kFromOther, q_mj, v_mj, out, "v_mj", "v");
  return out;
}

template <typename Scalar>
VectorX<Scalar> tau_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> tau) {
  VectorX<Scalar> out(model.nv);
  convert_vector(model, StateConvention::kMujoco, LayoutDirection::kToOther, q, tau, out, "tau", "tau_mj");
  return out;
}
template <typename Scalar>
VectorX<Scalar> tau_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj, ConstRefVectorX<Scalar> tau_mj) {
  VectorX<Scalar> out(model.nv);
  convert_vector(model, StateConvention::kMujoco, LayoutDirection::kFromOther, q_mj, tau_mj, out, "tau_mj", "tau");
  return out;
}

template <typename Scalar>
VectorX<Scalar> a_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> a) {
  VectorX<Scalar> out(model.nv);
  convert_vector(model, StateConvention::kMujoco, LayoutDirection::kToOther, q, a, out, "a", "a_mj");
  return out;
}
template <typename Scalar>
VectorX<Scalar> a_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj, ConstRefVectorX<Scalar> a_mj) {
  VectorX<Scalar> out(model.nv);
  convert_vector(model, StateConvention::kMujoco, LayoutDirection::kFromOther, q_mj, a_mj, out, "a_mj", "a");
  return out;
}

template <typename Scalar>
MatrixX<Scalar> mass_matrix_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefMatrixX<Scalar> M) {
  MatrixX<Scalar> out(M.rows(), model.nv);
  convert_matrix(model, StateConvention::kMujoco, LayoutDirection::kToOther, LayoutMatrix::kMassMatrix, q, M, out);
  return out;
}
template <typename Scalar>
MatrixX<Scalar> mass_matrix_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj, ConstRefMatrixX<Scalar> M_mj) {
  MatrixX<Scalar> out(M_mj.rows(), model.nv);
  convert_matrix(model, StateConvention::kMujoco, LayoutDirection::kFromOther, LayoutMatrix::kMassMatrix, q_mj, M_mj, out);
  return out;
}

template <typename Scalar>
MatrixX<Scalar> jacobian_to_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefMatrixX<Scalar> J) {
  MatrixX<Scalar> out(J.rows(), model.nv);
  convert_matrix(model, StateConvention::kMujoco, LayoutDirection::kToOther, LayoutMatrix::kJacobian, q, J, out);
  return out;
}
template <typename Scalar>
MatrixX<Scalar> jacobian_from_mujoco(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_mj, ConstRefMatrixX<Scalar> J_mj) {
  MatrixX<Scalar> out(J_mj.rows(), model.nv);
  convert_matrix(model, StateConvention::kMujoco, LayoutDirection::kFromOther, LayoutMatrix::kJacobian, q_mj, J_mj, out);
  return out;
}

template <typename Scalar>
VectorX<Scalar> q_to_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q) {
  VectorX<Scalar> out(model.nq);
  convert_configuration(model, StateConvention::kPinocchio, LayoutDirection::kToOther, q, out);
  return out;
}
template <typename Scalar>
VectorX<Scalar> q_from_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_pin) {
  VectorX<Scalar> out(model.nq);
  convert_configuration(model, StateConvention::kPinocchio, LayoutDirection::kFromOther, q_pin, out);
  return out;
}

template <typename Scalar>
VectorX<Scalar> v_to_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v) {
  VectorX<Scalar> out(model.nv);
  convert_vector(model, StateConvention::kPinocchio, LayoutDirection::kToOther, q, v, out, "v", "v_pin");
  return out;
}
template <typename Scalar>
VectorX<Scalar> v_from_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_pin, ConstRefVectorX<Scalar> v_pin) {
  VectorX<Scalar> out(model.nv);
  convert_vector(model, StateConvention::kPinocchio, LayoutDirection::kFromOther, q_pin, v_pin, out, "v_pin", "v");
  return out;
}

template <typename Scalar>
VectorX<Scalar> tau_to_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> tau) {
  VectorX<Scalar> out(model.nv);
  convert_vector(model, StateConvention::kPinocchio, LayoutDirection::kToOther, q, tau, out, "tau", "tau_pin");
  return out;
}
template <typename Scalar>
VectorX<Scalar> tau_from_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_pin, ConstRefVectorX<Scalar> tau_pin) {
  VectorX<Scalar> out(model.nv);
  convert_vector(model, StateConvention::kPinocchio, LayoutDirection::kFromOther, q_pin, tau_pin, out, "tau_pin", "tau");
  return out;
}

template <typename Scalar>
MatrixX<Scalar> mass_matrix_to_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefMatrixX<Scalar> M) {
  MatrixX<Scalar> out(M.rows(), model.nv);
  convert_matrix(model, StateConvention::kPinocchio, LayoutDirection::kToOther, LayoutMatrix::kMassMatrix, q, M, out);
  return out;
}
template <typename Scalar>
MatrixX<Scalar> mass_matrix_from_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_pin, ConstRefMatrixX<Scalar> M_pin) {
  MatrixX<Scalar> out(M_pin.rows(), model.nv);
  convert_matrix(model, StateConvention::kPinocchio, LayoutDirection::kFromOther, LayoutMatrix::kMassMatrix, q_pin, M_pin, out);
  return out;
}

/// a_pin = T(q) a + [-w_B x v_B; 0] per free joint: Pinocchio's free-flyer acceleration is the
/// derivative of its body-frame twist (v is needed for the bias term).
template <typename Scalar>
VectorX<Scalar> a_to_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v, ConstRefVectorX<Scalar> a) {
  VectorX<Scalar> out(model.nv);
  convert_vector(model, StateConvention::kPinocchio, LayoutDirection::kToOther, q, a, out, "a", "a_pin");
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
VectorX<Scalar> a_from_pinocchio(const ModelTpl<Scalar>& model, ConstRefVectorX<Scalar> q_pin, ConstRefVectorX<Scalar> v_pin, ConstRefVectorX<Scalar> a_pin) {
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
  convert_vector(model, StateConvention::kPinocchio, LayoutDirection::kFromOther, q_pin, unbiased, out, "a_pin", "a");
  return out;
}

}  // namespace cimpc
