#pragma once

// MuJoCo as the closed loop's physics engine (docs/simulator.md#mujoco). Needs MuJoCo 2.2
// (Debian libmujoco-dev): link the cimpc::mujoco CMake target, which also defines
// CIMPC_HAS_MUJOCO.
//
// The MuJoCo model is written as MJCF text from the cimpc Model the closed loop simulates
// (bodies, joints, inertias, contact spheres: so the scenario's mass errors carry over) plus
// the Environment as world geoms, and compiled from memory (a MuJoCo virtual file); nothing
// is kept by hand. After compiling, masses, the mass matrix and the sphere centres are
// checked against cimpc's own model.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "cimpc/algorithm/crba.hpp"
#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/contact/environment.hpp"
#include "cimpc/multibody/state_layout.hpp"
#include "cimpc/multibody/configuration.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/sim/simulator_interface.hpp"

namespace cimpc::sim {

namespace internal::mujoco {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

// MuJoCo reports fatal errors through mju_user_error and would otherwise exit the process.
inline void throw_on_error(const char* message) {
  throw SimulationError(std::string("MuJoCo: ") + message);
}

inline std::mutex& compile_mutex() {
  static std::mutex m;  // the XML parser keeps global state
  return m;
}

class XmlWriter {
 public:
  XmlWriter() { out_ << std::setprecision(17); }
  std::ostringstream& out() { return out_; }
  template <typename Vec>
  std::string vec(const Vec& x) {
    std::ostringstream s;
    s << std::setprecision(17);
    for (Eigen::Index i = 0; i < x.size(); ++i) s << (i ? " " : "") << x[i];
    return s.str();
  }
  std::string quat(const Eigen::Matrix3d& R) {
    const Eigen::Quaterniond Q(R);
    return vec(Eigen::Vector4d(Q.w(), Q.x(), Q.y(), Q.z()));
  }
  static std::string escape(const std::string& text) {
    std::string s;
    for (char c : text) {
      switch (c) {
        case '&': s += "&amp;"; break;
        case '<': s += "&lt;"; break;
        case '>': s += "&gt;"; break;
        case '"': s += "&quot;"; break;
        default: s += c;
      }
    }
    return s;
  }

