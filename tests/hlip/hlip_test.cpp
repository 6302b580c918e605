#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "cimpc/hlip/hlip.hpp"

using namespace cimpc::hlip;
using cimpc::Matrix2;
using cimpc::Quaternion4;
using cimpc::Vector2;

namespace {

// classic RK4 on p' = v, v' = lambda^2 p
Vector2<double> rk4_flow(const Vector2<double>& x0, double lambda, double tau, int steps) {
  const auto f = [lambda](const Vector2<double>& x) {
    return Vector2<double>(x(1), lambda * lambda * x(0));
  };
  Vector2<double> x = x0;
  const double h = tau / steps;
  for (int i = 0; i < steps; ++i) {
    const Vector2<double> k1 = f(x);
    const Vector2<double> k2 = f(x + 0.5 * h * k1);
    const Vector2<double> k3 = f(x + 0.5 * h * k2);
    const Vector2<double> k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

}  // namespace

// the table of docs/method/hlip.md#foot-placement-feedback
TEST_CASE("hlip: constants match the tabulated values", "[hlip]") {
  struct Row {
    double z0, lambda, sigma1, sigma2, kd, p1_p, p1_v, p2_v;
  };
  const Row rows[] = {{0.62, 3.9778, 6.6088, 2.3942, 0.2845, 0.0875, 0.5783, 0.3591},
                      {0.63, 3.9461, 6.5950, 2.3611, 0.2876, 0.0875, 0.5771, 0.3542},
                      {0.45, 4.6690, 6.9327, 3.1445, 0.2311, 0.0875, 0.6066, 0.4717}};
  for (const Row& row : rows) {
    const HlipConstants c = compute_hlip_constants(row.z0, HlipParameters{});
    CHECK(c.lambda == Approx(row.lambda).margin(1e-4));
    CHECK(c.sigma1 == Approx(row.sigma1).margin(1e-4));
    CHECK(c.sigma2 == Approx(row.sigma2).margin(1e-4));
    CHECK(c.kd == Approx(row.kd).margin(1e-4));
    CHECK(c.kp == 1.0);
    const Vector2<double> p1 = p1_orbit_pre_impact(0.5, c);
    CHECK(p1(0) == Approx(row.p1_p).margin(1e-4));
    CHECK(p1(1) == Approx(row.p1_v).margin(1e-4));
    // P2 at vy = 0, b = 0.3: the left step u_L = +0.3 and the right step u_R = -0.3
    const Vector2<double> p2_left = p2_orbit_pre_impact(p2_nominal_step(Foot::kLeft, 0.0, 0.3, c), 0.0, c);
    const Vector2<double> p2_right = p2_orbit_pre_impact(p2_nominal_step(Foot::kRight, 0.0, 0.3, c), 0.0, c);
    CHECK(p2_left(0) == Approx(0.15).margin(1e-12));
    CHECK(p2_left(1) == Approx(row.p2_v).margin(1e-4));
    CHECK(p2_right(0) == Approx(-0.15).margin(1e-12));
    CHECK(p2_right(1) == Approx(-row.p2_v).margin(1e-4));
  }
}

TEST_CASE("hlip: closed-form flow matches RK4 integration", "[hlip]") {
  for (double z0 : {0.45, 0.62, 0.9}) {
    const double lambda = std::sqrt(9.81 / z0);
    for (double tau : {0.01, 0.17, 0.35, -0.05, 0.7}) {
      const Vector2<double> x0(0.037, -0.21);
      const Vector2<double> closed = ssp_flow(x0, lambda, tau);
      const Vector2<double> numeric = rk4_flow(x0, lambda, tau, 20000);
      CHECK((closed - numeric).norm() < 1e-10);
    }
  }
}

TEST_CASE("hlip: orbital energy is constant along the flow", "[hlip]") {
  const double lambda = std::sqrt(9.81 / 0.62);
  const Vector2<double> x0(0.08, 0.3);
  const double e0 = orbital_energy(x0, lambda);
  for (double tau = 0.0; tau <= 0.35; tau += 0.05) {
    CHECK(orbital_energy(ssp_flow(x0, lambda, tau), lambda) == Approx(e0).margin(1e-12));
  }
}

TEST_CASE("hlip: P1 orbit is a fixed point of the S2S map", "[hlip]") {
  for (double t_dsp : {0.0, 0.1}) {
    HlipParameters params;
    params.t_dsp = t_dsp;
    for (double z0 : {0.45, 0.62}) {
      const HlipConstants c = compute_hlip_constants(z0, params);
      for (double vx : {-0.5, 0.0, 0.3, 0.7}) {
        const Vector2<double> x = p1_orbit_pre_impact(vx, c);
        const Vector2<double> next = step_to_step(x, p1_nominal_step(vx, c), c);
        CHECK((next - x).norm() < 1e-12);
        // the mean speed over one period is the command: step length / period
        CHECK(p1_nominal_step(vx, c) / c.period == Approx(vx));
      }
    }
  }
}

TEST_CASE("hlip: P2 orbit has period two and mean lateral speed vy", "[hlip]") {
  for (double t_dsp : {0.0, 0.08}) {
    HlipParameters params;
    params.t_dsp = t_dsp;
    const HlipConstants c = compute_hlip_constants(0.62, params);
    for (double vy : {-0.3, 0.0, 0.2}) {
      const double u_left = p2_nominal_step(Foot::kLeft, vy, 0.3, c);
      const double u_right = p2_nominal_step(Foot::kRight, vy, 0.3, c);
      const Vector2<double> x_left = p2_orbit_pre_impact(u_left, vy, c);
      const Vector2<double> x_right = p2_orbit_pre_impact(u_right, vy, c);
      // one step maps the left-step orbit state onto the right-step one, and back
      CHECK((step_to_step(x_left, u_left, c) - x_right).norm() < 1e-12);
      CHECK((step_to_step(x_right, u_right, c) - x_left).norm() < 1e-12);
      CHECK((u_left + u_right) / (2.0 * c.period) == Approx(vy).margin(1e-12));
      CHECK((x_left - x_right).norm() > 0.1);  // truly period two, not period one
    }
  }
}

TEST_CASE("hlip: S2S map with double support equals DSP drift then SSP flow", "[hlip]") {
  HlipParameters params;
  params.t_dsp = 0.1;
  const HlipConstants c = compute_hlip_constants(0.62, params);
  const Vector2<double> x(0.1, 0.4);
  const double u = 0.25;
  // constant velocity for T_DSP, switch the foot (p -= u), then integrate the SSP numerically
  const Vector2<double> after_dsp(x(0) + x(1) * params.t_dsp - u, x(1));
  const Vector2<double> expected = rk4_flow(after_dsp, c.lambda, c.t_ssp, 20000);
  CHECK((step_to_step(x, u, c) - expected).norm() < 1e-10);
}

TEST_CASE("hlip: lambda and gains are recomputed from z0", "[hlip]") {
  const HlipConstants high = compute_hlip_constants(0.62, HlipParameters{});
  const HlipConstants low = compute_hlip_constants(0.45, HlipParameters{});
  CHECK(low.lambda > high.lambda);
  CHECK(low.kd < high.kd);
  CHECK(low.lambda == Approx(std::sqrt(9.81 / 0.45)));
}

TEST_CASE("hlip: bad inputs raise named errors", "[hlip]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(compute_hlip_constants(nan, HlipParameters{}), cimpc::NumericalError);
  CHECK_THROWS_WITH(compute_hlip_constants(nan, HlipParameters{}), Catch::Contains("z0"));
  CHECK_THROWS_AS(compute_hlip_constants(0.0, HlipParameters{}), cimpc::ConfigError);
  HlipParameters bad;
  bad.t_ssp = -1.0;
  CHECK_THROWS_AS(compute_hlip_constants(0.62, bad), cimpc::ConfigError);
}

TEST_CASE("hlip: float and double agree", "[hlip]") {
  const HlipConstantsTpl<float> cf = compute_hlip_constants(0.62f, HlipParametersTpl<float>{});
  const HlipConstants cd = compute_hlip_constants(0.62, HlipParameters{});
  CHECK(cf.lambda == Approx(cd.lambda).epsilon(1e-6));
  CHECK(cf.kd == Approx(cd.kd).epsilon(1e-5));
  const Vector2<float> xf = step_to_step(p1_orbit_pre_impact(0.5f, cf), 0.175f, cf);
  const Vector2<double> xd = step_to_step(p1_orbit_pre_impact(0.5, cd), 0.175, cd);
  CHECK(xf(1) == Approx(xd(1)).epsilon(1e-5));
}
