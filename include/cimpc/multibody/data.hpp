#pragma once

#include <vector>

#include "cimpc/core/types.hpp"
#include "cimpc/multibody/model.hpp"
#include "cimpc/spatial/transform.hpp"

namespace cimpc {

/// Every result of the algorithms for one evaluation, sized once from a Model.
///
/// Spatial quantities of bodies are expressed in the world frame W at the world origin
/// (Featherstone's "spatial" representation, as in Pinocchio's derivative algorithms), which
/// lets every tree pass add up quantities of different bodies without transforms.
///
/// Internal coordinates: for a floating base the algorithms work with the body-frame base
/// velocity v_int = [R^T w_WB; R^T v_WB] (so that its motion subspace is constant in the body
/// frame); entry points convert from and to the public layout of configuration.hpp.
template <typename Scalar>
struct DataTpl {
  explicit DataTpl(const ModelTpl<Scalar>& model)
      : nq(model.nq),
        nv(model.nv),
        nbodies(model.nbodies),
        X_WB(model.nbodies),
        V(model.nbodies, Vector6<Scalar>::Zero()),
        A(model.nbodies, Vector6<Scalar>::Zero()),
        I_W(model.nbodies, Matrix6<Scalar>::Zero()),
        h(model.nbodies, Vector6<Scalar>::Zero()),
        F(model.nbodies, Vector6<Scalar>::Zero()),
        Ycrb(model.nbodies, Matrix6<Scalar>::Zero()),
        doYcrb(model.nbodies, Matrix6<Scalar>::Zero()),
        Ia(model.nbodies, Matrix6<Scalar>::Zero()),
        pA(model.nbodies, Vector6<Scalar>::Zero()),
        D_inv(model.nbodies, Matrix6<Scalar>::Zero()),
        X_WF(model.frames.size()),
        J(6, model.nv),
        dVdq(6, model.nv),
        dAdq(6, model.nv),
        dAdv(6, model.nv),
        U(6, model.nv),
        v_int(model.nv),
        a_int(model.nv),
        tau_int(model.nv),
        u(model.nv),
        tau(model.nv),
        ddq(model.nv),
        g(model.nv),
        nle(model.nv),
        M(model.nv, model.nv),
        M_int(model.nv, model.nv),
        Minv(model.nv, model.nv),
        dtau_dq(model.nv, model.nv),
        dtau_dv(model.nv, model.nv),
        ddq_dq(model.nv, model.nv),
        ddq_dv(model.nv, model.nv),
        ddq_dtau(model.nv, model.nv),
        J_com(3, model.nv),
        M_llt(model.nv) {
    J.setZero();
    dVdq.setZero();
    dAdq.setZero();
    dAdv.setZero();
    U.setZero();
    v_int.setZero();
    a_int.setZero();
    tau_int.setZero();
    u.setZero();
    tau.setZero();
    ddq.setZero();
    g.setZero();
    nle.setZero();
    M.setZero();
    M_int.setZero();
    Minv.setZero();
    dtau_dq.setZero();
    dtau_dv.setZero();
    ddq_dq.setZero();
    ddq_dv.setZero();
    ddq_dtau.setZero();
    J_com.setZero();
    com.setZero();
    v_com.setZero();
    h_G.setZero();
    f_ext_W.assign(model.nbodies, Vector6<Scalar>::Zero());
  }

  int nq, nv, nbodies;  // of the model this Data was built for

  // per body, world frame
  std::vector<TransformTpl<Scalar>> X_WB;  ///< body placements
  std::vector<Vector6<Scalar>> V;          ///< spatial velocities [w; v at world origin]
  std::vector<Vector6<Scalar>> A;          ///< spatial accelerations, offset by -gravity
  std::vector<Matrix6<Scalar>> I_W;        ///< spatial inertias about the world origin (ABA, RNEA derivatives)
  std::vector<Vector6<Scalar>> h;          ///< momenta I_W V
  std::vector<Vector6<Scalar>> F;          ///< body forces, then subtree forces after rnea
  std::vector<Matrix6<Scalar>> Ycrb;       ///< composite inertias of subtrees
  std::vector<Matrix6<Scalar>> doYcrb;     ///< their velocity variation (derivatives)
  std::vector<Matrix6<Scalar>> Ia;         ///< articulated inertias (aba)
  std::vector<Vector6<Scalar>> pA;         ///< articulated bias forces (aba)
  std::vector<Matrix6<Scalar>> D_inv;      ///< inverse of S^T Ia S per joint (aba)
  std::vector<Vector6<Scalar>> f_ext_W;    ///< external forces in world (rnea, aba)
  std::vector<TransformTpl<Scalar>> X_WF;  ///< frame placements

  // per velocity coordinate, world frame, internal coordinates
  Matrix6X<Scalar> J;     ///< joint motion subspaces S (the world joint Jacobian)
  Matrix6X<Scalar> dVdq;  ///< V_parent x S
  Matrix6X<Scalar> dAdq;  ///< A_parent x S + V_parent x (V_parent x S)
  Matrix6X<Scalar> dAdv;  ///< V x S + V_parent x S
  Matrix6X<Scalar> U;     ///< Ia S (aba)

  VectorX<Scalar> v_int, a_int, tau_int, u;  ///< internal-coordinate scratch

  VectorX<Scalar> tau;   ///< rnea result
  VectorX<Scalar> ddq;   ///< aba result
  VectorX<Scalar> g;     ///< generalized gravity
  VectorX<Scalar> nle;   ///< nonlinear effects C v + g
  MatrixX<Scalar> M;     ///< mass matrix (public layout; crba fills it whole)
  MatrixX<Scalar> M_int; ///< mass matrix in internal coordinates
  MatrixX<Scalar> Minv;  ///< inverse mass matrix (aba derivatives)
  MatrixX<Scalar> dtau_dq, dtau_dv;           ///< rnea derivatives (tangent space in q)
  MatrixX<Scalar> ddq_dq, ddq_dv, ddq_dtau;   ///< aba derivatives

  Vector3<Scalar> com, v_com;
  Matrix3X<Scalar> J_com;
  Vector6<Scalar> h_G;  ///< centroidal momentum [angular about the COM; linear]

  Eigen::LLT<MatrixX<Scalar>> M_llt;
};

using Data = DataTpl<double>;

}  // namespace cimpc
