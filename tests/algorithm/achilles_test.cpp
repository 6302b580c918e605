#include <catch2/catch.hpp>

#include "cimpc/cimpc.hpp"
#include "cimpc/io/urdf.hpp"
#include "test_utils/models.hpp"

using namespace cimpc;
using Eigen::VectorXd;

TEST_CASE("achilles: forward kinematics of q0 matches the published positions", "[achilles]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  Data data(model);
  forward_kinematics(model, data, test::achilles_q0());
  update_frame_placements(model, data);
  const double tol = 1.5e-3;  // the table is rounded to 0.1 mm, q0 to 1e-4 rad
  CHECK(std::abs(data.X_WF[model.frame_id("torso")].p.z() - 0.9501) < tol);
  CHECK((data.X_WF[model.frame_id("static_com")].p - Vector3<double>(-0.0027, 0, 0.6701)).norm() < tol);
  CHECK((center_of_mass(model, data) - Vector3<double>(0.0064, 0, 0.6707)).norm() < tol);
  CHECK((data.X_WF[model.frame_id("left_foot")].p - Vector3<double>(-0.0178, 0.0899, 0.0508)).norm() < tol);
  CHECK((data.X_WF[model.frame_id("right_foot")].p - Vector3<double>(-0.0178, -0.0899, 0.0508)).norm() < tol);
  for (const auto& sphere : model.contact_spheres) {
    const Vector3<double> c = data.X_WB[sphere.body].act_point(sphere.p_BC);
    if (sphere.name.find("toe") != std::string::npos) CHECK(std::abs(c.z() - 0.0375) < tol);
    if (sphere.name.find("heel") != std::string::npos) CHECK(std::abs(c.z() - 0.0384) < tol);
  }
}

TEST_CASE("achilles: gravity compensation at q0 loads the base with the whole weight", "[achilles]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  Data data(model);
  const VectorXd g = generalized_gravity(model, data, test::achilles_q0());
  // the base force balances the weight: m * 9.81 upward along world z
  CHECK(g[5] == Approx(model.total_mass() * 9.81).epsilon(1e-12));
  CHECK(std::abs(g[3]) < 1e-10);
  CHECK(std::abs(g[4]) < 1e-10);
}
