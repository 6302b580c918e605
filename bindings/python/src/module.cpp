// The cimpc Python module: exceptions and the three parts (dynamics, optimizer, walker).
#include "common.hpp"

#include "cimpc/core/exceptions.hpp"
#include "cimpc/io/yaml.hpp"
#include "cimpc/sim/simulator_interface.hpp"
#include "cimpc/version.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_cimpc, m) {
  m.doc() = "cimpc: contact-implicit model predictive control for legged robots (C++ core).";
  m.attr("__version__") = std::to_string(CIMPC_VERSION_MAJOR) + "." + std::to_string(CIMPC_VERSION_MINOR) + "." +
                          std::to_string(CIMPC_VERSION_PATCH);

  // Python classes mirroring core/exceptions.hpp; each C++ exception arrives as the class of
  // its most derived type, with the same message.
  static py::exception<cimpc::Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<cimpc::DimensionError> dimension_error(m, "DimensionError", error.ptr());
  static py::exception<cimpc::ParseError> parse_error(m, "ParseError", error.ptr());
  static py::exception<cimpc::ConfigError> config_error(m, "ConfigError", error.ptr());
  static py::exception<cimpc::YamlError> yaml_error(m, "YamlError", config_error.ptr());
  static py::exception<cimpc::NumericalError> numerical_error(m, "NumericalError", error.ptr());
  static py::exception<cimpc::sim::SimulationError> simulation_error(m, "SimulationError",
                                                                     numerical_error.ptr());
  static py::exception<cimpc::IoError> io_error(m, "IoError", error.ptr());
  static py::exception<cimpc::LogicError> logic_error(m, "LogicError", error.ptr());
  error.doc() = "Base of every error cimpc raises on bad input or failed numerics.";
  dimension_error.doc() = "An array argument has the wrong size.";
  parse_error.doc() = "A file (URDF) is malformed; the message names the file, element and reason.";
  config_error.doc() = "A setting or argument is out of range or inconsistent with the model.";
  yaml_error.doc() = "A YAML file is malformed or a value is out of range; has .file and .line.";
  numerical_error.doc() = "An input or intermediate result is not finite, or a factorization failed.";
  simulation_error.doc() = "The simulation's state is no longer meaningful (NaN, deep penetration).";
  io_error.doc() = "A file or folder cannot be read or written; the message names the path.";
  logic_error.doc() = "A call out of order or a broken invariant: a bug, not bad data.";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cimpc::YamlError& e) {
      py::object instance = py::reinterpret_borrow<py::object>(yaml_error.ptr())(e.what());
      instance.attr("file") = e.file();
      instance.attr("line") = e.line();
      PyErr_SetObject(yaml_error.ptr(), instance.ptr());
    } catch (const cimpc::sim::SimulationError& e) {
      PyErr_SetString(simulation_error.ptr(), e.what());
    } catch (const cimpc::DimensionError& e) {
      PyErr_SetString(dimension_error.ptr(), e.what());
    } catch (const cimpc::ParseError& e) {
      PyErr_SetString(parse_error.ptr(), e.what());
    } catch (const cimpc::ConfigError& e) {
      PyErr_SetString(config_error.ptr(), e.what());
    } catch (const cimpc::NumericalError& e) {
      PyErr_SetString(numerical_error.ptr(), e.what());
    } catch (const cimpc::IoError& e) {
      PyErr_SetString(io_error.ptr(), e.what());
    } catch (const cimpc::LogicError& e) {
      PyErr_SetString(logic_error.ptr(), e.what());
    } catch (const cimpc::Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  cimpc::python::bind_dynamics(m);
  cimpc::python::bind_optimizer(m);
  cimpc::python::bind_walker(m);
}
