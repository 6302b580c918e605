// YAML config reading (io/yaml.hpp, environment_yaml.hpp, trajopt_yaml.hpp), the output
// writer, and the examples/trajopt problems solved end to end.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "cimpc/io/environment_yaml.hpp"
#include "cimpc/io/trajopt_output.hpp"
#include "cimpc/io/trajopt_yaml.hpp"
#include "cimpc/io/yaml.hpp"

using namespace cimpc;
using Catch::Matchers::Contains;

namespace {

const std::string kExamples = std::string(CIMPC_SOURCE_DIR) + "/examples/trajopt/";

// Reads a problem from text as if it were a file in examples/trajopt (URDF paths resolve there).
io::TrajoptConfig trajopt_from(const std::string& text) {
  return io::read_trajopt(io::load_yaml_string(text, kExamples + "test.yaml"));
}

// The pendulum example with one line replaced.
std::string pendulum_with(const std::string& from, const std::string& to) {
  std::ifstream file(kExamples + "pendulum.yaml");
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    trajopt_from(text);
  } catch (const YamlError& e) {
    return e.what();
  }
  return "no error";
}

// Solves an example file; the output folder is written and read back by the callers.
struct Solved {
  io::TrajoptConfig config;
  idto::Solution solution;
  idto::SolverStats stats;
};

Solved solve_example(const std::string& name) {
  Solved out{io::load_trajopt_file(kExamples + name), {}, {}};
  io::solve_trajopt(out.config, out.solution, out.stats);
  WARN(name << ": " << idto::to_string(out.stats.status) << ", " << out.stats.num_iterations
            << " iterations, cost " << out.stats.initial_cost << " -> " << out.stats.final_cost
            << ", violation " << out.stats.max_constraint_violation << ", "
            << out.stats.solve_time_ms << " ms");
  return out;
}

}  // namespace

TEST_CASE("yaml helpers: typed getters and file:line errors", "[trajopt][yaml]") {
  const io::YamlNode root = io::load_yaml_string(
      "a:\n  n: 3\n  x: 0.5\n  v: [1, 2, 3]\n  flag: yes\n  s: hi\n  bad: .nan\n", "t.yaml");
  const io::YamlMap top = root.as_map({"a"});
  const io::YamlMap a = top.get_map("a", {"n", "x", "v", "flag", "s", "bad", "opt"});
  CHECK(a.get<int>("n") == 3);
  CHECK(a.get<double>("x") == 0.5);
  CHECK(a.get<double>("opt", 7.0) == 7.0);
  CHECK(a.get<Eigen::Vector3d>("v") == Eigen::Vector3d(1, 2, 3));
  CHECK(a.get_vector("v").size() == 3);
  CHECK(a.get_vector_or_scalar("x", 4) == Eigen::VectorXd::Constant(4, 0.5));
  CHECK(a.get<bool>("flag"));
  CHECK(a.get<std::string>("s") == "hi");
  CHECK_THROWS_WITH(a.get<double>("bad"), "t.yaml:7: 'a.bad' is not finite (.nan)");
  CHECK_THROWS_WITH(a.get<int>("x"), "t.yaml:3: 'a.x' must be an integer, got '0.5'");
  CHECK_THROWS_WITH(a.get_vector("v", 2), "t.yaml:4: 'a.v' has 3 entries, expected 2");
  CHECK_THROWS_WITH(a.get<double>("missing"), "t.yaml:2: missing required key 'missing' in 'a'");
  CHECK_THROWS_WITH(top.get_map("a", {"n"}),
                    Contains("t.yaml:3: unknown key 'x' in 'a' (expected one of: n)"));
  CHECK_THROWS_WITH(io::load_yaml_string("a: [1, 2\nb: 3\n", "s.yaml"),
                    Contains("s.yaml:2:") && Contains("YAML syntax error"));
  CHECK_THROWS_WITH(io::load_yaml_string("a: 1\na: 2\n", "d.yaml").as_map({"a"}),
                    "d.yaml:2: duplicate key 'a' at the top level");
  CHECK_THROWS_AS(io::load_yaml_file(kExamples + "no_such_file.yaml"), ConfigError);
  CHECK_THROWS_WITH(io::load_yaml_file(kExamples), Contains("is a directory, not a YAML file"));
  // a huge value is quoted as an excerpt with its length, not whole
  const std::string huge(200000, '9');
  const io::YamlNode big = io::load_yaml_string("n: " + huge + "\ns: " + std::string(200000, 'x') + "\n", "b.yaml");
  const io::YamlMap b = big.as_map({"n", "s"});
  try {
    b.get<int>("n");
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).size() < 200);
    CHECK_THAT(e.what(), Contains("(200000 characters)"));
  }
  CHECK_THROWS_WITH(b.get_enum<int>("s", {{"a", 1}}), Contains("... (200000 characters)"));
  CHECK_THROWS_WITH(io::load_yaml_string(std::string(1000, 'k') + ": 1\n", "k.yaml").as_map({"a"}),
                    Contains("(1000 characters)"));
}

