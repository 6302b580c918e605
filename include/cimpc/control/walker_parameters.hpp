#pragma once

// The settings of a walking run: which controller, its MPC, the joint PD, the reference
// generator and the simulator (WalkerParameters::defaults(): docs/walker.md#settings-files).
// Per-joint settings are written by role (JointValues), so they fit any biped.

#include <cmath>
#include <string>
#include <vector>
#include <Eigen/Core>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/hlip/conventions.hpp"
#include "cimpc/hlip/reference_generator.hpp"
#include "cimpc/idto/solver_parameters.hpp"
#include "cimpc/control/joint_settings.hpp"
#include "cimpc/control/state_estimator.hpp"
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

/// When a foot counts as resting on ground the MPC's environment lacks, and the patch put under it.
struct FootholdPatchParameters {
  bool enabled = false;
  double min_height = 0.005;  ///< [m] every sphere of the foot at least this far above the known environment
  double max_height = 0.10;   ///< [m] its lowest sphere at most this far: higher is a foot in the air
  double max_speed = 0.3;     ///< [m/s] every sphere of the foot slower than this (a foot rocking on a bump: 0.05-0.3)
  double half_size = 0.03;    ///< [m] half side of the square patch under each sphere

  /// @throws ConfigError naming the first value out of range (keys as in walker.yaml)
  void validate() const {
    const auto check = [](bool ok, const char* what) {
      if (!ok) throw ConfigError(std::string("mpc.foothold_patches: ") + what);
    };
    check(std::isfinite(min_height) && min_height >= 0, "min_height must be finite and >= 0");
    check(std::isfinite(max_height) && max_height > min_height && max_height <= 1.0,
          "max_height must be in (min_height, 1] m");
    check(std::isfinite(max_speed) && max_speed > 0 && max_speed <= 10, "max_speed must be in (0, 10] m/s");
    check(std::isfinite(half_size) && half_size > 0 && half_size <= 0.5, "half_size must be in (0, 0.5] m");
  }
};

/// The CI-MPC set-up (docs/method/hlip.md#mpc-set-up; weights of the paper's Table III).
struct MpcParameters {
  int num_steps = 25;            ///< N (the paper table's value; its code has 20)
  double time_step = 0.05;       ///< [s] between knots (the first fine_steps intervals when coarse_stride > 1)
  /// Knots spaced unevenly (docs/walker.md#uneven-knots): the first fine_steps intervals are
  /// time_step long and the remaining N - fine_steps are coarse_stride time_steps long, so that
  /// the horizon reaches further at the same N. The reference is built on the time_step grid
  /// and read at the knots. coarse_stride 1 (the default): every interval is time_step.
  int coarse_stride = 1;
  int fine_steps = 0;  ///< 0..N, used when coarse_stride > 1

