#pragma once

#include "cimpc/algorithm/crba.hpp"

namespace cimpc {

template <typename Scalar>
const MatrixX<Scalar>& crba(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                            ConstRefVectorX<Scalar> q) {
  internal::check_data(model, data);
  check_configuration(model, q);
  internal::forward_pass<Scalar>(model, data, q, nullptr, nullptr, Vector6<Scalar>::Zero());
  for (int b = 1; b < model.nbodies; ++b) data.Ycrb[b] = internal::world_inertia(model, data, b);
  // backward: column block of b against every ancestor j (upper triangle), then accumulate;
  // fixed-size products, since joints have one dof or six (the free base under the world)
  for (int b = model.nbodies - 1; b > 0; --b) {
    const int iv = model.idx_v[b], p = model.parent[b];
    if (model.nv_joint[b] == 6) {
      data.U.template middleCols<6>(iv).noalias() = data.Ycrb[b] * data.J.template middleCols<6>(iv);
      data.M_int.template block<6, 6>(iv, iv).noalias() =
          data.J.template middleCols<6>(iv).transpose() * data.U.template middleCols<6>(iv);
    } else {
      const Vector6<Scalar> F = data.Ycrb[b] * data.J.col(iv);
      for (int j = b; j > 0; j = model.parent[j]) {
        const int jv = model.idx_v[j];
        if (model.nv_joint[j] == 6)
          data.M_int.template block<6, 1>(jv, iv).noalias() =
              data.J.template middleCols<6>(jv).transpose() * F;
        else
          data.M_int(jv, iv) = data.J.col(jv).dot(F);
      }
    }
    if (p > 0) data.Ycrb[p] += data.Ycrb[b];
  }
  for (int c = 0; c < model.nv; ++c)
    for (int r = c + 1; r < model.nv; ++r) data.M_int(r, c) = data.M_int(c, r);
  data.M = data.M_int;
  const Matrix3<Scalar> R = internal::base_rotation(model, q);
  internal::rotate_base_rows(model, R, data.M);
  internal::rotate_base_cols(model, R, data.M);
  return data.M;
}

}  // namespace cimpc
