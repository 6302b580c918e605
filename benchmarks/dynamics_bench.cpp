// Rigid-body dynamics of Achilles (nq 25, nv 24): cimpc's algorithms and, in the same binary,
// MuJoCo 2.2.2's counterparts on the same states (converted with cimpc/multibody/state_layout.hpp),
// so that ratios come from one run. Results and the command: docs/benchmarks.md.

#include "fixture.hpp"  // first: cimpc/io/urdf.hpp must precede <filesystem> (std::quoted)

#ifdef CIMPC_HAS_MUJOCO
#include "cimpc/multibody/state_layout.hpp"
#include "mujoco/mujoco_achilles.hpp"
#endif

#include <array>
#include <vector>

#include <benchmark/benchmark.h>

namespace {

using cimpc::bench::achilles;

// ----- cimpc -----

void BM_Rnea(benchmark::State& st) {
  const auto& robot = achilles();
  cimpc::Data data(robot.model);
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = robot.state(i++);
    benchmark::DoNotOptimize(cimpc::rnea(robot.model, data, s.q, s.v, s.a).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Rnea);

void BM_Crba(benchmark::State& st) {
  const auto& robot = achilles();
  cimpc::Data data(robot.model);
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = robot.state(i++);
    benchmark::DoNotOptimize(cimpc::crba(robot.model, data, s.q).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Crba);

void BM_Aba(benchmark::State& st) {
  const auto& robot = achilles();
  cimpc::Data data(robot.model);
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = robot.state(i++);
    benchmark::DoNotOptimize(cimpc::aba(robot.model, data, s.q, s.v, s.tau).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Aba);

void BM_RneaDerivatives(benchmark::State& st) {
  const auto& robot = achilles();
  cimpc::Data data(robot.model);
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = robot.state(i++);
    cimpc::compute_rnea_derivatives(robot.model, data, s.q, s.v, s.a);
    benchmark::DoNotOptimize(data.dtau_dq.data());
    benchmark::DoNotOptimize(data.dtau_dv.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_RneaDerivatives);

void BM_AbaDerivatives(benchmark::State& st) {
  const auto& robot = achilles();
  cimpc::Data data(robot.model);
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = robot.state(i++);
    cimpc::compute_aba_derivatives(robot.model, data, s.q, s.v, s.tau);
    benchmark::DoNotOptimize(data.ddq_dq.data());
    benchmark::DoNotOptimize(data.ddq_dv.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_AbaDerivatives);

// placements plus the 3 x nv world-aligned Jacobians of the six contact-sphere centres
void BM_ForwardKinematicsAndContactJacobians(benchmark::State& st) {
  const auto& robot = achilles();
  const auto& model = robot.model;
  cimpc::Data data(model);
  std::vector<Eigen::Matrix3Xd> J(model.contact_spheres.size(), Eigen::Matrix3Xd::Zero(3, model.nv));
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = robot.state(i++);
    cimpc::forward_kinematics(model, data, s.q);
    for (std::size_t k = 0; k < model.contact_spheres.size(); ++k) {
      const auto& sphere = model.contact_spheres[k];
      const Eigen::Vector3d p_W = data.X_WB[sphere.body].act_point(sphere.p_BC);
      cimpc::point_jacobian(model, data, sphere.body, p_W, J[k]);
    }
    benchmark::DoNotOptimize(J.back().data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ForwardKinematicsAndContactJacobians);

#ifdef CIMPC_HAS_MUJOCO

// ----- MuJoCo 2.2.2 (rigid-body terms only; see tests/mujoco/mujoco_achilles.hpp) -----

struct MujocoState {
  Eigen::VectorXd qpos, qvel, qacc, qfrc;
};

struct MujocoAchilles {
  cimpc::test::MujocoModel mj;
  std::vector<MujocoState> states;
  const MujocoState& state(std::size_t i) const {
    return states[i & (cimpc::bench::Achilles::kStates - 1)];
  }
};

const MujocoAchilles& mujoco_achilles() {
  static const MujocoAchilles instance = [] {
    const auto& robot = achilles();
    MujocoAchilles out{cimpc::test::load_mujoco_model(robot.model, cimpc::bench::achilles_urdf_path()), {}};
    for (const auto& s : robot.states) {
      const auto& model = robot.model;
      out.states.push_back(MujocoState{
          out.mj.scatter_q(cimpc::q_to_mujoco(model, s.q)),
          out.mj.scatter_v(cimpc::v_to_mujoco(model, s.q, s.v)),
          out.mj.scatter_v(cimpc::a_to_mujoco(model, s.q, s.a)),
          out.mj.scatter_v(cimpc::tau_to_mujoco(model, s.q, s.tau))});
    }
    return out;
  }();
  return instance;
}

void copy(const Eigen::VectorXd& from, mjtNum* to) { mju_copy(to, from.data(), static_cast<int>(from.size())); }

void BM_MujocoInverse(benchmark::State& st) {
  const auto& robot = mujoco_achilles();
  const mjModel* m = robot.mj.m.get();
  mjData* d = robot.mj.d.get();
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = robot.state(i++);
    copy(s.qpos, d->qpos);
    copy(s.qvel, d->qvel);
    copy(s.qacc, d->qacc);
    mj_inverse(m, d);
    benchmark::DoNotOptimize(d->qfrc_inverse);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MujocoInverse);

// what crba computes: placements, composite inertias and the dense M (mj_fullM)
void BM_MujocoMassMatrix(benchmark::State& st) {
  const auto& robot = mujoco_achilles();
  const mjModel* m = robot.mj.m.get();
  mjData* d = robot.mj.d.get();
  Eigen::MatrixXd M(m->nv, m->nv);
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = robot.state(i++);
    copy(s.qpos, d->qpos);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_fullM(m, M.data(), d->qM);
    benchmark::DoNotOptimize(M.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MujocoMassMatrix);

void BM_MujocoForward(benchmark::State& st) {
  const auto& robot = mujoco_achilles();
  const mjModel* m = robot.mj.m.get();
  mjData* d = robot.mj.d.get();
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = robot.state(i++);
    copy(s.qpos, d->qpos);
    copy(s.qvel, d->qvel);
    copy(s.qfrc, d->qfrc_applied);
    mj_forward(m, d);
    benchmark::DoNotOptimize(d->qacc);
    benchmark::ClobberMemory();
  }
  mju_zero(d->qfrc_applied, m->nv);
}
BENCHMARK(BM_MujocoForward);

// forward differences of mj_inverse in q (tangent space, mj_integratePos), v and a:
// 3 nv + 1 = 73 evaluations (MuJoCo 2.2.2 has no mjd_inverseFD). With skip_stages the position
// (and velocity) stages are reused where the perturbation allows, as mjd_inverseFD does later.
template <bool skip_stages>
void mujoco_inverse_fd(benchmark::State& st) {
  const auto& robot = mujoco_achilles();
  const mjModel* m = robot.mj.m.get();
  mjData* d = robot.mj.d.get();
  const int nv = m->nv;
  const double eps = 1e-6;
  Eigen::VectorXd tau0(nv), dq = Eigen::VectorXd::Zero(nv);
  Eigen::MatrixXd dtau(nv, 3 * nv);  // [dq | dv | da]
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = robot.state(i++);
    copy(s.qpos, d->qpos);
    copy(s.qvel, d->qvel);
    copy(s.qacc, d->qacc);
    mj_inverse(m, d);
    mju_copy(tau0.data(), d->qfrc_inverse, nv);
    // acceleration columns first: with skipping they reuse the position and velocity stages
    for (int k = 0; k < nv; ++k) {
      d->qacc[k] = s.qacc[k] + eps;
      if constexpr (skip_stages) mj_inverseSkip(m, d, mjSTAGE_VEL, 1); else mj_inverse(m, d);
      d->qacc[k] = s.qacc[k];
      for (int r = 0; r < nv; ++r) dtau(r, 2 * nv + k) = (d->qfrc_inverse[r] - tau0[r]) / eps;
    }
    for (int k = 0; k < nv; ++k) {
      d->qvel[k] = s.qvel[k] + eps;
      if constexpr (skip_stages) mj_inverseSkip(m, d, mjSTAGE_POS, 1); else mj_inverse(m, d);
      d->qvel[k] = s.qvel[k];
      for (int r = 0; r < nv; ++r) dtau(r, nv + k) = (d->qfrc_inverse[r] - tau0[r]) / eps;
    }
    for (int k = 0; k < nv; ++k) {
      copy(s.qpos, d->qpos);
      dq[k] = 1.0;
      mj_integratePos(m, d->qpos, dq.data(), eps);
      dq[k] = 0.0;
      mj_inverse(m, d);
      for (int r = 0; r < nv; ++r) dtau(r, k) = (d->qfrc_inverse[r] - tau0[r]) / eps;
    }
    benchmark::DoNotOptimize(dtau.data());
    benchmark::ClobberMemory();
  }
}

void BM_MujocoInverseFiniteDiff(benchmark::State& st) { mujoco_inverse_fd<false>(st); }
BENCHMARK(BM_MujocoInverseFiniteDiff);

void BM_MujocoInverseFiniteDiffSkipStages(benchmark::State& st) { mujoco_inverse_fd<true>(st); }
BENCHMARK(BM_MujocoInverseFiniteDiffSkipStages);

// counterpart of BM_ForwardKinematicsAndContactJacobians: mj_jac needs the placements and
// the com-based dof frames (mj_comPos)
void BM_MujocoKinematicsAndContactJacobians(benchmark::State& st) {
  const auto& robot = mujoco_achilles();
  const mjModel* m = robot.mj.m.get();
  mjData* d = robot.mj.d.get();
  const auto& spheres = robot.mj.sphere_geom;
  std::vector<Eigen::VectorXd> jacp(spheres.size(), Eigen::VectorXd::Zero(3 * m->nv));
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = robot.state(i++);
    copy(s.qpos, d->qpos);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    for (std::size_t k = 0; k < spheres.size(); ++k) {
      const int g = spheres[k];
      mj_jac(m, d, jacp[k].data(), nullptr, d->geom_xpos + 3 * g, m->geom_bodyid[g]);
    }
    benchmark::DoNotOptimize(jacp.back().data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MujocoKinematicsAndContactJacobians);

#endif  // CIMPC_HAS_MUJOCO

}  // namespace

BENCHMARK_MAIN();
