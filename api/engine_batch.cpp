// The embedding layer's batches (api/engine.hpp: Batch): parameters and states by name, stepping to
// the host's times, and where each lane ended (an impact's boundary by name).
#include <cmath>
#include <iterator>

#include "api/detail/arrays.hpp"
#include "api/engine.hpp"
#include "kernel/mass_properties.hpp"
#include "mesh/mesh_flow.hpp"

namespace icetraj::api {

using detail::checkLength;
using detail::checkValues;
using kernel::Model;

namespace {

/// The aerodynamic models of a batch's model ("" when `a` is one of them).
std::string aeroMismatch(Model m, kernel::AeroModel a) {
  using kernel::AeroModel;
  const bool six = m == Model::Dof6;
  const bool ok = a == AeroModel::SphereDrag || a == AeroModel::None ||
                  a == (six ? AeroModel::FlatPlate6Dof : AeroModel::FlatPlateEmpirical);
  if (ok) return "";
  return "aero = " + std::string(kernel::toString(a)) + ": not a model of a " + std::string(kernel::toString(m)) +
         " batch (" + (six ? "flat_plate_6dof" : "flat_plate_empirical") + ", sphere_drag or none)";
}

// ---- states by name ------------------------------------------------------------------------------

/// A state column by name: its column (-1: the lane's time) and the models that have it.
struct StateName {
  const char* name;
  int column;
  bool dof34, dof6;
};
constexpr StateName kStates[] = {
    {"t", -1, true, true},
    {"x", kernel::col::kX, true, true},
    {"y", kernel::col::kY, true, true},
    {"z", kernel::col::kZ, true, true},
    {"u", kernel::col::kU, true, true},
    {"v", kernel::col::kV, true, true},
    {"w", kernel::col::kW, true, true},
    {"delta", kernel::col::kDelta, true, false},
    {"delta_rate", kernel::col::kDeltaRate, true, false},
    {"q1", kernel::col::kQ1, false, true},
    {"q2", kernel::col::kQ2, false, true},
    {"q3", kernel::col::kQ3, false, true},
    {"q4", kernel::col::kQ4, false, true},
    {"p", kernel::col::kP, false, true},
    {"q", kernel::col::kQ, false, true},
    {"r", kernel::col::kR, false, true},
};

std::string stateList(Model m) {
  std::string s;
  for (const StateName& k : kStates)
    if (m == Model::Dof6 ? k.dof6 : k.dof34) (s += s.empty() ? "" : " ") += k.name;
  return s;
}

/// The state named `name` of a batch of model m (StateError for another model's state).
const StateName& stateOf(Model m, std::string_view name) {
  for (const StateName& k : kStates) {
    if (name != k.name) continue;
    if (m == Model::Dof6 ? k.dof6 : k.dof34) return k;
    throw StateError("name = \"" + std::string(name) + "\": a state of " + (m == Model::Dof6 ? "3/4-DOF" : "6-DOF") +
                     " batches, not of this " + std::string(kernel::toString(m)) + " batch (" + stateList(m) + ")");
  }
  throw InputError("name = \"" + std::string(name) + "\": no such state (" + std::string(kernel::toString(m)) +
                   " states: " + stateList(m) + ")");
}

// ---- parameters by name --------------------------------------------------------------------------

/// A parameter column by name: how one value goes into a lane's parameters, and its range.
struct ParamName {
  const char* name;
  void (*set)(kernel::FragmentParams&, double);
  bool (*ok)(double);
  const char* why;
};
void setSymmetric(kernel::FragmentParams& p, int r, int c, double v) { p.inertia[r][c] = p.inertia[c][r] = v; }
constexpr const char* kPositive = "must be > 0 and finite";
constexpr const char* kFinite = "not finite";
constexpr ParamName kParams[] = {
    {"mass", [](kernel::FragmentParams& p, double v) { p.mass = v; }, detail::positive, kPositive},
    {"ixx", [](kernel::FragmentParams& p, double v) { p.inertia[0][0] = v; }, detail::positive, kPositive},
    {"iyy", [](kernel::FragmentParams& p, double v) { p.inertia[1][1] = v; }, detail::positive, kPositive},
    {"izz", [](kernel::FragmentParams& p, double v) { p.inertia[2][2] = v; }, detail::positive, kPositive},
    {"ixy", [](kernel::FragmentParams& p, double v) { setSymmetric(p, 0, 1, v); }, detail::finite, kFinite},
    {"iyz", [](kernel::FragmentParams& p, double v) { setSymmetric(p, 1, 2, v); }, detail::finite, kFinite},
    {"ixz", [](kernel::FragmentParams& p, double v) { setSymmetric(p, 0, 2, v); }, detail::finite, kFinite},
    {"area", [](kernel::FragmentParams& p, double v) { p.area = v; }, detail::positive, kPositive},
    {"chord", [](kernel::FragmentParams& p, double v) { p.chord = v; }, detail::positive, kPositive},
    {"damping_x", [](kernel::FragmentParams& p, double v) { p.damping[0] = v; }, detail::finite, kFinite},
    {"damping_y", [](kernel::FragmentParams& p, double v) { p.damping[1] = v; }, detail::finite, kFinite},
    {"damping_z", [](kernel::FragmentParams& p, double v) { p.damping[2] = v; }, detail::finite, kFinite},
    {"lift_factor", [](kernel::FragmentParams& p, double v) { p.lift_factor = v; }, detail::finite, kFinite},
    {"drag_factor", [](kernel::FragmentParams& p, double v) { p.drag_factor = v; }, detail::finite, kFinite},
    {"air_density", [](kernel::FragmentParams& p, double v) { p.air_density = v; }, detail::nonNegative,
     "must be >= 0 and finite (0: the batch's)"},
};

const ParamName& paramOf(std::string_view name) {
  for (const ParamName& k : kParams)
    if (name == k.name) return k;
  std::string list;
  for (const ParamName& k : kParams) (list += list.empty() ? "" : " ") += k.name;
  throw InputError("name = \"" + std::string(name) + "\": no such parameter (" + list + ")");
}

}  // namespace

// ---- Batch ----------------------------------------------------------------------------------------

Batch::Batch(Model model, kernel::AeroModel aero, std::int64_t n)
    : lanes_(model, n > 0 ? std::size_t(n) : 1) {
  if (model != Model::Dof3 && model != Model::Dof4 && model != Model::Dof6)
    throw InputError("model = " + std::to_string(int(model)) + ": not a trajectory model");
  if (n < 1) throw InputError("n = " + std::to_string(n) + ": a batch has at least one lane");
  if (const std::string why = aeroMismatch(model, aero); !why.empty()) throw InputError(why);
  cfg_.model = model;
  cfg_.aero = aero;
  params_.assign(std::size_t(n), kernel::FragmentParams{});
  boundary_.assign(std::size_t(n), std::string());
}

void Batch::setIntegration(double dt, double t_max, const Vec3& gravity, double air_density) {
  detail::checkNumber("dt", dt, detail::positive, "must be > 0");
  detail::checkNumber("t_max", t_max, detail::positive, "must be > 0");
  detail::checkVec3("gravity", gravity.data());
  detail::checkNumber("air_density", air_density, detail::positive, "must be > 0");
  cfg_.dt = dt;
  cfg_.t_max = t_max;
  cfg_.gravity = gravity;
  cfg_.air_density = air_density;
}

void Batch::setStopPlane(const Vec3& point, const Vec3& normal) {
  detail::checkVec3("point", point.data());
  detail::checkVec3("normal", normal.data());
  if (!(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2] > 0))
    throw InputError("normal: zero length");
  cfg_.stop_plane = kernel::StopPlane{point, normal};
}

