// Settings for robots of other sizes (control/similarity.hpp): the reference robot gets its
// settings bit for bit, a scaled one each setting times its dimensional factor.

#include <catch2/catch.hpp>

#include <cmath>

#include "cimpc/control/similarity.hpp"
#include "cimpc/control/walker_yaml.hpp"
#include "test_utils/achilles_walker.hpp"

using namespace cimpc;

namespace {

// Achilles' model with every length x k, masses x k^3 (the leg geometry measured again)
control::Biped scaled_achilles(double k) {
  Model model = test::achilles_biped().model;
  for (int b = 1; b < model.nbodies; ++b) {
    model.X_PJ[b].p *= k;
    model.inertia[b] = Inertia(std::pow(k, 3) * model.inertia[b].mass, k * model.inertia[b].com,
                               std::pow(k, 5) * model.inertia[b].rotational);
  }
  for (auto& f : model.frames) f.X_BF.p *= k;
  for (auto& s : model.contact_spheres) {
    s.p_BC *= k;
    s.radius *= k;
  }
  return control::make_biped(model, test::achilles_biped().description);
}

}  // namespace

TEST_CASE("similarity: the reference robot's settings are used as written", "[similarity]") {
  const control::WalkerParameters defaults = control::WalkerParameters::defaults();
  const control::SizeRatio r = control::size_ratio(defaults.reference_robot, test::achilles_biped());
  CHECK(r.length == 1.0);  // exactly: 0.275 + 0.275 against the written 0.55
  CHECK(r.mass == 1.0);    // the URDF's 22.23614 kg, rounded to 1e-6
  const control::WalkerParameters same = control::scaled_settings(defaults, r);
  CHECK(same.mpc.time_step == defaults.mpc.time_step);
  CHECK(same.reference.hlip.hlip.t_ssp == defaults.reference.hlip.hlip.t_ssp);
  // absolute settings (no reference robot): no scaling at all
  control::WalkerParameters absolute = defaults;
  absolute.reference_robot = {};
  const control::SizeRatio none = control::size_ratio(absolute.reference_robot, scaled_achilles(1.3));
  CHECK(none.length == 1.0);
  CHECK(none.mass == 1.0);
}

TEST_CASE("similarity: a scaled copy gets each setting times its dimensional factor", "[similarity]") {
  const double k = 1.3;
  const control::Biped big = scaled_achilles(k);
  CHECK(big.legs.thigh_length == Approx(0.275 * k).epsilon(1e-12));
  const control::WalkerParameters p = control::WalkerParameters::defaults();
  const control::SizeRatio r = control::size_ratio(p.reference_robot, big);
  CHECK(r.length == Approx(k).epsilon(1e-6));
  CHECK(r.mass == Approx(k * k * k).epsilon(1e-6));
  const control::WalkerParameters s = control::scaled_settings(p, r);
  const double time = std::sqrt(r.length);
  CHECK(s.mpc.time_step == Approx(p.mpc.time_step * time));
  CHECK(s.gait.t_ssp == Approx(p.gait.t_ssp * time));
  CHECK(s.reference.hlip.hlip.t_ssp == s.gait.t_ssp);
  CHECK(s.reference.hlip.step_limits.ux_max == Approx(p.reference.hlip.step_limits.ux_max * r.length));
  CHECK(s.reference.hlip.command_limits.vx_max == Approx(p.reference.hlip.command_limits.vx_max * time));
  CHECK(s.reference.hlip.command_limits.wz_max == Approx(p.reference.hlip.command_limits.wz_max / time));
  CHECK(s.mpc.solver.contact.stiffness == Approx(p.mpc.solver.contact.stiffness * r.mass / r.length));
  // gains and weights, expanded on the copy
  const auto on_big = [&](const control::JointValues& v) { return v.resolve(big.model, big.description, "test"); };
  const int knee = 9;  // v index of the left knee
  CHECK(on_big(s.kp)[knee] == Approx(on_big(p.kp)[knee] * r.mass * r.length));
  CHECK(on_big(s.kd)[knee] == Approx(on_big(p.kd)[knee] * r.mass * std::pow(r.length, 1.5)));
  CHECK(on_big(s.mpc.Qq)[0] == on_big(p.mpc.Qq)[0]);                                  // rotation
  CHECK(on_big(s.mpc.Qq)[3] == Approx(on_big(p.mpc.Qq)[3] / (r.length * r.length)));  // position
  CHECK(on_big(s.mpc.Qv)[knee] == Approx(on_big(p.mpc.Qv)[knee] * r.length));
  CHECK(on_big(s.mpc.Qv)[3] == Approx(on_big(p.mpc.Qv)[3] / r.length));
  const double torque = r.mass * r.length;
  CHECK(on_big(s.mpc.R)[knee] == Approx(on_big(p.mpc.R)[knee] / (torque * torque)));
  CHECK(on_big(s.mpc.R)[3] == Approx(on_big(p.mpc.R)[3] / (r.mass * r.mass)));
  // every cost term keeps its share: a scaled error costs what the original error cost
  // (position error e ~ k, its weight ~ 1/k^2)
  const double e = 0.01;
  CHECK(on_big(s.mpc.Qq)[3] * (e * k) * (e * k) == Approx(on_big(p.mpc.Qq)[3] * e * e));
}

