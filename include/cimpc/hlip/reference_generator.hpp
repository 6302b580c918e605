#pragma once

#include <cmath>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/hlip/conventions.hpp"
#include "cimpc/hlip/blending.hpp"
#include "cimpc/hlip/common.hpp"
#include "cimpc/hlip/gait.hpp"
#include "cimpc/hlip/hlip3d.hpp"
#include "cimpc/hlip/leg_inverse_kinematics.hpp"

/// Closed-form pieces of a biped's whole-body reference (docs/method/hlip.md; paper
/// Sec. III-B, III-C): task-space targets per knot from the HLIP plan, leg IK, the base reference
/// from the commands, the standing reference, the blend, and make_whole_body_reference() that
/// chains them. The robot enters as a BodyLayout (where its legs and arms sit in q and v) and a
/// LegGeometry, both measured from its model by control::make_biped.
/// No multibody model is needed: the true COM is an input, the feet come from the closed-form
/// leg kinematics. Every "as coded" behaviour of the paper's code is an option whose default is
/// the code's (docs/method/hlip.md#as-coded-switches).
namespace cimpc::hlip {

/// Where a biped's coordinates sit, in cimpc's floating-base layout:
///   q = [base quaternion w, x, y, z (0-3), base position (4-6), joints (7-)],
///   v = [base angular velocity in W (0-2), base linear velocity in W (3-5), joint rates (6-)],
/// every joint with one coordinate, its rate at v index (q index - 1).
struct BodyLayout {
  static constexpr int kQuaternionQ = 0;
  static constexpr int kBasePositionQ = 4;
  static constexpr int kBaseAngularV = 0;
  static constexpr int kBaseLinearV = 3;
  static constexpr int kBaseQ = 7;  ///< base coordinates in q
  static constexpr int kBaseV = 6;  ///< base coordinates in v
  static constexpr int kLegSize = 5;  ///< the closed-form IK's leg: hip yaw, roll, pitch, knee, ankle pitch

  int nq = 0, nv = 0;
  /// q indices of each leg's joints from the hip down, [left, right]: hip yaw, hip roll, hip
  /// pitch, knee, ankle pitch for the closed-form IK, any chain for a LegIkSolver
  std::array<std::vector<int>, 2> leg_q;
  std::array<std::vector<int>, 2> arm_q;  ///< q indices of each arm's joints (may be empty)

  int num_joints() const { return nq - kBaseQ; }
  int leg_size() const { return static_cast<int>(leg_q[0].size()); }
  const std::vector<int>& leg(Foot side) const { return leg_q[side == Foot::kLeft ? 0 : 1]; }
  const std::vector<int>& arm(Foot side) const { return arm_q[side == Foot::kLeft ? 0 : 1]; }

