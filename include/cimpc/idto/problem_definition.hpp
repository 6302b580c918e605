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
///   min over q_1..q_N   dt sum_{t=0}^{N-1} [ |q_t - qn_t|^2_Qq + |v_t - vn_t|^2_Qv + |tau_t|^2_R ]
///                       + |q_N - qn_N|^2_Qf_q + |v_N - vn_N|^2_Qf_v
///
/// with q_0 = q_init, v_0 = v_init fixed, v_t = (q_t ⊖ q_{t-1}) / dt, a_t = (v_{t+1} - v_t) / dt
/// and tau_t = ID(q_{t+1}, v_{t+1}, a_t) including damping and contact.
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
  Scalar time_step = Scalar(0);      ///< dt > 0 [s]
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
};

using ProblemDefinition = ProblemDefinitionTpl<double>;

/// Fills q_nom / v_nom by interpolating from q_start to q_end over the horizon (quaternions by
/// the tangent-space difference), with v_nom the constant rate; convenience for examples.
template <typename Scalar>
void set_linear_nominal(const ModelTpl<Scalar>& model, ProblemDefinitionTpl<Scalar>& problem,
                        ConstRefVectorX<Scalar> q_start, ConstRefVectorX<Scalar> q_end) {
  CIMPC_CHECK_AS(ConfigError, problem.num_steps >= 1, "set_linear_nominal: num_steps must be >= 1");
  CIMPC_CHECK_AS(ConfigError, problem.time_step > Scalar(0), "set_linear_nominal: time_step must be > 0");
  const VectorX<Scalar> delta = difference(model, q_start, q_end);
  const int N = problem.num_steps;
  problem.q_nom.assign(N + 1, VectorX<Scalar>(model.nq));
  problem.v_nom.assign(N + 1, delta / (Scalar(N) * problem.time_step));
  for (int t = 0; t <= N; ++t) {
    integrate(model, q_start, VectorX<Scalar>(delta * (Scalar(t) / Scalar(N))), problem.q_nom[t]);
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
  const double dt = cimpc::value_of(time_step);
  if (!std::isfinite(dt) || dt <= 0.0) {
    std::ostringstream what;
    what << "ProblemDefinition: 'time_step' (dt) = " << dt << ", must be > 0 and finite";
    throw ConfigError(what.str());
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