TEST_CASE("problem files: bad input is named with its line", "[trajopt][yaml]") {
  REQUIRE_NOTHROW(trajopt_from(pendulum_with("", "")));
  CHECK_THAT(error_of(pendulum_with("  Qv: 0.1", "  Qvv: 0.1")),
             Contains("test.yaml:13: unknown key 'Qvv' in 'problem' (expected one of: N, dt,"));
  CHECK_THAT(error_of(pendulum_with("  dt: 0.05\n", "")),
             Contains("'problem' needs 'dt' (every interval) or 'time_steps' (N intervals)"));
  CHECK_THAT(error_of(pendulum_with("  dt: 0.05\n", "  dt: 0.05\n  time_steps: 0.05\n")),
             Contains("'problem' has both 'dt' and 'time_steps': give one of them"));
  CHECK_THAT(error_of(pendulum_with("  dt: 0.05\n", "  time_steps: [0.05, 0.05]\n")),
             Contains("'problem.time_steps' has 2 entries, expected 40"));
  CHECK_THAT(error_of(pendulum_with("  dt: 0.05\n", "  dt: 0.05\n  running_weights: [1, 0.5]\n")),
             Contains("'problem.running_weights' has 2 entries, expected 40"));
  {
    std::string weights = "[-1";  // 40 entries, the first negative
    for (int t = 1; t < 40; ++t) weights += ", 1";
    CHECK_THAT(error_of(pendulum_with("  dt: 0.05\n", "  dt: 0.05\n  running_weights: " + weights + "]\n")),
               Contains("'problem.running_weights' entry 0 must be in [0, 1e+06], got -1"));
    // 0 is allowed: that knot's running cost is off
    const io::TrajoptConfig c =
        trajopt_from(pendulum_with("  dt: 0.05\n", "  dt: 0.05\n  running_weights: [0" + weights.substr(3) + "]\n"));
    REQUIRE(c.problem.running_weights.size() == 40);
    CHECK(c.problem.running_weights[0] == 0.0);
    CHECK(c.problem.running_weights[39] == 1.0);
  }
  CHECK_THAT(error_of(pendulum_with("q_init: [0.0]", "q_init: [0.0, 1.0]")),
             Contains("test.yaml:7: 'problem.q_init' has 2 entries, expected 1"));
  CHECK_THAT(error_of(pendulum_with("  R: 5.0", "  R: .nan")),
             Contains("test.yaml:14: 'problem.R' is not finite (.nan)"));
  CHECK_THAT(error_of(pendulum_with("  R: 5.0", "  R: -1")), Contains("'problem.R' must be >= 0"));
  CHECK_THAT(error_of(pendulum_with("scaling_method: double_sqrt", "scaling_method: cubic")),
             Contains("'solver.scaling_method' has unknown value 'cubic' (expected one of: sqrt,"));
  CHECK_THAT(error_of(pendulum_with("initial_guess: initial", "initial_guess: random")),
             Contains("'initial_guess' has unknown value 'random'"));
  CHECK_THAT(error_of(pendulum_with("  N: 40", "  N: [40")), Contains("YAML syntax error"));
  CHECK_THAT(error_of(pendulum_with("  N: 40", "  N: 0")), Contains("'problem.N' must be in [1, 100000], got 0"));
  CHECK_THAT(error_of(pendulum_with("  N: 40", "  N: 1000000000")),
             Contains("'problem.N' must be in [1, 100000], got 1000000000 (memory grows with N)"));
  CHECK_THAT(error_of(pendulum_with("  dt: 0.05", "  dt: 1e300")), Contains("'problem.dt' must be in (0, 10] s, got 1e+300"));
  CHECK_THAT(error_of(pendulum_with("urdf: pendulum.urdf", "urdf: .")), Contains("is a directory, not a URDF file"));
  CHECK_THAT(error_of(pendulum_with("urdf: pendulum.urdf", "urdf: missing.urdf")),
             Contains("test.yaml:2: 'urdf' cannot be loaded") && Contains("cannot open"));
  CHECK_THAT(error_of(pendulum_with("  trust_region_initial: 0.1", "  trust_region_initial: 1e9")),
             Contains("'trust_region_initial' exceeds 'trust_region_max'"));
  CHECK_THAT(error_of(pendulum_with("    q_nom: [3.1415]", "    q_nom: [[1.0], [2.0]]")),
             Contains("'problem.nominal.q_nom' has 2 knots, expected N + 1 = 41"));
  CHECK_THAT(error_of(pendulum_with("    v_nom: [0.0]", "    v_nom: [0.0]\n    goal: [1.0]")),
             Contains("'problem.nominal' needs either 'q_nom'"));
  CHECK_THAT(error_of(pendulum_with("solver:\n", "solver:\n  contact: {stifness: 1}\n")),
             Contains("unknown key 'stifness' in 'solver.contact'"));
}

