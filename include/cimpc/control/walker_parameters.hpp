#pragma once

// The settings of a walking run: which controller, its MPC, the joint PD, the reference
// generator and the simulator (WalkerParameters::defaults() = examples/achilles/walker.yaml).

#include <string>
#include <Eigen/Core>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/hlip/reference_generator.hpp"
#include "cimpc/idto/solver_parameters.hpp"
#include "cimpc/multibody/biped_description.hpp"
#include "cimpc/multibody/model.hpp"
#include "cimpc/sim/simulator_interface.hpp"

namespace cimpc::control {

/// Which controller closes the loop (docs/walker.md#controllers).
enum class ControllerKind {
  kHlip,      ///< HLIP-only baseline: the reference of knot 0 tracked by joint PD, no feed-forward
  kProposed,  ///< HLIP reference blended with standing, tracked by the CI-MPC (IDTO) at 50 Hz
  kMpc,       ///< CI-MPC only: the standing reference with the base moving at the command
};

inline ControllerKind parse_controller(const std::string& name) {
  if (name == "hlip") return ControllerKind::kHlip;
  if (name == "proposed") return ControllerKind::kProposed;
  if (name == "mpc") return ControllerKind::kMpc;
  throw ConfigError("unknown controller '" + excerpt(name) + "' (expected hlip, proposed or mpc)");
}

/// The CI-MPC set-up (docs/walker.md#controllers; weights of the paper's Table III).
struct MpcParameters {
  int num_steps = 25;            ///< N (the issue's and the paper table's value; as coded 20)
  double time_step = 0.05;       ///< [s]
  int iterations = 3;            ///< per solve
  double replan_period = 0.02;   ///< [s] of simulated time (50 Hz)
  idto::SolverParameters solver;
  Eigen::VectorXd Qq, Qv, R, Qf_q, Qf_v;  ///< size nv each
  /// the paper's terminal weights are the running ones scaled: Qf_q = s_q Qq, Qf_v = s_v Qv
  double terminal_q_scaling = 10.0, terminal_v_scaling = 10.0;

  static MpcParameters paper_defaults() {
    MpcParameters m;
    m.solver.max_iterations = m.iterations;
    m.solver.trust_region_initial = 10.0;
    m.solver.trust_region_max = 1e5;
    m.solver.scaling = true;
    m.solver.equality_constraints = false;  // base forces are only penalized (R = 100)
    m.solver.contact.stiffness = 2000.0;
    m.solver.contact.smoothing = 0.008;
    m.solver.contact.dissipation_velocity = 0.1;
    m.solver.contact.friction_coefficient = 0.5;
    m.solver.contact.stiction_velocity = 0.5;
    m.Qq = Eigen::VectorXd::Zero(24);
    m.Qv = Eigen::VectorXd::Zero(24);
    m.R = Eigen::VectorXd::Zero(24);
    // base: the quaternion weight 4 acts on the rotation vector as 4 / 4 (|dQ|^2 = |theta|^2 / 4)
    m.Qq.head<3>().setConstant(1.0);
    m.Qv.head<3>().setConstant(0.4);
    m.Qq.segment<3>(3).setConstant(1.0);
    m.Qv.segment<3>(3).setConstant(0.1);
    m.R.head<6>().setConstant(100.0);
    const double leg_q[5] = {0.4, 0.4, 0.4, 0.3, 0.8}, leg_v[5] = {0.03, 0.03, 0.03, 0.03, 0.08};
    const double leg_r[5] = {0.001, 0.001, 0.001, 0.001, 0.0005};
    const double arm_q[4] = {0.1, 0.1, 0.01, 0.01}, arm_v[4] = {0.01, 0.01, 0.001, 0.003};
    for (int side = 0; side < 2; ++side) {
      const int leg = 6 + 9 * side;
      for (int j = 0; j < 5; ++j) {
        m.Qq[leg + j] = leg_q[j];
        m.Qv[leg + j] = leg_v[j];
        m.R[leg + j] = leg_r[j];
      }
      for (int j = 0; j < 4; ++j) {
        m.Qq[leg + 5 + j] = arm_q[j];
        m.Qv[leg + 5 + j] = arm_v[j];
        m.R[leg + 5 + j] = 0.005;
      }
    }
    m.Qf_q = m.terminal_q_scaling * m.Qq;
    m.Qf_v = m.terminal_v_scaling * m.Qv;
    return m;
  }
};

/// Settings of the closed loop on Achilles (defaults: paper-config.yaml, written here).
struct WalkerParameters {
  sim::SimulatorParameters simulator;
  /// joint PD gains per velocity index (docs/walker.md#controllers)
  Eigen::VectorXd kp, kd;
  Eigen::VectorXd q_standing;  ///< q0, size 25
  hlip::ReferenceGeneratorParameters reference;
  hlip::GaitParameters gait;
  MpcParameters mpc = MpcParameters::paper_defaults();
  /// Footholds, torso and base of the MPC's reference follow the yaw-rate command
  /// (hlip::Hlip3dParameters::plan_turns with BaseReferenceMode::kTurning). Off gives the
  /// paper's code: scripted base, turning left to the MPC alone (it then barely turns).
  bool plan_turns = true;
  /// [1/s] heading hold: the controller is given w_z + k (psi_cmd - psi), psi_cmd the integral
  /// of the commanded yaw rate, so that heading errors (a turn that lags) do not accumulate.
  /// 0 passes the yaw-rate command through unchanged.
  double heading_gain = 1.0;
  double fall_height = 0.1;       ///< [m] the run is a fall when the torso origin goes below
  double log_period = 0.01;       ///< [s] between log rows

