// The C++ side of the Python module's tests (tests/python): reads a request as JSON on stdin,
// evaluates it with the C++ API and prints the results as JSON (doubles round-trip exactly),
// so that pytest compares the bindings with the library on the same inputs.
//
//   {"kind": "dynamics", "urdf": PATH, "floating_base": B, "q": [...], "v": [...], "a": [...],
//    "tau": [...], "dv": [...], "frame": NAME}
//   {"kind": "trajopt", "problem": PATH}
#include <cstdio>
#include <iostream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "cimpc/algorithm/aba.hpp"
#include "cimpc/algorithm/aba_derivatives.hpp"
#include "cimpc/algorithm/center_of_mass.hpp"
#include "cimpc/algorithm/crba.hpp"
#include "cimpc/algorithm/jacobian.hpp"
#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/algorithm/rnea.hpp"
#include "cimpc/algorithm/rnea_derivatives.hpp"
#include "cimpc/io/trajopt_yaml.hpp"
#include "cimpc/io/urdf.hpp"
#include "cimpc/multibody/configuration.hpp"

using Json = nlohmann::json;

namespace {

Eigen::VectorXd vector_of(const Json& j) {
  const auto values = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

template <typename Derived>
Json json_of(const Eigen::MatrixBase<Derived>& x) {
  Json rows = Json::array();
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    Json row = Json::array();
    for (Eigen::Index c = 0; c < x.cols(); ++c) row.push_back(x(r, c));
    rows.push_back(row);
  }
  return x.cols() == 1 ? Json(std::vector<double>(x.derived().data(), x.derived().data() + x.size())) : rows;
}

Json dynamics(const Json& in) {
  using namespace cimpc;
  const Model model = io::load_urdf(in.at("urdf").get<std::string>(),
                                    io::UrdfOptions{.floating_base = in.at("floating_base").get<bool>()});
  Data data(model);
  const Eigen::VectorXd q = vector_of(in.at("q")), v = vector_of(in.at("v")), a = vector_of(in.at("a")),
                        tau = vector_of(in.at("tau")), dv = vector_of(in.at("dv"));
  const int frame = model.frame_id(in.at("frame").get<std::string>());
  Json out;
  out["tau"] = json_of(rnea(model, data, q, v, a));
  std::vector<Vector6<double>> f_ext(static_cast<std::size_t>(model.nbodies), Vector6<double>::Zero());
  for (int b = 1; b < model.nbodies; ++b) f_ext[static_cast<std::size_t>(b)] << 0.1 * b, -0.2, 0.3, 1.0, 2.0 * b, -3.0;
  out["tau_fext"] = json_of(rnea(model, data, q, v, a, f_ext));
  out["g"] = json_of(generalized_gravity(model, data, q));
  out["nle"] = json_of(nonlinear_effects(model, data, q, v));
  out["M"] = json_of(crba(model, data, q));
  out["ddq"] = json_of(aba(model, data, q, v, tau));
  out["ddq_fext"] = json_of(aba(model, data, q, v, tau, f_ext));
  compute_rnea_derivatives(model, data, q, v, a);
  out["dtau_dq"] = json_of(data.dtau_dq);
  out["dtau_dv"] = json_of(data.dtau_dv);
  compute_aba_derivatives(model, data, q, v, tau);
  out["ddq_dq"] = json_of(data.ddq_dq);
  out["ddq_dv"] = json_of(data.ddq_dv);
  out["ddq_dtau"] = json_of(data.ddq_dtau);
  forward_kinematics(model, data, q, v, a);
  update_frame_placements(model, data);
  out["frame_R"] = json_of(data.X_WF[static_cast<std::size_t>(frame)].R);
  out["frame_p"] = json_of(data.X_WF[static_cast<std::size_t>(frame)].p);
  for (const auto& [name, reference] : {std::pair{"world", ReferenceFrame::kWorld}, std::pair{"local", ReferenceFrame::kLocal},
                                        std::pair{"local_world_aligned", ReferenceFrame::kLocalWorldAligned}}) {
    Matrix6X<double> J(6, model.nv);
    J.setZero();
    frame_jacobian(model, data, frame, reference, J);
    out["J_" + std::string(name)] = json_of(J);
    out["frame_velocity_" + std::string(name)] = json_of(frame_velocity(model, data, frame, reference));
  }
  out["frame_acceleration"] =
      json_of(frame_classical_acceleration(model, data, frame, ReferenceFrame::kLocalWorldAligned));
  out["com"] = json_of(center_of_mass(model, data, true));
  out["v_com"] = json_of(data.v_com);
  out["J_com"] = json_of(center_of_mass_jacobian(model, data));
  out["h_G"] = json_of(centroidal_momentum(model, data));
  out["kinetic_energy"] = kinetic_energy(model, data);
  out["potential_energy"] = potential_energy(model, data);
  out["integrate"] = json_of(integrate(model, q, dv));
  out["difference"] = json_of(difference(model, q, integrate(model, q, dv)));
  return out;
}

Json trajopt(const Json& in) {
  const cimpc::io::TrajoptConfig config = cimpc::io::load_trajopt_file(in.at("problem").get<std::string>());
  cimpc::idto::Solution solution;
  cimpc::idto::SolverStats stats;
  cimpc::io::solve_trajopt(config, solution, stats);
  Json out;
  Json q = Json::array();
  for (const auto& x : solution.q) q.push_back(json_of(x));
  out["q"] = q;
  out["cost"] = solution.cost;
  out["num_iterations"] = stats.num_iterations;
  Json costs = Json::array();
  for (const auto& it : stats.iterations) costs.push_back(it.cost);
  out["iteration_costs"] = costs;
  return out;
}

}  // namespace

int main() {
  try {
    const std::string text((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
    const Json in = Json::parse(text);
    const std::string kind = in.at("kind").get<std::string>();
    const Json out = kind == "dynamics" ? dynamics(in) : kind == "trajopt" ? trajopt(in) : Json();
    if (out.is_null()) throw std::runtime_error("unknown kind '" + kind + "'");
    std::cout << out.dump() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cimpc_python_reference: error: %s\n", e.what());
    return 1;
  }
}
