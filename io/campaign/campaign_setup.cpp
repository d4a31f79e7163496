// CampaignSetup: what a campaign builds once (flowfield, aerodynamic tables, integrator) and how
// each sample's inputs are drawn and made into a fragment.
#include "io/campaign/campaign.hpp"

#include <cmath>
#include <sstream>

#include "io/campaign/detail/plan.hpp"
#include "io/case/case_file.hpp"
#include "io/flowfield/flowfield_factory.hpp"
#include "io/flowfield/mesh_extent.hpp"
#include "io/readers/aero_csv.hpp"
#include "io/readers/surface_file.hpp"
#include "kernel/atmosphere.hpp"
#include "kernel/error.hpp"
#include "kernel/mass_properties.hpp"
#include "kernel/rotation.hpp"
#include "mesh/mesh_flow.hpp"

namespace icetraj::io {

using detail::where;
using kernel::AeroModel;
using kernel::FragmentParams;
using kernel::FragmentState;
using kernel::Model;

struct CampaignSetup::Tables {
  std::optional<kernel::AeroTable1D> table;
  std::optional<kernel::AeroTable6> table6;
};

struct CampaignSetup::MeshShape {
  kernel::MassProperties unit;  // at density 1 and scale 1
};

namespace {

/// An input error in a file that the case names, rethrown with the key, the file (where the
/// message does not name it already) and the case file: "fragment.file: x.obj: polyhedron: ...
/// (cases/x.yaml)".
[[noreturn]] void rethrowFor(const char* key, const std::string& file, const Case& c, const InputError& e) {
  std::string msg = e.what();
  if (!file.empty() && msg.find(file) == std::string::npos) msg = file + ": " + msg;
  throw InputError(std::string(key) + ": " + msg + " (" + where(c) + ")");
}

kernel::MassProperties shapeProperties(const FragmentSpec& f) {
  switch (f.shape) {
    case Shape::SquarePlate: return kernel::squarePlate(f.length, f.thickness, f.density);
    case Shape::RectangularPlate: return kernel::rectangularPlate(f.length, f.breadth, f.thickness, f.density);
    case Shape::Box: return kernel::box(f.length, f.breadth, f.thickness, f.density);
    case Shape::Disk: return kernel::disk(f.diameter, f.thickness, f.density);
    case Shape::SemicircularShell: return kernel::semicircularShell(f.length, f.diameter, f.thickness, f.density);
    case Shape::HemisphericalShell: return kernel::hemisphericalShell(f.diameter, f.thickness, f.density);
    case Shape::Mesh: break;
  }
  throw Error("shapeProperties: mesh shapes are handled by the caller");
}

/// A release point outside the flowfield's domain (outside: stop) or inside a wall would end every
/// sample at t = 0: refused before any work starts, unless the release position is varied (then
/// each sample that starts outside ends as the flowfield says, and the campaign counts it).
void checkReleasePoint(const Case& c, const kernel::FlowField& flow) {
  if (flow.isUniform() || c.release.region) return;
  if (c.monte_carlo)
    for (const VarySpec& v : c.monte_carlo->vary)
      if (v.key.rfind("release.position", 0) == 0) return;
  const Vec3& p = c.release.position;
  const kernel::PointSample s = kernel::samplePoint(flow, p);
  if (s.flag == kernel::kFlowOk) return;
  std::ostringstream os;
  os.precision(6);
  os << "release.position: [" << p[0] << ", " << p[1] << ", " << p[2] << "] m is ";
  const bool mesh = c.flowfield.type == FlowfieldType::Mesh;
  if (mesh && (s.flag == kernel::kFlowOutside || s.flag == kernel::kFlowWall)) {
    // A mesh flags a point beyond a wall boundary as in the wall, beyond an open one as outside.
    if (s.flag == kernel::kFlowOutside && c.flowfield.mesh.outside == "freestream") return;
    os << "outside the flowfield mesh " << c.flowfield.mesh.file << " (beyond " << (s.flag == kernel::kFlowWall ? "a wall" : "its")
       << " boundary: every fragment would end at t = 0; " << meshExtentText(c, flow) << ")";
  } else if (s.flag == kernel::kFlowOutside) {
    os << "outside the flowfield";
  } else if (s.flag == kernel::kFlowWall) {
    if (!c.stop.impact_surfaces.empty())
      os << "inside a wall (the analytic field's body or stop.impact_surfaces " << c.stop.impact_surfaces << ")";
    else
      os << "inside a wall of the flowfield (the body of the analytic field)";
  } else {
    os << "where the flowfield cannot be evaluated";
  }
  os << " (" << where(c) << ")";
  throw InputError(os.str());
}

/// release.region's table, once per campaign: a boundary's faces from the mesh flowfield.
std::shared_ptr<const RegionSampler> makeRegionSampler(const Case& c, const kernel::FlowField& flow) {
  if (!c.release.region) return nullptr;
  const ReleaseRegion& r = *c.release.region;
  const std::string line = SourceLoc{c.loc.file, r.line, 0}.str();
  if (r.kind != RegionKind::Boundary) return std::make_shared<const RegionSampler>(r, c.model == Model::Dof3, line);
  const auto* mesh_flow = dynamic_cast<const mesh::MeshFlowField*>(&flow);
  if (!mesh_flow)
    throw InputError("release.region.boundary: a boundary region needs flowfield.type: mesh (" + line + ")");
  return std::make_shared<const RegionSampler>(r, mesh_flow->mesh(), c.loc.file);
}

}  // namespace

CampaignSetup::CampaignSetup(const Case& c, bool load_notes) : case_(c), tables_(std::make_unique<Tables>()) {
  if (c.integration.method != "rk4")
    throw InputError("integration.method: only rk4 is available (got \"" + c.integration.method + "\") (" + where(c) + ")");
  if (c.model == Model::Dof3 && (c.gravity[2] != 0 || c.flowfield.velocity[2] != 0 || c.release.position[2] != 0 ||
                                 c.release.velocity[2] != 0))
    throw InputError("model: 3dof moves in the x-y plane; gravity, flowfield.velocity, release.position and "
                     "release.velocity must have z = 0 (" + where(c) + ")");
  rho_ = c.density ? *c.density : kernel::isaAtmosphere(c.pressure_altitude, c.temperature).density;
  try {
    flow_ = makeAirFlow(c, load_notes ? LoadNotes::Print : LoadNotes::Silent);
  } catch (const InputError& e) {
    rethrowFor("flowfield", c.flowfield.type == FlowfieldType::Mesh ? c.flowfield.mesh.file : std::string(), c, e);
  }
  try {
    flow_ = withImpactSurfaces(c, std::move(flow_));
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (" + where(c) + ")");  // the message names the key and file
  }
  try {
    if (c.aero.model == AeroModel::Table) tables_->table = readAeroTable(c.aero.table);
    if (c.aero.model == AeroModel::Table6) tables_->table6 = readAeroTable6(c.aero.table, c.aero.table6_fold);
  } catch (const InputError& e) {
    rethrowFor("aero.table", c.aero.table, c, e);
  }
  if (c.fragment.shape == Shape::Mesh) {
    mesh_shape_ = std::make_shared<MeshShape>();
    try {
      mesh_shape_->unit = kernel::polyhedron(readSurface(c.fragment.file), 1.0);
    } catch (const InputError& e) {
      rethrowFor("fragment.file", c.fragment.file, c, e);
    }
  }
  checkReleasePoint(c, *flow_);
  region_ = makeRegionSampler(c, *flow_);
  kernel::IntegratorConfig cfg;
  cfg.model = c.model;
  cfg.aero = c.aero.model;
  cfg.dt = c.integration.dt;
  cfg.t_max = c.integration.t_max;
  cfg.gravity = c.gravity;
  cfg.air_density = rho_;
  cfg.side_force_coefficient = c.aero.side_force_coefficient;
  cfg.sphere_drag_coefficient = c.aero.drag_coefficient;
  cfg.table = tables_->table ? &*tables_->table : nullptr;
  cfg.table6 = tables_->table6 ? &*tables_->table6 : nullptr;
  if (c.stop.plane) cfg.stop_plane = kernel::StopPlane{c.stop.plane->point, c.stop.plane->normal};
  cfg.stop_on_impact = c.stop.on_impact;
  integrator_ = std::make_unique<kernel::Integrator>(cfg, *flow_);
  // Check the nominal fragment now, so that bad sizes fail before any work starts.
  FragmentState s;
  FragmentParams p;
  fragmentOf(c, s, p);
}

CampaignSetup::~CampaignSetup() = default;

void CampaignSetup::fragmentOf(const Case& c, FragmentState& s, FragmentParams& p) const {
  const FragmentSpec& f = c.fragment;
  kernel::MassProperties mp;
  if (f.shape == Shape::Mesh) {
    // Polyhedral integrals once at unit scale and density; scaled here (m ~ s^3, I ~ s^5).
    if (!(f.density > 0)) throw InputError("fragment.density must be > 0");
    if (!(f.mesh_scale > 0)) throw InputError("fragment.scale must be > 0");
    const double sc = f.mesh_scale, s3 = sc * sc * sc;
    mp = mesh_shape_->unit;
    mp.mass *= f.density * s3;
    mp.volume *= s3;
    for (auto& row : mp.inertia)
      for (double& x : row) x *= f.density * s3 * sc * sc;
    mp.reference_area *= sc * sc;
    mp.reference_length *= sc;
  } else {
    mp = shapeProperties(f);
  }
  p.mass = f.mass.value_or(mp.mass);
  if (f.inertia) {
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) p.inertia[r][k] = (*f.inertia)[3 * r + k];
  } else {
    p.inertia = mp.inertia;
    if (f.mass) {  // a mass override scales the shape's inertia with it
      const double k = *f.mass / mp.mass;
      for (auto& row : p.inertia)
        for (double& x : row) x *= k;
    }
  }
  p.area = f.reference_area.value_or(mp.reference_area);
  p.chord = f.reference_length.value_or(mp.reference_length);
  p.damping = c.aero.damping;
  if (!c.aero.damping_per_axis) p.damping = {c.aero.damping[0], c.aero.damping[0], c.aero.damping[0]};
  if (c.monte_carlo && c.monte_carlo->damping_scaling) {
    // Eq 6.1: Cdamp = Cdamp0 (L / L0)^2, L the fragment length.
    const auto& ds = *c.monte_carlo->damping_scaling;
    const double k = std::pow(f.length / ds.reference_length, ds.exponent);
    for (double& d : p.damping) d *= k;
  }
  p.lift_factor = c.aero.lift_factor;
  p.drag_factor = c.aero.drag_factor;
  // Per sample, so that Monte Carlo may vary the atmosphere too.
  p.air_density = c.density ? *c.density : kernel::isaAtmosphere(c.pressure_altitude, c.temperature).density;
  s = FragmentState{};
  s.position = c.release.position;
  s.velocity = c.release.velocity;
  if (c.model == Model::Dof6) {
    if (c.release.quaternion) s.q = *c.release.quaternion;
    else if (c.release.euler) s.q = kernel::quatFromEuler((*c.release.euler)[0], (*c.release.euler)[1], (*c.release.euler)[2]);
    s.body_rates = c.release.body_rates;
  } else {
    s.delta = c.release.orientation;
    s.delta_rate = c.release.angular_velocity;
  }
}

