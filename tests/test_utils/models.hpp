#pragma once

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "cimpc/cimpc.hpp"
#include "cimpc/io/urdf.hpp"

namespace cimpc::test {

/// Path of the project's own Achilles URDF.
inline std::string achilles_urdf_path() {
  return std::string(CIMPC_SOURCE_DIR) + "/examples/achilles/achilles.urdf";
}

/// The paper's standing configuration q0 (examples/achilles/achilles.yaml; quaternion w x y z,
/// base position, left leg, left arm, right leg, right arm: the layout of the models README),
/// normalized.
inline Eigen::VectorXd achilles_q0() {
  Eigen::VectorXd q(25);
  q << 1.0, -0.0, 0.0031, -0.0, 0.0, 0.0, 0.9501,                    //
      0.0, -0.0002, -0.4752, 1.0012, -0.5245, 0.0001, 0.0, 0.0, 0.0,  //
      -0.0, 0.0002, -0.4752, 1.0012, -0.5245, 0.0001, 0.0, 0.0, 0.0;
  q.head<4>().normalize();
  return q;
}

/// Sample models every property test loops over (Crocoddyl-style).
inline std::vector<Model> sample_models() {
  return {build_pendulum<double>(), build_double_pendulum<double>(), build_free_box<double>(),
          build_random_tree<double>(7, false, 11), build_random_tree<double>(9, true, 5),
          build_random_tree<double>(14, true, 23)};
}

/// The sample models plus Achilles from the project's URDF.
inline std::vector<Model> sample_models_with_achilles() {
  std::vector<Model> models = sample_models();
  models.push_back(io::load_urdf(achilles_urdf_path()));
  return models;
}

/// Random state (q on the manifold, v and a in [-1, 1]) from a fixed-seed generator.
struct RandomState {
  Eigen::VectorXd q, v, a;
};

inline RandomState random_state(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  RandomState s;
  s.q = random_configuration(model, rng);
  s.v.resize(model.nv);
  s.a.resize(model.nv);
  for (int i = 0; i < model.nv; ++i) {
    s.v[i] = unit(rng);
    s.a[i] = unit(rng);
  }
  return s;
}

/// Central finite differences of f(x ⊕ h e_k) in the tangent space of the model.
template <typename F>
Eigen::MatrixXd tangent_finite_difference(const Model& model, const Eigen::VectorXd& q, F&& f,
                                          double h = 1e-6) {
  Eigen::MatrixXd out;
  for (int k = 0; k < model.nv; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(model.nv);
    e[k] = h;
    const Eigen::VectorXd fp = f(integrate(model, q, e));
    const Eigen::VectorXd fm = f(integrate(model, q, Eigen::VectorXd(-e)));
    if (out.size() == 0) out.resize(fp.size(), model.nv);
    out.col(k) = (fp - fm) / (2 * h);
  }
  return out;
}

/// Central finite differences of f(x + h e_k) in a vector space.
template <typename F>
Eigen::MatrixXd vector_finite_difference(const Eigen::VectorXd& x, F&& f, double h = 1e-6) {
  Eigen::MatrixXd out;
  for (int k = 0; k < x.size(); ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    const Eigen::VectorXd fp = f(xp), fm = f(xm);
    if (out.size() == 0) out.resize(fp.size(), x.size());
    out.col(k) = (fp - fm) / (2 * h);
  }
  return out;
}

/// max |A - B| / max(1, max |B|).
inline double relative_error(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return (A - B).cwiseAbs().maxCoeff() / std::max(1.0, B.cwiseAbs().maxCoeff());
}

}  // namespace cimpc::test
