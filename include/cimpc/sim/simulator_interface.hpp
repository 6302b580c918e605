#pragma once

// What the closed loop needs from a physics engine (docs/simulator.md#the-simulators): the state,
// one step under joint PD targets and generalized forces, and the contact state of every
// robot sphere. Two implementations: the built-in Simulator (simulator.hpp, Eigen only) and
// MujocoSimulator (mujoco_simulator.hpp, needs MuJoCo). make_simulator picks one by name.

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/setting_range.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc::sim {

/// The simulation stopped because its state is no longer meaningful (NaN, deep penetration).
class SimulationError : public NumericalError {
 public:
  explicit SimulationError(const std::string& what) : NumericalError(what) {}
};

/// Which physics engine steps the robot.
enum class SimulatorEngine {
  kBuiltin,  ///< cimpc's own (Simulator): stiff spring-damper contact, projected Gauss-Seidel
  kMujoco,   ///< MuJoCo (MujocoSimulator): soft-constraint contact, needs the MuJoCo component
};

inline SimulatorEngine parse_simulator_engine(const std::string& name) {
  if (name == "builtin") return SimulatorEngine::kBuiltin;
  if (name == "mujoco") return SimulatorEngine::kMujoco;
  throw ConfigError("unknown simulator '" + excerpt(name) + "' (expected builtin or mujoco)");
}

inline const char* simulator_engine_name(SimulatorEngine engine) {
  return engine == SimulatorEngine::kMujoco ? "mujoco" : "builtin";
}

/// Settings only MuJoCo reads (docs/simulator.md#mujoco says how they were chosen).
struct MujocoParameters {
  /// physics steps per control step: MuJoCo steps at time_step / substeps, the PD target and
  /// the feed-forward held over them (a zero-order hold, as on hardware)
  int substeps = 1;
  /// contact softness solref = (time constant [s], damping ratio); the time constant must be
  /// at least two physics steps (MuJoCo's own stability rule)
  double contact_time_constant = 0.005;
  double contact_damping_ratio = 1.0;
  /// solimp (d0, d_width, width [m], midpoint, power): the constraint impedance
  double impedance_min = 0.95, impedance_max = 0.99, impedance_width = 0.001;
  bool elliptic_cone = true;  ///< Coulomb disc (as the built-in) instead of a pyramid
  bool joint_limits = false;  ///< enforce the URDF's joint position limits

  void validate(double control_time_step) const {
    auto positive = [](double x) { return std::isfinite(x) && x > 0; };
    if (substeps < 1 || substeps > 1000)
      throw ConfigError("simulator.mujoco: substeps must be in [1, 1000]");
    if (!positive(contact_time_constant))
      throw ConfigError("simulator.mujoco: contact_time_constant must be > 0");
    if (contact_time_constant < 2 * control_time_step / substeps * (1 - 1e-12))
      throw ConfigError("simulator.mujoco: contact_time_constant " +
                        std::to_string(contact_time_constant) +
                        " s is below two physics steps (2 time_step / substeps = " +
                        std::to_string(2 * control_time_step / substeps) + " s)");
    if (!positive(contact_damping_ratio))
      throw ConfigError("simulator.mujoco: contact_damping_ratio must be > 0");
    if (!(impedance_min > 0 && impedance_min <= impedance_max && impedance_max < 1))
      throw ConfigError("simulator.mujoco: need 0 < impedance_min <= impedance_max < 1");
    if (!positive(impedance_width))
      throw ConfigError("simulator.mujoco: impedance_width must be > 0");
  }
};

/// Settings of the simulators (docs/simulator.md sizes them for the example biped). The contact_*
/// entries are the built-in engine's; friction, limits and the time step are both engines'.
struct SimulatorParameters {
  SimulatorEngine engine = SimulatorEngine::kBuiltin;
  double time_step = 1e-3;            ///< control step [s] (the built-in's physics step too)
  double contact_stiffness = 5e4;     ///< normal stiffness per sphere [N/m]
  double contact_damping = 500.0;     ///< normal damping per sphere [N s/m], implicit
  double friction_coefficient = 0.82; ///< Coulomb mu (Drake's combined 0.7 / 1.0)
  double max_penetration = 0.05;      ///< deeper than this stops the run [m]
  int contact_iterations = 50;        ///< projected Gauss-Seidel sweeps per step
  double contact_tolerance = 1e-10;   ///< PGS stops when impulses change less [N s]
  bool joint_damping = true;          ///< model.damping, implicit
  bool torque_limits = true;          ///< clamp joint torques to model.effort_limit
  MujocoParameters mujoco;

  /// Visits every numeric setting with its range, f(key, value, range), keys as in a walker
  /// file's simulator block (Self: SimulatorParameters or const SimulatorParameters).
  template <class Self, class F>
  static void for_each_range(Self& s, F&& f) {
    f("time_step", s.time_step, SettingRange{0, 0.01, true});  // the joint PD and contact run at this step
    f("contact_stiffness", s.contact_stiffness, SettingRange{0, 1e9, true});
    f("contact_damping", s.contact_damping, SettingRange{0, 1e7});
    f("friction_coefficient", s.friction_coefficient, SettingRange{0, 10});
    f("max_penetration", s.max_penetration, SettingRange{0, 1, true});
    f("contact_iterations", s.contact_iterations, SettingRange{1, 1e4});  // time per step
    f("contact_tolerance", s.contact_tolerance, SettingRange{0, 1, true});
  }

  /// @throws ConfigError naming the first setting out of range ("simulator.time_step must be
  ///         in (0, 0.01], got 1")
  void validate() const {
    for_each_range(*this, [](const char* key, const auto& value, const SettingRange& range) {
      range.check(std::string("simulator.") + key, value);
    });
    if (engine == SimulatorEngine::kMujoco) mujoco.validate(time_step);
  }
};

/// Contact state of one robot sphere after a step.
struct SphereContact {
  bool active = false;
  double phi = std::numeric_limits<double>::infinity();  ///< signed distance [m]
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();      ///< average force on the robot [N]
  double normal_force = 0;  ///< its component along the contact normal [N], >= 0
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();      ///< contact point
};

/// Joint-space PD targets applied inside the step: the actuator torque
///   u = tau_ff - Kp (q - q_ref) - Kd (v - v_ref),
/// with q, v taken at the end of the step where the engine can (implicitly), so stiff gains on
/// light links stay stable at 1 kHz.
struct PdTarget {
  Eigen::VectorXd q_ref;  ///< size nq
  Eigen::VectorXd v_ref;  ///< size nv
  Eigen::VectorXd kp;     ///< size nv (base entries must be 0)
  Eigen::VectorXd kd;     ///< size nv (base entries must be 0)
};

/// A physics engine stepping one robot in a world-fixed environment, in cimpc's state layout.
class SimulatorInterface {
 public:
  virtual ~SimulatorInterface() = default;

  /// The robot as the engine simulates it (with the scenario's mass errors).
  virtual const Model& model() const = 0;
  virtual const Eigen::VectorXd& q() const = 0;
  virtual const Eigen::VectorXd& v() const = 0;
  virtual double time() const = 0;
  /// per model contact sphere, after the last step
  virtual const std::vector<SphereContact>& contacts() const = 0;
  /// the generalized force applied in the last step (PD and torque limits included)
  virtual const Eigen::VectorXd& applied_force() const = 0;
  virtual const SimulatorParameters& parameters() const = 0;

  /// Set the state; q must be a valid configuration (unit quaternion).
  virtual void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t = 0.0) = 0;

  /// Advance one control step under the generalized force tau (size nv: actuator torques on the
  /// joint rows, a push on the base rows) and, when pd is given, the joint PD. Throws
  /// SimulationError when the state stops being meaningful.
  virtual void step(const Eigen::VectorXd& tau, const PdTarget* pd) = 0;
  void step(const Eigen::VectorXd& tau) { step(tau, nullptr); }
};

}  // namespace cimpc::sim
