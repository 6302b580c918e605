#pragma once

// Reads a biped description file (docs/walker.md#robot-description):
//
//   name: my_biped
//   urdf: my_biped.urdf                 # relative to this file
//   leg_ik: closed_form                 # or numeric: six leg joints, the last an ankle roll
//   legs:                               # hip yaw, hip roll, hip pitch, knee, ankle pitch
//     left:  {joints: [...], foot: left_foot}
//     right: {joints: [...], foot: right_foot}
//   arms:                               # optional
//     left: [...]
//     right: [...]
//   contact_spheres:                    # every sphere of the model: its side and role
//     left_foot_heel: {side: left, role: heel}
//   standing:                           # the standing configuration
//     base_position: [0, 0, 0.95]       # [m]
//     base_quaternion: [1, 0, 0, 0]     # w x y z, normalized
//     joints: {left_knee_pitch_joint: 1.0, ...}   # by name; absent joints are 0
//   com_frame: static_com               # optional: the HLIP's COM point (a frame on the base)
//
// The names are checked against a model by resolve_biped (multibody/biped_description.hpp).

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "cimpc/io/trajopt_yaml.hpp"
#include "cimpc/io/yaml.hpp"
#include "cimpc/multibody/biped_description.hpp"

namespace cimpc::io {

namespace internal::biped_yaml {

inline std::vector<std::string> names(const YamlNode& node) {
  if (!node.is_sequence()) node.fail("must be a list of joint names");
  std::vector<std::string> out;
  for (const YamlNode& item : node.as_list()) out.push_back(item.as<std::string>());
  return out;
}

}  // namespace internal::biped_yaml

/// @throws YamlError naming file, line and key
inline BipedDescription read_biped_description(const YamlNode& root) {
  using internal::biped_yaml::names;
  const YamlMap top =
      root.as_map({"name", "urdf", "leg_ik", "legs", "arms", "contact_spheres", "standing", "com_frame"});
  BipedDescription d;
  d.name = top.get<std::string>("name", "");
  d.leg_ik = top.get_enum<LegIk>("leg_ik", {{"closed_form", LegIk::kClosedForm}, {"numeric", LegIk::kNumeric}},
                                 LegIk::kClosedForm);
  if (top.has("urdf")) d.urdf = cimpc::io::internal::trajopt::resolve_path(root.file(), top.get<std::string>("urdf"));
  const YamlMap legs = top.at("legs").as_map({"left", "right"});
  std::optional<YamlMap> arms;
  if (top.has("arms")) arms = top.at("arms").as_map({"left", "right"});
  for (const Side s : {Side::kLeft, Side::kRight}) {
    const std::string side = side_name(s);
    BipedSideDescription& out = d.sides[static_cast<std::size_t>(s)];
    const YamlMap leg = legs.at(side).as_map({"joints", "foot"});
    out.leg_joints = names(leg.at("joints"));
    const int expected = biped_leg_joints(d.leg_ik);
    if (static_cast<int>(out.leg_joints.size()) != expected)
      leg.fail("joints", "has " + std::to_string(out.leg_joints.size()) + " names, expected " + std::to_string(expected) +
                             " (" + biped_leg_order(d.leg_ik) + (d.leg_ik == LegIk::kClosedForm ? "; leg_ik: closed_form" : "; leg_ik: numeric") + ")");
    out.foot_frame = leg.get<std::string>("foot");
    if (arms && arms->has(side)) out.arm_joints = names(arms->at(side));
  }
  const YamlNode spheres = top.at("contact_spheres");
  if (!spheres.is_map()) spheres.fail("must map each contact sphere to {side, role}");
  for (auto it = spheres.raw().begin(); it != spheres.raw().end(); ++it) {
    const std::string sphere = it->first.Scalar();
    const YamlMap entry = spheres.child(it->second, spheres.path() + "." + sphere).as_map({"side", "role"});
    SphereRoleEntry e;
    e.sphere = sphere;
    e.side = entry.get_enum<Side>("side", {{"left", Side::kLeft}, {"right", Side::kRight}});
    e.role = entry.get_enum<SphereRole>(
        "role", {{"heel", SphereRole::kHeel}, {"toe", SphereRole::kToe}, {"hand", SphereRole::kHand}});
    d.spheres.push_back(e);
  }
  const YamlMap standing = top.at("standing").as_map({"base_position", "base_quaternion", "joints"});
  d.standing.base_position = standing.get<Eigen::Vector3d>("base_position");
  d.standing.base_quaternion = standing.get<Eigen::Vector4d>("base_quaternion");
  const double norm = d.standing.base_quaternion.norm();
  if (!(std::abs(norm - 1.0) < 1e-3))
    standing.fail("base_quaternion", "is not unit (norm " + std::to_string(norm) + "; w x y z, normalized on reading)");
  if (auto joints = standing.find("joints")) {
    if (!joints->raw().IsNull()) {
      if (!joints->is_map()) joints->fail("must map joint names to values");
      for (auto it = joints->raw().begin(); it != joints->raw().end(); ++it) {
        const std::string joint = it->first.Scalar();
        d.standing.joints.emplace_back(joint, joints->child(it->second, joints->path() + "." + joint).as<double>());
      }
    }
  }
  d.com_frame = top.get<std::string>("com_frame", "");
  return d;
}

inline BipedDescription load_biped_description(const std::string& path) {
  return read_biped_description(load_yaml_file(path));
}

/// Loads a description and resolves it against `model` (every name checked).
/// @throws YamlError for a malformed file, ConfigError (naming the file) for a name that does
///         not match the model
inline BipedDescription load_biped_description(const std::string& path, const Model& model) {
  BipedDescription d = load_biped_description(path);
  try {
    resolve_biped(model, d);
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
  return d;
}

}  // namespace cimpc::io
