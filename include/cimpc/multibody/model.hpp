#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/multibody/frame.hpp"
#include "cimpc/multibody/joint.hpp"
#include "cimpc/spatial/inertia.hpp"
#include "cimpc/spatial/transform.hpp"

namespace cimpc {

/// Limits and damping of one joint coordinate (URDF <limit> and <dynamics>).
template <typename Scalar>
struct JointLimitsTpl {
  Scalar lower = -std::numeric_limits<Scalar>::infinity();
  Scalar upper = std::numeric_limits<Scalar>::infinity();
  Scalar effort = std::numeric_limits<Scalar>::infinity();
  Scalar velocity = std::numeric_limits<Scalar>::infinity();
  Scalar damping = Scalar(0);
};

/// Kinematic tree of rigid bodies (immutable once built).
///
/// Body 0 is the world. Every other body b has exactly one inbound joint, from parent[b] < b,
/// whose frame sits at X_PJ[b] in the parent body frame; the body frame is the joint frame
/// moved by the joint transform X_J(q) (see joint.hpp). Bodies are numbered depth-first, so the
/// coordinates idx_q[b], idx_v[b] follow Drake's numbering for the same URDF.
///
/// State layout (see configuration.hpp): a free joint (allowed only on a child of the world)
/// stores q = [quat w,x,y,z, p_WB] and v = [w_WB in W, v_WB in W]; other joints one scalar each.
template <typename Scalar>
struct ModelTpl {
  int nq = 0;
  int nv = 0;
  int nbodies = 1;  // including the world

  // per body (index 0 = world, with placeholder entries)
  std::vector<int> parent{-1};
  std::vector<JointType> joint_type{JointType::kFixed};
  std::vector<TransformTpl<Scalar>> X_PJ{TransformTpl<Scalar>()};
  std::vector<Vector3<Scalar>> axis{Vector3<Scalar>::Zero()};
  std::vector<int> idx_q{0};
  std::vector<int> idx_v{0};
  std::vector<int> nq_joint{0};
  std::vector<int> nv_joint{0};
  std::vector<InertiaTpl<Scalar>> inertia{InertiaTpl<Scalar>()};
  std::vector<std::string> body_names{"world"};
  std::vector<std::string> joint_names{"universe"};
  std::vector<std::vector<int>> children{{}};
  /// last velocity index (exclusive) of the subtree of body b: its dofs are [idx_v[b], end)
  std::vector<int> subtree_v_end{0};
  /// for each velocity index, the body that owns it
  std::vector<int> body_of_v;

  // per velocity coordinate (free joints: the six entries share the base's limits)
  VectorX<Scalar> effort_limit;
  VectorX<Scalar> velocity_limit;
  VectorX<Scalar> damping;
  // per configuration coordinate
  VectorX<Scalar> lower_position_limit;
  VectorX<Scalar> upper_position_limit;

  std::vector<FrameTpl<Scalar>> frames;
  std::vector<ContactSphereTpl<Scalar>> contact_spheres;
  std::vector<ContactBoxTpl<Scalar>> contact_boxes;

  Vector3<Scalar> gravity = Vector3<Scalar>(Scalar(0), Scalar(0), Scalar(-9.81));

  std::string name;

