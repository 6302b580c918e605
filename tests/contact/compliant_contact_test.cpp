#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <catch2/catch.hpp>

#include "cimpc/contact/compliant_contact.hpp"
#include "test_utils/random.hpp"

namespace {

using cimpc::test::random_unit;

using cimpc::ContactForce;
using cimpc::ContactParameters;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;

// Input point of the force law: phi, n, v_rel.
struct Inputs {
  double phi;
  Vector3d n;
  Vector3d v_rel;
};

Vector3d force(const ContactParameters& p, const Inputs& in) {
  ContactForce out;
  return cimpc::calc_contact_force(p, in.phi, in.n, in.v_rel, out).f;
}

// Central differences of the total force in phi (3x1), n (3x3) and v_rel (3x3).
struct FiniteDifferences {
  Vector3d df_dphi;
  Matrix3d df_dn;
  Matrix3d df_dvrel;
};

FiniteDifferences central_differences(const ContactParameters& p, const Inputs& in, double h) {
  FiniteDifferences fd;
  Inputs plus = in;
  Inputs minus = in;
  plus.phi += h;
  minus.phi -= h;
  fd.df_dphi = (force(p, plus) - force(p, minus)) / (2 * h);
  for (int j = 0; j < 3; ++j) {
    plus = in;
    minus = in;
    plus.n(j) += h;
    minus.n(j) -= h;
    fd.df_dn.col(j) = (force(p, plus) - force(p, minus)) / (2 * h);
    plus = in;
    minus = in;
    plus.v_rel(j) += h;
    minus.v_rel(j) -= h;
    fd.df_dvrel.col(j) = (force(p, plus) - force(p, minus)) / (2 * h);
  }
  return fd;
}

// Parameters as autodiff constants. Their derivative vectors are explicit zeros of the right
// size: Eigen's AutoDiffScalar cannot add an empty derivative expression (v_s * v_s) to a sized
// one (|v_t|^2) and asserts, or reads out of bounds with NDEBUG.
cimpc::ContactParametersTpl<AD> autodiff_constants(const ContactParameters& p, int num_variables) {
  cimpc::ContactParametersTpl<AD> out = p.cast<AD>();
  for (AD* x : {&out.stiffness, &out.dissipation_velocity, &out.smoothing,
                &out.friction_coefficient, &out.stiction_velocity}) {
    x->derivatives() = Eigen::VectorXd::Zero(num_variables);
  }
  return out;
}

// Derivatives by the autodiff scalar: variables are [phi, n (3), v_rel (3)].
FiniteDifferences autodiff_derivatives(const ContactParameters& p, const Inputs& in) {
  const AD phi(in.phi, 7, 0);
  cimpc::Vector3<AD> n, v_rel;
  for (int i = 0; i < 3; ++i) {
    n(i) = AD(in.n(i), 7, 1 + i);
    v_rel(i) = AD(in.v_rel(i), 7, 4 + i);
  }
  cimpc::ContactForceTpl<AD> out;
  cimpc::calc_contact_force(autodiff_constants(p, 7), phi, n, v_rel, out);
  FiniteDifferences ad;
  for (int i = 0; i < 3; ++i) {
    Eigen::VectorXd g = out.f(i).derivatives();
    if (g.size() == 0) g = Eigen::VectorXd::Zero(7);  // a constant result
    ad.df_dphi(i) = g(0);
    ad.df_dn.row(i) = g.segment<3>(1).transpose();
    ad.df_dvrel.row(i) = g.segment<3>(4).transpose();
  }
  return ad;
}

// A random tangent vector of n with the given length.
Vector3d random_tangent(std::mt19937& rng, const Vector3d& n, double length) {
  Vector3d t = random_unit(rng);
  t -= t.dot(n) * n;
  return length * t.normalized();
}

ContactParameters hopper_parameters() {
  ContactParameters p;  // the IDTO hopper example (docs/method/idto.md#hopper)
  p.stiffness = 800;
  p.smoothing = 0.01;
  p.dissipation_velocity = 0.1;
  p.friction_coefficient = 1.0;
  p.stiction_velocity = 0.05;
  return p;
}

// Random inputs, with half of them sitting next to a branch point of d(s) (s = 0, s = 2),
// next to phi = 0, at zero slip, or next to the softplus guard.
std::vector<Inputs> random_inputs(const ContactParameters& p, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Inputs> inputs;
  for (int k = 0; k < count; ++k) {
    Inputs in;
    in.n = random_unit(rng);
    in.phi = 3 * p.smoothing * uniform(rng);
    double s = 3 * uniform(rng);
    double slip = 0.2 * std::abs(uniform(rng));
    switch (k % 8) {
      case 1:
        s = 1e-4 * uniform(rng);
        break;  // s ~ 0
      case 2:
        s = 2 + 1e-4 * uniform(rng);
        break;  // s ~ 2
      case 3:
        in.phi = 1e-9 * uniform(rng);
        break;  // phi ~ 0
      case 4:
        slip = 0;
        break;  // zero slip
      case 5:
        slip = 1e-9;
        break;  // almost zero slip
      case 6:
        in.phi = -(cimpc::kSoftplusGuard + 0.5 * uniform(rng)) * p.smoothing;
        break;
      default:
        break;
    }
    in.v_rel = s * p.dissipation_velocity * in.n + random_tangent(rng, in.n, slip);
    inputs.push_back(in);
  }
  return inputs;
}

// Size of each term of the partials, so that tolerances are relative to the terms and
// not to entries that cancel (near s = 2, d and d' vanish and the partials are tiny).
struct Scales {
  double phi;
  double n;
  double v_rel;
};

Scales natural_scales(const ContactParameters& p, const Inputs& in, const ContactForce& out) {
  const double mu = p.friction_coefficient;
  const double f_c_over_v_d = out.f_c / p.dissipation_velocity;
  Scales scales;
  const double d_slope =
      std::abs(cimpc::dissipation_factor_derivative(out.v_n / p.dissipation_velocity));
  scales.phi = p.stiffness * (1 + mu) * (out.d + d_slope) + 1e-300;
  scales.v_rel = (1 + mu) * f_c_over_v_d + mu * out.f_n / p.stiction_velocity + 1e-300;
  scales.n = (1 + mu) * f_c_over_v_d * in.v_rel.norm() + (1 + 2 * mu) * out.f_n + 1e-300;
  return scales;
}

double max_relative_error(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected,
                          double scale) {
  return (actual - expected).cwiseAbs().maxCoeff() /
         std::max(scale, expected.cwiseAbs().maxCoeff());
}

}  // namespace

