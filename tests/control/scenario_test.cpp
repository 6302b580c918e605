// The experiments' model errors and disturbances: per-body mass errors, the paper's terrain,
// state noise on every entry and where it reaches.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "cimpc/io/urdf.hpp"
#include "cimpc/control/closed_loop.hpp"
#include "test_utils/achilles_walker.hpp"

using namespace cimpc;

namespace {
Model achilles_model() {
  return io::load_urdf(std::string(CIMPC_SOURCE_DIR) + "/examples/achilles/achilles.urdf");
}
}  // namespace

TEST_CASE("scenario: per-body mass errors keep each COM and floor the mass", "[scenario]") {
  const Model model = achilles_model();
  std::vector<double> factors(static_cast<std::size_t>(model.nbodies), 1.0);
  factors[2] = 1.3;
  factors[3] = -0.5;  // a negative draw: floored at 1e-4 kg
  factors[4] = 0.0;
  const Model out = control::perturb_link_masses(model, factors);
  for (int b = 1; b < model.nbodies; ++b) {
    INFO("body " << model.body_names[b]);
    const double m = model.inertia[b].mass;
    if (!(m > 0)) {
      CHECK(out.inertia[b].mass == m);
      continue;
    }
    const double expected = std::max(m * factors[static_cast<std::size_t>(b)], 1e-4);
    CHECK(out.inertia[b].mass == Approx(expected));
    CHECK((out.inertia[b].com - model.inertia[b].com).norm() == 0.0);
    CHECK((out.inertia[b].rotational - (expected / m) * model.inertia[b].rotational).norm() <=
          1e-12 * (1.0 + model.inertia[b].rotational.norm()));
  }
  CHECK(control::perturb_link_masses(model, {}).inertia[2].mass == model.inertia[2].mass);
  CHECK_THROWS_WITH(control::perturb_link_masses(model, {1.0, 1.0}), Catch::Contains("factors for"));
}

TEST_CASE("scenario: mass factors are N(1, sigma^2), independent per body", "[scenario]") {
  std::mt19937_64 rng(11);
  constexpr int kBodies = 20001;
  const std::vector<double> f = control::draw_link_mass_factors(kBodies, 0.2, rng);
  REQUIRE(f.size() == static_cast<std::size_t>(kBodies));
  CHECK(f[0] == 1.0);
  double mean = 0, var = 0, lag = 0;
  for (int b = 1; b < kBodies; ++b) mean += f[static_cast<std::size_t>(b)];
  mean /= kBodies - 1;
  for (int b = 1; b < kBodies; ++b) var += std::pow(f[static_cast<std::size_t>(b)] - mean, 2);
  var /= kBodies - 2;
  for (int b = 2; b < kBodies; ++b) lag += (f[static_cast<std::size_t>(b)] - mean) * (f[static_cast<std::size_t>(b) - 1] - mean);
  lag /= (kBodies - 2) * var;
  // 20000 draws: the mean within 5 standard errors (0.2 / sqrt(20000) = 0.0014), std within 3 %
  CHECK(std::abs(mean - 1.0) < 0.007);
  CHECK(std::sqrt(var) == Approx(0.2).epsilon(0.03));
  CHECK(std::abs(lag) < 0.035);  // neighbours uncorrelated
  std::mt19937_64 same(11);
  CHECK(control::draw_link_mass_factors(5, 0.0, same) == std::vector<double>(5, 1.0));
}

TEST_CASE("scenario: the terrain is the paper's 50 spheres and follows its seed", "[scenario]") {
  const control::Scenario a = control::make_scenario("terrain", 1), b = control::make_scenario("terrain", 2),
                      a_again = control::make_scenario("terrain", 1);
  REQUIRE(a.environment.spheres.size() == 50);
  for (const Sphere& s : a.environment.spheres) {
    CHECK(s.p_WO.x() >= 1.0);
    CHECK(s.p_WO.x() <= 2.0);
    CHECK(std::abs(s.p_WO.y()) <= 0.5);
    CHECK(s.p_WO.z() == -0.1);
    const double proud = s.radius + s.p_WO.z();  // top of the sphere above the floor
    CHECK(proud >= 0.0);
    CHECK(proud <= 0.05);
  }
  CHECK(a.controller_environment.spheres.empty());  // unknown to the MPC
  CHECK(a.environment.spheres[7].p_WO == a_again.environment.spheres[7].p_WO);
  CHECK(a.environment.spheres[7].p_WO != b.environment.spheres[7].p_WO);
}

TEST_CASE("scenario: state noise on every entry, reaching the reference or the whole controller",
          "[scenario][closed_loop]") {
  const control::Biped& model = test::achilles_biped();
  const control::WalkerParameters params = control::WalkerParameters::paper_defaults();
  control::Scenario base = control::make_scenario("stand");
  base.duration = 0.3;
  const auto run = [&](const control::Scenario& s) { return control::run_closed_loop(model, s, control::ControllerKind::kProposed, params); };
  const control::RunResult clean = run(base);
  REQUIRE_FALSE(clean.summary.fell);

  // zero noise: every reach and quaternion choice is the clean run, bit for bit
  control::Scenario zero = base;
  zero.state_noise_on_quaternion = true;
  zero.state_noise_reach = control::StateNoiseReach::kReferenceOnly;
  const control::RunResult zero_run = run(zero);
  REQUIRE(zero_run.log.size() == clean.log.size());
  CHECK(zero_run.log.back().q == clean.log.back().q);

  control::Scenario noisy = base;
  noisy.state_noise_std = 0.01;
  noisy.state_noise_on_quaternion = true;
  noisy.state_noise_reach = control::StateNoiseReach::kReferenceOnly;
  const control::RunResult reference_only = run(noisy);
  noisy.state_noise_reach = control::StateNoiseReach::kWholeController;
  const control::RunResult whole = run(noisy);
  noisy.state_noise_on_quaternion = false;
  const control::RunResult whole_no_quaternion = run(noisy);
  for (const control::RunResult* r : {&reference_only, &whole, &whole_no_quaternion}) {
    INFO(r->summary.failure);
    REQUIRE(r->log.size() == clean.log.size());  // 1 cm of noise does not topple a standing robot
  }
  // each choice changes the motion, and differently
  CHECK(reference_only.log.back().q != clean.log.back().q);
  CHECK(whole.log.back().q != reference_only.log.back().q);
  CHECK(whole.log.back().q != whole_no_quaternion.log.back().q);
  // and the same seed repeats the same run
  CHECK(run(noisy).log.back().q == whole_no_quaternion.log.back().q);

  control::Scenario bad = base;
  bad.state_noise_std = std::nan("");
  CHECK_THROWS_WITH(run(bad), Catch::Contains("state_noise_std"));
  bad = base;
  bad.link_mass_factors = {1.0, std::nan("")};
  CHECK_THROWS_WITH(run(bad), Catch::Contains("mass factor"));
}
