// cimpc against MuJoCo 2.2.2 on the Achilles URDF (docs/validation.md): MuJoCo parses the same
// file itself; the test only wraps it with a floating root joint and compiler options. On
// 100+ random states, through the layout converters: M, RNEA (gravity and Coriolis), bias
// forces, ABA, the COM, the contact-sphere centres and their Jacobians.
//
// Every case here is [optional]: built without MuJoCo (CIMPC_HAS_MUJOCO undefined), the file
// still compiles and each case skips through CIMPC_REQUIRE_OPTIONAL (CTest: mujoco_optional
// "Skipped"; a failure under CIMPC_REQUIRE_OPTIONAL=1, as in CI). The Eigen-only layout tests
// are in layout_test.cpp and always run.

#include <catch2/catch.hpp>

#ifdef CIMPC_HAS_MUJOCO
#include "mujoco/mujoco_achilles.hpp"  // first: see the note there on std::quoted

#include <algorithm>
#include <random>
#include <string>

#include "cimpc/multibody/state_layout.hpp"
#include "test_utils/models.hpp"
#endif  // CIMPC_HAS_MUJOCO

#include "test_utils/optional.hpp"


#ifdef CIMPC_HAS_MUJOCO
namespace {

using cimpc::Model;
using cimpc::test::MujocoModel;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kTolerance = 1e-9;
constexpr int kStates = 120;

const Model& achilles() {
  static const Model model = cimpc::io::load_urdf(cimpc::test::achilles_urdf_path());
  return model;
}

MujocoModel load_mujoco_achilles(const Model& model) {
  return cimpc::test::load_mujoco_model(model, cimpc::test::achilles_urdf_path());
}

double rel(const MatrixXd& A, const MatrixXd& B) { return cimpc::test::relative_error(A, B); }

}  // namespace
#endif  // CIMPC_HAS_MUJOCO

TEST_CASE("mujoco: model import agrees (joints, bodies, masses, spheres)", "[mujoco][optional]") {
  CIMPC_REQUIRE_OPTIONAL(cimpc::test::kBuiltWithMujoco, cimpc::test::kMujocoMissing);
#ifdef CIMPC_HAS_MUJOCO
  const Model& model = achilles();
  const MujocoModel mj = load_mujoco_achilles(model);
  const mjModel* m = mj.m.get();
  REQUIRE(model.contact_spheres.size() == 6);
  for (int b = 1; b < model.nbodies; ++b) {
    INFO("joint " << model.joint_names[b]);
    CHECK(std::string(mj_id2name(m, mjOBJ_BODY, mj.body_index[b])) == model.body_names[b]);
    if (model.joint_type[b] == cimpc::JointType::kFree) continue;
    // same axis in the body frame, and the joint sits at the body origin
    const int j = mj_name2id(m, mjOBJ_JOINT, model.joint_names[b].c_str());
    const Eigen::Vector3d axis_mj(m->jnt_axis[3 * j], m->jnt_axis[3 * j + 1], m->jnt_axis[3 * j + 2]);
    CHECK((axis_mj - model.axis[b]).norm() < 1e-12);
    CHECK(Eigen::Vector3d(m->jnt_pos[3 * j], m->jnt_pos[3 * j + 1], m->jnt_pos[3 * j + 2]).norm() == 0.0);
  }
  // damping etc. are zero in the copy compared against
  for (int i = 0; i < m->nv; ++i) {
    CHECK(m->dof_damping[i] == 0.0);
    CHECK(m->dof_armature[i] == 0.0);
    CHECK(m->dof_frictionloss[i] == 0.0);
  }
  REQUIRE(mj.sphere_geom.size() == 6);
  double total = 0;
  for (int b = 1; b < model.nbodies; ++b) {
    INFO("body " << model.body_names[b]);
    CHECK(std::abs(mj.m->body_mass[mj.body_index[b]] - model.inertia[b].mass) < 1e-12);
    total += mj.m->body_mass[mj.body_index[b]];
  }
  CHECK(std::abs(total - model.total_mass()) < 1e-12);
  CHECK(mj.m->body_mass[0] == 0.0);  // the massless wrapper root was fused into the world
#endif  // CIMPC_HAS_MUJOCO
}

