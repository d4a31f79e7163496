// The case echo: the resolved case as JSON (SI units, radians), one function per section of the
// case file, each member named and ordered as docs/case_files.md gives the keys. summary.json
// embeds it as "case"; the campaign hashes its text to tell whether a resume continues the same
// campaign, so the text depends on the case alone (no time, no path beyond those the case names).
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "io/case/case_file.hpp"
#include "io/case/detail/case_json.hpp"
#include "io/case/detail/shapes.hpp"

namespace icetraj::io {
namespace {

using kernel::AeroModel;
using kernel::Model;

constexpr double kDeg = std::numbers::pi / 180.0;

Json name(std::string_view s) { return Json(std::string(s)); }

/// An optional value: null when the case leaves it out (the docs' "absent").
Json optionalNumber(const std::optional<double>& v) { return v ? jsonNumber(*v) : Json(nullptr); }

template <class Numbers>
Json numbers(const Numbers& xs) {
  Json a = Json::array();
  for (const double x : xs) a.push_back(jsonNumber(x));
  return a;
}

Json strings(const std::vector<std::string>& xs) {
  Json a = Json::array();
  for (const std::string& s : xs) a.push_back(s);
  return a;
}

Json atmosphereJson(const Case& c) {
  Json j = Json::object();
  j["pressure_altitude"] = jsonNumber(c.pressure_altitude);
  j["temperature"] = optionalNumber(c.temperature);
  j["density"] = optionalNumber(c.density);
  return j;
}

Json generateJson(const FlowGenerateSpec& g) {
  Json j = Json::object();
  j["geometry"] = g.geometry;
  j["section"] = g.section;
  j["ice"] = g.ice;
  if (g.geometry == "airfoil") {
    j["aoa_deg"] = jsonNumber(g.aoa / kDeg);
    j["chord"] = jsonNumber(g.chord);
  }
  j["speed"] = jsonNumber(g.speed);
  j["mach"] = jsonNumber(g.mach);
  j["lift"] = g.lift;
  j["mesh"] = g.mesh;
  return j;
}

/// The members of a mesh flowfield, after "type".
void addMeshFlowfield(Json& j, const MeshFlowSpec& m) {
  j["file"] = m.file;
  j["velocity"] = strings(m.velocity);
  j["density"] = m.density;
  j["data"] = name(toString(m.data));
  j["length_scale"] = jsonNumber(m.length_scale);
  j["velocity_scale"] = jsonNumber(m.velocity_scale);
  j["transform"] = Json::object();
  j["transform"]["scale"] = jsonNumber(m.transform_scale);
  j["transform"]["rotate_deg"] = numbers(m.rotate_deg);
  j["transform"]["translate"] = numbers(m.translate);
  j["outside"] = m.outside;
  j["freestream"] = numbers(m.freestream);
  j["walls"] = strings(m.walls);
  if (m.generate.enabled) j["generate"] = generateJson(m.generate);
}

Json flowfieldJson(const FlowfieldSpec& f) {
  Json j = Json::object();
  j["type"] = name(toString(f.type));
  if (f.type != FlowfieldType::Mesh) j["velocity"] = numbers(f.velocity);
  if (f.type == FlowfieldType::Analytic) {
    j["kind"] = name(toString(f.analytic_kind));
    j["radius"] = jsonNumber(f.radius);
    j["center"] = numbers(f.center);
  }
  if (f.type == FlowfieldType::Mesh) addMeshFlowfield(j, f.mesh);
  return j;
}

/// The 3x3 inertia as three rows, or null when the case leaves it to the shape.
Json inertiaJson(const std::optional<std::array<double, 9>>& inertia) {
  if (!inertia) return nullptr;
  Json rows = Json::array();
  for (int i = 0; i < 3; ++i)
    rows.push_back(numbers(std::array<double, 3>{(*inertia)[3 * i], (*inertia)[3 * i + 1], (*inertia)[3 * i + 2]}));
  return rows;
}

Json fragmentJson(const FragmentSpec& fr) {
  Json j = Json::object();
  j["shape"] = name(toString(fr.shape));
  for (const std::string_view k : shapeInfo(fr.shape).required) {  // the sizes this shape takes
    if (k == "length") j["length"] = jsonNumber(fr.length);
    if (k == "breadth") j["breadth"] = jsonNumber(fr.breadth);
    if (k == "thickness") j["thickness"] = jsonNumber(fr.thickness);
    if (k == "diameter") j["diameter"] = jsonNumber(fr.diameter);
    if (k == "file") j["file"] = fr.file;
  }
  if (fr.shape == Shape::Mesh) j["scale"] = jsonNumber(fr.mesh_scale);
  j["density"] = jsonNumber(fr.density);
  j["mass"] = optionalNumber(fr.mass);
  j["inertia"] = inertiaJson(fr.inertia);
  j["reference_area"] = optionalNumber(fr.reference_area);
  j["reference_length"] = optionalNumber(fr.reference_length);
  return j;
}

Json aeroJson(const Case& c) {
  const AeroSpec& a = c.aero;
  Json j = Json::object();
  j["model"] = name(kernel::toString(a.model));
  if (a.model == AeroModel::Table || a.model == AeroModel::Table6) j["table"] = a.table;
  if (a.model == AeroModel::Table6) j["fold_symmetry"] = a.table6_fold;
  j["damping"] = numbers(a.damping);
  j["damping_per_axis"] = a.damping_per_axis;
  j["lift_factor"] = jsonNumber(a.lift_factor);
  j["drag_factor"] = jsonNumber(a.drag_factor);
  if (c.model == Model::Dof4) j["side_force_coefficient"] = jsonNumber(a.side_force_coefficient);
  if (a.model == AeroModel::SphereDrag) j["drag_coefficient"] = jsonNumber(a.drag_coefficient);
  return j;
}

/// 6-DOF: {quaternion, euler} as the case gave them; 3/4-DOF: the angle delta.
Json orientationJson(const Case& c) {
  const ReleaseSpec& r = c.release;
  if (c.model != Model::Dof6) return jsonNumber(r.orientation);
  Json j = Json::object();
  if (r.quaternion) j["quaternion"] = numbers(*r.quaternion);
  if (r.euler) j["euler"] = numbers(*r.euler);
  return j;
}

/// release.region as the case gave it (SI), with its options.
Json regionJson(const ReleaseRegion& r) {
  Json j = Json::object();
  const std::string kind(toString(r.kind));
  switch (r.kind) {
    case RegionKind::Segment:
    case RegionKind::Polyline: {
      Json pts = Json::array();
      for (const Vec3& p : r.points) pts.push_back(numbers(p));
      j[kind] = pts;
      if (r.normal) j["normal"] = numbers(*r.normal);
      break;
    }
    case RegionKind::Rectangle: j[kind] = Json{{"center", numbers(r.center)}, {"u", numbers(r.u)}, {"v", numbers(r.v)}}; break;
    case RegionKind::Disk:
      j[kind] = Json{{"center", numbers(r.center)}, {"normal", numbers(*r.normal)}, {"radius", jsonNumber(r.radius)}};
      break;
    case RegionKind::Boundary:
      j[kind] = r.boundary;
      if (r.box) j["box"] = Json{{"min", numbers((*r.box)[0])}, {"max", numbers((*r.box)[1])}};
      break;
  }
  j["standoff"] = jsonNumber(r.standoff);
  j["orientation"] = r.orientation_surface ? "surface" : "airplane";
  j["velocity_frame"] = r.velocity_surface ? "surface" : "airplane";
  return j;
}

Json releaseJson(const Case& c) {
  const ReleaseSpec& r = c.release;
  Json j = Json::object();
  if (r.region) j["region"] = regionJson(*r.region);
  j["position"] = numbers(r.position);
  j["orientation"] = orientationJson(c);
  j["velocity"] = numbers(r.velocity);
  j["angular_velocity"] = c.model == Model::Dof6 ? numbers(r.body_rates) : jsonNumber(r.angular_velocity);
  return j;
}

Json integrationJson(const IntegrationSpec& in) {
  Json j = Json::object();
  j["method"] = in.method;
  j["dt"] = jsonNumber(in.dt);
  j["t_max"] = jsonNumber(in.t_max);
  return j;
}

Json stopJson(const StopSpec& s) {
  Json j = Json::object();
  j["plane"] = nullptr;
  if (s.plane) {
    j["plane"]["point"] = numbers(s.plane->point);
    j["plane"]["normal"] = numbers(s.plane->normal);
  }
  j["on_impact"] = s.on_impact;
  j["impact_surfaces"] = s.impact_surfaces;
  if (!s.impact_surfaces.empty()) j["impact_surfaces_length_scale"] = jsonNumber(s.impact_surfaces_scale);
  return j;
}

/// [{"name": ..., "<quantity>": "<op> <value> <SI unit>", ...}, ...], as targets[].criteria reads.
Json criteriaJson(const std::vector<CriterionSpec>& criteria) {
  Json a = Json::array();
  for (const CriterionSpec& cs : criteria) {
    Json j = Json::object();
    j["name"] = cs.name;
    for (const CriterionCondition& cond : cs.conditions) j[std::string(toString(cond.quantity))] = toString(cond);
    a.push_back(std::move(j));
  }
  return a;
}

/// {"name": ..., "<shape>": {its sizes}}, as a targets entry of the case file reads.
Json targetJson(const TargetSpec& t) {
  Json region = Json::object();
  switch (t.shape) {
    case TargetShape::Circle:
      region["center"] = numbers(t.center);
      region["diameter"] = jsonNumber(t.diameter);
      break;
    case TargetShape::Rectangle:
      region["center"] = numbers(t.center);
      region["size"] = numbers(t.size);
      break;
    case TargetShape::Polygon:
      region["points"] = Json::array();
      for (const Vec3& p : t.polygon) region["points"].push_back(numbers(p));
      break;
  }
  Json j = Json::object();
  j["name"] = t.name;
  j[std::string(toString(t.shape))] = std::move(region);
  if (!t.criteria.empty()) j["criteria"] = criteriaJson(t.criteria);  // (absent without: echoes unchanged)
  return j;
}

Json targetsJson(const std::vector<TargetSpec>& targets) {
  Json a = Json::array();
  for (const TargetSpec& t : targets) a.push_back(targetJson(t));
  return a;
}

/// {"<key>": {"<distribution>": [its parameters in SI]}, ...} in the case file's order.
Json varyJson(const std::vector<VarySpec>& vary) {
  Json j = Json::object();
  for (const VarySpec& v : vary) {
    j[v.key] = Json::object();
    j[v.key][std::string(toString(v.dist.kind))] = numbers(v.dist.params);
  }
  return j;
}

Json monteCarloJson(const std::optional<MonteCarloSpec>& monte_carlo) {
  if (!monte_carlo) return nullptr;
  const MonteCarloSpec& mc = *monte_carlo;
  Json j = Json::object();
  j["samples"] = mc.samples;
  j["seed"] = mc.seed;
  j["sampling"] = mc.sampling;
  j["vary"] = varyJson(mc.vary);
  j["damping_scaling"] = nullptr;
  if (mc.damping_scaling) {
    j["damping_scaling"]["reference_length"] = jsonNumber(mc.damping_scaling->reference_length);
    j["damping_scaling"]["exponent"] = jsonNumber(mc.damping_scaling->exponent);
  }
  j["stop_when"] = nullptr;
  if (mc.stop_when) {
    j["stop_when"]["target"] = mc.stop_when->target;
    if (!mc.stop_when->criterion.empty()) j["stop_when"]["criterion"] = mc.stop_when->criterion;
    j["stop_when"]["ci_halfwidth"] = jsonNumber(mc.stop_when->ci_halfwidth);
    j["stop_when"]["min_samples"] = mc.stop_when->min_samples;
  }
  // Only when used: the echo of the cases without them (and their campaign hash) stays as it was.
  if (mc.method != "monte_carlo") j["method"] = mc.method;
  if (!mc.sensitivity.empty()) j["sensitivity"] = mc.sensitivity;
  if (mc.subset)
    j["subset"] = {{"p0", jsonNumber(mc.subset->p0)},           {"samples_per_level", mc.subset->samples_per_level},
                   {"max_levels", mc.subset->max_levels},       {"target", mc.subset->target},
                   {"criterion", mc.subset->criterion}};
  return j;
}

Json outputJson(const OutputSpec& o) {
  Json j = Json::object();
  j["dir"] = o.dir;
  j["trajectories"] = o.trajectories;
  j["footprint_bins"] = numbers(o.footprint_bins);
  j["plots"] = o.plots;
  return j;
}

}  // namespace

Json caseJson(const Case& c) {
  Json j = Json::object();
  j["file"] = c.loc.file;
  j["schema"] = c.schema;
  j["name"] = c.name;
  j["units"] = "SI (m, kg, s, K; angles in rad)";
  j["model"] = name(kernel::toString(c.model));
  j["atmosphere"] = atmosphereJson(c);
  j["flowfield"] = flowfieldJson(c.flowfield);
  j["gravity"] = numbers(c.gravity);
  j["fragment"] = fragmentJson(c.fragment);
  j["aero"] = aeroJson(c);
  j["release"] = releaseJson(c);
  j["integration"] = integrationJson(c.integration);
  j["stop"] = stopJson(c.stop);
  j["targets"] = targetsJson(c.targets);
  j["monte_carlo"] = monteCarloJson(c.monte_carlo);
  j["output"] = outputJson(c.output);
  return j;
}

std::string caseToJson(const Case& c) {
  std::string text = jsonText(caseJson(c));
  text.pop_back();  // jsonText ends a file with a newline; the echo is a value that others embed
  return text;
}

}  // namespace icetraj::io
