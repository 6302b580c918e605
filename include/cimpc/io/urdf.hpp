#pragma once

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include <tinyxml2.h>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/io/text_file.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/multibody/joint.hpp"
#include "cimpc/multibody/model.hpp"
#include "cimpc/spatial/inertia.hpp"
#include "cimpc/spatial/quaternion.hpp"
#include "cimpc/spatial/transform.hpp"

/// URDF -> Model (tinyxml2; part of the cimpc::io target). See docs/urdf.md for the rules.

namespace cimpc::io {

/// Options of the URDF loader.
struct UrdfOptions {
  /// Put a free joint (q = [quat w,x,y,z, p_WB], v = [w_WB, v_WB] in W) between the world and the
  /// root link. When false, the root link is welded to the world: its inertia (and that of its
  /// fixed children) is dropped and its non-fixed child joints attach to the world body.
  bool floating_base = true;
};

/// Build a Model from a URDF document held in a string.
///
/// Bodies are numbered depth-first from the root, children in the file order of their joints
/// (Drake's numbering). Fixed joints are merged into the parent body (mass, COM and inertia
/// combined exactly, recursively through chains); every link, merged or not, becomes a frame.
/// Collision spheres and boxes become contact geometry named after their link.
/// @param xml the URDF text
/// @param source_name name used in error messages (the file path for load_urdf)
/// @throws cimpc::ParseError naming the source, the element, the line and the reason
inline Model load_urdf_string(const std::string& xml, const UrdfOptions& options = {},
                              const std::string& source_name = "<string>");

/// Build a Model from a URDF file (see load_urdf_string).
/// @throws cimpc::ParseError when the file cannot be read or is malformed
inline Model load_urdf(const std::string& path, const UrdfOptions& options = {});

}  // namespace cimpc::io

namespace cimpc::io::internal::urdf {

/// Relative tolerance of the triangle inequality on principal moments, enough for tensors
/// printed with six significant digits.
constexpr double kTriangleTolerance = 1e-6;

/// Name of the free joint added under the root link when UrdfOptions::floating_base is set.
constexpr const char* kRootJointName = "root_joint";

enum class Kind { kRevolute, kContinuous, kPrismatic, kFixed, kFloating, kPlanar };

struct Geometry {
  bool is_sphere = true;
  Transform X_LG;  // geometry pose in the link frame
  double radius = 0.0;
  Vector3<double> half_extents = Vector3<double>::Zero();
  int line = 0;
};

struct Link {
  std::string name;
  int line = 0;
  Inertia inertia;  // in the link frame
  std::vector<Geometry> collisions;
  int parent_joint = -1;
  std::vector<int> child_joints;  // file order
};

struct Joint {
  std::string name;
  int line = 0;
  Kind kind = Kind::kFixed;
  int parent = -1, child = -1;  // link indices
  Transform X_PJ;               // joint frame in the parent link frame
  Vector3<double> axis = Vector3<double>::UnitX();
  JointLimitsTpl<double> limits;
};

/// Collects the source name for messages and throws ParseError.
class Reporter {
 public:
  explicit Reporter(std::string source) : source_(std::move(source)) {}

