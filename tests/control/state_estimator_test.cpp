// The state estimator (control/state_estimator.hpp): exact on the motion its model describes,
// the error variance of the filter's own linear recursion under measurement noise, unit
// quaternions, and measurements that are not finite.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "cimpc/control/state_estimator.hpp"
#include "cimpc/multibody/sample_models.hpp"

using namespace cimpc;

TEST_CASE("estimator: exact on a constant-velocity motion of a floating body", "[estimator]") {
  const Model model = build_free_box<double>();
  control::StateEstimatorParameters params;
  const double dt = 1e-3;
  control::StateEstimator estimator(model, params, dt);
  Eigen::VectorXd q0 = neutral(model), v(6);
  v << 0.4, -0.2, 0.7, 0.3, 0.1, -0.5;  // a spin about a tilted axis and a drift
  for (int k = 0; k <= 2000; ++k) {
    const Eigen::VectorXd q = integrate(model, q0, Eigen::VectorXd(k * dt * v));
    estimator.update(q, v);
    CHECK(difference(model, estimator.q(), q).cwiseAbs().maxCoeff() < 1e-9);
    CHECK((estimator.v() - v).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("estimator: error variance of the filter's recursion, well below the noise",
          "[estimator]") {
  // a static pendulum measured with N(0, s^2) noise: the error obeys e+ = (I - K) F e + K n, so
  // its stationary covariance solves S = A S A^T + s^2 K K^T, A = (I - K) F (Lyapunov), with
  // the converged gain K of the filter's own Riccati recursion
  const Model model = build_pendulum<double>();
  control::StateEstimatorParameters params;
  params.measurement_std = 0.05;
  params.acceleration_std = 50.0;
  const double dt = 1e-3, s = params.measurement_std;
  control::StateEstimator estimator(model, params, dt);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, s);
  const double q_true = 0.3;
  Eigen::VectorXd q(1), v(1);
  double sum_p = 0, sum_p2 = 0, sum_v2 = 0;
  int count = 0;
  for (int k = 0; k < 1000000; ++k) {
    q[0] = q_true + noise(rng);
    v[0] = noise(rng);
    estimator.update(q, v);
    if (k < 5000) continue;  // the filter's transient
    const double ep = estimator.q()[0] - q_true, ev = estimator.v()[0];
    sum_p += ep;
    sum_p2 += ep * ep;
    sum_v2 += ev * ev;
    ++count;
  }
  // the filter's gain, from its covariance after convergence: K = P- (P- + R)^-1, with P- the
  // prediction of the stored (corrected) covariance
  Eigen::Matrix2d F;
  F << 1, dt, 0, 1;
  Eigen::Matrix2d Q;
  Q << std::pow(dt, 4) / 4, std::pow(dt, 3) / 2, std::pow(dt, 3) / 2, dt * dt;
  const Eigen::Matrix2d P_pred = F * estimator.covariance() * F.transpose() +
                                 params.acceleration_std * params.acceleration_std * Q;
  const Eigen::Matrix2d K = P_pred * (P_pred + s * s * Eigen::Matrix2d::Identity()).inverse();
  const Eigen::Matrix2d A = (Eigen::Matrix2d::Identity() - K) * F;
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  for (int i = 0; i < 100000; ++i) S = A * S * A.transpose() + s * s * K * K.transpose();
  const double var_p = sum_p2 / count, var_v = sum_v2 / count;
  INFO("position std " << std::sqrt(var_p) << " (predicted " << std::sqrt(S(0, 0))
                       << "), velocity std " << std::sqrt(var_v) << " (predicted "
                       << std::sqrt(S(1, 1)) << ")");
  CHECK(std::abs(sum_p / count) < 0.2 * std::sqrt(S(0, 0)));  // unbiased
  // the position error is correlated over about 1 s (K_pp ~ dt): 1000 s give some 500
  // independent samples, a relative standard error of about 6 % on its variance
  CHECK(var_p == Approx(S(0, 0)).epsilon(0.2));
  CHECK(var_v == Approx(S(1, 1)).epsilon(0.05));
  // and it is a filter: the errors are a fraction of the measurement noise
  CHECK(std::sqrt(var_p) < 0.25 * s);
  CHECK(std::sqrt(var_v) < 0.75 * s);  // 0.67 s at acceleration_std 50
}

TEST_CASE("estimator: noisy floating base keeps a unit quaternion", "[estimator]") {
  const Model model = build_free_box<double>();
  control::StateEstimator estimator(model, {}, 1e-3);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  const Eigen::VectorXd q_true = neutral(model);
  for (int k = 0; k < 5000; ++k) {
    Eigen::VectorXd q = q_true, v = Eigen::VectorXd::Zero(6);
    for (int i = 0; i < q.size(); ++i) q[i] += noise(rng);
    for (int i = 0; i < v.size(); ++i) v[i] += noise(rng);
    q.head<4>().normalize();
    estimator.update(q, v);
    REQUIRE(std::abs(estimator.q().head<4>().norm() - 1.0) < 1e-12);
  }
  CHECK(difference(model, estimator.q(), q_true).norm() < 0.05);
}

TEST_CASE("estimator: a measurement that is not finite is not used", "[estimator][errors]") {
  const Model model = build_pendulum<double>();
  control::StateEstimator estimator(model, {}, 1e-3);
  Eigen::VectorXd q(1), v(1);
  q[0] = 0.2;
  v[0] = 1.0;
  estimator.update(q, v);
  const Eigen::VectorXd nan = Eigen::VectorXd::Constant(1, std::numeric_limits<double>::quiet_NaN());
  estimator.update(nan, v);
  estimator.update(q, nan);
  CHECK(estimator.rejected() == 2);
  // the prediction stands: two steps at 1 rad/s
  CHECK(estimator.q()[0] == Approx(0.202).epsilon(1e-12));
  CHECK(estimator.v()[0] == 1.0);
  // settings out of range are named
  control::StateEstimatorParameters bad;
  bad.measurement_std = 0.0;
  CHECK_THROWS_WITH(control::StateEstimator(model, bad, 1e-3),
                    Catch::Contains("measurement_std = 0, must be > 0"));
  CHECK_THROWS_AS(control::StateEstimator(model, {}, 0.0), ConfigError);
}
