#pragma once

// MuJoCo's own import of the Achilles URDF with a floating root, and the index maps from
// cimpc's numbering to MuJoCo's (matched by joint name). Shared by tests/mujoco and
// benchmarks/dynamics_bench.cpp; needs MuJoCo (include only under CIMPC_HAS_MUJOCO).
// Why this route and which options: docs/validation.md.

// cimpc/io/urdf.hpp before any standard header: its unqualified quoted() calls become
// ambiguous with std::quoted (found by ADL) once <filesystem> or <iomanip> is seen first.
#include "cimpc/cimpc.hpp"
#include "cimpc/io/urdf.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <unistd.h>

namespace cimpc::test {

/// The URDF text with a <mujoco> compiler block and a floating joint named `root_joint` from
/// an extra massless link to the original root (MuJoCo's URDF import welds the root to the
/// world). fusestatic merges fixed links into their parents, as cimpc does; the massless extra
/// link is fused into the world.
inline std::string wrap_urdf_for_mujoco(const std::string& urdf, const std::string& root_link) {
  const auto robot = urdf.find("<robot");
  CIMPC_CHECK_AS(ConfigError, robot != std::string::npos, "wrap_urdf_for_mujoco: no <robot> element");
  const auto open_end = urdf.find('>', robot);
  CIMPC_CHECK_AS(ConfigError, open_end != std::string::npos, "wrap_urdf_for_mujoco: unterminated <robot>");
  std::string out = urdf;
  out.insert(open_end + 1,
             "\n<mujoco><compiler angle=\"radian\" fusestatic=\"true\" discardvisual=\"true\""
             " balanceinertia=\"false\" inertiafromgeom=\"false\" boundmass=\"0\""
             " boundinertia=\"0\"/></mujoco>\n"
             "<link name=\"cimpc_mujoco_root\"/>\n"
             "<joint name=\"root_joint\" type=\"floating\"><parent link=\"cimpc_mujoco_root\"/>"
             "<child link=\"" + root_link + "\"/></joint>\n");
  return out;
}

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

/// MuJoCo's copy of a cimpc model plus the index maps from cimpc's numbering to MuJoCo's.
struct MujocoModel {
  std::unique_ptr<mjModel, MjModelDeleter> m;
  std::unique_ptr<mjData, MjDataDeleter> d;
  std::vector<int> q_index;      ///< MuJoCo-layout q entry i in cimpc joint order -> qpos index
  std::vector<int> v_index;      ///< same for velocities -> dof index
  std::vector<int> body_index;   ///< cimpc body -> MuJoCo body
  std::vector<int> sphere_geom;  ///< cimpc contact sphere -> MuJoCo sphere geom

