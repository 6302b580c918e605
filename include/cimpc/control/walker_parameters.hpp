#pragma once

// The settings of a walking run: which controller, its MPC, the joint PD, the reference
// generator and the simulator (WalkerParameters::defaults(): docs/walker.md#settings-files).
// Per-joint settings are written by role (JointValues), so they fit any biped.

#include <cmath>
#include <numbers>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>
#include <Eigen/Core>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/setting_range.hpp"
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

  /// Visits every numeric setting with its range, f(key, value, range), keys as in walker.yaml's
  /// mpc.foothold_patches (Self: the struct, const or not).
  template <class Self, class F>
  static void for_each_range(Self& s, F&& f) {
    f("min_height", s.min_height, SettingRange{0, 0.5});
    f("max_height", s.max_height, SettingRange{0, 1, true});
    f("max_speed", s.max_speed, SettingRange{0, 10, true});
    f("half_size", s.half_size, SettingRange{0, 0.5, true});
  }
  /// @throws ConfigError naming the first value out of range (keys as in walker.yaml)
  void validate() const {
    for_each_range(*this, [](const char* key, double value, const SettingRange& range) {
      range.check(std::string("mpc.foothold_patches.") + key, value);
    });
    if (!(max_height > min_height)) throw ConfigError("mpc.foothold_patches.max_height must be above min_height");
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
  /// Visits every setting with its range, f(key, value, range), keys as in walker.yaml's mpc
  /// block; value is a double, an int or JointValues (Self: the struct, const or not). The
  /// foothold patches and the solver have their own lists.
  template <class Self, class F>
  static void for_each_range(Self& m, F&& f) {
    // a replan's time and memory grow with N and the iterations: 200 knots (4x the paper's 25
    // ... 50) and 50 iterations bound one replan to about 0.3 s on one core
    f("num_steps", m.num_steps, SettingRange{1, 200});
    f("time_step", m.time_step, SettingRange{0, 1, true});
    // uneven knots: the reference grid has fine_steps + (N - fine_steps) coarse_stride
    // intervals, at most 2000 (10x the largest N)
    f("coarse_stride", m.coarse_stride, SettingRange{1, 10});
    f("fine_steps", m.fine_steps, SettingRange{0, double(m.num_steps)});
    f("iterations", m.solver.max_iterations, SettingRange{1, 50});
    f("replan_period", m.replan_period, SettingRange{0, 10, true});
    f("cost_decay_time", m.cost_decay_time, SettingRange{0, 100});
    f("Qq", m.Qq, SettingRange{0, 1e9});
    f("Qv", m.Qv, SettingRange{0, 1e9});
    f("R", m.R, SettingRange{0, 1e9});
    // the paper's terminal weights are the running ones scaled (MPC.Qf_q_scaling)
    f("Qf_q_scaling", m.terminal_q_scaling, SettingRange{0, 1e6});
    f("Qf_v_scaling", m.terminal_v_scaling, SettingRange{0, 1e6});
  }
  /// @throws ConfigError naming the first setting out of range (keys as in walker.yaml:
  ///         "mpc.coarse_stride must be in [1, 10], got 11"), the solver's included
  void validate() const;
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
  /// [s] the running cost of knot k is discounted by exp(-t_k / tau) (0: not discounted), so a
  /// long horizon informs the plan without outweighing the next steps
  double cost_decay_time = 0.0;
  /// s_0..s_{N-1} for idto::ProblemDefinition::running_weights: empty when not discounted.
  std::vector<double> running_weights() const {
    std::vector<double> s;
    if (!(cost_decay_time > 0)) return s;
    const std::vector<double> t = knot_times();
    for (int k = 0; k < num_steps; ++k) s.push_back(std::exp(-t[k] / cost_decay_time));
    return s;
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
  /// between the measurement and the controllers (docs/walker.md#state-estimator); off in the
  /// paper's values, on in cimpc's defaults
  StateEstimatorParameters estimator;

  /// Visits every ranged setting, f(block, key, value, range, unit), by walker.yaml's block
  /// ("mpc", "mpc.foothold_patches", ...) and key; value is a double, an int or JointValues,
  /// and the file holds value / unit (degrees for the keys ending in _deg). The YAML reader and
  /// validate() both walk this list (Self: WalkerParameters, const or not).
  template <class Self, class F>
  static void for_each_range(Self& p, F&& f) {
    constexpr double kDeg = std::numbers::pi / 180.0;
    const auto in = [&f](const char* block) {
      return [&f, block](const char* key, auto& value, const SettingRange& range) { f(block, key, value, range, 1.0); };
    };
    f("reference_robot", "leg_length", p.reference_robot.leg_length, SettingRange{0, 100}, 1.0);
    f("reference_robot", "mass", p.reference_robot.mass, SettingRange{0, 1e6}, 1.0);
    sim::SimulatorParameters::for_each_range(p.simulator, in("simulator"));
    f("pd", "kp", p.kp, SettingRange{0, 1e6}, 1.0);
    f("pd", "kd", p.kd, SettingRange{0, 1e6}, 1.0);
    MpcParameters::for_each_range(p.mpc, in("mpc"));
    FootholdPatchParameters::for_each_range(p.mpc.foothold_patches, in("mpc.foothold_patches"));
    auto& h = p.reference.hlip;
    f("hlip", "t_ssp", h.hlip.t_ssp, SettingRange{0.05, 2.0}, 1.0);
    f("hlip", "gravity", h.hlip.gravity, SettingRange{0, 100, true}, 1.0);
    f("hlip", "z_apex", h.swing.apex_height, SettingRange{0, 0.5}, 1.0);
    f("hlip", "z_foot_offset", h.swing.ground_offset, SettingRange{-0.2, 0.2}, 1.0);
    f("hlip", "hip_bias", h.hip_bias, SettingRange{0, 1}, 1.0);
    f("hlip", "ux_max", h.step_limits.ux_max, SettingRange{0, 5, true}, 1.0);
    f("hlip", "uy_max", h.step_limits.uy_max, SettingRange{0, 5, true}, 1.0);
    f("hlip", "vx_max", h.command_limits.vx_max, SettingRange{0, 10, true}, 1.0);
    f("hlip", "vy_max", h.command_limits.vy_max, SettingRange{0, 10, true}, 1.0);
    f("hlip", "wz_max_deg", h.command_limits.wz_max, SettingRange{0, 720, true}, kDeg);
    f("hlip", "z_com_lower", h.command_limits.z0_min, SettingRange{0, 5, true}, 1.0);
    f("hlip", "z_com_upper", h.command_limits.z0_max, SettingRange{0, 5, true}, 1.0);
    // the blend normalizes its command terms by these same limits (blend_phi reads them)
    auto& b = p.reference.blend;
    f("hlip", "vx_base_threshold", b.vx_base_threshold, SettingRange{0, 10, true}, 1.0);
    f("hlip", "vy_base_threshold", b.vy_base_threshold, SettingRange{0, 10, true}, 1.0);
    f("hlip", "wz_base_threshold_deg", b.wz_base_threshold, SettingRange{0, 720, true}, kDeg);
    // alpha = 1/2 tanh(rho1 (phi - rho2)) + 1/2: a steepness and a point on phi's scale
    f("hlip", "blend_rho1", b.rho1, SettingRange{0, 1e3, true}, 1.0);
    f("hlip", "blend_rho2", b.rho2, SettingRange{-1e3, 1e3}, 1.0);
    f("walker", "heading_gain", p.heading_gain, SettingRange{0, 100}, 1.0);
    f("walker", "fall_height", p.fall_height, SettingRange{0, 10}, 1.0);
    f("walker", "log_period", p.log_period, SettingRange{0, 10, true}, 1.0);
    f("estimator", "measurement_std", p.estimator.measurement_std, SettingRange{0, 10, true}, 1.0);
    f("estimator", "acceleration_std", p.estimator.acceleration_std, SettingRange{0, 1e6, true}, 1.0);
    f("estimator", "settle_time", p.estimator.settle_time, SettingRange{0, 10}, 1.0);
  }

  /// Every range of for_each_range and the rules between settings, as the YAML reader checks
  /// them, for settings built in code. @throws ConfigError naming the setting by its
  /// walker.yaml key ("hlip.ux_max must be in (0, 5], got -1")
  void validate() const;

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
    p.reference.hlip.swing.apex_height = 0.06;  // [m]
    // alpha = 1/2 tanh(rho1 (phi - rho2)) + 1/2: the HLIP reference from a smaller command
    // (walking backward at 0.3 m/s starts), still alpha(0) < 0.01 at rest
    p.reference.blend.rho1 = 10.0;
    p.reference.blend.rho2 = 0.3;
    // the controllers read a filtered state: sigma_x = 0.05 noise on the MPC's initial state
    // no longer topples it (docs/walker.md#changelog)
    p.estimator.enabled = true;
    // a softer contact in the MPC's model (paper 0.008 m): the terrain rows at 0.5 m/s go from
    // 91-96 % to 98-99 % on the report draws (docs/walker.md#changelog)
    m.solver.contact.smoothing = 0.011;  // [m]
    return p;
  }
};

