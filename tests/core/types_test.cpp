#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <catch2/catch.hpp>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/finite.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/version.hpp"

namespace {

// Public entry points take ConstRefVectorX / RefVectorX; these helpers mimic one.
double sum_checked(cimpc::ConstRefVectorX<double> x, long expected_size) {
  CIMPC_CHECK_SIZE(x.size(), expected_size, "x");
  return x.sum();
}

void scale_in_place(cimpc::RefVectorX<double> x, double factor) { x *= factor; }

// Counts how often the macro evaluates its arguments: each must be evaluated exactly once.
int g_evaluations = 0;
long counted(long value) {
  ++g_evaluations;
  return value;
}

}  // namespace

TEST_CASE("types: fixed-size aliases have the documented shapes", "[types]") {
  STATIC_REQUIRE(cimpc::Vector3<double>::RowsAtCompileTime == 3);
  STATIC_REQUIRE(cimpc::Vector3<double>::ColsAtCompileTime == 1);
  STATIC_REQUIRE(cimpc::Vector4<float>::RowsAtCompileTime == 4);
  STATIC_REQUIRE(cimpc::Vector6<double>::RowsAtCompileTime == 6);
  STATIC_REQUIRE(cimpc::Matrix3<double>::RowsAtCompileTime == 3);
  STATIC_REQUIRE(cimpc::Matrix3<double>::ColsAtCompileTime == 3);
  STATIC_REQUIRE(cimpc::Matrix6<double>::ColsAtCompileTime == 6);
  STATIC_REQUIRE(cimpc::Matrix3X<double>::RowsAtCompileTime == 3);
  STATIC_REQUIRE(cimpc::Matrix3X<double>::ColsAtCompileTime == Eigen::Dynamic);
  STATIC_REQUIRE(cimpc::Matrix6X<double>::RowsAtCompileTime == 6);
  STATIC_REQUIRE(cimpc::Matrix6X<double>::ColsAtCompileTime == Eigen::Dynamic);
  STATIC_REQUIRE(cimpc::VectorX<double>::RowsAtCompileTime == Eigen::Dynamic);
  STATIC_REQUIRE(cimpc::MatrixX<double>::ColsAtCompileTime == Eigen::Dynamic);
  // Column-major, Eigen's default: blocks of columns are contiguous.
  STATIC_REQUIRE(!cimpc::MatrixX<double>::IsRowMajor);
  STATIC_REQUIRE(!cimpc::Matrix6X<double>::IsRowMajor);
}

TEST_CASE("types: aliases carry the scalar type", "[types]") {
  STATIC_REQUIRE(std::is_same_v<cimpc::Vector3<float>::Scalar, float>);
  STATIC_REQUIRE(std::is_same_v<cimpc::MatrixX<double>::Scalar, double>);
  STATIC_REQUIRE(std::is_same_v<cimpc::Vector6<long double>::Scalar, long double>);
  STATIC_REQUIRE(std::is_same_v<cimpc::Matrix3<double>, Eigen::Matrix3d>);
  STATIC_REQUIRE(std::is_same_v<cimpc::VectorX<double>, Eigen::VectorXd>);
}

TEST_CASE("types: Ref aliases read and write without copies", "[types]") {
  cimpc::MatrixX<double> m(4, 3);
  m.setZero();
  m.col(1) << 1.0, 2.0, 3.0, 4.0;
  // A matrix column binds to ConstRefVectorX without a temporary.
  REQUIRE(sum_checked(m.col(1), 4) == 10.0);
  // A segment of a vector binds to RefVectorX and is written in place.
  cimpc::VectorX<double> v = cimpc::VectorX<double>::LinSpaced(5, 0.0, 4.0);
  scale_in_place(v.segment(1, 3), 2.0);
  REQUIRE(v(0) == 0.0);
  REQUIRE(v(1) == 2.0);
  REQUIRE(v(3) == 6.0);
  REQUIRE(v(4) == 4.0);
}

TEST_CASE("assert: CIMPC_CHECK_SIZE throws DimensionError naming the argument", "[assert]") {
  const cimpc::VectorX<double> x = cimpc::VectorX<double>::Ones(3);
  REQUIRE_NOTHROW(sum_checked(x, 3));
  REQUIRE_THROWS_AS(sum_checked(x, 4), cimpc::DimensionError);
  REQUIRE_THROWS_WITH(sum_checked(x, 4), Catch::Matchers::Contains("'x'") &&
                                             Catch::Matchers::Contains("expected 4") &&
                                             Catch::Matchers::Contains("got 3"));
  // DimensionError is a cimpc::Error, so one catch clause handles all cimpc errors.
  REQUIRE_THROWS_AS(sum_checked(x, 0), cimpc::Error);
}

TEST_CASE("assert: CIMPC_CHECK_SIZE evaluates each argument once", "[assert]") {
  g_evaluations = 0;
  REQUIRE_NOTHROW([] { CIMPC_CHECK_SIZE(counted(2), counted(2), "n"); }());
  REQUIRE(g_evaluations == 2);
  g_evaluations = 0;
  REQUIRE_THROWS_AS([] { CIMPC_CHECK_SIZE(counted(2), counted(5), "n"); }(), cimpc::DimensionError);
  REQUIRE(g_evaluations == 2);
}

