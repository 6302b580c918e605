#pragma once

#include <numbers>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cimpc/contact/environment.hpp"
#include "cimpc/core/assert.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/hlip/hlip3d.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc::control {

/// Command c_d = (vx, vy, wz, z0) at a time; between keyframes it is linear.
struct CommandKeyframe {
  double t = 0.0;             ///< [s]
  hlip::HlipCommand command;  ///< vx [m/s], vy [m/s], wz [rad/s], z0 [m]
};

/// A horizontal push on the base: a world force through the torso origin.
struct Push {
  double start = 0.0;                                 ///< [s]
  double duration = 0.0;                              ///< [s]
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();  ///< [N]
};

/// Where the state-estimation noise of a scenario reaches.
enum class StateNoiseReach {
  /// the whole controller reads the noisy state: gait clock, reference and the MPC's initial
  /// state (the harsher reading of the paper, which says the noise is on the state estimate)
  kWholeController,
  /// only the reference generator (gait clock, HLIP, IK, blend) reads it; the MPC starts from
  /// the clean state, as the paper's code did
  kReferenceOnly,
};

/// Faults injected into the controller, to test that it survives its own failures
/// (docs/reliability.md#the-controller-survives-its-own-failures). Off by default.
struct ControllerFaults {
  /// every k-th replan's solve fails (the 1st, k+1-th, ... are kept); 0: never
  int solve_failure_every = 0;
  /// the state estimate the controller gets is NaN over [start, end) [s]
  double nan_state_start = -1, nan_state_end = -1;
  /// the state estimate is frozen (not updated) over [start, end) [s]
  double stale_state_start = -1, stale_state_end = -1;
};


/// One experiment: commands, disturbances, terrain and model errors, all seeded.
struct Scenario {
  std::string name;
  double duration = 10.0;                 ///< [s]
  std::vector<CommandKeyframe> commands;  ///< sorted by time, at least one
  std::vector<Push> pushes;
  Environment environment = Environment::flat_ground();  ///< what the simulator has
  /// What the MPC's contact model knows (docs/method/hlip.md#contact-model-inside-the-mpc): never
  /// the terrain bumps; a wall, if any, as given here.
  Environment controller_environment = Environment::flat_ground();
  double link_mass_scale = 1.0;       ///< every body's mass and inertia times this
  /// Per-body factors eps_b on the simulator's masses (entry b for body b; entry 0, the world,
  /// unused; empty: none): m_b <- max(m_b eps_b, 1e-4 kg), see perturb_link_masses. Applied
  /// after link_mass_scale; the controller's model stays nominal.
  std::vector<double> link_mass_factors;
  /// std of the i.i.d. Gaussian noise added every tick to the controller's copy of the state
  double state_noise_std = 0.0;
  /// the noise also on the four quaternion entries (the paper's "every entry"), which are then
  /// renormalized (internal::StateMeasurement says why); false keeps the quaternion clean
  bool state_noise_on_quaternion = false;
  StateNoiseReach state_noise_reach = StateNoiseReach::kWholeController;
  unsigned seed = 0;
  ControllerFaults faults;
  /// interval in which velocity tracking is scored (the "hold" phase), [s]
  double hold_start = 0.0, hold_end = 0.0;

  /// Linear interpolation of the keyframes (held constant outside them).
  hlip::HlipCommand command_at(double t) const {
    if (commands.empty()) throw ConfigError("scenario '" + name + "': no command keyframes");
    if (t <= commands.front().t) return commands.front().command;
    for (std::size_t k = 1; k < commands.size(); ++k) {
      if (t > commands[k].t) continue;
      const auto& a = commands[k - 1];
      const auto& b = commands[k];
      const double s = (t - a.t) / std::max(1e-12, b.t - a.t);
      hlip::HlipCommand c;
      c.vx = a.command.vx + s * (b.command.vx - a.command.vx);
      c.vy = a.command.vy + s * (b.command.vy - a.command.vy);
      c.wz = a.command.wz + s * (b.command.wz - a.command.wz);
      c.z0 = a.command.z0 + s * (b.command.z0 - a.command.z0);
      return c;
    }
    return commands.back().command;
  }

