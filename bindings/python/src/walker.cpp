// The walker in closed loop and the experiment runner (docs/python.md#walker-and-experiments).
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "common.hpp"

#include "cimpc/control/closed_loop.hpp"
#include "cimpc/control/walk_output.hpp"
#include "cimpc/control/walker_yaml.hpp"
#include "experiments.hpp"

namespace cimpc::python {

using namespace pybind11::literals;

namespace {

/// One closed-loop run with what its outputs need.
struct WalkRun {
  std::string scenario, controller;
  Model model;
  control::RunResult run;
};

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

WalkRun walk(const std::string& scenario_name, const std::string& controller_name, const std::string& robot,
             const std::string& urdf, const std::vector<std::string>& configs, std::optional<double> duration,
             unsigned seed, std::optional<double> push_time, std::optional<std::string> simulator) {
  // the checks and messages of achilles_walk's flags
  if (duration && !(*duration > 0 && *duration <= control::Scenario::kMaxDuration))
    throw ConfigError("duration must be in (0, 3600] s, got " + number(*duration));
  if (push_time && !(*push_time >= 0 && std::isfinite(*push_time)))
    throw ConfigError("push_time must be a finite time >= 0 s, got " + number(*push_time));
  if (configs.empty()) throw ConfigError("configs: give at least one walker settings file");
  const control::Biped biped = control::load_biped(robot, urdf);
  control::Scenario scenario = control::make_scenario(scenario_name, seed);
  if (duration) scenario.duration = *duration;
  if (push_time) scenario.set_push_start(*push_time);
  const control::ControllerKind controller = control::parse_controller(controller_name);
  control::WalkerParameters params = control::load_walker_parameters(configs);
  if (simulator) {
    params.simulator.engine = sim::parse_simulator_engine(*simulator);
    params.simulator.validate();
  }
  WalkRun out{scenario_name, controller_name, biped.model, {}};
  py::gil_scoped_release release;
  out.run = control::run_closed_loop(biped, scenario, controller, params);
  return out;
}

py::array_t<double> log_table(const WalkRun& w) {
  const auto columns = static_cast<py::ssize_t>(control::walk_log_columns(w.model, w.run).size());
  py::array_t<double> table({static_cast<py::ssize_t>(w.run.log.size()), columns});
  auto t = table.mutable_unchecked<2>();
  std::vector<double> values;
  for (std::size_t r = 0; r < w.run.log.size(); ++r) {
    values.clear();
    control::append_walk_log_values(w.run.log[r], values);
    if (static_cast<py::ssize_t>(values.size()) != columns)
      throw LogicError("walk log: row " + std::to_string(r) + " has " + std::to_string(values.size()) +
                       " values for " + std::to_string(columns) + " columns");
    for (py::ssize_t c = 0; c < columns; ++c) t(static_cast<py::ssize_t>(r), c) = values[static_cast<std::size_t>(c)];
  }
  return table;
}

py::dict log_arrays(const WalkRun& w) {
  const auto& log = w.run.log;
  const auto T = static_cast<py::ssize_t>(log.size());
  const auto ns = static_cast<py::ssize_t>(w.run.sphere_names.size());
  const auto nq = static_cast<py::ssize_t>(w.model.nq), nv = static_cast<py::ssize_t>(w.model.nv);
  py::array_t<double> t(T), heading(T), controller_ms(T), q({T, nq}), v({T, nv}), tau({T, nv}), command({T, py::ssize_t(4)}),
      force({T, ns, py::ssize_t(3)}), normal({T, ns});
  auto wt = t.mutable_unchecked<1>(), wh = heading.mutable_unchecked<1>(), wc = controller_ms.mutable_unchecked<1>();
  auto wq = q.mutable_unchecked<2>(), wv = v.mutable_unchecked<2>(), wtau = tau.mutable_unchecked<2>(),
       wcmd = command.mutable_unchecked<2>(), wn = normal.mutable_unchecked<2>();
  auto wf = force.mutable_unchecked<3>();
  for (py::ssize_t r = 0; r < T; ++r) {
    const control::LogRow& row = log[static_cast<std::size_t>(r)];
    wt(r) = row.t;
    wh(r) = row.heading;
    wc(r) = row.controller_ms;
    for (py::ssize_t i = 0; i < nq; ++i) wq(r, i) = row.q[i];
    for (py::ssize_t i = 0; i < nv; ++i) {
      wv(r, i) = row.v[i];
      wtau(r, i) = row.tau[i];
    }
    wcmd(r, 0) = row.command.vx;
    wcmd(r, 1) = row.command.vy;
    wcmd(r, 2) = row.command.wz;
    wcmd(r, 3) = row.command.z0;
    for (py::ssize_t s = 0; s < ns; ++s) {
      const auto k = static_cast<std::size_t>(s);
      for (py::ssize_t a = 0; a < 3; ++a) wf(r, s, a) = k < row.contact_force_W.size() ? row.contact_force_W[k][a] : 0.0;
      wn(r, s) = k < row.contact_normal_force.size() ? row.contact_normal_force[k] : 0.0;
    }
  }
  py::dict d;
  d["t"] = t;
  d["q"] = q;
  d["v"] = v;
  d["tau"] = tau;
  d["command"] = command;
  d["heading"] = heading;
  d["contact_force"] = force;
  d["normal_force"] = normal;
  d["controller_ms"] = controller_ms;
  return d;
}

py::dict replan_arrays(const WalkRun& w) {
  const auto n = static_cast<py::ssize_t>(w.run.replans.size());
  py::array_t<double> t(n), ms(n);
  py::array_t<int> iterations(n);
  auto wt = t.mutable_unchecked<1>(), wm = ms.mutable_unchecked<1>();
  auto wi = iterations.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const control::ReplanRecord& r = w.run.replans[static_cast<std::size_t>(i)];
    wt(i) = r.t;
    wm(i) = r.ms;
    wi(i) = r.iterations;
  }
  py::dict d;
  d["t"] = t;
  d["ms"] = ms;
  d["iterations"] = iterations;
  return d;
}

py::object read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + path.string());
  return to_python(nlohmann::json::parse(in));
}

}  // namespace