namespace {

/// Applies sample i's varied values (deviates from u(i, j)) to `work`.
template <class Deviate>
void applyVaried(const Case& base, const Deviate& u, std::int64_t i, Case& work, std::vector<double>& varied) {
  varied.clear();
  if (!base.monte_carlo) return;
  const auto& vary = base.monte_carlo->vary;
  for (std::size_t j = 0; j < vary.size(); ++j) {
    const double x = drawFrom(vary[j].dist, u(i, j));
    double* slot = numericKey(work, vary[j].key);
    ICETRAJ_CHECK(slot != nullptr, "vary key vanished: " + vary[j].key);
    *slot = x;
    if (vary[j].key == "aero.damping") work.aero.damping = {x, x, x};
    varied.push_back(x);
  }
}

}  // namespace

namespace {

/// The release keys a region's placement writes: back to the base case's values before each
/// sample (the per-thread `work` keeps the last sample's otherwise), so that varied keys apply
/// to the case's own values.
void resetRelease(const Case& base, Case& work) {
  const ReleaseSpec& b = base.release;
  ReleaseSpec& w = work.release;
  w.position = b.position;
  w.velocity = b.velocity;
  w.orientation = b.orientation;
  w.euler = b.euler;
  w.quaternion = b.quaternion;
}

/// Sample i's point on the region, from the design dimensions after the `first` varied keys,
/// placed into work.release; its columns (x0, y0, z0[, face]) into `release`.
template <class Deviate>
void applyRegion(const RegionSampler& region, const Deviate& u, std::int64_t i, std::size_t first, Model model,
                 Case& work, std::vector<double>* release) {
  const double u0 = u(i, first), u1 = regionDimensions(region.region()) > 1 ? u(i, first + 1) : 0.5;
  const RegionPoint p = region.at(u0, u1);
  placeOnRegion(region.region(), p, model, work.release);
  if (!release) return;
  const Vec3& x = work.release.position;
  release->assign({x[0], x[1], x[2]});
  if (region.region().kind == RegionKind::Boundary) release->push_back(double(p.face));
}

template <class Deviate>
void drawWith(const CampaignSetup& setup, const Deviate& u, std::int64_t i, Case& work, std::vector<double>& varied,
              FragmentState& state, FragmentParams& params, std::vector<double>* release) {
  const Case& base = setup.baseCase();
  if (release) release->clear();  // (a draw that throws leaves no earlier sample's columns)
  if (setup.region()) resetRelease(base, work);
  applyVaried(base, u, i, work, varied);
  if (setup.region()) {
    const std::size_t first = base.monte_carlo ? base.monte_carlo->vary.size() : 0;
    applyRegion(*setup.region(), u, i, first, base.model, work, release);
  }
  setup.fragmentOf(work, state, params);
}

}  // namespace

void CampaignSetup::drawSample(std::int64_t i, const SampleDesign& design, Case& work, std::vector<double>& varied,
                               FragmentState& state, FragmentParams& params, std::vector<double>* release) const {
  drawWith(*this, [&](std::int64_t k, std::size_t j) { return design.uniform(k, j); }, i, work, varied, state, params,
           release);
}

void CampaignSetup::drawSample(std::int64_t i, std::uint64_t seed, Case& work, std::vector<double>& varied,
                               FragmentState& state, FragmentParams& params, std::vector<double>* release) const {
  drawWith(*this, [&](std::int64_t k, std::size_t j) { return uniform01(seed, static_cast<std::uint64_t>(k), j); }, i,
           work, varied, state, params, release);
}

}  // namespace icetraj::io
