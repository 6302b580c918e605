#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cimpc/core/finite.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/types.hpp"

namespace cimpc {

// The environment the robot's contact spheres touch, as plain data (the A side of every
// contact pair, world-fixed): half-spaces, boxes and spheres, all in the world frame W (z up,
// SI units). See docs/contact.md for the conventions.

/// Solid half-space {x : n^T x <= h}. Its boundary is the plane n^T x = h and the unit
/// normal n points out of the solid, from the environment (A) toward the robot (B).
/// The ground at height z0 is n = (0, 0, 1), h = z0.
template <typename Scalar>
struct HalfSpaceTpl {
  Vector3<Scalar> n{Scalar(0), Scalar(0), Scalar(1)};  ///< outward unit normal, in W
  Scalar h = Scalar(0);                                ///< offset [m]: plane n^T x = h
  std::string name;                                    ///< optional, used in messages

  template <typename NewScalar>
  HalfSpaceTpl<NewScalar> cast() const {
    HalfSpaceTpl<NewScalar> out;
    out.n = n.template cast<NewScalar>();
    out.h = NewScalar(h);
    out.name = name;
    return out;
  }
};

/// Solid box {p_WO + R_WO y : |y_i| <= half_extents_i}: pose of its frame O in W and its
/// half side lengths along the axes of O.
template <typename Scalar>
struct BoxTpl {
  Matrix3<Scalar> R_WO = Matrix3<Scalar>::Identity();  ///< orientation, rotation matrix
  Vector3<Scalar> p_WO = Vector3<Scalar>::Zero();      ///< centre [m]
  Vector3<Scalar> half_extents = Vector3<Scalar>::Constant(Scalar(0.5));  ///< [m], > 0
  std::string name;

  template <typename NewScalar>
  BoxTpl<NewScalar> cast() const {
    BoxTpl<NewScalar> out;
    out.R_WO = R_WO.template cast<NewScalar>();
    out.p_WO = p_WO.template cast<NewScalar>();
    out.half_extents = half_extents.template cast<NewScalar>();
    out.name = name;
    return out;
  }
};

/// Solid ball {x : |x - p_WO| <= radius}.
template <typename Scalar>
struct SphereTpl {
  Vector3<Scalar> p_WO = Vector3<Scalar>::Zero();  ///< centre [m]
  Scalar radius = Scalar(1);                       ///< [m], > 0
  std::string name;

  template <typename NewScalar>
  SphereTpl<NewScalar> cast() const {
    SphereTpl<NewScalar> out;
    out.p_WO = p_WO.template cast<NewScalar>();
    out.radius = NewScalar(radius);
    out.name = name;
    return out;
  }
};

/// Kind of an environment shape; with an index into the matching vector it names one shape.
enum class ShapeKind { kHalfSpace, kBox, kSphere };

/// The whole environment: three lists of world-fixed solids. Call validate() after filling it
/// (the signed-distance queries assume a valid environment).
template <typename Scalar>
struct EnvironmentTpl {
  /// Tolerance on |n| - 1 and on |R^T R - I| (max entry). Loose enough for normals written
  /// with six digits in YAML, tight enough to keep distance errors below a micrometre per metre.
  static constexpr double kUnitTolerance = 1e-6;

  std::vector<HalfSpaceTpl<Scalar>> half_spaces;
  std::vector<BoxTpl<Scalar>> boxes;
  std::vector<SphereTpl<Scalar>> spheres;

  /// Flat ground: the single half-space z <= height.
  static EnvironmentTpl flat_ground(const Scalar& height = Scalar(0)) {
    EnvironmentTpl env;
    HalfSpaceTpl<Scalar> ground;
    ground.h = height;
    ground.name = "ground";
    env.half_spaces.push_back(ground);
    return env;
  }

  /// Total number of shapes (an upper bound on the pairs one robot sphere can make).
  int num_shapes() const {
    return static_cast<int>(half_spaces.size() + boxes.size() + spheres.size());
  }

