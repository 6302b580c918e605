#pragma once

#include <cmath>
#include <sstream>
#include <string>

#include "cimpc/contact/compliant_contact.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/finite.hpp"
#include "cimpc/core/types.hpp"

namespace cimpc::idto {

/// Globalization of the Gauss-Newton step.
enum class SolverMethod {
  kTrustRegion,  ///< dogleg trust region (docs/method/idto.md#trust-region-method), the default
  kLinesearch,   ///< Armijo backtracking on the Gauss-Newton step (ignores constraints;
                 ///< docs/method/idto.md#line-search-alternative)
};

/// How the partials T+, T0, T- of tau_t are obtained (docs/method/idto.md#partial-derivatives).
enum class DerivativeMethod {
  /// Chain rule from one analytical RNEA derivative per knot
  /// (docs/method/idto.md#analytic-chain-rule).
  kAnalytic,
  /// Central differences of tau_t in the tangent space of q_{t-1}, q_t, q_{t+1} (test oracle
  /// and speed-up reference; 6 nv inverse-dynamics evaluations per knot).
  kCentralDifferences,
};

/// q-partial of the contact term -sum J_c^T f inside DerivativeMethod::kAnalytic (the v-partial
/// is always exact).
enum class ContactDerivativeMethod {
  /// Exact: force-law, signed-distance and second-order kinematic partials
  /// (docs/contact.md#into-generalized-coordinates).
  kAnalytic,
  /// Central differences of the contact term over the DoFs that support a sphere in contact
  /// (two forward kinematics per DoF and knot; test oracle and speed-up reference).
  kCentralDifferences,
};

/// Diagonal scaling of the trust region, D_ii from the Hessian diagonal H_ii
/// (docs/method/idto.md#scaling).
enum class ScalingMethod {
  kSqrt,                ///< min(1, H_ii^(-1/2))
  kAdaptiveSqrt,        ///< min(D_prev, H_ii^(-1/2))
  kDoubleSqrt,          ///< min(1, H_ii^(-1/4)), the default
  kAdaptiveDoubleSqrt,  ///< min(D_prev, H_ii^(-1/4))
};

/// Settings of TrajectoryOptimizerTpl; defaults and what differs from the original IDTO code:
/// docs/method/idto.md#solver-parameter-defaults.
template <typename Scalar>
struct SolverParametersTpl {
  SolverMethod method = SolverMethod::kTrustRegion;
  DerivativeMethod derivatives = DerivativeMethod::kAnalytic;
  ContactDerivativeMethod contact_derivatives = ContactDerivativeMethod::kAnalytic;
  int max_iterations = 100;             ///< iteration budget (also the MPC budget), >= 0
  int max_linesearch_iterations = 50;   ///< Armijo halvings (factor 0.8) before giving up
  Scalar armijo_c = Scalar(1e-4);       ///< sufficient-decrease constant of the line search
  Scalar trust_region_initial = Scalar(0.1);  ///< Delta_0 on a cold start (scaled units)
  Scalar trust_region_max = Scalar(1e5);      ///< Delta_max
  bool scaling = true;
  ScalingMethod scaling_method = ScalingMethod::kDoubleSqrt;
  /// tau_t[U] = 0 on unactuated DoFs, solved as one banded KKT system. Ignored when the
  /// problem has no unactuated DoF (docs/method/idto.md#equality-constraints-on-unactuated-dofs).
  bool equality_constraints = true;
  /// Convergence checks after accepted steps, off by default
  /// (docs/method/idto.md#convergence-criteria).
  bool check_convergence = false;
  Scalar cost_reduction_abs_tol = Scalar(0);
  Scalar cost_reduction_rel_tol = Scalar(0);
  Scalar gradient_abs_tol = Scalar(0);
  Scalar gradient_rel_tol = Scalar(0);
  Scalar step_abs_tol = Scalar(0);
  Scalar step_rel_tol = Scalar(0);
  /// Tangent-space step h of the central differences (DerivativeMethod::kCentralDifferences
  /// and the q-derivative of the contact term).
  Scalar finite_difference_step = Scalar(1e-6);
  int num_threads = 1;  ///< only 1 is implemented; other values are rejected
  /// Global compliant-contact parameters (docs/contact.md#compliant-force-law).
  ContactParametersTpl<Scalar> contact;

  /// Throws ConfigError naming the first invalid field.
  void validate() const {
    const auto fail = [](const std::string& what) {
      throw ConfigError("SolverParameters: " + what);
    };
    const auto positive = [&](const Scalar& x, const char* name) {
      const double value = value_of(x);
      if (!std::isfinite(value) || value <= 0.0) {
        std::ostringstream s;
        s << "'" << name << "' = " << value << ", must be > 0 and finite";
        fail(s.str());
      }
    };
    const auto non_negative = [&](const Scalar& x, const char* name) {
      const double value = value_of(x);
      if (!std::isfinite(value) || value < 0.0) {
        std::ostringstream s;
        s << "'" << name << "' = " << value << ", must be >= 0 and finite";
        fail(s.str());
      }
    };
    if (max_iterations < 0) fail("'max_iterations' must be >= 0");
    if (max_linesearch_iterations < 1) fail("'max_linesearch_iterations' must be >= 1");
    positive(armijo_c, "armijo_c");
    positive(trust_region_initial, "trust_region_initial");
    positive(trust_region_max, "trust_region_max");
    if (trust_region_initial > trust_region_max) {
      fail("'trust_region_initial' exceeds 'trust_region_max'");
    }
    non_negative(cost_reduction_abs_tol, "cost_reduction_abs_tol");
    non_negative(cost_reduction_rel_tol, "cost_reduction_rel_tol");
    non_negative(gradient_abs_tol, "gradient_abs_tol");
    non_negative(gradient_rel_tol, "gradient_rel_tol");
    non_negative(step_abs_tol, "step_abs_tol");
    non_negative(step_rel_tol, "step_rel_tol");
    positive(finite_difference_step, "finite_difference_step");
    contact.validate();
    if (num_threads != 1) fail("'num_threads' = " + std::to_string(num_threads) +
                               ": only 1 thread is implemented");
  }
};

using SolverParameters = SolverParametersTpl<double>;

}  // namespace cimpc::idto