TEST_CASE("similarity: per-joint values of a robot without arms ignore the arm entries", "[similarity]") {
  const control::Biped& a = test::achilles_biped();
  BipedDescription no_arms = a.description;
  for (auto& side : no_arms.sides) {
    side.arm_joints.clear();
    side.arm_v.clear();
  }
  control::JointValues v;
  v.legs = {1, 2, 3, 4, 5};
  v.arms = {6, 7, 8, 9};
  const Eigen::VectorXd x = v.resolve(a.model, no_arms, "kp");
  CHECK(x[6] == 1);
  CHECK(x[10] == 5);
  CHECK(x[11] == 0);  // an arm joint the description does not name: others = 0
  v.arms = {6, 7};
  CHECK_THROWS_WITH(v.resolve(a.model, a.description, "kp"), Catch::Contains("kp: 2 arm values, the arms have 4 joints"));
  v.by_index = Eigen::VectorXd::Ones(23);
  CHECK_THROWS_WITH(v.resolve(a.model, a.description, "mpc.Qq"),
                    Catch::Contains("mpc.Qq: 23 entries by velocity index, the model has nv = 24"));
  control::JointValues named;
  named.joints = {{"left_elbw", 1.0}};
  CHECK_THROWS_WITH(named.resolve(a.model, a.description, "pd.kd"),
                    Catch::Contains("pd.kd: the model has no one-coordinate joint 'left_elbw'"));
}

TEST_CASE("similarity: walker YAML reads the reference robot and checks it", "[similarity][yaml]") {
  const auto read = [](const std::string& text) {
    return control::read_walker_parameters(io::load_yaml_string(text, "walker.yaml"));
  };
  const control::WalkerParameters p = read("reference_robot: {leg_length: 0.8, mass: 40}\n");
  CHECK(p.reference_robot.leg_length == 0.8);
  CHECK(p.reference_robot.mass == 40);
  CHECK_FALSE(read("reference_robot: {leg_length: 0, mass: 0}\n").reference_robot.is_set());
  CHECK_THROWS_WITH(read("reference_robot: {leg_length: 0.8, mass: 0}\n"), Catch::Contains("'reference_robot.mass' must be > 0"));
  CHECK_THROWS_WITH(read("reference_robot: {leg_length: -1}\n"), Catch::Contains("'reference_robot.leg_length' must be in [0, 100]"));
  CHECK_THROWS_WITH(read("reference_robot: {height: 1}\n"), Catch::Contains("unknown key 'height'"));
}