  bool uneven() const { return coarse_stride > 1 && fine_steps < num_steps; }
  /// @throws ConfigError naming the knot setting out of range (keys as in walker.yaml)
  void validate_knots() const {
    if (num_steps < 1) throw ConfigError("mpc.num_steps must be >= 1, got " + std::to_string(num_steps));
    if (!(std::isfinite(time_step) && time_step > 0)) throw ConfigError("mpc.time_step must be finite and > 0");
    // the YAML reader's ranges: the reference grid stays below 10 N + 1 knots
    if (coarse_stride < 1 || coarse_stride > 10)
      throw ConfigError("mpc.coarse_stride must be in [1, 10], got " + std::to_string(coarse_stride));
    if (fine_steps < 0 || fine_steps > num_steps)
      throw ConfigError("mpc.fine_steps must be in [0, num_steps = " + std::to_string(num_steps) + "], got " +
                        std::to_string(fine_steps));
  }
  /// out[k] = grid[grid_index(k)], k = 0..N: a reference on the time_step grid read at the knots.
  /// @throws DimensionError unless grid has grid_intervals() + 1 entries
  void sample_at_knots(const std::vector<Eigen::VectorXd>& grid, std::vector<Eigen::VectorXd>& out) const {
    CIMPC_CHECK_SIZE(grid.size(), grid_intervals() + 1, "the reference on the time_step grid");
    out.resize(static_cast<std::size_t>(num_steps) + 1);
    for (int k = 0; k <= num_steps; ++k) out[k] = grid[grid_index(k)];
  }
  /// Index on the time_step grid of knot k (k itself on an even grid).
  int grid_index(int k) const { return k <= fine_steps || !uneven() ? k : fine_steps + (k - fine_steps) * coarse_stride; }
  /// Intervals of the reference's time_step grid spanned by the horizon.
  int grid_intervals() const { return grid_index(num_steps); }
  /// h_1..h_N for idto::ProblemDefinition::time_steps: empty on an even grid.
  std::vector<double> intervals() const {
    std::vector<double> h;
    if (!uneven()) return h;
    for (int k = 1; k <= num_steps; ++k) h.push_back(double(grid_index(k) - grid_index(k - 1)) * time_step);
    return h;
  }
  /// Time of each knot since knot 0 [s], N + 1 entries.
  std::vector<double> knot_times() const {
    std::vector<double> t(static_cast<std::size_t>(num_steps) + 1);
    for (int k = 0; k <= num_steps; ++k) t[k] = double(grid_index(k)) * time_step;
    return t;
  }
  double replan_period = 0.02;   ///< [s] of simulated time (50 Hz)
  /// solver.max_iterations: the Gauss-Newton iterations per replan (walker YAML: mpc.iterations)
  idto::SolverParameters solver;
  /// running weights on q (base rotation vector, base position, joints), v and tau, by role
  JointValues Qq, Qv, R;
  /// the paper's terminal weights are the running ones scaled: Qf_q = s_q Qq, Qf_v = s_v Qv
  double terminal_q_scaling = 10.0, terminal_v_scaling = 10.0;
  /// the ground under a resting foot that the MPC's environment lacks (FootholdPatches)
  FootholdPatchParameters foothold_patches;

  static MpcParameters paper_defaults() {
    MpcParameters m;
    m.solver.max_iterations = 3;  // per replan (paper Table I)
    m.solver.trust_region_initial = 10.0;
    m.solver.trust_region_max = 1e5;
    m.solver.scaling = true;
    m.solver.equality_constraints = false;  // base forces are only penalized (R = 100)
    m.solver.contact.stiffness = 2000.0;
    m.solver.contact.smoothing = 0.008;
    m.solver.contact.dissipation_velocity = 0.1;
    m.solver.contact.friction_coefficient = 0.5;
    m.solver.contact.stiction_velocity = 0.5;
    // base: the quaternion weight 4 acts on the rotation vector as 4 / 4 (|dQ|^2 = |theta|^2 / 4)
    m.Qq.base_rotation.setConstant(1.0);
    m.Qv.base_rotation.setConstant(0.4);
    m.Qq.base_position.setConstant(1.0);
    m.Qv.base_position.setConstant(0.1);
    m.R.base_rotation.setConstant(100.0);
    m.R.base_position.setConstant(100.0);
    // hip yaw, roll, pitch, knee, ankle pitch; ankle roll (not in the paper's robot: cimpc's,
    // as its ankle pitch) for six-joint legs
    m.Qq.legs = {0.4, 0.4, 0.4, 0.3, 0.8, 0.3};
    m.Qv.legs = {0.03, 0.03, 0.03, 0.03, 0.08, 0.05};
    m.R.legs = {0.001, 0.001, 0.001, 0.001, 0.0005, 0.003};
    // shoulder pitch, roll, yaw, elbow
    m.Qq.arms = {0.1, 0.1, 0.01, 0.01};
    m.Qv.arms = {0.01, 0.01, 0.001, 0.003};
    m.R.arms = {0.005};
    return m;
  }

