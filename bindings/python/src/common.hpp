#pragma once
// Shared by the translation units of the cimpc Python module (docs/python.md).

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace cimpc::python {

namespace py = pybind11;

/// A vector argument: a 1-D float64 array with unit stride is mapped (no copy); anything else
/// convertible (a list, another dtype, a strided view, an (n, 1) column) is copied once into a
/// temporary that `keep` holds. The caster below does what Eigen::Ref<const VectorXd>'s does,
/// without its two heap allocations per argument (about 125 ns each; docs/python.md#arrays).
struct VectorIn {
  Eigen::Map<const Eigen::VectorXd> map{nullptr, 0};
  py::object keep;
  /// What the C++ entry points take (ConstRefVectorX): a reference to the same memory.
  operator Eigen::Ref<const Eigen::VectorXd>() const { return map; }
};
/// Inputs: a float64 Fortran-ordered 2-D array is mapped; a C-ordered one is copied.
using ConstMatrix = Eigen::Ref<const Eigen::MatrixXd>;
/// Vector inputs of the functions that are not on a hot path (same mapping rule as VectorIn).
using ConstVector = Eigen::Ref<const Eigen::VectorXd>;

/// A read-only NumPy view of memory owned by `owner` (a Data, a Solution): the array keeps the
/// owner alive, and changes when the owner is written again (as Pinocchio's data.tau).
inline py::array readonly_view(const double* data, std::vector<py::ssize_t> shape,
                               std::vector<py::ssize_t> strides, py::handle owner) {
  py::array a(py::dtype::of<double>(), std::move(shape), std::move(strides), data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

inline py::array readonly_view(const Eigen::VectorXd& x, py::handle owner) {
  return readonly_view(x.data(), {x.size()}, {static_cast<py::ssize_t>(sizeof(double))}, owner);
}

/// Column-major Eigen storage as a (rows, cols) array with Fortran strides.
template <typename Derived>
py::array readonly_view(const Eigen::PlainObjectBase<Derived>& x, py::handle owner) {
  static_assert(!Derived::IsRowMajor);
  const auto s = static_cast<py::ssize_t>(sizeof(double));
  return readonly_view(x.data(), {x.rows(), x.cols()}, {s, s * x.rows()}, owner);
}

/// Rows of equal-size vectors as one new (rows, size) C-ordered array.
inline py::array_t<double> stack_rows(const std::vector<Eigen::VectorXd>& rows, py::ssize_t size) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), size});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (py::ssize_t c = 0; c < size; ++c) o(static_cast<py::ssize_t>(r), c) = rows[r][c];
  return out;
}

/// A JSON value (summary.json, an experiment's summary) as Python objects.
template <typename Json>  // nlohmann::json or ordered_json
py::object to_python(const Json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

void bind_dynamics(py::module_& m);
void bind_optimizer(py::module_& m);
void bind_walker(py::module_& m);

}  // namespace cimpc::python

namespace pybind11::detail {

template <>
struct type_caster<cimpc::python::VectorIn> {
  PYBIND11_TYPE_CASTER(cimpc::python::VectorIn, const_name("numpy.ndarray[numpy.float64[n]]"));

  bool load(handle src, bool convert) {
    using Map = Eigen::Map<const Eigen::VectorXd>;
    auto& api = npy_api::get();
    if (api.PyArray_Check_(src.ptr())) {
      const auto* a = array_proxy(src.ptr());
      const bool is_double = reinterpret_cast<const PyArrayDescr_Proxy*>(a->descr)->type_num == npy_api::NPY_DOUBLE_;
      if (a->nd == 1 && is_double && (a->strides[0] == sizeof(double) || a->dimensions[0] <= 1)) {
        new (&value.map) Map(reinterpret_cast<const double*>(a->data), a->dimensions[0]);
        value.keep = reinterpret_borrow<object>(src);
        return true;
      }
    }
    if (!convert) return false;
    auto copy = array_t<double, array::c_style | array::forcecast>::ensure(src);
    if (!copy) {
      PyErr_Clear();
      return false;
    }
    const bool vector = copy.ndim() == 1 || (copy.ndim() == 2 && (copy.shape(0) == 1 || copy.shape(1) == 1));
    if (!vector) return false;
    new (&value.map) Map(copy.data(), copy.size());
    value.keep = std::move(copy);
    return true;
  }

  static handle cast(const cimpc::python::VectorIn& x, return_value_policy, handle) { return x.keep.inc_ref(); }
};

}  // namespace pybind11::detail
