#pragma once

#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "cimpc/algorithm/jacobian.hpp"
#include "cimpc/contact/compliant_contact.hpp"
#include "cimpc/contact/environment.hpp"
#include "cimpc/contact/signed_distance.hpp"
#include "cimpc/core/assert.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/multibody/model.hpp"
#include "cimpc/spatial/motion.hpp"

namespace cimpc {

/// Scratch of add_contact_generalized_forces, sized once from the model and the environment:
/// with it the call does not allocate.
template <typename Scalar>
struct ContactGeneralizedForceWorkspaceTpl {
  ContactGeneralizedForceWorkspaceTpl(const ModelTpl<Scalar>& model, int num_shapes)
      : Jc(Matrix3X<Scalar>::Zero(3, model.nv)),
        S(Matrix6X<Scalar>::Zero(6, model.nv)),
        dV(S),
        G(S),
        Jch(Jc),
        dc(Jc),
        dp(Jc),
        dn(Jc),
        dvrel(Jc),
        df(Jc),
        dpxf(Jc),
        dfJ(Jc),
        dphi(Eigen::Matrix<Scalar, 1, Eigen::Dynamic>::Zero(1, model.nv)),
        block(MatrixX<Scalar>::Zero(model.nv, model.nv)) {
    CIMPC_CHECK_AS(ConfigError, num_shapes >= 0, "contact workspace: negative number of shapes " << num_shapes);
    pairs.reserve(static_cast<std::size_t>(num_shapes));
    bodies.reserve(static_cast<std::size_t>(model.nbodies));
    dofs.reserve(static_cast<std::size_t>(model.nv));
    group.reserve(static_cast<std::size_t>(model.nv));
  }

