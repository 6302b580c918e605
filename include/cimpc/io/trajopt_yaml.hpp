#pragma once

#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cimpc/contact/environment.hpp"
#include "cimpc/core/setting_range.hpp"
#include "cimpc/idto/problem_definition.hpp"
#include "cimpc/idto/solver_parameters.hpp"
#include "cimpc/idto/trajectory_optimizer.hpp"
#include "cimpc/io/environment_yaml.hpp"
#include "cimpc/io/urdf.hpp"
#include "cimpc/io/yaml.hpp"
#include "cimpc/multibody/configuration.hpp"
#include "cimpc/multibody/model.hpp"

/// A trajectory-optimization problem file (URDF, environment, problem, solver settings) ->
/// everything TrajectoryOptimizer needs (part of the cimpc::io target). The schema, with every
/// key, is in docs/trajopt.md; unknown keys are rejected by name everywhere.

namespace cimpc::io {

/// Where solve() starts from.
enum class InitialGuess {
  kInitial,  ///< q_t = q_init for every knot (the optimizer's default)
  kNominal,  ///< the nominal trajectory q_nom
  kGoal,     ///< q_t = the last nominal configuration (as the IDTO hopper example)
};

/// A loaded problem file.
struct TrajoptConfig {
  std::string source;      ///< the YAML file, as given
  std::string urdf_path;   ///< resolved against the YAML file's folder
  bool floating_base = false;
  Model model;
  Environment environment;  ///< empty: no contact
  idto::ProblemDefinition problem;
  idto::SolverParameters solver;
  InitialGuess initial_guess = InitialGuess::kInitial;
};

}  // namespace cimpc::io

namespace cimpc::io::internal::trajopt {

using io::YamlMap;
using io::YamlNode;

// A configuration of size nq; quaternions are normalized, so that four printed digits do.
inline Eigen::VectorXd read_configuration(const Model& model, const YamlNode& node) {
  Eigen::VectorXd q = node.as_vector(model.nq);
  try {
    normalize(model, q);
  } catch (const Error& e) {
    node.fail(std::string("has an invalid quaternion: ") + e.what());
  }
  return q;
}

// N + 1 vectors: a list of N + 1 lists, or one list repeated at every knot.
inline std::vector<Eigen::VectorXd> read_knots(const YamlNode& node, int N, int size,
                                               const Model* model_for_q) {
  const auto read_one = [&](const YamlNode& item) {
    return model_for_q ? read_configuration(*model_for_q, item) : item.as_vector(size);
  };
  if (!node.is_sequence()) node.fail("must be a list of numbers or a list of N + 1 lists");
  const bool nested = node.raw().size() > 0 && node.raw()[0].IsSequence();
  if (!nested) return std::vector<Eigen::VectorXd>(N + 1, read_one(node));
  const std::vector<YamlNode> items = node.as_list();
  if (static_cast<int>(items.size()) != N + 1) {
    node.fail("has " + std::to_string(items.size()) + " knots, expected N + 1 = " +
              std::to_string(N + 1) + " (or give one list for all knots)");
  }
  std::vector<Eigen::VectorXd> out;
  for (const YamlNode& item : items) out.push_back(read_one(item));
  return out;
}

inline Eigen::VectorXd read_weight(const YamlMap& map, const std::string& key, int nv) {
  const Eigen::VectorXd w = map.get_vector_or_scalar(key, nv);
  if ((w.array() < 0.0).any()) map.fail(key, "must be >= 0");
  return w;
}

inline std::string resolve_path(const std::string& yaml_file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(yaml_file).parent_path() / p).lexically_normal().string();
}

