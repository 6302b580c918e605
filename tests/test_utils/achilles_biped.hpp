#pragma once

// Achilles as the hlip tests see it, written out from examples/achilles/achilles.urdf (and
// checked against what control::make_biped measures from that file in tests/control): the
// q/v layout, the leg geometry and the standing configuration. The library itself knows no
// robot; these are the tests' reference values.

#include <Eigen/Core>

#include "cimpc/hlip/reference_generator.hpp"

namespace cimpc::test::achilles {

// q = [quat w,x,y,z (0-3), base xyz (4-6), left leg (7-11), left arm (12-15), right leg (16-20),
//      right arm (21-24)]; v = [angular (0-2), linear (3-5), joint rates (6-23)]
inline constexpr int kNq = 25;
inline constexpr int kNv = 24;
inline constexpr int kQuaternionQ = 0;
inline constexpr int kBasePositionQ = 4;
inline constexpr int kLeftLegQ = 7;
inline constexpr int kLeftArmQ = 12;
inline constexpr int kRightLegQ = 16;
inline constexpr int kRightArmQ = 21;
inline constexpr int kBaseAngularV = 0;
inline constexpr int kBaseLinearV = 3;
inline constexpr int kLeftLegV = 6;
inline constexpr int kRightLegV = 15;

inline hlip::BodyLayout layout() {
  hlip::BodyLayout l;
  l.nq = kNq;
  l.nv = kNv;
  l.leg_q[0] = {7, 8, 9, 10, 11};
  l.leg_q[1] = {16, 17, 18, 19, 20};
  l.arm_q[0] = {12, 13, 14, 15};
  l.arm_q[1] = {21, 22, 23, 24};
  return l;
}

/// The URDF's leg: thigh and shank 0.275 m, hip centre (0, +-0.09, -0.417) in the torso frame,
/// the static_com marker at (-0.001, 0, -0.28), the ankle axis 0.01259 + 0.039 m above the
/// sphere bottoms; the joint limits of the URDF.
template <typename Scalar = double>
hlip::LegGeometryTpl<Scalar> leg_geometry() {
  hlip::LegGeometryTpl<Scalar> g;
  g.thigh_length = Scalar(0.275);
  g.shank_length = Scalar(0.275);
  g.hip_center_left_T = Vector3<Scalar>(Scalar(0), Scalar(0.09), Scalar(-0.417));
  g.static_com_T = Vector3<Scalar>(Scalar(-0.001), Scalar(0), Scalar(-0.28));
  g.ankle_height = Scalar(0.05159);
  g.lower_limits << Scalar(-1), Scalar(-1), Scalar(-1.5), Scalar(0), Scalar(-1);
  g.upper_limits << Scalar(1), Scalar(1), Scalar(1.5), Scalar(2), Scalar(1);
  return g;
}

/// The standing configuration of examples/achilles/achilles.yaml (the paper's, rounded to
/// 1e-4), not normalized: the base quaternion has norm 1 + 4.8e-6.
template <typename Scalar = double>
VectorX<Scalar> standing_configuration() {
  VectorX<Scalar> q(kNq);
  q << 1.0, 0.0, 0.0031, 0.0,                 //
      0.0, 0.0, 0.9501,                       //
      0.0, -0.0002, -0.4752, 1.0012, -0.5245,  //
      0.0001, 0.0, 0.0, 0.0,                  //
      0.0, 0.0002, -0.4752, 1.0012, -0.5245,   //
      0.0001, 0.0, 0.0, 0.0;
  return q;
}

}  // namespace cimpc::test::achilles

namespace cimpc::test::achilles {

/// The generator's default settings with Achilles' layout and legs.
inline hlip::ReferenceGeneratorParameters reference_parameters() {
  hlip::ReferenceGeneratorParameters p;
  p.layout = layout();
  p.geometry = leg_geometry();
  return p;
}

}  // namespace cimpc::test::achilles
