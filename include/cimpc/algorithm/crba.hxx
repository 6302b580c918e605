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
  // backward: column block of b against every ancestor j (upper triangle), then accumulate
  for (int b = model.nbodies - 1; b > 0; --b) {
    const int iv = model.idx_v[b], nvb = model.nv_joint[b];
    data.U.middleCols(iv, nvb).noalias() = data.Ycrb[b] * data.J.middleCols(iv, nvb);
    for (int j = b; j > 0; j = model.parent[j]) {
      const int jv = model.idx_v[j], nvj = model.nv_joint[j];
      data.M_int.block(jv, iv, nvj, nvb).noalias() =
          data.J.middleCols(jv, nvj).transpose() * data.U.middleCols(iv, nvb);
    }
    if (model.parent[b] > 0) data.Ycrb[model.parent[b]] += data.Ycrb[b];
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