  /// Writes the generalized force of the pushes active at t into tau (size nv >= 6; base
  /// linear rows 3..5, zero elsewhere). Does not allocate.
  void push_force_at(double t, Eigen::Ref<Eigen::VectorXd> tau) const {
    CIMPC_CHECK_AS(DimensionError, tau.size() >= 6, "push_force_at: tau must have the base's 6 rows, got " << tau.size());
    tau.setZero();
    for (const auto& p : pushes)
      if (t >= p.start && t < p.start + p.duration) tau.segment<3>(3) += p.force_W;
  }

  /// Generalized force of the pushes active at t (size nv; base linear rows 3..5).
  Eigen::VectorXd push_force_at(double t, int nv) const {
    Eigen::VectorXd tau(nv);
    push_force_at(t, tau);
    return tau;
  }

  /// Moves the scenario's one push to start at `start` [s], keeping its force and duration:
  /// for sweeps of the gait phase at which the push lands (the scenarios draw it from the seed).
  /// @throws ConfigError if the scenario has no push or several, or start is not finite and >= 0
  void set_push_start(double start) {
    if (pushes.size() != 1) {
      throw ConfigError("scenario '" + name + "': set_push_start needs exactly one push, it has " +
                        std::to_string(pushes.size()));
    }
    if (!(std::isfinite(start) && start >= 0)) {
      throw ConfigError("scenario '" + name + "': push start must be finite and >= 0, got " +
                        std::to_string(start));
    }
    pushes.front().start = start;
  }

  /// Longest simulated run [s]: the log keeps about 1 kB per 10 ms row, so an hour is about
  /// 0.4 GB of memory (docs/reliability.md).
  static constexpr double kMaxDuration = 3600.0;

  void validate() const {
    if (!(duration > 0 && duration <= kMaxDuration)) {
      std::ostringstream msg;
      msg << "scenario '" << name << "': duration must be in (0, " << kMaxDuration << "] s, got " << duration;
      throw ConfigError(msg.str());
    }
    for (const Push& p : pushes) {
      if (!(std::isfinite(p.start) && p.start >= 0 && std::isfinite(p.duration) && p.duration >= 0))
        throw ConfigError("scenario '" + name + "': a push needs finite start >= 0 and duration >= 0");
      if (!p.force_W.allFinite()) throw ConfigError("scenario '" + name + "': push force is not finite");
    }
    if (commands.empty()) throw ConfigError("scenario '" + name + "': no command keyframes");
    for (std::size_t k = 0; k < commands.size(); ++k) {
      const hlip::HlipCommand& c = commands[k].command;
      if (!(std::isfinite(commands[k].t) && std::isfinite(c.vx) && std::isfinite(c.vy) && std::isfinite(c.wz) &&
            std::isfinite(c.z0)))
        throw ConfigError("scenario '" + name + "': command keyframe " + std::to_string(k) + " is not finite");
      if (k > 0 && commands[k].t < commands[k - 1].t)
        throw ConfigError("scenario '" + name + "': command keyframes must be sorted in time");
    }
    if (!(std::isfinite(hold_start) && std::isfinite(hold_end) && hold_start <= hold_end))
      throw ConfigError("scenario '" + name + "': the hold window needs finite hold_start <= hold_end");
    if (faults.solve_failure_every < 0)
      throw ConfigError("scenario '" + name + "': faults.solve_failure_every must be >= 0 (0: never)");
    for (const double t : {faults.nan_state_start, faults.nan_state_end, faults.stale_state_start, faults.stale_state_end})
      if (std::isnan(t)) throw ConfigError("scenario '" + name + "': a fault interval bound is NaN");
    if (!(link_mass_scale > 0 && std::isfinite(link_mass_scale)))
      throw ConfigError("scenario '" + name + "': link_mass_scale must be finite and > 0");
    if (!(state_noise_std >= 0 && std::isfinite(state_noise_std)))
      throw ConfigError("scenario '" + name + "': state_noise_std must be finite and >= 0");
    for (const double f : link_mass_factors)
      if (!std::isfinite(f)) throw ConfigError("scenario '" + name + "': a link mass factor is not finite");
    environment.validate();
    controller_environment.validate();
  }
};

/// The model with every body's mass and rotational inertia scaled (link-mass error,
/// docs/experiments.md#link-mass-error).
inline Model scale_link_masses(const Model& model, double scale) {
  Model out = model;
  for (int b = 1; b < out.nbodies; ++b) {
    out.inertia[b].mass *= scale;
    out.inertia[b].rotational *= scale;
  }
  return out;
}

