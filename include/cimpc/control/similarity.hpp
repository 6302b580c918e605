#pragma once

// Settings written for one robot, applied to another of a different size by dynamic similarity
// (docs/walker.md#robots-of-other-sizes): with the length ratio lambda = L / L_ref (L the leg
// length, thigh + shank) and the mass ratio mu = M / M_ref, and time scaled as sqrt(lambda)
// (the Froude rule: gravity is the same for both robots), a setting of dimension
// [mass^a length^b time^c] is multiplied by mu^a lambda^(b + c/2). A uniformly scaled copy of
// the reference robot then runs the dynamically similar controller; the reference robot itself
// gets its settings unchanged (both ratios are exactly 1).

#include <algorithm>
#include <cmath>
#include <string>

#include "cimpc/control/biped.hpp"
#include "cimpc/control/walker_parameters.hpp"

namespace cimpc::control {

/// A robot's size relative to the reference robot.
struct SizeRatio {
  double length = 1.0;  ///< lambda
  double mass = 1.0;    ///< mu

  /// The factor of a setting of dimension [mass^a length^b time^c] (time scales as sqrt(lambda)).
  double factor(double a, double b, double c) const { return std::pow(mass, a) * std::pow(length, b + 0.5 * c); }
};

/// The biped's size relative to `reference`. The ratios are rounded to 1e-6: a settings file
/// writes the reference's size in decimals, and the biped it was written for must get exactly
/// its own values.
/// @throws ConfigError when the reference has a non-positive mass or the biped no mass
inline SizeRatio size_ratio(const ReferenceRobot& reference, const Biped& biped) {
  if (!reference.is_set()) return {};
  if (!(reference.mass > 0.0 && std::isfinite(reference.mass) && std::isfinite(reference.leg_length)))
    throw ConfigError("reference_robot: leg_length and mass must be positive and finite");
  const double leg = biped.legs.thigh_length + biped.legs.shank_length;
  const double mass = biped.model.total_mass();
  if (!(mass > 0.0)) throw ConfigError("biped '" + biped.description.name + "': the model has no mass");
  const auto rounded = [](double x) { return std::round(x * 1e6) / 1e6; };
  return {rounded(leg / reference.leg_length), rounded(mass / reference.mass)};
}

/// `values` with its base rotation, base position and joint entries multiplied by the factors.
inline JointValues scaled(JointValues values, double base_rotation, double base_position, double joints) {
  values.base_rotation *= base_rotation;
  values.base_position *= base_position;
  for (double& x : values.legs) x *= joints;
  for (double& x : values.arms) x *= joints;
  values.others *= joints;
  for (auto& [name, x] : values.joints) x *= joints;
  if (values.by_index.size() > 0) {
    values.by_index.head(std::min<Eigen::Index>(3, values.by_index.size())) *= base_rotation;
    if (values.by_index.size() > 3) values.by_index.segment(3, std::min<Eigen::Index>(3, values.by_index.size() - 3)) *= base_position;
    if (values.by_index.size() > 6) values.by_index.tail(values.by_index.size() - 6) *= joints;
  }
  return values;
}

/// The settings for a robot of another size: every dimensional setting of the controllers
/// scaled by its factor (the table of docs/walker.md#robots-of-other-sizes). Not scaled: the
/// simulator (the world, not the robot), gravity, unitless settings, the solver's numerics.
inline WalkerParameters scaled_settings(WalkerParameters p, const SizeRatio& r) {
  if (r.length == 1.0 && r.mass == 1.0) return p;
  const double length = r.factor(0, 1, 0), time = r.factor(0, 0, 1), speed = r.factor(0, 1, -1),
               rate = r.factor(0, 0, -1);
  // PD: kp [N m / rad] = [M L^2 T^-2], kd [N m s / rad] = [M L^2 T^-1]
  p.kp = scaled(p.kp, 1, 1, r.factor(1, 2, -2));
  p.kd = scaled(p.kd, 1, 1, r.factor(1, 2, -1));
  // MPC: each cost term keeps its share: angles are unitless, so every weight is scaled by
  // 1 / (unit of its variable)^2: base position 1/L^2, base linear velocity T^2/L^2, angular
  // rates T^2, base forces 1/F^2 (F = M L T^-2), torques 1/(F L)^2
  MpcParameters& m = p.mpc;
  m.time_step *= time;
  m.replan_period *= time;
  m.Qq = scaled(m.Qq, 1, 1 / (length * length), 1);
  m.Qv = scaled(m.Qv, time * time, time * time / (length * length), time * time);
  const double force = r.factor(1, 1, -2), torque = r.factor(1, 2, -2);
  m.R = scaled(m.R, 1 / (torque * torque), 1 / (force * force), 1 / (torque * torque));
  auto& contact = m.solver.contact;
  contact.stiffness *= r.factor(1, 0, -2);  // [N/m] = [M T^-2]
  contact.smoothing *= length;
  contact.dissipation_velocity *= speed;
  contact.stiction_velocity *= speed;
  m.foothold_patches.min_height *= length;
  m.foothold_patches.max_height *= length;
  m.foothold_patches.half_size *= length;
  m.foothold_patches.max_speed *= speed;
  // HLIP and the reference
  hlip::Hlip3dParameters& h = p.reference.hlip;
  h.hlip.t_ssp *= time;
  h.hlip.t_dsp *= time;
  p.gait.t_ssp *= time;
  h.swing.apex_height *= length;
  h.swing.ground_offset *= length;
  h.hip_bias *= length;
  h.step_limits.ux_max *= length;
  h.step_limits.uy_max *= length;
  h.command_limits.vx_max *= speed;
  h.command_limits.vy_max *= speed;
  h.command_limits.wz_max *= rate;
  h.command_limits.z0_min *= length;
  h.command_limits.z0_max *= length;
  hlip::BlendParameters& b = p.reference.blend;
  b.vx_base_threshold *= speed;
  b.vy_base_threshold *= speed;
  b.wz_base_threshold *= rate;
  h.lqr.q_position /= length * length;  // [1/m^2], used with FootPlacementGain::kLqr
  h.lqr.q_velocity *= time * time / (length * length);
  h.lqr.r_step /= length * length;
  p.reference.options.dt *= time;  // the HLIP-only controller's knot spacing
  p.heading_gain *= rate;
  p.fall_height *= length;
  return p;
}

}  // namespace cimpc::control
