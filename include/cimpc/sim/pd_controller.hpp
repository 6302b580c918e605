#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "cimpc/core/assert.hpp"
#include "cimpc/multibody/configuration.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc::sim {

/// Joint-space PD with feed-forward for the actuated joints (docs/method/hlip.md#low-level-tracking):
///   u_j = tau*_j - Kp_j (q_j - q*_j) - Kd_j (v_j - v*_j),   |u_j| <= effort_j,
/// returned as a generalized force of size nv (zero on the unactuated base rows).
struct PdGains {
  Eigen::VectorXd kp;  ///< per velocity index (size nv; base entries ignored) [N m/rad]
  Eigen::VectorXd kd;  ///< per velocity index (size nv; base entries ignored) [N m s/rad]
};

class PdController {
 public:
  PdController(const Model& model, const PdGains& gains) : model_(model), gains_(gains) {
    CIMPC_CHECK_SIZE(gains.kp.size(), model.nv, "kp");
    CIMPC_CHECK_SIZE(gains.kd.size(), model.nv, "kd");
    CIMPC_CHECK((gains.kp.array() >= 0).all() && (gains.kd.array() >= 0).all(),
                "PD gains must be non-negative");
    first_actuated_ = model.has_floating_base() ? 6 : 0;
  }

  /// @param q, v measured state; q_ref, v_ref, tau_ff the plan at this time (sizes nq, nv, nv)
  /// @return the saturated generalized force (size nv)
  Eigen::VectorXd compute(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                          const Eigen::VectorXd& q_ref, const Eigen::VectorXd& v_ref,
                          const Eigen::VectorXd& tau_ff) const {
    check_configuration(model_, q, "q");
    check_configuration(model_, q_ref, "q_ref");
    check_vector<double>(v, model_.nv, "v");
    check_vector<double>(v_ref, model_.nv, "v_ref");
    check_vector<double>(tau_ff, model_.nv, "tau_ff");
    // joint errors in the tangent space (q_ref ⊖ q), identical to q_ref - q on joints
    const Eigen::VectorXd dq = difference(model_, q, q_ref);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(model_.nv);
    for (int i = first_actuated_; i < model_.nv; ++i) {
      const double raw = tau_ff[i] + gains_.kp[i] * dq[i] + gains_.kd[i] * (v_ref[i] - v[i]);
      const double limit = model_.effort_limit[i];
      u[i] = std::isfinite(limit) ? std::clamp(raw, -limit, limit) : raw;
    }
    return u;
  }

 private:
  Model model_;
  PdGains gains_;
  int first_actuated_ = 0;
};

}  // namespace cimpc::sim
