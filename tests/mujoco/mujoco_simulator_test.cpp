// cimpc/sim/mujoco_simulator.hpp: the MJCF it compiles is the cimpc model (masses, spheres and
// the mass matrix against cimpc and against MuJoCo's own import of the same URDF), states
// round-trip, free fall keeps the COM on a parabola, PD standing holds, and the closed loop
// stands and walks in MuJoCo with the proposed controller. Built without MuJoCo, each case skips
// (mujoco_optional), and the one untagged case checks the error --simulator mujoco then gives.

#include <catch2/catch.hpp>

#ifdef CIMPC_HAS_MUJOCO
#include "mujoco/mujoco_achilles.hpp"
#endif

#include <cmath>
#include <random>

#include "cimpc/algorithm/center_of_mass.hpp"
#include "cimpc/io/urdf.hpp"
#include "cimpc/control/closed_loop.hpp"
#include "test_utils/achilles_walker.hpp"
#include "test_utils/models.hpp"
#include "test_utils/optional.hpp"

namespace {

using cimpc::Environment;
using cimpc::Model;
using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace sim = cimpc::sim;
namespace control = cimpc::control;

const Model& achilles_model() {
  static const Model model = cimpc::io::load_urdf(cimpc::test::achilles_urdf_path());
  return model;
}

sim::SimulatorParameters mujoco_parameters() {
  sim::SimulatorParameters p;
  p.engine = sim::SimulatorEngine::kMujoco;
  return p;
}

#ifdef CIMPC_HAS_MUJOCO
// a configuration away from every symmetry: q0 moved by a fixed tangent vector
VectorXd skewed_configuration(const Model& model) {
  VectorXd dq(model.nv);
  for (int i = 0; i < model.nv; ++i) dq[i] = 0.4 * std::cos(0.3 + 1.9 * i);
  return cimpc::integrate(model, cimpc::test::achilles_q0(), dq);
}
#endif

}  // namespace

TEST_CASE("mujoco simulator: without MuJoCo, asking for it is a clear ConfigError", "[mujoco][simulator]") {
  if (sim::mujoco_available()) {
    CHECK(sim::make_simulator(achilles_model(), Environment::flat_ground(), mujoco_parameters()) != nullptr);
  } else {
    CHECK_THROWS_WITH(sim::make_simulator(achilles_model(), Environment::flat_ground(), mujoco_parameters()),
                      Catch::Contains("built without MuJoCo"));
  }
  CHECK_THROWS_WITH(sim::parse_simulator_engine("drake"), Catch::Contains("expected builtin or mujoco"));
}