  std::vector<SignedDistanceTpl<Scalar>> pairs;
  ContactForceTpl<Scalar> force;
  Matrix3X<Scalar> Jc;  // 3 x nv point Jacobian at the contact point (the evaluated one)
  // the sphere body's chain: DoF index, group (tree depth order, see below), world motion S
  std::vector<int> bodies, dofs, group;
  Matrix6X<Scalar> S, dV, G;
  Matrix3X<Scalar> Jch, dc, dp, dn, dvrel, df, dpxf, dfJ;
  Eigen::Matrix<Scalar, 1, Eigen::Dynamic> dphi;
  MatrixX<Scalar> block;
};

using ContactGeneralizedForceWorkspace = ContactGeneralizedForceWorkspaceTpl<double>;

/// Generalized contact force of every robot sphere against every environment shape within the
/// query cutoff phi_max (docs/contact.md#into-generalized-coordinates):
///   tau -= sum_pairs J_c(q)^T f(phi(q), n(q), v_rel(q, v)),   v_rel = J_c v,
/// J_c = point_jacobian of the sphere's body at the contact point p_WC(q) (the witness-point
/// midpoint, which moves with q through SignedDistance::dp_WC_dc).
/// Needs forward_kinematics(model, data, q) (data.X_WB, data.J at q).
/// Optional outputs, accumulated (+=) in the public tangent layout of configuration.hpp:
///   dtau_dq  exact d tau_c / d q, tangent directions q ⊕ e_j (derivation: same page);
///   dtau_dv  d tau_c / d v = -J_c^T (df/dv_rel) J_c;
///   sphere_forces  net force on each sphere (model.contact_spheres order), overwritten.
/// Derivatives need nv x nv outputs. Free joints must be children of the world (as in cimpc).
/// @return whether any pair lies within the cutoff
template <typename Scalar>
bool add_contact_generalized_forces(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data,
                                    const EnvironmentTpl<Scalar>& environment,
                                    const ContactParametersTpl<Scalar>& parameters,
                                    const std::type_identity_t<Scalar>& phi_max,
                                    ConstRefVectorX<Scalar> v, RefVectorX<Scalar> tau,
                                    ContactGeneralizedForceWorkspaceTpl<Scalar>& ws,
                                    MatrixX<Scalar>* dtau_dq = nullptr,
                                    MatrixX<Scalar>* dtau_dv = nullptr,
                                    Vector3<Scalar>* sphere_forces = nullptr);

namespace internal {

// The chain of `body` in "group" order: root joint first; a free joint contributes its three
// linear DoFs (group g) before its three angular ones (group g + 1). With that order the world
// motion columns obey dS_i/dq_j = S_j x S_i if group(j) < group(i), else 0 (tangent directions
// q ⊕ e_j): a parent joint moves its subtree rigidly by S_j; the base's public columns
// [e; p_B x e] and [0; e] are world-aligned, so only a base translation changes them.
template <typename Scalar>
int build_contact_chain(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int body,
                        ContactGeneralizedForceWorkspaceTpl<Scalar>& ws) {
  ws.bodies.clear();
  ws.dofs.clear();
  ws.group.clear();
  for (int b = body; b > 0; b = model.parent[b]) ws.bodies.push_back(b);
  int g = 0, m = 0;
  for (auto it = ws.bodies.rbegin(); it != ws.bodies.rend(); ++it) {
    const int b = *it, iv = model.idx_v[b];
    if (model.joint_type[b] == JointType::kFree) {
      CIMPC_CHECK_AS(ConfigError, model.parent[b] == 0, "contact derivatives: free joint not at the root");
      const Vector3<Scalar>& p_B = data.X_WB[b].p;
      for (int k = 0; k < 3; ++k) {  // translation: S = [0; e_k]
        ws.S.col(m).setZero();
        ws.S(3 + k, m) = Scalar(1);
        ws.dofs.push_back(iv + 3 + k);
        ws.group.push_back(g);
        ++m;
      }
      for (int k = 0; k < 3; ++k) {  // rotation about p_B: S = [e_k; p_B x e_k]
        const Vector3<Scalar> e = Vector3<Scalar>::Unit(k);
        ws.S.col(m).template head<3>() = e;
        ws.S.col(m).template tail<3>() = p_B.cross(e);
        ws.dofs.push_back(iv + k);
        ws.group.push_back(g + 1);
        ++m;
      }
      g += 2;
      continue;
    }
    for (int k = 0; k < model.nv_joint[b]; ++k) {
      ws.S.col(m) = data.J.col(iv + k);
      ws.dofs.push_back(iv + k);
      ws.group.push_back(g);
      ++m;
    }
    ++g;
  }
  return m;
}

}  // namespace internal

template <typename Scalar>
bool add_contact_generalized_forces(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data,
                                    const EnvironmentTpl<Scalar>& environment,
                                    const ContactParametersTpl<Scalar>& parameters,
                                    const std::type_identity_t<Scalar>& phi_max,
                                    ConstRefVectorX<Scalar> v, RefVectorX<Scalar> tau,
                                    ContactGeneralizedForceWorkspaceTpl<Scalar>& ws,
                                    MatrixX<Scalar>* dtau_dq, MatrixX<Scalar>* dtau_dv,
                                    Vector3<Scalar>* sphere_forces) {
  internal::check_data(model, data);
  CIMPC_CHECK_SIZE(v.size(), model.nv, "v");
  CIMPC_CHECK_SIZE(tau.size(), model.nv, "tau");
  CIMPC_CHECK_SIZE(ws.Jc.cols(), model.nv, "contact workspace (built for another model)");
  if (dtau_dq) {
    CIMPC_CHECK_SIZE(dtau_dq->rows(), model.nv, "dtau_dq (rows)");
    CIMPC_CHECK_SIZE(dtau_dq->cols(), model.nv, "dtau_dq (columns)");
  }
  if (dtau_dv) {
    CIMPC_CHECK_SIZE(dtau_dv->rows(), model.nv, "dtau_dv (rows)");
    CIMPC_CHECK_SIZE(dtau_dv->cols(), model.nv, "dtau_dv (columns)");
  }
  const bool derivatives = dtau_dq != nullptr || dtau_dv != nullptr;
  bool any = false;
  const int nspheres = static_cast<int>(model.contact_spheres.size());
  for (int s = 0; s < nspheres; ++s) {
    const ContactSphereTpl<Scalar>& sphere = model.contact_spheres[s];
    const Vector3<Scalar> c = data.X_WB[sphere.body].act_point(sphere.p_BC);
    if (sphere_forces) sphere_forces[s].setZero();
    calc_signed_distances(environment, c, sphere.radius, phi_max, ws.pairs);
    if (ws.pairs.empty()) continue;
    any = true;

    int m = 0;
    Vector3<Scalar> w_body = Vector3<Scalar>::Zero();
    if (derivatives) {
      // chain quantities shared by the pairs of this sphere:
      //   V = sum_k S_k v_k (body velocity, world, at the origin),
      //   dV/dq_j = S_j x sum_{group(i) > group(j)} S_i v_i,  dc/dq_j = v_j + w_j x c
      m = internal::build_contact_chain(model, data, sphere.body, ws);
      Vector6<Scalar> V = Vector6<Scalar>::Zero();
      for (int k = 0; k < m; ++k) V += ws.S.col(k) * v[ws.dofs[k]];
      w_body = V.template head<3>();
      Vector6<Scalar> V_after = V;  // sum over groups after the current one
      for (int k = 0; k < m;) {
        int end = k;
        while (end < m && ws.group[end] == ws.group[k]) ++end;
        for (int i = k; i < end; ++i) V_after -= ws.S.col(i) * v[ws.dofs[i]];
        for (int i = k; i < end; ++i) {
          ws.dV.col(i) = motion_cross<Scalar>(ws.S.col(i), V_after);
          ws.dc.col(i) = ws.S.col(i).template tail<3>() +
                         ws.S.col(i).template head<3>().cross(c);
        }
        k = end;
      }
    }

    for (const SignedDistanceTpl<Scalar>& pair : ws.pairs) {
      // J_c: translational Jacobian of B's material point at the contact point
      point_jacobian(model, data, sphere.body, pair.p_WC, ws.Jc);
      const Vector3<Scalar> v_rel = ws.Jc * v;
      ContactForceTpl<Scalar>& cf = ws.force;
      if (derivatives) {
        calc_contact_force_derivatives(parameters, pair.phi, pair.n, v_rel, cf);
      } else {
        calc_contact_force(parameters, pair.phi, pair.n, v_rel, cf);
      }
      // tau_contact = -J_c^T f
      tau.noalias() -= ws.Jc.transpose() * cf.f;
      if (sphere_forces) sphere_forces[s] += cf.f;
      if (!derivatives) continue;

      const auto S = ws.S.leftCols(m);
      const Vector3<Scalar>& p = pair.p_WC;
      // J_c restricted to the chain, column k = v_k + w_k x p
      for (int k = 0; k < m; ++k)
        ws.Jch.col(k) = S.col(k).template tail<3>() + S.col(k).template head<3>().cross(p);
      auto Jch = ws.Jch.leftCols(m);
      // dtau/dv = -J_c^T (df/dv_rel) J_c
      ws.dfJ.leftCols(m).noalias() = cf.df_dvrel * Jch;
      if (dtau_dv) {
        ws.block.topLeftCorner(m, m).noalias() = Jch.transpose().lazyProduct(ws.dfJ.leftCols(m));
        for (int k = 0; k < m; ++k)
          for (int i = 0; i < m; ++i) (*dtau_dv)(ws.dofs[i], ws.dofs[k]) -= ws.block(i, k);
      }
      if (!dtau_dq) continue;

      // q-chain: dphi = n^T dc, dn = (dn/dc) dc, dp = (dp_WC/dc) dc,
      //   dv_rel = lin(dV) + ang(dV) x p + w x dp,
      //   df = (df/dphi) dphi + (df/dn) dn + (df/dv_rel) dv_rel
      const auto dc = ws.dc.leftCols(m);
      ws.dphi.leftCols(m).noalias() = pair.dphi_dc.transpose() * dc;
      ws.dn.leftCols(m).noalias() = pair.dn_dc * dc;
      ws.dp.leftCols(m).noalias() = pair.dp_WC_dc * dc;
      for (int k = 0; k < m; ++k) {
        ws.dvrel.col(k) = ws.dV.col(k).template tail<3>() +
                          ws.dV.col(k).template head<3>().cross(p) +
                          w_body.cross(Vector3<Scalar>(ws.dp.col(k)));
        ws.dpxf.col(k) = Vector3<Scalar>(ws.dp.col(k)).cross(cf.f);
      }
      ws.df.leftCols(m).noalias() = cf.df_dphi * ws.dphi.leftCols(m);
      ws.df.leftCols(m).noalias() += cf.df_dn * ws.dn.leftCols(m);
      ws.df.leftCols(m).noalias() += cf.df_dvrel * ws.dvrel.leftCols(m);
      // tau_i = -S_i^T F with F = [p x f; f] (world wrench about the origin):
      //   d tau_i/dq_j = -S_i^T dF_j - (dS_i/dq_j)^T F,
      //   S_i^T dF_j = J_c,i^T df_j + w_i^T (dp_j x f),
      //   (S_j x S_i)^T F = -S_i^T (S_j x* F)   for group(j) < group(i)
      ws.block.topLeftCorner(m, m).noalias() = Jch.transpose().lazyProduct(ws.df.leftCols(m));
      ws.block.topLeftCorner(m, m).noalias() +=
          S.template topRows<3>().transpose().lazyProduct(ws.dpxf.leftCols(m));
      Vector6<Scalar> F;
      F.template head<3>() = p.cross(cf.f);
      F.template tail<3>() = cf.f;
      for (int k = 0; k < m; ++k) ws.G.col(k) = force_cross<Scalar>(S.col(k), F);
      for (int k = 0; k < m; ++k) {
        for (int i = 0; i < m; ++i) {
          Scalar entry = -ws.block(i, k);
          if (ws.group[k] < ws.group[i]) entry += S.col(i).dot(ws.G.col(k));
          (*dtau_dq)(ws.dofs[i], ws.dofs[k]) += entry;
        }
      }
    }
  }
  return any;
}

}  // namespace cimpc