TEST_CASE("problem files: every solver setting is read", "[trajopt][yaml]") {
  const io::TrajoptConfig c = trajopt_from(pendulum_with(
      "solver:\n",
      "solver:\n  method: linesearch\n  derivatives: central_differences\n"
      "  max_linesearch_iterations: 7\n  armijo_c: 0.01\n  equality_constraints: false\n"
      "  check_convergence: true\n  cost_reduction_abs_tol: 1e-3\n  cost_reduction_rel_tol: 2e-3\n"
      "  gradient_abs_tol: 3e-3\n  gradient_rel_tol: 4e-3\n  step_abs_tol: 5e-3\n"
      "  step_rel_tol: 6e-3\n  finite_difference_step: 1e-5\n  num_threads: 1\n"
      "  contact: {stiffness: 123, dissipation_velocity: 0.2, smoothing: 0.03, "
      "friction_coefficient: 0.7, stiction_velocity: 0.09}\n"));
  const idto::SolverParameters& s = c.solver;
  CHECK(s.method == idto::SolverMethod::kLinesearch);
  CHECK(s.derivatives == idto::DerivativeMethod::kCentralDifferences);
  CHECK(s.max_iterations == 50);
  CHECK(s.max_linesearch_iterations == 7);
  CHECK(s.armijo_c == 0.01);
  CHECK(s.scaling_method == idto::ScalingMethod::kDoubleSqrt);
  CHECK_FALSE(s.equality_constraints);
  CHECK(s.check_convergence);
  CHECK(s.cost_reduction_abs_tol == 1e-3);
  CHECK(s.cost_reduction_rel_tol == 2e-3);
  CHECK(s.gradient_abs_tol == 3e-3);
  CHECK(s.gradient_rel_tol == 4e-3);
  CHECK(s.step_abs_tol == 5e-3);
  CHECK(s.step_rel_tol == 6e-3);
  CHECK(s.finite_difference_step == 1e-5);
  CHECK(s.contact.stiffness == 123);
  CHECK(s.contact.dissipation_velocity == 0.2);
  CHECK(s.contact.smoothing == 0.03);
  CHECK(s.contact.friction_coefficient == 0.7);
  CHECK(s.contact.stiction_velocity == 0.09);
  CHECK(c.problem.q_nom.size() == 41);
  CHECK(c.problem.R == Eigen::VectorXd::Constant(1, 5.0));
}