namespace internal {
/// f for for_each_range that throws on the first value out of range, named block.key.
inline auto range_checker(std::string block) {
  return [block = std::move(block)](const char* key, const auto& value, const SettingRange& range, double unit = 1.0) {
    const std::string name = block + "." + key;
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<T, JointValues>) {
      value.check_range(name, range);
    } else if constexpr (std::is_same_v<T, int>) {
      range.check(name, value);
    } else {
      range.check(name, value / unit);
    }
  };
}
}  // namespace internal

inline void MpcParameters::validate() const {
  for_each_range(*this, internal::range_checker("mpc"));
  foothold_patches.validate();
  solver.validate();
}

inline void WalkerParameters::validate() const {
  for_each_range(*this, [](const char* block, const char* key, const auto& value, const SettingRange& range,
                           double unit) { internal::range_checker(block)(key, value, range, unit); });
  // the rules between settings: the blocks' own (the foothold patches', MuJoCo's, the
  // solver's), then the walker's
  simulator.validate();
  mpc.validate();
  if (reference_robot.is_set() && !(reference_robot.mass > 0))
    throw ConfigError("reference_robot.mass must be > 0 with a leg_length (0 for both: the settings are absolute)");
  const hlip::CommandLimits& limits = reference.hlip.command_limits;
  if (!(limits.z0_min <= limits.z0_max)) throw ConfigError("hlip.z_com_lower must be <= z_com_upper");
  if (reference.hlip.swing.bezier_order != 5 && reference.hlip.swing.bezier_order != 7)
    throw ConfigError("hlip.bezier_order must be 5 or 7, got " + std::to_string(reference.hlip.swing.bezier_order));
}

}  // namespace cimpc::control