void Batch::setParam(std::string_view name, std::span<const double> values) {
  const ParamName& k = paramOf(name);
  checkLength("values", values.size(), 1, params_.size(), "lanes");
  checkValues("values", values, 1, "lane", k.ok, k.why);
  for (std::size_t i = 0; i < params_.size(); ++i) k.set(params_[i], values[i]);
}

void Batch::setPlate(PlateShape shape, double length, double breadth, double thickness, double density) {
  detail::checkNumber("length", length, detail::positive, "must be > 0");
  if (shape == PlateShape::Rectangular) detail::checkNumber("breadth", breadth, detail::positive, "must be > 0");
  detail::checkNumber("thickness", thickness, detail::positive, "must be > 0");
  detail::checkNumber("density", density, detail::positive, "must be > 0");
  kernel::MassProperties mp;
  if (shape == PlateShape::Square)
    mp = kernel::squarePlate(length, thickness, density);
  else if (shape == PlateShape::Rectangular)
    mp = kernel::rectangularPlate(length, breadth, thickness, density);
  else
    throw InputError("shape = " + std::to_string(int(shape)) + ": not a square (0) or rectangular (1) plate");
  for (kernel::FragmentParams& p : params_) {
    p.mass = mp.mass;
    p.inertia = mp.inertia;
    p.area = mp.reference_area;
    p.chord = mp.reference_length;
  }
}

