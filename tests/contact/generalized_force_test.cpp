// The generalized contact force tau_c = -sum J_c^T f (contact/generalized_force.hpp) and its
// exact q- and v-partials against central differences and Eigen's AutoDiffScalar, for spheres
// on random trees and Achilles near / in contact with a half-space, a box (face, edge, corner,
// inside) and a sphere, at random velocities and at v = 0 (v_rel = 0, zero slip).

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>

#include "cimpc/cimpc.hpp"
#include "cimpc/contact/generalized_force.hpp"
#include "cimpc/io/urdf.hpp"
#include "test_utils/autodiff.hpp"
#include "test_utils/models.hpp"
#include "test_utils/random.hpp"

using namespace cimpc;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;

namespace {

using cimpc::test::random_rotation;
using cimpc::test::random_unit;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRadius = 0.03;

ContactParameters test_contact() {
  ContactParameters p;
  p.stiffness = 2000;
  p.smoothing = 0.01;
  p.dissipation_velocity = 0.1;
  p.friction_coefficient = 0.5;
  p.stiction_velocity = 0.1;
  return p;
}

// One shape placed so that the sphere centre c sees the region `region` at signed distance phi.
enum class Region { kHalfSpace, kSphere, kBoxFace, kBoxEdge, kBoxCorner, kBoxInside };

const char* name_of(Region r) {
  switch (r) {
    case Region::kHalfSpace: return "half-space";
    case Region::kSphere: return "sphere";
    case Region::kBoxFace: return "box face";
    case Region::kBoxEdge: return "box edge";
    case Region::kBoxCorner: return "box corner";
    case Region::kBoxInside: return "box inside";
  }
  return "?";
}

Environment place_shape(Region region, const Vector3d& c, double phi, std::mt19937& rng) {
  Environment env;
  const Vector3d u = random_unit(rng);
  const double d = kRadius + phi;  // centre distance to the surface (> 0 outside)
  if (region == Region::kHalfSpace) {
    env.half_spaces.push_back(HalfSpace{u, u.dot(c) - d, "plane"});
    return env;
  }
  if (region == Region::kSphere) {
    const double R = 0.3;
    env.spheres.push_back(Sphere{c - (R + d) * u, R, "ball"});
    return env;
  }
  const Vector3d e(0.3, 0.2, 0.25);
  Vector3d x;  // centre in the box frame
  switch (region) {
    case Region::kBoxFace: x << e.x() + d, 0.3 * e.y(), -0.2 * e.z(); break;
    case Region::kBoxEdge: x << e.x() + d * 0.6, e.y() + d * 0.8, 0.1 * e.z(); break;
    case Region::kBoxCorner: x = e + d * Vector3d(1, 2, 2) / 3.0; break;
    default: x << e.x() - 0.01, 0.2 * e.y(), 0.1 * e.z(); break;  // inside, closest face +x
  }
  const Eigen::Matrix3d R = random_rotation(rng);
  Box box;
  box.R_WO = R;
  box.p_WO = c - R * x;
  box.half_extents = e;
  box.name = "box";
  env.boxes.push_back(box);
  return env;
}

// tau_c(q, v) with forward kinematics at q (double)
VectorXd contact_tau(const Model& model, const Environment& env, const VectorXd& q,
                     const VectorXd& v) {
  Data data(model);
  forward_kinematics(model, data, q);
  ContactGeneralizedForceWorkspace ws(model, env.num_shapes());
  VectorXd tau = VectorXd::Zero(model.nv);
  add_contact_generalized_forces(model, data, env, test_contact(), kInf, v, tau, ws);
  return tau;
}

using test::ad_environment;

ContactParametersTpl<AD> ad_parameters(int nd) { return test::ad_parameters(test_contact(), nd); }

struct Errors {
  double fd_q = 0, fd_v = 0, ad_q = 0, ad_v = 0, ad_tau = 0;
};

Errors compare(const Model& model, const Environment& env, const VectorXd& q, const VectorXd& v) {
  const int nv = model.nv;
  Data data(model);
  forward_kinematics(model, data, q);
  ContactGeneralizedForceWorkspace ws(model, env.num_shapes());
  VectorXd tau = VectorXd::Zero(nv);
  MatrixXd Dq = MatrixXd::Zero(nv, nv), Dv = MatrixXd::Zero(nv, nv);
  const bool any =
      add_contact_generalized_forces(model, data, env, test_contact(), kInf, v, tau, ws, &Dq, &Dv);
  REQUIRE(any);
  // the values path gives the same tau
  CHECK((tau - contact_tau(model, env, q, v)).norm() == 0.0);

  Errors err;
  const MatrixXd Dq_fd = test::tangent_finite_difference(
      model, q, [&](const VectorXd& qq) { return contact_tau(model, env, qq, v); });
  const MatrixXd Dv_fd = test::vector_finite_difference(
      v, [&](const VectorXd& vv) { return contact_tau(model, env, q, vv); });
  err.fd_q = test::relative_error(Dq, Dq_fd);
  err.fd_v = test::relative_error(Dv, Dv_fd);

  // AutoDiffScalar: tau_c(q ⊕ dq, v + dv) with 2 nv directions at zero
  const ModelTpl<AD> model_ad = test::ad_model(model, 2 * nv);
  const EnvironmentTpl<AD> env_ad = ad_environment(env, 2 * nv);
  DataTpl<AD> data_ad(model_ad);
  VectorX<AD> dq(nv), v_ad(nv);
  for (int k = 0; k < nv; ++k) {
    dq[k] = AD(0.0, 2 * nv, k);
    v_ad[k] = AD(v[k], 2 * nv, nv + k);
  }
  const VectorX<AD> q_ad = integrate(model_ad, VectorX<AD>(q.cast<AD>()), dq);
  forward_kinematics(model_ad, data_ad, q_ad);
  ContactGeneralizedForceWorkspaceTpl<AD> ws_ad(model_ad, env_ad.num_shapes());
  VectorX<AD> tau_ad = VectorX<AD>::Zero(nv);
  for (int k = 0; k < nv; ++k) tau_ad[k] = AD(0.0, VectorXd::Zero(2 * nv));
  add_contact_generalized_forces(model_ad, data_ad, env_ad, ad_parameters(2 * nv), AD(kInf),
                                 v_ad, tau_ad, ws_ad);
  MatrixXd jac(nv, 2 * nv);
  VectorXd tau_val(nv);
  for (int r = 0; r < nv; ++r) {
    jac.row(r) = tau_ad[r].derivatives().transpose();
    tau_val[r] = tau_ad[r].value();
  }
  err.ad_q = test::relative_error(Dq, jac.leftCols(nv));
  err.ad_v = test::relative_error(Dv, jac.rightCols(nv));
  err.ad_tau = test::relative_error(tau, tau_val);
  return err;
}

// a copy of `model` with one contact sphere on `body` at p_BC
Model with_sphere(Model model, int body, const Vector3d& p_BC) {
  model.contact_spheres.clear();
  model.add_contact_sphere("probe", body, p_BC, kRadius);
  return model;
}

void check_model(const Model& base, std::mt19937& rng, int trials, Errors& worst) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> pick_body(1, base.nbodies - 1);
  const Region regions[] = {Region::kHalfSpace, Region::kSphere,    Region::kBoxFace,
                            Region::kBoxEdge,   Region::kBoxCorner, Region::kBoxInside};
  for (int trial = 0; trial < trials; ++trial) {
    const int body = trial == 0 ? base.nbodies - 1 : pick_body(rng);
    const Model model = with_sphere(base, body, Vector3d(0.05 * unit(rng), 0.1, -0.05));
    const auto s = test::random_state(model, rng);
    Data data(model);
    forward_kinematics(model, data, s.q);
    const auto& sphere = model.contact_spheres[0];
    const Vector3d c = data.X_WB[sphere.body].act_point(sphere.p_BC);
    for (Region region : regions) {
      for (double phi : {0.004, -0.006}) {
        for (int zero_v = 0; zero_v < 2; ++zero_v) {
          const Environment env = place_shape(region, c, phi, rng);
          const VectorXd v = zero_v ? VectorXd::Zero(model.nv) : VectorXd(0.3 * s.v);
          INFO("body " << body << ", " << name_of(region) << ", phi " << phi << ", v = 0: "
                       << zero_v);
          const Errors e = compare(model, env, s.q, v);
          CHECK(e.fd_q < 1e-6);
          // d(s) is only C^1: at v = 0 (s = 0, a branch point) central differences in v are
          // O(h) accurate; AutoDiff is the tight check there
          CHECK(e.fd_v < 1e-5);
          CHECK(e.ad_q < 1e-10);
          CHECK(e.ad_v < 1e-10);
          CHECK(e.ad_tau < 1e-12);
          worst.fd_q = std::max(worst.fd_q, e.fd_q);
          worst.fd_v = std::max(worst.fd_v, e.fd_v);
          worst.ad_q = std::max(worst.ad_q, e.ad_q);
          worst.ad_v = std::max(worst.ad_v, e.ad_v);
        }
      }
    }
  }
}

}  // namespace