TEST_CASE("mujoco simulator: the compiled model is cimpc's and MuJoCo's own URDF import's",
          "[mujoco][simulator][optional]") {
  CIMPC_REQUIRE_OPTIONAL(cimpc::test::kBuiltWithMujoco, cimpc::test::kMujocoMissing);
#ifdef CIMPC_HAS_MUJOCO
  const Model& model = achilles_model();
  sim::MujocoSimulator simulator(model, Environment::flat_ground(), mujoco_parameters());
  const mjModel& m = simulator.mj_model();
  REQUIRE(m.nq == model.nq);
  REQUIRE(m.nv == model.nv);
  REQUIRE(m.nu == model.nv - 6);
  for (int b = 1; b < model.nbodies; ++b) {
    INFO("body " << model.body_names[b]);
    CHECK(std::string(mj_id2name(&m, mjOBJ_BODY, b)) == model.body_names[b]);
    CHECK(m.body_mass[b] == Approx(model.inertia[b].mass).epsilon(1e-14));
  }
  int spheres = 0;
  for (int g = 0; g < m.ngeom; ++g) spheres += m.geom_contype[g] == 1 ? 1 : 0;
  CHECK(spheres == static_cast<int>(model.contact_spheres.size()));

  // M(q) through the simulator's MJCF against MuJoCo's own parse of the URDF: two routes
  const VectorXd q = skewed_configuration(model);
  simulator.set_state(q, VectorXd::Zero(model.nv));
  MatrixXd M_sim(model.nv, model.nv);
  mj_fullM(&m, M_sim.data(), simulator.mj_data().qM);
  const cimpc::test::MujocoModel urdf_import =
      cimpc::test::load_mujoco_model(model, cimpc::test::achilles_urdf_path());
  const VectorXd q_mj = cimpc::q_to_mujoco(model, q);
  urdf_import.set_state(urdf_import.scatter_q(q_mj), VectorXd::Zero(model.nv));
  mj_fwdPosition(urdf_import.m.get(), urdf_import.d.get());
  MatrixXd M_urdf(model.nv, model.nv);
  mj_fullM(urdf_import.m.get(), M_urdf.data(), urdf_import.d->qM);
  CHECK((urdf_import.gather_vv(M_urdf) - M_sim).cwiseAbs().maxCoeff() < 1e-9);
  // and against cimpc's CRBA, through the layout converters
  cimpc::Data data(model);
  const MatrixXd M_cimpc = cimpc::mass_matrix_from_mujoco(model, q_mj, M_sim);
  CHECK((M_cimpc - cimpc::crba(model, data, q)).cwiseAbs().maxCoeff() < 1e-9);
  // sphere centres
  cimpc::forward_kinematics(model, data, q);
  for (const auto& sphere : model.contact_spheres) {
    const int g = mj_name2id(&m, mjOBJ_GEOM, sphere.name.c_str());
    REQUIRE(g >= 0);
    const Eigen::Map<const Eigen::Vector3d> c_mj(simulator.mj_data().geom_xpos + 3 * g);
    CHECK((data.X_WB[sphere.body].act_point(sphere.p_BC) - c_mj).norm() < 1e-12);
    CHECK(m.geom_size[3 * g] == sphere.radius);
  }
#endif  // CIMPC_HAS_MUJOCO
}