void Batch::setState(std::string_view name, std::span<const double> values) {
  const StateName& k = stateOf(model(), name);
  checkLength("values", values.size(), 1, params_.size(), "lanes");
  checkValues("values", values, 1, "lane", detail::finite, "not finite");
  double* column = k.column < 0 ? lanes_.time() : lanes_.state(k.column);
  std::copy(values.begin(), values.end(), column);
}

void Batch::getState(std::string_view name, std::span<double> values) const {
  const StateName& k = stateOf(model(), name);
  checkLength("values", values.size(), 1, params_.size(), "lanes");
  const double* column = k.column < 0 ? lanes_.time() : lanes_.state(k.column);
  std::copy(column, column + values.size(), values.begin());
}

void Batch::start() {
  for (std::size_t i = 0; i < params_.size(); ++i) {
    try {
      lanes_.set(i, lanes_.get(i), params_[i], lanes_.time()[i]);
    } catch (const InputError& e) {
      throw InputError("lane " + std::to_string(i) + ": " + e.what());
    }
    boundary_[i].clear();
  }
  started_ = true;
}

void Batch::advance(const Field& f, double t_end) {
  if (!started_) throw StateError("the batch is not started (start)");
  if (std::isnan(t_end)) throw InputError("t_end = nan: not a time");
  const kernel::Integrator integrator(cfg_, f.flow());
  const mesh::MeshFlowField* m = f.meshFlow();
  if (!m) {  // (no walls: no impacts to name)
    integrator.advance(lanes_, t_end);
    return;
  }
  const std::size_t n = params_.size();
  before_.resize(n);
  for (std::size_t i = 0; i < n; ++i) before_[i] = lanes_.status(i);
  integrator.advance(lanes_, t_end);
  // the boundaries of the impacts of this call, while their field is at hand
  for (std::size_t i = 0; i < n; ++i) {
    if (before_[i] != kernel::Status::Active || lanes_.status(i) != kernel::Status::Impact) continue;
    const int b = m->hullFaceAt(lanes_.event(i).state.position, lanes_.cell()[i]).boundary;
    boundary_[i] = b >= 0 ? m->mesh().boundaryName(b) : std::string();
  }
}

std::size_t Batch::laneIndex(std::int64_t lane) const {
  if (lane < 0 || lane >= size())
    throw InputError("lane " + std::to_string(lane) + " out of range (0.." + std::to_string(size() - 1) + ")");
  if (!started_) throw StateError("the batch is not started (start)");
  return std::size_t(lane);
}

kernel::Status Batch::status(std::int64_t lane) const { return lanes_.status(laneIndex(lane)); }

void Batch::statuses(std::span<std::int32_t> out) const {
  checkLength("status", out.size(), 1, params_.size(), "lanes");
  if (!started_) throw StateError("the batch is not started (start)");
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<std::int32_t>(lanes_.status(i));
}

LaneEnd Batch::end(std::int64_t lane) const {
  const std::size_t i = laneIndex(lane);
  if (lanes_.status(i) == kernel::Status::Active)
    throw StateError("lane " + std::to_string(lane) + " is still active");
  const kernel::LaneEvent& e = lanes_.event(i);
  return {e.t, e.state.position, e.state.velocity, boundary_[i]};
}

}  // namespace icetraj::api