  /// Add a body with its inbound joint. Returns the new body index.
  /// @param parent_body index of an existing body (0 = world)
  /// @param type joint kind (kFree only under the world; kFixed is rejected: merge instead)
  /// @param X_PJ_in joint frame in the parent body frame
  /// @param axis_in joint axis in the joint frame (normalized here; must be non-zero unless free)
  int add_body(int parent_body, JointType type, const TransformTpl<Scalar>& X_PJ_in,
               const Vector3<Scalar>& axis_in, const std::string& joint_name,
               const std::string& body_name, const InertiaTpl<Scalar>& body_inertia,
               const JointLimitsTpl<Scalar>& limits = JointLimitsTpl<Scalar>()) {
    using std::sqrt;
    CIMPC_CHECK_AS(DimensionError, parent_body >= 0 && parent_body < nbodies,
                "add_body: parent index " << parent_body << " out of range for joint '"
                                          << joint_name << "'");
    CIMPC_CHECK_AS(ConfigError, type != JointType::kFixed,
                "add_body: fixed joint '" << joint_name << "' must be merged into its parent");
    CIMPC_CHECK_AS(ConfigError, type != JointType::kFree || parent_body == 0,
                "add_body: free joint '" << joint_name << "' must connect a body to the world");
    Vector3<Scalar> unit_axis = axis_in;
    if (type != JointType::kFree) {
      const Scalar norm = sqrt(axis_in.squaredNorm());
      CIMPC_CHECK_AS(ConfigError, norm > Scalar(1e-12), "add_body: zero axis for joint '" << joint_name << "'");
      unit_axis = axis_in / norm;
    }
    CIMPC_CHECK_AS(ConfigError, body_inertia.mass >= Scalar(0),
                "add_body: negative mass for body '" << body_name << "'");
    CIMPC_CHECK_AS(ConfigError, find_body(body_name) < 0, "add_body: duplicate body name '" << body_name << "'");
    // keep depth-first numbering: a new body must extend the last open subtree
    CIMPC_CHECK_AS(ConfigError, is_depth_first_parent(parent_body),
                "add_body: body '" << body_name
                                   << "' breaks depth-first order; add subtrees one at a time");

    const int b = nbodies++;
    parent.push_back(parent_body);
    joint_type.push_back(type);
    X_PJ.push_back(X_PJ_in);
    axis.push_back(unit_axis);
    idx_q.push_back(nq);
    idx_v.push_back(nv);
    nq_joint.push_back(joint_nq(type));
    nv_joint.push_back(joint_nv(type));
    inertia.push_back(body_inertia);
    body_names.push_back(body_name);
    joint_names.push_back(joint_name);
    children.emplace_back();
    children[parent_body].push_back(b);
    subtree_v_end.push_back(0);

    const int jq = joint_nq(type), jv = joint_nv(type);
    resize_keep(lower_position_limit, nq + jq, -std::numeric_limits<Scalar>::infinity());
    resize_keep(upper_position_limit, nq + jq, std::numeric_limits<Scalar>::infinity());
    resize_keep(effort_limit, nv + jv, limits.effort);
    resize_keep(velocity_limit, nv + jv, limits.velocity);
    resize_keep(damping, nv + jv, limits.damping);
    if (type != JointType::kFree) {
      lower_position_limit[nq] = limits.lower;
      upper_position_limit[nq] = limits.upper;
    }
    for (int k = 0; k < jv; ++k) body_of_v.push_back(b);
    nq += jq;
    nv += jv;
    // subtree ends of b and every ancestor now reach nv
    for (int a = b; a > 0; a = parent[a]) subtree_v_end[a] = nv;
    subtree_v_end[0] = nv;
    frames.push_back(FrameTpl<Scalar>{body_name, b, TransformTpl<Scalar>()});
    return b;
  }

  /// Rigidly attach extra inertia (a merged fixed child) to a body; X_BC is the child's pose.
  void merge_inertia(int body, const InertiaTpl<Scalar>& child_inertia,
                     const TransformTpl<Scalar>& X_BC) {
    CIMPC_CHECK_AS(DimensionError, body > 0 && body < nbodies, "merge_inertia: body index " << body);
    inertia[body] = inertia[body] + child_inertia.transformed(X_BC);
  }

  /// Add a named frame on a body. Returns its index.
  int add_frame(const std::string& frame_name, int body, const TransformTpl<Scalar>& X_BF) {
    CIMPC_CHECK_AS(DimensionError, body >= 0 && body < nbodies, "add_frame: body index " << body);
    CIMPC_CHECK_AS(ConfigError, find_frame(frame_name) < 0, "add_frame: duplicate frame name '" << frame_name
                                                                               << "'");
    frames.push_back(FrameTpl<Scalar>{frame_name, body, X_BF});
    return static_cast<int>(frames.size()) - 1;
  }

  int add_contact_sphere(const std::string& sphere_name, int body, const Vector3<Scalar>& p_BC,
                         const Scalar& radius) {
    CIMPC_CHECK_AS(DimensionError, body >= 0 && body < nbodies, "add_contact_sphere: body index " << body);
    CIMPC_CHECK_AS(ConfigError, radius > Scalar(0), "add_contact_sphere: non-positive radius for '"
                                        << sphere_name << "'");
    contact_spheres.push_back(ContactSphereTpl<Scalar>{sphere_name, body, p_BC, radius});
    return static_cast<int>(contact_spheres.size()) - 1;
  }