TEST_CASE("assert: CIMPC_CHECK_AS throws the named type with the streamed message", "[assert]") {
  const double dt = -0.1;
  REQUIRE_NOTHROW([] { CIMPC_CHECK_AS(ConfigError, 1 + 1 == 2, "never thrown"); }());
  try {
    CIMPC_CHECK_AS(ConfigError, dt > 0.0, "dt must be positive, got " << dt);
    FAIL("CIMPC_CHECK_AS did not throw");
  } catch (const cimpc::ConfigError& e) {
    REQUIRE(std::string(e.what()) == "dt must be positive, got -0.1");
  }
  REQUIRE_THROWS_AS([] { CIMPC_CHECK_AS(LogicError, false, "solve before factorize"); }(), cimpc::LogicError);
  // the type is the one named, not a sibling
  try {
    CIMPC_CHECK_AS(DimensionError, false, "index 7 outside [0, 3)");
  } catch (const cimpc::ConfigError&) {
    FAIL("a DimensionError was caught as a ConfigError");
  } catch (const cimpc::DimensionError& e) {
    REQUIRE(std::string(e.what()) == "index 7 outside [0, 3)");
  }
}

TEST_CASE("assert: CIMPC_CHECK_AS is one statement in unbraced if/else", "[assert]") {
  int branch = 0;
  const bool take_first = false;
  if (take_first)
    CIMPC_CHECK_AS(ConfigError, false, "first branch");
  else
    branch = 2;
  REQUIRE(branch == 2);
}

TEST_CASE("finite: value_of, is_finite and all_finite on scalars, blocks and autodiff", "[finite]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(cimpc::value_of(2.5f) == 2.5);
  CHECK(cimpc::is_finite(1.0));
  CHECK_FALSE(cimpc::is_finite(nan));
  CHECK_FALSE(cimpc::is_finite(-inf));
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  AD a(3.0, Eigen::VectorXd::Constant(2, nan));  // only the value counts
  CHECK(cimpc::value_of(a) == 3.0);
  CHECK(cimpc::is_finite(a));
  a.value() = inf;
  CHECK_FALSE(cimpc::is_finite(a));

  Eigen::MatrixXd m = Eigen::MatrixXd::Ones(4, 3);
  CHECK(cimpc::all_finite(m));
  m(3, 2) = nan;  // the last entry: the loop must reach it
  CHECK_FALSE(cimpc::all_finite(m));
  CHECK(cimpc::all_finite(m.topRows(3)));
  CHECK_FALSE(cimpc::all_finite(m.row(3)));  // a strided row
  // strided vectors: entries 0, 2, ..., 10 miss the NaN at 11; entries 1, 3, ..., 11 hold it
  using Strided = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<>>;
  CHECK(cimpc::all_finite(Strided(m.data(), 6, Eigen::InnerStride<>(2))));
  CHECK_FALSE(cimpc::all_finite(Strided(m.data() + 1, 6, Eigen::InnerStride<>(2))));
}

TEST_CASE("finite: check_finite and check_all_finite name the input", "[finite]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_NOTHROW(cimpc::check_finite(1.0, "'dt'"));
  REQUIRE_THROWS_AS(cimpc::check_finite(nan, "'dt'"), cimpc::NumericalError);
  REQUIRE_THROWS_WITH(cimpc::check_finite(nan, "'dt'"), "'dt' is not finite");
  Eigen::Vector3d v(1, nan, 2);
  REQUIRE_THROWS_WITH(cimpc::check_all_finite(v, "'q'"), "'q' contains NaN or infinite entries");
  REQUIRE_NOTHROW(cimpc::check_all_finite(v.head(1), "'q'"));
}

TEST_CASE("exceptions: every cimpc exception is a cimpc::Error and a std::runtime_error",
          "[exceptions]") {
  STATIC_REQUIRE(std::is_base_of_v<std::runtime_error, cimpc::Error>);
  STATIC_REQUIRE(std::is_base_of_v<cimpc::Error, cimpc::DimensionError>);
  STATIC_REQUIRE(std::is_base_of_v<cimpc::Error, cimpc::ParseError>);
  STATIC_REQUIRE(std::is_base_of_v<cimpc::Error, cimpc::ConfigError>);
  STATIC_REQUIRE(std::is_base_of_v<cimpc::Error, cimpc::NumericalError>);
  STATIC_REQUIRE(std::is_base_of_v<cimpc::Error, cimpc::IoError>);
  STATIC_REQUIRE(std::is_base_of_v<cimpc::Error, cimpc::LogicError>);
  // The children are siblings: a ParseError must not be caught as a ConfigError.
  STATIC_REQUIRE(!std::is_base_of_v<cimpc::ConfigError, cimpc::ParseError>);
  STATIC_REQUIRE(!std::is_base_of_v<cimpc::DimensionError, cimpc::NumericalError>);
  STATIC_REQUIRE(!std::is_base_of_v<cimpc::ConfigError, cimpc::LogicError>);
  STATIC_REQUIRE(!std::is_base_of_v<cimpc::NumericalError, cimpc::IoError>);

  REQUIRE_THROWS_AS(throw cimpc::ParseError("bad.urdf: <joint>: missing type"), cimpc::Error);
  REQUIRE_THROWS_AS(throw cimpc::NumericalError("q(3) is NaN"), std::runtime_error);
  REQUIRE_THROWS_WITH(throw cimpc::ConfigError("horizon must be >= 1"), "horizon must be >= 1");
}

TEST_CASE("version: macros agree with each other", "[version]") {
  STATIC_REQUIRE(CIMPC_VERSION ==
                 CIMPC_VERSION_MAJOR * 10000 + CIMPC_VERSION_MINOR * 100 + CIMPC_VERSION_PATCH);
  STATIC_REQUIRE(CIMPC_VERSION_AT_LEAST(0, 1, 0));
  STATIC_REQUIRE(!CIMPC_VERSION_AT_LEAST(CIMPC_VERSION_MAJOR + 1, 0, 0));
}
