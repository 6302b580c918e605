#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "cimpc/contact/environment.hpp"
#include "cimpc/io/yaml.hpp"
#include "cimpc/spatial/quaternion.hpp"

/// Environment <-> YAML (part of the cimpc::io target). Schema (every list optional, all in the
/// world frame, SI units; see docs/trajopt.md):
///
///     half_spaces:                 # solid {x : normal^T x <= offset}
///       - {name: ground, normal: [0, 0, 1], offset: 0.0}
///     boxes:                       # rotation as rpy [rad] (R = Rz Ry Rx) or a 3x3 matrix
///       - {name: step, center: [1, 0, 0.05], half_extents: [0.2, 0.5, 0.05], rpy: [0, 0, 0]}
///       - {center: [2, 0, 0], half_extents: [1, 1, 1], rotation: [[1,0,0],[0,1,0],[0,0,1]]}
///     spheres:
///       - {name: rock, center: [0.5, 0.3, 0], radius: 0.1}
///
/// Normals must be unit vectors and rotations proper (Environment::validate); errors name the
/// file, line and item ("env.yaml:4: 'boxes[0].half_extents' has 2 entries, expected 3").

namespace cimpc::io {

/// Reads an environment mapping and validates it.
/// @throws cimpc::YamlError (a ConfigError) naming the file, line and key
inline Environment read_environment(const YamlNode& node) {
  const YamlMap map = node.as_map({"half_spaces", "boxes", "spheres"});
  Environment env;
  if (auto list = map.find("half_spaces")) {
    for (const YamlNode& item : list->as_list()) {
      const YamlMap m = item.as_map({"name", "normal", "offset"});
      HalfSpace s;
      s.name = m.get<std::string>("name", "");
      s.n = m.get<Eigen::Vector3d>("normal");
      s.h = m.get<double>("offset", 0.0);
      if (std::abs(s.n.norm() - 1.0) > Environment::kUnitTolerance) {
        m.fail("normal", "must be a unit vector (its norm is " + std::to_string(s.n.norm()) + ")");
      }
      env.half_spaces.push_back(s);
    }
  }
  if (auto list = map.find("boxes")) {
    for (const YamlNode& item : list->as_list()) {
      const YamlMap m = item.as_map({"name", "center", "half_extents", "rpy", "rotation"});
      Box b;
      b.name = m.get<std::string>("name", "");
      b.p_WO = m.get<Eigen::Vector3d>("center");
      b.half_extents = m.get<Eigen::Vector3d>("half_extents");
      if ((b.half_extents.array() <= 0.0).any()) m.fail("half_extents", "must all be > 0");
      if (m.has("rpy") && m.has("rotation")) {
        m.fail("rotation", "and 'rpy' both given; use one of them");
      }
      if (m.has("rpy")) {
        const Eigen::Vector3d rpy = m.get<Eigen::Vector3d>("rpy");
        b.R_WO = rotation_from_rpy(rpy[0], rpy[1], rpy[2]);
      } else if (auto rotation = m.find("rotation")) {
        b.R_WO = rotation->as_matrix(3, 3);
        const double error = (b.R_WO.transpose() * b.R_WO - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
        if (error > Environment::kUnitTolerance || b.R_WO.determinant() <= 0.0) {
          rotation->fail("is not a rotation matrix (orthonormal, determinant +1)");
        }
      }
      env.boxes.push_back(b);
    }
  }
  if (auto list = map.find("spheres")) {
    for (const YamlNode& item : list->as_list()) {
      const YamlMap m = item.as_map({"name", "center", "radius"});
      Sphere s;
      s.name = m.get<std::string>("name", "");
      s.p_WO = m.get<Eigen::Vector3d>("center");
      s.radius = m.get<double>("radius");
      if (s.radius <= 0.0) m.fail("radius", "must be > 0");
      env.spheres.push_back(s);
    }
  }
  try {
    env.validate();
  } catch (const ConfigError& e) {
    node.throw_error(e.what());
  }
  return env;
}

/// Reads an environment file (the whole document is the mapping above).
inline Environment load_environment_file(const std::string& path) {
  return read_environment(load_yaml_file(path));
}

/// Writes an environment in the schema above (boxes with a rotation matrix), with 17
/// significant digits so that read_environment(write) gives back the same doubles.
inline std::string environment_to_yaml(const Environment& env) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  const auto vector = [&](const Eigen::Vector3d& x) {
    out << YAML::Flow << YAML::BeginSeq << x[0] << x[1] << x[2] << YAML::EndSeq;
  };
  out << YAML::BeginMap;
  out << YAML::Key << "half_spaces" << YAML::Value << YAML::BeginSeq;
  for (const HalfSpace& s : env.half_spaces) {
    out << YAML::BeginMap;
    if (!s.name.empty()) out << YAML::Key << "name" << YAML::Value << s.name;
    out << YAML::Key << "normal" << YAML::Value;
    vector(s.n);
    out << YAML::Key << "offset" << YAML::Value << s.h << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "boxes" << YAML::Value << YAML::BeginSeq;
  for (const Box& b : env.boxes) {
    out << YAML::BeginMap;
    if (!b.name.empty()) out << YAML::Key << "name" << YAML::Value << b.name;
    out << YAML::Key << "center" << YAML::Value;
    vector(b.p_WO);
    out << YAML::Key << "half_extents" << YAML::Value;
    vector(b.half_extents);
    out << YAML::Key << "rotation" << YAML::Value << YAML::BeginSeq;
    for (int r = 0; r < 3; ++r) vector(b.R_WO.row(r).transpose());
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "spheres" << YAML::Value << YAML::BeginSeq;
  for (const Sphere& s : env.spheres) {
    out << YAML::BeginMap;
    if (!s.name.empty()) out << YAML::Key << "name" << YAML::Value << s.name;
    out << YAML::Key << "center" << YAML::Value;
    vector(s.p_WO);
    out << YAML::Key << "radius" << YAML::Value << s.radius << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace cimpc::io