 private:
  std::ostringstream out_;
};

/// The MJCF text of the robot in the environment. Bodies keep cimpc's depth-first order, so
/// MuJoCo body b is cimpc body b and the joints' qpos/qvel follow cimpc's joint order.
/// Actuator a drives the a-th non-free joint: force = ctrl + b0 + b1 q + b2 v, clamped to the
/// effort limit (the PD and feed-forward, set every step).
inline std::string mjcf(const Model& model, const Environment& env, const SimulatorParameters& p) {
  CIMPC_CHECK_AS(ConfigError, model.contact_boxes.empty(),
              "MuJoCo simulator: robot contact boxes are not supported (model has "
                  << model.contact_boxes.size() << "); use contact spheres");
  const MujocoParameters& mj = p.mujoco;
  XmlWriter w;
  auto& o = w.out();
  const std::string solref = w.vec(Eigen::Vector2d(mj.contact_time_constant, mj.contact_damping_ratio));
  Eigen::VectorXd solimp_values(5);
  solimp_values << mj.impedance_min, mj.impedance_max, mj.impedance_width, 0.5, 2.0;
  const std::string solimp = w.vec(solimp_values);
  const std::string friction = w.vec(Eigen::Vector3d(p.friction_coefficient, 0.0, 0.0));
  const std::string contact = "condim=\"3\" friction=\"" + friction + "\" solref=\"" + solref +
                              "\" solimp=\"" + solimp + "\"";
  o << "<mujoco model=\"" << XmlWriter::escape(model.name.empty() ? "cimpc" : model.name) << "\">\n"
    << "<compiler angle=\"radian\" inertiafromgeom=\"false\" boundmass=\"0\" boundinertia=\"0\""
       " balanceinertia=\"false\" settotalmass=\"-1\"/>\n"
    << "<option timestep=\"" << p.time_step / mj.substeps << "\" integrator=\"implicit\" cone=\""
    << (mj.elliptic_cone ? "elliptic" : "pyramidal") << "\" impratio=\"1\" gravity=\""
    << w.vec(model.gravity) << "\">\n  <flag frictionloss=\"disable\""
    << (mj.joint_limits ? "" : " limit=\"disable\"") << "/>\n</option>\n"
    << "<size nconmax=\"" << 4 * std::max<std::size_t>(model.contact_spheres.size(), 8)
    << "\" njmax=\"" << 16 * std::max<std::size_t>(model.contact_spheres.size(), 8) + 2 * model.nv
    << "\"/>\n<worldbody>\n";
  // the environment: world geoms that only touch robot geoms (contype 0, conaffinity 1)
  const std::string env_flags = "contype=\"0\" conaffinity=\"1\" " + contact;
  for (const auto& h : env.half_spaces)
    o << "<geom type=\"plane\" size=\"0 0 1\" pos=\""
      << w.vec(Eigen::Vector3d(h.h * h.n)) << "\" zaxis=\"" << w.vec(h.n) << "\" " << env_flags
      << "/>\n";
  for (const auto& b : env.boxes)
    o << "<geom type=\"box\" size=\"" << w.vec(b.half_extents) << "\" pos=\"" << w.vec(b.p_WO)
      << "\" quat=\"" << w.quat(b.R_WO) << "\" " << env_flags << "/>\n";
  for (const auto& s : env.spheres)
    o << "<geom type=\"sphere\" size=\"" << s.radius << "\" pos=\"" << w.vec(s.p_WO) << "\" "
      << env_flags << "/>\n";

  // the robot: spheres touch the environment only (contype 1, conaffinity 0)
  std::vector<std::vector<int>> spheres_of(static_cast<std::size_t>(model.nbodies));
  for (int s = 0; s < static_cast<int>(model.contact_spheres.size()); ++s)
    spheres_of[static_cast<std::size_t>(model.contact_spheres[s].body)].push_back(s);
  CIMPC_CHECK_AS(ConfigError, spheres_of[0].empty(), "MuJoCo simulator: a contact sphere on the world body");
  const auto write_body = [&](auto&& self, int b, int depth) -> void {
    const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
    const auto& X = model.X_PJ[b];
    o << indent << "<body name=\"" << XmlWriter::escape(model.body_names[b]) << "\" pos=\""
      << w.vec(X.p) << "\" quat=\"" << w.quat(X.R) << "\">\n";
    const auto& I = model.inertia[b];
    CIMPC_CHECK_AS(ConfigError, I.mass > 0, "MuJoCo simulator: body '" << model.body_names[b]
                                                       << "' has no mass; MuJoCo needs a mass on "
                                                          "every moving body");
    const auto& J = I.rotational;
    o << indent << "  <inertial pos=\"" << w.vec(I.com) << "\" mass=\"" << I.mass
      << "\" fullinertia=\""
      << w.vec((Eigen::VectorXd(6) << J(0, 0), J(1, 1), J(2, 2), J(0, 1), J(0, 2), J(1, 2)).finished())
      << "\"/>\n";
    const std::string jname = XmlWriter::escape(model.joint_names[b]);
    const int iv = model.idx_v[b], iq = model.idx_q[b];
    const double damping = p.joint_damping ? model.damping[iv] : 0.0;
    if (model.joint_type[b] == JointType::kFree) {
      CIMPC_CHECK_AS(ConfigError, X.p.norm() == 0 && X.R.isIdentity(0),
                  "MuJoCo simulator: the free joint '" << model.joint_names[b]
                                                       << "' must sit at the world origin");
      o << indent << "  <freejoint name=\"" << jname << "\"/>\n";
    } else {
      o << indent << "  <joint name=\"" << jname << "\" type=\""
        << (model.joint_type[b] == JointType::kRevolute ? "hinge" : "slide") << "\" axis=\""
        << w.vec(model.axis[b]) << "\" damping=\"" << damping << "\" armature=\"0\"";
      const double lo = model.lower_position_limit[iq], hi = model.upper_position_limit[iq];
      if (mj.joint_limits && std::isfinite(lo) && std::isfinite(hi))
        o << " limited=\"true\" range=\"" << lo << " " << hi << "\"";
      else
        o << " limited=\"false\"";
      o << "/>\n";
    }
    for (int s : spheres_of[static_cast<std::size_t>(b)]) {
      const auto& sphere = model.contact_spheres[static_cast<std::size_t>(s)];
      o << indent << "  <geom name=\"" << XmlWriter::escape(sphere.name) << "\" type=\"sphere\" size=\""
        << sphere.radius << "\" pos=\"" << w.vec(sphere.p_BC)
        << "\" contype=\"1\" conaffinity=\"0\" " << contact << "/>\n";
    }
    for (int c : model.children[b]) self(self, c, depth + 1);
    o << indent << "</body>\n";
  };
  for (int c : model.children[0]) write_body(write_body, c, 1);
  o << "</worldbody>\n<actuator>\n";
  for (int b = 1; b < model.nbodies; ++b) {
    if (model.joint_type[b] == JointType::kFree) continue;
    const double limit = model.effort_limit[model.idx_v[b]];
    o << "  <general joint=\"" << XmlWriter::escape(model.joint_names[b])
      << "\" gaintype=\"fixed\" gainprm=\"1\" biastype=\"affine\" biasprm=\"0 0 0\""
         " ctrllimited=\"false\"";
    if (p.torque_limits && std::isfinite(limit))
      o << " forcelimited=\"true\" forcerange=\"" << -limit << " " << limit << "\"";
    else
      o << " forcelimited=\"false\"";
    o << "/>\n";
  }
  o << "</actuator>\n</mujoco>\n";
  return o.str();
}

/// Compiles MJCF text from a MuJoCo virtual file. Throws SimulationError with MuJoCo's message.
inline mjModel* compile(const std::string& xml) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const char* name = "cimpc_model.xml";
  const int size = static_cast<int>(xml.size());
  CIMPC_CHECK_AS(Error, mj_makeEmptyFileVFS(vfs.get(), name, size) == 0, "MuJoCo: cannot make a virtual file");
  const int index = mj_findFileVFS(vfs.get(), name);
  CIMPC_CHECK_AS(Error, index >= 0, "MuJoCo: virtual file not found");
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = nullptr;
  {
    std::lock_guard<std::mutex> lock(compile_mutex());
    m = mj_loadXML(name, vfs.get(), error, sizeof(error));
  }
  if (m == nullptr) throw SimulationError(std::string("MuJoCo could not compile the model: ") + error);
  return m;
}

}  // namespace internal::mujoco

