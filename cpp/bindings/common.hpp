// Helpers shared by the export files: the only place, with them, that knows about pybind11.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/types.hpp"

namespace py = pybind11;

namespace edacsph::bind {

// A C-contiguous float64 array, never converted: a write into a silent temporary would vanish.
using ArrayD = py::array_t<double, py::array::c_style>;

inline void require_shape(const ArrayD& a, int ndim, py::ssize_t cols, const char* what) {
  if (a.ndim() != ndim || (ndim == 2 && a.shape(1) != cols))
    throw InputError(std::string(what) + ": expected an array of shape " +
                     (ndim == 1 ? std::string("(N,)") : "(N, " + std::to_string(cols) + ")"));
}

template <int D>
Box<D> make_box(const std::vector<double>& lo, const std::vector<double>& hi, const std::vector<bool>& periodic) {
  if (lo.size() != D || hi.size() != D || periodic.size() != D)
    throw InputError("box: lo, hi and periodic must each have " + std::to_string(D) + " entries");
  Vec<D> l, h;
  std::array<bool, D> p{};
  for (int a = 0; a < D; ++a) {
    l[a] = lo[a];
    h[a] = hi[a];
    p[a] = periodic[a];
  }
  return Box<D>(l, h, p);
}

// A NumPy view of memory owned by a C++ object: `owner` is kept alive as the array's base.
template <class T>
py::array view_of(const T* data, std::vector<py::ssize_t> shape, py::handle owner, bool writeable) {
  py::array arr(py::dtype::of<T>(), std::move(shape), {}, data, owner);
  if (!writeable) arr.attr("flags").attr("writeable") = false;
  return arr;
}

void export_kernels(py::module_& m);
void export_particles(py::module_& m);
void export_neighbors(py::module_& m);
void export_solver(py::module_& m);
void export_wcsph(py::module_& m);

}  // namespace edacsph::bind