TEST_CASE("mujoco simulator: states round-trip and free fall keeps the COM on a parabola",
          "[mujoco][simulator][optional]") {
  CIMPC_REQUIRE_OPTIONAL(cimpc::test::kBuiltWithMujoco, cimpc::test::kMujocoMissing);
#ifdef CIMPC_HAS_MUJOCO
  const Model& model = achilles_model();
  sim::MujocoSimulator simulator(model, Environment(), mujoco_parameters());  // nothing to touch
  std::mt19937 rng(7);
  const auto s = cimpc::test::random_state(model, rng);
  simulator.set_state(s.q, s.v, 1.5);
  CHECK(simulator.time() == 1.5);
  VectorXd q_back(model.nq), v_back(model.nv);
  const Eigen::Map<const VectorXd> qpos(simulator.mj_data().qpos, model.nq), qvel(simulator.mj_data().qvel, model.nv);
  cimpc::q_from_mujoco(model, VectorXd(qpos), q_back);
  cimpc::v_from_mujoco(model, VectorXd(qpos), VectorXd(qvel), v_back);
  CHECK((q_back - s.q).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((v_back - s.v).cwiseAbs().maxCoeff() < 1e-14);

  // no contact, no actuation: internal forces leave the COM in free fall, v_com(t) = v0 + g t
  cimpc::Data data(model);
  cimpc::forward_kinematics(model, data, s.q, s.v);
  cimpc::center_of_mass(model, data, true);
  const Eigen::Vector3d v_com0 = data.v_com;
  const VectorXd zero = VectorXd::Zero(model.nv);
  for (int i = 0; i < 200; ++i) simulator.step(zero);
  CHECK(simulator.time() == Approx(1.7));
  cimpc::forward_kinematics(model, data, simulator.q(), simulator.v());
  cimpc::center_of_mass(model, data, true);
  // to the integrator's error: the implicit step linearizes the Coriolis forces (measured 8e-6)
  CHECK((data.v_com - (v_com0 + 0.2 * model.gravity)).norm() < 1e-4);
  for (const auto& c : simulator.contacts()) CHECK_FALSE(c.active);
#endif  // CIMPC_HAS_MUJOCO
}

TEST_CASE("mujoco simulator: PD on q0 stands 5 s on flat ground carrying the weight",
          "[mujoco][simulator][optional]") {
  CIMPC_REQUIRE_OPTIONAL(cimpc::test::kBuiltWithMujoco, cimpc::test::kMujocoMissing);
#ifdef CIMPC_HAS_MUJOCO
  const control::Biped& biped = cimpc::test::achilles_biped();
  const Model& model = biped.model;
  const control::WalkerParameters params = control::WalkerParameters::paper_defaults();
  sim::MujocoSimulator simulator(model, Environment::flat_ground(), mujoco_parameters());
  const sim::PdTarget target{biped.q_standing(), VectorXd::Zero(model.nv),
                             params.kp.resolve(model, biped.description, "kp"),
                             params.kd.resolve(model, biped.description, "kd")};
  simulator.set_state(biped.q_standing(), VectorXd::Zero(model.nv));
  const VectorXd zero = VectorXd::Zero(model.nv);
  for (int i = 0; i < 1000; ++i) simulator.step(zero, &target);
  const VectorXd q_settled = simulator.q();
  // a step allocates nothing Eigen would report
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 100; ++i) simulator.step(zero, &target);
  Eigen::internal::set_is_malloc_allowed(true);
  for (int i = 0; i < 3900; ++i) simulator.step(zero, &target);
  CHECK(simulator.time() == Approx(5.0));
  CHECK(std::abs(simulator.q()[6] - biped.q_standing()[6]) < 0.02);
  CHECK((simulator.q().segment<2>(4) - q_settled.segment<2>(4)).norm() < 0.03);
  double fz = 0;
  int active = 0;
  for (const auto& c : simulator.contacts()) {
    fz += c.force_W.z();
    active += c.active ? 1 : 0;
    CHECK(c.normal_force >= 0);
    if (c.active) CHECK(c.phi > -0.005);  // the feet do not sink: stiff enough contact
  }
  CHECK(active == 4);
  CHECK(fz == Approx(-model.total_mass() * model.gravity.z()).epsilon(0.02));
  // the applied force of the last step is the PD's, within the effort limits
  for (int i = 6; i < model.nv; ++i) CHECK(std::abs(simulator.applied_force()[i]) <= model.effort_limit[i] + 1e-9);
#endif  // CIMPC_HAS_MUJOCO
}

TEST_CASE("mujoco simulator: boxes and spheres of the environment touch the robot's spheres",
          "[mujoco][simulator][optional]") {
  CIMPC_REQUIRE_OPTIONAL(cimpc::test::kBuiltWithMujoco, cimpc::test::kMujocoMissing);
#ifdef CIMPC_HAS_MUJOCO
  // at q0 in the air, a box face and a ball each 2 mm into one of the two hand spheres
  const Model& model = achilles_model();
  VectorXd q = cimpc::test::achilles_q0();
  q[6] += 1.0;
  cimpc::Data data(model);
  cimpc::forward_kinematics(model, data, q);
  const auto centre = [&](const std::string& name) {
    for (const auto& sphere : model.contact_spheres)
      if (sphere.name == name) return std::pair(data.X_WB[sphere.body].act_point(sphere.p_BC), sphere.radius);
    FAIL("no sphere " << name);
    return std::pair(Eigen::Vector3d::Zero().eval(), 0.0);
  };
  const auto [left, r_left] = centre("left_hand");
  const auto [right, r_right] = centre("right_hand");
  Environment env;
  cimpc::Box wall;  // its -y face 2 mm inside the left hand's sphere, from the +y side
  wall.half_extents = Eigen::Vector3d(0.3, 0.05, 0.3);
  wall.p_WO = left + Eigen::Vector3d(0, r_left - 0.002 + 0.05, 0);
  env.boxes.push_back(wall);
  cimpc::Sphere ball;  // below the right hand, overlapping 2 mm
  ball.radius = 0.05;
  ball.p_WO = right - Eigen::Vector3d(0, 0, r_right + 0.05 - 0.002);
  env.spheres.push_back(ball);
  env.validate();
  sim::MujocoSimulator simulator(model, env, mujoco_parameters());
  simulator.set_state(q, VectorXd::Zero(model.nv));
  simulator.step(VectorXd::Zero(model.nv));
  for (std::size_t s = 0; s < model.contact_spheres.size(); ++s) {
    const auto& c = simulator.contacts()[s];
    const std::string& name = model.contact_spheres[s].name;
    INFO(name);
    if (name == "left_hand") {
      CHECK(c.active);
      CHECK(c.phi == Approx(-0.002).margin(5e-4));
      CHECK(c.force_W.y() < -1.0);  // pushed away from the wall, along -y
    } else if (name == "right_hand") {
      CHECK(c.active);
      CHECK(c.force_W.z() > 1.0);  // the ball pushes up
    } else {
      CHECK_FALSE(c.active);
    }
  }
#endif  // CIMPC_HAS_MUJOCO
}