/// A SimulatorInterface on MuJoCo. Per control step (SimulatorParameters::time_step) it takes
/// MujocoParameters::substeps physics steps with MuJoCo's implicit-in-velocity integrator and
/// the PD as affine actuators, u = tau_ff + Kp (q_ref - q) + Kd (v_ref - v), clamped to the
/// effort limit; the Kd term and the joint damping are implicit in the integrator, which keeps
/// the light arm and ankle links stable at 1 kHz. Base rows of tau (pushes) go to qfrc_applied.
class MujocoSimulator final : public SimulatorInterface {
 public:
  MujocoSimulator(const Model& model, const Environment& environment, const SimulatorParameters& params)
      : model_(model), params_(params), data_(model_) {
    SimulatorParameters checked = params_;
    checked.engine = SimulatorEngine::kMujoco;
    checked.validate();
    environment.validate();
    static std::once_flag handler;
    std::call_once(handler, [] { mju_user_error = internal::mujoco::throw_on_error; });
    m_.reset(internal::mujoco::compile(internal::mujoco::mjcf(model_, environment, params_)));
    d_.reset(mj_makeData(m_.get()));
    CIMPC_CHECK_AS(Error, d_ != nullptr, "MuJoCo: mj_makeData failed");
    q_ = neutral(model_);
    v_ = Eigen::VectorXd::Zero(model_.nv);
    applied_ = Eigen::VectorXd::Zero(model_.nv);
    contacts_.resize(model_.contact_spheres.size());
    q_mj_.resize(model_.nq);
    v_mj_.resize(model_.nv);
    tau_base_.resize(model_.nv);
    tau_mj_.resize(model_.nv);
    map_model();
    check_against_cimpc();
    set_state(neutral(model_), Eigen::VectorXd::Zero(model_.nv), 0.0);
  }