  /// @throws ConfigError when the sizes are not a floating base plus one-coordinate joints, or
  ///         an index is outside the joints or used twice
  void validate() const {
    if (nq < kBaseQ + 2 * kLegSize || nv != nq - 1)
      throw ConfigError("hlip: body layout needs a floating base and one coordinate per joint (nv = nq - 1), got nq = " +
                        std::to_string(nq) + ", nv = " + std::to_string(nv));
    if (leg_q[0].empty() || leg_q[0].size() != leg_q[1].size())
      throw ConfigError("hlip: body layout: the legs must have the same, nonzero number of joints");
    std::vector<int> used(static_cast<std::size_t>(nq), 0);
    const auto take = [&](int i) {
      if (i < kBaseQ || i >= nq) throw ConfigError("hlip: body layout: q index " + std::to_string(i) + " is not a joint");
      if (used[static_cast<std::size_t>(i)]++) throw ConfigError("hlip: body layout: q index " + std::to_string(i) + " used twice");
    };
    for (int side = 0; side < 2; ++side) {
      for (const int i : leg_q[static_cast<std::size_t>(side)]) take(i);
      for (const int i : arm_q[static_cast<std::size_t>(side)]) take(i);
    }
  }
};

/// One side's leg angles, gathered from q (hip down).
template <typename Scalar, typename Derived>
VectorX<Scalar> leg_angles(const Eigen::MatrixBase<Derived>& q, const BodyLayout& layout, Foot side) {
  const auto& idx = layout.leg(side);
  VectorX<Scalar> angles(static_cast<Eigen::Index>(idx.size()));
  for (std::size_t j = 0; j < idx.size(); ++j) angles(static_cast<Eigen::Index>(j)) = q(idx[j]);
  return angles;
}

/// The five angles of a closed-form leg (hip yaw, roll, pitch, knee, ankle pitch) from q.
/// @throws ConfigError when the layout's legs are not of that topology's size
template <typename Scalar, typename Derived>
LegAnglesTpl<Scalar> closed_form_leg_angles(const Eigen::MatrixBase<Derived>& q, const BodyLayout& layout, Foot side) {
  if (layout.leg_size() != BodyLayout::kLegSize)
    throw ConfigError("hlip: the closed-form leg kinematics need 5 leg joints, the layout has " +
                      std::to_string(layout.leg_size()));
  return LegAnglesTpl<Scalar>(leg_angles<Scalar>(q, layout, side));
}

/// Writes one side's leg angles into q.
template <typename Scalar, typename Derived>
void set_leg_angles(VectorX<Scalar>& q, const BodyLayout& layout, Foot side, const Eigen::MatrixBase<Derived>& angles) {
  const auto& idx = layout.leg(side);
  for (std::size_t j = 0; j < idx.size(); ++j) q(idx[j]) = angles(static_cast<Eigen::Index>(j));
}

/// Sets both arms' joints of q to zero.
template <typename Scalar>
void zero_arms(VectorX<Scalar>& q, const BodyLayout& layout) {
  for (const auto& arm : layout.arm_q)
    for (const int i : arm) q(i) = Scalar(0);
}

/// (left, right) leg angles, hip down.
template <typename Scalar>
using LegAnglesPairTpl = std::pair<VectorX<Scalar>, VectorX<Scalar>>;
using LegAnglesPair = LegAnglesPairTpl<double>;

/// Foot-frame poses (ankle axis) of both legs in W from q, by the closed-form leg kinematics:
/// p_WF = p_WB + R_WB (H_s + d), yaw from R_WB R_TF, as the gait clock needs them.
/// @param q configuration, size layout.nq; its base quaternion must be unit within quaternion_tolerance
///        (1e-4 by default: the paper's q0 is rounded to 4 decimals, norm 1 + 4.8e-6); the
///        rotation is computed from the quaternion divided by its norm
/// @throws DimensionError on size, NumericalError on non-finite q, Error on a non-unit quaternion
template <typename Scalar>
std::pair<FootPoseTpl<Scalar>, FootPoseTpl<Scalar>> foot_poses_from_configuration(
    const Eigen::Ref<const VectorX<std::type_identity_t<Scalar>>>& q, const BodyLayout& layout,
    const LegGeometryTpl<Scalar>& geometry, const Scalar& quaternion_tolerance = Scalar(1e-4)) {
  using std::abs;
  CIMPC_CHECK_SIZE(q.size(), layout.nq, "q");
  check_all_finite(q, "hlip: input 'q'");
  const Quaternion4<Scalar> quat = q.template segment<4>(BodyLayout::kQuaternionQ);
  CIMPC_CHECK_AS(ConfigError, abs(quat.norm() - Scalar(1)) <= quaternion_tolerance,
              "hlip: base quaternion of q is not unit (norm " << quat.norm() << ")");
  const Matrix3<Scalar> R_WB = internal::quaternion_to_rotation(Quaternion4<Scalar>(quat.normalized()));
  const Vector3<Scalar> p_WB = q.template segment<3>(BodyLayout::kBasePositionQ);
  std::pair<FootPoseTpl<Scalar>, FootPoseTpl<Scalar>> feet;
  for (Foot side : {Foot::kLeft, Foot::kRight}) {
    const LegAnglesTpl<Scalar> angles = closed_form_leg_angles<Scalar>(q, layout, side);
    const LegPoseTpl<Scalar> leg = leg_forward_kinematics(angles, geometry);
    FootPoseTpl<Scalar>& foot = side == Foot::kLeft ? feet.first : feet.second;
    foot.p_W = p_WB + R_WB * (geometry.hip_center_T(side) + leg.d_T);
    foot.yaw = internal::yaw_of_rotation(Matrix3<Scalar>(R_WB * leg.R_TF));
  }
  return feet;
}

/// World position of the torso-fixed COM point static_com: p_WB + R_WB c_T.
template <typename Scalar>
Vector3<Scalar> static_com_position(const Eigen::Ref<const VectorX<std::type_identity_t<Scalar>>>& q,
                                    const BodyLayout& layout, const LegGeometryTpl<Scalar>& geometry) {
  CIMPC_CHECK_SIZE(q.size(), layout.nq, "q");
  check_all_finite(q, "hlip: input 'q'");
  const Quaternion4<Scalar> quat = q.template segment<4>(BodyLayout::kQuaternionQ);
  CIMPC_CHECK_AS(NumericalError, quat.norm() > Scalar(0), "hlip: base quaternion of q is zero");
  return q.template segment<3>(BodyLayout::kBasePositionQ) +
         internal::quaternion_to_rotation(Quaternion4<Scalar>(quat.normalized())) *
             geometry.static_com_T;
}

/// Task-space targets at one knot (docs/method/hlip.md#task-space-targets): the paper's output y
/// (Eq. (11)), in the world.
template <typename Scalar>
struct KnotTargetsTpl {
  Vector3<Scalar> p_com_W = Vector3<Scalar>::Zero();    ///< [m] static_com point target
  Vector3<Scalar> p_torso_W = Vector3<Scalar>::Zero();  ///< [m] COM point + R_z(psi) p_torso_com
  Quaternion4<Scalar> quat_torso = Quaternion4<Scalar>(Scalar(1), Scalar(0), Scalar(0), Scalar(0));
  Scalar yaw = Scalar(0);                                 ///< [rad] torso heading psi
  Vector3<Scalar> p_left_foot_W = Vector3<Scalar>::Zero();   ///< [m] left foot frame
  Vector3<Scalar> p_right_foot_W = Vector3<Scalar>::Zero();  ///< [m] right foot frame
  Scalar left_foot_yaw = Scalar(0);   ///< [rad] heading of the flat left foot
  Scalar right_foot_yaw = Scalar(0);  ///< [rad] heading of the flat right foot
  Foot stance = Foot::kRight;
};
using KnotTargets = KnotTargetsTpl<double>;

/// Targets of one knot: COM point s + R_z(psi)(p_x, p_y, 0) + (0, 0, z0); upright torso with
/// the knot's yaw psi at COM point - R_z(psi) c_T; stance foot at s, swing foot on its Bezier
/// curve, each foot flat with its planned heading (all psi_st unless turns are planned).
template <typename Scalar>
KnotTargetsTpl<Scalar> knot_targets(const KnotPlanTpl<Scalar>& knot,
                                    const LegGeometryTpl<Scalar>& geometry) {
  KnotTargetsTpl<Scalar> out;
  const Scalar& yaw = knot.yaw;
  out.yaw = yaw;
  out.p_com_W = knot.p_com_W;
  out.quat_torso = internal::yaw_quaternion(yaw);
  out.p_torso_W = knot.p_com_W - internal::rot_z(yaw) * geometry.static_com_T;
  out.stance = knot.stance;
  out.p_left_foot_W = knot.stance == Foot::kLeft ? knot.p_stance_W : knot.p_swing_W;
  out.p_right_foot_W = knot.stance == Foot::kLeft ? knot.p_swing_W : knot.p_stance_W;
  out.left_foot_yaw = knot.stance == Foot::kLeft ? knot.stance_yaw : knot.swing_yaw;
  out.right_foot_yaw = knot.stance == Foot::kLeft ? knot.swing_yaw : knot.stance_yaw;
  return out;
}

/// Where a knot wants a foot, in the torso frame: the foot frame at
/// p_T = R_z(psi)^T (p_foot - p_com) + c_T, flat, heading relative_yaw = psi_foot - psi.
template <typename Scalar>
struct FootTargetTpl {
  Vector3<Scalar> p_T = Vector3<Scalar>::Zero();  ///< [m] foot frame origin
  Scalar relative_yaw = Scalar(0);                ///< [rad] foot heading relative to the torso
};
using FootTarget = FootTargetTpl<double>;

template <typename Scalar>
FootTargetTpl<Scalar> knot_foot_target(const KnotTargetsTpl<Scalar>& targets, Foot side,
                                       const LegGeometryTpl<Scalar>& geometry) {
  const Vector3<Scalar>& p_foot = side == Foot::kLeft ? targets.p_left_foot_W
                                                      : targets.p_right_foot_W;
  const Vector3<Scalar> p_foot_com = internal::rot_z(targets.yaw).transpose() *
                                     (p_foot - targets.p_com_W);
  FootTargetTpl<Scalar> out;
  out.p_T = p_foot_com + geometry.static_com_T;
  out.relative_yaw = (side == Foot::kLeft ? targets.left_foot_yaw : targets.right_foot_yaw) - targets.yaw;
  return out;
}

/// Leg IK of one knot for a flat foot: d = R_z(psi)^T (p_foot - p_com) + c_T - H_s,
/// foot axis x_hat = R_z(psi_foot - psi) e_x in the torso frame (e_x, zero hip yaw, as coded
/// when the foot heads with the torso).
template <typename Scalar>
LegIkResultTpl<Scalar> knot_leg_ik(const KnotTargetsTpl<Scalar>& targets, Foot side,
                                   const LegGeometryTpl<Scalar>& geometry,
                                   IkFailurePolicy policy) {
  const FootTargetTpl<Scalar> target = knot_foot_target(targets, side, geometry);
  const Vector3<Scalar> d = target.p_T - geometry.hip_center_T(side);
  using std::cos;
  using std::sin;
  const Vector3<Scalar> x_hat(cos(target.relative_yaw), sin(target.relative_yaw), Scalar(0));
  return leg_inverse_kinematics(d, x_hat, geometry, policy);
}

/// A leg IK other than the closed form (control::NumericLegIk for any leg): the angles of one
/// leg, hip down, that put its foot frame at the target (in the torso frame, flat, with the
/// target's heading). `angles` arrives holding the previous knot's (a warm start). Returns
/// kSolved, kClamped (best effort, under IkFailurePolicy::kClamp) or kFailed.
template <typename Scalar>
using LegIkSolverTpl = std::function<IkStatus(Foot side, const FootTargetTpl<Scalar>& target,
                                              IkFailurePolicy policy, VectorX<Scalar>& angles)>;
using LegIkSolver = LegIkSolverTpl<double>;

/// How the base reference is propagated from the commands (docs/method/hlip.md#base-reference).
enum class BaseReferenceMode {
  kScripted,  ///< identity quaternion, position (x0 + vx t, y0 + vy t), world-frame commands
  kGamepad,   ///< quaternion yaw psi_st + wz t, velocity R_z(psi_st)(vx, vy)
  /// Extension, needs Hlip3dParameters::plan_turns: yaw psi(t) = psi_st + wz (phase + t), the
  /// heading of the planned footholds; position integrated along that heading, velocity
  /// R_z(psi(t))(vx, vy).
  kTurning,
};

/// Options of the whole-body reference; the switches between the paper's code and its
/// alternatives are `conventions` (default: the paper's code).
template <typename Scalar>
struct ReferenceOptionsTpl {
  int num_intervals = 20;     ///< N (the paper's code; the MPC sets mpc.num_steps); N + 1 knots
  Scalar dt = Scalar(0.05);   ///< [s] knot spacing (the MPC sets mpc.time_step)
  BaseReferenceMode base_mode = BaseReferenceMode::kScripted;
  Conventions conventions;
  /// if set, alpha is this value instead of alpha(phi) (1 gives the HLIP reference, 0 standing)
  std::optional<Scalar> alpha_override;
};
using ReferenceOptions = ReferenceOptionsTpl<double>;

/// N + 1 knots of q (size nq) and v (size nv).
template <typename Scalar>
struct ReferenceTrajectoryTpl {
  std::vector<VectorX<Scalar>> q;
  std::vector<VectorX<Scalar>> v;
  int num_knots() const { return static_cast<int>(q.size()); }
};
using ReferenceTrajectory = ReferenceTrajectoryTpl<double>;

/// Base pose and linear velocity reference at time t_i = i dt.
template <typename Scalar>
struct BaseReferenceKnotTpl {
  Quaternion4<Scalar> quat = Quaternion4<Scalar>(Scalar(1), Scalar(0), Scalar(0), Scalar(0));
  Vector3<Scalar> p_W = Vector3<Scalar>::Zero();  ///< [m] base origin
  Vector3<Scalar> v_W = Vector3<Scalar>::Zero();  ///< [m/s] base linear velocity, z = 0
};
using BaseReferenceKnot = BaseReferenceKnotTpl<double>;

/// Base reference at t_i (docs/method/hlip.md#base-reference). The height is z0 - c_T,z (as coded) or z0 - c_T,z + ankle height,
/// c_T the torso-fixed COM point (LegGeometry::static_com_T).
/// @param x0, y0 measured base position [m]; yaw_stance psi_st (gamepad and turning modes)
/// @param phase time since the current step began [s] (turning mode)
template <typename Scalar>
BaseReferenceKnotTpl<Scalar> base_reference_knot(const Scalar& t_i, const Scalar& x0,
                                                 const Scalar& y0,
                                                 const HlipCommandTpl<Scalar>& command,
                                                 const Scalar& yaw_stance,
                                                 const ReferenceOptionsTpl<Scalar>& options,
                                                 const LegGeometryTpl<Scalar>& geometry,
                                                 const Scalar& phase = Scalar(0)) {
  using std::abs;
  using std::sin;
  BaseReferenceKnotTpl<Scalar> out;
  Scalar z = command.z0 - geometry.static_com_T.z();
  if (options.conventions.base_height == BaseHeightConvention::kAnkleCorrected) z += geometry.ankle_height;
  const Vector2<Scalar> v_cmd(command.vx, command.vy);
  Vector2<Scalar> v_xy = v_cmd;
  Vector2<Scalar> displacement = v_cmd * t_i;
  if (options.base_mode == BaseReferenceMode::kGamepad) {
    // rotation about world z: R_z(wz t) * q_yaw(psi_st)
    out.quat = internal::yaw_quaternion(yaw_stance + command.wz * t_i);
    v_xy = internal::rot_2d(yaw_stance) * v_cmd;
    displacement = v_xy * t_i;
  } else if (options.base_mode == BaseReferenceMode::kTurning) {
    // psi(s) = psi_0 + wz s from psi_0 = psi(phase); the displacement is the integral of
    // R_z(psi(s)) v ds over [0, t_i] = t_i sinc(wz t_i / 2) R_z(psi_0 + wz t_i / 2) v
    const Scalar psi_0 = yaw_stance + command.wz * phase;
    const Scalar half_turn = command.wz * t_i / Scalar(2);
    const Scalar sinc = abs(half_turn) < Scalar(1e-4)
                            ? Scalar(1) - half_turn * half_turn / Scalar(6)
                            : Scalar(sin(half_turn) / half_turn);
    out.quat = internal::yaw_quaternion(Scalar(psi_0 + command.wz * t_i));
    v_xy = internal::rot_2d(Scalar(psi_0 + command.wz * t_i)) * v_cmd;
    displacement = t_i * sinc * (internal::rot_2d(Scalar(psi_0 + half_turn)) * v_cmd);
  }
  out.p_W = Vector3<Scalar>(x0 + displacement(0), y0 + displacement(1), z);
  out.v_W = Vector3<Scalar>(v_xy(0), v_xy(1), Scalar(0));
  return out;
}

/// Forward-difference velocities of a knot sequence
/// (docs/method/hlip.md#assembling-the-configuration-and-velocities): v_k = (q_{k+1} - q_k)/dt for
/// k < N, v_N = v_{N-1}; the base angular velocity is log(q_{k+1} (x) q_k^*)/dt, which is the
/// world-frame rate (the code's log(q_k^* (x) q_{k+1}) agrees for the yaw-only quaternions here).
template <typename Scalar>
std::vector<VectorX<Scalar>> finite_difference_velocities(const std::vector<VectorX<Scalar>>& q,
                                                          const Scalar& dt) {
  const std::size_t n = q.size();
  const Eigen::Index nq = n > 0 ? q.front().size() : BodyLayout::kBaseQ;
  CIMPC_CHECK_AS(DimensionError, nq >= BodyLayout::kBaseQ, "hlip: finite differences need a floating base, got nq = " << nq);
  const Eigen::Index joints = nq - BodyLayout::kBaseQ;
  std::vector<VectorX<Scalar>> v(n, VectorX<Scalar>::Zero(nq - 1));
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Quaternion4<Scalar> qa = q[k].template segment<4>(BodyLayout::kQuaternionQ);
    const Quaternion4<Scalar> qb = q[k + 1].template segment<4>(BodyLayout::kQuaternionQ);
    v[k].template segment<3>(BodyLayout::kBaseAngularV) =
        internal::quaternion_log(internal::quaternion_multiply(qb, internal::quaternion_conjugate(qa))) /
        dt;
    v[k].template segment<3>(BodyLayout::kBaseLinearV) =
        (q[k + 1].template segment<3>(BodyLayout::kBasePositionQ) -
         q[k].template segment<3>(BodyLayout::kBasePositionQ)) /
        dt;
    v[k].tail(joints) = (q[k + 1].tail(joints) - q[k].tail(joints)) / dt;
  }
  if (n >= 2) v[n - 1] = v[n - 2];
  return v;
}