  /// "<source>:<line>: <element>: <reason>" (line omitted when unknown).
  [[noreturn]] void fail(int line, const std::string& element, const std::string& reason) const {
    std::ostringstream msg;
    msg << source_;
    if (line > 0) msg << ":" << line;
    msg << ": ";
    if (!element.empty()) msg << element << ": ";
    msg << reason;
    throw ParseError(msg.str());
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

// appended, not "'" + excerpt(s) + "'": GCC 12 warns (-Wrestrict, a false positive, GCC PR 105651)
// on the insert at the front that operator+(const char*, string&&) inlines to
inline std::string quote_name(const std::string& s) {
  std::string out = "'";
  out += excerpt(s);
  out += '\'';
  return out;
}

/// Parse exactly `count` finite numbers separated by whitespace; false on any defect.
inline bool parse_numbers(const char* text, double* out, int count) {
  const char* p = text;
  const char* end = text + std::char_traits<char>::length(text);
  auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  for (int i = 0; i < count; ++i) {
    while (p < end && is_space(*p)) ++p;
    if (p < end && *p == '+') ++p;  // from_chars rejects a leading '+'
    // from_chars is locale-independent, unlike strtod
    const auto result = std::from_chars(p, end, out[i]);
    if (result.ec != std::errc() || !std::isfinite(out[i])) return false;
    p = result.ptr;
    if (p < end && !is_space(*p)) return false;
  }
  while (p < end && is_space(*p)) ++p;
  return p == end;
}

/// Read an attribute of `count` numbers; `fallback` (may be null) when absent, else an error.
inline void read_numbers(const Reporter& rep, const tinyxml2::XMLElement* el, const char* attr,
                         int count, double* out, const double* fallback, const std::string& where) {
  const char* text = el->Attribute(attr);
  if (text == nullptr) {
    if (fallback == nullptr)
      rep.fail(el->GetLineNum(), where, std::string("missing attribute '") + attr + "'");
    for (int i = 0; i < count; ++i) out[i] = fallback[i];
    return;
  }
  if (!parse_numbers(text, out, count)) {
    std::ostringstream reason;
    reason << "attribute '" << attr << "' = \"" << excerpt(text) << "\" is not "
           << (count == 1 ? "a finite number" : std::to_string(count) + " finite numbers");
    rep.fail(el->GetLineNum(), where, reason.str());
  }
}

inline double read_scalar(const Reporter& rep, const tinyxml2::XMLElement* el, const char* attr,
                          const double* fallback, const std::string& where) {
  double value = 0.0;
  read_numbers(rep, el, attr, 1, &value, fallback, where);
  return value;
}

inline Vector3<double> read_vector3(const Reporter& rep, const tinyxml2::XMLElement* el,
                                    const char* attr, const Vector3<double>& fallback,
                                    const std::string& where) {
  Vector3<double> v;
  read_numbers(rep, el, attr, 3, v.data(), fallback.data(), where);
  return v;
}

/// <origin xyz rpy> of `parent` (identity when absent): R = Rz(yaw) Ry(pitch) Rx(roll).
inline Transform read_origin(const Reporter& rep, const tinyxml2::XMLElement* parent,
                             const std::string& where) {
  const tinyxml2::XMLElement* origin = parent->FirstChildElement("origin");
  if (origin == nullptr) return Transform();
  const std::string at = where + " <origin>";
  const Vector3<double> xyz = read_vector3(rep, origin, "xyz", Vector3<double>::Zero(), at);
  const Vector3<double> rpy = read_vector3(rep, origin, "rpy", Vector3<double>::Zero(), at);
  return Transform(rotation_from_rpy<double>(rpy[0], rpy[1], rpy[2]), xyz);
}

/// <inertial>: mass m, COM c = origin xyz, I_c = R I R^T with R the origin rotation.
/// Checks m >= 0 and that I is a physical inertia: zero (point mass or massless), or positive
/// definite with principal moments obeying the triangle inequality I1 + I2 >= I3.
inline Inertia read_inertial(const Reporter& rep, const tinyxml2::XMLElement* link_el,
                             const std::string& link_where) {
  const tinyxml2::XMLElement* inertial = link_el->FirstChildElement("inertial");
  if (inertial == nullptr) return Inertia();
  const std::string where = link_where + " <inertial>";
  const Transform X_LI = read_origin(rep, inertial, where);

  const tinyxml2::XMLElement* mass_el = inertial->FirstChildElement("mass");
  if (mass_el == nullptr) rep.fail(inertial->GetLineNum(), where, "missing <mass>");
  const double mass = read_scalar(rep, mass_el, "value", nullptr, where + " <mass>");
  if (mass < 0.0) {
    std::ostringstream reason;
    reason << "negative mass " << mass;
    rep.fail(mass_el->GetLineNum(), where + " <mass>", reason.str());
  }

  const tinyxml2::XMLElement* inertia_el = inertial->FirstChildElement("inertia");
  if (inertia_el == nullptr) rep.fail(inertial->GetLineNum(), where, "missing <inertia>");
  const std::string at = where + " <inertia>";
  const double zero = 0.0;
  const double ixx = read_scalar(rep, inertia_el, "ixx", &zero, at);
  const double iyy = read_scalar(rep, inertia_el, "iyy", &zero, at);
  const double izz = read_scalar(rep, inertia_el, "izz", &zero, at);
  const double ixy = read_scalar(rep, inertia_el, "ixy", &zero, at);
  const double ixz = read_scalar(rep, inertia_el, "ixz", &zero, at);
  const double iyz = read_scalar(rep, inertia_el, "iyz", &zero, at);
  Matrix3<double> I;
  I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;

  // physical validity on the principal moments (they do not depend on the frame)
  if (!I.isZero(0.0)) {
    const Eigen::SelfAdjointEigenSolver<Matrix3<double>> eig(I, Eigen::EigenvaluesOnly);
    const Vector3<double> moments = eig.eigenvalues();  // ascending
    std::ostringstream values;
    values << "(principal moments " << moments[0] << ", " << moments[1] << ", " << moments[2]
           << ")";
    if (!(moments[0] > 0.0))
      rep.fail(inertia_el->GetLineNum(), at,
               "inertia tensor is not positive definite " + values.str());
    if (moments[0] + moments[1] < moments[2] * (1.0 - kTriangleTolerance))
      rep.fail(inertia_el->GetLineNum(), at,
               "inertia tensor violates the triangle inequality I1 + I2 >= I3 " + values.str());
  }
  // the tensor is given about the COM in the inertial frame; rotate it into the link frame
  return Inertia(mass, X_LI.p, X_LI.R * I * X_LI.R.transpose());
}

/// <collision> elements with a <sphere> or <box> geometry; others (mesh, cylinder) are skipped.
inline std::vector<Geometry> read_collisions(const Reporter& rep,
                                             const tinyxml2::XMLElement* link_el,
                                             const std::string& link_where) {
  std::vector<Geometry> out;
  for (const tinyxml2::XMLElement* col = link_el->FirstChildElement("collision"); col != nullptr;
       col = col->NextSiblingElement("collision")) {
    const std::string where = link_where + " <collision>";
    const tinyxml2::XMLElement* geom = col->FirstChildElement("geometry");
    if (geom == nullptr) rep.fail(col->GetLineNum(), where, "missing <geometry>");
    Geometry g;
    g.X_LG = read_origin(rep, col, where);
    g.line = col->GetLineNum();
    if (const tinyxml2::XMLElement* sphere = geom->FirstChildElement("sphere")) {
      g.is_sphere = true;
      g.radius = read_scalar(rep, sphere, "radius", nullptr, where + " <sphere>");
      if (!(g.radius > 0.0))
        rep.fail(sphere->GetLineNum(), where + " <sphere>", "non-positive sphere radius");
    } else if (const tinyxml2::XMLElement* box = geom->FirstChildElement("box")) {
      g.is_sphere = false;
      Vector3<double> size;
      read_numbers(rep, box, "size", 3, size.data(), nullptr, where + " <box>");
      if (!(size.array() > 0.0).all())
        rep.fail(box->GetLineNum(), where + " <box>", "non-positive box size");
      g.half_extents = 0.5 * size;
    } else {
      continue;
    }
    out.push_back(g);
  }
  return out;
}

inline Kind parse_kind(const Reporter& rep, const tinyxml2::XMLElement* el,
                       const std::string& where) {
  const char* type = el->Attribute("type");
  if (type == nullptr) rep.fail(el->GetLineNum(), where, "missing attribute 'type'");
  static const std::map<std::string, Kind> kinds = {
      {"revolute", Kind::kRevolute},   {"continuous", Kind::kContinuous},
      {"prismatic", Kind::kPrismatic}, {"fixed", Kind::kFixed},
      {"floating", Kind::kFloating},   {"planar", Kind::kPlanar}};
  const auto it = kinds.find(type);
  if (it == kinds.end())
    rep.fail(el->GetLineNum(), where, std::string("unknown joint type '") + excerpt(type) + "'");
  return it->second;
}

/// <parent link> / <child link> of a joint, as a link index.
inline int read_link_ref(const Reporter& rep, const tinyxml2::XMLElement* joint_el, const char* tag,
                         const std::map<std::string, int>& link_index, const std::string& where) {
  const tinyxml2::XMLElement* el = joint_el->FirstChildElement(tag);
  const char* name = el != nullptr ? el->Attribute("link") : nullptr;
  if (name == nullptr)
    rep.fail(el != nullptr ? el->GetLineNum() : joint_el->GetLineNum(), where,
             std::string("missing <") + tag + " link=\"...\">");
  const auto it = link_index.find(name);
  if (it == link_index.end())
    rep.fail(el->GetLineNum(), where + " <" + tag + ">",
             std::string("unknown link '") + excerpt(name) + "'");
  return it->second;
}

/// <limit> and <dynamics>. Missing bounds are infinite (Drake's rule); continuous joints have
/// no position bounds.
inline JointLimitsTpl<double> read_limits(const Reporter& rep, const tinyxml2::XMLElement* el,
                                          Kind kind, const std::string& where) {
  JointLimitsTpl<double> limits;
  if (const tinyxml2::XMLElement* limit = el->FirstChildElement("limit")) {
    const std::string at = where + " <limit>";
    const double inf = std::numeric_limits<double>::infinity();
    const double minus_inf = -inf;
    limits.lower = read_scalar(rep, limit, "lower", &minus_inf, at);
    limits.upper = read_scalar(rep, limit, "upper", &inf, at);
    limits.effort = read_scalar(rep, limit, "effort", &inf, at);
    limits.velocity = read_scalar(rep, limit, "velocity", &inf, at);
    if (limits.lower > limits.upper) {
      std::ostringstream reason;
      reason << "lower limit " << limits.lower << " > upper limit " << limits.upper;
      rep.fail(limit->GetLineNum(), at, reason.str());
    }
    if (limits.effort < 0.0) rep.fail(limit->GetLineNum(), at, "negative effort limit");
    if (limits.velocity < 0.0) rep.fail(limit->GetLineNum(), at, "negative velocity limit");
    if (kind == Kind::kContinuous) {
      limits.lower = minus_inf;
      limits.upper = inf;
    }
  }
  if (const tinyxml2::XMLElement* dynamics = el->FirstChildElement("dynamics")) {
    const double zero = 0.0;
    limits.damping = read_scalar(rep, dynamics, "damping", &zero, where + " <dynamics>");
    if (limits.damping < 0.0)
      rep.fail(dynamics->GetLineNum(), where + " <dynamics>", "negative damping");
  }
  return limits;
}

/// The parsed document: links and joints in file order, with the tree links filled in.
struct Document {
  std::string robot_name;
  std::vector<Link> links;
  std::vector<Joint> joints;
  int root = -1;
};

inline Document parse_document(const Reporter& rep, const std::string& xml) {
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos) rep.fail(0, "", "the document is empty");
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    rep.fail(doc.ErrorLineNum(), "", std::string("XML syntax error: ") + doc.ErrorStr());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) {
    const tinyxml2::XMLElement* top = doc.RootElement();
    rep.fail(top != nullptr ? top->GetLineNum() : 0, "", "no <robot> element at the top level");
  }

