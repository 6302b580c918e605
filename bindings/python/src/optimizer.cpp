// The optimizer: environment, problem, solver settings, TrajectoryOptimizer and the problem
// files of cimpc-trajopt (docs/python.md#optimizer).
#include <optional>

#include "common.hpp"

#include "cimpc/contact/environment.hpp"
#include "cimpc/idto/problem_definition.hpp"
#include "cimpc/idto/solver_parameters.hpp"
#include "cimpc/idto/trajectory_optimizer.hpp"
#include "cimpc/io/environment_yaml.hpp"
#include "cimpc/io/trajopt_output.hpp"
#include "cimpc/io/trajopt_yaml.hpp"

namespace cimpc::python {

using namespace pybind11::literals;
using idto::TrajectoryOptimizer;
using Trajectory = std::vector<Eigen::VectorXd>;

namespace {

/// What solve() returns: the trajectory and the statistics of one solve.
struct TrajectoryResult {
  idto::Solution solution;
  idto::SolverStats stats;
};

py::dict stats_dict(const idto::SolverStats& s) {
  py::dict d;
  d["status"] = idto::to_string(s.status);
  d["reason"] = std::string(s.reason);
  d["num_iterations"] = s.num_iterations;
  d["initial_cost"] = s.initial_cost;
  d["final_cost"] = s.final_cost;
  d["max_constraint_violation"] = s.max_constraint_violation;
  d["solve_time_ms"] = s.solve_time_ms;
  // one array per field, one entry per iteration
  const auto column = [&](auto field) {
    py::array_t<double> a(static_cast<py::ssize_t>(s.iterations.size()));
    auto w = a.mutable_unchecked<1>();
    for (std::size_t i = 0; i < s.iterations.size(); ++i) w(static_cast<py::ssize_t>(i)) = field(s.iterations[i]);
    return a;
  };
  using It = idto::IterationStats;
  py::dict it;
  it["iteration"] = column([](const It& x) { return double(x.iteration); });
  it["cost"] = column([](const It& x) { return x.cost; });
  it["gradient_norm"] = column([](const It& x) { return x.gradient_norm; });
  it["trust_ratio"] = column([](const It& x) { return x.trust_ratio; });
  it["trust_region_radius"] = column([](const It& x) { return x.trust_region_radius; });
  it["step_norm"] = column([](const It& x) { return x.step_norm; });
  it["constraint_violation"] = column([](const It& x) { return x.constraint_violation; });
  it["accepted"] = column([](const It& x) { return x.accepted ? 1.0 : 0.0; });
  it["time_derivatives_ms"] = column([](const It& x) { return x.time_derivatives_ms; });
  it["time_assembly_ms"] = column([](const It& x) { return x.time_assembly_ms; });
  it["time_factorization_ms"] = column([](const It& x) { return x.time_factorization_ms; });
  it["time_step_ms"] = column([](const It& x) { return x.time_step_ms; });
  it["time_other_ms"] = column([](const It& x) { return x.time_other_ms; });
  it["time_total_ms"] = column([](const It& x) { return x.time_total_ms; });
  d["iterations"] = it;
  return d;
}

py::ssize_t width_of(const Trajectory& x) { return x.empty() ? 0 : x.front().size(); }

TrajectoryResult solve_with(const TrajectoryOptimizer& optimizer, idto::TrajectoryOptimizerState& state,
                            const std::optional<Trajectory>& initial_guess) {
  if (initial_guess) optimizer.set_initial_guess(state, *initial_guess);
  TrajectoryResult result;
  py::gil_scoped_release release;
  optimizer.solve(state, result.solution, result.stats);
  return result;
}

}  // namespace

void bind_optimizer(py::module_& m) {
  // ---- environment ----
  py::class_<HalfSpace>(m, "HalfSpace", "Solid half-space {x : n^T x <= h} (world frame); n points toward the robot.")
      .def(py::init([](const Eigen::Vector3d& n, double h, const std::string& name) { return HalfSpace{n, h, name}; }),
           "n"_a = Eigen::Vector3d(0, 0, 1), "h"_a = 0.0, "name"_a = "")
      .def_readwrite("n", &HalfSpace::n, "outward unit normal, (3,)")
      .def_readwrite("h", &HalfSpace::h, "offset [m]: the plane n^T x = h")
      .def_readwrite("name", &HalfSpace::name);
  py::class_<Box>(m, "Box", "Solid box: pose (R_WO, p_WO) of its centre frame and half side lengths.")
      .def(py::init([](const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO, const Eigen::Vector3d& half_extents,
                       const std::string& name) { return Box{R_WO, p_WO, half_extents, name}; }),
           "R_WO"_a = Eigen::Matrix3d::Identity(), "p_WO"_a = Eigen::Vector3d::Zero(),
           "half_extents"_a = Eigen::Vector3d::Constant(0.5), "name"_a = "")
      .def_readwrite("R_WO", &Box::R_WO)
      .def_readwrite("p_WO", &Box::p_WO)
      .def_readwrite("half_extents", &Box::half_extents)
      .def_readwrite("name", &Box::name);
  py::class_<Sphere>(m, "Sphere", "Solid ball of a centre p_WO and a radius [m].")
      .def(py::init([](const Eigen::Vector3d& p_WO, double radius, const std::string& name) {
             return Sphere{p_WO, radius, name};
           }),
           "p_WO"_a = Eigen::Vector3d::Zero(), "radius"_a = 1.0, "name"_a = "")
      .def_readwrite("p_WO", &Sphere::p_WO)
      .def_readwrite("radius", &Sphere::radius)
      .def_readwrite("name", &Sphere::name);
  py::class_<Environment>(m, "Environment",
                          "The world-fixed solids the robot's contact spheres touch (docs/contact.md).")
      .def(py::init([](std::vector<HalfSpace> half_spaces, std::vector<Box> boxes, std::vector<Sphere> spheres) {
             Environment env{std::move(half_spaces), std::move(boxes), std::move(spheres)};
             env.validate();
             return env;
           }),
           "half_spaces"_a = std::vector<HalfSpace>{}, "boxes"_a = std::vector<Box>{},
           "spheres"_a = std::vector<Sphere>{}, "Validated on construction (raises ConfigError naming the item).")
      .def_static("flat_ground", &Environment::flat_ground, "height"_a = 0.0, "The half-space z <= height.")
      .def_readwrite("half_spaces", &Environment::half_spaces, "list of HalfSpace (assign a whole list)")
      .def_readwrite("boxes", &Environment::boxes, "list of Box (assign a whole list)")
      .def_readwrite("spheres", &Environment::spheres, "list of Sphere (assign a whole list)")
      .def("num_shapes", &Environment::num_shapes)
      .def("validate", &Environment::validate, "Raises ConfigError naming the first bad item.");
  m.def("load_environment", &io::load_environment_file, "path"_a,
        "Environment from a YAML file (docs/trajopt.md#environment-ioenvironment_yamlhpp); YamlError names file, line and key.");

  // ---- settings ----
  py::class_<ContactParameters>(m, "ContactParameters", "Compliant contact of the optimizer (docs/contact.md).")
      .def(py::init<>())
      .def_readwrite("stiffness", &ContactParameters::stiffness, "k [N/m], > 0")
      .def_readwrite("dissipation_velocity", &ContactParameters::dissipation_velocity, "v_d [m/s], > 0")
      .def_readwrite("smoothing", &ContactParameters::smoothing, "sigma [m], > 0")
      .def_readwrite("friction_coefficient", &ContactParameters::friction_coefficient, "mu, >= 0")
      .def_readwrite("stiction_velocity", &ContactParameters::stiction_velocity, "v_s [m/s], > 0")
      .def("validate", &ContactParameters::validate);
  py::enum_<idto::SolverMethod>(m, "SolverMethod")
      .value("TRUST_REGION", idto::SolverMethod::kTrustRegion)
      .value("LINESEARCH", idto::SolverMethod::kLinesearch);
  py::enum_<idto::DerivativeMethod>(m, "DerivativeMethod")
      .value("ANALYTIC", idto::DerivativeMethod::kAnalytic)
      .value("CENTRAL_DIFFERENCES", idto::DerivativeMethod::kCentralDifferences);
  py::enum_<idto::ContactDerivativeMethod>(m, "ContactDerivativeMethod")
      .value("ANALYTIC", idto::ContactDerivativeMethod::kAnalytic)
      .value("CENTRAL_DIFFERENCES", idto::ContactDerivativeMethod::kCentralDifferences);
  py::enum_<idto::ScalingMethod>(m, "ScalingMethod")
      .value("SQRT", idto::ScalingMethod::kSqrt)
      .value("ADAPTIVE_SQRT", idto::ScalingMethod::kAdaptiveSqrt)
      .value("DOUBLE_SQRT", idto::ScalingMethod::kDoubleSqrt)
      .value("ADAPTIVE_DOUBLE_SQRT", idto::ScalingMethod::kAdaptiveDoubleSqrt);
  using P = idto::SolverParameters;
  py::class_<P>(m, "SolverParameters",
                "Settings of TrajectoryOptimizer (docs/method/idto.md#solver-parameter-defaults); the\n"
                "optimizer validates them (ConfigError naming the field).")
      .def(py::init<>())
      .def_readwrite("method", &P::method)
      .def_readwrite("derivatives", &P::derivatives)
      .def_readwrite("contact_derivatives", &P::contact_derivatives)
      .def_readwrite("max_iterations", &P::max_iterations, "iteration budget, >= 0")
      .def_readwrite("max_linesearch_iterations", &P::max_linesearch_iterations)
      .def_readwrite("armijo_c", &P::armijo_c)
      .def_readwrite("trust_region_initial", &P::trust_region_initial, "Delta_0 on a cold start (scaled units)")
      .def_readwrite("trust_region_max", &P::trust_region_max)
      .def_readwrite("scaling", &P::scaling)
      .def_readwrite("scaling_method", &P::scaling_method)
      .def_readwrite("equality_constraints", &P::equality_constraints, "tau_t[U] = 0 on the unactuated DoFs")
      .def_readwrite("check_convergence", &P::check_convergence)
      .def_readwrite("cost_reduction_abs_tol", &P::cost_reduction_abs_tol)
      .def_readwrite("cost_reduction_rel_tol", &P::cost_reduction_rel_tol)
      .def_readwrite("gradient_abs_tol", &P::gradient_abs_tol)
      .def_readwrite("gradient_rel_tol", &P::gradient_rel_tol)
      .def_readwrite("step_abs_tol", &P::step_abs_tol)
      .def_readwrite("step_rel_tol", &P::step_rel_tol)
      .def_readwrite("finite_difference_step", &P::finite_difference_step)
      .def_readwrite("num_threads", &P::num_threads, "only 1 is implemented")
      .def_readwrite("contact", &P::contact, "ContactParameters (assign a whole one)")
      .def("validate", &P::validate);

  // ---- the problem ----
  using Problem = idto::ProblemDefinition;
  py::class_<Problem>(m, "ProblemDefinition",
                      "min over q_1..q_N of sum_t h_{t+1} (|q_t - qn_t|^2_Qq + |v_t - vn_t|^2_Qv + |tau_t|^2_R)\n"
                      "+ |q_N - qn_N|^2_Qf_q + |v_N - vn_N|^2_Qf_v (docs/method/idto.md#cost). Weights are\n"
                      "diagonals of size nv (per velocity coordinate, also for positions: tangent-space errors).")
      .def(py::init<>())
      .def_readwrite("num_steps", &Problem::num_steps, "N >= 1: knots t = 0..N")
      .def_readwrite("time_step", &Problem::time_step, "dt > 0 [s]: every interval, unless time_steps is given")
      .def_readwrite("time_steps", &Problem::time_steps,
                     "h_1..h_N [s] for knots spaced unevenly (size N), or empty: every interval is time_step")
      .def_readwrite("running_weights", &Problem::running_weights,
                     "s_0..s_{N-1} >= 0: knot t's running cost weighted h_{t+1} s_t (a discounted horizon), "
                     "or empty: every s_t is 1")
      .def("knot_time", &Problem::knot_time, "t"_a, "time of knot t since knot 0 [s]")
      .def_readwrite("q_init", &Problem::q_init, "q_0, (nq,)")
      .def_readwrite("v_init", &Problem::v_init, "v_0, (nv,)")
      .def_property(
          "q_nom", [](const Problem& p) { return stack_rows(p.q_nom, width_of(p.q_nom)); },
          [](Problem& p, Trajectory q) { p.q_nom = std::move(q); }, "nominal configurations, (N + 1, nq)")
      .def_property(
          "v_nom", [](const Problem& p) { return stack_rows(p.v_nom, width_of(p.v_nom)); },
          [](Problem& p, Trajectory v) { p.v_nom = std::move(v); }, "nominal velocities, (N + 1, nv)")
      .def_readwrite("Qq", &Problem::Qq, "running position weight, (nv,)")
      .def_readwrite("Qv", &Problem::Qv, "running velocity weight, (nv,)")
      .def_readwrite("R", &Problem::R, "generalized-force weight, (nv,)")
      .def_readwrite("Qf_q", &Problem::Qf_q, "terminal position weight, (nv,)")
      .def_readwrite("Qf_v", &Problem::Qf_v, "terminal velocity weight, (nv,)")
      .def_readwrite("unactuated_dofs", &Problem::unactuated_dofs,
                     "velocity indices with tau = 0 imposed; None: the free joints' (the default)")
      .def("validate", &Problem::validate, "model"_a,
           "Raises DimensionError, ConfigError or NumericalError naming the field.");
  m.def("set_linear_nominal",
        [](const Model& model, Problem& problem, ConstVector q_start, ConstVector q_end) {
          idto::set_linear_nominal(model, problem, q_start, q_end);
        },
        "model"_a, "problem"_a, "q_start"_a, "q_end"_a,
        "Fills problem.q_nom / v_nom by interpolating from q_start to q_end over the horizon.");

  // ---- results ----
  py::class_<TrajectoryResult>(m, "TrajectorySolution", "A solve's trajectory and statistics.")
      .def_property_readonly("q", [](const TrajectoryResult& r) { return stack_rows(r.solution.q, width_of(r.solution.q)); },
                             "configurations, (N + 1, nq)")
      .def_property_readonly("v", [](const TrajectoryResult& r) { return stack_rows(r.solution.v, width_of(r.solution.v)); },
                             "velocities, (N + 1, nv); v[0] = v_init")
      .def_property_readonly("tau",
                             [](const TrajectoryResult& r) { return stack_rows(r.solution.tau, width_of(r.solution.tau)); },
                             "generalized forces, (N, nv); tau[t] acts over [t, t + 1], unactuated rows included")
      .def_property_readonly("contact_forces",
                             [](const TrajectoryResult& r) {
                               const auto& f = r.solution.contact_forces;
                               const py::ssize_t ns = f.empty() ? 0 : static_cast<py::ssize_t>(f.front().size());
                               py::array_t<double> out({static_cast<py::ssize_t>(f.size()), ns, py::ssize_t(3)});
                               auto w = out.mutable_unchecked<3>();
                               for (std::size_t t = 0; t < f.size(); ++t)
                                 for (py::ssize_t s = 0; s < ns; ++s)
                                   for (py::ssize_t k = 0; k < 3; ++k)
                                     w(static_cast<py::ssize_t>(t), s, k) = f[t][static_cast<std::size_t>(s)][k];
                               return out;
                             },
                             "net contact force on each robot sphere in the world [N], (N + 1, nspheres, 3)")
      .def_property_readonly("cost", [](const TrajectoryResult& r) { return r.solution.cost; })
      .def_property_readonly("status", [](const TrajectoryResult& r) { return std::string(idto::to_string(r.stats.status)); },
                             "why the solve stopped: converged, max_iterations, linesearch_failed, ...")
      .def_property_readonly("stats", [](const TrajectoryResult& r) { return stats_dict(r.stats); },
                             "dict: status, reason, num_iterations, costs, solve_time_ms and 'iterations',\n"
                             "a dict of arrays with one entry per iteration (cost, gradient_norm, ...)")
      .def("write", [](const TrajectoryResult& r, const std::string& out_dir, const Model& model, double time_step) {
             io::write_trajopt_output(out_dir, model, time_step, r.solution, r.stats);
           },
           "out_dir"_a, "model"_a, "time_step"_a,
           "Writes q.csv, v.csv, tau.csv, contact_forces.csv and stats.json as cimpc-trajopt does.")
      .def("write", [](const TrajectoryResult& r, const std::string& out_dir, const Model& model, const Problem& problem) {
             io::write_trajopt_output(out_dir, model, problem.knot_times(), r.solution, r.stats);
           },
           "out_dir"_a, "model"_a, "problem"_a,
           "The same with the time column of the problem's knots (uneven knots included).");

  using WarmStart = idto::WarmStart;
  py::class_<WarmStart>(m, "WarmStart", "What one solve hands the next: iterate, trust-region radius, scale factors.")
      .def(py::init<>())
      .def_property(
          "q", [](const WarmStart& w) { return stack_rows(w.q, width_of(w.q)); },
          [](WarmStart& w, Trajectory q) { w.q = std::move(q); }, "the iterate, (N + 1, nq)")
      .def_readwrite("trust_region_radius", &WarmStart::trust_region_radius)
      .def_readwrite("scaling", &WarmStart::scaling, "diagonal scale factors, ((N + 1) nv,)")
      .def("shift", &WarmStart::shift, "MPC shift by one knot, the last knot repeated.");
  using State = idto::TrajectoryOptimizerState;
  py::class_<State>(m, "TrajectoryOptimizerState",
                    "The mutable half of a solve (warm start and workspace), made by make_state(); one per thread.")
      .def_property_readonly("warm_start", [](const State& s) { return s.warm_start(); }, "a copy of the WarmStart");

  // ---- the optimizer ----
  py::class_<TrajectoryOptimizer>(
      m, "TrajectoryOptimizer",
      "Inverse Dynamics Trajectory Optimization (docs/method/idto.md): positions are the only unknowns;\n"
      "Gauss-Newton with a dogleg trust region over a block-pentadiagonal Hessian, optionally with\n"
      "tau[U] = 0 on the unactuated DoFs and compliant contact against an environment.")
      .def(py::init([](const Model& model, const Problem& problem, const P& parameters,
                       const std::optional<Environment>& environment) {
             return environment && environment->num_shapes() > 0
                        ? TrajectoryOptimizer(model, *environment, problem, parameters)
                        : TrajectoryOptimizer(model, problem, parameters);
           }),
           "model"_a, "problem"_a, "parameters"_a = P(), "environment"_a = py::none(),
           "Copies its arguments and validates them. With an environment every robot contact sphere\n"
           "meets every shape, with parameters.contact.")
      .def_property_readonly("model", &TrajectoryOptimizer::model)
      .def_property_readonly("problem", &TrajectoryOptimizer::problem)
      .def_property_readonly("parameters", &TrajectoryOptimizer::parameters)
      .def_property_readonly("environment", &TrajectoryOptimizer::environment)
      .def_property_readonly("num_steps", &TrajectoryOptimizer::num_steps)
      .def_property_readonly("unactuated_dofs", &TrajectoryOptimizer::unactuated_dofs)
      .def("has_contact", &TrajectoryOptimizer::has_contact)
      .def("has_constraints", &TrajectoryOptimizer::has_constraints)
      .def("set_initial_state",
           [](TrajectoryOptimizer& o, ConstVector q_init, ConstVector v_init) { o.set_initial_state(q_init, v_init); },
           "q_init"_a, "v_init"_a, "MPC: replaces q_init (nq,) and v_init (nv,).")
      .def("set_nominal", &TrajectoryOptimizer::set_nominal, "q_nom"_a, "v_nom"_a,
           "Replaces the nominal trajectories, (N + 1, nq) and (N + 1, nv).")
      .def("set_environment", &TrajectoryOptimizer::set_environment, "environment"_a,
           "Replaces the environment's shapes (e.g. ground measured under the feet); the number of each "
           "kind stays the construction's.")
      .def("make_state", &TrajectoryOptimizer::make_state,
           "A state on a cold start: q_t = q_init at every knot, the initial trust region, unit scaling.")
      .def("set_initial_guess", &TrajectoryOptimizer::set_initial_guess, "state"_a, "q_guess"_a,
           "Warm start from a trajectory (N + 1, nq), e.g. a previous solution's q; knot 0 becomes q_init.")
      .def("set_warm_start", &TrajectoryOptimizer::set_warm_start, "state"_a, "warm_start"_a,
           "Replaces the whole warm start; its sizes, configurations, radius and scale factors are checked.")
      .def("shift_warm_start", &TrajectoryOptimizer::shift_warm_start, "state"_a, "MPC shift by one knot.")
      .def("reset_solver_state", &TrajectoryOptimizer::reset_solver_state, "state"_a,
           "Resets the trust-region radius and the scale factors (same iterate).")
      .def(
          "solve",
          [](const TrajectoryOptimizer& o, State* state, std::optional<Trajectory> initial_guess) {
            if (state) return solve_with(o, *state, initial_guess);
            State fresh = o.make_state();
            return solve_with(o, fresh, initial_guess);
          },
          "state"_a = py::none(), "initial_guess"_a = py::none(),
          "Runs at most parameters.max_iterations from the state's warm start (a fresh cold-start state\n"
          "when None; initial_guess (N + 1, nq) replaces its iterate first) and returns a\n"
          "TrajectorySolution; the state keeps the result for the next solve. Releases the GIL. Never\n"
          "returns NaN: on a failure the best iterate comes back with the reason in .stats.")
      .def("calc_cost", &TrajectoryOptimizer::calc_cost, "q"_a, "Cost L(q) of a trajectory (N + 1, nq), q[0] = q_init.")
      .def("calc_residuals",
           [](const TrajectoryOptimizer& o, const Trajectory& q) {
             Eigen::VectorXd r;
             o.calc_residuals(q, r);
             return r;
           },
           "q"_a, "Weighted residual r with L = r^T r / 2, (num_residuals,).")
      .def("calc_constraints",
           [](const TrajectoryOptimizer& o, const Trajectory& q) {
             Eigen::VectorXd h;
             o.calc_constraints(q, h);
             return h;
           },
           "q"_a, "Constraint values h = [tau_t[U]]_t, (N nu,).")
      .def("num_residuals", &TrajectoryOptimizer::num_residuals);

  // ---- problem files (cimpc-trajopt) ----
  py::class_<io::TrajoptConfig>(m, "TrajoptConfig", "A problem file loaded by load_trajopt (docs/trajopt.md).")
      .def_readonly("source", &io::TrajoptConfig::source)
      .def_readonly("urdf_path", &io::TrajoptConfig::urdf_path)
      .def_readonly("floating_base", &io::TrajoptConfig::floating_base)
      .def_readonly("model", &io::TrajoptConfig::model)
      .def_readwrite("environment", &io::TrajoptConfig::environment)
      .def_readwrite("problem", &io::TrajoptConfig::problem)
      .def_readwrite("solver", &io::TrajoptConfig::solver)
      .def_property(
          "initial_guess",
          [](const io::TrajoptConfig& c) {
            switch (c.initial_guess) {
              case io::InitialGuess::kInitial: return "initial";
              case io::InitialGuess::kNominal: return "nominal";
              case io::InitialGuess::kGoal: return "goal";
            }
            return "initial";
          },
          [](io::TrajoptConfig& c, const std::string& name) {
            if (name == "initial") c.initial_guess = io::InitialGuess::kInitial;
            else if (name == "nominal") c.initial_guess = io::InitialGuess::kNominal;
            else if (name == "goal") c.initial_guess = io::InitialGuess::kGoal;
            else throw ConfigError("initial_guess must be initial, nominal or goal, got '" + excerpt(name) + "'");
          },
          "where solve_trajopt starts: 'initial', 'nominal' or 'goal'");
  m.def("load_trajopt", &io::load_trajopt_file, "path"_a,
        "A problem file (URDF, environment, problem, solver settings; docs/trajopt.md). YamlError names\n"
        "the file, line and key.");
  m.def("solve_trajopt",
        [](const io::TrajoptConfig& config) {
          TrajectoryResult result;
          py::gil_scoped_release release;
          io::solve_trajopt(config, result.solution, result.stats);
          return result;
        },
        "config"_a, "Solves a loaded problem file as cimpc-trajopt does (releases the GIL).");
}

}  // namespace cimpc::python
