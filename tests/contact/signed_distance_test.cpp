#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>

#include <catch2/catch.hpp>

#include "cimpc/contact/signed_distance.hpp"
#include "test_utils/random.hpp"

namespace {

using cimpc::test::random_rotation;
using cimpc::test::random_unit;

using cimpc::SignedDistance;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;

cimpc::Box random_box(std::mt19937& rng) {
  std::uniform_real_distribution<double> size(0.05, 0.4);
  std::uniform_real_distribution<double> position(-1.0, 1.0);
  cimpc::Box box;
  box.R_WO = random_rotation(rng);
  box.p_WO = Vector3d(position(rng), position(rng), position(rng));
  box.half_extents = Vector3d(size(rng), size(rng), size(rng));
  return box;
}

// Derivatives of phi, n and p_WC in c by central differences of calc_signed_distance.
struct CenterDerivatives {
  Vector3d dphi_dc;
  Matrix3d dn_dc;
  Matrix3d dp_WC_dc;
};

template <typename Shape>
CenterDerivatives central_differences(const Shape& shape, const Vector3d& c, double r, double h) {
  CenterDerivatives fd;
  SignedDistance plus, minus;
  for (int j = 0; j < 3; ++j) {
    Vector3d c_plus = c, c_minus = c;
    c_plus(j) += h;
    c_minus(j) -= h;
    cimpc::calc_signed_distance(shape, c_plus, r, plus);
    cimpc::calc_signed_distance(shape, c_minus, r, minus);
    fd.dphi_dc(j) = (plus.phi - minus.phi) / (2 * h);
    fd.dn_dc.col(j) = (plus.n - minus.n) / (2 * h);
    fd.dp_WC_dc.col(j) = (plus.p_WC - minus.p_WC) / (2 * h);
  }
  return fd;
}

Eigen::VectorXd gradient_of(const AD& x) {
  return x.derivatives().size() == 0 ? Eigen::VectorXd::Zero(3) : Eigen::VectorXd(x.derivatives());
}

// A shape as autodiff constants with explicit zero derivatives (see autodiff_constants in
// compliant_contact_test.cpp: AutoDiffScalar cannot mix empty and sized derivative vectors).
template <typename Derived>
void zero_derivatives(Eigen::MatrixBase<Derived>& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i).derivatives() = Eigen::VectorXd::Zero(3);
}

cimpc::HalfSpaceTpl<AD> autodiff_constants(const cimpc::HalfSpace& shape) {
  cimpc::HalfSpaceTpl<AD> out = shape.cast<AD>();
  zero_derivatives(out.n);
  out.h.derivatives() = Eigen::VectorXd::Zero(3);
  return out;
}

cimpc::BoxTpl<AD> autodiff_constants(const cimpc::Box& shape) {
  cimpc::BoxTpl<AD> out = shape.cast<AD>();
  zero_derivatives(out.R_WO);
  zero_derivatives(out.p_WO);
  zero_derivatives(out.half_extents);
  return out;
}

cimpc::SphereTpl<AD> autodiff_constants(const cimpc::Sphere& shape) {
  cimpc::SphereTpl<AD> out = shape.cast<AD>();
  zero_derivatives(out.p_WO);
  out.radius.derivatives() = Eigen::VectorXd::Zero(3);
  return out;
}

// The same derivatives from the autodiff scalar, seeding the three components of c.
template <typename Shape>
CenterDerivatives autodiff_derivatives(const Shape& shape, const Vector3d& c, double r) {
  cimpc::Vector3<AD> c_ad;
  for (int i = 0; i < 3; ++i) c_ad(i) = AD(c(i), 3, i);
  cimpc::SignedDistanceTpl<AD> out;
  cimpc::calc_signed_distance(autodiff_constants(shape), c_ad, AD(r, Eigen::VectorXd::Zero(3)),
                              out);
  CenterDerivatives ad;
  ad.dphi_dc = gradient_of(out.phi);
  for (int i = 0; i < 3; ++i) {
    ad.dn_dc.row(i) = gradient_of(out.n(i)).transpose();
    ad.dp_WC_dc.row(i) = gradient_of(out.p_WC(i)).transpose();
  }
  return ad;
}

