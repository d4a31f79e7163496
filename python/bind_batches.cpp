// icetraj._core's batches: api::Batch, its parameters and states as numpy columns (read and written
// in place), stepped to the host's times with the GIL released. Models, aerodynamic models and
// statuses go by the names the case files and samples.csv use ("3dof", "flat_plate_empirical",
// "crossed").
#include <pybind11/stl.h>

#include <string>
#include <string_view>

#include "api/engine.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "kernel/error.hpp"

namespace icetraj::python {

namespace {

/// The enumerator of E (values 0 .. count-1) that kernel::toString names `name`.
template <class E>
E byName(std::string_view name, int count, const char* arg) {
  std::string names;
  for (int k = 0; k < count; ++k) {
    const auto e = static_cast<E>(k);
    if (kernel::toString(e) == name) return e;
    names += (k ? ", " : "") + std::string(kernel::toString(e));
  }
  throw InputError(std::string(arg) + " = \"" + std::string(name) + "\": expected one of " + names);
}

api::Batch newBatch(const std::string& model, const std::string& aero, std::int64_t n) {
  return api::Batch(byName<kernel::Model>(model, 3, "model"), byName<kernel::AeroModel>(aero, 6, "aero"), n);
}

api::PlateShape plateShape(const std::string& shape) {
  if (shape == "square_plate") return api::PlateShape::Square;
  if (shape == "rectangular_plate") return api::PlateShape::Rectangular;
  throw InputError("shape = \"" + shape + "\": expected square_plate or rectangular_plate");
}

py::array_t<double> getState(const api::Batch& b, const std::string& name) {
  std::span<double> out;
  py::array_t<double> a = newDoubles({py::ssize_t(b.size())}, out);
  b.getState(name, out);
  return a;
}

py::array_t<std::int32_t> statusCodes(const api::Batch& b) {
  py::array_t<std::int32_t> a(b.size());
  b.statuses(std::span<std::int32_t>(a.mutable_data(), std::size_t(b.size())));
  return a;
}

py::tuple laneEnd(const api::Batch& b, std::int64_t lane) {
  const api::LaneEnd e = b.end(lane);
  return py::make_tuple(e.t, e.position, e.velocity, e.boundary.empty() ? py::object(py::none()) : py::str(e.boundary));
}

void advance(api::Batch& b, const api::Field& f, double t_end) {
  const py::gil_scoped_release free_python;
  b.advance(f, t_end);
}

}  // namespace

void bindBatches(py::module_& m) {
  py::list statuses;
  for (int k = 0; k < 6; ++k) statuses.append(std::string(kernel::toString(static_cast<kernel::Status>(k))));
  m.attr("STATUS_NAMES") = py::tuple(statuses);  // by code: 0 active .. 5 failed

  py::class_<api::Batch>(m, "Batch")
      .def(py::init(&newBatch), py::arg("model"), py::arg("aero"), py::arg("n"))
      .def_property_readonly("size", &api::Batch::size)
      .def_property_readonly("model", [](const api::Batch& b) { return std::string(kernel::toString(b.model())); })
      .def_property_readonly("aero", [](const api::Batch& b) { return std::string(kernel::toString(b.aero())); })
      .def("set_integration", &api::Batch::setIntegration, py::arg("dt"), py::arg("t_max"), py::arg("gravity"),
           py::arg("air_density"))
      .def("set_stop_plane", &api::Batch::setStopPlane, py::arg("point"), py::arg("normal"))
      .def("set_param",
           [](api::Batch& b, const std::string& name, const py::array& v) {
             b.setParam(name, doublesIn(v, name, {b.size()}));
           },
           py::arg("name"), py::arg("values"))
      .def("set_plate",
           [](api::Batch& b, const std::string& shape, double length, double breadth, double thickness,
              double density) { b.setPlate(plateShape(shape), length, breadth, thickness, density); },
           py::arg("shape"), py::arg("length"), py::arg("breadth"), py::arg("thickness"), py::arg("density"))
      .def("set_state",
           [](api::Batch& b, const std::string& name, const py::array& v) {
             b.setState(name, doublesIn(v, name, {b.size()}));
           },
           py::arg("name"), py::arg("values"))
      .def("get_state", &getState, py::arg("name"))
      .def("start", &api::Batch::start)
      .def("advance", &advance, py::arg("field"), py::arg("t_end"))
      .def("status_codes", &statusCodes)
      .def("end", &laneEnd, py::arg("lane"));
}

}  // namespace icetraj::python