/// Standing reference x_S (docs/method/hlip.md#standing-reference): q_standing's legs, arms per
/// option, the base reference at every knot;
/// velocity zero except the commanded base linear velocity (and, with kFromBaseReference, the
/// base angular velocity of the turning base quaternion).
/// @param q_standing standing configuration, size layout.nq
template <typename Scalar>
ReferenceTrajectoryTpl<Scalar> make_standing_reference(
    const Eigen::Ref<const VectorX<std::type_identity_t<Scalar>>>& q_standing, const Scalar& x0, const Scalar& y0,
    const HlipCommandTpl<Scalar>& command, const Scalar& yaw_stance,
    const ReferenceOptionsTpl<Scalar>& options, const BodyLayout& layout, const LegGeometryTpl<Scalar>& geometry,
    const Scalar& phase = Scalar(0)) {
  CIMPC_CHECK_SIZE(q_standing.size(), layout.nq, "q_standing");
  check_all_finite(q_standing, "hlip: input 'q_standing'");
  check_finite(x0, "hlip: input 'x0'");
  check_finite(y0, "hlip: input 'y0'");
  check_finite(yaw_stance, "hlip: input 'yaw_stance'");
  if (options.num_intervals < 1) throw ConfigError("hlip: reference needs num_intervals >= 1");
  if (!(options.dt > Scalar(0))) throw ConfigError("hlip: reference dt must be positive");

  ReferenceTrajectoryTpl<Scalar> out;
  const int n = options.num_intervals + 1;
  out.q.assign(static_cast<std::size_t>(n), q_standing);
  out.v.assign(static_cast<std::size_t>(n), VectorX<Scalar>::Zero(layout.nv));
  for (int i = 0; i < n; ++i) {
    VectorX<Scalar>& q = out.q[static_cast<std::size_t>(i)];
    VectorX<Scalar>& v = out.v[static_cast<std::size_t>(i)];
    const auto base = base_reference_knot(Scalar(i) * options.dt, x0, y0, command, yaw_stance,
                                          options, geometry, phase);
    q.template segment<4>(BodyLayout::kQuaternionQ) = base.quat;
    q.template segment<3>(BodyLayout::kBasePositionQ) = base.p_W;
    if (options.conventions.arms == ArmReference::kZero) zero_arms(q, layout);
    v.template segment<3>(BodyLayout::kBaseLinearV) = base.v_W;
  }
  if (options.conventions.base_angular_velocity == BaseAngularVelocity::kFromBaseReference) {
    const auto v_base = finite_difference_velocities(out.q, options.dt);
    for (int i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      out.v[k].template segment<3>(BodyLayout::kBaseAngularV) =
          v_base[k].template segment<3>(BodyLayout::kBaseAngularV);
    }
  }
  return out;
}