  /// The weights of the optimizer for a robot (sizes nv), terminal ones included.
  struct Weights {
    Eigen::VectorXd Qq, Qv, R, Qf_q, Qf_v;
  };
  Weights weights(const Model& model, const BipedDescription& description) const {
    Weights w;
    w.Qq = Qq.resolve(model, description, "mpc.Qq");
    w.Qv = Qv.resolve(model, description, "mpc.Qv");
    w.R = R.resolve(model, description, "mpc.R");
    w.Qf_q = terminal_q_scaling * w.Qq;
    w.Qf_v = terminal_v_scaling * w.Qv;
    return w;
  }
};

/// The robot a settings file is written for (docs/walker.md#robots-of-other-sizes); a robot of
/// another size gets the settings scaled by dynamic similarity (control/similarity.hpp). Zero
/// leg length: the settings are used as written.
struct ReferenceRobot {
  double leg_length = 0.0;  ///< [m] thigh + shank
  double mass = 0.0;        ///< [kg] total

  bool is_set() const { return leg_length > 0.0; }
};

/// Settings of the closed loop on a biped (docs/walker.md#settings-files). The robot itself (its
/// standing configuration, leg geometry, layout) comes from its description (control::Biped).
struct WalkerParameters {
  /// the robot these settings are written for: the one cimpc's defaults were tuned on, 0.55 m
  /// legs and 22.236 kg (the example biped)
  ReferenceRobot reference_robot{0.55, 22.23614};
  sim::SimulatorParameters simulator;
  /// joint PD gains by role (docs/walker.md#controllers)
  JointValues kp, kd;
  hlip::ReferenceGeneratorParameters reference;
  hlip::GaitParameters gait;
  /// the switches between the paper's code and its alternatives, all in one place
  /// (docs/method/hlip.md#as-coded-switches); both controllers take them from here
  hlip::Conventions conventions = hlip::Conventions::cimpc_default();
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
  /// between the measurement and the controllers (docs/walker.md#state-estimator); off by default
  StateEstimatorParameters estimator;

  static WalkerParameters paper_defaults() {
    WalkerParameters p;
    p.kp.legs = {800, 800, 800, 900, 150, 150};  // the last: ankle roll, for six-joint legs
    p.kd.legs = {10, 10, 10, 10, 1, 1};
    p.kp.arms = {100};
    p.kd.arms = {5};
    // the HLIP-only baseline re-plans every simulator step over 3 knots 5 ms apart
    // (docs/method/hlip.md#hlip-only)
    p.reference.options.num_intervals = 2;
    p.reference.options.dt = 0.005;
    p.reference.options.alpha_override = 1.0;
    return p;
  }

  /// cimpc's defaults, the values of the example's walker.yaml: the paper's with the changes of
  /// docs/walker.md#changelog, chosen on the tuning draws of the experiment runner
  /// (docs/experiments.md#tuning). paper.yaml next to it restores the paper's values.
  static WalkerParameters defaults() {
    WalkerParameters p = paper_defaults();
    MpcParameters& m = p.mpc;
    // knots 0.02 s apart (0.5 s horizon): a recovery step's contact timing is resolved
    m.time_step = 0.02;
    m.Qq.base_rotation.setConstant(2.5);  // base orientation (rotation vector): an upright torso
    m.Qv.base_rotation.setConstant(1.0);  // base angular velocity
    m.Qq.legs[0] = 0.2;                   // hip yaw
    m.Qq.legs[4] = 0.3;                   // ankle pitch
    m.Qv.legs[4] = 0.05;
    m.R.legs[4] = 0.003;
    m.solver.contact.smoothing = 0.005;
    p.reference.hlip.swing.apex_height = 0.06;  // [m]
    // alpha = 1/2 tanh(rho1 (phi - rho2)) + 1/2: the HLIP reference from a smaller command
    // (walking backward at 0.3 m/s starts), still alpha(0) < 0.01 at rest
    p.reference.blend.rho1 = 10.0;
    p.reference.blend.rho2 = 0.3;
    return p;
  }
};

}  // namespace cimpc::control