TEST_CASE("mujoco: M, RNEA, bias, ABA, COM and contact spheres on random states",
          "[mujoco][optional]") {
  CIMPC_REQUIRE_OPTIONAL(cimpc::test::kBuiltWithMujoco, cimpc::test::kMujocoMissing);
#ifdef CIMPC_HAS_MUJOCO
  const Model& model = achilles();
  const MujocoModel mj = load_mujoco_achilles(model);
  mjModel* m = mj.m.get();
  mjData* d = mj.d.get();
  cimpc::Data data(model);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);

  double err_M = 0, err_rnea = 0, err_bias = 0, err_aba = 0, err_com = 0, err_sphere = 0,
         err_jac = 0, err_gravity = 0;
  MatrixXd M_mj_full(model.nv, model.nv);
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, model.nv);
  Eigen::Matrix3Xd J_cimpc(3, model.nv);
  for (int trial = 0; trial < kStates; ++trial) {
    const auto s = cimpc::test::random_state(model, rng);
    // larger velocities than [-1, 1] make the Coriolis terms count
    const VectorXd v = 3.0 * s.v;
    VectorXd tau(model.nv);
    for (int i = 0; i < model.nv; ++i) tau[i] = 20.0 * unit(rng);

    const VectorXd q_mj = mj.scatter_q(cimpc::q_to_mujoco(model, s.q));
    const VectorXd q_mj_cimpc_order = cimpc::q_to_mujoco(model, s.q);
    const VectorXd v_mj = mj.scatter_v(cimpc::v_to_mujoco(model, s.q, v));
    const VectorXd a_mj = mj.scatter_v(cimpc::a_to_mujoco(model, s.q, s.a));
    const VectorXd tau_mj = mj.scatter_v(cimpc::tau_to_mujoco(model, s.q, tau));

    // mass matrix: position stage, then the dense M
    mj.set_state(q_mj, v_mj);
    mj_fwdPosition(m, d);
    mj_fullM(m, M_mj_full.data(), d->qM);  // symmetric, so row/column major does not matter
    const MatrixXd M_from_mj =
        cimpc::mass_matrix_from_mujoco(model, q_mj_cimpc_order, mj.gather_vv(M_mj_full));
    err_M = std::max(err_M, rel(cimpc::crba(model, data, s.q), M_from_mj));

    // COM of the whole robot (subtree of the floating body) and contact-sphere centres
    cimpc::forward_kinematics(model, data, s.q);
    cimpc::center_of_mass(model, data);
    const int root = mj.body_index[1];
    const Eigen::Vector3d com_mj(d->subtree_com[3 * root], d->subtree_com[3 * root + 1],
                                 d->subtree_com[3 * root + 2]);
    err_com = std::max(err_com, rel(data.com, com_mj));
    for (std::size_t k = 0; k < model.contact_spheres.size(); ++k) {
      const auto& sphere = model.contact_spheres[k];
      const int g = mj.sphere_geom[k];
      const Eigen::Vector3d p_mj(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
      const Eigen::Vector3d p_W = data.X_WB[sphere.body].act_point(sphere.p_BC);
      err_sphere = std::max(err_sphere, rel(p_W, p_mj));
      // translational Jacobian of the centre (MuJoCo: row-major 3 x nv)
      mj_jac(m, d, jacp.data(), nullptr, p_mj.data(), mj.body_index[sphere.body]);
      const MatrixXd J_from_mj =
          cimpc::jacobian_from_mujoco(model, q_mj_cimpc_order, mj.gather_cols(MatrixXd(jacp)));
      cimpc::point_jacobian(model, data, sphere.body, p_W, J_cimpc);
      err_jac = std::max(err_jac, rel(J_cimpc, J_from_mj));
    }

    // bias forces C v + g (mj_fwdVelocity fills qfrc_bias by RNE with zero acceleration)
    mj_fwdVelocity(m, d);
    const VectorXd bias_mj = cimpc::tau_from_mujoco(model, q_mj_cimpc_order, mj.gather_v(d->qfrc_bias));
    err_bias = std::max(err_bias, rel(cimpc::nonlinear_effects(model, data, s.q, v), bias_mj));

    // inverse dynamics with gravity and Coriolis: qacc in, qfrc_inverse out
    for (int i = 0; i < m->nv; ++i) d->qacc[i] = a_mj[i];
    mj_inverse(m, d);
    const VectorXd tau_from_mj =
        cimpc::tau_from_mujoco(model, q_mj_cimpc_order, mj.gather_v(d->qfrc_inverse));
    err_rnea = std::max(err_rnea, rel(cimpc::rnea(model, data, s.q, v, s.a), tau_from_mj));

    // forward dynamics: qfrc_applied in, qacc out
    for (int i = 0; i < m->nv; ++i) d->qfrc_applied[i] = tau_mj[i];
    mj_forward(m, d);
    const VectorXd a_from_mj =
        cimpc::a_from_mujoco(model, q_mj_cimpc_order, mj.gather_v(d->qacc));
    err_aba = std::max(err_aba, rel(cimpc::aba(model, data, s.q, v, tau), a_from_mj));
    for (int i = 0; i < m->nv; ++i) d->qfrc_applied[i] = 0;

    // gravity alone: v = 0, a = 0
    mj.set_state(q_mj, VectorXd::Zero(model.nv));
    for (int i = 0; i < m->nv; ++i) d->qacc[i] = 0;
    mj_inverse(m, d);
    const VectorXd g_from_mj =
        cimpc::tau_from_mujoco(model, q_mj_cimpc_order, mj.gather_v(d->qfrc_inverse));
    err_gravity = std::max(err_gravity, rel(cimpc::generalized_gravity(model, data, s.q), g_from_mj));
  }
  WARN("max relative error over " << kStates << " states: M " << err_M << ", RNEA " << err_rnea
                                  << ", gravity " << err_gravity << ", bias " << err_bias
                                  << ", ABA " << err_aba << ", COM " << err_com << ", spheres "
                                  << err_sphere << ", sphere Jacobians " << err_jac);
  CHECK(err_M <= kTolerance);
  CHECK(err_rnea <= kTolerance);
  CHECK(err_gravity <= kTolerance);
  CHECK(err_bias <= kTolerance);
  CHECK(err_aba <= kTolerance);
  CHECK(err_com <= kTolerance);
  CHECK(err_sphere <= kTolerance);
  CHECK(err_jac <= kTolerance);
#endif  // CIMPC_HAS_MUJOCO
}