TEST_CASE("contact parameters: defaults are the IDTO solver defaults", "[compliant_contact]") {
  const ContactParameters p;
  CHECK(p.stiffness == 100.0);
  CHECK(p.dissipation_velocity == 0.1);
  CHECK(p.stiction_velocity == 0.05);
  CHECK(p.friction_coefficient == 0.5);
  CHECK(p.smoothing == 0.1);
  CHECK_NOTHROW(p.validate());
}

TEST_CASE("contact parameters: invalid values throw ConfigError naming the field",
          "[compliant_contact]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto expect_bad = [](ContactParameters p, const char* field) {
    try {
      p.validate();
      FAIL("no exception for " << field);
    } catch (const cimpc::ConfigError& e) {
      CHECK_THAT(std::string(e.what()), Catch::Contains(field));
    }
    const Vector3d n = Vector3d::UnitZ();
    ContactForce out;
    CHECK_THROWS_AS(cimpc::calc_contact_force(p, 0.0, n, Vector3d::Zero(), out),
                    cimpc::ConfigError);
    CHECK_THROWS_AS(cimpc::query_cutoff_distance(p), cimpc::ConfigError);
  };
  for (double bad : {0.0, -1.0, nan, inf}) {
    ContactParameters p;
    p.stiffness = bad;
    expect_bad(p, "stiffness");
    p = ContactParameters();
    p.dissipation_velocity = bad;
    expect_bad(p, "dissipation_velocity");
    p = ContactParameters();
    p.smoothing = bad;
    expect_bad(p, "smoothing");
    p = ContactParameters();
    p.stiction_velocity = bad;
    expect_bad(p, "stiction_velocity");
  }
  for (double bad : {-0.1, nan, inf}) {
    ContactParameters p;
    p.friction_coefficient = bad;
    expect_bad(p, "friction_coefficient");
  }
  ContactParameters frictionless;
  frictionless.friction_coefficient = 0;
  CHECK_NOTHROW(frictionless.validate());
}