/// The HLIP reference x_H with what the IK did at each knot.
template <typename Scalar>
struct HlipReferenceTpl {
  ReferenceTrajectoryTpl<Scalar> trajectory;
  std::vector<KnotTargetsTpl<Scalar>> targets;  ///< task-space targets per knot
  std::vector<IkStatus> left_status;            ///< per knot
  std::vector<IkStatus> right_status;           ///< per knot
  int ik_failures = 0;  ///< knots x legs where the IK failed (reused the previous angles)
  int ik_clamped = 0;   ///< knots x legs where the IK clamped
};
using HlipReference = HlipReferenceTpl<double>;

/// HLIP reference x_H (docs/method/hlip.md#task-space-targets to #base-reference): targets from
/// the plan, leg IK per knot, IK torso pose, forward-difference velocities, then the base pose
/// and linear velocity overwritten by the base reference.
/// @param previous_legs (left, right) angles of the previous tick's last knot, reused by
///        kReusePrevious when knot 0 fails; the standing legs are used when absent
template <typename Scalar>
HlipReferenceTpl<Scalar> make_hlip_reference(
    const HybridSolutionTpl<Scalar>& plan, const Eigen::Ref<const VectorX<std::type_identity_t<Scalar>>>& q_standing,
    const Scalar& x0, const Scalar& y0, const ReferenceOptionsTpl<Scalar>& options, const BodyLayout& layout,
    const LegGeometryTpl<Scalar>& geometry,
    const std::optional<LegAnglesPairTpl<std::type_identity_t<Scalar>>>& previous_legs =
        std::nullopt,
    const LegIkSolverTpl<Scalar>& leg_ik = {}) {
  CIMPC_CHECK_SIZE(q_standing.size(), layout.nq, "q_standing");
  if (!leg_ik && layout.leg_size() != BodyLayout::kLegSize)
    throw ConfigError("hlip: the closed-form leg IK needs 5 leg joints, the layout has " +
                      std::to_string(layout.leg_size()) + " (give a LegIkSolver)");
  CIMPC_CHECK_SIZE(plan.knots.size(), options.num_intervals + 1, "plan.knots");
  const HlipCommandTpl<Scalar>& command = plan.command.command;
  const IkFailurePolicy policy = options.conventions.ik_failure == IkFailureHandling::kClamp
                                     ? IkFailurePolicy::kClamp
                                     : IkFailurePolicy::kReportFailure;

  HlipReferenceTpl<Scalar> out;
  const std::size_t n = plan.knots.size();
  std::vector<VectorX<Scalar>>& q = out.trajectory.q;
  q.assign(n, q_standing);
  VectorX<Scalar> last_left = leg_angles<Scalar>(q_standing, layout, Foot::kLeft);
  VectorX<Scalar> last_right = leg_angles<Scalar>(q_standing, layout, Foot::kRight);
  if (previous_legs) {
    last_left = previous_legs->first;
    last_right = previous_legs->second;
  }
  for (std::size_t k = 0; k < n; ++k) {
    // task-space targets and the IK torso pose
    const KnotTargetsTpl<Scalar> targets = knot_targets(plan.knots[k], geometry);
    out.targets.push_back(targets);
    q[k].template segment<4>(BodyLayout::kQuaternionQ) = targets.quat_torso;
    q[k].template segment<3>(BodyLayout::kBasePositionQ) = targets.p_torso_W;
    if (options.conventions.arms == ArmReference::kZero) zero_arms(q[k], layout);
    // leg IK with the failure policy: the closed form, or the solver given
    for (Foot side : {Foot::kLeft, Foot::kRight}) {
      VectorX<Scalar>& last = side == Foot::kLeft ? last_left : last_right;
      IkStatus status;
      if (leg_ik) {
        VectorX<Scalar> angles = last;
        status = leg_ik(side, knot_foot_target(targets, side, geometry), policy, angles);
        if (status != IkStatus::kFailed) last = angles;
      } else {
        const LegIkResultTpl<Scalar> ik = knot_leg_ik(targets, side, geometry, policy);
        status = ik.status;
        if (status != IkStatus::kFailed) last = ik.q;
      }
      if (status == IkStatus::kFailed) ++out.ik_failures;
      if (status == IkStatus::kClamped) ++out.ik_clamped;
      set_leg_angles(q[k], layout, side, last);
      (side == Foot::kLeft ? out.left_status : out.right_status).push_back(status);
    }
  }

  // forward differences on the IK configuration
  out.trajectory.v = finite_difference_velocities(q, options.dt);

  // overwrite the base with the command-driven upright pose
  for (std::size_t k = 0; k < n; ++k) {
    const auto base = base_reference_knot(Scalar(k) * options.dt, x0, y0, command, plan.yaw,
                                          options, geometry, plan.knots.front().phase);
    q[k].template segment<4>(BodyLayout::kQuaternionQ) = base.quat;
    q[k].template segment<3>(BodyLayout::kBasePositionQ) = base.p_W;
    out.trajectory.v[k].template segment<3>(BodyLayout::kBaseLinearV) = base.v_W;
  }
  if (options.conventions.base_angular_velocity == BaseAngularVelocity::kFromBaseReference) {
    const auto v_base = finite_difference_velocities(q, options.dt);
    for (std::size_t k = 0; k < n; ++k) {
      out.trajectory.v[k].template segment<3>(BodyLayout::kBaseAngularV) =
          v_base[k].template segment<3>(BodyLayout::kBaseAngularV);
    }
  }
  return out;
}

