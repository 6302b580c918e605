#pragma once

#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "cimpc/contact/environment.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/types.hpp"

namespace cimpc {

/// Signed distance between one environment shape A and one robot sphere B (world centre c,
/// radius r), with its derivatives in c (docs/contact.md#conventions). Everything is in W.
///   phi     signed distance [m], < 0 when penetrating
///   n       unit normal from A to B, so phi grows when B moves along +n
///   p_WCa   witness point on A: closest point of A's surface (deepest when penetrating)
///   p_WCb   witness point on B: c - r n
///   p_WC    contact point, the midpoint (p_WCa + p_WCb) / 2
///   dphi_dc d phi / d c (3), equal to n wherever phi is differentiable
///   dn_dc   d n / d c (3x3), rows: components of n; columns: components of c
///   dp_WC_dc d p_WC / d c (3x3)
/// The environment is fixed, so these give the q-derivatives by dc/dq = J of the sphere centre.
template <typename Scalar>
struct SignedDistanceTpl {
  ShapeKind kind = ShapeKind::kHalfSpace;  ///< which list of the environment A is in
  int index = -1;                          ///< index of A in that list (-1: single-pair call)
  Scalar phi = Scalar(0);
  Vector3<Scalar> n = Vector3<Scalar>::UnitZ();
  Vector3<Scalar> p_WCa = Vector3<Scalar>::Zero();
  Vector3<Scalar> p_WCb = Vector3<Scalar>::Zero();
  Vector3<Scalar> p_WC = Vector3<Scalar>::Zero();
  Vector3<Scalar> dphi_dc = Vector3<Scalar>::Zero();
  Matrix3<Scalar> dn_dc = Matrix3<Scalar>::Zero();
  Matrix3<Scalar> dp_WC_dc = Matrix3<Scalar>::Zero();
};

using SignedDistance = SignedDistanceTpl<double>;

/// Robot sphere against the half-space {n^T x <= h}:
///   phi = n^T c - h - r,  n constant,  p_WCa = c - (n^T c - h) n,  p_WCb = c - r n.
/// @param c  sphere centre in W (3), finite
/// @param r  sphere radius [m], >= 0 (0 is a point contact)
/// @return out, fully written
/// @throws NumericalError if c or r is not finite; ConfigError if r < 0
template <typename Scalar>
const SignedDistanceTpl<Scalar>& calc_signed_distance(
    const HalfSpaceTpl<Scalar>& half_space, const std::type_identity_t<Vector3<Scalar>>& c,
    const std::type_identity_t<Scalar>& r, SignedDistanceTpl<Scalar>& out);

/// Robot sphere against an environment sphere (centre o, radius R):
///   phi = |c - o| - R - r,  n = (c - o)/|c - o|,  dn/dc = (I - n n^T)/|c - o|.
/// When c and o coincide (|c - o|^2 below the smallest normal number) the normal falls back to
/// +z of W and dn_dc to zero: deterministic and finite, though n is undefined there.
template <typename Scalar>
const SignedDistanceTpl<Scalar>& calc_signed_distance(
    const SphereTpl<Scalar>& sphere, const std::type_identity_t<Vector3<Scalar>>& c,
    const std::type_identity_t<Scalar>& r, SignedDistanceTpl<Scalar>& out);

/// Robot sphere against a box: the exact signed distance of the centre to the box, minus r.
/// With x = R_WO^T (c - p_WO) and half extents e:
///  - outside (some |x_i| > e_i): d = x - clamp(x, -e, e), phi = |d| - r, n = R_WO d/|d|,
///    p_WCa = p_WO + R_WO clamp(x, -e, e);
///  - inside or on the surface: the face with the smallest gap g_i = e_i - |x_i| (the closest
///    face, i.e. the direction of least penetration), phi = -g_i - r, n = sign(x_i) R_WO e_i,
///    p_WCa = the projection of c onto that face.
/// Ties go to the lowest axis index and sign(0) = +1, so a centre exactly on an edge, a corner
/// or the box centre still gets a deterministic unit normal. phi is continuous everywhere; its
/// gradient (= n) jumps inside on the medial surfaces where two gaps are equal, and n (hence
/// dn_dc) varies quickly near edges and corners outside. See docs/contact.md.
template <typename Scalar>
const SignedDistanceTpl<Scalar>& calc_signed_distance(
    const BoxTpl<Scalar>& box, const std::type_identity_t<Vector3<Scalar>>& c,
    const std::type_identity_t<Scalar>& r, SignedDistanceTpl<Scalar>& out);

/// All pairs of one robot sphere with the environment whose signed distance is <= phi_max
/// (the query cutoff, docs/contact.md#query-cutoff; pass +infinity for every pair). Clears
/// `out` and appends one entry per pair, in the order half-spaces, boxes, spheres, with kind
/// and index set. Boxes are first tested against their bounding sphere. With
/// out.capacity() >= env.num_shapes() (reserve once) the call does not allocate.
/// @return the number of pairs written
template <typename Scalar>
int calc_signed_distances(const EnvironmentTpl<Scalar>& env,
                          const std::type_identity_t<Vector3<Scalar>>& c,
                          const std::type_identity_t<Scalar>& r,
                          const std::type_identity_t<Scalar>& phi_max,
                          std::vector<SignedDistanceTpl<Scalar>>& out);

namespace internal {

template <typename Scalar>
void check_robot_sphere(const Vector3<Scalar>& c, const Scalar& r) {
  if (!c.allFinite() || !Eigen::Matrix<Scalar, 1, 1>::Constant(r).allFinite()) {
    std::ostringstream what;
    what << "signed distance: non-finite robot sphere (centre " << c.transpose() << ", radius " << r
         << ")";
    throw NumericalError(what.str());
  }
  if (r < Scalar(0)) {
    std::ostringstream what;
    what << "signed distance: robot sphere radius " << r << " is negative";
    throw ConfigError(what.str());
  }
}

// squared lengths at or below this give no usable direction: 1/|d| would overflow.
template <typename Scalar>
Scalar degenerate_squared_distance() {
  return Scalar(std::numeric_limits<Scalar>::min());
}

// the sphere side of every pair: p_WCb = c - r n and the midpoint contact point.
template <typename Scalar>
void finish_robot_sphere_side(const Vector3<Scalar>& c, const Scalar& r,
                              const Vector3<Scalar>& p_WCa, const Matrix3<Scalar>& dp_WCa_dc,
                              SignedDistanceTpl<Scalar>& out) {
  out.p_WCa = p_WCa;
  out.p_WCb = c - r * out.n;
  out.p_WC = Scalar(0.5) * (out.p_WCa + out.p_WCb);
  out.dp_WC_dc = Scalar(0.5) * (dp_WCa_dc + Matrix3<Scalar>::Identity() - r * out.dn_dc);
}

template <typename Scalar>
void half_space_distance(const HalfSpaceTpl<Scalar>& half_space, const Vector3<Scalar>& c,
                         const Scalar& r, SignedDistanceTpl<Scalar>& out) {
  const Vector3<Scalar>& n = half_space.n;
  // height of the centre above the plane; phi subtracts the radius (closed form)
  const Scalar height = n.dot(c) - half_space.h;
  out.kind = ShapeKind::kHalfSpace;
  out.phi = height - r;
  out.n = n;
  out.dphi_dc = n;
  out.dn_dc.setZero();
  const Matrix3<Scalar> dp_WCa_dc = Matrix3<Scalar>::Identity() - n * n.transpose();
  finish_robot_sphere_side<Scalar>(c, r, c - height * n, dp_WCa_dc, out);
}

template <typename Scalar>
void sphere_distance(const SphereTpl<Scalar>& sphere, const Vector3<Scalar>& c, const Scalar& r,
                     SignedDistanceTpl<Scalar>& out) {
  using std::sqrt;
  const Vector3<Scalar> d = c - sphere.p_WO;
  const Scalar dist2 = d.squaredNorm();
  out.kind = ShapeKind::kSphere;
  Scalar dist = Scalar(0);
  if (dist2 > degenerate_squared_distance<Scalar>()) {
    // n = d/|d|, dn/dc = (I - n n^T)/|d|
    dist = sqrt(dist2);
    out.n = d / dist;
    out.dn_dc = (Matrix3<Scalar>::Identity() - out.n * out.n.transpose()) / dist;
  } else {
    // coincident centres: any direction is a deepest one; take +z of W
    out.n = Vector3<Scalar>::UnitZ();
    out.dn_dc.setZero();
  }
  out.phi = dist - sphere.radius - r;
  out.dphi_dc = out.n;
  const Matrix3<Scalar> dp_WCa_dc = sphere.radius * out.dn_dc;
  finish_robot_sphere_side<Scalar>(c, r, sphere.p_WO + sphere.radius * out.n, dp_WCa_dc, out);
}

template <typename Scalar>
void box_distance(const BoxTpl<Scalar>& box, const Vector3<Scalar>& c, const Scalar& r,
                  SignedDistanceTpl<Scalar>& out) {
  using std::abs;
  using std::sqrt;
  const Vector3<Scalar>& e = box.half_extents;
  // centre in the box frame
  const Vector3<Scalar> x = box.R_WO.transpose() * (c - box.p_WO);

  // excess over the faces, d = x - clamp(x, -e, e), and which axes are clamped
  Vector3<Scalar> d = Vector3<Scalar>::Zero();
  Vector3<Scalar> clamped = Vector3<Scalar>::Zero();
  for (int i = 0; i < 3; ++i) {
    if (x(i) > e(i)) {
      d(i) = x(i) - e(i);
      clamped(i) = Scalar(1);
    } else if (x(i) < -e(i)) {
      d(i) = x(i) + e(i);
      clamped(i) = Scalar(1);
    }
  }
  const Scalar dist2 = d.squaredNorm();

  Vector3<Scalar> n_O;
  Scalar sd;
  Vector3<Scalar> p_OCa;
  Matrix3<Scalar> dn_dx;
  Matrix3<Scalar> dp_OCa_dx;
  if (dist2 > degenerate_squared_distance<Scalar>()) {
    // outside: distance to the closest point clamp(x); dn/dx = (I - n n^T) diag(clamped) / |d|
    const Scalar dist = sqrt(dist2);
    sd = dist;
    n_O = d / dist;
    p_OCa = x - d;
    dn_dx = (Matrix3<Scalar>::Identity() - n_O * n_O.transpose()) * clamped.asDiagonal() / dist;
    dp_OCa_dx = Matrix3<Scalar>::Identity();
    dp_OCa_dx -= Matrix3<Scalar>(clamped.asDiagonal());
  } else {
    // inside or on the surface: the face with the smallest gap, lowest axis on ties
    int axis = 0;
    Scalar gap = e(0) - abs(x(0));
    for (int i = 1; i < 3; ++i) {
      const Scalar gap_i = e(i) - abs(x(i));
      if (gap_i < gap) {
        gap = gap_i;
        axis = i;
      }
    }
    const Scalar sign = x(axis) < Scalar(0) ? Scalar(-1) : Scalar(1);
    sd = -gap;
    n_O = Vector3<Scalar>::Zero();
    n_O(axis) = sign;
    p_OCa = x;
    p_OCa(axis) = sign * e(axis);
    dn_dx.setZero();
    dp_OCa_dx.setIdentity();
    dp_OCa_dx(axis, axis) = Scalar(0);
  }

  // back to W: x = R^T (c - p) so d/dc = R (d/dx) R^T
  const Matrix3<Scalar>& R = box.R_WO;
  out.kind = ShapeKind::kBox;
  out.phi = sd - r;
  out.n = R * n_O;
  out.dphi_dc = out.n;
  out.dn_dc = R * dn_dx * R.transpose();
  const Matrix3<Scalar> dp_WCa_dc = R * dp_OCa_dx * R.transpose();
  finish_robot_sphere_side<Scalar>(c, r, box.p_WO + R * p_OCa, dp_WCa_dc, out);
}

}  // namespace internal

template <typename Scalar>
const SignedDistanceTpl<Scalar>& calc_signed_distance(
    const HalfSpaceTpl<Scalar>& half_space, const std::type_identity_t<Vector3<Scalar>>& c,
    const std::type_identity_t<Scalar>& r, SignedDistanceTpl<Scalar>& out) {
  internal::check_robot_sphere(c, r);
  internal::half_space_distance(half_space, c, r, out);
  out.index = -1;
  return out;
}

template <typename Scalar>
const SignedDistanceTpl<Scalar>& calc_signed_distance(
    const SphereTpl<Scalar>& sphere, const std::type_identity_t<Vector3<Scalar>>& c,
    const std::type_identity_t<Scalar>& r, SignedDistanceTpl<Scalar>& out) {
  internal::check_robot_sphere(c, r);
  internal::sphere_distance(sphere, c, r, out);
  out.index = -1;
  return out;
}

template <typename Scalar>
const SignedDistanceTpl<Scalar>& calc_signed_distance(
    const BoxTpl<Scalar>& box, const std::type_identity_t<Vector3<Scalar>>& c,
    const std::type_identity_t<Scalar>& r, SignedDistanceTpl<Scalar>& out) {
  internal::check_robot_sphere(c, r);
  internal::box_distance(box, c, r, out);
  out.index = -1;
  return out;
}

template <typename Scalar>
int calc_signed_distances(const EnvironmentTpl<Scalar>& env,
                          const std::type_identity_t<Vector3<Scalar>>& c,
                          const std::type_identity_t<Scalar>& r,
                          const std::type_identity_t<Scalar>& phi_max,
                          std::vector<SignedDistanceTpl<Scalar>>& out) {
  internal::check_robot_sphere(c, r);
  if (phi_max != phi_max) throw NumericalError("signed distance: phi_max is NaN");
  out.clear();
  SignedDistanceTpl<Scalar> pair;

  // half-spaces and spheres are cheap: compute, then apply the cutoff
  for (std::size_t i = 0; i < env.half_spaces.size(); ++i) {
    internal::half_space_distance(env.half_spaces[i], c, r, pair);
    if (!(pair.phi <= phi_max)) continue;
    pair.index = static_cast<int>(i);
    out.push_back(pair);
  }

  // boxes: the bounding sphere |c - p| - |e| - r bounds phi from below
  for (std::size_t i = 0; i < env.boxes.size(); ++i) {
    const BoxTpl<Scalar>& box = env.boxes[i];
    const Scalar lower_bound = (c - box.p_WO).norm() - box.half_extents.norm() - r;
    if (lower_bound > phi_max) continue;
    internal::box_distance(box, c, r, pair);
    if (!(pair.phi <= phi_max)) continue;
    pair.index = static_cast<int>(i);
    out.push_back(pair);
  }

  for (std::size_t i = 0; i < env.spheres.size(); ++i) {
    internal::sphere_distance(env.spheres[i], c, r, pair);
    if (!(pair.phi <= phi_max)) continue;
    pair.index = static_cast<int>(i);
    out.push_back(pair);
  }
  return static_cast<int>(out.size());
}

}  // namespace cimpc
