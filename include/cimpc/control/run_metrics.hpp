#pragma once

// What a walking run records and scores: the log rows, the replans, the summary and the
// metrics accumulated step by step (touchdowns, velocity tracking, hand contact, replan times).

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>
#include <Eigen/Core>

#include "cimpc/core/assert.hpp"
#include "cimpc/hlip/hlip3d.hpp"
#include "cimpc/multibody/biped_description.hpp"
#include "cimpc/sim/simulator_interface.hpp"

namespace cimpc::control {

/// One row of the log.
struct LogRow {
  double t = 0;
  Eigen::VectorXd q, v, tau;
  hlip::HlipCommand command;
  double heading = 0;                             ///< integral of the commanded yaw rate [rad]
  std::vector<Eigen::Vector3d> contact_force_W;  ///< per model contact sphere
  std::vector<double> contact_normal_force;      ///< per sphere, along the contact normal [N]
  double controller_ms = 0;                       ///< time of the last replan
};

/// One replan of the controller: when, how long (reference + solve) and how many
/// Gauss-Newton iterations (0 for the HLIP-only controller, which solves nothing).
struct ReplanRecord {
  double t = 0;
  double ms = 0;
  int iterations = 0;
};

/// Why a run ended in a fall: the torso below fall_height, or the simulator's numerical failure
/// (SimulationError). A controller's own failures are survived (solver_failures, state_faults),
/// so they are never a cause; any other exception is a bug and leaves run_closed_loop.
enum class FallCause { kNone, kHeight, kSimulator };

/// "" (no fall), "height" or "simulator": the `fall_cause` of summary.json.
inline const char* fall_cause_name(FallCause cause) {
  switch (cause) {
    case FallCause::kHeight: return "height";
    case FallCause::kSimulator: return "simulator";
    case FallCause::kNone: break;
  }
  return "";
}

/// What summary.json reports.
struct RunSummary {
  std::string simulator = "builtin";  ///< the engine that ran it (sim::simulator_engine_name)
  bool fell = false;
  FallCause fall_cause = FallCause::kNone;
  std::string failure;  ///< why the run stopped early, in words; empty otherwise
  double duration_s = 0;
  double distance_m = 0;
  double mean_abs_vx_error_hold = 0;
  double rms_vx_error_hold = 0;
  double heel_first_fraction = 0;
  double toe_first_fraction = 0;
  int forward_touchdowns = 0, backward_touchdowns = 0;
  double controller_ms_p50 = 0, controller_ms_p99 = 0, controller_ms_max = 0;
  double real_time_factor = 0;
  bool hand_contact = false;
  double final_heading_error_deg = 0;
  /// replans whose reference or solve failed or was not finite: the last good plan was kept
  int solver_failures = 0;
  /// controller ticks whose state estimate was not finite or older than 50 ms (same handling)
  int state_faults = 0;
};

struct RunResult {
  std::vector<LogRow> log;
  std::vector<ReplanRecord> replans;
  RunSummary summary;
  std::vector<std::string> sphere_names;
};

namespace internal {

inline double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double idx = p * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(idx));
  const std::size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (idx - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace internal

/// The scores of a run (docs/experiments.md#protocols), accumulated after each simulator step: touchdowns heel or toe
/// first, base v_x error in the hold window, hand contact, and the controller's replan times.
///
/// Touchdowns are debounced so that they mean the same in every engine (MuJoCo's soft contact
/// lets a landing foot bounce for a few steps): a foot is airborne after none of its spheres
/// touched for `min_flight` seconds, and it lands when, airborne, it then keeps some sphere in
/// contact for `min_contact` seconds; the spheres touching at the first step of that contact
/// say heel-first, toe-first or flat, under the command of that step.
class RunMetrics {
 public:
  /// What one contact sphere is for.
  struct SphereUse {
    Side side = Side::kLeft;
    SphereRole role = SphereRole::kHand;
  };
  /// The use of every contact sphere of a model, by its index in Model::contact_spheres.
  /// @param description resolved against model (every sphere has one role)
  static std::vector<SphereUse> sphere_uses(const Model& model, const BipedDescription& description) {
    std::vector<SphereUse> out(model.contact_spheres.size());
    for (std::size_t k = 0; k < model.contact_spheres.size(); ++k)
      for (const SphereRoleEntry& e : description.spheres)
        if (e.sphere == model.contact_spheres[k].name) out[k] = {e.side, e.role};
    return out;
  }

  /// @param spheres the use of each contact sphere (sphere_uses); a foot whose heel or toe
  ///        spheres are missing counts no touchdowns
  /// @param hold_start, hold_end the window in which v_x tracking is scored [s]
  /// @param expected_replans room reserved for the replan times
  /// @param min_flight, min_contact the debouncing of touchdowns [s]
  RunMetrics(const std::vector<SphereUse>& spheres, double hold_start, double hold_end,
             std::size_t expected_replans = 0, double min_flight = 0.005, double min_contact = 0.005)
      : num_spheres_(spheres.size()),
        hold_start_(hold_start),
        hold_end_(hold_end),
        min_flight_(min_flight),
        min_contact_(min_contact) {
    for (int s = 0; s < static_cast<int>(spheres.size()); ++s) {
      Foot& foot = feet_[spheres[s].side == Side::kLeft ? 0 : 1];
      switch (spheres[s].role) {
        case SphereRole::kHeel: foot.heel.push_back(s); break;
        case SphereRole::kToe: foot.toe.push_back(s); break;
        case SphereRole::kHand: hand_index_.push_back(s); break;
      }
    }
    controller_ms_.reserve(expected_replans);
  }

  void add_controller_time(double ms) { controller_ms_.push_back(ms); }
  /// time of the last replan [ms], 0 before the first
  double last_controller_ms() const { return controller_ms_.empty() ? 0.0 : controller_ms_.back(); }

  /// After the step that started at t under command; heading is the commanded yaw integral,
  /// v and contacts the state after the step. Does not allocate.
  void add_step(double t, const hlip::HlipCommand& command, double heading, const Eigen::VectorXd& v,
                const std::vector<sim::SphereContact>& contacts) {
    CIMPC_CHECK_SIZE(contacts.size(), num_spheres_, "contacts");
    for (Foot& foot : feet_) {
      if (foot.heel.empty() || foot.toe.empty()) continue;
      bool heel = false, toe = false;
      for (const int k : foot.heel) heel = heel || contacts[k].active;
      for (const int k : foot.toe) toe = toe || contacts[k].active;
      if (heel || toe) {
        if (!foot.touching) {  // the first step of a contact
          foot.touching = true;
          foot.contact_start = t;
          foot.heel_first = heel && !toe;
          foot.toe_first = toe && !heel;
          foot.vx_at_contact = command.vx;
        }
        if (foot.airborne && t - foot.contact_start >= min_contact_) {
          foot.airborne = false;
          count_touchdown(foot);
        }
        foot.last_touch = t;
      } else {
        foot.touching = false;
        if (!foot.airborne && t - foot.last_touch >= min_flight_) foot.airborne = true;
      }
    }
    for (int s : hand_index_)
      if (contacts[s].active) hand_contact_ = true;
    // velocity tracking in the hold phase: base vx in the commanded heading frame
    if (t >= hold_start_ && t < hold_end_) {
      const double vx_heading = std::cos(heading) * v[3] + std::sin(heading) * v[4];
      const double err = vx_heading - command.vx;
      vx_abs_error_sum_ += std::abs(err);
      vx_sq_error_sum_ += err * err;
      ++hold_samples_;
    }
  }

  /// Writes the touchdown, hold-window, hand-contact and controller-time fields of s.
  void summarize(RunSummary& s) const {
    s.forward_touchdowns = forward_touchdowns_;
    s.backward_touchdowns = backward_touchdowns_;
    s.hand_contact = hand_contact_;
    if (hold_samples_ > 0) {
      s.mean_abs_vx_error_hold = vx_abs_error_sum_ / hold_samples_;
      s.rms_vx_error_hold = std::sqrt(vx_sq_error_sum_ / hold_samples_);
    }
    if (forward_touchdowns_ > 0) s.heel_first_fraction = double(heel_first_) / forward_touchdowns_;
    if (backward_touchdowns_ > 0) s.toe_first_fraction = double(toe_first_) / backward_touchdowns_;
    s.controller_ms_p50 = internal::percentile(controller_ms_, 0.50);
    s.controller_ms_p99 = internal::percentile(controller_ms_, 0.99);
    s.controller_ms_max =
        controller_ms_.empty() ? 0.0 : *std::max_element(controller_ms_.begin(), controller_ms_.end());
  }

 private:
  struct Foot {
    std::vector<int> heel, toe;  ///< sphere indices
    bool airborne = false;  ///< debounced; a run starts standing
    bool touching = false;  ///< some sphere in contact at the last step
    double last_touch = -std::numeric_limits<double>::infinity();
    double contact_start = 0, vx_at_contact = 0;
    bool heel_first = false, toe_first = false;
  };

  // a landing: heel or toe first (a flat landing is neither), forward or backward by the command
  void count_touchdown(const Foot& foot) {
    if (!foot.heel_first && !foot.toe_first) return;
    if (foot.vx_at_contact > 0.05) {
      ++forward_touchdowns_;
      if (foot.heel_first) ++heel_first_;
    } else if (foot.vx_at_contact < -0.05) {
      ++backward_touchdowns_;
      if (foot.toe_first) ++toe_first_;
    }
  }

  std::size_t num_spheres_;
  Foot feet_[2];
  std::vector<int> hand_index_;
  double hold_start_, hold_end_, min_flight_, min_contact_;
  int forward_touchdowns_ = 0, backward_touchdowns_ = 0, heel_first_ = 0, toe_first_ = 0;
  bool hand_contact_ = false;
  double vx_abs_error_sum_ = 0, vx_sq_error_sum_ = 0;
  int hold_samples_ = 0;
  std::vector<double> controller_ms_;
};

}  // namespace cimpc::control