/// The model with independent per-body mass errors (paper Sec. IV-F, Eq. (20)): for body b,
/// m_b <- max(m_b factors[b], min_mass) and the rotational inertia scaled by the same ratio, so
/// the COM stays where it is. factors has one entry per body (entry 0 unused); empty: unchanged.
/// Throws ConfigError on a size mismatch.
inline Model perturb_link_masses(const Model& model, const std::vector<double>& factors, double min_mass = 1e-4) {
  if (factors.empty()) return model;
  if (static_cast<int>(factors.size()) != model.nbodies)
    throw ConfigError("link_mass_factors: " + std::to_string(factors.size()) + " factors for " +
                      std::to_string(model.nbodies) + " bodies (entry 0 is the world)");
  Model out = model;
  for (int b = 1; b < out.nbodies; ++b) {
    const double m = out.inertia[b].mass;
    if (!(m > 0)) continue;  // massless frames stay massless
    const double perturbed = std::max(m * factors[static_cast<std::size_t>(b)], min_mass);
    out.inertia[b].mass = perturbed;
    out.inertia[b].rotational *= perturbed / m;
  }
  return out;
}

/// Independent factors eps_b ~ N(1, sigma^2), one per body (entry 0 = 1 for the world).
template <typename Rng>
std::vector<double> draw_link_mass_factors(int nbodies, double sigma, Rng& rng) {
  if (!(sigma >= 0 && std::isfinite(sigma))) throw ConfigError("draw_link_mass_factors: sigma must be >= 0");
  std::normal_distribution<double> eps(1.0, sigma);
  std::vector<double> factors(static_cast<std::size_t>(std::max(nbodies, 0)), 1.0);
  for (std::size_t b = 1; b < factors.size(); ++b) factors[b] = sigma > 0 ? eps(rng) : 1.0;
  return factors;
}

/// The paper's rough terrain (paper Sec. IV-F; docs/experiments.md#rough-terrain): 50 spheres
/// with centres x ~ U[1, 2] m, y ~ U[-0.5, 0.5] m, z = -0.1 m and radii ~ U[0.10, 0.15] m, so they stand 0-5 cm proud of the floor.
template <typename Rng>
void add_terrain_spheres(Environment& environment, Rng& rng, int count = 50) {
  std::uniform_real_distribution<double> x(1.0, 2.0), y(-0.5, 0.5), radius(0.10, 0.15);
  for (int i = 0; i < count; ++i) {
    Sphere bump;
    bump.p_WO.x() = x(rng);
    bump.p_WO.y() = y(rng);
    bump.p_WO.z() = -0.1;
    bump.radius = radius(rng);
    bump.name = "bump" + std::to_string(i);
    environment.spheres.push_back(bump);
  }
}

namespace internal {
inline CommandKeyframe keyframe(double t, double vx, double vy = 0.0, double wz = 0.0,
                                double z0 = 0.62) {
  CommandKeyframe k;
  k.t = t;
  k.command.vx = vx;
  k.command.vy = vy;
  k.command.wz = wz;
  k.command.z0 = z0;
  return k;
}
}  // namespace internal