// Checks an analytic result against finite differences and autodiff at (c, r).
template <typename Shape>
void check_derivatives(const Shape& shape, const Vector3d& c, double r, double fd_tolerance) {
  SignedDistance out;
  cimpc::calc_signed_distance(shape, c, r, out);
  const CenterDerivatives fd = central_differences(shape, c, r, 1e-6);
  const CenterDerivatives ad = autodiff_derivatives(shape, c, r);
  INFO("c " << c.transpose() << " r " << r << " phi " << out.phi);
  // d phi / d c is the normal wherever phi is differentiable
  CHECK((out.dphi_dc - out.n).norm() == 0.0);
  CHECK((fd.dphi_dc - out.n).norm() < fd_tolerance);
  CHECK((fd.dn_dc - out.dn_dc).norm() < fd_tolerance * std::max(1.0, out.dn_dc.norm()));
  CHECK((fd.dp_WC_dc - out.dp_WC_dc).norm() < fd_tolerance * std::max(1.0, out.dp_WC_dc.norm()));
  CHECK((ad.dphi_dc - out.dphi_dc).norm() < 1e-12);
  CHECK((ad.dn_dc - out.dn_dc).norm() < 1e-12 * std::max(1.0, out.dn_dc.norm()));
  CHECK((ad.dp_WC_dc - out.dp_WC_dc).norm() < 1e-12 * std::max(1.0, out.dp_WC_dc.norm()));
}

// Common properties of every pair: unit normal, witness on B, midpoint contact point.
void check_pair(const SignedDistance& out, const Vector3d& c, double r) {
  CHECK(out.n.norm() == Approx(1.0).epsilon(1e-14));
  CHECK((out.p_WCb - (c - r * out.n)).norm() < 1e-14);
  CHECK((out.p_WC - 0.5 * (out.p_WCa + out.p_WCb)).norm() < 1e-14);
  // the witness points are phi apart along n
  CHECK((out.p_WCb - out.p_WCa).dot(out.n) == Approx(out.phi).margin(1e-12));
  CHECK(out.dn_dc.allFinite());
  CHECK(out.dp_WC_dc.allFinite());
}

// Unsigned distance from p to a grid of points on the box surface, and the grid's worst
// covering radius (half the diagonal of a grid cell).
struct GridResult {
  double distance;
  double resolution;
};

GridResult grid_distance(const cimpc::Box& box, const Vector3d& p, int m) {
  const Vector3d& e = box.half_extents;
  const Vector3d x = box.R_WO.transpose() * (p - box.p_WO);  // grid in O, distance is rigid
  double best2 = std::numeric_limits<double>::infinity();
  double worst_cell = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3;
    const int v = (axis + 2) % 3;
    const double hu = 2 * e(u) / (m - 1);
    const double hv = 2 * e(v) / (m - 1);
    worst_cell = std::max(worst_cell, 0.5 * std::hypot(hu, hv));
    for (double side : {-1.0, 1.0}) {
      const double dw = x(axis) - side * e(axis);
      for (int i = 0; i < m; ++i) {
        const double du = x(u) - (-e(u) + i * hu);
        for (int j = 0; j < m; ++j) {
          const double dv = x(v) - (-e(v) + j * hv);
          best2 = std::min(best2, dw * dw + du * du + dv * dv);
        }
      }
    }
  }
  return {std::sqrt(best2), worst_cell};
}