inline void read_solver(const YamlMap& m, idto::SolverParameters& s) {
  using idto::DerivativeMethod;
  using idto::ScalingMethod;
  using idto::SolverMethod;
  s.method = m.get_enum<SolverMethod>(
      "method", {{"trust_region", SolverMethod::kTrustRegion},
                 {"linesearch", SolverMethod::kLinesearch}}, s.method);
  s.derivatives = m.get_enum<DerivativeMethod>(
      "derivatives", {{"analytic", DerivativeMethod::kAnalytic},
                      {"central_differences", DerivativeMethod::kCentralDifferences}},
      s.derivatives);
  s.max_iterations = m.get<int>("max_iterations", s.max_iterations);
  s.max_linesearch_iterations = m.get<int>("max_linesearch_iterations", s.max_linesearch_iterations);
  s.armijo_c = m.get<double>("armijo_c", s.armijo_c);
  s.trust_region_initial = m.get<double>("trust_region_initial", s.trust_region_initial);
  s.trust_region_max = m.get<double>("trust_region_max", s.trust_region_max);
  s.scaling = m.get<bool>("scaling", s.scaling);
  s.scaling_method = m.get_enum<ScalingMethod>(
      "scaling_method", {{"sqrt", ScalingMethod::kSqrt},
                         {"adaptive_sqrt", ScalingMethod::kAdaptiveSqrt},
                         {"double_sqrt", ScalingMethod::kDoubleSqrt},
                         {"adaptive_double_sqrt", ScalingMethod::kAdaptiveDoubleSqrt}},
      s.scaling_method);
  s.equality_constraints = m.get<bool>("equality_constraints", s.equality_constraints);
  s.check_convergence = m.get<bool>("check_convergence", s.check_convergence);
  s.cost_reduction_abs_tol = m.get<double>("cost_reduction_abs_tol", s.cost_reduction_abs_tol);
  s.cost_reduction_rel_tol = m.get<double>("cost_reduction_rel_tol", s.cost_reduction_rel_tol);
  s.gradient_abs_tol = m.get<double>("gradient_abs_tol", s.gradient_abs_tol);
  s.gradient_rel_tol = m.get<double>("gradient_rel_tol", s.gradient_rel_tol);
  s.step_abs_tol = m.get<double>("step_abs_tol", s.step_abs_tol);
  s.step_rel_tol = m.get<double>("step_rel_tol", s.step_rel_tol);
  s.finite_difference_step = m.get<double>("finite_difference_step", s.finite_difference_step);
  s.num_threads = m.get<int>("num_threads", s.num_threads);
  if (auto contact = m.find("contact")) {
    const YamlMap c = contact->as_map({"stiffness", "dissipation_velocity", "smoothing",
                                       "friction_coefficient", "stiction_velocity"});
    s.contact.stiffness = c.get<double>("stiffness", s.contact.stiffness);
    s.contact.dissipation_velocity = c.get<double>("dissipation_velocity", s.contact.dissipation_velocity);
    s.contact.smoothing = c.get<double>("smoothing", s.contact.smoothing);
    s.contact.friction_coefficient = c.get<double>("friction_coefficient", s.contact.friction_coefficient);
    s.contact.stiction_velocity = c.get<double>("stiction_velocity", s.contact.stiction_velocity);
  }
  try {
    s.validate();
  } catch (const ConfigError& e) {
    m.node().throw_error(std::string("'solver': ") + e.what());
  }
}

