#pragma once

// Problems shared by the idto tests.

#include <random>
#include <vector>

#include "cimpc/idto/trajectory_optimizer.hpp"
#include "test_utils/models.hpp"

namespace cimpc::test {

/// max |x_ij|, 0 for an empty matrix.
inline double max_abs(const Eigen::MatrixXd& x) { return x.size() ? x.cwiseAbs().maxCoeff() : 0.0; }

/// A problem with random positive weights, random nominal and a random trajectory near it.
struct RandomProblem {
  idto::ProblemDefinition problem;
  std::vector<Eigen::VectorXd> q;  // a trajectory to evaluate at (q[0] = q_init)
};

inline RandomProblem random_problem(const Model& model, int N, double dt, std::mt19937& rng,
                                    double spread = 0.3) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> weight(0.1, 2.0);
  const auto random_vector = [&](int n, double scale) {
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x[i] = scale * unit(rng);
    return x;
  };
  const auto random_weights = [&](int n) {
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x[i] = weight(rng);
    return x;
  };
  RandomProblem out;
  idto::ProblemDefinition& p = out.problem;
  p.num_steps = N;
  p.time_step = dt;
  p.q_init = random_configuration(model, rng);
  p.v_init = random_vector(model.nv, 0.5);
  for (int t = 0; t <= N; ++t) {
    p.q_nom.push_back(integrate(model, p.q_init, random_vector(model.nv, spread)));
    p.v_nom.push_back(random_vector(model.nv, 0.5));
  }
  p.Qq = random_weights(model.nv);
  p.Qv = random_weights(model.nv);
  p.R = random_weights(model.nv) * 0.1;
  p.Qf_q = random_weights(model.nv);
  p.Qf_v = random_weights(model.nv);
  out.q.push_back(p.q_init);
  for (int t = 1; t <= N; ++t) {
    out.q.push_back(integrate(model, out.q.back(), random_vector(model.nv, spread * dt * 2)));
  }
  return out;
}

/// The trajectory with knot t moved by dq in the tangent space.
inline std::vector<Eigen::VectorXd> perturbed(const Model& model,
                                              const std::vector<Eigen::VectorXd>& q, int t,
                                              const Eigen::VectorXd& dq) {
  std::vector<Eigen::VectorXd> out = q;
  out[t] = integrate(model, q[t], dq);
  return out;
}

/// The pendulum swing-up of the IDTO example (docs/method/idto.md#pendulum).
inline idto::ProblemDefinition pendulum_swing_up(int N = 40, double dt = 0.05) {
  idto::ProblemDefinition p;
  p.num_steps = N;
  p.time_step = dt;
  p.q_init = Eigen::VectorXd::Zero(1);
  p.v_init = Eigen::VectorXd::Zero(1);
  p.q_nom.assign(N + 1, Eigen::VectorXd::Constant(1, 3.1415));
  p.v_nom.assign(N + 1, Eigen::VectorXd::Zero(1));
  p.Qq = Eigen::VectorXd::Zero(1);
  p.Qv = Eigen::VectorXd::Constant(1, 0.1);
  p.R = Eigen::VectorXd::Constant(1, 5.0);
  p.Qf_q = Eigen::VectorXd::Constant(1, 10.0);
  p.Qf_v = Eigen::VectorXd::Constant(1, 0.1);
  return p;
}

}  // namespace cimpc::test