TEST_CASE("contact generalized-force partials match finite differences and AutoDiff",
          "[contact][generalized_force][autodiff]") {
  std::mt19937 rng(31);
  Errors worst;
  for (const Model& model : test::sample_models()) check_model(model, rng, 2, worst);
  check_model(io::load_urdf(test::achilles_urdf_path()), rng, 3, worst);
  WARN("worst relative errors: vs FD dq " << worst.fd_q << ", dv " << worst.fd_v
                                          << "; vs AutoDiff dq " << worst.ad_q << ", dv "
                                          << worst.ad_v);
}

TEST_CASE("contact generalized force: Achilles feet on the ground, all spheres",
          "[contact][generalized_force]") {
  // the model's own six foot spheres against flat ground, slightly perturbed standing posture
  const Model model = io::load_urdf(test::achilles_urdf_path());
  REQUIRE(model.contact_spheres.size() >= 4);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  VectorXd q0 = neutral(model);
  Data data(model);
  forward_kinematics(model, data, q0);
  double z_min = kInf;
  for (const auto& s : model.contact_spheres)
    z_min = std::min(z_min, data.X_WB[s.body].act_point(s.p_BC).z() - s.radius);
  const Environment ground = Environment::flat_ground(z_min + 0.002);
  for (int trial = 0; trial < 3; ++trial) {
    VectorXd dq(model.nv), v(model.nv);
    for (int i = 0; i < model.nv; ++i) {
      dq[i] = 0.02 * unit(rng);
      v[i] = trial == 0 ? 0.0 : 0.5 * unit(rng);
    }
    const VectorXd q = integrate(model, q0, dq);
    const Errors e = compare(model, ground, q, v);
    CHECK(e.fd_q < 1e-6);
    CHECK(e.fd_v < 1e-5);
    CHECK(e.ad_q < 1e-10);
    CHECK(e.ad_v < 1e-10);
  }
}

TEST_CASE("contact generalized force: named errors on bad sizes", "[contact][generalized_force]") {
  const Model model = with_sphere(build_free_box<double>(), 1, Vector3d::Zero());
  const Environment env = Environment::flat_ground();
  Data data(model);
  forward_kinematics(model, data, neutral(model));
  ContactGeneralizedForceWorkspace ws(model, env.num_shapes());
  VectorXd tau = VectorXd::Zero(model.nv);
  const VectorXd v_bad = VectorXd::Zero(model.nv + 1);
  CHECK_THROWS_AS(
      add_contact_generalized_forces(model, data, env, test_contact(), kInf, v_bad, tau, ws),
      DimensionError);
  MatrixXd D_bad = MatrixXd::Zero(model.nv, model.nv - 1);
  const VectorXd v = VectorXd::Zero(model.nv);
  CHECK_THROWS_AS(add_contact_generalized_forces(model, data, env, test_contact(), kInf, v, tau,
                                                 ws, &D_bad),
                  DimensionError);
}