/// x_ref = alpha x_H + (1 - alpha) x_S on the base and leg entries; every other joint (the arms)
/// is taken from the standing reference (docs/method/hlip.md#reference-blending). The blended
/// quaternion is renormalized, a no-op when both are equal, which the shared base reference
/// makes the case.
/// @param alpha blend weight in [0, 1]
template <typename Scalar>
ReferenceTrajectoryTpl<Scalar> blend_references(const Scalar& alpha,
                                                const ReferenceTrajectoryTpl<Scalar>& hlip,
                                                const ReferenceTrajectoryTpl<Scalar>& standing,
                                                const BodyLayout& layout) {
  check_finite(alpha, "hlip: input 'alpha'");
  CIMPC_CHECK_AS(ConfigError, alpha >= Scalar(0) && alpha <= Scalar(1), "hlip: alpha must be in [0, 1]");
  CIMPC_CHECK_SIZE(hlip.q.size(), standing.q.size(), "hlip.q");
  CIMPC_CHECK_SIZE(hlip.v.size(), standing.v.size(), "hlip.v");
  ReferenceTrajectoryTpl<Scalar> out = standing;
  const auto mix = [&](VectorX<Scalar>& dst, const VectorX<Scalar>& h, const VectorX<Scalar>& s,
                       int start, int size) {
    dst.segment(start, size) = alpha * h.segment(start, size) + (Scalar(1) - alpha) * s.segment(start, size);
  };
  for (std::size_t k = 0; k < out.q.size(); ++k) {
    CIMPC_CHECK_SIZE(hlip.q[k].size(), layout.nq, "hlip.q[k]");
    CIMPC_CHECK_SIZE(standing.q[k].size(), layout.nq, "standing.q[k]");
    CIMPC_CHECK_SIZE(hlip.v[k].size(), layout.nv, "hlip.v[k]");
    CIMPC_CHECK_SIZE(standing.v[k].size(), layout.nv, "standing.v[k]");
    mix(out.q[k], hlip.q[k], standing.q[k], 0, BodyLayout::kBaseQ);
    mix(out.v[k], hlip.v[k], standing.v[k], 0, BodyLayout::kBaseV);
    for (const auto& leg : layout.leg_q) {
      for (const int i : leg) {
        mix(out.q[k], hlip.q[k], standing.q[k], i, 1);
        mix(out.v[k], hlip.v[k], standing.v[k], i - 1, 1);
      }
    }
    out.q[k].template segment<4>(BodyLayout::kQuaternionQ).normalize();
  }
  return out;
}

