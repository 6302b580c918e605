#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>

#include <catch2/catch.hpp>

#include "cimpc/contact/environment.hpp"

namespace {

using cimpc::Environment;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// Expects validate() to throw a ConfigError whose message holds every fragment.
void expect_invalid(const Environment& env, const std::string& item, const std::string& reason) {
  try {
    env.validate();
    FAIL("no exception; expected one about " << item);
  } catch (const cimpc::ConfigError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains(item) && Catch::Contains(reason));
  }
}

Environment valid_environment() {
  Environment env = Environment::flat_ground();
  cimpc::Box step;
  step.name = "step";
  step.R_WO = Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  step.p_WO = Vector3d(1.0, 0.0, 0.05);
  step.half_extents = Vector3d(0.2, 0.5, 0.05);
  env.boxes.push_back(step);
  cimpc::Sphere ball;
  ball.name = "ball";
  ball.p_WO = Vector3d(0.5, 0.5, 0.1);
  ball.radius = 0.1;
  env.spheres.push_back(ball);
  cimpc::HalfSpace wall;  // unnamed: labelled by index only
  wall.n = Vector3d(-1.0, 0.0, 0.0);
  wall.h = -2.0;
  env.half_spaces.push_back(wall);
  return env;
}

}  // namespace

TEST_CASE("environment: a valid environment passes and counts its shapes", "[environment]") {
  const Environment env = valid_environment();
  CHECK_NOTHROW(env.validate());
  CHECK(env.num_shapes() == 4);
  const Environment ground = Environment::flat_ground(0.25);
  REQUIRE(ground.half_spaces.size() == 1);
  CHECK(ground.half_spaces[0].n == Vector3d::UnitZ());
  CHECK(ground.half_spaces[0].h == 0.25);
  CHECK(ground.half_spaces[0].name == "ground");
  CHECK_NOTHROW(Environment().validate());
}

TEST_CASE("environment: bad items throw ConfigError naming the item", "[environment]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  Environment env = valid_environment();
  env.half_spaces[0].n = Vector3d(0.0, 0.0, 1.1);
  expect_invalid(env, "half_spaces[0] 'ground'", "norm 1.1");

  env = valid_environment();
  env.half_spaces[1].n = Vector3d(0.0, 0.0, 0.0);
  expect_invalid(env, "half_spaces[1]", "unit");

  env = valid_environment();
  env.half_spaces[1].h = nan;
  expect_invalid(env, "half_spaces[1]", "non-finite");

  // a normal written with six digits is accepted
  env = valid_environment();
  env.half_spaces[1].n = Vector3d(0.707107, 0.707107, 0.0);
  CHECK_NOTHROW(env.validate());

  env = valid_environment();
  env.boxes[0].half_extents(1) = 0.0;
  expect_invalid(env, "boxes[0] 'step'", "half extents");

  env = valid_environment();
  env.boxes[0].half_extents(2) = -0.1;
  expect_invalid(env, "boxes[0] 'step'", "> 0");

  env = valid_environment();
  env.boxes[0].R_WO(0, 0) *= 1.01;
  expect_invalid(env, "boxes[0] 'step'", "not a rotation");

  env = valid_environment();
  env.boxes[0].R_WO.col(0) *= -1.0;  // a reflection: orthonormal with det -1
  expect_invalid(env, "boxes[0] 'step'", "det = -1");

  env = valid_environment();
  env.boxes[0].p_WO(0) = inf;
  expect_invalid(env, "boxes[0] 'step'", "non-finite");

  env = valid_environment();
  env.spheres[0].radius = 0.0;
  expect_invalid(env, "spheres[0] 'ball'", "radius 0");

  env = valid_environment();
  env.spheres[0].p_WO(2) = nan;
  expect_invalid(env, "spheres[0] 'ball'", "non-finite");
}

TEST_CASE("environment: cast to float and autodiff keeps every value", "[environment]") {
  const Environment env = valid_environment();
  const cimpc::EnvironmentTpl<float> env_f = env.cast<float>();
  REQUIRE(env_f.num_shapes() == env.num_shapes());
  CHECK_NOTHROW(env_f.validate());
  CHECK(env_f.boxes[0].name == "step");
  CHECK((env_f.boxes[0].R_WO.cast<double>() - env.boxes[0].R_WO).norm() < 1e-6);
  CHECK(env_f.spheres[0].radius == Approx(0.1f));

  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  const cimpc::EnvironmentTpl<AD> env_ad = env.cast<AD>();
  CHECK_NOTHROW(env_ad.validate());
  CHECK(env_ad.half_spaces[1].h.value() == -2.0);
  CHECK(env_ad.boxes[0].p_WO(0).value() == 1.0);
  cimpc::EnvironmentTpl<AD> bad = env_ad;
  bad.spheres[0].radius = AD(-1.0);
  CHECK_THROWS_AS(bad.validate(), cimpc::ConfigError);
}