// Margin of x (box frame) from the places where the box distance is not differentiable:
// the medial surfaces inside and the planes |x_i| = e_i outside.
double branch_margin(const cimpc::Box& box, const Vector3d& c) {
  const Vector3d x = box.R_WO.transpose() * (c - box.p_WO);
  const Vector3d gaps = box.half_extents - x.cwiseAbs();
  if (gaps.minCoeff() >= 0) {
    Vector3d sorted = gaps;
    std::sort(sorted.data(), sorted.data() + 3);
    return std::min({sorted(1) - sorted(0), gaps.minCoeff(), x.cwiseAbs().minCoeff()});
  }
  double margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) margin = std::min(margin, std::abs(gaps(i)));
  return margin;
}

}  // namespace

TEST_CASE("signed distance: half-space closed form and derivatives", "[signed_distance]") {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    cimpc::HalfSpace plane;
    plane.n = random_unit(rng);
    plane.h = uniform(rng);
    const Vector3d c(uniform(rng), uniform(rng), uniform(rng));
    const double r = 0.05 * (1 + uniform(rng));
    SignedDistance out;
    cimpc::calc_signed_distance(plane, c, r, out);
    CHECK(out.kind == cimpc::ShapeKind::kHalfSpace);
    CHECK(out.phi == Approx(plane.n.dot(c) - plane.h - r).margin(1e-15));
    CHECK(out.n == plane.n);
    CHECK(plane.n.dot(out.p_WCa) == Approx(plane.h).margin(1e-14));
    CHECK(((out.p_WCa - c).cross(plane.n)).norm() < 1e-14);
    check_pair(out, c, r);
    check_derivatives(plane, c, r, 1e-8);
  }
  // a sphere resting on the ground
  SignedDistance out;
  cimpc::calc_signed_distance(cimpc::HalfSpace(), Vector3d(0.3, -0.2, 0.039), 0.039, out);
  CHECK(out.phi == Approx(0.0).margin(1e-16));
  CHECK(out.p_WC.isApprox(Vector3d(0.3, -0.2, 0.0)));
}

TEST_CASE("signed distance: sphere closed form, derivatives and coincident centres",
          "[signed_distance]") {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    cimpc::Sphere ball;
    ball.p_WO = Vector3d(uniform(rng), uniform(rng), uniform(rng));
    ball.radius = 0.3 * (1.1 + uniform(rng));
    const Vector3d c = ball.p_WO + (0.05 + std::abs(uniform(rng))) * random_unit(rng);
    const double r = 0.05 * (1 + uniform(rng));
    SignedDistance out;
    cimpc::calc_signed_distance(ball, c, r, out);
    CHECK(out.kind == cimpc::ShapeKind::kSphere);
    CHECK(out.phi == Approx((c - ball.p_WO).norm() - ball.radius - r).margin(1e-15));
    CHECK((out.n - (c - ball.p_WO).normalized()).norm() < 1e-15);
    CHECK((out.p_WCa - ball.p_WO).norm() == Approx(ball.radius).epsilon(1e-14));
    check_pair(out, c, r);
    check_derivatives(ball, c, r, 1e-6);
  }
  // coincident centres: +z fallback, finite, no NaN
  cimpc::Sphere ball;
  ball.p_WO = Vector3d(0.1, 0.2, 0.3);
  ball.radius = 0.5;
  SignedDistance out;
  cimpc::calc_signed_distance(ball, ball.p_WO, 0.1, out);
  CHECK(out.n == Vector3d::UnitZ());
  CHECK(out.phi == Approx(-0.6));
  CHECK(out.dn_dc.isZero());
  check_pair(out, ball.p_WO, 0.1);
  // at the origin: 1e-150 apart is still a direction; 1e-170 apart (squared: subnormal)
  // counts as coincident
  ball.p_WO.setZero();
  cimpc::calc_signed_distance(ball, Vector3d(1e-150, 0, 0), 0.1, out);
  CHECK(out.n == Vector3d::UnitX());
  CHECK(out.dn_dc.allFinite());
  cimpc::calc_signed_distance(ball, Vector3d(1e-170, 0, 0), 0.1, out);
  CHECK(out.n == Vector3d::UnitZ());
  CHECK(out.dn_dc.allFinite());
}

