#include "flowgen/flowfield_recipe.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <ostream>

#include <unistd.h>

#include "flowgen/geometry.hpp"
#include "flowgen/meshing.hpp"
#include "flowgen/potential.hpp"
#include "io/flowfield/flowfield_cache.hpp"
#include "io/common/files.hpp"
#include "io/common/detail/json.hpp"
#include "io/outputs/write_vtu.hpp"
#include "kernel/error.hpp"

namespace icetraj::flowgen {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kDeg = std::numbers::pi / 180.0;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

Section sectionOf(const io::FlowGenerateSpec& s) {
  Section sec = s.section == "glc305" ? glc305() : naca23012();
  if (s.ice == "glaze") sec = addGlazeIce(sec, GlazeIce{});
  return sec;
}

/// The mesh of the geometry and the solver's options that go with it (freestream, reference lengths).
struct MeshedGeometry {
  mesh::RawMesh raw;
  PotentialOptions options;
  double seconds = 0;                          // wall time of the meshing
  std::map<std::string, long long> per_type;  // cells of each type, by name
};

MeshedGeometry meshGeometry(const io::FlowGenerateSpec& spec, const std::string& vtu_path) {
  const auto t0 = Clock::now();
  const MeshSize size = spec.mesh == "production" ? MeshSize::Production : MeshSize::Coarse;
  MeshedGeometry m;
  m.options.freestream = {spec.speed, 0, 0};
  m.options.mach = spec.mach;
  m.options.kutta = spec.lift;
  if (spec.geometry == "airfoil") {
    AirfoilMeshSpec a;
    a.section = sectionOf(spec);
    a.chord = spec.chord;
    a.aoa_deg = spec.aoa / kDeg;
    a.size = size;
    a.wake = spec.lift;
    m.raw = meshAirfoil(a);
    m.options.reference_chord = spec.chord;
  } else if (spec.geometry == "wing") {
    WingMeshSpec w;
    w.section = sectionOf(spec);
    w.size = size;
    w.wake = spec.lift;  // the wake sheet carries the spanwise circulation
    m.raw = meshWing(w);
    // Reference: the mean aerodynamic chord and the semispan (thesis 3.1.3).
    m.options.reference_chord = 18.72 * 0.0254;
    m.options.reference_span = w.planform.semispan;
  } else {
    throw InputError("flowfield.generate: unknown geometry \"" + spec.geometry + "\" (valid: airfoil, wing)");
  }
  m.raw.source = vtu_path;
  m.seconds = secondsSince(t0);
  for (mesh::CellType t : m.raw.types) ++m.per_type[mesh::toString(t)];
  return m;
}

void logMesh(std::ostream& log, const MeshedGeometry& m) {
  log << "  meshed in " << std::round(m.seconds * 10) / 10 << " s: " << m.raw.nodeCountTotal() << " nodes, "
      << m.raw.cellCount() << " cells (";
  bool first = true;
  for (const auto& [t, n] : m.per_type) {
    log << (first ? "" : ", ") << n << " " << t;
    first = false;
  }
  log << ")\n";
}

/// The folder the flowfield goes to, made and found writable before the meshing and the solve
/// (up to minutes): a case in a read-only place, such as an installed share/icetraj/cases, would
/// otherwise fail only when the field is written.
void requireWritableFolder(const std::string& vtu_path) {
  const std::filesystem::path dir = std::filesystem::absolute(vtu_path).parent_path();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  std::string why;
  if (ec) why = "cannot create its folder " + dir.string() + ": " + ec.message();
  else if (::access(dir.c_str(), W_OK) != 0) why = "its folder " + dir.string() + " is not writable: " + io::errnoText();
  if (!why.empty())
    throw io::WriteError(vtu_path + ": cannot write: " + why +
                         " (found before meshing; copy the case and the files it names to a writable folder)");
}

/// The .vtu: node field "U", the wake sheet left out (it is the solver's cut, not a wall).
void writeField(mesh::RawMesh& raw, const PotentialResult& r, const std::string& vtu_path) {
  raw.point_data["U"] = mesh::Field{3, r.velocity};
  io::VtuWriteOptions wo;
  wo.skip_boundaries = {kWake};
  writeVtu(vtu_path, raw, wo);
}

io::Json meshRecord(const io::FlowGenerateSpec& spec, const MeshedGeometry& m) {
  io::Json j = io::Json::object();
  j["size"] = spec.mesh;
  j["nodes"] = m.raw.nodeCountTotal();
  j["cells"] = m.raw.cellCount();
  j["cell_types"] = io::Json::object();
  for (const auto& [t, n] : m.per_type) j["cell_types"][t] = n;
  j["boundaries"] = io::Json::array();
  for (const mesh::BoundarySet& b : m.raw.boundaries)
    if (b.name != kWake) j["boundaries"].push_back({{"name", b.name}, {"faces", b.types.size()}});
  j["wall_time_s"] = io::jsonNumber(m.seconds);
  return j;
}

io::Json solveRecord(const PotentialResult& r, const PotentialOptions& po, double seconds) {
  io::Json j = io::Json::object();
  j["method"] = "potential flow, finite elements, CHOLMOD";
  j["unknowns"] = r.unknowns;
  j["factor_nonzeros"] = r.nonzeros_factor;
  j["residual"] = io::jsonNumber(r.residual);
  j["lift_coefficient"] = io::jsonNumber(r.lift_coefficient);
  j["circulation_m2_s"] = io::jsonNumber(r.circulation);
  j["reference_chord_m"] = io::jsonNumber(po.reference_chord);
  j["cg_iterations"] = r.cg_iterations;
  j["wall_time_s"] = io::jsonNumber(seconds);
  if (!r.span_circulation.empty()) {
    j["span_circulation_m2_s"] = io::Json::array();
    for (const double g : r.span_circulation) j["span_circulation_m2_s"].push_back(io::jsonNumber(g));
  }
  if (!r.note.empty()) j["note"] = r.note;
  return j;
}

/// The record written beside the flowfield: what was made and how. Its "recipe" is the cache key
/// (io/flowfield/flowfield_cache.hpp) that later runs compare with their case's.
io::Json flowfieldRecord(const io::FlowGenerateSpec& spec, const MeshedGeometry& m, const PotentialResult& r,
                         double solve_s, double total_s) {
  io::Json j = io::Json::object();
  j["generator"] = "icetraj-flowgen";
  j["recipe"] = io::flowfieldRecipeKey(spec);
  j["geometry"] = spec.geometry;
  j["section"] = spec.section;
  j["ice"] = spec.ice;
  if (spec.ice == "glaze")
    j["ice_note"] =
        "synthetic two-horn glaze shape (flowgen::GlazeIce defaults), representative of a 22.5-minute glaze "
        "accretion; not LEWICE output";
  if (spec.geometry == "airfoil") {
    j["aoa_deg"] = io::jsonNumber(spec.aoa / kDeg);
    j["chord_m"] = io::jsonNumber(spec.chord);
  }
  j["freestream_m_s"] = {io::jsonNumber(spec.speed), 0.0, 0.0};
  j["mach_correction"] = io::jsonNumber(spec.mach);
  j["lifting"] = r.lifting;
  j["mesh"] = meshRecord(spec, m);
  j["solve"] = solveRecord(r, m.options, solve_s);
  j["units"] = {{"length", "m"}, {"velocity", "m/s"}};
  j["wall_time_s"] = io::jsonNumber(total_s);
  return j;
}

}  // namespace

