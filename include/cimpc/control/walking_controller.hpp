#pragma once

// The controller interface run_closed_loop drives, and the HLIP reference planner both
// controllers share.

#include <numbers>
#include <cmath>
#include <optional>
#include <Eigen/Core>

#include "cimpc/algorithm/center_of_mass.hpp"
#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/control/biped.hpp"
#include "cimpc/control/numeric_leg_ik.hpp"
#include "cimpc/control/walker_parameters.hpp"
#include "cimpc/hlip/reference_generator.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/sim/simulator_interface.hpp"

namespace cimpc::control {

namespace internal {

inline double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace internal

/// The HLIP side both controllers share: feet and COM from the measured state, the gait clock,
/// the heading hold and the whole-body reference (docs/walker.md#controllers; paper Sec. III). The clock and
/// the previous leg angles carry over between calls, so call it once per controller tick.
class HlipReferencePlanner {
 public:
  /// @param reference the generator's settings; its layout and geometry are the biped's
  HlipReferencePlanner(const Biped& biped, const WalkerParameters& params,
                       const hlip::ReferenceGeneratorParameters& reference)
      : model_(biped.model),
        data_(model_),
        left_foot_(biped.description.side(Side::kLeft).foot_frame_id),
        right_foot_(biped.description.side(Side::kRight).foot_frame_id),
        reference_params_(reference),
        gait_(params.gait),
        lagged_phase_(params.conventions.lagged_phase),
        q_standing_(biped.q_standing()),
        heading_gain_(params.heading_gain) {
    // the robot's layout and legs; the clamp policy stays the settings'
    reference_params_.layout = biped.layout;
    reference_params_.options.conventions = params.conventions;  // the one home of the switches
    const double max_reach_fraction = reference.geometry.max_reach_fraction;
    reference_params_.geometry = biped.legs;
    reference_params_.geometry.max_reach_fraction = max_reach_fraction;
    if (biped.description.leg_ik == LegIk::kNumeric) reference_params_.leg_ik = NumericLegIk(biped);
  }

  /// The reference at time t from the measured q, v. The yaw-rate command is steered toward
  /// heading, the integral of the commanded yaw rate (WalkerParameters::heading_gain).
  /// Allocates the reference; valid until the next call.
  const hlip::WholeBodyReference& plan(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                       const hlip::HlipCommand& command, double heading) {
    forward_kinematics(model_, data_, q, v);
    update_frame_placements(model_, data_);
    center_of_mass(model_, data_, true);
    const hlip::FootPose left{data_.X_WF[left_foot_].p, internal::yaw_of(data_.X_WF[left_foot_].R)};
    const hlip::FootPose right{data_.X_WF[right_foot_].p, internal::yaw_of(data_.X_WF[right_foot_].R)};
    clock_ = hlip::tick_gait_clock(clock_, t, left, right, gait_, lagged_phase_);
    const hlip::MeasuredState measured{q, v, data_.com, data_.v_com};
    hlip::HlipCommand steered = command;
    steered.wz += heading_gain_ * std::remainder(heading - internal::yaw_of(data_.X_WB[1].R), 2 * std::numbers::pi);
    reference_ = hlip::make_whole_body_reference(clock_, measured, steered, q_standing_,
                                                 reference_params_, previous_legs_);
    previous_legs_ = reference_.last_legs;
    return reference_;
  }

  const Model& model() const { return model_; }
  /// The gait clock after the last plan(): its step, stance foot and phase.
  const hlip::GaitClock& clock() const { return clock_; }

 private:
  Model model_;
  Data data_;
  int left_foot_, right_foot_;
  hlip::ReferenceGeneratorParameters reference_params_;
  hlip::GaitParameters gait_;
  bool lagged_phase_;  ///< Conventions::lagged_phase
  Eigen::VectorXd q_standing_;
  double heading_gain_;
  hlip::GaitClock clock_;
  std::optional<hlip::LegAnglesPair> previous_legs_;
  hlip::WholeBodyReference reference_;
};

/// What run_closed_loop asks of a controller at every simulator step: read the measured state
/// and the command, replan when due, and set the step's joint PD target and feed-forward (the
/// simulator's implicit PD does the tracking, docs/walker.md#controllers).
class WalkingController {
 public:
  virtual ~WalkingController() = default;

  /// @param t time of the step
  /// @param q, v the measured state the reference generator reads (with the scenario's noise)
  /// @param q_initial, v_initial the state the MPC starts from: the same, or the clean state
  ///        when the noise reaches the reference only (StateNoiseReach::kReferenceOnly)
  /// @param heading the integral of the commanded yaw rate
  /// @param target arrives holding the current pose; the controller sets the joints' q_ref, v_ref
  /// @param tau arrives holding the disturbances; the controller adds its joint feed-forward
  /// @return whether it replanned: the steps whose time solve_ms_* report
  virtual bool update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                      const Eigen::VectorXd& q_initial, const Eigen::VectorXd& v_initial,
                      const hlip::HlipCommand& command, double heading, sim::PdTarget& target,
                      Eigen::Ref<Eigen::VectorXd> tau) = 0;

  /// update() with one measured state for the reference and the MPC.
  bool update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const hlip::HlipCommand& command,
              double heading, sim::PdTarget& target, Eigen::Ref<Eigen::VectorXd> tau) {
    return update(t, q, v, q, v, command, heading, target, tau);
  }

  /// Gauss-Newton iterations of the last replan (0 when the controller solves nothing).
  virtual int last_iterations() const { return 0; }

  /// The time the next update()'s state estimate was taken [s]; an estimate older than
  /// kMaxStateAge at update() is stale. Without a call the estimate is taken as current.
  void set_measurement_time(double t) { measured_at_ = t; }
  static constexpr double kMaxStateAge = 0.05;  ///< [s]

  /// Replans whose reference or solve failed (a cimpc::Error) or gave non-finite values; the
  /// controller went on with its last good plan (docs/reliability.md).
  int solver_failures() const { return solver_failures_; }
  /// Ticks whose state estimate was non-finite or stale, handled the same way.
  int state_faults() const { return state_faults_; }
  /// Every k-th replan fails on purpose (fault injection for tests; 0: never).
  void inject_solve_failures(int every) { solve_failure_every_ = every; }

 protected:
  // a usable estimate: finite, and not older than kMaxStateAge
  bool state_usable(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& q_initial,
                    const Eigen::VectorXd& v_initial) const {
    if (measured_at_ && t - *measured_at_ > kMaxStateAge + 1e-9) return false;
    return q.allFinite() && v.allFinite() && q_initial.allFinite() && v_initial.allFinite();
  }
  // counts a replan; true when fault injection makes this one fail
  bool injected_failure() {
    ++replans_;
    return solve_failure_every_ > 0 && replans_ % solve_failure_every_ == 0;
  }

  int solver_failures_ = 0, state_faults_ = 0;

 private:
  std::optional<double> measured_at_;
  int solve_failure_every_ = 0, replans_ = 0;
};

}  // namespace cimpc::control