  int add_contact_box(const std::string& box_name, int body, const TransformTpl<Scalar>& X_BO,
                      const Vector3<Scalar>& half_extents) {
    CIMPC_CHECK_AS(DimensionError, body >= 0 && body < nbodies, "add_contact_box: body index " << body);
    CIMPC_CHECK_AS(ConfigError, (half_extents.array() > Scalar(0)).all(),
                "add_contact_box: non-positive size for '" << box_name << "'");
    contact_boxes.push_back(ContactBoxTpl<Scalar>{box_name, body, X_BO, half_extents});
    return static_cast<int>(contact_boxes.size()) - 1;
  }

  /// -1 when absent.
  int find_body(const std::string& body_name) const { return find_in(body_names, body_name); }
  int find_joint(const std::string& joint_name) const { return find_in(joint_names, joint_name); }
  int find_frame(const std::string& frame_name) const {
    for (std::size_t i = 0; i < frames.size(); ++i)
      if (frames[i].name == frame_name) return static_cast<int>(i);
    return -1;
  }
  /// Like find_*, but throws cimpc::Error naming the missing item.
  int body_id(const std::string& body_name) const {
    const int id = find_body(body_name);
    CIMPC_CHECK_AS(ConfigError, id >= 0, "no body named '" << body_name << "'");
    return id;
  }
  int joint_id(const std::string& joint_name) const {
    const int id = find_joint(joint_name);
    CIMPC_CHECK_AS(ConfigError, id >= 0, "no joint named '" << joint_name << "'");
    return id;
  }
  int frame_id(const std::string& frame_name) const {
    const int id = find_frame(frame_name);
    CIMPC_CHECK_AS(ConfigError, id >= 0, "no frame named '" << frame_name << "'");
    return id;
  }

  /// True when the first body (index 1) is attached to the world by a free joint.
  bool has_floating_base() const { return nbodies > 1 && joint_type[1] == JointType::kFree; }

  /// Total mass of all bodies.
  Scalar total_mass() const {
    Scalar m(0);
    for (int b = 1; b < nbodies; ++b) m += inertia[b].mass;
    return m;
  }

  /// j is an ancestor of b or b itself.
  bool is_ancestor_or_self(int j, int b) const {
    for (int a = b; a >= 0; a = parent[a])
      if (a == j) return true;
    return false;
  }

  template <typename NewScalar>
  ModelTpl<NewScalar> cast() const {
    ModelTpl<NewScalar> out;
    out.nq = nq;
    out.nv = nv;
    out.nbodies = nbodies;
    out.parent = parent;
    out.joint_type = joint_type;
    out.X_PJ.clear();
    out.axis.clear();
    out.inertia.clear();
    for (int b = 0; b < nbodies; ++b) {
      out.X_PJ.push_back(X_PJ[b].template cast<NewScalar>());
      out.axis.push_back(axis[b].template cast<NewScalar>());
      out.inertia.push_back(inertia[b].template cast<NewScalar>());
    }
    out.idx_q = idx_q;
    out.idx_v = idx_v;
    out.nq_joint = nq_joint;
    out.nv_joint = nv_joint;
    out.body_names = body_names;
    out.joint_names = joint_names;
    out.children = children;
    out.subtree_v_end = subtree_v_end;
    out.body_of_v = body_of_v;
    out.effort_limit = effort_limit.template cast<NewScalar>();
    out.velocity_limit = velocity_limit.template cast<NewScalar>();
    out.damping = damping.template cast<NewScalar>();
    out.lower_position_limit = lower_position_limit.template cast<NewScalar>();
    out.upper_position_limit = upper_position_limit.template cast<NewScalar>();
    for (const auto& f : frames) out.frames.push_back(f.template cast<NewScalar>());
    for (const auto& s : contact_spheres)
      out.contact_spheres.push_back(s.template cast<NewScalar>());
    for (const auto& c : contact_boxes) out.contact_boxes.push_back(c.template cast<NewScalar>());
    out.gravity = gravity.template cast<NewScalar>();
    out.name = name;
    return out;
  }

 private:
  static int find_in(const std::vector<std::string>& names, const std::string& key) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == key) return static_cast<int>(i);
    return -1;
  }
  // depth-first: the parent must be the last body or one of its ancestors
  bool is_depth_first_parent(int parent_body) const {
    return is_ancestor_or_self(parent_body, nbodies - 1);
  }
  static void resize_keep(VectorX<Scalar>& vec, int size, const Scalar& fill) {
    const int old = static_cast<int>(vec.size());
    vec.conservativeResize(size);
    for (int i = old; i < size; ++i) vec[i] = fill;
  }
};

using Model = ModelTpl<double>;

}  // namespace cimpc