TEST_CASE("signed distance: box against brute-force sampling of its surface", "[signed_distance]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  int inside_count = 0;
  for (int k = 0; k < 300; ++k) {
    const cimpc::Box box = random_box(rng);
    // half the points inside, half in a shell around the box
    const bool inside = k % 2 == 0;
    Vector3d x;
    do {
      const double spread = inside ? 1.0 : 2.5;
      x = spread *
          box.half_extents.cwiseProduct(Vector3d(uniform(rng), uniform(rng), uniform(rng)));
    } while (inside != (x.cwiseAbs().array() <= box.half_extents.array()).all());
    const Vector3d c = box.p_WO + box.R_WO * x;
    const double r = 0.02;
    SignedDistance out;
    cimpc::calc_signed_distance(box, c, r, out);
    const GridResult grid = grid_distance(box, c, 81);
    const double signed_grid = inside ? -grid.distance : grid.distance;
    INFO("x " << x.transpose() << " e " << box.half_extents.transpose());
    // the grid lies on the surface, so it is never closer than the exact distance
    CHECK(grid.distance >= std::abs(out.phi + r) - 1e-12);
    CHECK(grid.distance <= std::abs(out.phi + r) + grid.resolution);
    CHECK(std::abs(signed_grid - (out.phi + r)) <= grid.resolution);
    CHECK((out.phi + r < 0) == inside);
    CHECK(out.kind == cimpc::ShapeKind::kBox);
    // the witness on A lies on the surface and is the exact closest point
    const Vector3d y = box.R_WO.transpose() * (out.p_WCa - box.p_WO);
    CHECK((y.cwiseAbs() - box.half_extents).maxCoeff() == Approx(0.0).margin(1e-12));
    CHECK((c - out.p_WCa).norm() == Approx(std::abs(out.phi + r)).margin(1e-12));
    check_pair(out, c, r);
    inside_count += inside;
  }
  CHECK(inside_count == 150);
}

TEST_CASE("signed distance: box derivatives away from the medial axis and edges",
          "[signed_distance]") {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  int checked = 0;
  for (int k = 0; k < 600 && checked < 300; ++k) {
    const cimpc::Box box = random_box(rng);
    const Vector3d x =
        2.0 * box.half_extents.cwiseProduct(Vector3d(uniform(rng), uniform(rng), uniform(rng)));
    const Vector3d c = box.p_WO + box.R_WO * x;
    if (branch_margin(box, c) < 1e-3) continue;
    check_derivatives(box, c, 0.03, 1e-5);
    ++checked;
  }
  CHECK(checked == 300);
}