TEST_CASE("mujoco simulator: bad settings and inputs are named errors", "[mujoco][simulator][optional]") {
  CIMPC_REQUIRE_OPTIONAL(cimpc::test::kBuiltWithMujoco, cimpc::test::kMujocoMissing);
#ifdef CIMPC_HAS_MUJOCO
  const Model& model = achilles_model();
  sim::SimulatorParameters p = mujoco_parameters();
  p.mujoco.contact_time_constant = 0.0019;  // below two physics steps of 1 ms
  CHECK_THROWS_WITH(sim::MujocoSimulator(model, Environment::flat_ground(), p),
                    Catch::Contains("below two physics steps"));
  Model massless = model;
  massless.inertia[3].mass = 0;
  CHECK_THROWS_WITH(sim::MujocoSimulator(massless, Environment::flat_ground(), mujoco_parameters()),
                    Catch::Contains(model.body_names[3]) && Catch::Contains("no mass"));
  sim::MujocoSimulator simulator(model, Environment::flat_ground(), mujoco_parameters());
  CHECK_THROWS_AS(simulator.step(VectorXd::Zero(3)), cimpc::DimensionError);
  VectorXd tau = VectorXd::Zero(model.nv);
  tau[8] = std::nan("");
  CHECK_THROWS(simulator.step(tau));
#endif  // CIMPC_HAS_MUJOCO
}

TEST_CASE("mujoco simulator: the proposed controller stands and walks 5 s in MuJoCo",
          "[mujoco][simulator][closed_loop][optional]") {
  CIMPC_REQUIRE_OPTIONAL(cimpc::test::kBuiltWithMujoco, cimpc::test::kMujocoMissing);
#ifdef CIMPC_HAS_MUJOCO
  const control::Biped& model = cimpc::test::achilles_biped();
  control::WalkerParameters params = control::WalkerParameters::paper_defaults();
  params.simulator.engine = sim::SimulatorEngine::kMujoco;
  control::Scenario stand = control::make_scenario("stand");
  stand.duration = 5.0;
  const control::RunResult standing = control::run_closed_loop(model, stand, control::ControllerKind::kProposed, params);
  INFO(standing.summary.failure);
  CHECK_FALSE(standing.summary.fell);
  CHECK(standing.summary.simulator == "mujoco");
  CHECK(standing.summary.distance_m < 0.1);

  control::Scenario walk = control::make_scenario("walk");
  walk.duration = 5.0;
  const control::RunResult walking = control::run_closed_loop(model, walk, control::ControllerKind::kProposed, params);
  INFO(walking.summary.failure);
  CHECK_FALSE(walking.summary.fell);
  CHECK(walking.summary.duration_s == Approx(5.0));
  CHECK(walking.summary.distance_m > 0.5);
  // debounced touchdowns: about two per gait cycle once walking, not one per contact flicker
  CHECK(walking.summary.forward_touchdowns >= 4);
  CHECK(walking.summary.forward_touchdowns <= 14);
  CHECK(walking.summary.heel_first_fraction >= 0.9);
#endif  // CIMPC_HAS_MUJOCO
}

