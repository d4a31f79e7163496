// icetraj._core's cases and campaigns: api::Case (a checked case and its key overrides), run (the
// GIL released while the campaign runs) and api::Result, whose columns are written straight into
// new numpy arrays.
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "api/engine.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "io/outputs/footprint_csv.hpp"
#include "io/outputs/trajectory_files.hpp"

namespace icetraj::python {

namespace {

py::array_t<double> column(const api::Result& r, const std::string& name) {
  std::span<double> out;
  py::array_t<double> a = newDoubles({py::ssize_t(r.sampleCount())}, out);
  r.column(name, out);
  return a;
}

py::list reasons(const api::Result& r) {
  py::list l;
  for (const io::SampleResult& s : r.campaign().samples) l.append(s.reason);
  return l;
}

/// footprint.csv's columns, or None without a stop plane.
py::object footprint(const api::Result& r) {
  if (!r.footprint()) return py::none();
  return csvTable(io::footprintCsv(*r.footprint()), "footprint.csv");
}

/// (sample, column names, values) per recorded trajectory: the trajectory CSVs' columns and numbers.
py::list trajectories(const api::Result& r) {
  py::list l;
  for (const io::Trajectory& t : r.campaign().trajectories)
    l.append(py::make_tuple(t.sample, csvTable(io::trajectoryCsv(t, r.resolvedCase().model), "trajectory")));
  return l;
}

py::list overrides(const api::Case& c) {
  py::list l;
  for (const io::CaseOverride& o : c.overrides()) l.append(py::make_tuple(o.key, o.value));
  return l;
}

api::Result run(const api::Case& c, const std::optional<std::string>& out, int threads, bool quiet) {
  api::RunOptions o;
  o.out_dir = out;
  o.threads = threads;
  o.quiet = quiet;
  const py::gil_scoped_release free_python;  // the campaign reads no Python object
  return api::run(c, o);
}

}  // namespace

void bindCases(py::module_& m) {
  py::class_<api::Case>(m, "Case")
      .def_static("load", &api::Case::load, py::arg("path"), py::call_guard<py::gil_scoped_release>())
      .def_static("from_yaml", &api::Case::fromYaml, py::arg("yaml"), py::arg("base_dir") = "",
                  py::call_guard<py::gil_scoped_release>())
      .def("set", &api::Case::set, py::arg("key"), py::arg("value"), py::call_guard<py::gil_scoped_release>())
      .def("json", &api::Case::json)
      .def_property_readonly("overrides", &overrides);

  py::class_<api::Result>(m, "Result")
      .def_property_readonly("columns", &api::Result::columnNames)
      .def_property_readonly("sample_count", &api::Result::sampleCount)
      .def("column", &column, py::arg("name"))
      .def("reasons", &reasons)
      .def("probability",
           [](const api::Result& r, const std::string& target) {
             const api::Probability p = r.probability(target);
             return py::make_tuple(p.p, p.low, p.high);
           },
           py::arg("target"))
      .def_property_readonly("summary_json", &api::Result::summaryJson)
      .def("footprint", &footprint)
      .def("trajectories", &trajectories);

  m.def("run", &run, py::arg("case"), py::arg("out") = std::nullopt, py::arg("threads") = 0, py::arg("quiet") = true);
}

}  // namespace icetraj::python
