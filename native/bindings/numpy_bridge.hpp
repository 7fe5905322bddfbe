// numpy <-> Eigen without copies: inputs are viewed in place when they are C-contiguous of the
// right dtype (pybind11 converts only otherwise); outputs hand their buffer to numpy.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "hyojo/error.hpp"
#include "hyojo/types.hpp"

namespace hyojo::bindings {

namespace py = pybind11;

template <typename T>
using CArray = py::array_t<T, py::array::c_style | py::array::forcecast>;

// A (rows x cols) row-major view of an array whose trailing dimensions multiply to `cols`.
template <typename T>
Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> view_rows(
    const CArray<T>& a, Eigen::Index cols, const std::string& what) {
  if (a.ndim() < 1) throw Error(what + ": expected an array");
  const Eigen::Index rows = a.ndim() == 1 ? 1 : a.shape(0);
  if (cols <= 0 || a.size() != rows * cols)
    throw Error(what + ": array of size " + std::to_string(a.size()) + " does not hold " +
                std::to_string(rows) + " rows of " + std::to_string(cols));
  return {a.data(), rows, cols};
}

// A flat view of all values.
template <typename T>
Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>> view_flat(const CArray<T>& a) {
  return {a.data(), static_cast<Eigen::Index>(a.size())};
}

// Moves an Eigen object to the heap and gives numpy a view that owns it.
template <typename Matrix>
py::array to_numpy(Matrix&& m, std::vector<py::ssize_t> shape) {
  using Plain = std::decay_t<Matrix>;
  using Scalar = typename Plain::Scalar;
  auto* owned = new Plain(std::forward<Matrix>(m));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<Plain*>(p); });
  return py::array_t<Scalar>(shape, owned->data(), free_when_done);
}

template <typename T>
py::array vector_to_numpy(std::vector<T> v) {
  const py::ssize_t n = static_cast<py::ssize_t>(v.size());
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({n}, owned->data(), free_when_done);
}

// An options struct as a Python class whose keyword constructor sets fields by name, so a new
// field is one def_readwrite; an unknown name is an error rather than a silent default.
template <typename T>
py::class_<T> options_class(py::module_& m, const char* name, const char* doc) {
  py::class_<T> c(m, name, doc);
  const std::string type_name = name;
  c.def(py::init([type_name](const py::kwargs& kwargs) {
    T value;
    py::object self = py::cast(&value, py::return_value_policy::reference);
    for (const auto& item : kwargs) {
      const std::string key = py::str(item.first);
      if (key.empty() || key[0] == '_' || !py::hasattr(self, key.c_str()))
        throw Error(type_name + ": no option '" + key + "'");
      py::setattr(self, key.c_str(), item.second);
    }
    return value;
  }));
  return c;
}

}  // namespace hyojo::bindings