TEST_CASE("environment YAML: read, round trip, errors", "[trajopt][yaml][environment]") {
  const std::string text =
      "half_spaces:\n  - {name: ground, normal: [0, 0, 1], offset: -0.1}\n"
      "boxes:\n  - {name: step, center: [1, 0, 0.05], half_extents: [0.2, 0.5, 0.05], "
      "rpy: [0.1, -0.2, 0.3]}\n"
      "spheres:\n  - {name: rock, center: [0.5, 0.3, 0], radius: 0.1}\n";
  const Environment env = io::read_environment(io::load_yaml_string(text, "env.yaml"));
  REQUIRE(env.half_spaces.size() == 1);
  REQUIRE(env.boxes.size() == 1);
  REQUIRE(env.spheres.size() == 1);
  CHECK(env.half_spaces[0].h == -0.1);
  CHECK(env.boxes[0].name == "step");
  CHECK((env.boxes[0].R_WO - rotation_from_rpy(0.1, -0.2, 0.3)).norm() < 1e-15);
  CHECK(env.spheres[0].radius == 0.1);

  const Environment back =
      io::read_environment(io::load_yaml_string(io::environment_to_yaml(env), "back.yaml"));
  REQUIRE(back.num_shapes() == 3);
  CHECK(back.half_spaces[0].n == env.half_spaces[0].n);
  CHECK(back.half_spaces[0].h == env.half_spaces[0].h);
  CHECK(back.half_spaces[0].name == "ground");
  CHECK(back.boxes[0].R_WO == env.boxes[0].R_WO);
  CHECK(back.boxes[0].p_WO == env.boxes[0].p_WO);
  CHECK(back.boxes[0].half_extents == env.boxes[0].half_extents);
  CHECK(back.spheres[0].p_WO == env.spheres[0].p_WO);
  CHECK(back.spheres[0].name == "rock");

  const auto env_error = [](const std::string& yaml) -> std::string {
    try {
      io::read_environment(io::load_yaml_string(yaml, "env.yaml"));
    } catch (const YamlError& e) {
      return e.what();
    }
    return "no error";
  };
  CHECK_THAT(env_error("half_spaces:\n  - {normal: [0, 0, 2]}\n"),
             Contains("env.yaml:2: 'half_spaces[0].normal' must be a unit vector"));
  CHECK_THAT(env_error("boxes:\n  - {center: [0, 0, 0], half_extents: [1, 1]}\n"),
             Contains("'boxes[0].half_extents' has 2 entries, expected 3"));
  CHECK_THAT(env_error("boxes:\n  - {center: [0,0,0], half_extents: [1,1,1], "
                       "rotation: [[1,0,0],[0,1,0],[0,0,-1]]}\n"),
             Contains("'boxes[0].rotation' is not a rotation matrix"));
  CHECK_THAT(env_error("spheres:\n  - {center: [0, 0, 0], radius: 0}\n"),
             Contains("'spheres[0].radius' must be > 0"));
  CHECK_THAT(env_error("cylinders: []\n"), Contains("unknown key 'cylinders' at the top level"));
}

TEST_CASE("problem files: uneven knots from time_steps, in the output's time column", "[trajopt][yaml]") {
  // 20 intervals of 0.025 s, then 20 of 0.075 s: the pendulum's 2 s, fine then coarse
  std::string list = "[";
  for (int t = 0; t < 40; ++t) list += std::string(t ? ", " : "") + (t < 20 ? "0.025" : "0.075");
  list += "]";
  const io::TrajoptConfig config = trajopt_from(pendulum_with("  dt: 0.05\n", "  time_steps: " + list + "\n"));
  REQUIRE(config.problem.time_steps.size() == 40);
  CHECK(config.problem.time_steps[19] == 0.025);
  CHECK(config.problem.time_steps[20] == 0.075);
  const std::vector<double> times = config.problem.knot_times();
  CHECK(times.back() == Approx(2.0));
  std::string bad = list;
  bad.replace(1, 5, "-0.01");
  CHECK_THAT(error_of(pendulum_with("  dt: 0.05\n", "  time_steps: " + bad + "\n")),
             Contains("'problem.time_steps' entry 0 must be in (0, 10] s, got -0.01"));

  io::TrajoptConfig solved = config;
  solved.solver.max_iterations = 5;
  idto::Solution solution;
  idto::SolverStats stats;
  io::solve_trajopt(solved, solution, stats);
  const std::string dir = (std::filesystem::temp_directory_path() / "cimpc_trajopt_test_uneven").string();
  std::filesystem::remove_all(dir);
  io::write_trajopt_output(dir, solved.model, times, solution, stats);
  std::ifstream q_csv(dir + "/q.csv");
  std::string line;
  std::vector<double> column;
  std::getline(q_csv, line);  // header
  while (std::getline(q_csv, line)) column.push_back(std::stod(line.substr(0, line.find(','))));
  REQUIRE(column.size() == 41);
  CHECK(column[20] == times[20]);  // 0.5 s
  CHECK(column[21] - column[20] == Approx(0.075));
  CHECK(column.back() == times.back());
  // one time per knot, or nothing is written
  std::filesystem::remove_all(dir);
  CHECK_THROWS_AS(io::write_trajopt_output(dir, solved.model, std::vector<double>(40, 0.0), solution, stats),
                  DimensionError);
  CHECK_FALSE(std::filesystem::exists(dir + "/q.csv"));
  // the even-grid writer needs a time step: an uneven problem's time_step is not one
  CHECK_THROWS_AS(io::write_trajopt_output(dir, solved.model, solved.problem.time_step, solution, stats), ConfigError);
}