  Document out;
  if (const char* name = robot->Attribute("name")) out.robot_name = name;

  // links, with duplicate names rejected
  std::map<std::string, int> link_index;
  for (const tinyxml2::XMLElement* el = robot->FirstChildElement("link"); el != nullptr;
       el = el->NextSiblingElement("link")) {
    const char* name = el->Attribute("name");
    if (name == nullptr || *name == '\0') rep.fail(el->GetLineNum(), "<link>", "missing name");
    const std::string where = "link " + quote_name(name);
    if (link_index.count(name) != 0) rep.fail(el->GetLineNum(), where, "duplicate link name");
    Link link;
    link.name = name;
    link.line = el->GetLineNum();
    link.inertia = read_inertial(rep, el, where);
    link.collisions = read_collisions(rep, el, where);
    link_index.emplace(link.name, static_cast<int>(out.links.size()));
    out.links.push_back(std::move(link));
  }
  if (out.links.empty()) rep.fail(robot->GetLineNum(), "<robot>", "no <link> elements");

  // joints, in file order: this order fixes the body numbering
  std::map<std::string, int> joint_index;
  for (const tinyxml2::XMLElement* el = robot->FirstChildElement("joint"); el != nullptr;
       el = el->NextSiblingElement("joint")) {
    const char* name = el->Attribute("name");
    if (name == nullptr || *name == '\0') rep.fail(el->GetLineNum(), "<joint>", "missing name");
    const std::string where = "joint " + quote_name(name);
    if (joint_index.count(name) != 0) rep.fail(el->GetLineNum(), where, "duplicate joint name");
    Joint joint;
    joint.name = name;
    joint.line = el->GetLineNum();
    joint.kind = parse_kind(rep, el, where);
    // a mimic joint loaded as an independent one would move on its own: refuse, do not guess
    if (const tinyxml2::XMLElement* mimic = el->FirstChildElement("mimic"))
      rep.fail(mimic->GetLineNum(), where + " <mimic>",
               "mimic joints are not supported (the joint would move independently); remove "
               "<mimic> to load it as an independent joint");
    joint.parent = read_link_ref(rep, el, "parent", link_index, where);
    joint.child = read_link_ref(rep, el, "child", link_index, where);
    joint.X_PJ = read_origin(rep, el, where);
    if (const tinyxml2::XMLElement* axis = el->FirstChildElement("axis")) {
      joint.axis = read_vector3(rep, axis, "xyz", Vector3<double>::UnitX(), where + " <axis>");
      const bool needs_axis = joint.kind == Kind::kRevolute || joint.kind == Kind::kContinuous ||
                              joint.kind == Kind::kPrismatic;
      // scaled by its largest entry first: |(0, 1e200, 0)| overflows, and axis / inf is zero
      const double largest = joint.axis.cwiseAbs().maxCoeff();
      if (largest > 0) joint.axis /= largest;
      if (needs_axis && !(largest > 0 && joint.axis.norm() > 1e-12))
        rep.fail(axis->GetLineNum(), where + " <axis>", "zero axis");
    }
    joint.limits = read_limits(rep, el, joint.kind, where);

    // tree links: one parent per link
    Link& child = out.links[joint.child];
    if (child.parent_joint >= 0)
      rep.fail(joint.line, where,
               "link " + quote_name(child.name) + " has two parents (also child of joint " +
                   quote_name(out.joints[child.parent_joint].name) + ")");
    const int j = static_cast<int>(out.joints.size());
    child.parent_joint = j;
    out.links[joint.parent].child_joints.push_back(j);
    joint_index.emplace(joint.name, j);
    out.joints.push_back(std::move(joint));
  }