  const Model& model() const override { return model_; }
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& v() const override { return v_; }
  double time() const override { return time_; }
  const std::vector<SphereContact>& contacts() const override { return contacts_; }
  const Eigen::VectorXd& applied_force() const override { return applied_; }
  const SimulatorParameters& parameters() const override { return params_; }
  const mjModel& mj_model() const { return *m_; }
  const mjData& mj_data() const { return *d_; }

  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t = 0.0) override {
    check_configuration(model_, q);
    check_vector<double>(v, model_.nv, "v");
    mj_resetData(m_.get(), d_.get());
    cimpc::q_to_mujoco(model_, q, q_mj_);
    cimpc::v_to_mujoco(model_, q, v, v_mj_);
    for (int i = 0; i < model_.nq; ++i) d_->qpos[i] = q_mj_[i];
    for (int i = 0; i < model_.nv; ++i) d_->qvel[i] = v_mj_[i];
    d_->time = t;
    q_ = q;
    v_ = v;
    time_ = t;
    mj_forward(m_.get(), d_.get());
  }

  using SimulatorInterface::step;
  void step(const Eigen::VectorXd& tau, const PdTarget* pd) override {
    check_vector<double>(tau, model_.nv, "tau");
    if (pd != nullptr) {
      check_configuration(model_, pd->q_ref, "q_ref");
      check_vector<double>(pd->v_ref, model_.nv, "v_ref");
      check_vector<double>(pd->kp, model_.nv, "kp");
      check_vector<double>(pd->kd, model_.nv, "kd");
    }
    // actuators: ctrl = tau_ff, bias b0 + b1 q + b2 v = Kp q_ref + Kd v_ref - Kp q - Kd v
    for (std::size_t a = 0; a < actuated_.size(); ++a) {
      const int iv = actuated_[a].v, iq = actuated_[a].q;
      const double kp = pd ? pd->kp[iv] : 0.0, kd = pd ? pd->kd[iv] : 0.0;
      d_->ctrl[a] = tau[iv];
      double* bias = m_->actuator_biasprm + a * mjNBIAS;
      bias[0] = pd ? kp * pd->q_ref[iq] + kd * pd->v_ref[iv] : 0.0;
      bias[1] = -kp;
      bias[2] = -kd;
    }
    // the rest of tau (base rows: pushes) as an applied generalized force
    tau_base_ = tau;
    for (const auto& a : actuated_) tau_base_[a.v] = 0.0;
    const int ns = static_cast<int>(contacts_.size());
    for (auto& c : contacts_) c = SphereContact();
    const int substeps = params_.mujoco.substeps;
    for (int k = 0; k < substeps; ++k) {
      cimpc::tau_to_mujoco(model_, q_, tau_base_, tau_mj_);
      for (int i = 0; i < model_.nv; ++i) d_->qfrc_applied[i] = tau_mj_[i];
      const int bad_before = warnings();
      mj_step(m_.get(), d_.get());
      if (warnings() != bad_before) throw SimulationError(warning_message());
      read_state();
      accumulate_contacts(k + 1 == substeps, 1.0 / substeps);
    }
    time_ += params_.time_step;
    for (int s = 0; s < ns; ++s) {
      auto& c = contacts_[static_cast<std::size_t>(s)];
      if (c.active && c.phi < -params_.max_penetration) {
        std::ostringstream msg;
        msg << "simulator: sphere '" << model_.contact_spheres[static_cast<std::size_t>(s)].name
            << "' penetrates " << -c.phi << " m at t = " << time_ << " s (limit "
            << params_.max_penetration << " m): the contact is too soft or the robot fell through";
        throw SimulationError(msg.str());
      }
    }
    // applied generalized force of the last physics step: actuators and the base rows
    applied_ = tau_base_;
    for (std::size_t a = 0; a < actuated_.size(); ++a) applied_[actuated_[a].v] = d_->actuator_force[a];
  }

 private:
  struct Actuated {
    int q, v;  // cimpc indices of the joint's coordinate
  };

  void map_model() {
    const mjModel& m = *m_;
    CIMPC_CHECK_AS(LogicError, m.nq == model_.nq && m.nv == model_.nv && m.nbody == model_.nbodies,
                "MuJoCo compiled nq " << m.nq << ", nv " << m.nv << ", " << m.nbody
                                      << " bodies; cimpc has " << model_.nq << ", " << model_.nv
                                      << ", " << model_.nbodies);
    for (int b = 1; b < model_.nbodies; ++b) {
      const int j = b - 1;  // one joint per body, in body order
      CIMPC_CHECK_AS(LogicError, m.jnt_bodyid[j] == b && m.jnt_qposadr[j] == model_.idx_q[b] &&
                      m.jnt_dofadr[j] == model_.idx_v[b],
                  "MuJoCo numbers joint '" << model_.joint_names[b] << "' differently");
      if (model_.joint_type[b] != JointType::kFree)
        actuated_.push_back(Actuated{model_.idx_q[b], model_.idx_v[b]});
    }
    CIMPC_CHECK_AS(LogicError, m.nu == static_cast<int>(actuated_.size()), "MuJoCo has " << m.nu << " actuators");
    sphere_of_geom_.assign(static_cast<std::size_t>(m.ngeom), -1);
    for (int s = 0; s < static_cast<int>(model_.contact_spheres.size()); ++s) {
      const int g = mj_name2id(m_.get(), mjOBJ_GEOM, model_.contact_spheres[s].name.c_str());
      CIMPC_CHECK_AS(LogicError, g >= 0, "MuJoCo has no geom for sphere '" << model_.contact_spheres[s].name << "'");
      sphere_of_geom_[static_cast<std::size_t>(g)] = s;
    }
  }

  // Start-up check: the compiled model is cimpc's (masses, M(q), sphere centres at one
  // configuration away from every symmetry).
  void check_against_cimpc() {
    const mjModel& m = *m_;
    for (int b = 1; b < model_.nbodies; ++b) {
      const double mass = model_.inertia[b].mass;
      CIMPC_CHECK_AS(LogicError, std::abs(m.body_mass[b] - mass) <= 1e-12 * std::max(1.0, mass),
                  "MuJoCo mass of '" << model_.body_names[b] << "' is " << m.body_mass[b]
                                     << " kg, cimpc's " << mass << " kg");
    }
    Eigen::VectorXd q = neutral(model_);
    Eigen::VectorXd dq(model_.nv);
    for (int i = 0; i < model_.nv; ++i) dq[i] = 0.3 * std::sin(1.0 + 2.7 * i);
    q = integrate(model_, q, dq);
    set_state(q, Eigen::VectorXd::Zero(model_.nv));
    Eigen::MatrixXd M_mj(model_.nv, model_.nv), M(model_.nv, model_.nv);
    mj_fullM(m_.get(), M_mj.data(), d_->qM);  // symmetric: row/column order does not matter
    cimpc::mass_matrix_from_mujoco(model_, q_mj_, M_mj, M);
    crba(model_, data_, q);
    const double scale = std::max(1.0, data_.M.cwiseAbs().maxCoeff());
    const double error = (M - data_.M).cwiseAbs().maxCoeff();
    CIMPC_CHECK_AS(LogicError, error <= 1e-9 * scale, "MuJoCo's mass matrix differs from cimpc's by " << error);
    forward_kinematics(model_, data_, q);
    for (int g = 0; g < m.ngeom; ++g) {
      const int s = sphere_of_geom_[static_cast<std::size_t>(g)];
      if (s < 0) continue;
      const auto& sphere = model_.contact_spheres[static_cast<std::size_t>(s)];
      const Eigen::Vector3d c = data_.X_WB[sphere.body].act_point(sphere.p_BC);
      const Eigen::Vector3d c_mj(d_->geom_xpos[3 * g], d_->geom_xpos[3 * g + 1], d_->geom_xpos[3 * g + 2]);
      CIMPC_CHECK_AS(LogicError, (c - c_mj).norm() <= 1e-9,
                  "MuJoCo places sphere '" << sphere.name << "' " << (c - c_mj).norm() << " m away");
    }
  }

  int warnings() const {
    return d_->warning[mjWARN_BADQACC].number + d_->warning[mjWARN_BADQPOS].number +
           d_->warning[mjWARN_BADQVEL].number + d_->warning[mjWARN_CONTACTFULL].number +
           d_->warning[mjWARN_CNSTRFULL].number;
  }

  std::string warning_message() const {
    std::ostringstream msg;
    msg << "simulator (MuJoCo): ";
    if (d_->warning[mjWARN_CONTACTFULL].number || d_->warning[mjWARN_CNSTRFULL].number)
      msg << "too many contacts or constraints";
    else
      msg << "the state became non-finite";
    msg << " at t = " << time_ << " s";
    return msg.str();
  }

  void read_state() {
    for (int i = 0; i < model_.nq; ++i) q_mj_[i] = d_->qpos[i];
    for (int i = 0; i < model_.nv; ++i) v_mj_[i] = d_->qvel[i];
    cimpc::q_from_mujoco(model_, q_mj_, q_);
    cimpc::v_from_mujoco(model_, q_mj_, v_mj_, v_);
    if (!cimpc::all_finite(q_) || !cimpc::all_finite(v_)) {
      std::ostringstream msg;
      msg << "simulator (MuJoCo): state became non-finite at t = " << time_ << " s";
      throw SimulationError(msg.str());
    }
  }

  // The contacts of the physics step just taken (MuJoCo found them at its start): forces
  // averaged over the control step, distance and points of the last physics step.
  // (step() cleared contacts_ before the first physics step)
  void accumulate_contacts(bool last, double weight) {
    for (int i = 0; i < d_->ncon; ++i) {
      const mjContact& con = d_->contact[i];
      int s = sphere_of_geom_[static_cast<std::size_t>(con.geom2)];
      double sign = 1.0;  // the force acts on geom2 along the normal, which points 1 -> 2
      if (s < 0) {
        s = sphere_of_geom_[static_cast<std::size_t>(con.geom1)];
        sign = -1.0;
      }
      if (s < 0) continue;
      mjtNum local[6];
      mj_contactForce(m_.get(), d_.get(), i, local);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> frame(con.frame);
      const Eigen::Vector3d f = frame.transpose() * Eigen::Vector3d(local[0], local[1], local[2]);
      SphereContact& c = contacts_[static_cast<std::size_t>(s)];
      c.force_W += weight * sign * f;
      c.normal_force += weight * local[0];
      if (last && con.dist <= 0) {
        c.active = true;
        if (con.dist < c.phi) {
          c.phi = con.dist;
          c.point_W = Eigen::Vector3d(con.pos[0], con.pos[1], con.pos[2]);
        }
      }
    }
  }

  Model model_;
  SimulatorParameters params_;
  Data data_;
  std::unique_ptr<mjModel, internal::mujoco::ModelDeleter> m_;
  std::unique_ptr<mjData, internal::mujoco::DataDeleter> d_;
  std::vector<Actuated> actuated_;
  std::vector<int> sphere_of_geom_;
  Eigen::VectorXd q_, v_, applied_, q_mj_, v_mj_, tau_base_, tau_mj_;
  double time_ = 0.0;
  std::vector<SphereContact> contacts_;
};

}  // namespace cimpc::sim
