#pragma once

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/multibody/configuration.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc::idto {

/// The trajectory optimization problem (docs/method/idto.md#cost):
///
///   min over q_1..q_N   sum_{t=0}^{N-1} h_{t+1} [ |q_t - qn_t|^2_Qq + |v_t - vn_t|^2_Qv + |tau_t|^2_R ]
///                       + |q_N - qn_N|^2_Qf_q + |v_N - vn_N|^2_Qf_v
///
/// with q_0 = q_init, v_0 = v_init fixed, v_t = (q_t ⊖ q_{t-1}) / h_t,
/// a_t = (v_{t+1} - v_t) / h_{t+1} and tau_t = ID(q_{t+1}, v_{t+1}, a_t) including damping and
/// contact. h_t is the length of the interval [t-1, t]: time_step for every t (the IDTO paper's
/// uniform grid), or time_steps[t - 1] when that list is given (knots spaced unevenly,
/// docs/method/idto.md#uneven-knot-spacing).
///
/// Tangent space: "q_t - qn_t" is difference(model, qn_t, q_t), a
/// vector of size nv, so Qq and Qf_q are given per VELOCITY coordinate (size nv) like Qv, R and
/// Qf_v. For a free joint the first three entries weight the world-frame rotation-vector error
/// [rad] and the next three the base position error [m]. A weight w on the raw four
/// quaternion components corresponds to about w / 4 here (|dQ|^2 ~ |theta|^2 / 4;
/// docs/method/idto.md#weights-and-the-tangent-space-position-error).
template <typename Scalar>
struct ProblemDefinitionTpl {
  int num_steps = 0;                 ///< N >= 1: knots t = 0..N
  Scalar time_step = Scalar(0);      ///< dt > 0 [s]: every interval, unless time_steps is given
  /// Optional h_1..h_N [s], each > 0: the interval lengths when the knots are not evenly spaced.
  /// Empty: every interval is time_step. Given: size N, and time_step is not used.
  std::vector<Scalar> time_steps;
  /// Optional s_0..s_{N-1}, each >= 0 and finite: knot t's running cost is weighted
  /// h_{t+1} s_t instead of h_{t+1} (a discounted horizon, docs/method/idto.md#running-weights).
  /// Empty: every s_t is 1. The terminal cost is not scaled.
  std::vector<Scalar> running_weights;
  VectorX<Scalar> q_init;            ///< q_0, size nq (unit quaternions)
  VectorX<Scalar> v_init;            ///< v_0, size nv
  std::vector<VectorX<Scalar>> q_nom;  ///< N + 1 nominal configurations, size nq each
  std::vector<VectorX<Scalar>> v_nom;  ///< N + 1 nominal velocities, size nv each
  VectorX<Scalar> Qq;    ///< running position weight (diagonal, size nv, >= 0)
  VectorX<Scalar> Qv;    ///< running velocity weight (diagonal, size nv, >= 0)
  VectorX<Scalar> R;     ///< torque weight on every generalized force (diagonal, size nv, >= 0)
  VectorX<Scalar> Qf_q;  ///< terminal position weight (diagonal, size nv, >= 0)
  VectorX<Scalar> Qf_v;  ///< terminal velocity weight (diagonal, size nv, >= 0)
  /// Unactuated velocity indices for the equality constraints (tau_t[U] = 0). When
  /// empty (std::nullopt) they are the velocities of the free joints; an empty vector means
  /// fully actuated.
  std::optional<std::vector<int>> unactuated_dofs;

  /// Throws DimensionError (sizes vs the model), ConfigError (N < 1, dt <= 0, negative weight,
  /// bad DoF index) or NumericalError (NaN / inf entries); every message names the field.
  void validate(const ModelTpl<Scalar>& model) const;

  /// h_t, the length of the interval from knot t - 1 to knot t (1 <= t <= N) [s].
  /// Unchecked (the optimizer calls it after validate()).
  Scalar interval(int t) const { return time_steps.empty() ? time_step : time_steps[t - 1]; }
  /// Time of knot t since knot 0 [s]: the sum h_1 + ... + h_t.
  Scalar knot_time(int t) const {
    CIMPC_CHECK_AS(ConfigError, t >= 0 && t <= num_steps,
                   "ProblemDefinition::knot_time: knot " << t << " is not in 0.." << num_steps);
    CIMPC_CHECK_AS(DimensionError, time_steps.empty() || static_cast<int>(time_steps.size()) == num_steps,
                   "ProblemDefinition: 'time_steps' has " << time_steps.size() << " entries, expected num_steps = "
                                                          << num_steps);
    if (time_steps.empty()) return Scalar(t) * time_step;
    Scalar sum(0);
    for (int s = 0; s < t; ++s) sum += time_steps[s];
    return sum;
  }
  /// knot_time(t) for t = 0..N (what the outputs print in their time column), in O(N).
  std::vector<Scalar> knot_times() const {
    (void)knot_time(0);  // the size check
    std::vector<Scalar> times(static_cast<std::size_t>(num_steps) + 1, Scalar(0));
    for (int t = 1; t <= num_steps; ++t) {
      // the same sums as knot_time(t), added in the same order
      times[t] = time_steps.empty() ? Scalar(t) * time_step : Scalar(times[t - 1] + time_steps[t - 1]);
    }
    return times;
  }
};

using ProblemDefinition = ProblemDefinitionTpl<double>;

/// Fills q_nom / v_nom by interpolating from q_start to q_end over the horizon (quaternions by
/// the tangent-space difference), with v_nom the constant rate; convenience for examples.
template <typename Scalar>
void set_linear_nominal(const ModelTpl<Scalar>& model, ProblemDefinitionTpl<Scalar>& problem,
                        ConstRefVectorX<Scalar> q_start, ConstRefVectorX<Scalar> q_end) {
  CIMPC_CHECK_AS(ConfigError, problem.num_steps >= 1, "set_linear_nominal: num_steps must be >= 1");
  const int N = problem.num_steps;
  CIMPC_CHECK_AS(ConfigError, problem.time_steps.empty() || static_cast<int>(problem.time_steps.size()) == N,
                 "set_linear_nominal: time_steps must be empty or hold num_steps entries");
  const std::vector<Scalar> times = problem.knot_times();
  const Scalar horizon = times[N];
  CIMPC_CHECK_AS(ConfigError, horizon > Scalar(0), "set_linear_nominal: time_step must be > 0");
  const VectorX<Scalar> delta = difference(model, q_start, q_end);
  problem.q_nom.assign(N + 1, VectorX<Scalar>(model.nq));
  problem.v_nom.assign(N + 1, delta / horizon);
  for (int t = 0; t <= N; ++t) {
    // the share of the horizon elapsed at knot t (t / N on an even grid)
    const Scalar share = problem.time_steps.empty() ? Scalar(t) / Scalar(N) : times[t] / horizon;
    integrate(model, q_start, VectorX<Scalar>(delta * share), problem.q_nom[t]);
  }
}

namespace internal {

template <typename Scalar>
void check_weight(const VectorX<Scalar>& w, int nv, const char* name) {
  CIMPC_CHECK_SIZE(w.size(), nv, name);
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    const double value = cimpc::value_of(w[i]);
    if (!std::isfinite(value)) {
      throw NumericalError(std::string("ProblemDefinition: '") + name + "' entry " +
                           std::to_string(i) + " is not finite");
    }
    if (value < 0.0) {
      std::ostringstream what;
      what << "ProblemDefinition: '" << name << "' entry " << i << " = " << value
           << " is negative (weights must be >= 0)";
      throw ConfigError(what.str());
    }
  }
}

}  // namespace internal

