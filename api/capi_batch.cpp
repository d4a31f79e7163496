// The C API's batches of fragments (icetraj.h): thin wrappers over api::Batch.
#include "capi_args.hpp"
#include "capi_errors.hpp"

using icetraj::capi::array;
using icetraj::capi::guarded;
using icetraj::capi::outHandle;
using icetraj::capi::text;
using icetraj::capi::use;
using icetraj::kernel::AeroModel;
using icetraj::kernel::Model;

namespace {

Model modelOf(icetraj_model m) {
  switch (m) {
    case ICETRAJ_MODEL_3DOF: return Model::Dof3;
    case ICETRAJ_MODEL_4DOF: return Model::Dof4;
    case ICETRAJ_MODEL_6DOF: return Model::Dof6;
  }
  throw icetraj::InputError("model = " + std::to_string(int(m)) +
                            ": not ICETRAJ_MODEL_3DOF (3), ICETRAJ_MODEL_4DOF (4) or ICETRAJ_MODEL_6DOF (6)");
}

AeroModel aeroOf(icetraj_aero a) {
  switch (a) {
    case ICETRAJ_AERO_FLAT_PLATE_EMPIRICAL: return AeroModel::FlatPlateEmpirical;
    case ICETRAJ_AERO_FLAT_PLATE_6DOF: return AeroModel::FlatPlate6Dof;
    case ICETRAJ_AERO_SPHERE_DRAG: return AeroModel::SphereDrag;
    case ICETRAJ_AERO_NONE: return AeroModel::None;
  }
  throw icetraj::InputError("aero = " + std::to_string(int(a)) + ": not an ICETRAJ_AERO_* model (0..3)");
}

}  // namespace

extern "C" {

icetraj_status icetraj_batch_new(icetraj_model model, icetraj_aero aero, int64_t n, icetraj_batch** out) {
  return guarded(__func__, [&] {
    outHandle(out);
    *out = new icetraj_batch{icetraj::api::Batch(modelOf(model), aeroOf(aero), n)};
  });
}

icetraj_status icetraj_batch_set_integration(icetraj_batch* b, double dt, double t_max, const double gravity[3],
                                             double air_density) {
  return guarded(__func__, [&] {
    auto& batch = use(b, "b").b;
    const icetraj::kernel::Vec3 g = gravity ? icetraj::capi::vec3(gravity, "gravity") : icetraj::kernel::Vec3{0, -9.80665, 0};
    batch.setIntegration(dt, t_max, g, air_density);
  });
}

icetraj_status icetraj_batch_set_stop_plane(icetraj_batch* b, const double point[3], const double normal[3]) {
  return guarded(__func__, [&] {
    use(b, "b").b.setStopPlane(icetraj::capi::vec3(point, "point"), icetraj::capi::vec3(normal, "normal"));
  });
}

icetraj_status icetraj_batch_set_param(icetraj_batch* b, const char* name, int64_t n, const double* values) {
  return guarded(__func__, [&] { use(b, "b").b.setParam(text(name, "name"), array(values, n, 1, "values")); });
}

icetraj_status icetraj_batch_set_plate(icetraj_batch* b, int shape, double length, double breadth, double thickness,
                                       double density) {
  return guarded(__func__, [&] {
    auto& batch = use(b, "b").b;
    if (shape != ICETRAJ_SHAPE_SQUARE_PLATE && shape != ICETRAJ_SHAPE_RECTANGULAR_PLATE)
      throw icetraj::InputError("shape = " + std::to_string(shape) +
                                ": not ICETRAJ_SHAPE_SQUARE_PLATE (0) or ICETRAJ_SHAPE_RECTANGULAR_PLATE (1)");
    batch.setPlate(shape == ICETRAJ_SHAPE_SQUARE_PLATE ? icetraj::api::PlateShape::Square
                                                       : icetraj::api::PlateShape::Rectangular,
                   length, breadth, thickness, density);
  });
}

icetraj_status icetraj_batch_set_state(icetraj_batch* b, const char* name, int64_t n, const double* values) {
  return guarded(__func__, [&] { use(b, "b").b.setState(text(name, "name"), array(values, n, 1, "values")); });
}

icetraj_status icetraj_batch_get_state(const icetraj_batch* b, const char* name, int64_t n, double* values) {
  return guarded(__func__, [&] { use(b, "b").b.getState(text(name, "name"), array(values, n, 1, "values")); });
}

icetraj_status icetraj_batch_start(icetraj_batch* b) {
  return guarded(__func__, [&] { use(b, "b").b.start(); });
}

icetraj_status icetraj_batch_advance(icetraj_batch* b, const icetraj_field* f, double t_end) {
  return guarded(__func__, [&] { use(b, "b").b.advance(use(f, "f").f, t_end); });
}

icetraj_status icetraj_batch_status(const icetraj_batch* b, int64_t n, int32_t* status) {
  return guarded(__func__, [&] { use(b, "b").b.statuses(array(status, n, 1, "status")); });
}

icetraj_status icetraj_batch_event(const icetraj_batch* b, int64_t lane, double* t, double xyz[3], double uvw[3],
                                   const char** boundary) {
  return guarded(__func__, [&] {
    const auto& batch = use(b, "b").b;
    const icetraj::api::LaneEnd e = batch.end(lane);
    if (t) *t = e.t;
    for (int a = 0; a < 3; ++a) {
      if (xyz) xyz[a] = e.position[std::size_t(a)];
      if (uvw) uvw[a] = e.velocity[std::size_t(a)];
    }
    // (the name is the field's, kept by the batch until its next start or advance)
    if (boundary) *boundary = e.boundary.empty() ? nullptr : batch.boundaryOf(lane).c_str();
  });
}

void icetraj_batch_free(icetraj_batch* b) { delete b; }

}  // extern "C"
