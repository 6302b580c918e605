#pragma once

#include <cmath>
#include <type_traits>
#include <string>

#include <Eigen/Core>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/hlip/common.hpp"

/// Swing-foot Bezier curves over the phase domain [0, T_SSP]
/// (docs/method/hlip.md#swing-foot-trajectory).
/// "Order" counts control points, as the code does: order 7 is a degree-6 curve with control
/// points (x, y): u0, u0, u0, (u0+uf)/2, uf, uf, uf and z: z_off x3, (16/5) h, z_off x3;
/// order 5 is degree 4 with (x, y): u0, u0, (u0+uf)/2, uf, uf and z: z_off x2, (8/3) h, z_off x2.
/// The factors make z(T_SSP/2) = h exactly when z_off = 0, because the centre Bernstein weight at
/// s = 1/2 is 20/64 (degree 6) and 6/16 (degree 4). With z_off != 0 the mid-swing height is
/// h + (44/64) z_off (order 7) or h + (10/16) z_off (order 5), as coded.
namespace cimpc::hlip {

/// Swing-foot settings (walker.yaml hlip.z_apex, z_foot_offset, bezier_order); defaults: the paper's.
template <typename Scalar>
struct SwingParametersTpl {
  Scalar apex_height = Scalar(0.08);   ///< [m] h = z_apex, mid-swing height of the foot frame
  Scalar ground_offset = Scalar(0.0);  ///< [m] z_off = z_foot_offset, start/end height
  int bezier_order = 7;                ///< number of control points: 5 or 7 (hlip.bezier_order)
};
using SwingParameters = SwingParametersTpl<double>;

/// Position, velocity and acceleration of the swing foot frame, in the frame of u0 and uf.
template <typename Scalar>
struct SwingSampleTpl {
  Vector3<Scalar> position = Vector3<Scalar>::Zero();      ///< [m]
  Vector3<Scalar> velocity = Vector3<Scalar>::Zero();      ///< [m/s] d/dt
  Vector3<Scalar> acceleration = Vector3<Scalar>::Zero();  ///< [m/s^2] d^2/dt^2
};
using SwingSample = SwingSampleTpl<double>;

/// Control points of a swing curve: 3 x (order), at most 7 columns (no heap allocation).
template <typename Scalar>
using BezierControlPoints = Eigen::Matrix<Scalar, 3, Eigen::Dynamic, 0, 3, 7>;

/// Value, first and second derivative in s in [0, 1] of a Bezier curve with the given control
/// points (Bernstein form; derivatives from the difference control points).
template <typename Scalar>
SwingSampleTpl<Scalar> evaluate_bezier(const BezierControlPoints<Scalar>& control,
                                       const Scalar& s) {
  using std::pow;
  const int n = static_cast<int>(control.cols()) - 1;  // degree
  if (n < 2) throw ConfigError("hlip: Bezier curve needs at least 3 control points");
  // binomial coefficients up to degree 6
  const auto binomial = [](int m, int i) {
    long value = 1;
    for (int j = 1; j <= i; ++j) value = value * (m - i + j) / j;
    return static_cast<double>(value);
  };
  const auto bernstein = [&](int m, int i) {
    return Scalar(binomial(m, i)) * pow(s, Scalar(i)) * pow(Scalar(1) - s, Scalar(m - i));
  };
  SwingSampleTpl<Scalar> out;
  for (int i = 0; i <= n; ++i) out.position += bernstein(n, i) * control.col(i);
  for (int i = 0; i <= n - 1; ++i) {
    out.velocity += Scalar(n) * bernstein(n - 1, i) * (control.col(i + 1) - control.col(i));
  }
  for (int i = 0; i <= n - 2; ++i) {
    out.acceleration += Scalar(n * (n - 1)) * bernstein(n - 2, i) *
                        (control.col(i + 2) - Scalar(2) * control.col(i + 1) + control.col(i));
  }
  return out;
}

/// Control points of the swing curve from u0 to uf. The z row ignores u0.z and uf.z.
/// @throws ConfigError if the order is not 5 or 7
template <typename Scalar>
BezierControlPoints<Scalar> swing_control_points(const Vector3<Scalar>& u0,
                                                 const Vector3<Scalar>& uf,
                                                 const SwingParametersTpl<Scalar>& params) {
  const Scalar z_off = params.ground_offset;
  const Scalar h = params.apex_height;
  const Vector3<Scalar> mid = Scalar(0.5) * (u0 + uf);
  BezierControlPoints<Scalar> control;
  if (params.bezier_order == 7) {
    control.resize(3, 7);
    control.col(0) = u0;
    control.col(1) = u0;
    control.col(2) = u0;
    control.col(3) = mid;
    control.col(4) = uf;
    control.col(5) = uf;
    control.col(6) = uf;
    control.row(2).setConstant(z_off);
    control(2, 3) = Scalar(16) / Scalar(5) * h;
  } else if (params.bezier_order == 5) {
    control.resize(3, 5);
    control.col(0) = u0;
    control.col(1) = u0;
    control.col(2) = mid;
    control.col(3) = uf;
    control.col(4) = uf;
    control.row(2).setConstant(z_off);
    control(2, 2) = Scalar(8) / Scalar(3) * h;
  } else {
    throw ConfigError("hlip: swing bezier_order must be 5 or 7, got " +
                      std::to_string(params.bezier_order));
  }
  return control;
}

/// Swing-foot position, velocity and acceleration at a phase in [0, T_SSP]. Phases
/// outside the domain are clamped, as Drake's Bezier curve does.
/// @param u0 lift-off point, uf touchdown target [m]
/// @param phase time since the step started [s]
template <typename Scalar>
SwingSampleTpl<Scalar> swing_foot_trajectory(const Vector3<std::type_identity_t<Scalar>>& u0, const Vector3<std::type_identity_t<Scalar>>& uf,
                                             const std::type_identity_t<Scalar>& phase,
                                             const std::type_identity_t<Scalar>& t_ssp,
                                             const SwingParametersTpl<Scalar>& params) {
  check_all_finite(u0, "hlip: input 'u0'");
  check_all_finite(uf, "hlip: input 'uf'");
  check_finite(phase, "hlip: input 'phase'");
  check_finite(params.apex_height, "hlip: input 'params.apex_height'");
  check_finite(params.ground_offset, "hlip: input 'params.ground_offset'");
  if (!(t_ssp > Scalar(0))) throw ConfigError("hlip: swing t_ssp must be positive");
  Scalar s = phase / t_ssp;
  s = s < Scalar(0) ? Scalar(0) : (s > Scalar(1) ? Scalar(1) : s);
  SwingSampleTpl<Scalar> out = evaluate_bezier(swing_control_points(u0, uf, params), s);
  // chain rule ds/dt = 1 / T_SSP
  out.velocity /= t_ssp;
  out.acceleration /= (t_ssp * t_ssp);
  return out;
}

}  // namespace cimpc::hlip
