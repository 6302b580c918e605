#pragma once

// Eigen's AutoDiffScalar in tests. It cannot add an empty derivative vector to a sized one inside
// a nested expression (docs/contact.md#autodiff-notes), so every constant that meets a variable
// gets explicit zero derivatives of size nd.

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "cimpc/contact/compliant_contact.hpp"
#include "cimpc/contact/environment.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc::test {

using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;

inline void zero_derivatives(AD& x, int nd) { x.derivatives() = Eigen::VectorXd::Zero(nd); }

template <typename Derived>
void zero_derivatives(Eigen::MatrixBase<Derived>& x, int nd) {
  for (Eigen::Index i = 0; i < x.size(); ++i) zero_derivatives(x.coeffRef(i), nd);
}

/// The contact parameters as constants of nd directions.
inline ContactParametersTpl<AD> ad_parameters(const ContactParameters& p, int nd) {
  ContactParametersTpl<AD> out = p.cast<AD>();
  for (AD* x : {&out.stiffness, &out.dissipation_velocity, &out.smoothing,
                &out.friction_coefficient, &out.stiction_velocity})
    zero_derivatives(*x, nd);
  return out;
}

/// The environment as constants of nd directions.
inline EnvironmentTpl<AD> ad_environment(const Environment& env, int nd) {
  EnvironmentTpl<AD> out = env.cast<AD>();
  for (auto& h : out.half_spaces) {
    zero_derivatives(h.n, nd);
    zero_derivatives(h.h, nd);
  }
  for (auto& b : out.boxes) {
    zero_derivatives(b.R_WO, nd);
    zero_derivatives(b.p_WO, nd);
    zero_derivatives(b.half_extents, nd);
  }
  for (auto& s : out.spheres) {
    zero_derivatives(s.p_WO, nd);
    zero_derivatives(s.radius, nd);
  }
  return out;
}

/// The model with its contact spheres as constants of nd directions.
inline ModelTpl<AD> ad_model(const Model& model, int nd) {
  ModelTpl<AD> out = model.cast<AD>();
  for (auto& sphere : out.contact_spheres) {
    zero_derivatives(sphere.p_BC, nd);
    zero_derivatives(sphere.radius, nd);
  }
  return out;
}

}  // namespace cimpc::test