void bind_walker(py::module_& m) {
  py::class_<WalkRun>(m, "WalkResult", "One closed-loop run: its summary, log and replans.")
      .def_readonly("scenario", &WalkRun::scenario)
      .def_readonly("controller", &WalkRun::controller)
      .def_property_readonly("summary",
                             [](const WalkRun& w) {
                               return to_python(control::walk_summary_json(w.scenario, w.controller, w.run.summary));
                             },
                             "summary.json as a dict: fell, fall_cause, failure, distance_m,\n"
                             "mean_abs_vx_error_hold, heel_first_fraction, solve_ms_p99, ... (docs/walker.md)")
      .def_property_readonly("log", &log_arrays,
                             "dict of arrays over the logged steps: t (T,), q (T, nq), v (T, nv), tau (T, nv) applied,\n"
                             "command (T, 4) = [vx, vy, wz, z0], heading (T,), contact_force (T, nspheres, 3) [N, world],\n"
                             "normal_force (T, nspheres) [N], controller_ms (T,)")
      .def_property_readonly("log_columns", [](const WalkRun& w) { return control::walk_log_columns(w.model, w.run); },
                             "the column names of log.csv (and of log_table)")
      .def_property_readonly("log_table", &log_table, "the log as one (T, len(log_columns)) array, log.csv's values")
      .def_property_readonly("replans", &replan_arrays, "dict of arrays per replan: t [s], ms, iterations")
      .def_property_readonly("sphere_names", [](const WalkRun& w) { return w.run.sphere_names; })
      .def("write",
           [](const WalkRun& w, const std::string& out_dir) {
             std::filesystem::create_directories(out_dir);
             control::write_walk_log_csv(out_dir + "/log.csv", w.model, w.run);
             control::write_walk_summary_json(out_dir + "/summary.json", w.scenario, w.controller, w.run.summary);
           },
           "out_dir"_a, "Writes log.csv and summary.json into out_dir (created if missing), as achilles_walk does.");

  m.def("_walk", &walk, "scenario"_a, "controller"_a, "robot"_a, "urdf"_a, "configs"_a, "duration"_a, "seed"_a,
        "push_time"_a, "simulator"_a, "The closed loop (cimpc.walk fills in the defaults).");

  m.def(
      "_run_experiments",
      [](std::vector<std::string> experiments, const std::string& out, std::vector<std::string> controllers,
         std::optional<int> trials, bool quick, std::vector<std::string> configs, const std::string& robot,
         const std::string& urdf, int jobs, const std::string& seed_set, const std::string& noise_reach,
         std::optional<std::string> simulator, bool resume, bool quiet) {
        if (jobs < 1) throw ConfigError("jobs must be >= 1, got " + std::to_string(jobs));
        cimpc_experiments::RunConfig c;
        c.experiments = std::move(experiments);
        c.controllers = std::move(controllers);
        c.trials = trials;
        c.quick = quick;
        c.configs = std::move(configs);
        c.robot = robot;
        c.urdf = urdf;
        c.jobs = jobs;
        c.out = out;
        c.seed_set = seed_set;
        c.noise_reach = noise_reach;
        c.simulator = std::move(simulator);
        c.resume = resume;
        c.quiet = quiet;
        {
          py::gil_scoped_release release;
          cimpc_experiments::run_experiments(c);
        }
        // the summaries of the experiments this call ran (not of others in the same folder)
        py::dict results;
        for (const cimpc_experiments::Protocol& p : cimpc_experiments::make_protocols(cimpc_experiments::ProtocolSettings{})) {
          bool selected = false;
          for (const std::string& name : c.experiments) selected = selected || name == "all" || name == p.name;
          if (selected) results[py::str(p.name)] = read_json_file(std::filesystem::path(out) / p.name / "summary.json");
        }
        return results;
      },
      "experiments"_a, "out"_a, "controllers"_a, "trials"_a, "quick"_a, "configs"_a, "robot"_a, "urdf"_a, "jobs"_a,
      "seed_set"_a, "noise_reach"_a, "simulator"_a, "resume"_a, "quiet"_a,
      "The experiment runner (cimpc.run_experiment fills in the defaults).");
}

}  // namespace cimpc::python
