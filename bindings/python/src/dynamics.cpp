// Dynamics: Model, Data, Transform and the rigid-body algorithms (docs/python.md#dynamics).
// Names and argument order follow the C++ API (include/cimpc/algorithm/*.hpp).
#include <chrono>
#include <cstdint>
#include <random>

#include "common.hpp"

#include "cimpc/algorithm/aba.hpp"
#include "cimpc/algorithm/aba_derivatives.hpp"
#include "cimpc/algorithm/center_of_mass.hpp"
#include "cimpc/algorithm/crba.hpp"
#include "cimpc/algorithm/jacobian.hpp"
#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/algorithm/rnea.hpp"
#include "cimpc/algorithm/rnea_derivatives.hpp"
#include "cimpc/io/urdf.hpp"
#include "cimpc/multibody/configuration.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc::python {

using namespace pybind11::literals;

namespace {

// The Python object of a Data already held by Python (the owner of the views returned).
py::handle owner_of(const Data& data) { return py::cast(&data, py::return_value_policy::reference); }

const std::vector<Vector6<double>>& checked_forces(const Model& model, const std::vector<Vector6<double>>& f) {
  CIMPC_CHECK_AS(DimensionError, static_cast<int>(f.size()) == model.nbodies,
                 "f_ext: expected one spatial force per body (" << model.nbodies << " including the world), got "
                                                               << f.size());
  return f;
}

}  // namespace

