#pragma once

// A setting with one value per velocity coordinate (PD gains, MPC weights), written by role
// instead of by index, so that one settings file serves any biped of the same topology
// (docs/walker.md#per-joint-settings).

#include <array>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/setting_range.hpp"
#include "cimpc/multibody/biped_description.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc::control {

/// The leg roles, in the order of BipedDescription's leg joints (ankle_roll: six-joint legs).
inline constexpr std::array<const char*, kMaxBipedLegJoints> kLegRoles = {"hip_yaw", "hip_roll",    "hip_pitch",
                                                                          "knee",    "ankle_pitch", "ankle_roll"};

/// One value per velocity coordinate, by role. resolve() expands it for a robot: the base's six
/// coordinates, each leg joint by its role (the same on both sides), each arm joint by its
/// position in the description's arm list (one value: every arm joint), every other joint
/// `others`; then `joints` by name, over all of these. `by_index` (size nv), when set, is the
/// whole vector instead, the positional form of older settings files.
struct JointValues {
  Eigen::Vector3d base_rotation = Eigen::Vector3d::Zero();  ///< v 0-2 (angular)
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();  ///< v 3-5 (linear)
  std::array<double, kMaxBipedLegJoints> legs{};            ///< by kLegRoles
  std::vector<double> arms;  ///< by position in each arm; one entry: every arm joint; empty: 0
  double others = 0.0;       ///< joints that are neither leg nor arm
  std::vector<std::pair<std::string, double>> joints;  ///< by joint name, applied last
  Eigen::VectorXd by_index;                            ///< the positional form (size nv), or empty

  /// @throws ConfigError naming the first value outside `range` ("mpc.Qq.legs.knee must be in
  ///         [0, 1e+09], got -1"); `what` is the setting's name
  void check_range(const std::string& what, const SettingRange& range) const {
    const auto check = [&](const std::string& where, double x) { range.check(what + where, x); };
    for (Eigen::Index i = 0; i < by_index.size(); ++i) check(" entry " + std::to_string(i), by_index[i]);
    for (int i = 0; i < 3; ++i) check(".base_rotation", base_rotation[i]);
    for (int i = 0; i < 3; ++i) check(".base_position", base_position[i]);
    for (std::size_t j = 0; j < legs.size(); ++j) check(std::string(".legs.") + kLegRoles[j], legs[j]);
    for (const double x : arms) check(".arms", x);
    check(".others", others);
    for (const auto& [name, x] : joints) check(".joints." + name, x);
  }

  /// @param what the setting's name, for messages ("mpc.Qq")
  /// @throws ConfigError when by_index has the wrong size, an arm list is longer than one
  ///         value and not the arm's length (a robot without arms ignores it), or a joint name
  ///         is unknown
  Eigen::VectorXd resolve(const Model& model, const BipedDescription& description, const std::string& what) const {
    const auto fail = [&](const std::string& m) { throw ConfigError(what + ": " + m); };
    if (by_index.size() > 0) {
      if (by_index.size() != model.nv)
        fail(std::to_string(by_index.size()) + " entries by velocity index, the model has nv = " +
             std::to_string(model.nv));
      return by_index;
    }
    Eigen::VectorXd out = Eigen::VectorXd::Constant(model.nv, others);
    out.head<3>() = base_rotation;
    out.segment<3>(3) = base_position;
    for (const BipedSideDescription& side : description.sides) {
      for (std::size_t j = 0; j < side.leg_v.size(); ++j) out[side.leg_v[j]] = legs[j];
      if (!side.arm_v.empty() && arms.size() > 1 && arms.size() != side.arm_v.size())
        fail(std::to_string(arms.size()) + " arm values, the arms have " + std::to_string(side.arm_v.size()) +
             " joints (give one value for all, or one per joint)");
      for (std::size_t j = 0; j < side.arm_v.size(); ++j)
        out[side.arm_v[j]] = arms.empty() ? 0.0 : arms[arms.size() == 1 ? 0 : j];
    }
    for (const auto& [name, value] : joints) {
      const int b = model.find_joint(name);
      if (b < 0 || model.nv_joint[b] != 1) fail("the model has no one-coordinate joint '" + name + "'");
      out[model.idx_v[b]] = value;
    }
    return out;
  }
};

}  // namespace cimpc::control
