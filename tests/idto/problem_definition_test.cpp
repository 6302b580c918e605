// Validation of ProblemDefinition (named errors for bad problems).

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "cimpc/idto/trajectory_optimizer.hpp"
#include "idto/problems.hpp"

using namespace cimpc;

TEST_CASE("a valid problem passes and bad problems raise named errors", "[idto][errors]") {
  const Model model = build_free_box<double>();
  idto::ProblemDefinition good;
  good.num_steps = 3;
  good.time_step = 0.05;
  good.q_init = neutral(model);
  good.v_init = Eigen::VectorXd::Zero(6);
  good.q_nom.assign(4, good.q_init);
  good.v_nom.assign(4, good.v_init);
  good.Qq = good.Qv = good.R = good.Qf_q = good.Qf_v = Eigen::VectorXd::Ones(6);
  CHECK_NOTHROW(good.validate(model));

  idto::ProblemDefinition p = good;
  p.num_steps = 0;
  CHECK_THROWS_AS(p.validate(model), ConfigError);
  CHECK_THROWS_WITH(p.validate(model), Catch::Contains("num_steps"));

  p = good;
  p.time_step = 0.0;
  CHECK_THROWS_AS(p.validate(model), ConfigError);
  p.time_step = -0.1;
  CHECK_THROWS_WITH(p.validate(model), Catch::Contains("time_step"));

  // uneven knots: h_1..h_N, each > 0; time_step is then not used
  p = good;
  p.time_step = 0.0;
  p.time_steps = {0.02, 0.05, 0.1};
  CHECK_NOTHROW(p.validate(model));
  CHECK(p.knot_time(0) == 0.0);
  CHECK(p.knot_time(2) == Approx(0.07));
  CHECK(p.knot_time(3) == Approx(0.17));
  CHECK_THROWS_WITH(p.knot_time(4), Catch::Contains("knot 4 is not in 0..3"));
  p.time_steps = {0.02, 0.05};
  CHECK_THROWS_AS(p.validate(model), DimensionError);
  CHECK_THROWS_WITH(p.validate(model), Catch::Contains("'time_steps' has 2 entries, expected num_steps = 3"));
  p.time_steps = {0.02, -0.05, 0.1};
  CHECK_THROWS_AS(p.validate(model), ConfigError);
  CHECK_THROWS_WITH(p.validate(model), Catch::Contains("'time_steps' entry 1 = -0.05, must be > 0"));
  p.time_steps = {0.02, std::numeric_limits<double>::infinity(), 0.1};
  CHECK_THROWS_WITH(p.validate(model), Catch::Contains("'time_steps' entry 1 = inf"));

  // running weights s_0..s_{N-1}, each >= 0 and finite (0 turns a knot's running cost off)
  p = good;
  p.running_weights = {1.0, 0.0, 0.5};
  CHECK_NOTHROW(p.validate(model));
  p.running_weights = {1.0, 0.5};
  CHECK_THROWS_AS(p.validate(model), DimensionError);
  CHECK_THROWS_WITH(p.validate(model), Catch::Contains("'running_weights' has 2 entries, expected num_steps = 3"));
  p.running_weights = {1.0, -0.5, 1.0};
  CHECK_THROWS_WITH(p.validate(model), Catch::Contains("'running_weights' entry 1 = -0.5, must be >= 0"));
  p.running_weights = {1.0, 1.0, std::numeric_limits<double>::quiet_NaN()};
  CHECK_THROWS_AS(p.validate(model), ConfigError);

  p = good;
  p.R[2] = -1.0;
  CHECK_THROWS_AS(p.validate(model), ConfigError);
  CHECK_THROWS_WITH(p.validate(model), Catch::Contains("'R'"));

  p = good;
  p.Qv[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(p.validate(model), NumericalError);

  p = good;
  p.v_init[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(p.validate(model), NumericalError);

  p = good;
  p.Qf_q = Eigen::VectorXd::Ones(7);  // nq instead of nv
  CHECK_THROWS_AS(p.validate(model), DimensionError);
  CHECK_THROWS_WITH(p.validate(model), Catch::Contains("Qf_q"));

  p = good;
  p.q_init = Eigen::VectorXd::Zero(6);
  CHECK_THROWS_AS(p.validate(model), DimensionError);

  p = good;
  p.q_nom.pop_back();
  CHECK_THROWS_WITH(p.validate(model), Catch::Contains("q_nom"));

  p = good;
  p.q_nom[2][0] = 2.0;  // non-unit quaternion
  CHECK_THROWS_WITH(p.validate(model), Catch::Contains("q_nom[2]"));

  p = good;
  p.unactuated_dofs = std::vector<int>{0, 6};
  CHECK_THROWS_AS(p.validate(model), ConfigError);

  // the optimizer validates on construction
  p = good;
  p.Qq[0] = -2.0;
  CHECK_THROWS_AS(idto::TrajectoryOptimizer(model, p), ConfigError);
}

TEST_CASE("unactuated DoFs default to the free joint and can be overridden", "[idto]") {
  const Model box = build_free_box<double>();
  idto::ProblemDefinition p;
  p.num_steps = 2;
  p.time_step = 0.1;
  p.q_init = neutral(box);
  p.v_init = Eigen::VectorXd::Zero(6);
  p.q_nom.assign(3, p.q_init);
  p.v_nom.assign(3, p.v_init);
  p.Qq = p.Qv = p.R = p.Qf_q = p.Qf_v = Eigen::VectorXd::Ones(6);
  const idto::TrajectoryOptimizer opt(box, p);
  CHECK(opt.unactuated_dofs() == std::vector<int>{0, 1, 2, 3, 4, 5});
  CHECK(opt.has_constraints());

  const Model acrobot = build_double_pendulum<double>();
  idto::ProblemDefinition a;
  a.num_steps = 2;
  a.time_step = 0.1;
  a.q_init = Eigen::VectorXd::Zero(2);
  a.v_init = Eigen::VectorXd::Zero(2);
  a.q_nom.assign(3, a.q_init);
  a.v_nom.assign(3, a.v_init);
  a.Qq = a.Qv = a.R = a.Qf_q = a.Qf_v = Eigen::VectorXd::Ones(2);
  CHECK_FALSE(idto::TrajectoryOptimizer(acrobot, a).has_constraints());
  a.unactuated_dofs = std::vector<int>{0};
  CHECK(idto::TrajectoryOptimizer(acrobot, a).has_constraints());
}