  Eigen::VectorXd scatter_q(const Eigen::VectorXd& x) const {
    Eigen::VectorXd out(x.size());
    for (Eigen::Index i = 0; i < x.size(); ++i) out[q_index[i]] = x[i];
    return out;
  }
  Eigen::VectorXd scatter_v(const Eigen::VectorXd& x) const {
    Eigen::VectorXd out(x.size());
    for (Eigen::Index i = 0; i < x.size(); ++i) out[v_index[i]] = x[i];
    return out;
  }
  Eigen::VectorXd gather_v(const mjtNum* x) const {
    Eigen::VectorXd out(v_index.size());
    for (std::size_t i = 0; i < v_index.size(); ++i) out[i] = x[v_index[i]];
    return out;
  }
  /// rows and columns of an nv x nv matrix in MuJoCo's numbering -> cimpc's
  Eigen::MatrixXd gather_vv(const Eigen::MatrixXd& A) const {
    Eigen::MatrixXd out(A.rows(), A.cols());
    for (Eigen::Index r = 0; r < A.rows(); ++r)
      for (Eigen::Index c = 0; c < A.cols(); ++c) out(r, c) = A(v_index[r], v_index[c]);
    return out;
  }
  /// columns only (Jacobians)
  Eigen::MatrixXd gather_cols(const Eigen::MatrixXd& A) const {
    Eigen::MatrixXd out(A.rows(), A.cols());
    for (Eigen::Index c = 0; c < A.cols(); ++c) out.col(c) = A.col(v_index[c]);
    return out;
  }
  void set_state(const Eigen::VectorXd& q_mj, const Eigen::VectorXd& v_mj) const {
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = q_mj[i];
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = v_mj[i];
  }
};

inline std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  CIMPC_CHECK_AS(Error, in.good(), "cannot read '" << path << "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Loads `urdf_path` into MuJoCo with a floating root and maps it onto `model` (the cimpc
/// model of the same file). Rigid-body dynamics only: damping, armature, friction loss and
/// stiffness are zeroed, contacts, limits, friction loss and equality constraints disabled.
/// Throws cimpc::Error when MuJoCo fails or the two models disagree in structure.
inline MujocoModel load_mujoco_model(const Model& model, const std::string& urdf_path) {
  CIMPC_CHECK_AS(ConfigError, model.has_floating_base(), "load_mujoco_model: the cimpc model needs a free base");
  const std::string text = wrap_urdf_for_mujoco(read_text_file(urdf_path), model.body_names[1]);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cimpc_mujoco_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / "floating.urdf").string();
  {
    std::ofstream out(path);
    out << text;
  }
  char error[1000] = "";
  mjModel* raw = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  std::filesystem::remove_all(dir);
  CIMPC_CHECK_AS(Error, raw != nullptr, "MuJoCo could not load '" << urdf_path << "': " << error);

  MujocoModel mj;
  mj.m.reset(raw);
  mjModel* m = raw;
  for (int i = 0; i < m->nv; ++i) {
    m->dof_damping[i] = 0;
    m->dof_armature[i] = 0;
    m->dof_frictionloss[i] = 0;
  }
  for (int j = 0; j < m->njnt; ++j) m->jnt_stiffness[j] = 0;
  m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT | mjDSBL_FRICTIONLOSS | mjDSBL_EQUALITY;
  mj.d.reset(mj_makeData(m));

  CIMPC_CHECK_AS(LogicError, m->nq == model.nq && m->nv == model.nv,
              "MuJoCo has nq " << m->nq << ", nv " << m->nv << "; cimpc " << model.nq << ", "
                               << model.nv);
  CIMPC_CHECK_AS(LogicError, m->njnt == model.nbodies - 1 && m->nbody == model.nbodies,
              "MuJoCo has " << m->njnt << " joints and " << m->nbody << " bodies; cimpc "
                            << model.nbodies - 1 << " and " << model.nbodies);
  CIMPC_CHECK_AS(LogicError, m->nu == 0, "MuJoCo model has actuators");
  for (int k = 0; k < 3; ++k)
    CIMPC_CHECK_AS(LogicError, m->opt.gravity[k] == model.gravity[k], "gravity differs");

  // joints by name: type, addresses, body
  mj.q_index.assign(model.nq, -1);
  mj.v_index.assign(model.nv, -1);
  mj.body_index.assign(model.nbodies, 0);
  for (int b = 1; b < model.nbodies; ++b) {
    const std::string& name = model.joint_names[b];
    const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    CIMPC_CHECK_AS(LogicError, j >= 0, "MuJoCo has no joint '" << name << "'");
    const int expected = model.joint_type[b] == JointType::kFree       ? mjJNT_FREE
                         : model.joint_type[b] == JointType::kRevolute ? mjJNT_HINGE
                                                                       : mjJNT_SLIDE;
    CIMPC_CHECK_AS(LogicError, m->jnt_type[j] == expected, "joint '" << name << "' has another type in MuJoCo");
    for (int k = 0; k < model.nq_joint[b]; ++k) mj.q_index[model.idx_q[b] + k] = m->jnt_qposadr[j] + k;
    for (int k = 0; k < model.nv_joint[b]; ++k) mj.v_index[model.idx_v[b] + k] = m->jnt_dofadr[j] + k;
    mj.body_index[b] = m->jnt_bodyid[j];
  }

  // contact spheres: the unique sphere geom on the same body, same centre, same radius
  for (const auto& sphere : model.contact_spheres) {
    int found = -1;
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_type[g] != mjGEOM_SPHERE || m->geom_bodyid[g] != mj.body_index[sphere.body])
        continue;
      const Eigen::Vector3d p(m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2]);
      if ((p - sphere.p_BC).norm() < 1e-9 && std::abs(m->geom_size[3 * g] - sphere.radius) < 1e-12) {
        CIMPC_CHECK_AS(LogicError, found < 0, "two MuJoCo geoms match sphere '" << sphere.name << "'");
        found = g;
      }
    }
    CIMPC_CHECK_AS(LogicError, found >= 0, "no MuJoCo geom matches sphere '" << sphere.name << "'");
    mj.sphere_geom.push_back(found);
  }
  return mj;
}

}  // namespace cimpc::test
