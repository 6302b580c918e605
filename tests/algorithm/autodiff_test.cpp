#include <catch2/catch.hpp>

#include <random>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "cimpc/cimpc.hpp"
#include "cimpc/io/urdf.hpp"
#include "test_utils/models.hpp"

using namespace cimpc;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;

namespace {

// tau(q ⊕ dq, v + dv, a + da) with (dq, dv, da) the 3 nv autodiff directions at zero
void check_against_autodiff(const Model& model, std::mt19937& rng) {
  const ModelTpl<AD> model_ad = model.cast<AD>();
  DataTpl<AD> data_ad(model_ad);
  Data data(model);
  const auto s = test::random_state(model, rng);
  const int nv = model.nv;
  VectorX<AD> dq(nv), v(nv), a(nv);
  for (int k = 0; k < nv; ++k) {
    dq[k] = AD(0.0, 3 * nv, k);
    v[k] = AD(s.v[k], 3 * nv, nv + k);
    a[k] = AD(s.a[k], 3 * nv, 2 * nv + k);
  }
  const VectorX<AD> q0 = s.q.cast<AD>();
  const VectorX<AD> q = integrate(model_ad, q0, dq);
  const VectorX<AD> tau = rnea(model_ad, data_ad, q, v, a);
  MatrixXd jac(nv, 3 * nv);
  for (int r = 0; r < nv; ++r) jac.row(r) = tau[r].derivatives().transpose();
  compute_rnea_derivatives(model, data, s.q, s.v, s.a);
  CHECK(test::relative_error(data.dtau_dq, jac.leftCols(nv)) < 1e-11);
  CHECK(test::relative_error(data.dtau_dv, jac.middleCols(nv, nv)) < 1e-11);
  CHECK(test::relative_error(data.M, jac.rightCols(nv)) < 1e-11);
}

}  // namespace

TEST_CASE("rnea derivatives match AutoDiffScalar on random trees", "[rnea_derivatives][autodiff]") {
  std::mt19937 rng(21);
  for (const Model& model : test::sample_models()) check_against_autodiff(model, rng);
}

TEST_CASE("rnea derivatives match AutoDiffScalar on Achilles", "[rnea_derivatives][autodiff]") {
  std::mt19937 rng(22);
  const Model model = io::load_urdf(test::achilles_urdf_path());
  for (int trial = 0; trial < 3; ++trial) check_against_autodiff(model, rng);
}