/// Measured state given to the generator.
template <typename Scalar>
struct MeasuredStateTpl {
  VectorX<Scalar> q;  ///< size nq; only the base position (x0, y0) is read
  VectorX<Scalar> v;  ///< size nv; base velocities for phi (indices 2, 3, 4)
  Vector3<Scalar> p_com_W = Vector3<Scalar>::Zero();  ///< [m] true whole-body COM
  Vector3<Scalar> v_com_W = Vector3<Scalar>::Zero();  ///< [m/s] its velocity
};
using MeasuredState = MeasuredStateTpl<double>;

/// All settings of the whole-body reference.
template <typename Scalar>
struct ReferenceGeneratorParametersTpl {
  Hlip3dParametersTpl<Scalar> hlip;
  BlendParametersTpl<Scalar> blend;
  ReferenceOptionsTpl<Scalar> options;
  /// the robot, measured from its model (control::make_biped)
  BodyLayout layout;
  LegGeometryTpl<Scalar> geometry;
  /// empty: the closed-form leg IK; otherwise this solver (a leg of another topology)
  LegIkSolverTpl<Scalar> leg_ik;
};
using ReferenceGeneratorParameters = ReferenceGeneratorParametersTpl<double>;

/// The whole-body reference and everything computed on the way.
template <typename Scalar>
struct WholeBodyReferenceTpl {
  ReferenceTrajectoryTpl<Scalar> reference;  ///< x_ref: N + 1 knots of q and v
  ReferenceTrajectoryTpl<Scalar> hlip;       ///< x_H
  ReferenceTrajectoryTpl<Scalar> standing;   ///< x_S
  HybridSolutionTpl<Scalar> plan;            ///< the HLIP plan (command report inside)
  std::vector<KnotTargetsTpl<Scalar>> targets;
  std::vector<IkStatus> left_ik_status;
  std::vector<IkStatus> right_ik_status;
  int ik_failures = 0;
  int ik_clamped = 0;
  Scalar phi = Scalar(0);    ///< blend argument
  Scalar alpha = Scalar(0);  ///< blend weight used
  /// (left, right) leg angles of the last knot, for the next tick's previous_legs
  LegAnglesPairTpl<Scalar> last_legs;
};
using WholeBodyReference = WholeBodyReferenceTpl<double>;

