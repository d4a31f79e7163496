// icetraj._core's flowfields: api::Field (uniform, read from a file, built from the host's arrays
// with api::FieldBuilder), sampled on many points and given new node velocities in place. Arrays
// are read where numpy holds them (float64, C-contiguous); the GIL is released while the engine
// reads a file, builds a locator or samples.
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "api/engine.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "io/case/units.hpp"
#include "kernel/error.hpp"

namespace icetraj::python {

namespace {

/// metres (or m/s) per file unit: `scale` as given, or the unit's size ("in", "ft/s", "kt").
double unitScale(const std::optional<double>& scale, const std::optional<std::string>& unit, io::Dimension d,
                 const char* scale_arg, const char* unit_arg) {
  if (scale && unit) throw InputError(std::string(scale_arg) + " and " + unit_arg + ": give one of them");
  if (unit) {
    try {
      return io::toSI(1.0, *unit, d);
    } catch (const InputError& e) {
      throw InputError(std::string(unit_arg) + " = \"" + *unit + "\": " + e.what());
    }
  }
  return scale.value_or(1.0);
}

api::Field read(const std::string& path, const std::string& velocity, std::optional<double> length_scale,
                std::optional<double> velocity_scale, std::optional<std::string> length_unit,
                std::optional<std::string> velocity_unit) {
  api::ReadOptions o;
  o.velocity = velocity;
  o.length_scale = unitScale(length_scale, length_unit, io::dims::kLength, "length_scale", "length_unit");
  o.velocity_scale = unitScale(velocity_scale, velocity_unit, io::dims::kVelocity, "velocity_scale", "velocity_unit");
  const py::gil_scoped_release free_python;
  return api::Field::read(path, o);
}

/// The cells or boundary faces of a mesh from arrays: VTK type ids, offsets and node indices.
struct CellArrays {
  Indices<std::int32_t> types;
  Indices<std::int64_t> offsets, connectivity;
  CellArrays(const py::array& t, const py::array& o, const py::array& c, const std::string& what)
      : types(indicesIn<std::int32_t>(t, what + "types")),
        offsets(indicesIn<std::int64_t>(o, what + "offsets")),
        connectivity(indicesIn<std::int64_t>(c, what + "connectivity")) {}
};

/// One boundary given as (name, is_wall, types, offsets, connectivity).
void addBoundary(api::FieldBuilder& b, const py::handle& item, std::size_t k) {
  const std::string where = "boundaries[" + std::to_string(k) + "]";
  const auto t = py::reinterpret_borrow<py::tuple>(item);
  const std::string name = t[0].cast<std::string>();
  const CellArrays faces(t[2].cast<py::array>(), t[3].cast<py::array>(), t[4].cast<py::array>(), where + " (" + name + ") ");
  b.boundary(name, t[1].cast<bool>(), faces.types.values, faces.offsets.values, faces.connectivity.values);
}

api::Field fromArrays(int dimension, const py::array& points, const py::array& types, const py::array& offsets,
                      const py::array& connectivity, const py::array& velocity, const std::optional<py::array>& density,
                      const py::list& boundaries, bool freestream_outside, const std::optional<api::Vec3>& freestream) {
  api::FieldBuilder b(dimension);
  asArgument("xyz", "points", [&] { b.nodes(doublesIn(points, "points", {kAny, 3})); });
  const CellArrays cells(types, offsets, connectivity, "");
  b.cells(cells.types.values, cells.offsets.values, cells.connectivity.values);
  for (std::size_t k = 0; k < boundaries.size(); ++k) addBoundary(b, boundaries[k], k);
  asArgument("u", "velocity", [&] { b.velocity(doublesIn(velocity, "velocity", {kAny, 3})); });
  if (density) asArgument("rho", "density", [&] { b.density(doublesIn(*density, "density", {kAny})); });
  if (freestream_outside && !freestream) throw InputError("outside = \"freestream\" needs freestream (m/s)");
  b.outside(freestream_outside ? api::Outside::Freestream : api::Outside::Stop, freestream.value_or(api::Vec3{0, 0, 0}));
  const py::gil_scoped_release free_python;  // the locator's build
  return b.build();
}

py::tuple sample(const api::Field& f, const py::array& points) {
  const std::span<const double> xyz = doublesIn(points, "points", {kAny, 3});
  const py::ssize_t n = points.shape(0);
  std::span<double> uvw;
  py::array_t<double> velocity = newDoubles({n, 3}, uvw);
  py::array_t<std::int64_t> cell(n);
  const std::span<std::int64_t> cells(cell.mutable_data(), std::size_t(n));
  {
    const py::gil_scoped_release free_python;
    asArgument("xyz", "points", [&] { f.sample(xyz, uvw, cells); });
  }
  return py::make_tuple(velocity, cell);
}

void setVelocity(api::Field& f, const py::array& u) {
  if (f.meshFlow())
    f.setVelocity(doublesIn(u, "u", {kAny, 3}));
  else
    f.setVelocity(doublesIn(u, "u", {3}));
}

}  // namespace

void bindFields(py::module_& m) {
  py::class_<api::Field>(m, "Field")
      .def_static("uniform", &api::Field::uniform, py::arg("velocity"))
      .def_static("read", &read, py::arg("path"), py::arg("velocity") = "U", py::arg("length_scale") = std::nullopt,
                  py::arg("velocity_scale") = std::nullopt, py::arg("length_unit") = std::nullopt,
                  py::arg("velocity_unit") = std::nullopt)
      .def_static("from_arrays", &fromArrays, py::arg("dimension"), py::arg("points"), py::arg("types"),
                  py::arg("offsets"), py::arg("connectivity"), py::arg("velocity"), py::arg("density"),
                  py::arg("boundaries"), py::arg("freestream_outside"), py::arg("freestream"))
      .def("sample", &sample, py::arg("points"))
      .def("set_velocity", &setVelocity, py::arg("u"))
      .def("set_density", [](api::Field& f, const py::array& rho) { f.setDensity(doublesIn(rho, "rho", {kAny})); },
           py::arg("rho"))
      .def_property_readonly("node_count", &api::Field::nodeCount)
      .def_property_readonly("cell_count", &api::Field::cellCount)
      .def_property_readonly("dimension", &api::Field::dimension)
      .def_property_readonly("boundary_names", &api::Field::boundaryNames);
}

}  // namespace icetraj::python
