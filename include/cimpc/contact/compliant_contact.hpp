#pragma once

#include <cmath>
#include <sstream>
#include <type_traits>

#include <Eigen/Core>

#include "cimpc/core/finite.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/types.hpp"

namespace cimpc {

/// Global parameters of the compliant contact model (docs/contact.md#compliant-force-law).
/// Defaults are the original IDTO solver's; every example overrides at least the smoothing.
template <typename Scalar>
struct ContactParametersTpl {
  Scalar stiffness = Scalar(100);             ///< k [N/m], > 0
  Scalar dissipation_velocity = Scalar(0.1);  ///< v_d [m/s], > 0 (Hunt-Crossley 1/v_d)
  Scalar smoothing = Scalar(0.1);             ///< sigma [m], > 0: force-at-a-distance length
  Scalar friction_coefficient = Scalar(0.5);  ///< mu, >= 0
  Scalar stiction_velocity = Scalar(0.05);    ///< v_s [m/s], > 0: friction regularization

  /// Throws cimpc::ConfigError naming the first parameter that is out of range or not finite.
  void validate() const;

  template <typename NewScalar>
  ContactParametersTpl<NewScalar> cast() const {
    ContactParametersTpl<NewScalar> out;
    out.stiffness = NewScalar(stiffness);
    out.dissipation_velocity = NewScalar(dissipation_velocity);
    out.smoothing = NewScalar(smoothing);
    out.friction_coefficient = NewScalar(friction_coefficient);
    out.stiction_velocity = NewScalar(stiction_velocity);
    return out;
  }
};

using ContactParameters = ContactParametersTpl<double>;

/// Force below which a pair is dropped by the query cutoff: sqrt(double epsilon) [N].
inline constexpr double kContactForceEpsilon = 1.4901161193847656e-08;

/// Above this value of -phi/sigma the elastic force is -k phi exactly (the overflow guard):
/// 1 + e^x rounds to e^x in double.
inline constexpr double kSoftplusGuard = 37.0;

/// Result of the force law for one pair, all in W. calc_contact_force fills the values;
/// calc_contact_force_derivatives also fills the partials. The inputs (phi, n, v_rel) are
/// independent: n is an arbitrary 3-vector in the formulas v_n = n^T v_rel,
/// v_t = v_rel - v_n n, f = f_n n + f_t, so df_dn chains with dn/dc of the signed distance.
template <typename Scalar>
struct ContactForceTpl {
  Scalar v_n = Scalar(0);                         ///< normal velocity n^T v_rel (> 0 separating)
  Vector3<Scalar> v_t = Vector3<Scalar>::Zero();  ///< tangential velocity v_rel - v_n n
  Scalar f_c = Scalar(0);                         ///< elastic part f_c(phi) [N]
  Scalar d = Scalar(0);                           ///< dissipation factor d(v_n / v_d)
  Scalar f_n = Scalar(0);                         ///< normal force f_c d >= 0 [N]
  Vector3<Scalar> f_t = Vector3<Scalar>::Zero();  ///< friction force, |f_t| < mu f_n [N]
  Vector3<Scalar> f = Vector3<Scalar>::Zero();    ///< total force on B: f_n n + f_t [N]