  static WalkerParameters paper_defaults() {
    WalkerParameters p;
    p.kp = Eigen::VectorXd::Zero(24);
    p.kd = Eigen::VectorXd::Zero(24);
    const double leg_kp[5] = {800, 800, 800, 900, 150}, leg_kd[5] = {10, 10, 10, 10, 1};
    const double arm_kp = 100, arm_kd = 5;
    for (int side = 0; side < 2; ++side) {
      const int leg = 6 + 9 * side;
      for (int j = 0; j < 5; ++j) {
        p.kp[leg + j] = leg_kp[j];
        p.kd[leg + j] = leg_kd[j];
      }
      for (int j = 0; j < 4; ++j) {
        p.kp[leg + 5 + j] = arm_kp;
        p.kd[leg + 5 + j] = arm_kd;
      }
    }
    p.q_standing.resize(25);
    p.q_standing << 1.0, -0.0, 0.0031, -0.0, 0.0, 0.0, 0.9501, 0.0, -0.0002, -0.4752, 1.0012,
        -0.5245, 0.0001, 0.0, 0.0, 0.0, -0.0, 0.0002, -0.4752, 1.0012, -0.5245, 0.0001, 0.0, 0.0,
        0.0;
    p.q_standing.head<4>().normalize();
    // the HLIP-only baseline re-plans every simulator step over 3 knots 5 ms apart (§12)
    p.reference.options.num_intervals = 2;
    p.reference.options.dt = 0.005;
    p.reference.options.alpha_override = 1.0;
    return p;
  }