inline void read_problem(const YamlMap& m, const Model& model, idto::ProblemDefinition& p) {
  // the optimizer keeps O(N nv^2) numbers (about 40 kB per knot at nv = 24): 1e5 knots is a few GB
  p.num_steps = m.get<int>("N");
  if (p.num_steps < 1 || p.num_steps > 100000)
    m.fail("N", "must be in [1, 100000], got " + std::to_string(p.num_steps) + " (memory grows with N)");
  // the knots' spacing: dt for every interval, or time_steps h_1..h_N (uneven knots)
  if (!m.has("dt") && !m.has("time_steps"))
    m.node().fail("needs 'dt' (every interval) or 'time_steps' (N intervals)");
  if (m.has("dt") && m.has("time_steps"))
    m.node().fail("has both 'dt' and 'time_steps': give one of them");
  const auto check_interval = [&](double h, const char* key, const std::string& what) {
    if (!(h > 0.0 && h <= 10.0)) {
      std::ostringstream msg;
      msg << what << "must be in (0, 10] s, got " << h;
      m.fail(key, msg.str());
    }
  };
  if (m.has("dt")) {
    p.time_step = m.get<double>("dt");
    check_interval(p.time_step, "dt", "");
  } else {
    const Eigen::VectorXd h = m.get_vector("time_steps", p.num_steps);
    p.time_steps.assign(h.data(), h.data() + h.size());
    for (int t = 0; t < p.num_steps; ++t) check_interval(h[t], "time_steps", "entry " + std::to_string(t) + " ");
  }
  if (m.has("running_weights")) {  // s_0..s_{N-1}: knot t's running cost weighted h_{t+1} s_t
    const Eigen::VectorXd s = m.get_vector("running_weights", p.num_steps);
    const SettingRange kWeight{0, 1e6};
    for (int t = 0; t < p.num_steps; ++t)
      if (!kWeight.contains(s[t])) m.fail("running_weights", "entry " + std::to_string(t) + " " + kWeight.violation(s[t]));
    p.running_weights.assign(s.data(), s.data() + s.size());
  }
  p.q_init = read_configuration(model, m.at("q_init"));
  p.v_init = m.has("v_init") ? m.get_vector("v_init", model.nv) : Eigen::VectorXd::Zero(model.nv);

  const YamlMap nominal = m.get_map("nominal", {"q_nom", "v_nom", "start", "goal"});
  const bool lists = nominal.has("q_nom") || nominal.has("v_nom");
  const bool interpolated = nominal.has("start") || nominal.has("goal");
  if (lists == interpolated) {
    nominal.node().fail("needs either 'q_nom' (and optionally 'v_nom') or 'goal' (and "
                        "optionally 'start'), not both");
  }
  if (lists) {
    p.q_nom = read_knots(nominal.at("q_nom"), p.num_steps, model.nq, &model);
    p.v_nom = nominal.has("v_nom")
                  ? read_knots(nominal.at("v_nom"), p.num_steps, model.nv, nullptr)
                  : std::vector<Eigen::VectorXd>(p.num_steps + 1, Eigen::VectorXd::Zero(model.nv));
  } else {
    const Eigen::VectorXd start =
        nominal.has("start") ? read_configuration(model, nominal.at("start")) : p.q_init;
    const Eigen::VectorXd goal = read_configuration(model, nominal.at("goal"));
    idto::set_linear_nominal(model, p, start, goal);
  }

  p.Qq = read_weight(m, "Qq", model.nv);
  p.Qv = read_weight(m, "Qv", model.nv);
  p.R = read_weight(m, "R", model.nv);
  p.Qf_q = read_weight(m, "Qf_q", model.nv);
  p.Qf_v = read_weight(m, "Qf_v", model.nv);
  if (auto dofs = m.find("unactuated_dofs")) {
    std::vector<int> indices;
    for (const YamlNode& item : dofs->as_list()) {
      const int i = item.as<int>();
      if (i < 0 || i >= model.nv) {
        item.fail("= " + std::to_string(i) + " is not a velocity index in [0, " +
                  std::to_string(model.nv) + ")");
      }
      for (int j : indices) {
        if (j == i) item.fail("repeats velocity index " + std::to_string(i));
      }
      indices.push_back(i);
    }
    p.unactuated_dofs = indices;
  }
  try {
    p.validate(model);
  } catch (const Error& e) {
    m.node().throw_error(std::string("'problem': ") + e.what());
  }
}

}  // namespace cimpc::io::internal::trajopt