TEST_CASE("compliant contact: non-finite inputs throw NumericalError", "[compliant_contact]") {
  const ContactParameters p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Vector3d n = Vector3d::UnitZ();
  const Vector3d v = Vector3d(0.1, 0.0, -0.1);
  ContactForce out;
  CHECK_THROWS_AS(cimpc::calc_contact_force(p, nan, n, v, out), cimpc::NumericalError);
  CHECK_THROWS_AS(cimpc::calc_contact_force(p, inf, n, v, out), cimpc::NumericalError);
  CHECK_THROWS_AS(cimpc::calc_contact_force(p, 0.0, Vector3d(0, nan, 1), v, out),
                  cimpc::NumericalError);
  CHECK_THROWS_AS(cimpc::calc_contact_force_derivatives(p, 0.0, n, Vector3d(inf, 0, 0), out),
                  cimpc::NumericalError);
  CHECK_THROWS_AS(cimpc::elastic_force(p, nan), cimpc::NumericalError);
  CHECK_THROWS_AS(cimpc::elastic_force_derivative(p, -inf), cimpc::NumericalError);
  // a force too large for double is reported, not returned as inf or NaN
  CHECK_THROWS_AS(cimpc::calc_contact_force(p, -1e307, n, Vector3d(0, 0, -1), out),
                  cimpc::NumericalError);
}

TEST_CASE("elastic force: limits and closed forms", "[compliant_contact]") {
  ContactParameters p;
  p.stiffness = 2000;
  p.smoothing = 0.01;
  const double k = p.stiffness;
  const double sigma = p.smoothing;
  CHECK(cimpc::elastic_force(p, 0.0) == Approx(sigma * k * std::log(2.0)).epsilon(1e-15));
  CHECK(cimpc::elastic_force_derivative(p, 0.0) == Approx(-k / 2).epsilon(1e-15));
  // deep penetration: the linear spring
  CHECK(cimpc::elastic_force(p, -1.0) == Approx(k * 1.0).epsilon(1e-15));
  CHECK(cimpc::elastic_force(p, -1e6) == Approx(k * 1e6).epsilon(1e-15));
  CHECK(cimpc::elastic_force_derivative(p, -1.0) == -k);
  // separated: sigma k (y - y^2/2 + y^3/3 - y^4/4), y = e^{-phi/sigma}, to full relative precision
  // (log1p); the plain log(1 + y) would lose every digit beyond phi ~ 0.37 m here
  for (double phi : {0.1, 0.2, 0.5, 5.0}) {
    const double y = std::exp(-phi / sigma);
    const double expected = sigma * k * (y - y * y / 2 + y * y * y / 3 - y * y * y * y / 4);
    CHECK(cimpc::elastic_force(p, phi) == Approx(expected).epsilon(1e-14));
    CHECK(cimpc::elastic_force_derivative(p, phi) == Approx(-k * y / (1 + y)).epsilon(1e-14));
  }
  // far away it underflows to zero, never NaN
  CHECK(cimpc::elastic_force(p, 1e6) == 0.0);
  CHECK(cimpc::elastic_force_derivative(p, 1e6) == 0.0);
  // the derivative against central differences across the smoothing band
  for (double phi = -0.5; phi <= 0.5; phi += 0.0137) {
    const double h = 1e-7;
    const double fd =
        (cimpc::elastic_force(p, phi + h) - cimpc::elastic_force(p, phi - h)) / (2 * h);
    CHECK(cimpc::elastic_force_derivative(p, phi) == Approx(fd).epsilon(1e-6).margin(1e-6));
    CHECK(cimpc::elastic_force(p, phi) >= 0.0);
  }
}