  /// cimpc's defaults, the values of examples/achilles/walker.yaml: the paper's with the
  /// changes of docs/walker.md#changelog, chosen on the tuning draws of the experiment runner
  /// (docs/experiments.md#tuning). examples/achilles/paper.yaml restores the paper's values.
  static WalkerParameters defaults() {
    WalkerParameters p = paper_defaults();
    MpcParameters& m = p.mpc;
    // knots 0.02 s apart (0.5 s horizon): a recovery step's contact timing is resolved
    m.time_step = 0.02;
    m.Qq.head<3>().setConstant(2.5);  // base orientation (rotation vector): an upright torso
    m.Qv.head<3>().setConstant(1.0);  // base angular velocity
    for (const int leg : {6, 15}) {   // hip yaw and ankle pitch of each leg
      m.Qq[leg] = 0.2;
      m.Qq[leg + 4] = 0.3;
      m.Qv[leg + 4] = 0.05;
      m.R[leg + 4] = 0.003;
    }
    m.Qf_q = m.terminal_q_scaling * m.Qq;
    m.Qf_v = m.terminal_v_scaling * m.Qv;
    m.solver.contact.smoothing = 0.005;
    p.reference.hlip.swing.apex_height = 0.06;  // [m]
    // alpha = 1/2 tanh(rho1 (phi - rho2)) + 1/2: the HLIP reference from a smaller command
    // (walking backward at 0.3 m/s starts), still alpha(0) < 0.01 at rest
    p.reference.blend.rho1 = 10.0;
    p.reference.blend.rho2 = 0.3;
    return p;
  }
};

/// Whether the controllers can drive a robot of this description: until they read the
/// description, they are written for Achilles' layout, with the legs' joints at
/// v = 6..10 and 15..19, the arms' at 11..14 and 20..23 (nq = 25, nv = 24), feet at the frames
/// "left_foot" and "right_foot", and the metrics reading each sphere's side and role from its
/// name ("left*", "*heel*", "*toe*", otherwise a hand). A URDF whose joints are reordered, or
/// whose elbow is prismatic, is a named error here instead of a robot falling at t = 0.
/// @param description resolved against model (resolve_biped)
/// @throws ConfigError naming the first mismatch
inline void check_walker_layout(const Model& model, const BipedDescription& description) {
  const auto fail = [&](const std::string& what) {
    throw ConfigError("the walking controllers need Achilles' joint layout (legs at v 6-10 and 15-19, arms at "
                      "11-14 and 20-23): " + what);
  };
  if (model.nq != 25 || model.nv != 24)
    fail("the model has nq = " + std::to_string(model.nq) + ", nv = " + std::to_string(model.nv) +
         ", expected 25 and 24");
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const BipedSideDescription& d = description.side(side);
    const int first = 6 + 9 * static_cast<int>(side);
    const auto check = [&](const std::vector<std::string>& joints, const std::vector<int>& v, int start,
                           int count, const char* limb) {
      if (static_cast<int>(joints.size()) != count)
        fail(std::string(side_name(side)) + " " + limb + ": " + std::to_string(joints.size()) + " joints, expected " +
             std::to_string(count));
      for (int k = 0; k < count; ++k)
        if (v[static_cast<std::size_t>(k)] != start + k)
          fail("joint '" + joints[static_cast<std::size_t>(k)] + "' is at v " + std::to_string(v[static_cast<std::size_t>(k)]) +
               ", expected " + std::to_string(start + k) + " (are the URDF's joints in another order?)");
    };
    check(d.leg_joints, d.leg_v, first, 5, "leg");
    check(d.arm_joints, d.arm_v, first + 5, 4, "arm");
    const std::string foot = std::string(side_name(side)) + "_foot";
    if (d.foot_frame != foot) fail(std::string(side_name(side)) + " foot frame '" + d.foot_frame + "', expected '" + foot + "'");
  }
  for (const SphereRoleEntry& e : description.spheres) {
    const bool left = e.sphere.rfind("left", 0) == 0;
    const SphereRole by_name = e.sphere.find("heel") != std::string::npos  ? SphereRole::kHeel
                               : e.sphere.find("toe") != std::string::npos ? SphereRole::kToe
                                                                           : SphereRole::kHand;
    if (left != (e.side == Side::kLeft) || by_name != e.role)
      fail("contact sphere '" + e.sphere + "' is described as " + side_name(e.side) + " " + sphere_role_name(e.role) +
           ", but the metrics read " + (left ? "left " : "right ") + sphere_role_name(by_name) + " from its name");
  }
}

}  // namespace cimpc::control