TEST_CASE("signed distance: box faces, edges, corners and the centre give unit normals",
          "[signed_distance]") {
  cimpc::Box box;
  box.half_extents = Vector3d(1.0, 2.0, 3.0);
  const double r = 0.1;
  SignedDistance out;
  const auto query = [&](const Vector3d& c) -> const SignedDistance& {
    cimpc::calc_signed_distance(box, c, r, out);
    check_pair(out, c, r);
    return out;
  };
  // the centre: smallest half extent wins
  CHECK(query(Vector3d::Zero()).n == Vector3d::UnitX());
  CHECK(out.phi == Approx(-1.1));
  // on a face, inside and outside: phi is continuous and the normal is the face's
  CHECK(query(Vector3d(0.2, 0.3, 3.0)).n == Vector3d::UnitZ());
  CHECK(out.phi == Approx(-r));
  CHECK(query(Vector3d(0.2, 0.3, 3.0 + 1e-12)).n == Vector3d::UnitZ());
  CHECK(out.phi == Approx(-r + 1e-12).margin(1e-15));
  CHECK(query(Vector3d(0.2, 0.3, 3.0 - 1e-12)).n == Vector3d::UnitZ());
  CHECK(out.phi == Approx(-r - 1e-12).margin(1e-15));
  CHECK(query(Vector3d(0.2, -2.0, 0.1)).n == -Vector3d::UnitY());
  // on an edge and a corner: lowest axis on ties
  CHECK(query(Vector3d(-1.0, 2.0, 0.0)).n == -Vector3d::UnitX());
  CHECK(out.phi == Approx(-r));
  CHECK(query(Vector3d(1.0, -2.0, 3.0)).n == Vector3d::UnitX());
  CHECK(out.phi == Approx(-r));
  // outside an edge and a corner: the normal points from the edge / corner
  CHECK(query(Vector3d(2.0, 3.0, 0.5)).n.isApprox(Vector3d(1, 1, 0).normalized()));
  CHECK(out.phi == Approx(std::sqrt(2.0) - r));
  CHECK(query(Vector3d(-2.0, -3.0, 4.0)).n.isApprox(Vector3d(-1, -1, 1).normalized()));
  CHECK(out.phi == Approx(std::sqrt(3.0) - r));
  CHECK(out.p_WCa.isApprox(Vector3d(-1.0, -2.0, 3.0)));
  // a centre 1e-200 outside a face is treated as on it: finite, no overflow in 1/|d|
  CHECK(query(Vector3d(1.0 + 1e-200, 0.0, 0.0)).n == Vector3d::UnitX());
  CHECK(out.dn_dc.allFinite());
  // a medial plane x = 0 inside a cube: the tie is broken by sign(0) = +1, deterministic
  box.half_extents = Vector3d(1.0, 1.0, 1.0);
  CHECK(query(Vector3d(0.0, 0.0, 0.0)).n == Vector3d::UnitX());
  CHECK(query(Vector3d(0.0, 0.5, 0.5)).n == Vector3d::UnitY());
}

TEST_CASE("signed distance: rotated box agrees with the axis-aligned one", "[signed_distance]") {
  std::mt19937 rng(6);
  cimpc::Box aligned;
  aligned.half_extents = Vector3d(0.3, 0.2, 0.1);
  cimpc::Box rotated = aligned;
  rotated.R_WO = random_rotation(rng);
  rotated.p_WO = Vector3d(0.5, -0.4, 0.3);
  std::uniform_real_distribution<double> uniform(-0.6, 0.6);
  for (int k = 0; k < 100; ++k) {
    const Vector3d x(uniform(rng), uniform(rng), uniform(rng));
    SignedDistance a, b;
    cimpc::calc_signed_distance(aligned, x, 0.01, a);
    cimpc::calc_signed_distance(rotated, Vector3d(rotated.p_WO + rotated.R_WO * x), 0.01, b);
    CHECK(b.phi == Approx(a.phi).margin(1e-14));
    CHECK((b.n - rotated.R_WO * a.n).norm() < 1e-14);
  }
}

