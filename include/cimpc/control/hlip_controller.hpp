#pragma once

// The HLIP-only baseline controller.

#include <Eigen/Core>

#include "cimpc/control/walking_controller.hpp"

namespace cimpc::control {

/// HLIP-only baseline (docs/method/hlip.md#hlip-only): the reference at every step (WalkerParameters::reference, 3 knots
/// 5 ms apart); knot 0 and its forward difference to knot 1 are the leg targets, arms at zero,
/// no feed-forward.
class HlipController final : public WalkingController {
 public:
  HlipController(const Biped& biped, const WalkerParameters& params)
      : planner_(biped, params, params.reference),
        layout_(biped.layout),
        ref_dt_(params.reference.options.dt),
        last_q_ref_(biped.model.nq),
        last_v_ref_(biped.model.nv) {}

  using WalkingController::update;
  /// The joint PD acts on the simulator's clean state; q_initial, v_initial are not used. A
  /// failed reference or an unusable estimate keeps the last good joint targets.
  bool update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& q_initial,
              const Eigen::VectorXd& v_initial, const hlip::HlipCommand& command, double heading,
              sim::PdTarget& target, Eigen::Ref<Eigen::VectorXd> /*tau*/) override {
    bool planned = false;
    if (!state_usable(t, q, v, q_initial, v_initial)) {
      ++state_faults_;
    } else if (injected_failure()) {
      ++solver_failures_;
    } else {
      try {
        const hlip::ReferenceTrajectory& ref = planner_.plan(t, q, v, command, heading).reference;
        const Eigen::VectorXd &q0 = ref.q[0], &q1 = ref.q[1];
        planned = q0.allFinite() && q1.allFinite();
        if (planned) {
          for (const auto& leg : layout_.leg_q) {
            for (const int i : leg) {
              target.q_ref[i] = q0[i];
              target.v_ref[i - 1] = (q1[i] - q0[i]) / ref_dt_;
            }
          }
          hlip::zero_arms(target.q_ref, layout_);
        } else {
          ++solver_failures_;
        }
      } catch (const NumericalError&) {  // only numerical failures; another Error is a bug
        ++solver_failures_;
      }
    }
    if (planned) {
      last_q_ref_ = target.q_ref;
      last_v_ref_ = target.v_ref;
      has_target_ = true;
    } else if (has_target_) {
      target.q_ref.tail(last_q_ref_.size() - 7) = last_q_ref_.tail(last_q_ref_.size() - 7);
      target.v_ref.tail(last_v_ref_.size() - 6) = last_v_ref_.tail(last_v_ref_.size() - 6);
    }
    return true;
  }

 private:
  HlipReferencePlanner planner_;
  hlip::BodyLayout layout_;
  double ref_dt_;
  Eigen::VectorXd last_q_ref_, last_v_ref_;  ///< the last good joint targets
  bool has_target_ = false;
};

}  // namespace cimpc::control