TEST_CASE("mujoco: a wrong layout is caught (the comparison can fail)", "[mujoco][optional]") {
  CIMPC_REQUIRE_OPTIONAL(cimpc::test::kBuiltWithMujoco, cimpc::test::kMujocoMissing);
#ifdef CIMPC_HAS_MUJOCO
  // feeding cimpc's v to MuJoCo without the converter must give a large RNEA mismatch
  const Model& model = achilles();
  const MujocoModel mj = load_mujoco_achilles(model);
  mjModel* m = mj.m.get();
  mjData* d = mj.d.get();
  cimpc::Data data(model);
  std::mt19937 rng(99);
  const auto s = cimpc::test::random_state(model, rng);
  const VectorXd q_mj_cimpc_order = cimpc::q_to_mujoco(model, s.q);
  mj.set_state(mj.scatter_q(q_mj_cimpc_order), mj.scatter_v(s.v));
  const VectorXd a_mj = mj.scatter_v(s.a);
  for (int i = 0; i < m->nv; ++i) d->qacc[i] = a_mj[i];
  mj_inverse(m, d);
  const VectorXd tau_raw = mj.gather_v(d->qfrc_inverse);
  CHECK(rel(cimpc::rnea(model, data, s.q, s.v, s.a), tau_raw) > 1e-3);
#endif  // CIMPC_HAS_MUJOCO
}
