#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cimpc/io/biped_yaml.hpp"
#include "cimpc/io/trajopt_yaml.hpp"
#include "cimpc/io/urdf.hpp"
#include "cimpc/io/yaml.hpp"
#include "cimpc/control/biped.hpp"
#include "cimpc/control/walker_parameters.hpp"

/// A walker's settings file (docs/walker.md#settings-files: the example biped's walker.yaml holds
/// every key with cimpc's defaults, paper.yaml next to it the paper's values). The robot (its
/// standing configuration, legs, arms) is not here but in its description. Every
/// block and key is optional: what is absent keeps the value of
/// control::WalkerParameters::defaults(); unknown keys are errors naming the key. Schema in
/// docs/walker.md.

namespace cimpc::control::internal::walker_yaml {

using io::YamlMap;
using io::YamlNode;

using Range = SettingRange;

// `value` replaced by the key's when present (the file holds value / unit), then checked
// against the range, key named.
template <class T>
void read_ranged(const YamlMap& m, const char* key, T& value, const Range& range, double unit = 1.0) {
  if constexpr (std::is_same_v<T, int>) {
    value = m.get<int>(key, value);
    if (!range.contains(value)) m.fail(key, range.violation(value));
  } else {
    const double x = m.get<double>(key, value / unit);
    if (!range.contains(x)) m.fail(key, range.violation(x));
    value = x * unit;
  }
}
inline void read_joint_values(const YamlNode& node, control::JointValues& out, Range range);

// Every setting of `block` in control::WalkerParameters::for_each_range, read from m: the
// one list of ranges that WalkerParameters::validate() checks too.
inline void read_block(const YamlMap& m, std::string_view block, control::WalkerParameters& p) {
  control::WalkerParameters::for_each_range(
      p, [&](const char* b, const char* key, auto& value, const Range& range, double unit) {
        if (block != b) return;
        if constexpr (std::is_same_v<std::decay_t<decltype(value)>, control::JointValues>) {
          if (auto n = m.find(key)) read_joint_values(*n, value, range);
        } else {
          read_ranged(m, key, value, range, unit);
        }
      });
}

// A per-joint setting (control::JointValues, docs/walker.md#per-joint-settings), overlaid on `out`:
//   {base_rotation: x | [3], base_position: x | [3], legs: [5 or 6] | {hip_yaw: x, ...},
//    arms: x | [one per arm joint], others: x, joints: {name: x, ...}}
// or the positional form, a list with one value per velocity coordinate (its size is checked
// against the robot's nv when the run starts). Every value must be in `range`.
inline void read_joint_values(const YamlNode& node, control::JointValues& out, Range range) {
  const auto check = [&](const YamlNode& at, double x) {
    if (!range.contains(x)) at.fail(range.violation(x));
    return x;
  };
  if (node.is_sequence()) {
    out = control::JointValues{};
    out.by_index = node.as_vector();
    for (Eigen::Index i = 0; i < out.by_index.size(); ++i)
      if (!range.contains(out.by_index[i])) node.fail("entry " + std::to_string(i) + " " + range.violation(out.by_index[i]));
    return;
  }
  if (!node.is_map()) node.fail("must be a mapping by role ({legs: ..., arms: ...}) or a list by velocity index" + node.describe_found());
  const YamlMap m = node.as_map({"base_rotation", "base_position", "legs", "arms", "others", "joints"});
  // positional values have no roles to overlay: a role form replaces them whole
  if (out.by_index.size() > 0) out = control::JointValues{};
  const auto three = [&](const char* key, Eigen::Vector3d& v) {
    if (auto n = m.find(key)) {
      v = n->is_scalar() ? Eigen::Vector3d::Constant(n->as<double>()) : Eigen::Vector3d(n->as_vector(3));
      for (int i = 0; i < 3; ++i) check(*n, v[i]);
    }
  };
  three("base_rotation", out.base_rotation);
  three("base_position", out.base_position);
  if (auto n = m.find("legs")) {
    if (n->is_sequence()) {
      // five values (hip yaw ... ankle pitch) or six (ankle roll too)
      const Eigen::VectorXd legs = n->as_vector();
      if (legs.size() != kBipedLegJoints && legs.size() != kMaxBipedLegJoints)
        n->fail("has " + std::to_string(legs.size()) + " entries, expected 5 (hip yaw, hip roll, hip pitch, knee, "
                "ankle pitch) or 6 (and ankle roll)");
      for (Eigen::Index j = 0; j < legs.size(); ++j) out.legs[static_cast<std::size_t>(j)] = check(*n, legs[j]);
    } else {
      const YamlMap legs = n->as_map({"hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"});
      for (std::size_t j = 0; j < control::kLegRoles.size(); ++j)
        if (auto v = legs.find(control::kLegRoles[j])) out.legs[j] = check(*v, v->as<double>());
    }
  }
  if (auto n = m.find("arms")) {
    const Eigen::VectorXd arms = n->is_scalar() ? Eigen::VectorXd::Constant(1, n->as<double>()) : n->as_vector();
    if (arms.size() == 0) n->fail("must be one value for every arm joint or a list with one per joint");
    out.arms.assign(arms.data(), arms.data() + arms.size());
    for (const double x : out.arms) check(*n, x);
  }
  if (auto n = m.find("others")) out.others = check(*n, n->as<double>());
  if (auto n = m.find("joints")) {
    if (!n->is_map()) n->fail("must map joint names to values" + n->describe_found());
    for (auto it = n->raw().begin(); it != n->raw().end(); ++it) {
      const std::string name = it->first.Scalar();
      const YamlNode v = n->child(it->second, n->path() + "." + name);
      const double x = check(v, v.as<double>());
      bool replaced = false;
      for (auto& [joint, value] : out.joints)
        if (joint == name) value = x, replaced = true;
      if (!replaced) out.joints.emplace_back(name, x);
    }
  }
}

inline void read_simulator(const YamlMap& m, control::WalkerParameters& p) {
  read_block(m, "simulator", p);
  sim::SimulatorParameters& s = p.simulator;
  s.joint_damping = m.get<bool>("joint_damping", s.joint_damping);
  s.torque_limits = m.get<bool>("torque_limits", s.torque_limits);
  if (m.has("engine")) {
    try {
      s.engine = sim::parse_simulator_engine(m.get<std::string>("engine", "builtin"));
    } catch (const ConfigError& e) {
      m.fail("engine", e.what());
    }
  }
  if (auto n = m.find("mujoco")) {
    const YamlMap mj = n->as_map({"substeps", "contact_time_constant", "contact_damping_ratio",
                                  "impedance_min", "impedance_max", "impedance_width",
                                  "elliptic_cone", "joint_limits"});
    sim::MujocoParameters& p = s.mujoco;
    p.substeps = mj.get<int>("substeps", p.substeps);
    p.contact_time_constant = mj.get<double>("contact_time_constant", p.contact_time_constant);
    p.contact_damping_ratio = mj.get<double>("contact_damping_ratio", p.contact_damping_ratio);
    p.impedance_min = mj.get<double>("impedance_min", p.impedance_min);
    p.impedance_max = mj.get<double>("impedance_max", p.impedance_max);
    p.impedance_width = mj.get<double>("impedance_width", p.impedance_width);
    p.elliptic_cone = mj.get<bool>("elliptic_cone", p.elliptic_cone);
    p.joint_limits = mj.get<bool>("joint_limits", p.joint_limits);
    try {
      p.validate(s.time_step);
    } catch (const ConfigError& e) {
      n->throw_error(e.what());
    }
  }
  try {
    s.validate();
  } catch (const ConfigError& e) {
    m.node().throw_error(std::string("'simulator': ") + e.what());
  }
}

inline void read_mpc(const YamlMap& m, control::WalkerParameters& p) {
  read_block(m, "mpc", p);
  control::MpcParameters& mpc = p.mpc;
  if (auto solver = m.find("solver")) {
    // one key for one fact: a walker file names the iterations per replan mpc.iterations
    if (solver->is_map() && solver->raw()["max_iterations"])
      YamlMap(*solver).fail("max_iterations", "is set by mpc.iterations in a walker file; remove it here");
    io::read_solver_parameters(*solver, mpc.solver);
  }
  if (auto n = m.find("foothold_patches")) {
    const YamlMap f = n->as_map({"enabled", "min_height", "max_height", "max_speed", "half_size"});
    control::FootholdPatchParameters& fp = mpc.foothold_patches;
    fp.enabled = f.get<bool>("enabled", fp.enabled);
    read_block(f, "mpc.foothold_patches", p);
    if (!(fp.max_height > fp.min_height)) f.fail("max_height", "must be above min_height");
  }
}

// conventions: {preset: paper_code | cimpc, then any switch by name} (docs/method/hlip.md#as-coded-switches)
inline void read_conventions(const YamlMap& m, hlip::Conventions& c) {
  using namespace hlip;
  if (m.find("preset"))
    c = m.get_enum<bool>("preset", {{"paper_code", true}, {"cimpc", false}}) ? Conventions::paper_code()
                                                                              : Conventions::cimpc_default();
  c.lagged_phase = m.get<bool>("lagged_phase", c.lagged_phase);
  c.base_height = m.get_enum<BaseHeightConvention>(
      "base_height", {{"as_coded", BaseHeightConvention::kAsCoded}, {"ankle_corrected", BaseHeightConvention::kAnkleCorrected}},
      c.base_height);
  c.ik_failure = m.get_enum<IkFailureHandling>(
      "ik_failure", {{"reuse_previous", IkFailureHandling::kReusePrevious}, {"clamp", IkFailureHandling::kClamp}},
      c.ik_failure);
  c.arms = m.get_enum<ArmReference>("arms", {{"zero", ArmReference::kZero}, {"standing", ArmReference::kStanding}},
                                    c.arms);
  c.base_angular_velocity = m.get_enum<BaseAngularVelocity>(
      "base_angular_velocity",
      {{"ik_quaternion", BaseAngularVelocity::kFromIkQuaternion}, {"base_reference", BaseAngularVelocity::kFromBaseReference}},
      c.base_angular_velocity);
  c.blend_phi = m.get_enum<BlendPhiMode>("blend_phi", {{"as_coded", BlendPhiMode::kAsCoded}, {"paper", BlendPhiMode::kPaper}},
                                         c.blend_phi);
}

inline void read_hlip(const YamlMap& m, control::WalkerParameters& p) {
  hlip::Hlip3dParameters& h = p.reference.hlip;
  read_block(m, "hlip", p);
  p.gait.t_ssp = h.hlip.t_ssp;  // one step duration for the clock and the planner
  h.swing.bezier_order = m.get<int>("bezier_order", h.swing.bezier_order);
  if (h.swing.bezier_order != 5 && h.swing.bezier_order != 7) m.fail("bezier_order", "must be 5 or 7");
  if (!(h.command_limits.z0_min > 0 && h.command_limits.z0_min <= h.command_limits.z0_max))
    m.fail("z_com_lower", "must be > 0 and <= z_com_upper");
}

}  // namespace cimpc::control::internal::walker_yaml