TEST_CASE("pendulum example swings up, output files are written and parse", "[trajopt][examples]") {
  const Solved s = solve_example("pendulum.yaml");
  // within 0.1 rad of upright: the terminal weight trades ~0.05 rad against torque
  CHECK(std::abs(s.solution.q.back()[0] - 3.1415) < 0.1);
  CHECK(s.stats.final_cost < 0.5 * s.stats.initial_cost);

  const std::string dir =
      (std::filesystem::temp_directory_path() / "cimpc_trajopt_test_pendulum").string();
  std::filesystem::remove_all(dir);
  // an earlier solve with contact left its forces: a solve without contact must remove them
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/contact_forces.csv") << "t,foot_fx\n0,1\n";
  io::write_trajopt_output(dir, s.config.model, s.config.problem.time_step, s.solution, s.stats);
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    CHECK(entry.path().extension() != ".tmp");  // no temporary left behind
  const YAML::Node stats = YAML::LoadFile(dir + "/stats.json");  // JSON is YAML
  CHECK(stats["converged"].as<bool>() == (s.stats.status == idto::ExitStatus::kConverged));
  CHECK(stats["exit_status"].as<std::string>() == idto::to_string(s.stats.status));
  CHECK(stats["iterations"].as<int>() == s.stats.num_iterations);
  CHECK(stats["final_cost"].as<double>() == s.stats.final_cost);
  CHECK(stats["max_constraint_violation"].as<double>() == s.stats.max_constraint_violation);
  CHECK(stats["solve_ms"].as<double>() >= 0.0);
  REQUIRE(stats["history"].size() == s.stats.iterations.size());
  CHECK(stats["history"][3]["cost"].as<double>() == s.stats.iterations[3].cost);
  CHECK(stats["history"][3]["time_ms"]["total"].as<double>() >= 0.0);
  std::ifstream q_csv(dir + "/q.csv");
  std::string header, last, line;
  std::getline(q_csv, header);
  CHECK(header == "t,pivot");
  int rows = 0;
  while (std::getline(q_csv, line)) last = line, ++rows;
  CHECK(rows == 41);
  CHECK(std::stod(last.substr(last.find(',') + 1)) == s.solution.q.back()[0]);
  CHECK(std::filesystem::exists(dir + "/tau.csv"));
  CHECK_FALSE(std::filesystem::exists(dir + "/contact_forces.csv"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("acrobot example swings up with a passive shoulder", "[trajopt][examples]") {
  const Solved s = solve_example("acrobot.yaml");
  // goal (3.1415, 0) within 0.15 rad per joint, shoulder torque zero by the constraint
  CHECK(std::abs(s.solution.q.back()[0] - 3.1415) < 0.15);
  CHECK(std::abs(s.solution.q.back()[1]) < 0.15);
  CHECK(s.stats.max_constraint_violation < 1e-6);
  for (const auto& tau : s.solution.tau) CHECK(std::abs(tau[0]) < 1e-6);
}

TEST_CASE("hopper example makes and breaks contact to move forward", "[trajopt][examples]") {
  const Solved s = solve_example("hopper.yaml");
  const double weight = s.config.model.total_mass() * 9.81;
  const auto& forces = s.solution.contact_forces;
  REQUIRE(forces.size() == 41);
  // stance: the foot carries at least half the weight; flight: less than 1 % of it
  int first_flight = -1, stance_after_flight = -1;
  for (int t = 1; t <= 40; ++t) {
    const double fz = forces[t][0].z();
    if (first_flight < 0 && fz < 0.01 * weight) first_flight = t;
    if (first_flight >= 0 && stance_after_flight < 0 && fz > 0.5 * weight) stance_after_flight = t;
  }
  INFO("first flight knot " << first_flight << ", landing knot " << stance_after_flight);
  CHECK(forces[0][0].z() > 0.5 * weight);  // starts standing
  CHECK(first_flight > 0);                 // takes off ...
  CHECK(stance_after_flight > first_flight);  // ... and lands again
  // at least 0.4 m of the 0.5 m goal, with no thrust on the base
  CHECK(s.solution.q.back()[0] > 0.4);
  CHECK(s.stats.max_constraint_violation < 1e-6);
}

TEST_CASE("Achilles standing converges with zero base wrench", "[trajopt][examples][achilles]") {
  const Solved s = solve_example("achilles_standing.yaml");
  REQUIRE(s.config.model.nv == 24);
  REQUIRE(s.config.model.contact_spheres.size() == 6);
  const double weight = s.config.model.total_mass() * 9.81;
  CHECK(s.stats.iterations.front().constraint_violation > 0.3 * weight);
  CHECK(s.stats.max_constraint_violation < 1e-3 * weight);
  for (const auto& tau : s.solution.tau) CHECK(tau.head<6>().cwiseAbs().maxCoeff() < 1e-3 * weight);
  CHECK(s.stats.final_cost < 1e-3 * s.stats.initial_cost);
  CHECK(s.solution.v.back().head<6>().norm() < 0.05);
}