/// Whole-body reference {x_ref}_k, k = 0..N (docs/method/hlip.md#one-control-tick, steps 5-7):
/// plan the HLIP horizon, build x_H (targets, leg IK, finite differences, base from the
/// commands) and x_S, then blend with alpha(phi). A pure function of (clock, measured state, command, settings). Allocates
/// its outputs: call it once per controller tick, not inside solver iterations.
/// Where state noise enters is the caller's choice: as coded, the noisy state goes here (and to
/// the clock) while the MPC starts from the clean one
/// (docs/experiments.md#state-estimation-noise).
/// @param q_standing standing configuration, size params.layout.nq
/// @throws DimensionError on sizes, NumericalError on non-finite input, ConfigError on settings
template <typename Scalar>
WholeBodyReferenceTpl<Scalar> make_whole_body_reference(
    const GaitClockTpl<Scalar>& clock, const MeasuredStateTpl<Scalar>& measured,
    const HlipCommandTpl<Scalar>& command, const Eigen::Ref<const VectorX<std::type_identity_t<Scalar>>>& q_standing,
    const ReferenceGeneratorParametersTpl<Scalar>& params,
    const std::optional<LegAnglesPairTpl<std::type_identity_t<Scalar>>>& previous_legs =
        std::nullopt) {
  params.layout.validate();
  CIMPC_CHECK_SIZE(measured.q.size(), params.layout.nq, "measured.q");
  CIMPC_CHECK_SIZE(measured.v.size(), params.layout.nv, "measured.v");
  check_all_finite(measured.q, "hlip: input 'measured.q'");
  check_all_finite(measured.v, "hlip: input 'measured.v'");
  const ReferenceOptionsTpl<Scalar>& options = params.options;
  if (!(options.dt > Scalar(0))) throw ConfigError("hlip: reference dt must be positive");
  if (options.num_intervals < 1) throw ConfigError("hlip: reference needs num_intervals >= 1");
  if ((options.base_mode == BaseReferenceMode::kTurning) != params.hlip.plan_turns) {
    // the torso yaw of the leg IK and the base yaw must be the same heading
    throw ConfigError("hlip: base_mode kTurning and hlip.plan_turns must be set together");
  }

  WholeBodyReferenceTpl<Scalar> out;
  const Scalar x0 = measured.q(BodyLayout::kBasePositionQ);
  const Scalar y0 = measured.q(BodyLayout::kBasePositionQ + 1);

  // HLIP plan over the horizon and the HLIP reference
  out.plan = plan_horizon(clock, measured.p_com_W, measured.v_com_W, command,
                          options.num_intervals, options.dt, params.hlip);
  const HlipCommandTpl<Scalar>& cmd = out.plan.command.command;
  HlipReferenceTpl<Scalar> hlip =
      make_hlip_reference(out.plan, q_standing, x0, y0, options, params.layout, params.geometry, previous_legs,
                          params.leg_ik);
  out.hlip = std::move(hlip.trajectory);
  out.targets = std::move(hlip.targets);
  out.left_ik_status = std::move(hlip.left_status);
  out.right_ik_status = std::move(hlip.right_status);
  out.ik_failures = hlip.ik_failures;
  out.ik_clamped = hlip.ik_clamped;

  // standing reference
  out.standing =
      make_standing_reference(q_standing, x0, y0, cmd, out.plan.yaw, options, params.layout, params.geometry,
                              out.plan.knots.front().phase);

  // blend weight from commands and measured base velocities
  out.phi = blend_phi(cmd.vx, cmd.vy, cmd.wz, cmd.z0, measured.v(BodyLayout::kBaseLinearV),
                      measured.v(BodyLayout::kBaseLinearV + 1),
                      measured.v(BodyLayout::kBaseAngularV + 2), params.hlip.command_limits,
                      params.blend, options.conventions.blend_phi);
  out.alpha = options.alpha_override ? *options.alpha_override
                                     : blend_alpha(out.phi, params.blend.rho1, params.blend.rho2);
  out.reference = blend_references(out.alpha, out.hlip, out.standing, params.layout);

  const VectorX<Scalar>& q_last = out.hlip.q.back();
  out.last_legs = {leg_angles<Scalar>(q_last, params.layout, Foot::kLeft),
                   leg_angles<Scalar>(q_last, params.layout, Foot::kRight)};
  return out;
}

}  // namespace cimpc::hlip
