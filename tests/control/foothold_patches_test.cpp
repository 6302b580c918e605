// Foothold patches (control/foothold_patches.hpp): none on the known ground, one under each
// sphere of a foot that rests above it with its top at the sphere's lowest point, none for a
// foot that moves or is high in the air; and the settings.

#include <catch2/catch.hpp>

#include <cmath>

#include "cimpc/contact/signed_distance.hpp"
#include "cimpc/control/foothold_patches.hpp"
#include "cimpc/control/walker_yaml.hpp"
#include "cimpc/io/yaml.hpp"
#include "test_utils/achilles_walker.hpp"

using namespace cimpc;

namespace {

// the standing pose with its lowest foot sphere `height` above the floor
Eigen::VectorXd standing_at(const control::Biped& biped, double height) {
  const Model& model = biped.model;
  Eigen::VectorXd q = biped.q_standing();
  Data data(model);
  forward_kinematics(model, data, q);
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& s : model.contact_spheres)
    lowest = std::min(lowest, data.X_WB[static_cast<std::size_t>(s.body)].act_point(s.p_BC).z() - s.radius);
  q(6) += height - lowest;  // base z
  return q;
}

// the smallest signed distance of every foot sphere to the boxes of env
double min_box_distance(const control::Biped& biped, const Environment& env, const Eigen::VectorXd& q) {
  const Model& model = biped.model;
  Data data(model);
  forward_kinematics(model, data, q);
  Environment boxes;
  boxes.boxes = env.boxes;
  std::vector<SignedDistance> pairs;
  double phi = std::numeric_limits<double>::infinity();
  for (const auto& s : model.contact_spheres) {
    calc_signed_distances(boxes, data.X_WB[static_cast<std::size_t>(s.body)].act_point(s.p_BC), s.radius,
                          std::numeric_limits<double>::infinity(), pairs);
    for (const auto& p : pairs) phi = std::min(phi, p.phi);
  }
  return phi;
}

}  // namespace

TEST_CASE("foothold patches: none on the known ground, under resting feet above it",
          "[foothold_patches][achilles]") {
  const control::Biped& biped = test::achilles_biped();
  control::FootholdPatchParameters params;
  params.enabled = true;
  control::FootholdPatches patches(biped, Environment::flat_ground(), params);
  // one box per foot sphere (Achilles: heel and toe of each foot), the ground kept first
  REQUIRE(patches.environment().half_spaces.size() == 1);
  REQUIRE(patches.environment().boxes.size() == 4);
  const Eigen::VectorXd v0 = Eigen::VectorXd::Zero(biped.model.nv);

  SECTION("standing on the floor: every box parked far below") {
    patches.update(standing_at(biped, 0.0), v0, Side::kLeft);
    CHECK(patches.active() == 0);
    for (const Box& b : patches.environment().boxes)
      CHECK(b.p_WO.z() < -control::FootholdPatches::kParkedDepth + 1);
  }
  SECTION("resting 3 cm up: a patch under each sphere of the stance foot, touching it") {
    const Eigen::VectorXd q = standing_at(biped, 0.03);
    patches.update(q, v0, Side::kLeft);
    CHECK(patches.active() == 2);  // the stance foot's
    CHECK(std::abs(min_box_distance(biped, patches.environment(), q)) < 1e-12);
    patches.update(q, v0, Side::kRight);
    CHECK(patches.active() == 2);
    CHECK(std::abs(min_box_distance(biped, patches.environment(), q)) < 1e-12);
    // the patches move with the robot: back on the floor they are parked again
    patches.update(standing_at(biped, 0.0), v0, Side::kLeft);
    CHECK(patches.active() == 0);
  }
  SECTION("a foot that moves, or one high in the air, gets none") {
    Eigen::VectorXd v = v0;
    v(3) = 2 * params.max_speed;  // base moving along x: every sphere at that speed
    patches.update(standing_at(biped, 0.03), v, Side::kLeft);
    CHECK(patches.active() == 0);
    patches.update(standing_at(biped, params.max_height + 0.01), v0, Side::kLeft);
    CHECK(patches.active() == 0);
    patches.update(standing_at(biped, params.min_height / 2), v0, Side::kLeft);
    CHECK(patches.active() == 0);
  }
}

TEST_CASE("foothold patches: the settings are read, and checked in code too", "[foothold_patches]") {
  // the YAML ranges are in closed_loop_test.cpp's table of every walker setting
  const control::WalkerParameters p = control::read_walker_parameters(
      io::load_yaml_string("mpc: {foothold_patches: {enabled: true, max_speed: 0.3}}", "walker.yaml"));
  CHECK(p.mpc.foothold_patches.enabled);
  CHECK(p.mpc.foothold_patches.max_speed == 0.3);
  control::FootholdPatchParameters bad;
  bad.half_size = std::nan("");
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("half_size"));
}