  /// Throws cimpc::ConfigError naming the first bad item ("boxes[2] 'step'"): non-finite
  /// numbers, non-unit normals, non-rotation matrices, non-positive sizes.
  void validate() const;

  template <typename NewScalar>
  EnvironmentTpl<NewScalar> cast() const {
    EnvironmentTpl<NewScalar> out;
    for (const auto& s : half_spaces) out.half_spaces.push_back(s.template cast<NewScalar>());
    for (const auto& s : boxes) out.boxes.push_back(s.template cast<NewScalar>());
    for (const auto& s : spheres) out.spheres.push_back(s.template cast<NewScalar>());
    return out;
  }
};

using HalfSpace = HalfSpaceTpl<double>;
using Box = BoxTpl<double>;
using Sphere = SphereTpl<double>;
using Environment = EnvironmentTpl<double>;

namespace internal {

// "boxes[2] 'step'" or "boxes[2]" when unnamed.
inline std::string environment_item_label(const char* list, std::size_t index,
                                          const std::string& name) {
  std::ostringstream label;
  label << list << "[" << index << "]";
  if (!name.empty()) label << " '" << name << "'";
  return label.str();
}

[[noreturn]] inline void throw_environment_error(const std::string& label,
                                                 const std::string& what) {
  throw ConfigError("environment: " + label + " " + what);
}

}  // namespace internal

template <typename Scalar>
void EnvironmentTpl<Scalar>::validate() const {
  using std::abs;
  for (std::size_t i = 0; i < half_spaces.size(); ++i) {
    const auto& s = half_spaces[i];
    const std::string label = internal::environment_item_label("half_spaces", i, s.name);
    if (!cimpc::all_finite(s.n) || !cimpc::is_finite(s.h)) {
      internal::throw_environment_error(label, "has a non-finite normal or offset");
    }
    // a non-unit normal would scale every distance
    const Scalar norm = s.n.norm();
    if (!(abs(norm - Scalar(1)) <= Scalar(kUnitTolerance))) {
      std::ostringstream what;
      what << "has a normal of norm " << norm << ", expected a unit vector (normalize it)";
      internal::throw_environment_error(label, what.str());
    }
  }
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const auto& s = boxes[i];
    const std::string label = internal::environment_item_label("boxes", i, s.name);
    if (!cimpc::all_finite(s.R_WO) || !cimpc::all_finite(s.p_WO) ||
        !cimpc::all_finite(s.half_extents)) {
      internal::throw_environment_error(label, "has a non-finite pose or half extents");
    }
    // R_WO must be a proper rotation: orthonormal with determinant +1
    const Scalar orthogonality_error =
        (s.R_WO.transpose() * s.R_WO - Matrix3<Scalar>::Identity()).cwiseAbs().maxCoeff();
    if (!(orthogonality_error <= Scalar(kUnitTolerance)) || !(s.R_WO.determinant() > Scalar(0))) {
      std::ostringstream what;
      what << "has an R_WO that is not a rotation (max |R^T R - I| = " << orthogonality_error
           << ", det = " << s.R_WO.determinant() << ")";
      internal::throw_environment_error(label, what.str());
    }
    if (!(s.half_extents.minCoeff() > Scalar(0))) {
      std::ostringstream what;
      what << "has half extents (" << s.half_extents.transpose() << "), all must be > 0";
      internal::throw_environment_error(label, what.str());
    }
  }
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const auto& s = spheres[i];
    const std::string label = internal::environment_item_label("spheres", i, s.name);
    if (!cimpc::all_finite(s.p_WO) || !cimpc::is_finite(s.radius)) {
      internal::throw_environment_error(label, "has a non-finite centre or radius");
    }
    if (!(s.radius > Scalar(0))) {
      std::ostringstream what;
      what << "has radius " << s.radius << ", must be > 0";
      internal::throw_environment_error(label, what.str());
    }
  }
}

}  // namespace cimpc