  Scalar dfn_dphi = Scalar(0);                          ///< d f_n / d phi
  Vector3<Scalar> dfn_dvrel = Vector3<Scalar>::Zero();  ///< gradient of f_n in v_rel
  Vector3<Scalar> dfn_dn = Vector3<Scalar>::Zero();     ///< gradient of f_n in n
  Vector3<Scalar> df_dphi = Vector3<Scalar>::Zero();    ///< d f / d phi (3)
  Matrix3<Scalar> df_dvrel = Matrix3<Scalar>::Zero();   ///< d f / d v_rel (3x3)
  Matrix3<Scalar> df_dn = Matrix3<Scalar>::Zero();      ///< d f / d n (3x3)
};

using ContactForce = ContactForceTpl<double>;

/// Elastic normal force with force at a distance (docs/contact.md#where-the-law-comes-from):
///   f_c(phi) = sigma k ln(1 + exp(-phi/sigma)),  and f_c = -k phi when -phi/sigma >= 37.
/// Evaluated without overflow for any finite phi; f_c >= 0.
/// @throws NumericalError if phi is not finite; ConfigError if the parameters are invalid
template <typename Scalar>
Scalar elastic_force(const ContactParametersTpl<Scalar>& parameters,
                     const std::type_identity_t<Scalar>& phi);

/// d f_c / d phi = -k / (1 + exp(phi/sigma)), exactly -k under the guard.
template <typename Scalar>
Scalar elastic_force_derivative(const ContactParametersTpl<Scalar>& parameters,
                                const std::type_identity_t<Scalar>& phi);

/// Smoothed Hunt-Crossley factor, s = v_n / v_d:
///   d(s) = 1 - s (s < 0),  (s - 2)^2 / 4 (0 <= s < 2),  0 (s >= 2).  C^1, >= 0.
template <typename Scalar>
Scalar dissipation_factor(const Scalar& s);

/// d'(s) = -1, (s - 2)/2, 0 on the three branches.
template <typename Scalar>
Scalar dissipation_factor_derivative(const Scalar& s);

/// Query cutoff (docs/contact.md#query-cutoff): the distance beyond which
/// f_c < kContactForceEpsilon,
///   phi_max = -sigma ln(exp(eps_f / (sigma k)) - 1)  ~  sigma ln(sigma k / eps_f).
template <typename Scalar>
Scalar query_cutoff_distance(const ContactParametersTpl<Scalar>& parameters);

/// Force on B for one pair: f_n = f_c(phi) d(v_n/v_d),
/// f_t = -mu f_n v_t / sqrt(v_s^2 + |v_t|^2), f = f_n n + f_t (A receives -f).
/// @param phi    signed distance [m]
/// @param n      unit normal from A to B, in W (3)
/// @param v_rel  velocity of B's material point at the contact point relative to A's, in W (3)
/// @return out, values only (derivative members untouched)
/// @throws NumericalError on non-finite inputs or an overflowing force; ConfigError on
///         invalid parameters
template <typename Scalar>
const ContactForceTpl<Scalar>& calc_contact_force(
    const ContactParametersTpl<Scalar>& parameters, const std::type_identity_t<Scalar>& phi,
    const std::type_identity_t<Vector3<Scalar>>& n,
    const std::type_identity_t<Vector3<Scalar>>& v_rel, ContactForceTpl<Scalar>& out);

/// Same as calc_contact_force plus the exact partials (docs/contact.md#exact-partials), with
/// a = n - mu t, t = v_t / rho, rho = sqrt(v_s^2 + |v_t|^2), T = (I - t t^T) / rho:
///   df/dphi  = f_c'(phi) d a
///   df/dv_rel = a (f_c d'/v_d) n^T - mu f_n T (I - n n^T)
///   df/dn    = a (f_c d'/v_d) v_rel^T + f_n I + mu f_n T (n v_rel^T + v_n I)
/// Finite at zero slip (rho = v_s) and at the branch points of d (d is C^1).
template <typename Scalar>
const ContactForceTpl<Scalar>& calc_contact_force_derivatives(
    const ContactParametersTpl<Scalar>& parameters, const std::type_identity_t<Scalar>& phi,
    const std::type_identity_t<Vector3<Scalar>>& n,
    const std::type_identity_t<Vector3<Scalar>>& v_rel, ContactForceTpl<Scalar>& out);

namespace internal {

// log(1 + y) for small y >= 0; std::log1p keeps full relative precision far from contact,
// other scalars (autodiff, used in tests) take the plain form.
template <typename Scalar>
Scalar contact_log1p(const Scalar& y) {
  using std::log;
  if constexpr (std::is_floating_point_v<Scalar>) {
    return std::log1p(y);
  } else {
    return log(Scalar(1) + y);
  }
}

template <typename Scalar>
Scalar contact_expm1(const Scalar& y) {
  using std::exp;
  if constexpr (std::is_floating_point_v<Scalar>) {
    return std::expm1(y);
  } else {
    return exp(y) - Scalar(1);
  }
}

// ln(1 + e^x) without overflow: x + ln(1 + e^-x) for x >= 0, ln(1 + e^x) otherwise.
template <typename Scalar>
Scalar softplus(const Scalar& x) {
  using std::exp;
  if (x >= Scalar(0)) return x + contact_log1p<Scalar>(exp(-x));
  return contact_log1p<Scalar>(exp(x));
}

// 1 / (1 + e^-x), the derivative of softplus, without overflow.
template <typename Scalar>
Scalar logistic(const Scalar& x) {
  using std::exp;
  if (x >= Scalar(0)) return Scalar(1) / (Scalar(1) + exp(-x));
  const Scalar e = exp(x);
  return e / (Scalar(1) + e);
}

template <typename Scalar>
Scalar elastic_force_unchecked(const ContactParametersTpl<Scalar>& p, const Scalar& phi) {
  const Scalar x = -phi / p.smoothing;
  // the guard: the linear spring exactly, deep in penetration
  if (x >= Scalar(kSoftplusGuard)) return -p.stiffness * phi;
  return p.smoothing * p.stiffness * softplus(x);
}

template <typename Scalar>
Scalar elastic_force_derivative_unchecked(const ContactParametersTpl<Scalar>& p,
                                          const Scalar& phi) {
  const Scalar x = -phi / p.smoothing;
  if (x >= Scalar(kSoftplusGuard)) return -p.stiffness;
  // -k / (1 + e^{phi/sigma}) = -k logistic(-phi/sigma)
  return -p.stiffness * logistic(x);
}

template <typename Scalar>
void check_contact_inputs(const Scalar& phi, const Vector3<Scalar>& n,
                          const Vector3<Scalar>& v_rel) {
  if (!cimpc::is_finite(phi) || !n.allFinite() || !v_rel.allFinite()) {
    std::ostringstream what;
    what << "compliant contact: non-finite input (phi " << phi << ", n " << n.transpose()
         << ", v_rel " << v_rel.transpose() << ")";
    throw NumericalError(what.str());
  }
}

template <typename Scalar>
void check_contact_output(const ContactForceTpl<Scalar>& out) {
  if (!out.f.allFinite()) {
    std::ostringstream what;
    what << "compliant contact: the force overflowed (f_n " << out.f_n << ", |v_t|^2 "
         << out.v_t.squaredNorm() << ")";
    throw NumericalError(what.str());
  }
}

// the force law shared by the value and derivative entry points; returns rho.
template <typename Scalar>
Scalar contact_force_values(const ContactParametersTpl<Scalar>& p, const Scalar& phi,
                            const Vector3<Scalar>& n, const Vector3<Scalar>& v_rel,
                            ContactForceTpl<Scalar>& out) {
  using std::sqrt;
  // normal and tangential relative velocity
  out.v_n = n.dot(v_rel);
  out.v_t = v_rel - out.v_n * n;
  // normal force f_c(phi) d(v_n / v_d)
  out.f_c = elastic_force_unchecked<Scalar>(p, phi);
  out.d = dissipation_factor<Scalar>(out.v_n / p.dissipation_velocity);
  out.f_n = out.f_c * out.d;
  // regularized Coulomb friction; rho >= v_s > 0, so v_t = 0 is safe
  const Scalar rho = sqrt(p.stiction_velocity * p.stiction_velocity + out.v_t.squaredNorm());
  out.f_t = (-p.friction_coefficient * out.f_n / rho) * out.v_t;
  out.f = out.f_n * n + out.f_t;
  return rho;
}

}  // namespace internal

template <typename Scalar>
void ContactParametersTpl<Scalar>::validate() const {
  const auto require = [](const Scalar& value, bool allow_zero, const char* name,
                          const char* symbol) {
    const bool finite = cimpc::is_finite(value);
    const bool in_range = allow_zero ? value >= Scalar(0) : value > Scalar(0);
    if (!finite || !in_range) {
      std::ostringstream what;
      what << "contact parameters: " << name << " (" << symbol << ") = " << value << ", must be "
           << (allow_zero ? ">= 0" : "> 0") << " and finite";
      throw ConfigError(what.str());
    }
  };
  require(stiffness, false, "stiffness", "k");
  require(dissipation_velocity, false, "dissipation_velocity", "v_d");
  require(smoothing, false, "smoothing", "sigma");
  require(friction_coefficient, true, "friction_coefficient", "mu");
  require(stiction_velocity, false, "stiction_velocity", "v_s");
}

template <typename Scalar>
Scalar elastic_force(const ContactParametersTpl<Scalar>& parameters,
                     const std::type_identity_t<Scalar>& phi) {
  parameters.validate();
  if (!cimpc::is_finite(phi)) throw NumericalError("elastic_force: phi is not finite");
  return internal::elastic_force_unchecked<Scalar>(parameters, phi);
}

template <typename Scalar>
Scalar elastic_force_derivative(const ContactParametersTpl<Scalar>& parameters,
                                const std::type_identity_t<Scalar>& phi) {
  parameters.validate();
  if (!cimpc::is_finite(phi)) {
    throw NumericalError("elastic_force_derivative: phi is not finite");
  }
  return internal::elastic_force_derivative_unchecked<Scalar>(parameters, phi);
}

template <typename Scalar>
Scalar dissipation_factor(const Scalar& s) {
  if (s < Scalar(0)) return Scalar(1) - s;
  if (s < Scalar(2)) return Scalar(0.25) * (s - Scalar(2)) * (s - Scalar(2));
  return Scalar(0);
}

template <typename Scalar>
Scalar dissipation_factor_derivative(const Scalar& s) {
  if (s < Scalar(0)) return Scalar(-1);
  if (s < Scalar(2)) return Scalar(0.5) * (s - Scalar(2));
  return Scalar(0);
}

template <typename Scalar>
Scalar query_cutoff_distance(const ContactParametersTpl<Scalar>& parameters) {
  using std::log;
  parameters.validate();
  // solve f_c(phi) = eps_f: ln(1 + e^{-phi/sigma}) = eps_f / (sigma k)
  const Scalar sigma_k = parameters.smoothing * parameters.stiffness;
  return -parameters.smoothing *
         log(internal::contact_expm1<Scalar>(Scalar(kContactForceEpsilon) / sigma_k));
}

template <typename Scalar>
const ContactForceTpl<Scalar>& calc_contact_force(
    const ContactParametersTpl<Scalar>& parameters, const std::type_identity_t<Scalar>& phi,
    const std::type_identity_t<Vector3<Scalar>>& n,
    const std::type_identity_t<Vector3<Scalar>>& v_rel, ContactForceTpl<Scalar>& out) {
  parameters.validate();
  internal::check_contact_inputs(phi, n, v_rel);
  internal::contact_force_values(parameters, phi, n, v_rel, out);
  internal::check_contact_output(out);
  return out;
}

template <typename Scalar>
const ContactForceTpl<Scalar>& calc_contact_force_derivatives(
    const ContactParametersTpl<Scalar>& parameters, const std::type_identity_t<Scalar>& phi,
    const std::type_identity_t<Vector3<Scalar>>& n,
    const std::type_identity_t<Vector3<Scalar>>& v_rel, ContactForceTpl<Scalar>& out) {
  parameters.validate();
  internal::check_contact_inputs(phi, n, v_rel);
  const Scalar rho = internal::contact_force_values(parameters, phi, n, v_rel, out);
  internal::check_contact_output(out);

  const Scalar& mu = parameters.friction_coefficient;
  const Matrix3<Scalar> identity = Matrix3<Scalar>::Identity();
  // f = f_n a with a = n - mu t, t = v_t / rho
  const Vector3<Scalar> t = out.v_t / rho;
  const Vector3<Scalar> a = n - mu * t;
  // dt/dv_t = (I - t t^T) / rho
  const Matrix3<Scalar> dt_dvt = (identity - t * t.transpose()) / rho;

  // f_n partials: f_c' d in phi; f_c d'(s) / v_d times dv_n (= n dv_rel + v_rel dn)
  const Scalar dfn_dvn =
      out.f_c * dissipation_factor_derivative<Scalar>(out.v_n / parameters.dissipation_velocity) /
      parameters.dissipation_velocity;
  out.dfn_dphi = internal::elastic_force_derivative_unchecked<Scalar>(parameters, phi) * out.d;
  out.dfn_dvrel = dfn_dvn * n;
  out.dfn_dn = dfn_dvn * v_rel;

  // dv_t/dv_rel = I - n n^T; dv_t/dn = -(n v_rel^T + v_n I)
  out.df_dphi = out.dfn_dphi * a;
  out.df_dvrel =
      a * out.dfn_dvrel.transpose() - (mu * out.f_n) * dt_dvt * (identity - n * n.transpose());
  out.df_dn = a * out.dfn_dn.transpose() + out.f_n * identity +
              (mu * out.f_n) * dt_dvt * (n * v_rel.transpose() + out.v_n * identity);
  return out;
}

}  // namespace cimpc