namespace cimpc::control {

/// Reads a walker settings document over `p` (cimpc's defaults, WalkerParameters::defaults(),
/// unless given): files are overlays, each changes only the keys it names.
/// @throws cimpc::YamlError naming file, line and key
inline control::WalkerParameters read_walker_parameters(
    const io::YamlNode& root, control::WalkerParameters p = control::WalkerParameters::defaults()) {
  using namespace cimpc::control::internal::walker_yaml;
  const YamlMap top = root.as_map({"reference_robot", "simulator", "pd", "mpc", "hlip", "conventions", "walker",
                                   "estimator"});
  if (auto n = top.find("reference_robot")) {
    const YamlMap r = n->as_map({"leg_length", "mass"});
    read_block(r, "reference_robot", p);
    if (p.reference_robot.is_set() && !(p.reference_robot.mass > 0))
      r.fail("mass", "must be > 0 with a leg_length (0 for both: the settings are absolute)");
  }
  if (auto n = top.find("simulator")) {
    read_simulator(n->as_map({"time_step", "contact_stiffness", "contact_damping",
                              "friction_coefficient", "max_penetration", "contact_iterations",
                              "contact_tolerance", "joint_damping", "torque_limits", "engine",
                              "mujoco"}),
                   p);
  }
  if (auto n = top.find("pd")) read_block(n->as_map({"kp", "kd"}), "pd", p);
  if (auto n = top.find("mpc")) {
    read_mpc(n->as_map({"num_steps", "time_step", "iterations", "replan_period", "Qq", "Qv", "R",
                        "Qf_q_scaling", "Qf_v_scaling", "solver", "foothold_patches", "coarse_stride",
                        "fine_steps", "cost_decay_time"}),
             p);
  }
  if (auto n = top.find("conventions")) {
    read_conventions(n->as_map({"preset", "lagged_phase", "base_height", "ik_failure", "arms",
                                "base_angular_velocity", "blend_phi"}),
                     p.conventions);
  }
  if (auto n = top.find("hlip")) {
    // one home for one fact: the clock's convention moved to conventions.lagged_phase
    if (n->is_map() && n->raw()["lagged_phase"])
      YamlMap(*n).fail("lagged_phase", "is conventions.lagged_phase now; move it there");
    read_hlip(n->as_map({"t_ssp", "gravity", "z_apex", "z_foot_offset", "bezier_order",
                         "hip_bias", "ux_max", "uy_max", "vx_max", "vy_max", "wz_max_deg",
                         "z_com_lower", "z_com_upper", "vx_base_threshold",
                         "vy_base_threshold", "wz_base_threshold_deg", "blend_rho1",
                         "blend_rho2"}),
              p);
  }
  if (auto n = top.find("walker")) {
    const YamlMap w = n->as_map({"plan_turns", "heading_gain", "fall_height", "log_period"});
    p.plan_turns = w.get<bool>("plan_turns", p.plan_turns);
    read_block(w, "walker", p);
  }
  if (auto n = top.find("estimator")) {
    const YamlMap e = n->as_map({"enabled", "measurement_std", "acceleration_std", "settle_time"});
    p.estimator.enabled = e.get<bool>("enabled", p.estimator.enabled);
    read_block(e, "estimator", p);
  }
  return p;
}

inline control::WalkerParameters load_walker_parameters(const std::string& path) {
  return read_walker_parameters(io::load_yaml_file(path));
}

/// The files in order, each an overlay on the previous result (the first on cimpc's
/// defaults).
inline control::WalkerParameters load_walker_parameters(const std::vector<std::string>& paths) {
  control::WalkerParameters p = control::WalkerParameters::defaults();
  for (const std::string& path : paths) p = read_walker_parameters(io::load_yaml_file(path), p);
  return p;
}

/// A biped from its description file (docs/walker.md#robot-description) and its URDF: `urdf`,
/// or the description's own when empty. Throws ConfigError when the description names no URDF
/// or the URDF does not match it (the message names both files).
inline Biped load_biped(const std::string& description_path, std::string urdf = {}) {
  BipedDescription description = io::load_biped_description(description_path);
  if (urdf.empty()) urdf = description.urdf;
  if (urdf.empty()) throw ConfigError(description_path + ": names no urdf; pass --urdf");
  Model loaded = io::load_urdf(urdf);
  try {
    return make_biped(std::move(loaded), std::move(description));
  } catch (const ConfigError& e) {
    throw ConfigError(urdf + " does not match " + description_path + ": " + e.what());
  }
}

}  // namespace cimpc::control
