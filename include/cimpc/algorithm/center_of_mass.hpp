#pragma once

#include "cimpc/algorithm/jacobian.hpp"
#include "cimpc/algorithm/kinematics.hpp"

namespace cimpc {

/// Centre of mass c = sum m_b c_b / m (world). Needs forward_kinematics(q) first; with
/// forward_kinematics(q, v) also its velocity. Fills data.com and data.v_com.
template <typename Scalar>
const Vector3<Scalar>& center_of_mass(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                      bool with_velocity = false) {
  internal::check_data(model, data);
  const Scalar m = model.total_mass();
  CIMPC_CHECK_AS(ConfigError, cimpc::value_of(m) > 0.0, "center_of_mass: the model has no mass");
  data.com.setZero();
  data.v_com.setZero();
  for (int b = 1; b < model.nbodies; ++b) {
    const Vector3<Scalar> c_W = data.X_WB[b].act_point(model.inertia[b].com);
    data.com += model.inertia[b].mass * c_W;
    if (with_velocity) {
      const Vector3<Scalar> w = data.V[b].template head<3>();
      data.v_com += model.inertia[b].mass * (Vector3<Scalar>(data.V[b].template tail<3>()) + w.cross(c_W));
    }
  }
  data.com /= m;
  data.v_com /= m;
  return data.com;
}

/// 3 x nv Jacobian of the centre of mass, v_com = J_com v. Needs forward_kinematics(q).
/// @return data.J_com
template <typename Scalar>
const Matrix3X<Scalar>& center_of_mass_jacobian(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data) {
  internal::check_data(model, data);
  const Scalar m = model.total_mass();
  CIMPC_CHECK_AS(ConfigError, cimpc::value_of(m) > 0.0, "center_of_mass_jacobian: the model has no mass");
  data.J_com.setZero();
  Matrix3X<Scalar> J_point(3, model.nv);
  for (int b = 1; b < model.nbodies; ++b) {
    const Vector3<Scalar> c_W = data.X_WB[b].act_point(model.inertia[b].com);
    point_jacobian(model, data, b, c_W, J_point);
    data.J_com += (model.inertia[b].mass / m) * J_point;
  }
  return data.J_com;
}

/// Centroidal momentum h_G = [angular momentum about the COM; linear momentum] (world axes).
/// Needs forward_kinematics(q, v). Fills data.h_G (and data.com, data.v_com).
template <typename Scalar>
const Vector6<Scalar>& centroidal_momentum(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data) {
  center_of_mass(model, data, true);
  Vector6<Scalar> h_O = Vector6<Scalar>::Zero();
  for (int b = 1; b < model.nbodies; ++b)
    h_O += model.inertia[b].transformed(data.X_WB[b]).matrix() * data.V[b];
  // shift the angular part from the world origin to the COM: n_G = n_O - c x f
  data.h_G.template head<3>() = h_O.template head<3>() - data.com.cross(Vector3<Scalar>(h_O.template tail<3>()));
  data.h_G.template tail<3>() = h_O.template tail<3>();
  return data.h_G;
}

/// Kinetic energy 1/2 sum V_b^T I_b V_b = 1/2 v^T M v. Needs forward_kinematics(q, v).
template <typename Scalar>
Scalar kinetic_energy(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data) {
  internal::check_data(model, data);
  Scalar T(0);
  for (int b = 1; b < model.nbodies; ++b)
    T += data.V[b].dot(model.inertia[b].transformed(data.X_WB[b]).matrix() * data.V[b]);
  return T / Scalar(2);
}

/// Potential energy -sum m_b g^T c_b. Needs forward_kinematics(q).
template <typename Scalar>
Scalar potential_energy(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data) {
  internal::check_data(model, data);
  Scalar U(0);
  for (int b = 1; b < model.nbodies; ++b)
    U -= model.inertia[b].mass * model.gravity.dot(data.X_WB[b].act_point(model.inertia[b].com));
  return U;
}

}  // namespace cimpc