TEST_CASE("elastic force: the large-penetration guard at -phi/sigma = 37 is continuous",
          "[compliant_contact]") {
  ContactParameters p;
  p.stiffness = 2000;
  p.smoothing = 0.01;
  const double phi_guard = -cimpc::kSoftplusGuard * p.smoothing;
  const double below = std::nextafter(phi_guard, 1.0);   // softplus branch
  const double above = std::nextafter(phi_guard, -1.0);  // linear branch
  REQUIRE(-below / p.smoothing < cimpc::kSoftplusGuard);
  REQUIRE(-above / p.smoothing >= cimpc::kSoftplusGuard);
  const double f_below = cimpc::elastic_force(p, below);
  const double f_above = cimpc::elastic_force(p, above);
  CHECK(std::abs(f_below - f_above) <= 1e-14 * f_above);
  CHECK(std::abs(f_above - (-p.stiffness * above)) == 0.0);
  const double df_below = cimpc::elastic_force_derivative(p, below);
  const double df_above = cimpc::elastic_force_derivative(p, above);
  CHECK(df_above == -p.stiffness);
  CHECK(std::abs(df_below - df_above) <= 1e-15 * p.stiffness);
  // the total force and its derivatives are continuous across the guard too
  const Vector3d n = Vector3d(0.0, 0.6, 0.8);
  const Vector3d v = Vector3d(0.03, -0.02, -0.05);
  ContactForce out_below, out_above;
  cimpc::calc_contact_force_derivatives(p, below, n, v, out_below);
  cimpc::calc_contact_force_derivatives(p, above, n, v, out_above);
  CHECK((out_below.f - out_above.f).norm() <= 1e-13 * out_above.f.norm());
  CHECK((out_below.df_dphi - out_above.df_dphi).norm() <= 1e-13 * out_above.df_dphi.norm());
  CHECK((out_below.df_dvrel - out_above.df_dvrel).norm() <= 1e-13 * out_above.df_dvrel.norm());
}

TEST_CASE("dissipation factor: C1 at s = 0 and s = 2, non-negative", "[compliant_contact]") {
  using cimpc::dissipation_factor;
  using cimpc::dissipation_factor_derivative;
  CHECK(dissipation_factor(0.0) == 1.0);
  CHECK(dissipation_factor(-1e-300) == Approx(1.0));
  CHECK(dissipation_factor(2.0) == 0.0);
  CHECK(dissipation_factor(-1.0) == 2.0);
  CHECK(dissipation_factor(1.0) == 0.25);
  CHECK(dissipation_factor(3.0) == 0.0);
  const double tiny = 1e-12;
  CHECK(dissipation_factor_derivative(-tiny) == -1.0);
  CHECK(dissipation_factor_derivative(tiny) == Approx(-1.0).margin(1e-11));
  CHECK(dissipation_factor_derivative(2.0 - tiny) == Approx(0.0).margin(1e-11));
  CHECK(dissipation_factor_derivative(2.0 + tiny) == 0.0);
  CHECK(dissipation_factor(tiny) == Approx(dissipation_factor(-tiny)).margin(1e-11));
  CHECK(dissipation_factor(2.0 - tiny) == Approx(0.0).margin(1e-11));
  for (double s = -3.0; s <= 3.0; s += 0.0173) {
    const double h = 1e-7;
    const double fd = (dissipation_factor(s + h) - dissipation_factor(s - h)) / (2 * h);
    CHECK(dissipation_factor_derivative(s) == Approx(fd).margin(1e-6));
    CHECK(dissipation_factor(s) >= 0.0);
  }
}

TEST_CASE("compliant contact: derivatives match central differences on random inputs",
          "[compliant_contact]") {
  for (const ContactParameters& p : {hopper_parameters(), ContactParameters()}) {
    for (const Inputs& in : random_inputs(p, 400, 11)) {
      ContactForce out;
      cimpc::calc_contact_force_derivatives(p, in.phi, in.n, in.v_rel, out);
      const FiniteDifferences fd = central_differences(p, in, 1e-7);
      const Scales scale = natural_scales(p, in, out);
      INFO("phi " << in.phi << " n " << in.n.transpose() << " v_rel " << in.v_rel.transpose());
      CHECK(max_relative_error(out.df_dphi, fd.df_dphi, scale.phi) < 1e-6);
      CHECK(max_relative_error(out.df_dn, fd.df_dn, scale.n) < 1e-6);
      CHECK(max_relative_error(out.df_dvrel, fd.df_dvrel, scale.v_rel) < 1e-6);
    }
  }
}