  // exactly one root; every other link must hang below it (else the joints form a cycle)
  std::vector<int> roots;
  for (int l = 0; l < static_cast<int>(out.links.size()); ++l)
    if (out.links[l].parent_joint < 0) roots.push_back(l);
  if (roots.size() > 1) {
    std::string names;
    for (int l : roots) names += (names.empty() ? "" : ", ") + quote_name(out.links[l].name);
    rep.fail(out.links[roots[1]].line, "<robot>",
             "several root links (links without a parent joint): " + names);
  }
  std::vector<bool> reached(out.links.size(), false);
  if (roots.size() == 1) {
    out.root = roots[0];
    std::vector<int> stack{out.root};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      reached[l] = true;
      for (int j : out.links[l].child_joints) stack.push_back(out.joints[j].child);
    }
  }
  for (int l = 0; l < static_cast<int>(out.links.size()); ++l) {
    if (reached[l]) continue;
    // walk up the parents until a link repeats: that loop is the cycle
    std::vector<int> seen(out.links.size(), -1);
    int a = l;
    for (int step = 0; seen[a] < 0; ++step) {
      seen[a] = step;
      a = out.joints[out.links[a].parent_joint].parent;
    }
    std::string chain = quote_name(out.links[a].name);
    int b = a;
    do {
      b = out.joints[out.links[b].parent_joint].parent;
      chain += " <- " + quote_name(out.links[b].name);
    } while (b != a);
    const Joint& closing = out.joints[out.links[a].parent_joint];
    rep.fail(closing.line, "joint " + quote_name(closing.name),
             "the joints form a cycle (child <- parent): " + chain +
                 (roots.empty() ? "; there is no root link" : ""));
  }
  return out;
}