void bind_dynamics(py::module_& m) {
  // The address an input array arrives at in C++: the tests check with it which arrays are mapped.
  m.def("_mapped_address", [](VectorIn x) { return reinterpret_cast<std::uintptr_t>(x.map.data()); }, "x"_a);
  m.def("_mapped_matrix_address", [](ConstMatrix x) { return reinterpret_cast<std::uintptr_t>(x.data()); }, "x"_a);

  // rnea timed in C++ inside this module (same binary, flags and state as the Python calls):
  // the reference of benchmarks/python_bench.py. Seconds per call.
  m.def("_time_rnea_in_cpp",
        [](const Model& model, Data& data, VectorIn q, VectorIn v, VectorIn a, int calls) {
          CIMPC_CHECK_AS(ConfigError, calls >= 1, "calls must be >= 1");
          double sink = 0;
          const auto start = std::chrono::steady_clock::now();
          for (int i = 0; i < calls; ++i) sink += rnea(model, data, q, v, a)[0];
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          return py::make_tuple(seconds / calls, sink);
        },
        "model"_a, "data"_a, "q"_a, "v"_a, "a"_a, "calls"_a);

  // ---- Transform ----
  py::class_<Transform>(m, "Transform",
                        "Rigid transform X_AB = (R, p): the pose of frame B in frame A; p_A = R p_B + p.")
      .def(py::init<>(), "The identity.")
      .def(py::init([](const Eigen::Matrix3d& R, const Eigen::Vector3d& p) { return Transform(R, p); }), "R"_a, "p"_a,
           "From a 3x3 rotation matrix R and a translation p [m].")
      .def_readwrite("R", &Transform::R, "3x3 rotation matrix R_AB")
      .def_readwrite("p", &Transform::p, "translation p_AoBo_A [m], shape (3,)")
      .def("inverse", &Transform::inverse, "X_BA.")
      .def("act_point", &Transform::act_point, "p_B"_a, "The point p_B of frame B expressed in A: R p_B + p.")
      .def("homogeneous",
           [](const Transform& X) {
             Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
             T.topLeftCorner<3, 3>() = X.R;
             T.topRightCorner<3, 1>() = X.p;
             return T;
           },
           "The 4x4 homogeneous matrix [R p; 0 1].")
      .def("__mul__", &Transform::operator*, "X_AC = X_AB * X_BC.")
      .def("__repr__", [](const Transform& X) {
        return "Transform(p=[" + std::to_string(X.p.x()) + ", " + std::to_string(X.p.y()) + ", " +
               std::to_string(X.p.z()) + "])";
      });

  // ---- Model ----
  py::class_<Model>(m, "Model",
                    "Kinematic tree of rigid bodies, immutable once built (C++ cimpc::Model).\n\n"
                    "Body 0 is the world. State layout (docs/dynamics.md#state-layout-public): a free joint has\n"
                    "q = [quaternion w, x, y, z, position] and v = [angular velocity, linear velocity], both in\n"
                    "the world frame; every other joint one coordinate. Build it with load_urdf().")
      .def_readonly("nq", &Model::nq, "size of a configuration q")
      .def_readonly("nv", &Model::nv, "size of a velocity v (and of a generalized force)")
      .def_readonly("nbodies", &Model::nbodies, "number of bodies, the world included")
      .def_readonly("name", &Model::name, "the URDF robot name")
      .def_readwrite("gravity", &Model::gravity, "gravity in the world frame [m/s^2], shape (3,)")
      .def_readonly("body_names", &Model::body_names, "body names, index 0 = 'world'")
      .def_readonly("joint_names", &Model::joint_names, "inbound joint of each body, index 0 = 'universe'")
      .def_readonly("parent", &Model::parent, "parent body of each body (-1 for the world)")
      .def_readonly("idx_q", &Model::idx_q, "first configuration index of each body's joint")
      .def_readonly("idx_v", &Model::idx_v, "first velocity index of each body's joint")
      .def_readonly("nq_joint", &Model::nq_joint, "configuration size of each body's joint")
      .def_readonly("nv_joint", &Model::nv_joint, "velocity size of each body's joint")
      .def_property_readonly("joint_types",
                             [](const Model& model) {
                               std::vector<std::string> out;
                               for (JointType t : model.joint_type) out.emplace_back(joint_type_name(t));
                               return out;
                             },
                             "'fixed' (the world), 'free', 'revolute' or 'prismatic' per body")
      .def_readonly("effort_limit", &Model::effort_limit, "per velocity coordinate [N m or N], shape (nv,)")
      .def_readonly("velocity_limit", &Model::velocity_limit, "per velocity coordinate, shape (nv,)")
      .def_readonly("damping", &Model::damping, "viscous joint damping per velocity coordinate, shape (nv,)")
      .def_readonly("lower_position_limit", &Model::lower_position_limit, "shape (nq,), -inf when none")
      .def_readonly("upper_position_limit", &Model::upper_position_limit, "shape (nq,), +inf when none")
      .def_property_readonly("frame_names",
                             [](const Model& model) {
                               std::vector<std::string> out;
                               for (const Frame& f : model.frames) out.push_back(f.name);
                               return out;
                             },
                             "every frame's name (every URDF link, merged or not), by frame index")
      .def_property_readonly("contact_sphere_names",
                             [](const Model& model) {
                               std::vector<std::string> out;
                               for (const ContactSphere& s : model.contact_spheres) out.push_back(s.name);
                               return out;
                             },
                             "the robot's contact spheres (URDF collision spheres), in the order of contact forces")
      .def("total_mass", &Model::total_mass, "Total mass of all bodies [kg].")
      .def("has_floating_base", &Model::has_floating_base, "True when body 1 hangs from the world by a free joint.")
      .def("body_id", &Model::body_id, "name"_a, "Index of a body; raises ConfigError when absent.")
      .def("joint_id", &Model::joint_id, "name"_a, "Index of the body a joint moves; raises ConfigError when absent.")
      .def("frame_id", &Model::frame_id, "name"_a, "Index of a frame; raises ConfigError when absent.")
      .def("__repr__", [](const Model& model) {
        return "Model('" + model.name + "', nq=" + std::to_string(model.nq) + ", nv=" + std::to_string(model.nv) +
               ", nbodies=" + std::to_string(model.nbodies) + ")";
      });

  m.def("load_urdf",
        [](const std::string& path, bool floating_base) {
          return io::load_urdf(path, io::UrdfOptions{.floating_base = floating_base});
        },
        "path"_a, "floating_base"_a = true,
        "Model from a URDF file (docs/urdf.md). floating_base puts a free joint between the world and\n"
        "the root link; otherwise the root is welded to the world. Raises ParseError or IoError naming\n"
        "the file, element and line.");
  m.def("load_urdf_string",
        [](const std::string& xml, bool floating_base, const std::string& source_name) {
          return io::load_urdf_string(xml, io::UrdfOptions{.floating_base = floating_base}, source_name);
        },
        "xml"_a, "floating_base"_a = true, "source_name"_a = "<string>",
        "Model from URDF text (see load_urdf); source_name is used in error messages.");

  // ---- Data ----
  py::class_<Data>(m, "Data",
                   "Results of the algorithms for one model (C++ cimpc::Data). The arrays the algorithms\n"
                   "return are read-only views of these fields: they change at the next call (copy() keeps one).")
      .def(py::init<const Model&>(), "model"_a)
      .def_property_readonly("tau", [](const Data& d) { return readonly_view(d.tau, owner_of(d)); }, "rnea result, (nv,)")
      .def_property_readonly("ddq", [](const Data& d) { return readonly_view(d.ddq, owner_of(d)); }, "aba result, (nv,)")
      .def_property_readonly("g", [](const Data& d) { return readonly_view(d.g, owner_of(d)); }, "generalized gravity, (nv,)")
      .def_property_readonly("nle", [](const Data& d) { return readonly_view(d.nle, owner_of(d)); },
                             "nonlinear effects C v + g, (nv,)")
      .def_property_readonly("M", [](const Data& d) { return readonly_view(d.M, owner_of(d)); }, "mass matrix, (nv, nv)")
      .def_property_readonly("Minv", [](const Data& d) { return readonly_view(d.Minv, owner_of(d)); },
                             "inverse mass matrix (compute_aba_derivatives), (nv, nv)")
      .def_property_readonly("dtau_dq", [](const Data& d) { return readonly_view(d.dtau_dq, owner_of(d)); }, "(nv, nv)")
      .def_property_readonly("dtau_dv", [](const Data& d) { return readonly_view(d.dtau_dv, owner_of(d)); }, "(nv, nv)")
      .def_property_readonly("ddq_dq", [](const Data& d) { return readonly_view(d.ddq_dq, owner_of(d)); }, "(nv, nv)")
      .def_property_readonly("ddq_dv", [](const Data& d) { return readonly_view(d.ddq_dv, owner_of(d)); }, "(nv, nv)")
      .def_property_readonly("ddq_dtau", [](const Data& d) { return readonly_view(d.ddq_dtau, owner_of(d)); }, "(nv, nv)")
      .def_property_readonly("com", [](const Data& d) { return Eigen::Vector3d(d.com); }, "centre of mass [m], (3,)")
      .def_property_readonly("v_com", [](const Data& d) { return Eigen::Vector3d(d.v_com); }, "its velocity [m/s], (3,)")
      .def_property_readonly("J_com", [](const Data& d) { return Eigen::MatrixXd(d.J_com); }, "COM Jacobian, (3, nv)")
      .def_property_readonly("h_G", [](const Data& d) { return Eigen::Matrix<double, 6, 1>(d.h_G); },
                             "centroidal momentum [angular about the COM; linear], (6,)")
      .def_readonly("X_WB", &Data::X_WB, "body placements in the world (list of Transform, a copy)")
      .def_readonly("X_WF", &Data::X_WF, "frame placements in the world (update_frame_placements; a copy)");

  // ---- configuration space ----
  m.def("neutral", [](const Model& model) { return neutral(model); }, "model"_a,
        "Neutral configuration (nq,): identity quaternion, zero positions and joint values.");
  m.def("integrate", [](const Model& model, VectorIn q, VectorIn dv) { return integrate(model, q, dv); },
        "model"_a, "q"_a, "dv"_a,
        "q (+) dv (nq,): the configuration reached by following the velocity dv (nv,) for unit time;\n"
        "the base rotates by exp(dw) on the left (a world-frame rotation).");
  m.def("difference", [](const Model& model, VectorIn q0, VectorIn q1) { return difference(model, q0, q1); },
        "model"_a, "q0"_a, "q1"_a, "q1 (-) q0 (nv,): the dv with integrate(q0, dv) = q1.");
  m.def("normalize",
        [](const Model& model, VectorIn q) {
          check_vector<double>(q.map, model.nq, "q");
          Eigen::VectorXd out = q.map;
          normalize(model, out);
          return out;
        },
        "model"_a, "q"_a, "A copy of q (nq,) with every quaternion normalized.");
  m.def("random_configuration",
        [](const Model& model, unsigned long long seed) {
          std::mt19937_64 rng(seed);
          return random_configuration(model, rng);
        },
        "model"_a, "seed"_a = 0,
        "Random configuration (nq,): joints uniform within finite limits (else [-pi, pi]), base position\n"
        "uniform in [-1, 1]^3, base orientation uniform; the same seed gives the same q.");

  // ---- kinematics ----
  m.def("forward_kinematics",
        [](const Model& model, Data& data, VectorIn q) { forward_kinematics(model, data, q); }, "model"_a, "data"_a,
        "q"_a, "Body placements data.X_WB from q (nq,).");
  m.def("forward_kinematics",
        [](const Model& model, Data& data, VectorIn q, VectorIn v) { forward_kinematics(model, data, q, v); },
        "model"_a, "data"_a, "q"_a, "v"_a, "Also the spatial velocities, from v (nv,).");
  m.def("forward_kinematics",
        [](const Model& model, Data& data, VectorIn q, VectorIn v, VectorIn a) {
          forward_kinematics(model, data, q, v, a);
        },
        "model"_a, "data"_a, "q"_a, "v"_a, "a"_a, "Also the spatial accelerations, from a (nv,).");
  m.def("update_frame_placements", [](const Model& model, Data& data) { update_frame_placements(model, data); },
        "model"_a, "data"_a, "Frame placements data.X_WF (after forward_kinematics).");
  m.def("frame_placement",
        [](const Model& model, const Data& data, int frame_id) { return frame_placement(model, data, frame_id); },
        "model"_a, "data"_a, "frame_id"_a, "World placement X_WF of a frame (after forward_kinematics).");

  py::enum_<ReferenceFrame>(m, "ReferenceFrame", "Frame in which a Jacobian or a frame velocity is expressed.")
      .value("WORLD", ReferenceFrame::kWorld, "about the world origin, world axes (spatial form)")
      .value("LOCAL", ReferenceFrame::kLocal, "about the frame origin, frame axes")
      .value("LOCAL_WORLD_ALIGNED", ReferenceFrame::kLocalWorldAligned, "about the frame origin, world axes");
  m.def("frame_jacobian",
        [](const Model& model, const Data& data, int frame_id, ReferenceFrame reference) {
          Matrix6X<double> J(6, model.nv);
          J.setZero();
          frame_jacobian(model, data, frame_id, reference, J);
          return J;
        },
        "model"_a, "data"_a, "frame_id"_a, "reference"_a = ReferenceFrame::kLocalWorldAligned,
        "6 x nv Jacobian of a frame, J v = [w; v] in the chosen reference (after forward_kinematics).");
  m.def("point_jacobian",
        [](const Model& model, const Data& data, int body, const Eigen::Vector3d& p_W) {
          Matrix3X<double> J(3, model.nv);
          J.setZero();
          point_jacobian(model, data, body, p_W, J);
          return J;
        },
        "model"_a, "data"_a, "body"_a, "p_W"_a,
        "3 x nv translational Jacobian of the point p_W (world) fixed on a body (after forward_kinematics).");
  m.def("frame_velocity", &frame_velocity<double>, "model"_a, "data"_a, "frame_id"_a,
        "reference"_a = ReferenceFrame::kLocalWorldAligned,
        "Spatial velocity [w; v] (6,) of a frame (after forward_kinematics(q, v)).");
  m.def("frame_classical_acceleration", &frame_classical_acceleration<double>, "model"_a, "data"_a, "frame_id"_a,
        "reference"_a = ReferenceFrame::kLocalWorldAligned,
        "Classical acceleration [dw/dt; d2p/dt2] (6,) of a frame (after forward_kinematics(q, v, a)).");

  // ---- dynamics: each returns a read-only view of the Data field it fills ----
  m.def("rnea",
        [](const Model& model, Data& data, VectorIn q, VectorIn v, VectorIn a) {
          return readonly_view(rnea(model, data, q, v, a), owner_of(data));
        },
        "model"_a, "data"_a, "q"_a, "v"_a, "a"_a,
        "Inverse dynamics tau = M(q) a + C(q, v) v + g(q) (nv,), by recursive Newton-Euler.\n"
        "q (nq,), v and a (nv,). Returns a view of data.tau. Rigid-body terms only (no damping, no contact).");
  m.def("rnea",
        [](const Model& model, Data& data, VectorIn q, VectorIn v, VectorIn a,
           const std::vector<Vector6<double>>& f_ext) {
          return readonly_view(rnea(model, data, q, v, a, checked_forces(model, f_ext)), owner_of(data));
        },
        "model"_a, "data"_a, "q"_a, "v"_a, "a"_a, "f_ext"_a,
        "With external forces: f_ext (nbodies, 6), one spatial force [n; f] per body in the world frame\n"
        "about the world origin (row 0, the world, is ignored); tau -= sum J_b^T f_b.");
  m.def("generalized_gravity",
        [](const Model& model, Data& data, VectorIn q) {
          return readonly_view(generalized_gravity(model, data, q), owner_of(data));
        },
        "model"_a, "data"_a, "q"_a, "Generalized gravity g(q) (nv,), a view of data.g.");
  m.def("nonlinear_effects",
        [](const Model& model, Data& data, VectorIn q, VectorIn v) {
          return readonly_view(nonlinear_effects(model, data, q, v), owner_of(data));
        },
        "model"_a, "data"_a, "q"_a, "v"_a, "C(q, v) v + g(q) (nv,), a view of data.nle.");
  m.def("crba",
        [](const Model& model, Data& data, VectorIn q) { return readonly_view(crba(model, data, q), owner_of(data)); },
        "model"_a, "data"_a, "q"_a,
        "Mass matrix M(q) (nv, nv), both triangles, by the composite rigid body algorithm; a view of data.M.");
  m.def("aba",
        [](const Model& model, Data& data, VectorIn q, VectorIn v, VectorIn tau) {
          return readonly_view(aba(model, data, q, v, tau), owner_of(data));
        },
        "model"_a, "data"_a, "q"_a, "v"_a, "tau"_a,
        "Forward dynamics a = M^-1 (tau - C v - g) (nv,) by the articulated body algorithm; a view of data.ddq.");
  m.def("aba",
        [](const Model& model, Data& data, VectorIn q, VectorIn v, VectorIn tau,
           const std::vector<Vector6<double>>& f_ext) {
          return readonly_view(aba(model, data, q, v, tau, checked_forces(model, f_ext)), owner_of(data));
        },
        "model"_a, "data"_a, "q"_a, "v"_a, "tau"_a, "f_ext"_a, "With external forces f_ext (nbodies, 6), as rnea.");
  m.def("compute_rnea_derivatives",
        [](const Model& model, Data& data, VectorIn q, VectorIn v, VectorIn a) {
          compute_rnea_derivatives(model, data, q, v, a);
          const py::handle owner = owner_of(data);
          return py::make_tuple(readonly_view(data.dtau_dq, owner), readonly_view(data.dtau_dv, owner),
                                readonly_view(data.M, owner));
        },
        "model"_a, "data"_a, "q"_a, "v"_a, "a"_a,
        "Analytic derivatives of rnea: (dtau_dq, dtau_dv, dtau_da = M), each (nv, nv); the q-derivative\n"
        "is in the tangent space of integrate(). Views of data.dtau_dq, data.dtau_dv, data.M.");
  m.def("compute_aba_derivatives",
        [](const Model& model, Data& data, VectorIn q, VectorIn v, VectorIn tau) {
          compute_aba_derivatives(model, data, q, v, tau);
          const py::handle owner = owner_of(data);
          return py::make_tuple(readonly_view(data.ddq_dq, owner), readonly_view(data.ddq_dv, owner),
                                readonly_view(data.ddq_dtau, owner));
        },
        "model"_a, "data"_a, "q"_a, "v"_a, "tau"_a,
        "Analytic derivatives of aba: (ddq_dq, ddq_dv, ddq_dtau = M^-1), each (nv, nv); also data.ddq.");

  // ---- centre of mass and energies ----
  m.def("center_of_mass",
        [](const Model& model, Data& data, bool with_velocity) {
          return Eigen::Vector3d(center_of_mass(model, data, with_velocity));
        },
        "model"_a, "data"_a, "with_velocity"_a = false,
        "Centre of mass (3,) [m] in the world (after forward_kinematics); with_velocity also fills\n"
        "data.v_com (after forward_kinematics(q, v)).");
  m.def("center_of_mass_jacobian",
        [](const Model& model, Data& data) { return Eigen::MatrixXd(center_of_mass_jacobian(model, data)); },
        "model"_a, "data"_a, "3 x nv Jacobian of the centre of mass, v_com = J v (after forward_kinematics).");
  m.def("centroidal_momentum",
        [](const Model& model, Data& data) { return Eigen::Matrix<double, 6, 1>(centroidal_momentum(model, data)); },
        "model"_a, "data"_a,
        "Centroidal momentum (6,) [angular about the COM; linear] (after forward_kinematics(q, v)).");
  m.def("kinetic_energy", &kinetic_energy<double>, "model"_a, "data"_a,
        "1/2 v^T M v [J] (after forward_kinematics(q, v)).");
  m.def("potential_energy", &potential_energy<double>, "model"_a, "data"_a,
        "-sum m_b g^T c_b [J] (after forward_kinematics(q)).");
}

}  // namespace cimpc::python