template <typename Scalar>
void ProblemDefinitionTpl<Scalar>::validate(const ModelTpl<Scalar>& model) const {
  if (num_steps < 1) {
    throw ConfigError("ProblemDefinition: 'num_steps' (N) = " + std::to_string(num_steps) +
                      ", must be >= 1");
  }
  if (time_steps.empty()) {
    const double dt = cimpc::value_of(time_step);
    if (!std::isfinite(dt) || dt <= 0.0) {
      std::ostringstream what;
      what << "ProblemDefinition: 'time_step' (dt) = " << dt << ", must be > 0 and finite";
      throw ConfigError(what.str());
    }
  } else {
    if (static_cast<int>(time_steps.size()) != num_steps) {
      throw DimensionError("ProblemDefinition: 'time_steps' has " + std::to_string(time_steps.size()) +
                           " entries, expected num_steps = " + std::to_string(num_steps) +
                           " (h_1..h_N), or none");
    }
    for (int t = 0; t < num_steps; ++t) {
      const double h = cimpc::value_of(time_steps[t]);
      if (!std::isfinite(h) || h <= 0.0) {
        std::ostringstream what;
        what << "ProblemDefinition: 'time_steps' entry " << t << " = " << h << ", must be > 0 and finite";
        throw ConfigError(what.str());
      }
    }
  }
  if (!running_weights.empty()) {
    if (static_cast<int>(running_weights.size()) != num_steps) {
      throw DimensionError("ProblemDefinition: 'running_weights' has " + std::to_string(running_weights.size()) +
                           " entries, expected num_steps = " + std::to_string(num_steps) + " (s_0..s_{N-1}), or none");
    }
    for (int t = 0; t < num_steps; ++t) {
      const double s = cimpc::value_of(running_weights[t]);
      if (!std::isfinite(s) || s < 0.0) {
        std::ostringstream what;
        what << "ProblemDefinition: 'running_weights' entry " << t << " = " << s << ", must be >= 0 and finite";
        throw ConfigError(what.str());
      }
    }
  }
  check_configuration(model, q_init, "q_init");
  check_vector<Scalar>(v_init, model.nv, "v_init");
  CIMPC_CHECK_SIZE(static_cast<int>(q_nom.size()), num_steps + 1, "q_nom (number of knots)");
  CIMPC_CHECK_SIZE(static_cast<int>(v_nom.size()), num_steps + 1, "v_nom (number of knots)");
  for (int t = 0; t <= num_steps; ++t) {
    const std::string qn = "q_nom[" + std::to_string(t) + "]";
    const std::string vn = "v_nom[" + std::to_string(t) + "]";
    check_configuration(model, q_nom[t], qn.c_str());
    check_vector<Scalar>(v_nom[t], model.nv, vn.c_str());
  }
  internal::check_weight(Qq, model.nv, "Qq");
  internal::check_weight(Qv, model.nv, "Qv");
  internal::check_weight(R, model.nv, "R");
  internal::check_weight(Qf_q, model.nv, "Qf_q");
  internal::check_weight(Qf_v, model.nv, "Qf_v");
  if (unactuated_dofs) {
    std::vector<bool> seen(model.nv, false);
    for (int i : *unactuated_dofs) {
      if (i < 0 || i >= model.nv || seen[i]) {
        throw ConfigError("ProblemDefinition: 'unactuated_dofs' holds the invalid or repeated "
                          "velocity index " + std::to_string(i));
      }
      seen[i] = true;
    }
  }
}

}  // namespace cimpc::idto
