#include <cmath>
#include <limits>
#include <numbers>

#include <catch2/catch.hpp>

#include "cimpc/hlip/blending.hpp"

using namespace cimpc::hlip;

// the alpha table of docs/method/hlip.md#reference-blending (the paper's rho)
TEST_CASE("blending: alpha values at tabulated phi", "[blending]") {
  const BlendParameters p;
  const double phis[] = {0.0, 0.25, 0.5, 0.75, 1.0};
  const double alphas[] = {0.0067, 0.076, 0.5, 0.924, 0.9933};
  for (int i = 0; i < 5; ++i) {
    CHECK(blend_alpha(phis[i], p.rho1, p.rho2) == Approx(alphas[i]).margin(5e-4));
  }
  CHECK(blend_alpha(2.0, p.rho1, p.rho2) == Approx(1.0).margin(1e-5));
}

TEST_CASE("blending: alpha stays in (0, 1) and increases with phi", "[blending]") {
  const BlendParameters p;
  double previous = 0.0;
  for (double phi = 0.0; phi <= 2.0; phi += 0.01) {
    const double alpha = blend_alpha(phi, p.rho1, p.rho2);
    CHECK(alpha > 0.0);
    CHECK(alpha < 1.0);
    CHECK(alpha > previous);
    previous = alpha;
  }
  // far outside, the value is still a valid weight
  CHECK(blend_alpha(1e6, p.rho1, p.rho2) <= 1.0);
  CHECK(blend_alpha(-1e6, p.rho1, p.rho2) >= 0.0);
}

TEST_CASE("blending: as-coded phi, P diagonal and clip", "[blending]") {
  const BlendParameters p;  // as coded
  const CommandLimits limits;  // the HLIP's, which normalize the command terms
  // P = diag(2.041, 11.111, 2.680, 4.0, 6.25, 8.207)
  const double deg = std::numbers::pi / 180.0;
  CHECK(blend_phi(1.0, 0.0, 0.0, 0.62, 0.0, 0.0, 0.0, limits, p) == Approx(2.0).margin(0.0));  // clipped
  CHECK(blend_phi(0.1, 0.0, 0.0, 0.62, 0.0, 0.0, 0.0, limits, p) == Approx(0.02041).margin(1e-5));
  CHECK(blend_phi(0.0, 0.1, 0.0, 0.62, 0.0, 0.0, 0.0, limits, p) == Approx(0.11111).margin(1e-5));
  CHECK(blend_phi(0.0, 0.0, 10 * deg, 0.62, 0.0, 0.0, 0.0, limits, p) == Approx(0.0816).margin(1e-4));  // (10 deg/s)^2 / (35 deg/s)^2
  CHECK(blend_phi(0.0, 0.0, 0.0, 0.62, 0.0, 0.0, 10 * deg, limits, p) == Approx(0.25).margin(1e-12));  // (10 / 20)^2
  // commanding and moving at 0.25 m/s: phi = 0.378, alpha = 0.23; at 0.5 m/s alpha ~ 1
  const double phi_025 = blend_phi(0.25, 0.0, 0.0, 0.62, 0.25, 0.0, 0.0, limits, p);
  CHECK(phi_025 == Approx(0.378).margin(1e-3));
  CHECK(blend_alpha(phi_025, p.rho1, p.rho2) == Approx(0.23).margin(5e-3));
  const double phi_05 = blend_phi(0.5, 0.0, 0.0, 0.62, 0.5, 0.0, 0.0, limits, p);
  CHECK(phi_05 == Approx(1.51).margin(1e-2));
  CHECK(blend_alpha(phi_05, p.rho1, p.rho2) > 0.99);
  // z0 does not enter the as-coded phi
  CHECK(blend_phi(0.0, 0.0, 0.0, 0.45, 0.0, 0.0, 0.0, limits, p) == 0.0);
  // the command terms follow the HLIP's command limits (one source for both)
  CommandLimits tighter;
  tighter.vx_max = 0.5;
  CHECK(blend_phi(0.1, 0.0, 0.0, 0.62, 0.0, 0.0, 0.0, tighter, p) == Approx(0.04).margin(1e-12));
}

TEST_CASE("blending: paper phi has a z0 term that keeps alpha near one", "[blending]") {
  const BlendParameters p;
  const BlendPhiMode paper = BlendPhiMode::kPaper;
  const CommandLimits limits;
  const double phi = blend_phi(0.0, 0.0, 0.0, 0.62, 0.0, 0.0, 0.3, limits, p, paper);  // base yaw rate ignored
  CHECK(phi == Approx(0.62 * 0.62 / (0.45 * 0.45)));
  CHECK(phi >= 1.0);
  CHECK(blend_alpha(phi, p.rho1, p.rho2) > 0.99);
  CHECK(blend_phi(1.0, 0.3, 0.0, 0.62, 0.5, 0.4, 0.0, limits, p, paper) > 2.0);  // no clip
}

TEST_CASE("blending: non-finite inputs raise a named error", "[blending]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(blend_alpha(nan, 5.0, 0.5), Catch::Contains("phi"));
  CHECK_THROWS_WITH(blend_phi(0.0, 0.0, 0.0, 0.62, nan, 0.0, 0.0, CommandLimits{}, BlendParameters{}),
                    Catch::Contains("base_vx"));
}