/// Depth-first construction of the model from the parsed tree.
class Builder {
 public:
  Builder(const Reporter& rep, const Document& doc, const io::UrdfOptions& options)
      : rep_(rep), doc_(doc), options_(options) {}

  Model build() {
    model_.name = doc_.robot_name;
    const Link& root = doc_.links[doc_.root];
    int root_body = 0;
    if (options_.floating_base) {
      for (const Joint& joint : doc_.joints)
        if (joint.name == kRootJointName && joint.kind != Kind::kFixed)
          rep_.fail(joint.line, "joint " + quote_name(joint.name),
                    "name clashes with the free joint the loader adds under the root");
      if (root.name == "world")
        rep_.fail(root.line, "link 'world'",
                  "a root link named 'world' cannot get a floating base; set "
                  "UrdfOptions::floating_base = false to weld it to the world");
      guard(root.line, "link " + quote_name(root.name), [&] {
        root_body = model_.add_body(0, JointType::kFree, Transform(), Vector3<double>::Zero(),
                                    kRootJointName, root.name, root.inertia);
      });
    } else {
      // welded to the world: the root's own inertia does not move, so it is dropped
      guard(root.line, "link " + quote_name(root.name),
            [&] { model_.add_frame(root.name, 0, Transform()); });
    }
    add_collisions(root, root_body, Transform());
    visit(doc_.root, root_body, Transform());
    // R I R^T and the merges leave rounding-level asymmetry; the tensor is symmetric by definition
    for (cimpc::Inertia& inertia : model_.inertia)
      inertia.rotational = (0.5 * (inertia.rotational + inertia.rotational.transpose())).eval();
    return std::move(model_);
  }

