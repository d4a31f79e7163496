#pragma once
// numpy arrays at the module's boundary: each argument's dtype, shape and layout are checked before
// the engine sees a pointer, so that a wrong array is an icetraj.InputError that names it (never a
// crash or a silent copy of a large array). Float arrays must be float64 and C-contiguous and are
// read in place; index arrays may be of any integer dtype (converted, range-checked, when it is not
// the engine's).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "kernel/error.hpp"

namespace icetraj::python {

namespace py = pybind11;

/// A shape to check: each extent, or kAny.
inline constexpr py::ssize_t kAny = -1;

/// The values of `a`, read in place: a C-contiguous float64 array of `shape` (kAny: any extent).
/// InputError naming `arg` otherwise ("points: expected shape (n, 3), got (4, 2)").
std::span<const double> doublesIn(const py::array& a, const std::string& arg, std::initializer_list<py::ssize_t> shape);

/// A 1-D array of integers as T values: in place when its dtype is T, else converted (each value
/// checked to fit T). `keep` holds a converted copy.
template <class T>
struct Indices {
  std::span<const T> values;
  std::vector<T> keep;
};
template <class T>
Indices<T> indicesIn(const py::array& a, const std::string& arg);

/// A new float64 array of `shape`, and a span over its values.
py::array_t<double> newDoubles(std::initializer_list<py::ssize_t> shape, std::span<double>& values);

/// Runs body(); an InputError whose message begins with the engine's name for an argument
/// (`from`, the C API's: "xyz[7] = nan ...") is rethrown under the Python argument's name (`to`).
template <class Body>
void asArgument(const char* from, const char* to, Body&& body) {
  try {
    body();
  } catch (const InputError& e) {
    const std::string m = e.what(), f = from;
    if (m.compare(0, f.size(), f) == 0 && m.size() > f.size() && (m[f.size()] == '[' || m[f.size()] == ':'))
      throw InputError(to + m.substr(f.size()));
    throw;
  }
}

/// The rows of a CSV text that icetraj writes (a header, then numbers): its column names and an
/// (rows, columns) float64 array holding exactly the numbers the text holds.
py::tuple csvTable(const std::string& text, const std::string& what);

}  // namespace icetraj::python