std::string generateFlowfield(const io::FlowGenerateSpec& spec, const std::string& vtu_path, std::ostream* log) {
  requireWritableFolder(vtu_path);
  const auto t0 = Clock::now();
  MeshedGeometry meshed = meshGeometry(spec, vtu_path);
  if (log) logMesh(*log, meshed);

  const auto t1 = Clock::now();
  const PotentialResult r = solvePotential(meshed.raw, meshed.options);
  const double solve_s = secondsSince(t1);
  if (log)
    *log << "  potential flow solved in " << std::round(solve_s * 10) / 10 << " s (" << r.unknowns
         << " unknowns, residual " << r.residual << ", CL " << r.lift_coefficient << ")\n";

  writeField(meshed.raw, r, vtu_path);
  const std::string json = io::jsonText(flowfieldRecord(spec, meshed, r, solve_s, secondsSince(t0)));
  io::writeFileAtomic(vtu_path + ".json", json);
  return json;
}

bool ensureFlowfield(const io::Case& c, std::ostream* log, bool force) {
  if (c.flowfield.type != io::FlowfieldType::Mesh || !c.flowfield.mesh.generate.enabled) return false;
  const io::FlowGenerateSpec& g = c.flowfield.mesh.generate;
  const std::string& file = c.flowfield.mesh.file;
  const std::string why = force ? std::string("regenerating (--force)") : io::flowfieldGenerationReason(c);
  if (why.empty()) return false;
  if (log)
    *log << "icetraj: flowfield " << file << " " << why << " (" << g.geometry << ", " << g.section
         << (g.ice == "glaze" ? ", glaze ice" : ", clean") << ", " << g.mesh << " mesh; about "
         << io::flowfieldExpectedSeconds(g) << " s on 2 cores; cached for later runs)\n";
  generateFlowfield(g, file, log);
  if (log) *log << "icetraj: wrote " << file << " and " << file << ".json\n";
  return true;
}

}  // namespace icetraj::flowgen