/// The scenarios of the walker (docs/experiments.md):
///   stand    zero command for `duration`
///   walk     stand 1 s, ramp vx to 0.5 m/s over 3 s, hold 6 s, ramp down over 4 s, stand
///   backward the same profile at -0.3 m/s
///   stroll   stand 2 s, ramp vx to 0.3 m/s over 2 s, hold 6 s, ramp down over 2 s, stand 2 s
///   turn     0.3 m/s while turning at 20 deg/s for 10 s
///   push     walking at 0.5 m/s, (50, -50, 0) N on the base for 0.2 s at 7 s + U(-0.35, 0.35) s
///   heights  walking at 0.3 m/s with z0 = 0.62 m, then z0 = 0.50 m
///   terrain  walking at 0.3 m/s over the paper's 50 seeded spheres (0-5 cm proud, x in [1, 2] m)
///   wall     standing 0.45 m right of a wall, pushed toward it with 85 N for 0.1 s at
///            2 s + U(-0.35, 0.35) s
inline Scenario make_scenario(const std::string& name, unsigned seed = 0) {
  using internal::keyframe;
  Scenario s;
  s.name = name;
  s.seed = seed;
  // push times vary by up to one step either way, so that the gait phase at the push is drawn
  // (docs/experiments.md: t0 + U(-T_SSP, T_SSP))
  std::mt19937 phase_rng(seed);
  std::uniform_real_distribution<double> push_offset(-0.35, 0.35);
  if (name == "stand") {
    s.duration = 5.0;
    s.commands = {keyframe(0.0, 0.0)};
  } else if (name == "walk") {
    s.duration = 16.0;
    s.commands = {keyframe(0.0, 0.0), keyframe(1.0, 0.0), keyframe(4.0, 0.5), keyframe(10.0, 0.5),
                  keyframe(14.0, 0.0)};
    s.hold_start = 4.0;
    s.hold_end = 10.0;
  } else if (name == "backward") {
    s.duration = 16.0;
    s.commands = {keyframe(0.0, 0.0), keyframe(1.0, 0.0), keyframe(4.0, -0.3), keyframe(10.0, -0.3),
                  keyframe(14.0, 0.0)};
    s.hold_start = 4.0;
    s.hold_end = 10.0;
  } else if (name == "stroll") {
    s.duration = 14.0;
    s.commands = {keyframe(0.0, 0.0), keyframe(2.0, 0.0), keyframe(4.0, 0.3), keyframe(10.0, 0.3),
                  keyframe(12.0, 0.0)};
    s.hold_start = 4.0;
    s.hold_end = 10.0;
  } else if (name == "turn") {
    const double wz = 20.0 * std::numbers::pi / 180.0;
    s.duration = 13.0;
    s.commands = {keyframe(0.0, 0.0), keyframe(1.0, 0.0), keyframe(3.0, 0.3), keyframe(3.0, 0.3, 0.0, wz),
                  keyframe(13.0, 0.3, 0.0, wz)};
    s.hold_start = 3.0;
    s.hold_end = 13.0;
  } else if (name == "push") {
    s.duration = 12.0;
    s.commands = {keyframe(0.0, 0.0), keyframe(1.0, 0.0), keyframe(4.0, 0.5), keyframe(12.0, 0.5)};
    s.pushes = {Push{7.0 + push_offset(phase_rng), 0.2, Eigen::Vector3d(50.0, -50.0, 0.0)}};
    s.hold_start = 4.0;
    s.hold_end = 12.0;
  } else if (name == "heights") {
    s.duration = 14.0;
    s.commands = {keyframe(0.0, 0.0), keyframe(1.0, 0.0), keyframe(3.0, 0.3), keyframe(6.0, 0.3),
                  keyframe(8.0, 0.3, 0.0, 0.0, 0.50), keyframe(14.0, 0.3, 0.0, 0.0, 0.50)};
    s.hold_start = 3.0;
    s.hold_end = 14.0;
  } else if (name == "terrain") {
    s.duration = 14.0;
    s.commands = {keyframe(0.0, 0.0), keyframe(1.0, 0.0), keyframe(3.0, 0.3), keyframe(14.0, 0.3)};
    s.hold_start = 3.0;
    s.hold_end = 14.0;
    // the paper's 50 spheres (add_terrain_spheres), drawn from the seed
    std::mt19937 terrain_rng(seed);
    add_terrain_spheres(s.environment, terrain_rng);
  } else if (name == "wall") {
    // docs/experiments.md#protocol-wall-bracing: 1.0 (x) x 0.1 (y) x 0.7 (z) m box centred at
    // (0, 0.5, 0.35) (the paper's friction 0.7; the simulator has one friction coefficient); in
    // the MPC's model 0.2 m thick, so its inner face is 5 cm closer (0.40 m instead of 0.45 m)
    s.duration = 5.0;
    s.commands = {keyframe(0.0, 0.0)};
    s.pushes = {Push{2.0 + push_offset(phase_rng), 0.1, Eigen::Vector3d(0.0, 85.0, 0.0)}};
    Box wall;
    wall.p_WO = Eigen::Vector3d(0.0, 0.5, 0.35);
    wall.half_extents = Eigen::Vector3d(0.5, 0.05, 0.35);
    wall.name = "wall";
    s.environment.boxes.push_back(wall);
    wall.half_extents.y() = 0.1;
    s.controller_environment.boxes.push_back(wall);
  } else {
    throw ConfigError("unknown scenario '" + name +
                      "' (expected stand, walk, backward, stroll, turn, push, heights, terrain or wall)");
  }
  return s;
}

}  // namespace cimpc::control