TEST_CASE("compliant contact: derivatives match the autodiff scalar", "[compliant_contact]") {
  for (const ContactParameters& p : {hopper_parameters(), ContactParameters()}) {
    for (const Inputs& in : random_inputs(p, 400, 23)) {
      ContactForce out;
      cimpc::calc_contact_force_derivatives(p, in.phi, in.n, in.v_rel, out);
      const FiniteDifferences ad = autodiff_derivatives(p, in);
      INFO("phi " << in.phi << " n " << in.n.transpose() << " v_rel " << in.v_rel.transpose());
      const Scales scale = natural_scales(p, in, out);
      CHECK(max_relative_error(out.df_dphi, ad.df_dphi, scale.phi) < 1e-12);
      CHECK(max_relative_error(out.df_dn, ad.df_dn, scale.n) < 1e-12);
      CHECK(max_relative_error(out.df_dvrel, ad.df_dvrel, scale.v_rel) < 1e-12);
    }
  }
}

TEST_CASE("compliant contact: the analytic derivatives also evaluate in autodiff",
          "[compliant_contact]") {
  // the derivative code itself instantiates with the autodiff scalar and agrees with double
  const ContactParameters p = hopper_parameters();
  const Inputs in{0.003, Vector3d(0.0, 0.6, 0.8), Vector3d(0.02, -0.01, -0.04)};
  cimpc::ContactForceTpl<AD> out_ad;
  cimpc::calc_contact_force_derivatives(p.cast<AD>(), AD(in.phi), in.n.cast<AD>(),
                                        in.v_rel.cast<AD>(), out_ad);
  ContactForce out;
  cimpc::calc_contact_force_derivatives(p, in.phi, in.n, in.v_rel, out);
  for (int i = 0; i < 3; ++i) {
    CHECK(out_ad.df_dphi(i).value() == Approx(out.df_dphi(i)).epsilon(1e-14));
    for (int j = 0; j < 3; ++j) {
      CHECK(out_ad.df_dn(i, j).value() == Approx(out.df_dn(i, j)).epsilon(1e-14).margin(1e-14));
    }
  }
}

TEST_CASE("compliant contact: zero slip gives finite, exact derivatives", "[compliant_contact]") {
  const ContactParameters p = hopper_parameters();
  const Vector3d n(0.0, 0.0, 1.0);
  const double phi = -0.002;
  const Vector3d v_rel(0.0, 0.0, -0.03);  // approaching, no slip
  ContactForce out;
  cimpc::calc_contact_force_derivatives(p, phi, n, v_rel, out);
  REQUIRE(out.df_dvrel.allFinite());
  REQUIRE(out.df_dn.allFinite());
  CHECK(out.f_t.norm() == 0.0);
  // at v_t = 0 the friction Jacobian is -mu f_n (I - n n^T) / v_s exactly
  const Matrix3d tangential = -p.friction_coefficient * out.f_n / p.stiction_velocity *
                              (Matrix3d::Identity() - n * n.transpose());
  const Matrix3d normal = n * out.dfn_dvrel.transpose();
  CHECK((out.df_dvrel - (tangential + normal)).norm() <= 1e-12 * tangential.norm());
  const FiniteDifferences fd = central_differences(p, Inputs{phi, n, v_rel}, 1e-7);
  CHECK(max_relative_error(out.df_dvrel, fd.df_dvrel, 1.0) < 1e-6);
  CHECK(max_relative_error(out.df_dn, fd.df_dn, 1.0) < 1e-6);
}

TEST_CASE("compliant contact: f_n >= 0 and |f_t| <= mu f_n on extreme inputs",
          "[compliant_contact]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const ContactParameters p = hopper_parameters();
  for (int k = 0; k < 5000; ++k) {
    const double phi = std::copysign(std::pow(10.0, 6 * uniform(rng) - 4), uniform(rng));
    const Vector3d n = random_unit(rng);
    const Vector3d v_rel = std::pow(10.0, 6 * uniform(rng) - 4) * random_unit(rng);
    ContactForce out;
    cimpc::calc_contact_force_derivatives(p, phi, n, v_rel, out);
    REQUIRE(out.f.allFinite());
    REQUIRE(out.df_dn.allFinite());
    REQUIRE(out.df_dvrel.allFinite());
    CHECK(out.f_n >= 0.0);
    CHECK(out.f_t.norm() <= p.friction_coefficient * out.f_n * (1 + 1e-15));
    // friction opposes the slip
    CHECK(out.f_t.dot(out.v_t) <= 0.0);
    CHECK((out.f - (out.f_n * n + out.f_t)).norm() <= 1e-14 * std::max(1.0, out.f.norm()));
  }
}