namespace cimpc::io {

/// Overwrites the fields of `solver` given in the mapping `node` (every SolverParameters field
/// by name, contact parameters under 'contact'), then validates. Shared by every config file
/// that embeds solver settings. @throws cimpc::YamlError naming file, line and key
inline void read_solver_parameters(const YamlNode& node, idto::SolverParameters& solver) {
  ::cimpc::io::internal::trajopt::read_solver(
      node.as_map({"method", "derivatives", "max_iterations", "max_linesearch_iterations",
                   "armijo_c", "trust_region_initial", "trust_region_max", "scaling",
                   "scaling_method", "equality_constraints", "check_convergence",
                   "cost_reduction_abs_tol", "cost_reduction_rel_tol", "gradient_abs_tol",
                   "gradient_rel_tol", "step_abs_tol", "step_rel_tol", "finite_difference_step",
                   "num_threads", "contact"}),
      solver);
}

/// Reads a problem document; `source` is the file name (relative paths are resolved from its
/// folder). @throws cimpc::YamlError naming file, line and key; URDF errors are reported as
/// YamlError at the 'urdf' key with the URDF loader's message.
inline TrajoptConfig read_trajopt(const YamlNode& root) {
  using namespace cimpc::io::internal::trajopt;
  const YamlMap top = root.as_map({"urdf", "floating_base", "environment", "problem", "solver",
                                   "initial_guess"});
  TrajoptConfig config;
  config.source = root.file();
  config.urdf_path = resolve_path(root.file(), top.get<std::string>("urdf"));
  config.floating_base = top.get<bool>("floating_base");
  try {
    config.model = load_urdf(config.urdf_path, UrdfOptions{.floating_base = config.floating_base});
  } catch (const Error& e) {
    top.fail("urdf", std::string("cannot be loaded: ") + e.what());
  }
  if (auto env = top.find("environment")) {
    if (env->is_scalar()) {
      const std::string path = resolve_path(root.file(), env->as<std::string>());
      config.environment = load_environment_file(path);
    } else {
      config.environment = read_environment(*env);
    }
  }
  read_problem(top.get_map("problem", {"N", "dt", "time_steps", "running_weights", "q_init", "v_init", "nominal", "Qq", "Qv", "R",
                                       "Qf_q", "Qf_v", "unactuated_dofs"}),
               config.model, config.problem);
  if (auto solver = top.find("solver")) read_solver_parameters(*solver, config.solver);
  config.initial_guess = top.get_enum<InitialGuess>(
      "initial_guess", {{"initial", InitialGuess::kInitial},
                        {"nominal", InitialGuess::kNominal},
                        {"goal", InitialGuess::kGoal}},
      InitialGuess::kInitial);
  return config;
}

/// Loads a problem file (see read_trajopt).
inline TrajoptConfig load_trajopt_file(const std::string& path) {
  return read_trajopt(load_yaml_file(path));
}

/// Builds the optimizer of a config (with contact when the environment has shapes), sets the
/// initial guess, and solves. Returns the exit status; solution and stats are filled.
inline idto::ExitStatus solve_trajopt(const TrajoptConfig& config, idto::Solution& solution,
                                      idto::SolverStats& stats) {
  idto::TrajectoryOptimizer optimizer =
      config.environment.num_shapes() > 0
          ? idto::TrajectoryOptimizer(config.model, config.environment, config.problem, config.solver)
          : idto::TrajectoryOptimizer(config.model, config.problem, config.solver);
  const auto& p = config.problem;
  idto::TrajectoryOptimizerState state = optimizer.make_state();
  switch (config.initial_guess) {
    case InitialGuess::kInitial: break;
    case InitialGuess::kNominal: optimizer.set_initial_guess(state, p.q_nom); break;
    case InitialGuess::kGoal:
      optimizer.set_initial_guess(state,
                                  std::vector<Eigen::VectorXd>(p.num_steps + 1, p.q_nom.back()));
      break;
  }
  return optimizer.solve(state, solution, stats);
}

}  // namespace cimpc::io
