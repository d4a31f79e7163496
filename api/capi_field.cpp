// The C API's flowfields (icetraj.h): thin wrappers over api::Field and api::FieldBuilder.
#include "capi_args.hpp"
#include "capi_errors.hpp"

using icetraj::capi::array;
using icetraj::capi::guarded;
using icetraj::capi::outHandle;
using icetraj::capi::text;
using icetraj::capi::use;

namespace {

/// The cells (or faces) of a builder call as spans: types[n], offsets[n + 1], and the
/// connectivity that offsets[n] says (the C++ layer checks offsets before it reads any of it).
struct CellArrays {
  std::span<const std::int32_t> types;
  std::span<const std::int64_t> offsets, connectivity;
};
CellArrays cellArrays(int64_t n, const int32_t* types, const int64_t* offsets, const int64_t* connectivity) {
  CellArrays a;
  a.types = array(types, n, 1, "types");
  if (!offsets) throw icetraj::InputError("offsets is NULL");
  a.offsets = array(offsets, n + 1, 1, "offsets");
  if (offsets[n] < 0) throw icetraj::InputError("offsets[" + std::to_string(n) + "] = " + std::to_string(offsets[n]) +
                                                ": must be >= 0");
  a.connectivity = array(connectivity, offsets[n], 1, "connectivity", "offsets[n]");
  return a;
}

}  // namespace

extern "C" {

icetraj_status icetraj_field_uniform(const double u[3], icetraj_field** out) {
  return guarded(__func__, [&] {
    outHandle(out);
    *out = new icetraj_field{icetraj::api::Field::uniform(icetraj::capi::vec3(u, "u"))};
  });
}

icetraj_status icetraj_field_read(const char* path, const char* velocity, double length_scale, double velocity_scale,
                                  icetraj_field** out) {
  return guarded(__func__, [&] {
    outHandle(out);
    icetraj::api::ReadOptions o;
    if (velocity) o.velocity = velocity;
    o.length_scale = length_scale;
    o.velocity_scale = velocity_scale;
    *out = new icetraj_field{icetraj::api::Field::read(text(path, "path"), o)};
  });
}

icetraj_status icetraj_field_builder_new(int dimension, icetraj_field_builder** out) {
  return guarded(__func__, [&] {
    outHandle(out);
    *out = new icetraj_field_builder{icetraj::api::FieldBuilder(dimension)};
  });
}

icetraj_status icetraj_field_builder_nodes(icetraj_field_builder* b, int64_t n, const double* xyz) {
  return guarded(__func__, [&] { use(b, "b").b.nodes(array(xyz, n, 3, "xyz")); });
}

icetraj_status icetraj_field_builder_cells(icetraj_field_builder* b, int64_t n, const int32_t* types,
                                           const int64_t* offsets, const int64_t* connectivity) {
  return guarded(__func__, [&] {
    auto& builder = use(b, "b").b;
    const CellArrays a = cellArrays(n, types, offsets, connectivity);
    builder.cells(a.types, a.offsets, a.connectivity);
  });
}

icetraj_status icetraj_field_builder_boundary(icetraj_field_builder* b, const char* name, int is_wall, int64_t n,
                                              const int32_t* types, const int64_t* offsets,
                                              const int64_t* connectivity) {
  return guarded(__func__, [&] {
    auto& builder = use(b, "b").b;
    const std::string boundary = text(name, "name");
    const CellArrays a = cellArrays(n, types, offsets, connectivity);
    builder.boundary(boundary, is_wall != 0, a.types, a.offsets, a.connectivity);
  });
}

icetraj_status icetraj_field_builder_velocity(icetraj_field_builder* b, int64_t n, const double* u) {
  return guarded(__func__, [&] { use(b, "b").b.velocity(array(u, n, 3, "u")); });
}

icetraj_status icetraj_field_builder_density(icetraj_field_builder* b, int64_t n, const double* rho) {
  return guarded(__func__, [&] { use(b, "b").b.density(array(rho, n, 1, "rho")); });
}

icetraj_status icetraj_field_builder_outside(icetraj_field_builder* b, int policy, const double freestream[3]) {
  return guarded(__func__, [&] {
    auto& builder = use(b, "b").b;
    if (policy == ICETRAJ_OUTSIDE_STOP)
      builder.outside(icetraj::api::Outside::Stop, freestream ? icetraj::capi::vec3(freestream, "freestream")
                                                              : icetraj::kernel::Vec3{0, 0, 0});
    else if (policy == ICETRAJ_OUTSIDE_FREESTREAM)
      builder.outside(icetraj::api::Outside::Freestream, icetraj::capi::vec3(freestream, "freestream"));
    else
      throw icetraj::InputError("policy = " + std::to_string(policy) +
                                ": not ICETRAJ_OUTSIDE_STOP (0) or ICETRAJ_OUTSIDE_FREESTREAM (1)");
  });
}

icetraj_status icetraj_field_build(icetraj_field_builder* b, icetraj_field** out) {
  return guarded(__func__, [&] {
    outHandle(out);
    *out = new icetraj_field{use(b, "b").b.build()};
  });
}

void icetraj_field_builder_free(icetraj_field_builder* b) { delete b; }

icetraj_status icetraj_field_set_velocity(icetraj_field* f, int64_t n, const double* u) {
  return guarded(__func__, [&] { use(f, "f").f.setVelocity(array(u, n, 3, "u")); });
}

icetraj_status icetraj_field_set_density(icetraj_field* f, int64_t n, const double* rho) {
  return guarded(__func__, [&] { use(f, "f").f.setDensity(array(rho, n, 1, "rho")); });
}

icetraj_status icetraj_field_size(const icetraj_field* f, int64_t* nodes, int64_t* cells, int* boundaries) {
  return guarded(__func__, [&] {
    const icetraj::api::Field& field = use(f, "f").f;
    if (nodes) *nodes = field.nodeCount();
    if (cells) *cells = field.cellCount();
    if (boundaries) *boundaries = int(field.boundaryNames().size());
  });
}

icetraj_status icetraj_field_boundary_name(const icetraj_field* f, int boundary, const char** name) {
  return guarded(__func__, [&] {
    const auto& names = use(f, "f").f.boundaryNames();
    if (!name) throw icetraj::InputError("name is NULL");
    if (boundary < 0 || std::size_t(boundary) >= names.size())
      throw icetraj::InputError("boundary " + std::to_string(boundary) + " out of range (the field has " +
                                std::to_string(names.size()) + " boundaries)");
    *name = names[std::size_t(boundary)].c_str();
  });
}

icetraj_status icetraj_field_sample(const icetraj_field* f, int64_t n, const double* xyz, double* uvw, int64_t* cell) {
  return guarded(__func__, [&] {
    const icetraj::api::Field& field = use(f, "f").f;
    const auto in = array(xyz, n, 3, "xyz");
    const auto out = array(uvw, n, 3, "uvw");
    field.sample(in, out, cell ? std::span<std::int64_t>(cell, std::size_t(n)) : std::span<std::int64_t>());
  });
}

void icetraj_field_free(icetraj_field* f) { delete f; }

}  // extern "C"