TEST_CASE("query cutoff: the examples of docs/contact.md", "[compliant_contact]") {
  ContactParameters p;
  p.smoothing = 0.01;
  p.stiffness = 2000;
  const double cutoff_a = cimpc::query_cutoff_distance(p);
  CHECK(cutoff_a == Approx(0.21).margin(0.005));
  CHECK(cimpc::elastic_force(p, cutoff_a) == Approx(cimpc::kContactForceEpsilon).epsilon(1e-9));
  CHECK(cutoff_a ==
        Approx(p.smoothing * std::log(p.smoothing * p.stiffness / cimpc::kContactForceEpsilon))
            .epsilon(1e-6));
  p.smoothing = 0.1;
  p.stiffness = 100;
  const double cutoff_b = cimpc::query_cutoff_distance(p);
  CHECK(cutoff_b == Approx(2.0).margin(0.05));
  CHECK(cimpc::elastic_force(p, cutoff_b) == Approx(cimpc::kContactForceEpsilon).epsilon(1e-9));
  CHECK(cimpc::elastic_force(p, cutoff_b * 1.01) < cimpc::kContactForceEpsilon);
}

TEST_CASE("elastic force: static penetration of the IDTO mini cheetah example",
          "[compliant_contact]") {
  ContactParameters p;
  p.stiffness = 2000;
  p.smoothing = 0.01;
  const double weight = 20.0;
  // Newton on f_c(phi) = W from the contact surface; f_c is convex and decreasing
  double phi = 0.0;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double residual = cimpc::elastic_force(p, phi) - weight;
    if (std::abs(residual) < 1e-12 * weight) break;
    phi -= residual / cimpc::elastic_force_derivative(p, phi);
  }
  CHECK(cimpc::elastic_force(p, phi) == Approx(weight).epsilon(1e-12));
  CHECK(phi == Approx(-0.005).margin(0.0006));  // "about -5 mm"; exactly -5.41 mm
  const double closed_form =
      -p.smoothing * std::log(std::expm1(weight / (p.smoothing * p.stiffness)));
  CHECK(phi == Approx(closed_form).epsilon(1e-10));
}

TEST_CASE("compliant contact: float matches double", "[compliant_contact]") {
  const ContactParameters p = hopper_parameters();
  const cimpc::ContactParametersTpl<float> pf = p.cast<float>();
  for (const Inputs& in : random_inputs(p, 100, 3)) {
    if (in.phi < -30 * p.smoothing) continue;  // keep forces O(1) for a relative comparison
    ContactForce out;
    cimpc::ContactForceTpl<float> out_f;
    cimpc::calc_contact_force_derivatives(p, in.phi, in.n, in.v_rel, out);
    cimpc::calc_contact_force_derivatives(pf, static_cast<float>(in.phi), in.n.cast<float>(),
                                          in.v_rel.cast<float>(), out_f);
    const double scale = std::max(1.0, out.df_dvrel.norm());
    CHECK((out_f.f.cast<double>() - out.f).norm() <= 1e-4 * std::max(1.0, out.f.norm()));
    CHECK((out_f.df_dvrel.cast<double>() - out.df_dvrel).norm() <= 1e-3 * scale);
  }
}

#ifdef EIGEN_RUNTIME_NO_MALLOC
TEST_CASE("compliant contact: no heap allocation", "[compliant_contact]") {
  const ContactParameters p = hopper_parameters();
  const Vector3d n(0.0, 0.0, 1.0);
  const Vector3d v_rel(0.01, 0.02, -0.03);
  ContactForce out;
  Eigen::internal::set_is_malloc_allowed(false);
  cimpc::calc_contact_force_derivatives(p, -0.001, n, v_rel, out);
  cimpc::calc_contact_force(p, 0.002, n, v_rel, out);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(out.f.allFinite());
}
#endif