TEST_CASE("signed distance: environment query applies the cutoff", "[signed_distance]") {
  cimpc::Environment env = cimpc::Environment::flat_ground();
  cimpc::Box wall;
  wall.p_WO = Vector3d(1.0, 0.0, 0.5);
  wall.half_extents = Vector3d(0.05, 1.0, 0.5);
  env.boxes.push_back(wall);
  cimpc::Box far_box;
  far_box.p_WO = Vector3d(10.0, 0.0, 0.0);
  far_box.half_extents = Vector3d(0.1, 0.1, 0.1);
  env.boxes.push_back(far_box);
  cimpc::Sphere ball;
  ball.p_WO = Vector3d(0.0, 0.5, 0.1);
  ball.radius = 0.1;
  env.spheres.push_back(ball);
  env.validate();

  const Vector3d c(0.8, 0.1, 0.05);
  const double r = 0.03;
  std::vector<SignedDistance> pairs;
  pairs.reserve(env.num_shapes());
  // every pair without a cutoff, in the documented order
  REQUIRE(cimpc::calc_signed_distances(env, c, r, std::numeric_limits<double>::infinity(), pairs) ==
          4);
  CHECK(pairs[0].kind == cimpc::ShapeKind::kHalfSpace);
  CHECK(pairs[0].index == 0);
  CHECK(pairs[1].kind == cimpc::ShapeKind::kBox);
  CHECK(pairs[1].index == 0);
  CHECK(pairs[2].index == 1);
  CHECK(pairs[3].kind == cimpc::ShapeKind::kSphere);
  SignedDistance single;
  CHECK(pairs[0].phi == cimpc::calc_signed_distance(env.half_spaces[0], c, r, single).phi);
  CHECK(pairs[1].phi == cimpc::calc_signed_distance(wall, c, r, single).phi);
  CHECK(pairs[2].phi == cimpc::calc_signed_distance(far_box, c, r, single).phi);
  CHECK(pairs[3].phi == cimpc::calc_signed_distance(ball, c, r, single).phi);
  // phi: ground 0.02, wall 0.12, far box ~9.1, ball ~0.89; a 0.21 m cutoff keeps two
  REQUIRE(cimpc::calc_signed_distances(env, c, r, 0.21, pairs) == 2);
  CHECK(pairs[0].kind == cimpc::ShapeKind::kHalfSpace);
  CHECK(pairs[1].kind == cimpc::ShapeKind::kBox);
  CHECK(pairs[1].index == 0);
  CHECK(pairs[1].phi == Approx(0.95 - 0.8 - r));
  CHECK(pairs[1].n.isApprox(-Vector3d::UnitX()));
  REQUIRE(cimpc::calc_signed_distances(env, c, r, 0.0, pairs) == 0);

#ifdef EIGEN_RUNTIME_NO_MALLOC
  const std::size_t capacity = pairs.capacity();
  Eigen::internal::set_is_malloc_allowed(false);
  cimpc::calc_signed_distances(env, c, r, std::numeric_limits<double>::infinity(), pairs);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(pairs.capacity() == capacity);
#endif
}

TEST_CASE("signed distance: bad robot spheres throw named errors", "[signed_distance]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const cimpc::Environment env = cimpc::Environment::flat_ground();
  SignedDistance out;
  std::vector<SignedDistance> pairs;
  CHECK_THROWS_AS(cimpc::calc_signed_distance(cimpc::HalfSpace(), Vector3d(0, nan, 0), 0.1, out),
                  cimpc::NumericalError);
  CHECK_THROWS_AS(cimpc::calc_signed_distance(cimpc::Box(), Vector3d::Zero(), nan, out),
                  cimpc::NumericalError);
  CHECK_THROWS_AS(cimpc::calc_signed_distance(cimpc::Sphere(), Vector3d::Zero(), -0.1, out),
                  cimpc::ConfigError);
  CHECK_THROWS_AS(cimpc::calc_signed_distances(env, Vector3d::Zero(), 0.1, nan, pairs),
                  cimpc::NumericalError);
  CHECK_THROWS_AS(
      cimpc::calc_signed_distances(env, Vector3d(std::numeric_limits<double>::infinity(), 0, 0),
                                   0.1, 1.0, pairs),
      cimpc::NumericalError);
  // a point contact (r = 0) is allowed
  CHECK_NOTHROW(cimpc::calc_signed_distance(cimpc::Box(), Vector3d(0, 0, 2), 0.0, out));
  CHECK(out.phi == Approx(1.5));
}

TEST_CASE("signed distance: float matches double", "[signed_distance]") {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const cimpc::Box box = random_box(rng);
    const Vector3d c = box.p_WO + Vector3d(uniform(rng), uniform(rng), uniform(rng));
    SignedDistance out;
    cimpc::SignedDistanceTpl<float> out_f;
    cimpc::calc_signed_distance(box, c, 0.05, out);
    cimpc::calc_signed_distance(box.cast<float>(), Eigen::Vector3f(c.cast<float>()), 0.05f, out_f);
    CHECK(static_cast<double>(out_f.phi) == Approx(out.phi).margin(1e-5));
    if (branch_margin(box, c) > 1e-3) {
      CHECK((out_f.n.cast<double>() - out.n).norm() < 1e-4);
    }
  }
}