 private:
  // rethrow model-builder errors (duplicate names, ...) as ParseError at the element
  template <typename F>
  void guard(int line, const std::string& where, F&& f) {
    try {
      f();
    } catch (const ParseError&) {
      throw;
    } catch (const Error& e) {
      rep_.fail(line, where, e.what());
    }
  }

  // contact geometry of a link whose frame sits at X_BL in body b
  void add_collisions(const Link& link, int body, const Transform& X_BL) {
    const std::size_t n = link.collisions.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Geometry& g = link.collisions[k];
      const std::string name = n == 1 ? link.name : link.name + "_" + std::to_string(k);
      const Transform X_BG = X_BL * g.X_LG;
      guard(g.line, "link " + quote_name(link.name) + " <collision>", [&] {
        if (g.is_sphere)
          model_.add_contact_sphere(name, body, X_BG.p, g.radius);
        else
          model_.add_contact_box(name, body, X_BG, g.half_extents);
      });
    }
  }

  // Link l is rigidly attached to body b at X_BL; attach its child joints in file order, depth
  // first. An explicit stack instead of recursion: a chain of 30 000 links overflowed the call
  // stack (docs/reliability.md); the order of bodies is the recursive pre-order all the same.
  struct Visit {
    int link, body;
    Transform X_BL;
    std::size_t next_joint = 0;
  };
  void visit(int root_link, int root_body, const Transform& X_root) {
    std::vector<Visit> stack{Visit{root_link, root_body, X_root}};
    while (!stack.empty()) {
      Visit& top = stack.back();
      const std::vector<int>& joints = doc_.links[top.link].child_joints;
      if (top.next_joint == joints.size()) {
        stack.pop_back();
        continue;
      }
      const Joint& joint = doc_.joints[joints[top.next_joint++]];
      const int body = top.body;
      const Transform X_BL = top.X_BL;  // copies: the push below may move the stack
      const Link& child = doc_.links[joint.child];
      const std::string where = "joint " + quote_name(joint.name);
      // joint frame (= child link frame at q = 0) in the body frame
      const Transform X_BJ = X_BL * joint.X_PJ;
      switch (joint.kind) {
        case Kind::kFixed: {
          // merge: mass, COM and inertia move to the body; the link stays as a frame
          guard(joint.line, where, [&] {
            if (body > 0) model_.merge_inertia(body, child.inertia, X_BJ);
            model_.add_frame(child.name, body, X_BJ);
          });
          add_collisions(child, body, X_BJ);
          stack.push_back(Visit{joint.child, body, X_BJ});
          break;
        }
        case Kind::kRevolute:
        case Kind::kContinuous:
        case Kind::kPrismatic: {
          const JointType type =
              joint.kind == Kind::kPrismatic ? JointType::kPrismatic : JointType::kRevolute;
          int b = 0;
          guard(joint.line, where, [&] {
            b = model_.add_body(body, type, X_BJ, joint.axis, joint.name, child.name, child.inertia,
                                joint.limits);
          });
          add_collisions(child, b, Transform());
          stack.push_back(Visit{joint.child, b, Transform()});
          break;
        }
        case Kind::kFloating: {
          if (body != 0)
            rep_.fail(joint.line, where,
                      "floating joint inside the tree; it is allowed only on a link welded to "
                      "the world (a child of the root with UrdfOptions::floating_base = false)");
          // the free-joint state is the pose in the world; keep it so
          if (!X_BJ.R.isIdentity(0.0) || !X_BJ.p.isZero(0.0))
            rep_.fail(joint.line, where, "floating joint with a non-identity origin");
          int b = 0;
          guard(joint.line, where, [&] {
            b = model_.add_body(0, JointType::kFree, Transform(), Vector3<double>::Zero(),
                                joint.name, child.name, child.inertia, joint.limits);
          });
          add_collisions(child, b, Transform());
          stack.push_back(Visit{joint.child, b, Transform()});
          break;
        }
        case Kind::kPlanar:
          rep_.fail(joint.line, where, "planar joints are not supported");
      }
    }
  }

  const Reporter& rep_;
  const Document& doc_;
  const io::UrdfOptions& options_;
  Model model_;
};

}  // namespace cimpc::io::internal::urdf

namespace cimpc::io {

inline Model load_urdf_string(const std::string& xml, const UrdfOptions& options,
                              const std::string& source_name) {
  const ::cimpc::io::internal::urdf::Reporter rep(source_name);
  const ::cimpc::io::internal::urdf::Document doc = ::cimpc::io::internal::urdf::parse_document(rep, xml);
  return ::cimpc::io::internal::urdf::Builder(rep, doc, options).build();
}

inline Model load_urdf(const std::string& path, const UrdfOptions& options) {
  std::string error;
  const std::optional<std::string> text = read_text_file(path, "URDF", error);
  if (!text) throw ParseError(error);
  return load_urdf_string(*text, options, path);
}

}  // namespace cimpc::io
